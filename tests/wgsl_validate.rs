//! Every shader parses and validates with naga, without a GPU.

use optcorner::gpu::{every_shader, shaders};

#[test]
fn every_wgsl_file_parses_and_validates() {
    for shader in every_shader() {
        let (name, source) = (shader.file, &shader.source());
        let module = naga::front::wgsl::parse_str(source)
            .unwrap_or_else(|e| panic!("{name} does not parse:\n{}", e.emit_to_string(source)));
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::empty(),
        )
        .validate(&module)
        .unwrap_or_else(|e| panic!("{name} does not validate:\n{}", e.emit_to_string(source)));
        assert!(
            module.entry_points.iter().any(|e| e.name == "main"),
            "{name} has no `main` entry point"
        );
    }
}

#[test]
fn every_file_in_shaders_is_compiled_into_the_crate() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let mut on_disk: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".wgsl"))
        .collect();
    on_disk.sort();
    // contract.wgsl and params.wgsl are in every stage's source, ahead of
    // the stage's file.
    let mut listed: Vec<String> = every_shader().iter().map(|s| s.file.to_string()).collect();
    listed.push("contract.wgsl".into());
    listed.push("params.wgsl".into());
    for shader in every_shader() {
        assert!(
            shader.source().starts_with(&shaders::prelude()),
            "{} lacks the prelude",
            shader.file
        );
    }
    listed.sort();
    assert_eq!(on_disk, listed);
}

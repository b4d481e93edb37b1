//! With the Vulkan loader pointed at no driver there is no adapter: the
//! library returns an error that says how to get one, and the reference
//! backend still works. Each check runs in a child process, since the loader
//! reads its variables once per process.

use std::process::Command;

use optcorner::{Backend, Detector, DetectorConfig, Error};

const CHILD: &str = "OPTCORNER_NO_ADAPTER_CHILD";

/// Runs this test binary's test `name` again with no Vulkan driver.
fn run_without_driver(name: &str) -> std::process::Output {
    Command::new(std::env::current_exe().unwrap())
        .args(["--exact", name, "--nocapture", "--test-threads=1"])
        .env(CHILD, "1")
        .env("VK_ICD_FILENAMES", "/nonexistent/no_driver.json")
        .env("VK_DRIVER_FILES", "/nonexistent/no_driver.json")
        .output()
        .unwrap()
}

#[test]
fn no_adapter_is_an_error_that_says_how_to_get_one() {
    if std::env::var(CHILD).is_ok() {
        match Detector::new(DetectorConfig::default(), Backend::Gpu) {
            Err(e @ Error::NoAdapter(_)) => {
                let message = e.to_string();
                assert!(message.contains("mesa-vulkan-drivers"), "{message}");
                assert!(message.contains("Backend::Reference"), "{message}");
            }
            Err(e) => panic!("expected NoAdapter, got {e}"),
            Ok(_) => panic!("found an adapter with no Vulkan driver"),
        }
        let reference = Detector::new(DetectorConfig::default(), Backend::Reference).unwrap();
        let image = image::GrayImage::from_fn(64, 64, |x, y| {
            image::Luma([if (20..=44).contains(&x) && (20..=44).contains(&y) {
                200
            } else {
                50
            }])
        });
        assert_eq!(reference.detect(&image).unwrap().len(), 4);
        return;
    }
    let out = run_without_driver("no_adapter_is_an_error_that_says_how_to_get_one");
    assert!(
        out.status.success(),
        "child failed:\n{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn cli_without_adapter_exits_1_and_reference_backend_still_runs() {
    let exe = env!("CARGO_BIN_EXE_optcorner");
    let sample = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/data/blocks.png");
    let out_dir = std::env::temp_dir().join(format!("optcorner-no-adapter-{}", std::process::id()));
    let no_driver = |args: &[&str]| {
        Command::new(exe)
            .args(args)
            .env("VK_ICD_FILENAMES", "/nonexistent/no_driver.json")
            .env("VK_DRIVER_FILES", "/nonexistent/no_driver.json")
            .output()
            .unwrap()
    };
    let out_arg = out_dir.to_str().unwrap();
    let gpu = no_driver(&["detect", sample, "--out", out_arg, "--format", "json"]);
    let stderr = String::from_utf8_lossy(&gpu.stderr);
    assert_eq!(gpu.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("mesa-vulkan-drivers"), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    let reference = no_driver(&[
        "detect",
        sample,
        "--out",
        out_arg,
        "--format",
        "json",
        "--backend",
        "reference",
    ]);
    assert_eq!(
        reference.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&reference.stderr)
    );
    assert!(out_dir.join("blocks.json").exists());
    let _ = std::fs::remove_dir_all(&out_dir);
}

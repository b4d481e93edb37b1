//! The batch's recovery from GPU errors, driven by the binary's test hooks
//! (`src/cli/batch/engine.rs`): a lost device fails one image and is rebuilt; when
//! it cannot be rebuilt the rest runs on the reference backend. Built only
//! with `--features test-hooks` (`./test.sh` runs it); without the feature
//! the binary ignores the hooks, which `tests/cli_hostile.rs` checks.

use std::path::Path;
use std::process::Output;

use image::DynamicImage;
use serde_json::Value;

mod common;
use common::cli::{
    assert_no_panic, files_under, no_adapter_skip, optcorner_bin, read_json, stderr,
};
use common::temp_dir::TempDir;

const SAMPLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/data/blocks.png");

/// Runs the binary in `dir` with extra environment variables (the hooks').
fn run_with(dir: &Path, args: &[&str], env: &[(&str, &str)]) -> Output {
    optcorner_bin()
        .current_dir(dir)
        .args(args)
        .envs(env.iter().copied())
        .output()
        .expect("run optcorner")
}

fn run_in(dir: &Path, args: &[&str]) -> Output {
    run_with(dir, args, &[])
}

/// Four variants of the sample, `in/0.png` … `in/3.png`.
fn four_images(t: &TempDir) -> Vec<String> {
    std::fs::create_dir_all(t.join("in")).unwrap();
    let s = image::open(SAMPLE).unwrap();
    let images: [DynamicImage; 4] = [
        s.clone(),
        s.rotate180(),
        s.crop_imm(0, 0, 250, 200),
        s.flipv(),
    ];
    images
        .iter()
        .enumerate()
        .map(|(i, img)| {
            let name = format!("in/{i}.png");
            img.save(t.join(&name)).unwrap();
            name
        })
        .collect()
}

/// The backend `-v` reports for each image that succeeded, by image name.
fn backends_in_verbose(err: &str, names: &[String]) -> Vec<(String, Option<&'static str>)> {
    names
        .iter()
        .map(|name| {
            let line = err
                .lines()
                .find(|l| l.starts_with(&format!("{name}: ")) && l.contains(" corners"));
            let backend = line.and_then(|l| {
                if l.contains("; gpu; ") {
                    Some("gpu")
                } else if l.contains("; reference; ") {
                    Some("reference")
                } else {
                    None
                }
            });
            (name.clone(), backend)
        })
        .collect()
}

/// Four images, run once as they are and once with `hook` failing the
/// GPU at the second detect call. Checks what every loss must give: only
/// that image fails, with `message`; no fall-back to the reference; the
/// others on the (rebuilt) GPU, byte for byte as the clean run. Returns the
/// folder and the lossy run's stderr, or `None` without an adapter.
fn second_image_lost(
    name: &str,
    hook: &str,
    what: &str,
    message: &str,
) -> Option<(TempDir, String)> {
    let t = TempDir::new(name);
    let names = four_images(&t);
    let o = run_in(&t.0, &["detect", "in", "--out", "normal", "--jobs", "1"]);
    if no_adapter_skip(&o, what) {
        return None;
    }
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = run_with(
        &t.0,
        &["detect", "in", "--out", "out", "--jobs", "1", "-v"],
        &[(hook, "1")],
    );
    assert_no_panic(&o);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains(&format!("error: {}: detection failed: {message}", names[1])),
        "{err}"
    );
    assert!(!err.contains("reference backend"), "{err}");
    assert!(err.contains("1 of 4 inputs failed"), "{err}");
    // Before and after the loss, on the (rebuilt) GPU.
    let backends = backends_in_verbose(&err, &names);
    for (i, (name, backend)) in backends.iter().enumerate() {
        let want = (i != 1).then_some("gpu");
        assert_eq!(*backend, want, "{name}: {err}");
    }
    assert_eq!(files_under(&t.join("out")), ["0.json", "2.json", "3.json"]);
    for f in ["0.json", "2.json", "3.json"] {
        let got = std::fs::read(t.join("out").join(f)).unwrap();
        let want = std::fs::read(t.join("normal").join(f)).unwrap();
        assert!(got == want, "{f}: same bytes as without the loss");
    }
    Some((t, err))
}

#[test]
fn a_lost_gpu_device_fails_one_image_and_the_batch_goes_on() {
    let Some((_, err)) = second_image_lost(
        "lost",
        "OPTCORNER_TEST_FAIL_GPU_AT",
        "simulated device loss",
        "GPU error: test: simulated device loss",
    ) else {
        return;
    };
    assert!(err.contains("rebuilt the GPU device"), "{err}");
}

#[test]
fn a_destroyed_gpu_device_fails_one_image_and_the_batch_goes_on() {
    // wgpu's own loss path (`Device::destroy` before the second detect call),
    // not a simulated error: it must reach the batch as a GPU error.
    let Some((t, err)) = second_image_lost(
        "destroyed",
        "OPTCORNER_TEST_DESTROY_DEVICE_AT",
        "destroyed device",
        "GPU device lost: ",
    ) else {
        return;
    };
    assert_eq!(err.matches("rebuilt the GPU device").count(), 1, "{err}");
    // A malformed hook is a usage error.
    let o = run_with(
        &t.0,
        &["detect", "in", "--out", "bad"],
        &[("OPTCORNER_TEST_DESTROY_DEVICE_AT", "soon")],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn when_the_gpu_cannot_be_rebuilt_the_rest_runs_on_the_reference() {
    let t = TempDir::new("fallback");
    let names = four_images(&t);
    // The signal the fallback is judged by: `-v` names each image's backend,
    // and says "gpu" for a GPU run of the same images.
    let o = run_in(&t.0, &["detect", "in", "--out", "gpu", "--jobs", "1", "-v"]);
    if no_adapter_skip(&o, "fallback to the reference backend") {
        return;
    }
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    for (name, backend) in backends_in_verbose(&stderr(&o), &names) {
        assert_eq!(backend, Some("gpu"), "{name}: {}", stderr(&o));
    }
    let o = run_in(
        &t.0,
        &["detect", "in", "--out", "ref", "--backend", "reference"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = run_with(
        &t.0,
        &["detect", "in", "--out", "out", "--jobs", "2", "-v"],
        &[
            ("OPTCORNER_TEST_FAIL_GPU_AT", "0"),
            ("OPTCORNER_TEST_FAIL_GPU_REBUILD", "1"),
        ],
    );
    assert_no_panic(&o);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    assert_eq!(
        err.matches("continuing on the reference backend").count(),
        1,
        "{err}"
    );
    assert!(err.contains("simulated device loss"), "{err}");
    assert!(err.contains("1 of 4 inputs failed"), "{err}");
    let files = files_under(&t.join("out"));
    assert_eq!(files.len(), 3, "{files:?}");
    // With two threads the failed call (the first) may be either of the
    // first two images; every call after it waited for the replacement, so
    // each image that succeeded ran on the reference backend and gives its
    // output exactly.
    let backends = backends_in_verbose(&err, &names);
    let failed: Vec<_> = backends.iter().filter(|(_, b)| b.is_none()).collect();
    assert_eq!(failed.len(), 1, "{backends:?}\n{err}");
    assert!(
        [&names[0], &names[1]].contains(&&failed[0].0),
        "the first call failed: {backends:?}"
    );
    for (name, backend) in &backends {
        if backend.is_some() {
            assert_eq!(*backend, Some("reference"), "{name}: {err}");
        }
    }
    for f in &files {
        let got: Value = read_json(&t.join("out").join(f));
        let want: Value = read_json(&t.join("ref").join(f));
        assert!(
            !want["corners"].as_array().unwrap().is_empty(),
            "{f}: something to compare"
        );
        assert_eq!(got["corners"], want["corners"], "{f}");
    }
}

#[test]
fn the_test_hook_on_the_reference_backend_fails_just_that_image() {
    let t = TempDir::new("hookref");
    let names = four_images(&t);
    let o = run_with(
        &t.0,
        &[
            "detect",
            "in",
            "--out",
            "out",
            "--backend",
            "reference",
            "--jobs",
            "1",
        ],
        &[("OPTCORNER_TEST_FAIL_GPU_AT", "2")],
    );
    assert_no_panic(&o);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains(&format!("{}: detection failed: GPU error", names[2])),
        "{err}"
    );
    assert!(!err.contains("rebuilt"), "no GPU to rebuild: {err}");
    assert_eq!(files_under(&t.join("out")), ["0.json", "1.json", "3.json"]);
    // A malformed hook is a usage error, and the hook is not in --help.
    let o = run_with(
        &t.0,
        &["detect", "in", "--out", "bad", "--backend", "reference"],
        &[("OPTCORNER_TEST_FAIL_GPU_AT", "soon")],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let help = run_in(&t.0, &["detect", "--help"]);
    assert!(!String::from_utf8_lossy(&help.stdout).contains("OPTCORNER_TEST"));
}

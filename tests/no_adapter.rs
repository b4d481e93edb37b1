//! With the Vulkan loader pointed at no driver there is no adapter: the
//! library returns an error that says how to get one, and the reference
//! backend still works. Each check runs in a child process, since the loader
//! reads its variables once per process.

use std::process::{Command, Output};

use optcorner::{Backend, Detector, DetectorConfig, Error};

mod common;
use common::cli::optcorner_bin;

/// Set in a child: which check to run (the child's test returns at once
/// when it names another).
const CHILD: &str = "OPTCORNER_NO_ADAPTER_CHILD";
/// What a child prints when its check ran to the end; the parent requires
/// it, so a child that ran no test (a renamed one, say) cannot pass.
const DONE: &str = "optcorner-no-adapter-child-done:";

/// Runs this test binary's test `name` again with no Vulkan driver, `CHILD`
/// set to `check`, and `env` on top.
fn run_without_driver(name: &str, check: &str, env: &[(&str, Option<&str>)]) -> Output {
    let mut cmd = Command::new(std::env::current_exe().unwrap());
    cmd.args(["--exact", name, "--nocapture", "--test-threads=1"])
        .env(CHILD, check)
        .env("VK_ICD_FILENAMES", "/nonexistent/no_driver.json")
        .env("VK_DRIVER_FILES", "/nonexistent/no_driver.json");
    for (k, v) in env {
        match v {
            Some(v) => cmd.env(k, v),
            None => cmd.env_remove(k),
        };
    }
    cmd.output().unwrap()
}

/// Whether the child printed `DONE` for `check` (after the harness's
/// `test … ...` on the same line).
fn finished(out: &Output, check: &str) -> bool {
    String::from_utf8_lossy(&out.stdout).contains(&format!("{DONE}{check}\n"))
}

fn describe(out: &Output) -> String {
    format!(
        "status {:?}\nstdout:\n{}\nstderr:\n{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}

#[test]
fn no_adapter_is_an_error_that_says_how_to_get_one() {
    if let Ok(check) = std::env::var(CHILD) {
        if check != "library" {
            return;
        }
        match Detector::new(DetectorConfig::default(), Backend::Gpu) {
            Err(e @ Error::NoAdapter(_)) => {
                let message = e.to_string();
                assert!(message.contains("mesa-vulkan-drivers"), "{message}");
                assert!(message.contains("Backend::Reference"), "{message}");
                // Only the graphics APIs this build can use on this host.
                assert!(!message.contains("not compiled in"), "{message}");
                if cfg!(target_os = "linux") {
                    assert!(message.contains("vulkan"), "{message}");
                }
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
        println!("{DONE}library");
        return;
    }
    let out = run_without_driver(
        "no_adapter_is_an_error_that_says_how_to_get_one",
        "library",
        &[],
    );
    assert!(out.status.success(), "child failed:\n{}", describe(&out));
    assert!(
        finished(&out, "library"),
        "the child's check did not run:\n{}",
        describe(&out)
    );
}

/// With no adapter, the GPU tests' helpers skip (library and CLI alike)
/// unless `CI` says this is CI: any value but unset, empty, `0` or `false`.
#[test]
fn without_an_adapter_gpu_tests_skip_outside_ci_and_fail_under_it() {
    if let Ok(check) = std::env::var(CHILD) {
        match check.as_str() {
            "ci-library" => assert!(common::gpu_detector(DetectorConfig::default()).is_none()),
            "ci-cli" => {
                let o = optcorner_bin().arg("info").output().unwrap();
                assert!(common::cli::no_adapter_skip(&o, "info"), "{}", describe(&o));
            }
            _ => return,
        }
        println!("{DONE}{check}");
        return;
    }
    let name = "without_an_adapter_gpu_tests_skip_outside_ci_and_fail_under_it";
    let skips = [None, Some(""), Some("0"), Some("false"), Some("FALSE")];
    let fails = [Some("true"), Some("1"), Some("yes"), Some("True")];
    for check in ["ci-library", "ci-cli"] {
        for ci in skips.iter().chain(&fails) {
            let out = run_without_driver(name, check, &[("CI", *ci)]);
            let err = String::from_utf8_lossy(&out.stderr);
            if skips.contains(ci) {
                assert!(
                    out.status.success(),
                    "{check} CI={ci:?} should skip:\n{}",
                    describe(&out)
                );
                assert!(
                    finished(&out, check),
                    "{check} CI={ci:?}: check did not run:\n{}",
                    describe(&out)
                );
                assert!(
                    err.contains("skipping"),
                    "{check} CI={ci:?}: no skip note:\n{}",
                    describe(&out)
                );
            } else {
                assert!(
                    !out.status.success(),
                    "{check} CI={ci:?} should fail:\n{}",
                    describe(&out)
                );
                assert!(
                    !finished(&out, check),
                    "{check} CI={ci:?}:\n{}",
                    describe(&out)
                );
                assert!(
                    err.contains("no GPU adapter under CI"),
                    "{check} CI={ci:?}:\n{}",
                    describe(&out)
                );
            }
        }
    }
}

#[test]
fn cli_without_adapter_exits_1_and_reference_backend_still_runs() {
    let sample = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/data/blocks.png");
    let out_dir = std::env::temp_dir().join(format!("optcorner-no-adapter-{}", std::process::id()));
    let no_driver = |args: &[&str]| {
        optcorner_bin()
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

//! Without a desktop session (no `XDG_RUNTIME_DIR`) the GPU path writes
//! nothing of its own on stderr. The Vulkan instance once enabled the
//! window-system surface extensions, and Mesa's device-select layer then
//! tried to reach a Wayland compositor in each device enumeration, so that
//! libwayland-client printed `error: XDG_RUNTIME_DIR is invalid or not set
//! in the environment.` twice per run (see `src/gpu/context.rs`).

use std::process::{Command, Output};

use optcorner::{AsGrayInput, DetectorConfig};

mod common;
use common::cli::{no_adapter_skip, optcorner_bin, stderr};

const SAMPLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/data/blocks.png");

/// The variable whose absence made libwayland-client complain.
const XDG_RUNTIME_DIR: &str = "XDG_RUNTIME_DIR";

/// Set in a child of this test binary: run the library check there.
const CHILD: &str = "OPTCORNER_CLEAN_STDERR_CHILD";
/// What the child prints when its check ran to the end.
const DONE: &str = "optcorner-clean-stderr-child-done";

/// `optcorner args…` without `XDG_RUNTIME_DIR`.
fn run_without_session(args: &[&str]) -> Output {
    optcorner_bin()
        .args(args)
        .env_remove(XDG_RUNTIME_DIR)
        .output()
        .expect("run optcorner")
}

fn describe(o: &Output) -> String {
    format!(
        "status {:?}\nstdout:\n{}\nstderr:\n{}",
        o.status,
        String::from_utf8_lossy(&o.stdout),
        stderr(o)
    )
}

#[test]
fn quiet_detect_writes_nothing_on_stderr_without_a_session() {
    let o = run_without_session(&["detect", SAMPLE, "-q"]);
    if no_adapter_skip(&o, "quiet detect without XDG_RUNTIME_DIR") {
        return;
    }
    assert_eq!(o.status.code(), Some(0), "{}", describe(&o));
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("\"corners\""),
        "no corners on stdout:\n{}",
        describe(&o)
    );
    assert_eq!(stderr(&o), "", "stderr of a quiet detect");
}

#[test]
fn info_writes_nothing_on_stderr_without_a_session() {
    let o = run_without_session(&["info"]);
    if no_adapter_skip(&o, "info without XDG_RUNTIME_DIR") {
        return;
    }
    assert_eq!(o.status.code(), Some(0), "{}", describe(&o));
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("adapter: "),
        "{}",
        describe(&o)
    );
    // `info` reports on stdout only.
    assert_eq!(stderr(&o), "", "stderr of info");
}

/// The library itself, in a child process of this test binary (stderr is
/// the process's, so it cannot be watched from inside the harness).
#[test]
fn library_writes_nothing_on_stderr_without_a_session() {
    let name = "library_writes_nothing_on_stderr_without_a_session";
    if std::env::var_os(CHILD).is_some() {
        let Some(detector) = common::gpu_detector(DetectorConfig::default()) else {
            return;
        };
        let image = image::open(SAMPLE).unwrap().to_luma8();
        assert!(!detector.detect(&image.as_gray_input()).unwrap().is_empty());
        println!("{DONE}");
        return;
    }
    let o = Command::new(std::env::current_exe().unwrap())
        .args(["--exact", name, "--nocapture", "--test-threads=1"])
        .env(CHILD, "1")
        .env_remove(XDG_RUNTIME_DIR)
        .output()
        .unwrap();
    assert!(o.status.success(), "child failed:\n{}", describe(&o));
    let err = stderr(&o);
    if err.starts_with("skipping ") && err.lines().count() == 1 {
        // No adapter outside CI: the child skipped with its note; pass it on.
        common::skip_note(format_args!(
            "library check: {}",
            err.trim_start_matches("skipping ").trim()
        ));
        return;
    }
    assert!(
        String::from_utf8_lossy(&o.stdout).contains(DONE),
        "the child's check did not run:\n{}",
        describe(&o)
    );
    assert_eq!(err, "", "stderr of the library's GPU path");
}

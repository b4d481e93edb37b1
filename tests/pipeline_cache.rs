//! The pipeline cache on disk (`src/gpu/pipeline_cache.rs`): a run writes
//! it where the adapter has one, and a corrupt, unwritable or disabled cache
//! changes nothing a run outputs.

use std::process::Output;

mod common;
use common::cli::{no_adapter_skip, optcorner_bin, stderr};
use common::temp_dir::TempDir;

const SAMPLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/data/blocks.png");
const CACHE_DIR: &str = "OPTCORNER_CACHE_DIR";

fn run(cache_dir: &std::ffi::OsStr, args: &[&str]) -> Output {
    optcorner_bin()
        .args(args)
        .env(CACHE_DIR, cache_dir)
        .output()
        .expect("run optcorner")
}

/// The corners of a `detect` run, which must succeed.
fn corners(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "detect failed:\n{}", stderr(o));
    let line = String::from_utf8_lossy(&o.stdout);
    let value: serde_json::Value = serde_json::from_str(line.trim()).expect("one JSON line");
    value["corners"].clone()
}

#[test]
fn a_corrupt_unwritable_or_disabled_pipeline_cache_changes_nothing() {
    let dir = TempDir::new("pipeline-cache");
    let cache_dir = dir.join("cache");
    let info = run(cache_dir.as_os_str(), &["info"]);
    if no_adapter_skip(&info, "pipeline cache") {
        return;
    }
    let info = String::from_utf8_lossy(&info.stdout).into_owned();
    let cache_file = info
        .lines()
        .find_map(|l| l.strip_prefix("pipeline cache: "))
        .expect("info names the pipeline cache");

    let first = run(cache_dir.as_os_str(), &["detect", SAMPLE]);
    let expected = corners(&first);
    assert!(expected.as_array().is_some_and(|c| !c.is_empty()));
    if cache_file != "none" {
        let file = std::path::Path::new(cache_file);
        assert_eq!(file.parent(), Some(cache_dir.as_path()), "{info}");
        assert!(file.is_file(), "the run left no cache at {cache_file}");
        // Garbage where the cache was: wgpu rejects it and starts afresh.
        std::fs::write(file, b"not a pipeline cache").unwrap();
        let corrupt = run(cache_dir.as_os_str(), &["detect", SAMPLE]);
        assert_eq!(corners(&corrupt), expected, "after a corrupt cache");
        let said = stderr(&corrupt);
        assert!(
            said.lines().count() == 1 && said.starts_with("1 image, "),
            "only the summary on stderr after a corrupt cache:\n{said}"
        );
    }

    // A cache directory that cannot be made: below a regular file.
    let blocker = dir.join("a-file");
    std::fs::write(&blocker, b"x").unwrap();
    let unwritable = run(blocker.join("cache").as_os_str(), &["detect", SAMPLE]);
    assert_eq!(corners(&unwritable), expected, "with an unwritable cache");

    let disabled = run(std::ffi::OsStr::new(""), &["info"]);
    assert!(
        String::from_utf8_lossy(&disabled.stdout).contains("pipeline cache: none"),
        "an empty {CACHE_DIR} turns the cache off"
    );
    let disabled = run(std::ffi::OsStr::new(""), &["detect", SAMPLE]);
    assert_eq!(corners(&disabled), expected, "with the cache off");
}

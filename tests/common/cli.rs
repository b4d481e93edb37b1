//! Helpers shared by the tests that run the `optcorner` binary.

use std::path::Path;
use std::process::{Command, Output};

use serde_json::Value;

/// The variables of the binary's test hooks (`src/cli/batch/engine.rs`).
pub const TEST_HOOK_VARS: [&str; 3] = [
    "OPTCORNER_TEST_FAIL_GPU_AT",
    "OPTCORNER_TEST_DESTROY_DEVICE_AT",
    "OPTCORNER_TEST_FAIL_GPU_REBUILD",
];

/// The `optcorner` binary, with the test hooks' variables cleared so that
/// none set in the environment changes what a test sees.
pub fn optcorner_bin() -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_optcorner"));
    for var in TEST_HOOK_VARS {
        cmd.env_remove(var);
    }
    cmd
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Whether a GPU run failed only because there is no adapter, in which case
/// the caller skips — unless under CI ([`super::under_ci`]), where a missing
/// adapter is a failure.
pub fn no_adapter_skip(o: &Output, what: &str) -> bool {
    if o.status.code() == Some(1) && stderr(o).contains("no GPU adapter") {
        if super::under_ci() {
            panic!("{what}: no GPU adapter under CI:\n{}", stderr(o));
        }
        super::skip_note(format_args!(
            "{what}: no GPU adapter ({})",
            stderr(o).trim()
        ));
        return true;
    }
    false
}

/// Every file under `dir`, relative, sorted.
pub fn files_under(dir: &Path) -> Vec<String> {
    fn walk(root: &Path, dir: &Path, out: &mut Vec<String>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for e in entries {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                out.push(p.strip_prefix(root).unwrap().to_string_lossy().into_owned());
            }
        }
    }
    let mut out = Vec::new();
    walk(dir, dir, &mut out);
    out.sort();
    out
}

pub fn read_json(path: &Path) -> Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path:?}: {e}"));
    serde_json::from_str(&text).expect("output is JSON")
}

/// A PNG whose header claims `w`×`h`, with a stub of image data.
pub fn png_header_only(w: u32, h: u32) -> Vec<u8> {
    fn crc32(bytes: &[u8]) -> u32 {
        let mut crc = !0u32;
        for &b in bytes {
            crc ^= b as u32;
            for _ in 0..8 {
                crc = if crc & 1 != 0 {
                    (crc >> 1) ^ 0xEDB8_8320
                } else {
                    crc >> 1
                };
            }
        }
        !crc
    }
    let mut chunk = b"IHDR".to_vec();
    chunk.extend(w.to_be_bytes());
    chunk.extend(h.to_be_bytes());
    chunk.extend([8, 0, 0, 0, 0]);
    let mut png = b"\x89PNG\r\n\x1a\n".to_vec();
    for chunk in [chunk, b"IDAT\x78\x9c".to_vec(), b"IEND".to_vec()] {
        png.extend((chunk.len() as u32 - 4).to_be_bytes());
        png.extend(&chunk);
        png.extend(crc32(&chunk).to_be_bytes());
    }
    png
}

/// The run ended as the CLI's own exit codes say (0, 1 or 2), without a
/// panic.
pub fn assert_no_panic(o: &Output) {
    let err = stderr(o);
    assert!(!err.contains("panicked"), "{err}");
    assert!(
        o.status.code().is_some_and(|c| c <= 2),
        "exit {:?}: {err}",
        o.status
    );
}

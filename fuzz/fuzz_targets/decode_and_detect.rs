//! The CLI's decode-and-validate path, then the reference detector, on
//! arbitrary bytes: whatever a file holds, the result is an image or an
//! error, never a panic.
//!
//! ```text
//! cargo +nightly fuzz run decode_and_detect -- -max_total_time=300
//! ```
#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "../../src/cli/decode.rs"]
#[allow(dead_code)]
mod decode;

/// Pixels above which the detector is skipped, to keep runs fast (the limit
/// check itself is what --max-pixels exercises).
const DETECT_LIMIT: u64 = 1 << 16;

fuzz_target!(|data: &[u8]| {
    let path = std::env::temp_dir().join(format!("optcorner-fuzz-{}.img", std::process::id()));
    if std::fs::write(&path, data).is_err() {
        return;
    }
    let decoded = decode::decode(&path, 1 << 24, false);
    let Ok(decoded) = decoded else { return };
    if u64::from(decoded.width) * u64::from(decoded.height) > DETECT_LIMIT {
        return;
    }
    let detector = optcorner::Detector::new(optcorner::DetectorConfig::default(), optcorner::Backend::Reference)
        .expect("the default configuration is valid");
    let corners = match &decoded.gray {
        decode::Gray::U8(g) => detector.detect(g),
        decode::Gray::U16(g) => detector.detect(g),
        decode::Gray::F32(g) => detector.detect(g),
    };
    if let Ok(corners) = corners {
        assert!(corners.iter().all(|c| c.x.is_finite() && c.y.is_finite() && c.response.is_finite()));
    }
});

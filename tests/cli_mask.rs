//! `optcorner detect --mask FILE` and `--mask-dir DIR`: the CLI's corners
//! are the library's `detect_masked`, a mask of the wrong size or a missing
//! one fails that image (named, with the reason) and the batch goes on.

use std::path::Path;
use std::process::Output;

mod common;
use common::cli::{no_adapter_skip, optcorner_bin, stderr};
use common::temp_dir::TempDir;
use optcorner::{Backend, Detector, DetectorConfig, Roi};
use serde_json::Value;

fn run(args: &[&dyn AsRef<std::ffi::OsStr>]) -> Output {
    optcorner_bin()
        .args(args.iter().map(|a| a.as_ref()))
        .output()
        .expect("run optcorner")
}

/// Each JSON line's image and its corners' positions.
fn lines(o: &Output) -> Vec<(String, Vec<(f32, f32)>)> {
    String::from_utf8_lossy(&o.stdout)
        .lines()
        .map(|l| {
            let v: Value = serde_json::from_str(l).expect("a JSON line");
            let corners = v["corners"]
                .as_array()
                .unwrap()
                .iter()
                .map(|c| {
                    (
                        c["x"].as_f64().unwrap() as f32,
                        c["y"].as_f64().unwrap() as f32,
                    )
                })
                .collect();
            (v["image"].as_str().unwrap().to_string(), corners)
        })
        .collect()
}

fn positions(corners: &[optcorner::Corner]) -> Vec<(f32, f32)> {
    corners.iter().map(|c| (c.x, c.y)).collect()
}

/// An image and a mask for it, written as PNG.
fn scene(
    dir: &Path,
    name: &str,
    mask_name: &str,
    seed: u64,
) -> (image::GrayImage, image::GrayImage) {
    let (w, h) = (150, 110);
    let image = common::random_blocks(w, h, seed);
    let mask = common::random_blob_mask(w, h, seed);
    for (img, n) in [(&image, name), (&mask, mask_name)] {
        let path = dir.join(n);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        img.save(&path).unwrap();
    }
    (image, mask)
}

#[test]
fn mask_gives_the_library_masked_corners() {
    let dir = TempDir::new("cli-mask");
    let (image, mask) = scene(dir.path(), "x.png", "roi.png", 3);
    let reference = Detector::new(DetectorConfig::default(), Backend::Reference).unwrap();
    let expected = reference.detect_masked(&image, &mask).unwrap();
    let unmasked = reference.detect(&image).unwrap();
    assert!(!expected.is_empty() && expected.len() < unmasked.len());
    let (x, roi) = (dir.join("x.png"), dir.join("roi.png"));
    let o = run(&[
        &"detect",
        &x,
        &"--mask",
        &roi,
        &"--backend",
        &"reference",
        &"-q",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let got = lines(&o);
    assert_eq!(got.len(), 1);
    assert_eq!(got[0].1, positions(&expected));
    // The same on the GPU: no corner on a masked pixel.
    let o = run(&[&"detect", &x, &"--mask", &roi, &"-q"]);
    if no_adapter_skip(&o, "--mask on the GPU") {
        return;
    }
    assert!(o.status.success(), "{}", stderr(&o));
    let got = lines(&o);
    let r = Roi::from(&mask);
    assert!(!got[0].1.is_empty());
    assert!(
        got[0].1.iter().all(|&(x, y)| r.allows_position(x, y)),
        "{got:?}"
    );
}

#[test]
fn a_mask_of_the_wrong_size_or_a_missing_one_is_an_error_naming_it() {
    let dir = TempDir::new("cli-mask-bad");
    scene(dir.path(), "x.png", "roi.png", 4);
    image::GrayImage::new(150, 111)
        .save(dir.join("small.png"))
        .unwrap();
    let x = dir.join("x.png");
    let o = run(&[
        &"detect",
        &x,
        &"--mask",
        &dir.join("small.png"),
        &"--backend",
        &"reference",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("x.png")
            && e.contains("small.png")
            && e.contains("150×111")
            && e.contains("150×110"),
        "{e}"
    );
    assert!(o.stdout.is_empty());
    let o = run(&[
        &"detect",
        &x,
        &"--mask",
        &dir.join("none.png"),
        &"--backend",
        &"reference",
    ]);
    // It stops the run before any image, as a usage error.
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.contains("none.png") && e.contains("cannot read"), "{e}");
    assert!(!e.contains("panicked"), "{e}");
    let o = run(&[
        &"detect",
        &x,
        &"--mask",
        &dir.join("roi.png"),
        &"--mask-dir",
        &dir.path(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn mask_dir_matches_inputs_by_relative_path_and_reports_a_missing_mask() {
    let dir = TempDir::new("cli-mask-dir");
    let (a, a_mask) = scene(dir.path(), "in/a.png", "masks/a.png", 5);
    let (b, b_mask) = scene(dir.path(), "in/sub/b.bmp", "masks/sub/b.png", 6);
    scene(dir.path(), "in/c.png", "elsewhere/c.png", 7);
    let reference = Detector::new(DetectorConfig::default(), Backend::Reference).unwrap();
    let o = run(&[
        &"detect",
        &dir.join("in"),
        &"-r",
        &"--mask-dir",
        &dir.join("masks"),
        &"--backend",
        &"reference",
        &"--jobs",
        &"2",
    ]);
    assert_eq!(
        o.status.code(),
        Some(1),
        "c.png has no mask: {}",
        stderr(&o)
    );
    let e = stderr(&o);
    let missing = dir.join("masks").join("c.png");
    assert!(
        e.contains("c.png: mask") && e.contains(&missing.display().to_string()),
        "{e}"
    );
    assert!(e.contains("1 of 3 inputs failed"), "{e}");
    let got = lines(&o);
    assert_eq!(got.len(), 2, "{got:?}");
    assert!(got[0].0.ends_with("a.png") && got[1].0.ends_with("b.bmp"));
    assert_eq!(
        got[0].1,
        positions(&reference.detect_masked(&a, &a_mask).unwrap())
    );
    assert_eq!(
        got[1].1,
        positions(&reference.detect_masked(&b, &b_mask).unwrap())
    );
    assert_ne!(got[0].1, positions(&reference.detect(&a).unwrap()));
}

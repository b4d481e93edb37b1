//! `optcorner detect` against hostile and odd inputs: EXIF orientation,
//! broken and disguised files, degenerate sizes, non-finite float pixels,
//! byte-for-byte determinism on the GPU, and test hooks that a release build
//! ignores (`tests/gpu_recovery.rs` has the simulated lost device). The
//! reference backend is used where the GPU is not the point.

use std::io::Write;
use std::path::Path;
use std::process::{Output, Stdio};

use image::{DynamicImage, GrayImage, ImageBuffer, Luma, Rgb, Rgba};
use serde_json::Value;

mod common;
use common::cli::{
    assert_no_panic, files_under, no_adapter_skip, optcorner_bin, png_header_only, read_json,
    stderr,
};
use common::temp_dir::TempDir;

const SAMPLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/data/blocks.png");

/// Runs the binary in `dir` with extra environment variables and, if given,
/// `stdin` as its standard input.
fn run_with(dir: &Path, args: &[&str], env: &[(&str, &str)], stdin: Option<&str>) -> Output {
    let mut cmd = optcorner_bin();
    cmd.current_dir(dir)
        .args(args)
        .envs(env.iter().copied())
        .stdin(if stdin.is_some() {
            Stdio::piped()
        } else {
            Stdio::null()
        })
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    let mut child = cmd.spawn().expect("run optcorner");
    if let Some(text) = stdin {
        child
            .stdin
            .take()
            .unwrap()
            .write_all(text.as_bytes())
            .unwrap();
    }
    child.wait_with_output().expect("wait for optcorner")
}

fn run_in(dir: &Path, args: &[&str]) -> Output {
    run_with(dir, args, &[], None)
}

/// (x, y, type) of each corner in a JSON output object.
fn corners_of(v: &Value) -> Vec<(f64, f64, u64)> {
    v["corners"]
        .as_array()
        .expect("corners")
        .iter()
        .map(|c| {
            (
                c["x"].as_f64().expect("finite x"),
                c["y"].as_f64().expect("finite y"),
                c["type"].as_u64().unwrap(),
            )
        })
        .collect()
}

fn sample() -> DynamicImage {
    image::open(SAMPLE).unwrap()
}

fn encode_jpeg(img: &DynamicImage, quality: u8) -> Vec<u8> {
    let mut bytes = Vec::new();
    let encoder = image::codecs::jpeg::JpegEncoder::new_with_quality(&mut bytes, quality);
    img.write_with_encoder(encoder).unwrap();
    bytes
}

/// `jpeg` with an APP1 Exif segment right after SOI: a big-endian TIFF
/// header and IFD0 holding only Orientation (tag 0x0112, SHORT) = `value`.
fn with_exif_orientation(jpeg: &[u8], value: u16) -> Vec<u8> {
    assert_eq!(&jpeg[..2], [0xFF, 0xD8], "starts with SOI");
    let mut tiff = b"MM\0\x2a".to_vec();
    tiff.extend(8u32.to_be_bytes()); // IFD0 right after the header
    tiff.extend(1u16.to_be_bytes()); // one entry
    tiff.extend(0x0112u16.to_be_bytes()); // Orientation
    tiff.extend(3u16.to_be_bytes()); // SHORT
    tiff.extend(1u32.to_be_bytes()); // one value
    tiff.extend(value.to_be_bytes());
    tiff.extend([0, 0]); // the value field's padding
    tiff.extend(0u32.to_be_bytes()); // no next IFD
    let mut payload = b"Exif\0\0".to_vec();
    payload.extend(tiff);
    let mut out = jpeg[..2].to_vec();
    out.extend([0xFF, 0xE1]);
    out.extend((payload.len() as u16 + 2).to_be_bytes());
    out.extend(payload);
    out.extend(&jpeg[2..]);
    out
}

/// Each corner of `a` has one of `b` of the same type within `tol` px.
fn unmatched(a: &[(f64, f64, u64)], b: &[(f64, f64, u64)], tol: f64) -> Vec<(f64, f64, u64)> {
    a.iter()
        .filter(|p| {
            !b.iter()
                .any(|q| q.2 == p.2 && (q.0 - p.0).hypot(q.1 - p.1) <= tol)
        })
        .copied()
        .collect()
}

type Turn = fn(&DynamicImage) -> DynamicImage;

#[test]
fn exif_orientation_is_applied_before_detection() {
    let t = TempDir::new("exif");
    let gray = DynamicImage::ImageLuma8(sample().to_luma8()); // 320×240
    let plain = encode_jpeg(&gray, 95);
    std::fs::write(t.join("plain.jpg"), &plain).unwrap();
    // What a viewer shows for each orientation, built from the same JPEG
    // pixels (so exactly the same corners) and from the lossless original.
    let decoded = image::load_from_memory(&plain).unwrap();
    let cases: [(u16, Turn, u32, u32); 3] = [
        (6, DynamicImage::rotate90, 240, 320),
        (3, DynamicImage::rotate180, 320, 240),
        (8, DynamicImage::rotate270, 240, 320),
    ];
    let mut args = vec!["detect".to_string()];
    for (value, turn, _, _) in &cases {
        std::fs::write(
            t.join(&format!("exif{value}.jpg")),
            with_exif_orientation(&plain, *value),
        )
        .unwrap();
        turn(&decoded)
            .save(t.join(&format!("same{value}.png")))
            .unwrap();
        turn(&gray)
            .save(t.join(&format!("true{value}.png")))
            .unwrap();
        for name in ["exif", "same", "true"] {
            args.push(format!(
                "{name}{value}.{}",
                if name == "exif" { "jpg" } else { "png" }
            ));
        }
    }
    args.extend(["plain.jpg", "--out", "out", "--backend", "reference"].map(String::from));
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = run_in(&t.0, &args);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));

    let plain_out = read_json(&t.join("out/plain.json"));
    assert_eq!(
        (&plain_out["width"], &plain_out["height"]),
        (&320.into(), &240.into())
    );
    assert_eq!(plain_out["orientation"], 1);
    for (value, _, w, h) in cases {
        let exif = read_json(&t.join(&format!("out/exif{value}.json")));
        assert_eq!(exif["orientation"], value);
        assert_eq!(exif["width"], w, "orientation {value}: displayed width");
        assert_eq!(exif["height"], h, "orientation {value}: displayed height");
        let got = corners_of(&exif);
        assert!(!got.is_empty());
        // Same decoded pixels, turned: the same corners exactly.
        let same = corners_of(&read_json(&t.join(&format!("out/same{value}.json"))));
        assert_eq!(got, same, "orientation {value}");
        // Against the lossless original turned: JPEG moves them a little.
        let truth = corners_of(&read_json(&t.join(&format!("out/true{value}.json"))));
        let missing = unmatched(&truth, &got, 1.5);
        let extra = unmatched(&got, &truth, 1.5);
        assert!(
            missing.len() <= 2 && extra.len() <= 2,
            "orientation {value}: missing {missing:?}, extra {extra:?}"
        );
    }
    // Orientation 1 in the file changes nothing.
    std::fs::write(t.join("one.jpg"), with_exif_orientation(&plain, 1)).unwrap();
    let o = run_in(
        &t.0,
        &[
            "detect",
            "one.jpg",
            "--out",
            "out1",
            "--backend",
            "reference",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let one = read_json(&t.join("out1/one.json"));
    assert_eq!(corners_of(&one), corners_of(&plain_out));
}

#[test]
fn broken_and_disguised_files_fail_alone_with_their_reason() {
    let t = TempDir::new("bad");
    let png = std::fs::read(SAMPLE).unwrap();
    let jpeg = encode_jpeg(&sample(), 90);
    // A whole 1×1 GIF, written out: the GIF codec is not compiled in, the
    // CLI refuses the format.
    let gif: Vec<u8> = vec![
        0x47, 0x49, 0x46, 0x38, 0x39, 0x61, 0x01, 0x00, 0x01, 0x00, 0x80, 0x00, 0x00, 0x00, 0x00,
        0x00, 0xff, 0xff, 0xff, 0x21, 0xf9, 0x04, 0x01, 0x00, 0x00, 0x00, 0x00, 0x2c, 0x00, 0x00,
        0x00, 0x00, 0x01, 0x00, 0x01, 0x00, 0x00, 0x02, 0x02, 0x44, 0x01, 0x00, 0x3b,
    ];
    std::fs::create_dir_all(t.join("in")).unwrap();
    let bad: [(&str, Vec<u8>, &str); 9] = [
        ("empty.png", vec![], "cannot decode: the file is empty"),
        ("cut.png", png[..png.len() / 2].to_vec(), "cannot decode"),
        ("cut.jpg", jpeg[..jpeg.len() / 2].to_vec(), "truncated"),
        ("header.jpg", jpeg[..40].to_vec(), "cannot decode"),
        (
            "text.png",
            b"hello, not a picture\n".to_vec(),
            "cannot decode",
        ),
        (
            "text.jpg",
            b"hello, not a picture\n".to_vec(),
            "cannot decode",
        ),
        (
            "huge.png",
            png_header_only(100_000, 100_000),
            "too large: 100000×100000 exceeds --max-pixels 500000000",
        ),
        ("anim.gif", gif.clone(), "unsupported format: GIF"),
        ("gif.png", gif, "unsupported format: GIF"),
    ];
    let mut list = String::new();
    for (i, (name, bytes, _)) in bad.iter().enumerate() {
        std::fs::write(t.join(&format!("in/{name}")), bytes).unwrap();
        list.push_str(&format!("in/{name}\n"));
        // A good image between every bad one: the batch goes on.
        std::fs::copy(SAMPLE, t.join(&format!("in/good{i}.png"))).unwrap();
        list.push_str(&format!("in/good{i}.png\n"));
    }
    list.push_str("in/missing.png\n");
    let o = run_with(
        &t.0,
        &["detect", "-", "--out", "out", "--backend", "reference"],
        &[],
        Some(&list),
    );
    assert_no_panic(&o);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    for (name, _, reason) in &bad {
        let line = err
            .lines()
            .find(|l| l.contains(&format!("in/{name}:")))
            .unwrap_or_else(|| panic!("{name} not named: {err}"));
        assert!(line.starts_with("error: "), "{line}");
        assert!(line.contains(reason), "{name}: want {reason:?} in {line:?}");
    }
    assert!(err.contains("in/missing.png: cannot read"), "{err}");
    assert!(err.contains("10 of 19 inputs failed"), "{err}");
    let want: Vec<String> = (0..bad.len()).map(|i| format!("good{i}.json")).collect();
    assert_eq!(
        files_under(&t.join("out")),
        want,
        "only the good ones, no temporaries"
    );
    for f in &want {
        assert_eq!(corners_of(&read_json(&t.join("out").join(f))).len(), 17);
    }
}

#[test]
fn directories_in_a_stdin_list_are_walked_not_decoded() {
    let t = TempDir::new("dirs");
    // A directory with an image's name, holding an image, and an empty one.
    std::fs::create_dir_all(t.join("photo.png")).unwrap();
    std::fs::copy(SAMPLE, t.join("photo.png/inner.png")).unwrap();
    std::fs::create_dir_all(t.join("empty.jpg")).unwrap();
    std::fs::copy(SAMPLE, t.join("plain.png")).unwrap();
    let o = run_with(
        &t.0,
        &["detect", "-", "--out", "out", "--backend", "reference"],
        &[],
        Some("photo.png\nempty.jpg\nplain.png\n"),
    );
    assert_no_panic(&o);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(files_under(&t.join("out")), ["inner.json", "plain.json"]);
}

#[test]
fn degenerate_sizes_flat_images_and_alpha_give_results() {
    let t = TempDir::new("odd");
    let ramp =
        |w: u32, h: u32| GrayImage::from_fn(w, h, |x, y| Luma([((x * 37 + y * 11) % 256) as u8]));
    ramp(1, 1).save(t.join("one.png")).unwrap();
    ramp(1, 57).save(t.join("column.png")).unwrap();
    ramp(57, 1).save(t.join("row.png")).unwrap();
    ramp(2, 3).save(t.join("tiny.png")).unwrap();
    GrayImage::from_pixel(64, 48, Luma([173]))
        .save(t.join("flat.png"))
        .unwrap();
    // The sample with a varying alpha: alpha is ignored.
    let rgb = sample().to_rgb8();
    let rgba = ImageBuffer::from_fn(rgb.width(), rgb.height(), |x, y| {
        let [r, g, b] = rgb.get_pixel(x, y).0;
        Rgba([r, g, b, ((x * 3 + y * 5) % 256) as u8])
    });
    rgba.save(t.join("alpha.png")).unwrap();
    std::fs::copy(SAMPLE, t.join("opaque.png")).unwrap();
    let names = ["one", "column", "row", "tiny", "flat", "alpha", "opaque"];
    for backend in ["reference", "gpu"] {
        let out = format!("out-{backend}");
        let mut args = vec!["detect"];
        let files: Vec<String> = names.iter().map(|n| format!("{n}.png")).collect();
        args.extend(files.iter().map(String::as_str));
        args.extend(["--out", &out, "--backend", backend]);
        let o = run_in(&t.0, &args);
        if backend == "gpu" && no_adapter_skip(&o, "odd sizes on the GPU") {
            continue;
        }
        assert_no_panic(&o);
        assert_eq!(o.status.code(), Some(0), "{backend}: {}", stderr(&o));
        let json = |n: &str| read_json(&t.join(&out).join(format!("{n}.json")));
        for (n, w, h) in [
            ("one", 1, 1),
            ("column", 1, 57),
            ("row", 57, 1),
            ("tiny", 2, 3),
        ] {
            let v = json(n);
            assert_eq!((&v["width"], &v["height"]), (&w.into(), &h.into()), "{n}");
            assert!(v["corners"].is_array(), "{n}");
        }
        assert_eq!(corners_of(&json("flat")), [], "{backend}: flat image");
        let opaque = corners_of(&json("opaque"));
        assert_eq!(opaque.len(), 17);
        assert_eq!(corners_of(&json("alpha")), opaque, "{backend}: alpha");
    }
}

/// Every number in `v` (recursively) is finite, and nothing is `null`
/// (what serde writes for NaN) but an unset knob (one the table lets be
/// unset, and unset in this configuration), the counts' `max_corners`
/// where that knob is unset, and a corner angle the detector could not
/// measure.
fn assert_all_finite(v: &Value, at: &str) {
    let unset_knob = |at: &str| {
        let name = at.rsplit(".parameters.").next().unwrap_or("");
        at.contains(".parameters.")
            && optcorner::knobs::find(name).is_some_and(|k| {
                k.get(&optcorner::DetectorConfig::default()) == optcorner::KnobValue::Unset
            })
    };
    match v {
        Value::Null => assert!(
            unset_knob(at)
                || at.ends_with(".counts.max_corners")
                || at.ends_with(".opening_angle")
                || at.ends_with(".bisector"),
            "null at {at}"
        ),
        Value::Number(n) => assert!(n.as_f64().is_some_and(f64::is_finite), "{n} at {at}"),
        Value::Array(a) => a
            .iter()
            .enumerate()
            .for_each(|(i, x)| assert_all_finite(x, &format!("{at}[{i}]"))),
        Value::Object(o) => o
            .iter()
            .for_each(|(k, x)| assert_all_finite(x, &format!("{at}.{k}"))),
        _ => {}
    }
}

#[test]
fn float_tiff_with_nan_and_infinity_gives_finite_json() {
    let t = TempDir::new("nan");
    let gray = sample().to_luma8();
    let mut float =
        ImageBuffer::<Rgb<f32>, Vec<f32>>::from_fn(gray.width(), gray.height(), |x, y| {
            let v = gray.get_pixel(x, y)[0] as f32 / 255.0;
            Rgb([v, v, v])
        });
    // Scattered non-finite pixels, some inside the blocks, some on edges.
    for (i, (x, y)) in [
        (5, 5),
        (100, 60),
        (160, 120),
        (200, 30),
        (41, 210),
        (319, 239),
        (0, 0),
    ]
    .into_iter()
    .enumerate()
    {
        let bad = [f32::NAN, f32::INFINITY, f32::NEG_INFINITY][i % 3];
        float.put_pixel(x, y, Rgb([bad, bad, bad]));
    }
    // One all-NaN row and one channel-only infinity.
    for x in 0..gray.width() {
        float.put_pixel(x, 150, Rgb([f32::NAN; 3]));
    }
    float.put_pixel(250, 200, Rgb([f32::INFINITY, 0.5, 0.5]));
    let file = std::fs::File::create(t.join("float.tif")).unwrap();
    DynamicImage::ImageRgb32F(float)
        .write_with_encoder(image::codecs::tiff::TiffEncoder::new(
            std::io::BufWriter::new(file),
        ))
        .unwrap();
    // All NaN: nothing to find, nothing non-finite to write.
    let nan = ImageBuffer::<Rgb<f32>, Vec<f32>>::from_pixel(40, 30, Rgb([f32::NAN; 3]));
    let file = std::fs::File::create(t.join("allnan.tif")).unwrap();
    DynamicImage::ImageRgb32F(nan)
        .write_with_encoder(image::codecs::tiff::TiffEncoder::new(
            std::io::BufWriter::new(file),
        ))
        .unwrap();
    for backend in ["reference", "gpu"] {
        let out = format!("out-{backend}");
        for format in ["json", "jsonl"] {
            let o = run_in(
                &t.0,
                &[
                    "detect",
                    "float.tif",
                    "allnan.tif",
                    "--out",
                    &out,
                    "--format",
                    format,
                    "--backend",
                    backend,
                ],
            );
            if backend == "gpu" && no_adapter_skip(&o, "NaN TIFF on the GPU") {
                return;
            }
            assert_no_panic(&o);
            assert_eq!(o.status.code(), Some(0), "{backend}: {}", stderr(&o));
        }
        let dir = t.join(&out);
        let mut records = vec![
            read_json(&dir.join("float.json")),
            read_json(&dir.join("allnan.json")),
        ];
        let lines = std::fs::read_to_string(dir.join("corners.jsonl")).unwrap();
        records.extend(
            lines
                .lines()
                .map(|l| serde_json::from_str::<Value>(l).unwrap()),
        );
        assert_eq!(records.len(), 4);
        for (i, r) in records.iter().enumerate() {
            assert_all_finite(r, &format!("{backend} record {i}"));
        }
        assert!(
            !corners_of(&records[0]).is_empty(),
            "{backend}: the blocks are still found"
        );
        assert_eq!(corners_of(&records[1]), [], "{backend}: all-NaN image");
    }
}

/// A folder of several images of different sizes and content.
fn varied_folder(t: &TempDir) {
    std::fs::create_dir_all(t.join("in")).unwrap();
    let s = sample();
    s.save(t.join("in/a.png")).unwrap();
    s.rotate90().save(t.join("in/b.png")).unwrap();
    s.crop_imm(17, 9, 201, 143)
        .save(t.join("in/c.png"))
        .unwrap();
    let checker = GrayImage::from_fn(150, 97, |x, y| {
        Luma([if (x / 23 + y / 19) % 2 == 0 { 40 } else { 210 }])
    });
    checker.save(t.join("in/d.png")).unwrap();
    std::fs::write(t.join("in/e.jpg"), encode_jpeg(&s.fliph(), 92)).unwrap();
}

fn read_outputs(dir: &Path) -> Vec<(String, Vec<u8>)> {
    files_under(dir)
        .into_iter()
        .map(|f| {
            let bytes = std::fs::read(dir.join(&f)).unwrap();
            (f, bytes)
        })
        .collect()
}

#[test]
fn gpu_outputs_are_identical_across_runs_jobs_and_tiling() {
    let t = TempDir::new("determinism");
    varied_folder(&t);
    let run = |out: &str, extra: &[&str]| {
        let mut args = vec!["detect", "in", "--out", out, "--backend", "gpu"];
        args.extend(extra);
        run_in(&t.0, &args)
    };
    let o = run("first", &["--jobs", "1"]);
    if no_adapter_skip(&o, "GPU determinism") {
        return;
    }
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let first = read_outputs(&t.join("first"));
    assert_eq!(first.len(), 5);
    for (out, extra) in [
        ("again", &["--jobs", "1"][..]),
        ("jobs2", &["--jobs", "2"][..]),
    ] {
        let o = run(out, extra);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let other = read_outputs(&t.join(out));
        assert_eq!(other.len(), first.len());
        for ((fa, a), (fb, b)) in first.iter().zip(&other) {
            assert_eq!(fa, fb);
            assert!(a == b, "{out}/{fb} differs from first/{fa}");
        }
    }
    // Tiled: everything the same but the recorded tile size.
    let o = run("tiled", &["--jobs", "2", "--tile-size", "64"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let tiled = read_outputs(&t.join("tiled"));
    assert_eq!(tiled.len(), first.len());
    for ((fa, a), (fb, b)) in first.iter().zip(&tiled) {
        assert_eq!(fa, fb);
        let mut a: Value = serde_json::from_slice(a).unwrap();
        let mut b: Value = serde_json::from_slice(b).unwrap();
        assert_eq!(b["parameters"]["tile_size"], 64, "{fb}");
        a["parameters"].as_object_mut().unwrap().remove("tile_size");
        b["parameters"].as_object_mut().unwrap().remove("tile_size");
        assert!(
            !a["corners"].as_array().unwrap().is_empty(),
            "{fa}: something to compare"
        );
        assert!(a == b, "tiled/{fb} differs from first/{fa}");
    }
}

/// Without the `test-hooks` feature (the release build, and `cargo test`)
/// the binary ignores the hooks' variables: values that would fail an image,
/// fail the rebuild, or (empty, malformed) be a usage error change nothing.
/// `tests/gpu_recovery.rs` runs them with the feature.
#[cfg(not(feature = "test-hooks"))]
#[test]
fn without_the_test_hooks_feature_the_hooks_are_ignored() {
    let t = TempDir::new("nohooks");
    std::fs::create_dir_all(t.join("in")).unwrap();
    for i in 0..3 {
        sample().save(t.join(&format!("in/{i}.png"))).unwrap();
    }
    let o = run_in(
        &t.0,
        &["detect", "in", "--out", "plain", "--backend", "reference"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    for (k, at, rebuild) in [("fail", "0", "1"), ("empty", "", "1"), ("bad", "soon", "")] {
        let out = format!("out-{k}");
        let o = run_with(
            &t.0,
            &[
                "detect",
                "in",
                "--out",
                &out,
                "--backend",
                "reference",
                "--jobs",
                "1",
            ],
            &[
                ("OPTCORNER_TEST_FAIL_GPU_AT", at),
                ("OPTCORNER_TEST_DESTROY_DEVICE_AT", at),
                ("OPTCORNER_TEST_FAIL_GPU_REBUILD", rebuild),
            ],
            None,
        );
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(0), "AT={at:?}: {err}");
        assert!(!err.contains("simulated"), "AT={at:?}: {err}");
        assert_eq!(files_under(&t.join(&out)), ["0.json", "1.json", "2.json"]);
        for f in ["0.json", "1.json", "2.json"] {
            let got = std::fs::read(t.join(&out).join(f)).unwrap();
            let want = std::fs::read(t.join("plain").join(f)).unwrap();
            assert!(got == want, "AT={at:?} {f}: as without the variables");
        }
    }
}

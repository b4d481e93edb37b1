//! `optcorner detect` as a batch tool: directories, stdin lists, mirrored
//! outputs, bad files, formats, overlays, `--max-pixels`, parameters, and
//! Ctrl-C. The reference backend is used where the GPU is not the point.

use std::io::Write;
use std::path::Path;
use std::process::{Command, Output, Stdio};

use serde_json::Value;

mod common;
use common::cli::{
    files_under, no_adapter_skip, optcorner_bin, png_header_only, read_json, stderr,
};
use common::temp_dir::TempDir;

const SAMPLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/data/blocks.png");

fn run_in(dir: &Path, args: &[&str]) -> Output {
    optcorner_bin()
        .current_dir(dir)
        .args(args)
        .output()
        .expect("run optcorner")
}

fn put_sample(path: &Path) {
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::copy(SAMPLE, path).unwrap();
}

/// (x, y, type) of each corner in a JSON output object.
fn corners_of(v: &Value) -> Vec<(f32, f32, u64)> {
    v["corners"]
        .as_array()
        .expect("corners")
        .iter()
        .map(|c| {
            (
                c["x"].as_f64().unwrap() as f32,
                c["y"].as_f64().unwrap() as f32,
                c["type"].as_u64().unwrap(),
            )
        })
        .collect()
}

/// A folder with nested subfolders, duplicate stems and bad files.
fn messy_tree(t: &TempDir) {
    put_sample(&t.join("in/a/x.png"));
    put_sample(&t.join("in/b/x.png"));
    put_sample(&t.join("in/b/deep/y.PNG"));
    put_sample(&t.join("in/top.png"));
    let bytes = std::fs::read(SAMPLE).unwrap();
    std::fs::write(t.join("in/a/corrupt.png"), &bytes[..bytes.len() / 2]).unwrap();
    std::fs::write(t.join("in/b/zero.png"), b"").unwrap();
    std::fs::write(t.join("in/b/deep/notes.jpg"), "not a JPEG at all\n").unwrap();
    std::fs::write(t.join("in/readme.txt"), "ignored: not an image name\n").unwrap();
}

#[test]
fn recursive_batch_mirrors_paths_and_skips_bad_files() {
    let t = TempDir::new("tree");
    messy_tree(&t);
    let o = run_in(
        &t.0,
        &[
            "detect",
            "in",
            "--recursive",
            "--out",
            "out",
            "--backend",
            "reference",
        ],
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    for bad in ["corrupt.png", "zero.png", "notes.jpg"] {
        assert!(err.contains(bad), "{bad} not named: {err}");
    }
    assert!(!err.contains("readme.txt"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(err.contains("3 of 7 inputs failed"), "{err}");
    assert_eq!(
        files_under(&t.join("out")),
        ["a/x.json", "b/deep/y.json", "b/x.json", "top.json"],
        "outputs at mirrored paths, nothing else (no temporaries)"
    );
    let expected = corners_of(&read_json(&t.join("out/top.json")));
    assert_eq!(expected.len(), 17);
    for (rel, image) in [("a/x.json", "in/a/x.png"), ("b/x.json", "in/b/x.png")] {
        let v = read_json(&t.join("out").join(rel));
        assert_eq!(v["image"], image);
        assert_eq!(corners_of(&v), expected);
    }

    // Without --recursive only the directory's own files.
    let o = run_in(
        &t.0,
        &["detect", "in", "--out", "flat", "--backend", "reference"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(files_under(&t.join("flat")), ["top.json"]);
}

#[test]
fn same_names_given_as_files_are_numbered_not_overwritten() {
    let t = TempDir::new("dupes");
    put_sample(&t.join("p/x.png"));
    put_sample(&t.join("q/x.png"));
    let o = run_in(
        &t.0,
        &[
            "detect",
            "p/x.png",
            "q/x.png",
            "--out",
            "out",
            "--backend",
            "reference",
            "-q",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(stderr(&o), "", "--quiet prints nothing without errors");
    assert_eq!(files_under(&t.join("out")), ["x-2.json", "x.json"]);
    assert_eq!(read_json(&t.join("out/x.json"))["image"], "p/x.png");
    assert_eq!(read_json(&t.join("out/x-2.json"))["image"], "q/x.png");
}

#[test]
fn json_and_csv_agree() {
    let t = TempDir::new("csv");
    put_sample(&t.join("in/s.png"));
    for format in ["json", "csv"] {
        let o = run_in(
            &t.0,
            &[
                "detect",
                "in",
                "--out",
                "out",
                "--format",
                format,
                "--backend",
                "reference",
            ],
        );
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    }
    let json = read_json(&t.join("out/s.json"));
    let csv = std::fs::read_to_string(t.join("out/s.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("x,y,response,type"));
    let rows: Vec<(f32, f32, f32, u64)> = lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            assert_eq!(f.len(), 4, "{l}");
            (
                f[0].parse().unwrap(),
                f[1].parse().unwrap(),
                f[2].parse().unwrap(),
                f[3].parse().unwrap(),
            )
        })
        .collect();
    let from_json: Vec<(f32, f32, f32, u64)> = json["corners"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            (
                c["x"].as_f64().unwrap() as f32,
                c["y"].as_f64().unwrap() as f32,
                c["response"].as_f64().unwrap() as f32,
                c["type"].as_u64().unwrap(),
            )
        })
        .collect();
    assert_eq!(rows.len(), 17);
    assert_eq!(rows, from_json);
}

/// Three distinct images: the sample, flipped, and shifted.
fn three_images(t: &TempDir) -> Vec<String> {
    let base = image::open(SAMPLE).unwrap().to_luma8();
    let flipped = image::imageops::flip_horizontal(&base);
    let shifted = image::GrayImage::from_fn(320, 240, |x, y| {
        *base.get_pixel(x.saturating_sub(7), y.saturating_sub(5))
    });
    let names = ["c.png", "a.png", "b.png"];
    base.save(t.join(names[0])).unwrap();
    flipped.save(t.join(names[1])).unwrap();
    shifted.save(t.join(names[2])).unwrap();
    names.iter().map(|s| s.to_string()).collect()
}

#[test]
fn jsonl_on_stdout_has_one_line_per_good_input_in_input_order() {
    let t = TempDir::new("jsonl");
    let names = three_images(&t);
    std::fs::write(t.join("bad.png"), "nope").unwrap();
    let o = run_in(
        &t.0,
        &[
            "detect",
            &names[0],
            "bad.png",
            &names[1],
            &names[2],
            "--out",
            "-",
            "--format",
            "jsonl",
            "--backend",
            "reference",
            "--jobs",
            "3",
        ],
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("bad.png"), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    let lines: Vec<Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).expect("each line is JSON"))
        .collect();
    let images: Vec<&str> = lines.iter().map(|v| v["image"].as_str().unwrap()).collect();
    assert_eq!(images, names, "input order");
    assert!(lines.iter().all(|v| corners_of(v).len() > 10));
    assert!(lines[0]["parameters"].is_object());

    // With --out DIR: DIR/corners.jsonl, the same lines.
    let o = run_in(
        &t.0,
        &[
            "detect",
            &names[0],
            "bad.png",
            &names[1],
            &names[2],
            "--out",
            "out",
            "--format",
            "jsonl",
            "--backend",
            "reference",
        ],
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert_eq!(files_under(&t.join("out")), ["corners.jsonl"]);
    assert_eq!(
        std::fs::read_to_string(t.join("out/corners.jsonl")).unwrap(),
        text
    );
}

#[test]
fn dash_reads_paths_from_stdin() {
    let t = TempDir::new("stdin");
    let names = three_images(&t);
    let mut child = optcorner_bin()
        .current_dir(&t.0)
        .args(["detect", "-", "--out", "out", "--backend", "reference"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let list = format!("{}\n{}\r\n\n{}\n", names[0], names[1], names[2]);
    child
        .stdin
        .take()
        .unwrap()
        .write_all(list.as_bytes())
        .unwrap();
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(files_under(&t.join("out")), ["a.json", "b.json", "c.json"]);
}

#[test]
fn overlays_have_the_input_dimensions() {
    let t = TempDir::new("overlay");
    put_sample(&t.join("in/sub/s.png"));
    let o = run_in(
        &t.0,
        &[
            "detect",
            "in",
            "-r",
            "--out",
            "out",
            "--overlay",
            "--backend",
            "reference",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(
        files_under(&t.join("out")),
        ["sub/s.json", "sub/s.overlay.png"]
    );
    let overlay = image::open(t.join("out/sub/s.overlay.png"))
        .unwrap()
        .to_rgb8();
    assert_eq!(overlay.dimensions(), (320, 240));
    // The sample is grey; markers add colour at the corners.
    let v = read_json(&t.join("out/sub/s.json"));
    for (x, y, _) in corners_of(&v) {
        let p = overlay.get_pixel(x.round() as u32 + 4, y.round() as u32);
        assert!(
            p[0] != p[1] || p[1] != p[2],
            "no marker at ({x}, {y}): {p:?}"
        );
    }
    // A rerun into the input folder does not read its own overlays back.
    let o = run_in(
        &t.0,
        &[
            "detect",
            "out",
            "-r",
            "--out",
            "again",
            "--backend",
            "reference",
        ],
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o)); // no images there
    assert!(stderr(&o).contains("no image files"), "{}", stderr(&o));
}

#[test]
fn sixteen_bit_gives_the_8_bit_corners() {
    let t = TempDir::new("16bit");
    let gray = image::open(SAMPLE).unwrap().to_luma8();
    // ×257 plus a sub-grey-level dither: the same picture at 16 bits.
    let wide = image::ImageBuffer::<image::Luma<u16>, Vec<u16>>::from_fn(320, 240, |x, y| {
        let v = gray.get_pixel(x, y)[0] as u16 * 257;
        image::Luma([v.saturating_add(((x * 7 + y * 13) % 97) as u16)])
    });
    wide.save(t.join("wide.png")).unwrap();
    put_sample(&t.join("base.png"));
    let o = run_in(
        &t.0,
        &[
            "detect",
            "base.png",
            "wide.png",
            "--out",
            "out",
            "--backend",
            "reference",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let base = corners_of(&read_json(&t.join("out/base.json")));
    let wide = corners_of(&read_json(&t.join("out/wide.json")));
    // By whole-pixel position: sub-pixel ones move a little between the two.
    let sorted = |mut v: Vec<(f32, f32, u64)>| {
        v.sort_by_key(|c| (c.1.round() as i64, c.0.round() as i64));
        v
    };
    // Quantisation moves sub-pixel positions by a few hundredths at most.
    let (wide, base) = (sorted(wide), sorted(base));
    assert_eq!(wide.len(), base.len());
    for (w, b) in wide.iter().zip(&base) {
        assert_eq!(w.2, b.2, "type: 16-bit {w:?}, 8-bit {b:?}");
        assert!(
            (w.0 - b.0).abs() <= 0.05 && (w.1 - b.1).abs() <= 0.05,
            "16-bit {w:?}, 8-bit {b:?}"
        );
    }
}

#[test]
fn max_pixels_refuses_from_the_header() {
    let t = TempDir::new("huge");
    std::fs::write(t.join("huge.png"), png_header_only(100_000, 80_000)).unwrap();
    put_sample(&t.join("ok.png"));
    let o = run_in(
        &t.0,
        &[
            "detect",
            "huge.png",
            "ok.png",
            "--out",
            "out",
            "--backend",
            "reference",
        ],
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("huge.png: too large: 100000×80000 exceeds --max-pixels 500000000"),
        "{}",
        stderr(&o)
    );
    assert_eq!(files_under(&t.join("out")), ["ok.json"]);

    let o = run_in(
        &t.0,
        &[
            "detect",
            "ok.png",
            "--out",
            "small",
            "--max-pixels",
            "76799",
            "--backend",
            "reference",
        ],
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("too large: 320×240 exceeds --max-pixels 76799"),
        "{}",
        stderr(&o)
    );
}

fn parameters_for(extra: &[&str]) -> Value {
    let t = TempDir::new("params");
    let mut args = vec![
        "detect",
        SAMPLE,
        "--out",
        "-",
        "--format",
        "jsonl",
        "--backend",
        "reference",
    ];
    args.extend(extra);
    let o = run_in(&t.0, &args);
    assert_eq!(o.status.code(), Some(0), "{extra:?}: {}", stderr(&o));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    v["parameters"].clone()
}

#[test]
fn parameter_flags_change_the_recorded_parameters() {
    let d = optcorner::DetectorConfig::default();
    let p = parameters_for(&[]);
    let expected = serde_json::json!({
        "half_size": d.half_size, "z": d.z, "cone_reference": "paper",
        "zero_mean": d.zero_mean, "threshold_relative": d.threshold_relative,
        "threshold_absolute": d.threshold_absolute,
        "canny": {"sigma": d.canny.sigma, "low_threshold": d.canny.low_threshold,
                  "high_threshold": d.canny.high_threshold},
        "edge_radius": d.edge_radius, "angle_tolerance_degrees": d.angle_tolerance_degrees,
        "nms_radius": d.nms_radius, "border_margin": d.border_margin,
        "refine_radius": d.refine_radius, "max_corners": null, "tile_size": null,
    });
    assert_eq!(p, expected);

    let p = parameters_for(&[
        "--half-size",
        "3",
        "--z",
        "0.3",
        "--cone-reference",
        "symmetric",
        "--zero-mean",
        "false",
        "--threshold-rel",
        "0.4",
        "--threshold-abs",
        "5",
        "--canny-sigma",
        "1.5",
        "--canny-low",
        "3",
        "--canny-high",
        "9",
        "--edge-radius",
        "1",
        "--angle-tolerance",
        "15",
        "--nms-radius",
        "2",
        "--border-margin",
        "5",
        "--refine-radius",
        "3",
        "--max-corners",
        "7",
        "--tile-size",
        "64",
    ]);
    let expected = serde_json::json!({
        "half_size": 3, "z": 0.3, "cone_reference": "symmetric", "zero_mean": false,
        "threshold_relative": 0.4, "threshold_absolute": 5.0,
        "canny": {"sigma": 1.5, "low_threshold": 3.0, "high_threshold": 9.0},
        "edge_radius": 1, "angle_tolerance_degrees": 15.0, "nms_radius": 2,
        "border_margin": 5, "refine_radius": 3, "max_corners": 7, "tile_size": 64,
    });
    assert_eq!(p, expected);

    // The paper preset, with one flag overriding it.
    let paper = optcorner::DetectorConfig::paper();
    let p = parameters_for(&["--preset", "paper", "--nms-radius", "1"]);
    assert_eq!(p["zero_mean"], paper.zero_mean);
    assert_eq!(p["edge_radius"], paper.edge_radius);
    assert_eq!(p["border_margin"], paper.border_margin);
    assert_eq!(p["nms_radius"], 1);
}

#[test]
fn gpu_batch_matches_reference() {
    let t = TempDir::new("gpu");
    three_images(&t);
    let o = run_in(
        &t.0,
        &[
            "detect",
            ".",
            "--out",
            "gpu",
            "--backend",
            "gpu",
            "--jobs",
            "2",
        ],
    );
    if no_adapter_skip(&o, "GPU batch") {
        return;
    }
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stderr(&o).contains("GPU detect"), "summary: {}", stderr(&o));
    let o = run_in(
        &t.0,
        &["detect", ".", "--out", "ref", "--backend", "reference"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    for name in ["a.json", "b.json", "c.json"] {
        let sorted = |dir: &str| {
            let mut v = corners_of(&read_json(&t.join(dir).join(name)));
            v.sort_by(|a, b| a.partial_cmp(b).unwrap());
            v
        };
        let (gpu, reference) = (sorted("gpu"), sorted("ref"));
        assert_eq!(gpu.len(), reference.len(), "{name}");
        for (g, r) in gpu.iter().zip(&reference) {
            assert_eq!(g.2, r.2, "{name}: type");
            // Sub-pixel positions: f32 on the GPU against f64.
            assert!(
                (g.0 - r.0).abs() <= 1e-3 && (g.1 - r.1).abs() <= 1e-3,
                "{name}: GPU {g:?}, reference {r:?}"
            );
        }
    }
}

/// SIGINT mid-batch: finished outputs kept and valid, no temporaries, exit 1.
#[cfg(unix)]
#[test]
fn interrupt_stops_cleanly_between_images() {
    let t = TempDir::new("sigint");
    for i in 0..200 {
        put_sample(&t.join(&format!("in/{i:03}.png")));
    }
    let child = optcorner_bin()
        .current_dir(&t.0)
        .args([
            "detect",
            "in",
            "--out",
            "out",
            "--backend",
            "reference",
            "--jobs",
            "1",
        ])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait for the first output, then interrupt.
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(60);
    while !t.join("out/000.json").exists() && std::time::Instant::now() < deadline {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("interrupted"), "{}", stderr(&o));
    let files = files_under(&t.join("out"));
    assert!(
        !files.is_empty() && files.len() < 200,
        "{} outputs",
        files.len()
    );
    for f in &files {
        assert!(f.ends_with(".json") && !f.starts_with('.'), "{f}");
        assert_eq!(
            corners_of(&read_json(&t.join("out").join(f))).len(),
            17,
            "{f}"
        );
    }
}

/// The top-level field names in a `{:?}` of a struct (`Name { a: .., b: .. }`).
fn debug_field_names(debug: &str) -> Vec<String> {
    let inner = &debug[debug.find('{').unwrap() + 1..debug.rfind('}').unwrap()];
    let (mut depth, mut names, mut current) = (0i32, Vec::new(), String::new());
    let mut in_name = true;
    for ch in inner.chars() {
        match ch {
            '{' | '(' | '[' => depth += 1,
            '}' | ')' | ']' => depth -= 1,
            ':' if depth == 0 && in_name => {
                names.push(current.trim().to_string());
                current.clear();
                in_name = false;
            }
            ',' if depth == 0 => in_name = true,
            c if depth == 0 && in_name => current.push(c),
            _ => {}
        }
    }
    names.sort();
    names
}

#[test]
fn parameters_name_every_detector_config_field() {
    let p = parameters_for(&[]);
    let mut keys: Vec<String> = p.as_object().unwrap().keys().cloned().collect();
    keys.sort();
    let fields = debug_field_names(&format!("{:?}", optcorner::DetectorConfig::default()));
    assert_eq!(
        keys, fields,
        "\"parameters\" must list every DetectorConfig field"
    );
    let mut canny: Vec<String> = p["canny"].as_object().unwrap().keys().cloned().collect();
    canny.sort();
    let fields = debug_field_names(&format!("{:?}", optcorner::CannyConfig::default()));
    assert_eq!(canny, fields);
}

//! The `optcorner` binary end to end: masks against the paper's figures,
//! detection on the sample image with both backends, batch error handling and
//! exit codes.

use std::path::Path;
use std::process::Output;

mod common;
use common::cli::{no_adapter_skip, optcorner_bin, stderr};
use common::temp_dir::TempDir;
use optcorner::reference::{decode::decode, reduce_max::max_response, ReferenceDetector};
use optcorner::{AsGrayInput, DetectorConfig};

const SAMPLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/data/blocks.png");

/// Fig. 5 of the paper (Type-1 mask × 20, truncated), top row first.
const FIG_5: &str = "\
-6 -11 -11 -6 0 4 7 7 4
-11 -18 -18 -11 0 8 13 13 8
-11 -18 -18 -11 0 10 17 17 10
-6 -11 -11 -6 0 12 19 19 12
0 0 0 0 0 12 20 20 12
-6 -11 -11 -6 0 -6 -11 -11 -6
-11 -18 -18 -11 0 -11 -18 -18 -11
-11 -18 -18 -11 0 -11 -18 -18 -11
-6 -11 -11 -6 0 -6 -11 -11 -6
";

/// Fig. 2 of the paper (symmetric 60° model mask × 10, truncated).
const FIG_2: &str = "\
-3 -5 -5 -3 0 -3 -5 -5 -3
-5 -9 -9 -5 0 -5 -9 -9 -5
-5 -9 -9 -5 0 -5 -9 8 5
-3 -5 -5 -3 0 6 9 9 6
0 0 0 0 0 6 10 10 6
-3 -5 -5 -3 0 6 9 9 6
-5 -9 -9 -5 0 -5 -9 8 5
-5 -9 -9 -5 0 -5 -9 -9 -5
-3 -5 -5 -3 0 -3 -5 -5 -3
";

fn run(args: &[&str]) -> Output {
    optcorner_bin().args(args).output().expect("run optcorner")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

#[derive(Debug, Clone, PartialEq)]
struct JsonCorner {
    x: f64,
    y: f64,
    response: f64,
    kind: u64,
    name: String,
}

/// Parses an output file, checking the schema, and returns its corners.
fn read_output(path: &Path, image: &str) -> Vec<JsonCorner> {
    let text = std::fs::read_to_string(path).expect("read output JSON");
    let v: serde_json::Value = serde_json::from_str(&text).expect("output is JSON");
    let obj = v.as_object().expect("top level is an object");
    let mut keys: Vec<&str> = obj.keys().map(|k| k.as_str()).collect();
    keys.sort();
    assert_eq!(
        keys,
        [
            "corners",
            "counts",
            "height",
            "image",
            "orientation",
            "parameters",
            "width"
        ]
    );
    let counts = &v["counts"];
    let count = |key: &str| counts[key].as_u64().expect("counts are whole numbers");
    assert_eq!(
        count("listed"),
        v["corners"].as_array().unwrap().len() as u64
    );
    assert!(count("passed") >= count("spaced") && count("spaced") >= count("spread"));
    assert!(count("spread") >= count("listed"));
    assert_eq!(counts["max_corners"], v["parameters"]["max_corners"]);
    let cut = counts["max_corners"]
        .as_u64()
        .is_some_and(|n| count("spread") > n);
    assert_eq!(counts["limit"], if cut { "max_corners" } else { "passed" });
    assert_eq!(v["image"], image);
    assert_eq!(v["orientation"], 1, "a PNG without EXIF: no transform");
    assert_eq!(v["width"], 320);
    assert_eq!(v["height"], 240);
    v["corners"]
        .as_array()
        .expect("corners is an array")
        .iter()
        .map(|c| {
            let mut keys: Vec<&str> = c.as_object().unwrap().keys().map(|k| k.as_str()).collect();
            keys.sort();
            assert_eq!(
                keys,
                [
                    "bisector",
                    "opening_angle",
                    "response",
                    "type",
                    "type_name",
                    "x",
                    "y"
                ]
            );
            let kind = c["type"].as_u64().expect("type is an integer");
            assert!((1..=12).contains(&kind), "type {kind}");
            JsonCorner {
                x: c["x"].as_f64().expect("x is a number"),
                y: c["y"].as_f64().expect("y is a number"),
                response: c["response"].as_f64().expect("response is a number"),
                kind,
                name: c["type_name"].as_str().expect("type_name").to_string(),
            }
        })
        .collect()
}

fn detect_sample(backend: &str, dir: &TempDir) -> Output {
    detect_sample_with(backend, dir, &[])
}

fn detect_sample_with(backend: &str, dir: &TempDir, more: &[&str]) -> Output {
    let out = dir.path().join("out");
    let mut args = vec![
        "detect",
        SAMPLE,
        "--out",
        out.to_str().unwrap(),
        "--format",
        "json",
        "--backend",
        backend,
    ];
    args.extend_from_slice(more);
    run(&args)
}

/// Each image's `"counts"` say how many corners passed, what each last cut
/// kept and what ended the list: with `--max-corners 5` the cap, and the
/// relative threshold then 0.01 (unset: "auto"); without it every corner
/// that passed, at 0.3.
#[test]
fn counts_say_what_ended_the_list() {
    let dir = TempDir::new("counts");
    let o = detect_sample_with("reference", &dir, &["--max-corners", "5"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let path = dir.path().join("out/blocks.json");
    assert_eq!(read_output(&path, SAMPLE).len(), 5);
    let v = common::cli::read_json(&path);
    assert_eq!(v["counts"]["limit"], "max_corners");
    assert_eq!(v["counts"]["threshold_relative"], 0.01);
    assert_eq!(
        v["parameters"]["threshold_relative"],
        serde_json::Value::Null
    );
    let dir = TempDir::new("counts-all");
    let o = detect_sample_with("reference", &dir, &["--threshold-relative", "0.3"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let path = dir.path().join("out/blocks.json");
    read_output(&path, SAMPLE);
    let v = common::cli::read_json(&path);
    assert_eq!(v["counts"]["limit"], "passed");
    assert_eq!(v["counts"]["threshold_relative"], 0.3);
}

/// The vertices of the polygons drawn in `examples/data/blocks.png`, in
/// pixel-centre coordinates.
const VERTICES: [(f64, f64); 17] = [
    (29.5, 29.5),
    (109.5, 29.5),
    (109.5, 89.5),
    (29.5, 89.5),
    (199.5, 24.5),
    (289.5, 24.5),
    (289.5, 79.5),
    (199.5, 79.5),
    (39.5, 209.5),
    (139.5, 209.5),
    (89.5, 124.5),
    (179.5, 114.5),
    (214.5, 114.5),
    (214.5, 179.5),
    (289.5, 179.5),
    (289.5, 214.5),
    (179.5, 214.5),
];

fn check_at_vertices(corners: &[JsonCorner]) {
    assert!(!corners.is_empty(), "no corners found on the sample");
    for c in corners {
        let d = VERTICES
            .iter()
            .map(|(x, y)| ((x - c.x).powi(2) + (y - c.y).powi(2)).sqrt())
            .fold(f64::INFINITY, f64::min);
        // Acute corners (the triangle) sit a few pixels inside the apex.
        assert!(d <= 4.0, "corner {c:?} is {d:.1} px from every vertex");
    }
    let found = VERTICES
        .iter()
        .filter(|(x, y)| {
            corners
                .iter()
                .any(|c| ((x - c.x).powi(2) + (y - c.y).powi(2)).sqrt() <= 4.0)
        })
        .count();
    // All 17 at the time of writing; leave some room for tuning.
    assert!(
        found >= 13,
        "only {found} of 17 vertices found: {corners:?}"
    );
    for w in corners.windows(2) {
        assert!(w[0].response >= w[1].response, "strongest first");
    }
}

#[test]
fn masks_type_1_scale_20_is_fig_5() {
    let o = run(&["masks", "--size", "9", "--type", "1", "--scale", "20"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(stdout(&o), FIG_5);
}

#[test]
fn masks_symmetric_60_scale_10_is_fig_2() {
    let o = run(&["masks", "--size", "9", "--symmetric", "60", "--scale", "10"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(stdout(&o), FIG_2);
}

#[test]
fn masks_without_scale_prints_floats_matching_fig_5() {
    let o = run(&["masks", "--type", "1"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let floats: Vec<Vec<f64>> = stdout(&o)
        .lines()
        .map(|l| l.split(' ').map(|v| v.parse().unwrap()).collect())
        .collect();
    let expected: Vec<Vec<f64>> = FIG_5
        .lines()
        .map(|l| l.split(' ').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(floats.len(), 9);
    for (row, want) in floats.iter().zip(&expected) {
        assert_eq!(row.len(), 9);
        for (g, w) in row.iter().zip(want) {
            assert_eq!((g * 20.0).trunc(), *w, "row {row:?}");
        }
    }
}

#[test]
fn masks_all_prints_twelve_headed_masks() {
    let o = run(&["masks", "--all", "--scale", "20"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = stdout(&o);
    let blocks: Vec<&str> = text.split("\n\n").collect();
    assert_eq!(blocks.len(), 12, "{text}");
    for (k, block) in blocks.iter().enumerate() {
        let mut lines = block.lines();
        let head = lines.next().unwrap();
        let t = optcorner::CornerType::from_number(k as u32 + 1).unwrap();
        assert_eq!(head, format!("type {} {}", k + 1, t.name()));
        let rows: Vec<&str> = lines.collect();
        assert_eq!(rows.len(), 9, "{block}");
        if k == 0 {
            assert_eq!(rows.join("\n") + "\n", FIG_5);
        }
    }
}

#[test]
fn usage_errors_exit_2() {
    let dir = TempDir::new("usage");
    let out = dir.path().join("out");
    let out = out.to_str().unwrap();
    for args in [
        vec!["detect", SAMPLE, "--out", out, "--format", "xml"],
        // No input at all (`detect SAMPLE` alone is fine: stdout).
        vec!["detect"],
        vec!["detect", "--out", out],
        vec!["detect", SAMPLE, "--out", out, "--threshold-rel", "1.5"],
        vec!["detect", SAMPLE, "--out", out, "--backend", "cuda"],
        vec!["masks", "--size", "8", "--type", "1"],
        vec!["masks", "--size", "1", "--type", "1"],
        vec!["masks", "--type", "13"],
        vec!["masks", "--type", "1", "--symmetric", "60"],
        vec!["masks", "--type", "1", "--all"],
        // Overlays are files: they need --out DIR, on stdout or not.
        vec!["detect", SAMPLE, "--overlay"],
        vec!["detect", SAMPLE, "--out", "-", "--overlay"],
        vec![
            "detect",
            SAMPLE,
            "--out",
            "-",
            "--format",
            "jsonl",
            "--overlay",
        ],
        // One JSON document on stdout, but two images.
        vec!["detect", SAMPLE, SAMPLE, "--format", "json"],
        vec!["detect", SAMPLE, "--out", out, "--jobs", "0"],
        vec!["detect", SAMPLE, "--out", out, "--max-pixels", "0"],
        vec!["detect", SAMPLE, "--out", out, "--zero-mean", "maybe"],
        vec!["detect", SAMPLE, "--out", out, "--cone-reference", "left"],
        vec![
            "detect", SAMPLE, "--out", out, "--format", "csv", "-q", "-v",
        ],
        vec!["frobnicate"],
    ] {
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains("error"), "{args:?}: {}", stderr(&o));
        assert_eq!(stdout(&o), "", "{args:?}: usage errors print no results");
    }
    assert!(!Path::new(out).exists(), "usage errors write nothing");
}

/// The conflicts that remain on standard output say why, and what to do.
#[test]
fn stdout_conflicts_say_why() {
    let o = run(&["detect", SAMPLE, "--overlay"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("'--overlay'") && err.contains("needs '--out DIR'"),
        "{err}"
    );
    let o = run(&["detect", SAMPLE, SAMPLE, "--format", "json"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let err = stderr(&o);
    for needle in [
        "one JSON document per image",
        "2 images",
        "'--format jsonl'",
        "'--out DIR'",
    ] {
        assert!(err.contains(needle), "lacks {needle}: {err}");
    }
}

/// Values `DetectorConfig::validate` rejects are usage errors naming the flag.
#[test]
fn invalid_detector_settings_exit_2_naming_the_flag() {
    let dir = TempDir::new("validate");
    let out = dir.path().join("out");
    let out = out.to_str().unwrap();
    for (extra, flag) in [
        (vec!["--half-size", "40"], "--half-size"),
        (vec!["--half-size", "0"], "--half-size"),
        (vec!["--z", "0"], "--z"),
        (vec!["--canny-sigma", "20"], "--canny-sigma"),
        (
            vec!["--canny-low", "20", "--canny-high", "10"],
            "--canny-low",
        ),
        (vec!["--canny-high", "1"], "--canny-high"),
        (vec!["--edge-radius", "99"], "--edge-radius"),
        (vec!["--nms-radius", "99"], "--nms-radius"),
        (vec!["--angle-tolerance", "95"], "--angle-tolerance"),
        (vec!["--tile-size", "8"], "--tile-size"),
    ] {
        let mut args = vec!["detect", SAMPLE, "--out", out, "--backend", "reference"];
        args.extend(&extra);
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains("error"), "{args:?}: {}", stderr(&o));
        assert!(
            stderr(&o).contains(flag),
            "{args:?} should name {flag}: {}",
            stderr(&o)
        );
    }
    assert!(!Path::new(out).exists(), "usage errors write nothing");
}

/// A negative number after a flag is its value: accepted where the range
/// allows it, refused with the range's own message where not, never clap's
/// "unexpected argument".
#[test]
fn negative_numbers_are_values() {
    let o = run(&[
        "detect",
        SAMPLE,
        "--threshold-absolute",
        "-1",
        "--backend",
        "reference",
        "-q",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("\"threshold_absolute\":-1.0"),
        "{}",
        stdout(&o)
    );
    for (args, message) in [
        (
            vec!["detect", SAMPLE, "--canny-low", "-1"],
            "must be a number ≥ 0",
        ),
        (
            vec!["detect", SAMPLE, "--threshold-relative", "-0.5"],
            "must be a number in [0, 1]",
        ),
        (
            vec!["detect", SAMPLE, "--jobs", "0"],
            "must be a whole number in 1..=1024, got 0",
        ),
        (
            vec!["detect", SAMPLE, "--jobs", "-3"],
            "must be a whole number in 1..=1024, got -3",
        ),
        (
            vec!["detect", SAMPLE, "--max-pixels", "-1"],
            "must be a whole number ≥ 1, got -1",
        ),
        (
            vec!["masks", "--type", "-1"],
            "must be a whole number in 1..=12, got -1",
        ),
        (vec!["masks", "--symmetric", "-30"], "between 0 and 180"),
    ] {
        let o = run(&args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(message), "{args:?}: {err}");
        assert!(!err.contains("unexpected argument"), "{args:?}: {err}");
    }
    // A negative scale prints the mask negated.
    let o = run(&["masks", "--type", "1", "--scale", "-20"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).starts_with("6 11 11 6 0 -4"), "{}", stdout(&o));
}

/// A file or folder a flag names that cannot be used stops the run before
/// any image, as a usage error (2), naming it; nothing is written.
#[test]
fn unusable_files_named_by_flags_exit_2() {
    let dir = TempDir::new("flag-files");
    let missing = dir.path().join("missing.json");
    let missing_mask = dir.path().join("missing-mask.png");
    let a_file = dir.path().join("a-file");
    std::fs::write(&a_file, "x").unwrap();
    for (flag, path) in [
        ("--config", &missing),
        ("--mask", &missing_mask),
        ("--out", &a_file),
    ] {
        let name = path.file_name().unwrap().to_str().unwrap();
        let o = run(&[
            "detect",
            SAMPLE,
            flag,
            path.to_str().unwrap(),
            "--backend",
            "reference",
        ]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{flag}: {err}");
        assert!(err.contains(name), "{flag}: {err}");
        assert_eq!(stdout(&o), "", "{flag}");
    }
    assert_eq!(std::fs::read_to_string(&a_file).unwrap(), "x");
}

/// One bad input: its error and the summary, nothing else, and no rates
/// of nothing.
#[test]
fn a_lone_failure_prints_its_reason_and_a_short_summary() {
    let dir = TempDir::new("lone-failure");
    let missing = dir.path().join("nowhere.png");
    let o = run(&[
        "detect",
        missing.to_str().unwrap(),
        "--backend",
        "reference",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 2, "{err}");
    assert!(lines[0].starts_with("error: ") && lines[0].contains("nowhere.png: cannot read"));
    assert!(
        lines[1].starts_with("0 images, 1 of 1 inputs failed in "),
        "{err}"
    );
    assert!(!err.contains("images/s"), "{err}");
}

/// README.md's configuration table is `optcorner knobs`, verbatim.
#[test]
fn readme_quotes_the_knob_table() {
    let o = run(&["knobs"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let table = stdout(&o);
    assert_eq!(
        table.lines().count(),
        optcorner::knobs::KNOBS.len() + 2,
        "{table}"
    );
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    assert!(
        readme.contains(&table),
        "README.md's knob table differs from `optcorner knobs`:\n{table}"
    );
}

#[test]
fn help_shows_defaults() {
    let o = run(&["detect", "--help"]);
    assert_eq!(o.status.code(), Some(0));
    let text = stdout(&o);
    for needle in [
        "--out",
        "--format",
        "[default: jsonl on stdout, json with --out DIR]",
        "optcorner detect photo.png",
        "[default: gpu]",
        "--max-corners",
        "--recursive",
        "--overlay",
        "--jobs",
        "[default: 500000000]",
        "0.2126 R + 0.7152 G + 0.0722 B",
        "types 9-12 ring",
    ] {
        assert!(
            text.contains(needle),
            "detect --help lacks {needle}:\n{text}"
        );
    }
    // Every knob's default and the paper preset's, as README.md's
    // configuration table documents them (spelled as the flags take them):
    // literals, not the library's values, so a changed default fails here
    // until the README and this table change with it.
    let documented: [(&str, &str, &str); 27] = [
        ("--half-size", "2", "4"),
        ("--z", "0.2", "0.2"),
        ("--cone-reference", "symmetric", "paper"),
        ("--zero-mean", "true", "false"),
        ("--threshold-relative", "auto", "0.5"),
        ("--threshold-absolute", "0", "0"),
        ("--canny-sigma", "1", "1"),
        ("--canny-thresholds", "adaptive", "absolute"),
        ("--canny-low", "adaptive", "4"),
        ("--canny-high", "adaptive", "10"),
        ("--canny-noise-multiple", "5", "none (absolute)"),
        ("--canny-contrast-fraction", "0.2", "none (absolute)"),
        ("--canny-low-ratio", "0.4", "none (absolute)"),
        ("--edge-radius", "2", "0"),
        ("--angle-tolerance-degrees", "10", "10"),
        ("--edge-gate", "false", "true"),
        ("--angle-gate", "false", "true"),
        ("--evidence-weight", "0.9", "0"),
        ("--evidence-sigma", "1.5", "1.5"),
        ("--evidence-noise-multiple", "2", "0"),
        ("--nms-radius", "3", "0"),
        ("--min-distance", "auto", "auto"),
        ("--border-margin", "4", "0"),
        ("--refine-radius", "5", "0"),
        ("--cell-size", "none", "none"),
        ("--max-per-cell", "1", "1"),
        ("--max-corners", "all", "all"),
    ];
    for (flag, default, paper) in documented {
        let section = text.split(&format!("{flag} <")).nth(1).expect(flag);
        let section = &section[..section.find("\n\n").unwrap_or(section.len())];
        let want = if default == paper {
            format!("[default: {default}]")
        } else {
            format!("[default: {default}; with --preset paper: {paper}]")
        };
        assert!(
            section.contains(&want),
            "{flag} should show {want}: {section}"
        );
    }
    let section = text.split("--tile-size <").nth(1).expect("--tile-size");
    assert!(section.contains("[default: auto]"), "{section}");
    let o = run(&["masks", "--help"]);
    assert_eq!(o.status.code(), Some(0));
    let text = stdout(&o);
    for needle in ["[default: 9]", "[default: 0.2]", "--symmetric", "--scale"] {
        assert!(
            text.contains(needle),
            "masks --help lacks {needle}:\n{text}"
        );
    }
}

#[test]
fn detect_reference_on_sample_finds_the_vertices() {
    let dir = TempDir::new("ref");
    let o = detect_sample("reference", &dir);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let corners = read_output(&dir.path().join("out/blocks.json"), SAMPLE);
    check_at_vertices(&corners);
}

#[test]
fn detect_gpu_matches_reference_on_sample() {
    let gpu_dir = TempDir::new("gpu");
    let o = detect_sample("gpu", &gpu_dir);
    if no_adapter_skip(&o, "GPU detect") {
        return;
    }
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let gpu = read_output(&gpu_dir.path().join("out/blocks.json"), SAMPLE);
    check_at_vertices(&gpu);

    let ref_dir = TempDir::new("gpu-ref");
    let o = detect_sample("reference", &ref_dir);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let reference = read_output(&ref_dir.path().join("out/blocks.json"), SAMPLE);

    // Same corners: positions and types, compared in a fixed spatial order
    // (responses may differ in the last bits between f32 and f64).
    let key = |c: &JsonCorner| (c.y, c.x);
    let mut g = gpu.clone();
    let mut r = reference.clone();
    g.sort_by(|a, b| key(a).partial_cmp(&key(b)).unwrap());
    r.sort_by(|a, b| key(a).partial_cmp(&key(b)).unwrap());
    assert_eq!(g.len(), r.len(), "gpu {g:?}\nreference {r:?}");
    for (a, b) in g.iter().zip(&r) {
        assert!(
            (a.x - b.x).abs() < 1e-3 && (a.y - b.y).abs() < 1e-3,
            "{a:?} vs {b:?}"
        );
        assert_eq!((a.kind, &a.name), (b.kind, &b.name), "{a:?} vs {b:?}");
        assert!(
            (a.response - b.response).abs() <= 1e-3 * b.response.abs().max(1.0),
            "{a:?} vs {b:?}"
        );
    }
}

#[test]
fn batch_with_bad_files_reports_them_and_keeps_going() {
    let dir = TempDir::new("batch");
    let empty = dir.path().join("empty.png");
    let text = dir.path().join("notes.png");
    std::fs::write(&empty, b"").unwrap();
    std::fs::write(&text, "this is not a PNG\n").unwrap();
    let out = dir.path().join("out");
    let o = run(&[
        "detect",
        empty.to_str().unwrap(),
        SAMPLE,
        text.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--backend",
        "reference",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(err.contains("empty.png"), "{err}");
    assert!(err.contains("notes.png"), "{err}");
    assert!(err.contains("cannot decode"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(!read_output(&out.join("blocks.json"), SAMPLE).is_empty());
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        ["blocks.json"],
        "only the good output, no temporaries"
    );
}

#[test]
fn never_overwrites_an_input() {
    let dir = TempDir::new("overwrite");
    // A PNG named like the output it would produce in the same directory.
    let input = dir.path().join("blocks.json");
    std::fs::copy(SAMPLE, &input).unwrap();
    let before = std::fs::read(&input).unwrap();
    let o = run(&[
        "detect",
        input.to_str().unwrap(),
        "--out",
        dir.path().to_str().unwrap(),
        "--backend",
        "reference",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("input file"), "{}", stderr(&o));
    assert_eq!(std::fs::read(&input).unwrap(), before, "input unchanged");
}

/// The corners of `SAMPLE` with the paper preset, `--threshold-rel
/// threshold` and `extra` flags, in the order written; `None` where the GPU
/// is wanted and there is no adapter.
fn paper_corners(
    dir: &TempDir,
    out: &str,
    threshold: &str,
    extra: &[&str],
) -> Option<Vec<JsonCorner>> {
    let out = dir.path().join(out);
    let mut args = vec![
        "detect",
        SAMPLE,
        "--out",
        out.to_str().unwrap(),
        "--preset",
        "paper",
        "--threshold-rel",
        threshold,
    ];
    args.extend(extra);
    let o = run(&args);
    if no_adapter_skip(&o, "max corners and threshold on the GPU") {
        return None;
    }
    assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr(&o));
    Some(read_output(&out.join("blocks.json"), SAMPLE))
}

#[test]
fn max_corners_and_threshold_are_applied() {
    // The paper preset has no suppression and no refinement: the corners at
    // a threshold are exactly the gated pixels whose cornerness C clears
    // `threshold × max C`, with C as their response; a lower threshold only
    // adds corners, all weaker.
    let gray = image::open(SAMPLE).unwrap().to_luma8();
    let reference = ReferenceDetector::new(DetectorConfig::paper()).unwrap();
    let (cornerness, _) = reference.cornerness(&decode(&gray.as_gray_input()));
    let max_c = max_response(&cornerness);
    let (threshold, lower) = (0.7, 0.5);
    // f32 responses (and the GPU's f32 maximum) against the f64 maximum.
    let bound = threshold * max_c;
    let slack = 1e-5 * bound;
    let dir = TempDir::new("max");
    let runs: [(&str, &[&str]); 3] = [
        ("reference", &["--backend", "reference"]),
        ("gpu", &["--backend", "gpu"]),
        ("gpu tiled", &["--backend", "gpu", "--tile-size", "64"]),
    ];
    for (i, (name, backend)) in runs.into_iter().enumerate() {
        let at = |what: &str, t: f64, more: &[&str]| {
            let mut extra = backend.to_vec();
            extra.extend(more);
            paper_corners(&dir, &format!("{i}-{what}"), &t.to_string(), &extra)
        };
        let Some(top) = at("top", threshold, &["--max-corners", "3"]) else {
            return;
        };
        let all = at("all", threshold, &[]).unwrap();
        let wide = at("wide", lower, &[]).unwrap();
        assert!(
            all.len() > 3,
            "{name}: {} corners: max-corners must cut",
            all.len()
        );
        assert!(
            wide.len() > all.len(),
            "{name}: the threshold must cut: {} and {}",
            wide.len(),
            all.len()
        );
        // Order: strongest first, then top to bottom, left to right.
        for list in [&all, &wide] {
            for w in list.windows(2) {
                let (a, b) = (&w[0], &w[1]);
                assert!(
                    a.response > b.response
                        || (a.response == b.response && (a.y, a.x) < (b.y, b.x)),
                    "{name}: out of order: {a:?} before {b:?}"
                );
            }
        }
        // The threshold: every corner clears it, every one the lower
        // threshold adds does not.
        for c in &all {
            assert!(c.response >= bound - slack, "{name}: {c:?} under {bound}");
        }
        assert_eq!(
            wide[..all.len()],
            all[..],
            "{name}: the lower threshold adds only weaker corners"
        );
        for c in &wide[all.len()..] {
            assert!(
                c.response < bound + slack,
                "{name}: {c:?} clears {bound} yet was dropped"
            );
        }
        // max-corners keeps the strongest, in order.
        assert_eq!(top, all[..3], "{name}");
    }
}

#[test]
fn info_describes_the_adapter() {
    let o = run(&["info"]);
    if no_adapter_skip(&o, "info") {
        return;
    }
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = stdout(&o);
    for needle in [
        concat!("optcorner ", env!("CARGO_PKG_VERSION")),
        "adapter: ",
        "backend: ",
        "device type: ",
        "driver: ",
        "dispatch geometry: ",
        "max storage buffer binding size: ",
        "max buffer size: ",
        "max compute workgroups per dimension: ",
        "timestamp queries: ",
    ] {
        assert!(text.contains(needle), "info lacks {needle}:\n{text}");
    }
}

#[test]
fn colour_inputs_are_read_as_rec_709_luma() {
    // Three colours whose channels differ widely and whose Rec. 709 luma
    // (0.2126 R + 0.7152 G + 0.0722 B) is a whole grey level: the ground and
    // square A are both 100 (A vanishes in grey, though Rec. 601 weights or
    // a plain mean would show it at 121 or 164 against 84 or 54), square B
    // is 190.
    let (ground, a, b) = ([1u8, 137, 25], [216u8, 53, 224], [26u8, 244, 138]);
    let luma = |c: [u8; 3]| (2126 * c[0] as u32 + 7152 * c[1] as u32 + 722 * c[2] as u32) / 10000;
    assert_eq!([luma(ground), luma(a), luma(b)], [100, 100, 190]);
    let in_a = |x: u32, y: u32| (20..60).contains(&x) && (30..90).contains(&y);
    let in_b = |x: u32, y: u32| (90..140).contains(&x) && (30..90).contains(&y);
    let colour_at = |x, y| {
        if in_a(x, y) {
            a
        } else if in_b(x, y) {
            b
        } else {
            ground
        }
    };
    let dir = TempDir::new("colour");
    let rgb = image::RgbImage::from_fn(160, 120, |x, y| image::Rgb(colour_at(x, y)));
    let rgba = image::RgbaImage::from_fn(160, 120, |x, y| {
        let [r, g, b] = colour_at(x, y);
        image::Rgba([r, g, b, ((x * 7 + y * 3) % 256) as u8])
    });
    let grey =
        image::GrayImage::from_fn(160, 120, |x, y| image::Luma([luma(colour_at(x, y)) as u8]));
    let paths = ["grey.png", "rgb.png", "rgba.png"].map(|n| dir.path().join(n));
    grey.save(&paths[0]).unwrap();
    rgb.save(&paths[1]).unwrap();
    rgba.save(&paths[2]).unwrap();
    let out = dir.path().join("out");
    let mut args = vec!["detect"];
    args.extend(paths.iter().map(|p| p.to_str().unwrap()));
    args.extend(["--out", out.to_str().unwrap(), "--backend", "reference"]);
    let o = run(&args);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let corners = |name: &str, path: &Path| {
        let text = std::fs::read_to_string(out.join(name)).unwrap();
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(v["image"], path.to_str().unwrap());
        v["corners"].clone()
    };
    let want = corners("grey.json", &paths[0]);
    let found = want.as_array().unwrap();
    assert_eq!(found.len(), 4, "the corners of B only: {want}");
    for c in found {
        let (x, y) = (c["x"].as_f64().unwrap(), c["y"].as_f64().unwrap());
        let near = [(90.0, 30.0), (139.0, 30.0), (90.0, 89.0), (139.0, 89.0)]
            .iter()
            .any(|(bx, by)| (x - bx).abs() <= 1.5 && (y - by).abs() <= 1.5);
        assert!(near, "a corner away from B's: {c}");
    }
    assert_eq!(corners("rgb.json", &paths[1]), want, "RGB input");
    assert_eq!(
        corners("rgba.json", &paths[2]),
        want,
        "RGBA input (alpha dropped)"
    );
}

#[test]
fn sixteen_bit_input_gives_the_same_corners() {
    let dir = TempDir::new("depth");
    let gray = image::open(SAMPLE).unwrap().to_luma8();
    let wide = image::ImageBuffer::<image::Luma<u16>, Vec<u16>>::from_fn(320, 240, |x, y| {
        image::Luma([gray.get_pixel(x, y)[0] as u16 * 257])
    });
    let wide_path = dir.path().join("wide.png");
    wide.save(&wide_path).unwrap();
    let out = dir.path().join("out");
    let o = run(&[
        "detect",
        SAMPLE,
        wide_path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--backend",
        "reference",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let strip = |cs: Vec<JsonCorner>| -> Vec<(f64, f64, u64)> {
        cs.into_iter().map(|c| (c.x, c.y, c.kind)).collect()
    };
    let base = strip(read_output(&out.join("blocks.json"), SAMPLE));
    assert!(!base.is_empty());
    let wide = strip(read_output(
        &out.join("wide.json"),
        wide_path.to_str().unwrap(),
    ));
    assert_eq!(wide, base, "16-bit input");
}

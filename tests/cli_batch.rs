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

    // Without --recursive only the directory's own files, and stderr says
    // what was left out.
    let o = run_in(
        &t.0,
        &["detect", "in", "--out", "flat", "--backend", "reference"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(files_under(&t.join("flat")), ["top.json"]);
    assert!(
        stderr(&o).contains("note: in: skipped 2 subdirectories; -r descends\n"),
        "{}",
        stderr(&o)
    );
    // -q: only errors.
    let o = run_in(
        &t.0,
        &[
            "detect",
            "in",
            "--out",
            "quiet",
            "-q",
            "--backend",
            "reference",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(stderr(&o), "");
    // With -r nothing was skipped, so no note.
    let o = run_in(&t.0, &["detect", "in/b", "-r", "--backend", "reference"]);
    assert!(!stderr(&o).contains("skipped"), "{}", stderr(&o));
}

#[test]
fn skipped_subdirectories_are_counted_once_and_never_the_output() {
    let t = TempDir::new("skipped");
    put_sample(&t.join("in/top.png"));
    put_sample(&t.join("in/sub/x.png"));
    put_sample(&t.join("only/deep/y.png"));
    // The output directory inside the input is not "skipped": -r would not
    // descend into it either.
    let o = run_in(
        &t.0,
        &["detect", "in", "--out", "in/out", "--backend", "reference"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("note: in: skipped 1 subdirectory; -r descends\n"),
        "{}",
        stderr(&o)
    );
    let o = run_in(
        &t.0,
        &["detect", "in", "--out", "in/out", "--backend", "reference"],
    );
    assert!(
        stderr(&o).contains("skipped 1 subdirectory;"),
        "a rerun does not count its own output: {}",
        stderr(&o)
    );
    // A folder of folders: nothing to do, and the error says why.
    let o = run_in(&t.0, &["detect", "only", "--backend", "reference"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("only: skipped 1 subdirectory; -r descends"),
        "{}",
        stderr(&o)
    );
    assert!(
        stderr(&o).contains("no image files found in only (")
            && stderr(&o).contains("*.png *.jpg")
            && stderr(&o).contains("; -r descends"),
        "{}",
        stderr(&o)
    );
    assert!(o.stdout.is_empty());
    // With -r it is found.
    let o = run_in(&t.0, &["detect", "only", "-r", "--backend", "reference"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(String::from_utf8(o.stdout).unwrap().lines().count(), 1);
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

/// The cells of a CSV text (RFC 4180 quoting), row by row.
fn parse_csv(text: &str) -> Vec<Vec<String>> {
    let mut rows = Vec::new();
    let mut row = Vec::new();
    let mut cell = String::new();
    let mut quoted = false;
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        match (quoted, c) {
            (true, '"') if chars.peek() == Some(&'"') => {
                cell.push('"');
                chars.next();
            }
            (true, '"') => quoted = false,
            (true, c) => cell.push(c),
            (false, '"') => quoted = true,
            (false, ',') => row.push(std::mem::take(&mut cell)),
            (false, '\n') => {
                row.push(std::mem::take(&mut cell));
                rows.push(std::mem::take(&mut row));
            }
            (false, c) => cell.push(c),
        }
    }
    assert!(
        cell.is_empty() && row.is_empty(),
        "CSV ends with a line break"
    );
    rows
}

/// CSV rows (header first) as JSON-like corners: a number where the cell
/// reads as one, `null` where it is empty, else the text.
fn csv_corners(rows: &[Vec<String>]) -> Vec<serde_json::Map<String, Value>> {
    let header = &rows[0];
    rows[1..]
        .iter()
        .map(|row| {
            assert_eq!(row.len(), header.len(), "{row:?}");
            header
                .iter()
                .zip(row)
                .map(|(name, cell)| {
                    let value = if cell.is_empty() {
                        Value::Null
                    } else if let Ok(v) = cell.parse::<f32>() {
                        Value::from(v as f64)
                    } else {
                        Value::from(cell.as_str())
                    };
                    (name.clone(), value)
                })
                .collect()
        })
        .collect()
}

/// A JSON record's corners, numbers brought to `f32` as CSV reads them.
fn json_corners(v: &Value) -> Vec<serde_json::Map<String, Value>> {
    v["corners"]
        .as_array()
        .expect("corners")
        .iter()
        .map(|c| {
            c.as_object()
                .unwrap()
                .iter()
                .map(|(k, x)| {
                    let x = match x.as_f64() {
                        Some(f) => Value::from(f as f32 as f64),
                        None => x.clone(),
                    };
                    (k.clone(), x)
                })
                .collect()
        })
        .collect()
}

/// JSON files, JSON lines (file and stdout), one JSON document on stdout,
/// CSV files and the CSV table on stdout carry the same fields with the
/// same values, absent angles included (null in JSON, empty in CSV).
#[test]
fn every_format_carries_the_same_fields_and_values() {
    let t = TempDir::new("formats");
    put_sample(&t.join("s.png"));
    let corner_fields = [
        "x",
        "y",
        "response",
        "type",
        "type_name",
        "opening_angle",
        "bisector",
    ];
    // Default: angles measured; --refine-radius 0: no angles at all.
    for (case, extra) in [("refined", vec![]), ("whole", vec!["--refine-radius", "0"])] {
        let run = |args: &[&str]| {
            let mut all = vec!["detect", "s.png", "--backend", "reference", "-q"];
            all.extend(args);
            all.extend(&extra);
            let o = run_in(&t.0, &all);
            assert_eq!(o.status.code(), Some(0), "{all:?}: {}", stderr(&o));
            String::from_utf8(o.stdout).unwrap()
        };
        let dir = format!("out-{case}");
        for format in ["json", "csv", "jsonl"] {
            assert_eq!(run(&["--out", &dir, "--format", format]), "");
        }
        let json_file = read_json(&t.join(&dir).join("s.json"));
        let jsonl_file: Value = serde_json::from_str(
            &std::fs::read_to_string(t.join(&dir).join("corners.jsonl")).unwrap(),
        )
        .unwrap();
        let stdout_jsonl: Value = serde_json::from_str(&run(&[])).unwrap();
        let stdout_json: Value = serde_json::from_str(&run(&["--format", "json"])).unwrap();
        let csv_file = parse_csv(&std::fs::read_to_string(t.join(&dir).join("s.csv")).unwrap());
        let mut csv_stdout = parse_csv(&run(&["--format", "csv"]));

        assert_eq!(csv_file[0], corner_fields, "{case}: CSV file header");
        assert_eq!(csv_stdout[0][0], "image", "{case}");
        assert_eq!(
            csv_stdout[0][1..],
            corner_fields,
            "{case}: CSV table header"
        );
        assert!(csv_stdout[1..].iter().all(|r| r[0] == "s.png"), "{case}");
        for row in &mut csv_stdout {
            row.remove(0);
        }

        let reference = json_corners(&json_file);
        assert_eq!(reference.len(), 17, "{case}");
        for c in &reference {
            let mut keys: Vec<&str> = c.keys().map(String::as_str).collect();
            let mut want = corner_fields.to_vec();
            keys.sort_unstable();
            want.sort_unstable();
            assert_eq!(keys, want, "{case}: JSON corner fields");
        }
        let measured = reference
            .iter()
            .filter(|c| !c["opening_angle"].is_null())
            .count();
        match case {
            "refined" => assert!(measured > 10, "{case}: angles measured: {measured}"),
            _ => assert_eq!(measured, 0, "{case}: no refinement, no angles"),
        }
        for (name, corners) in [
            ("JSON lines file", json_corners(&jsonl_file)),
            ("JSON lines on stdout", json_corners(&stdout_jsonl)),
            ("JSON on stdout", json_corners(&stdout_json)),
            ("CSV file", csv_corners(&csv_file)),
            ("CSV on stdout", csv_corners(&csv_stdout)),
        ] {
            assert_eq!(corners, reference, "{case}: {name}");
        }
        assert_eq!(stdout_json, json_file, "{case}: the same document");
        assert_eq!(stdout_jsonl, json_file, "{case}: the same record");
    }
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
    // `--out -` alone and no `--out` at all: the same JSON lines.
    for args in [&["--out", "-"][..], &[]] {
        let mut all = vec!["detect", &names[0], "bad.png", &names[1], &names[2]];
        all.extend(args);
        all.extend(["--backend", "reference"]);
        let other = run_in(&t.0, &all);
        assert_eq!(other.status.code(), Some(1), "{all:?}: {}", stderr(&other));
        assert_eq!(String::from_utf8(other.stdout).unwrap(), text, "{all:?}");
    }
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
fn a_closed_pipe_stops_the_run_and_says_how_many_inputs_were_written() {
    let t = TempDir::new("closed-pipe");
    three_images(&t);
    let mut child = optcorner_bin()
        .current_dir(&t.0)
        .args(["detect", ".", "--backend", "reference"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The reading end closes before the child has decoded its first image.
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("note: standard output closed: 0 of 3 inputs written, the run stopped"),
        "{err}"
    );
    assert!(err.contains("0 images, 0 failed"), "{err}");
    assert!(!err.contains("error:"), "a closed pipe is no error: {err}");
}

#[test]
fn overlays_keep_the_image_above_a_legend_band() {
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
    // The image's width; its rows, then the legend band (the twelve types
    // in two rows of six, 20 px each, at this width).
    assert_eq!(overlay.dimensions(), (320, 240 + 40));
    let sample = image::open(SAMPLE).unwrap().to_luma8();
    let v = read_json(&t.join("out/sub/s.json"));
    let corners = corners_of(&v);
    let near_a_corner = |x: u32, y: u32| {
        corners
            .iter()
            .any(|&(cx, cy, _)| (x as f32 - cx).abs() < 24.0 && (y as f32 - cy).abs() < 24.0)
    };
    // Away from the marks the photo is grey at half contrast.
    for (x, y, p) in sample.enumerate_pixels() {
        if !near_a_corner(x, y) {
            let v = 64 + p[0] / 2;
            assert_eq!(overlay.get_pixel(x, y).0, [v, v, v], "({x}, {y})");
        }
    }
    // Each mark is colour between black: on one of the four axes out of
    // a corner (the others may be crossed by its edge rays), the first
    // coloured pixel 3 to 8 px out has black on both sides. Corners with
    // another within 30 px are skipped: marks may overlap there.
    let isolated = corners.iter().filter(|&&(x, y, _)| {
        corners
            .iter()
            .filter(|&&(u, v, _)| (u - x).abs() < 30.0 && (v - y).abs() < 30.0)
            .count()
            == 1
    });
    let mut checked = 0;
    for &(x, y, _) in isolated {
        let (cx, cy) = (x.round() as i64, y.round() as i64);
        let flanked = [(1, 0), (-1, 0), (0, 1), (0, -1)].iter().any(|&(dx, dy)| {
            let at = |d: i64| {
                let (px, py) = (cx + d * dx, cy + d * dy);
                ((0..320).contains(&px) && (0..240).contains(&py))
                    .then(|| overlay.get_pixel(px as u32, py as u32).0)
            };
            let coloured = |p: [u8; 3]| p[0] != p[1] || p[1] != p[2];
            (3..=8)
                .find(|&d| at(d).is_some_and(coloured))
                .is_some_and(|d| at(d - 1) == Some([0, 0, 0]) && at(d + 1) == Some([0, 0, 0]))
        });
        assert!(flanked, "no mark around ({x}, {y})");
        checked += 1;
    }
    assert!(checked >= 4, "only {checked} isolated corners");
    // The band holds the twelve marks: colour in it, on white.
    let band: Vec<[u8; 3]> = (240..280)
        .flat_map(|y| (0..320).map(move |x| (x, y)))
        .map(|(x, y)| overlay.get_pixel(x, y).0)
        .collect();
    assert!(band.iter().filter(|p| **p == [255, 255, 255]).count() > band.len() / 2);
    for colour in [[255, 40, 40], [255, 220, 0], [0, 220, 255], [255, 60, 255]] {
        assert!(band.contains(&colour), "{colour:?} missing from the legend");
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
    let mut p = parameters_for(&[]);
    // Adaptive thresholds: the image's own, beside the rule that gave them.
    let used = p
        .as_object_mut()
        .unwrap()
        .remove("canny_thresholds_used")
        .unwrap();
    let expected = serde_json::json!({
        "half_size": d.half_size, "z": d.z, "cone_reference": "symmetric",
        "zero_mean": d.zero_mean, "threshold_relative": d.threshold_relative,
        "threshold_absolute": d.threshold_absolute, "canny_sigma": 1.0,
        "canny_thresholds": "adaptive", "canny_low": null, "canny_high": null,
        "canny_noise_multiple": 5.0, "canny_contrast_fraction": 0.2, "canny_low_ratio": 0.4,
        "edge_radius": d.edge_radius, "angle_tolerance_degrees": d.angle_tolerance_degrees,
        "nms_radius": d.nms_radius, "min_distance": null, "border_margin": d.border_margin,
        "refine_radius": d.refine_radius, "cell_size": null, "max_per_cell": 1,
        "max_corners": null, "tile_size": null,
        "edge_gate": d.edge_gate, "angle_gate": d.angle_gate,
        "evidence_weight": d.evidence_weight, "evidence_sigma": d.evidence_sigma,
        "evidence_noise_multiple": d.evidence_noise_multiple,
        "evidence_min_ratio": d.evidence_min_ratio,
    });
    assert_eq!(p, expected);
    let (low, high, noise) = (
        used["low"].as_f64().expect("low used"),
        used["high"].as_f64().expect("high used"),
        used["noise_level"].as_f64().expect("noise level"),
    );
    assert!(noise > 0.0 && high >= 5.0 * noise * 0.999, "{used}");
    assert!((low - 0.4 * high).abs() <= 1e-5 * high, "{used}");

    let mut p = parameters_for(&[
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
        "--threshold-absolute",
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
        "--min-distance",
        "4.5",
        "--border-margin",
        "5",
        "--refine-radius",
        "3",
        "--cell-size",
        "40",
        "--max-per-cell",
        "2",
        "--max-corners",
        "7",
        "--tile-size",
        "64",
        "--edge-gate",
        "false",
        "--angle-gate",
        "false",
        "--evidence-weight",
        "0.9",
        "--evidence-sigma",
        "2",
        "--evidence-noise-multiple",
        "1.5",
        "--evidence-min-ratio",
        "0.25",
    ]);
    let used = p
        .as_object_mut()
        .unwrap()
        .remove("canny_thresholds_used")
        .unwrap();
    assert_eq!(
        used,
        serde_json::json!({"low": 3.0, "high": 9.0, "noise_level": null})
    );
    let expected = serde_json::json!({
        "half_size": 3, "z": 0.3, "cone_reference": "symmetric", "zero_mean": false,
        "threshold_relative": 0.4, "threshold_absolute": 5.0, "canny_sigma": 1.5,
        "canny_thresholds": "absolute", "canny_low": 3.0, "canny_high": 9.0,
        "canny_noise_multiple": null, "canny_contrast_fraction": null, "canny_low_ratio": null,
        "edge_radius": 1, "angle_tolerance_degrees": 15.0, "nms_radius": 2,
        "min_distance": 4.5, "border_margin": 5, "refine_radius": 3, "cell_size": 40, "max_per_cell": 2,
        "max_corners": 7, "tile_size": 64, "edge_gate": false, "angle_gate": false,
        "evidence_weight": 0.9, "evidence_sigma": 2.0, "evidence_noise_multiple": 1.5,
        "evidence_min_ratio": 0.25,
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

/// An output's "parameters", given back with `--config`, repeats the run:
/// the same corners and the same parameters.
#[test]
fn config_file_reads_back_an_outputs_parameters() {
    let t = TempDir::new("config-file");
    let first = run_in(
        &t.0,
        &[
            "detect",
            SAMPLE,
            "--backend",
            "reference",
            "--half-size",
            "3",
            "--cell-size",
            "32",
        ],
    );
    assert_eq!(first.status.code(), Some(0), "{}", stderr(&first));
    let first: Value = serde_json::from_slice(&first.stdout).unwrap();
    let config = t.0.join("config.json");
    std::fs::write(&config, first["parameters"].to_string()).unwrap();
    let again = run_in(
        &t.0,
        &[
            "detect",
            SAMPLE,
            "--backend",
            "reference",
            "--config",
            config.to_str().unwrap(),
        ],
    );
    assert_eq!(again.status.code(), Some(0), "{}", stderr(&again));
    let again: Value = serde_json::from_slice(&again.stdout).unwrap();
    assert_eq!(again["parameters"], first["parameters"]);
    assert_eq!(again["corners"], first["corners"]);
    assert_eq!(again["parameters"]["half_size"], 3);

    // A partial file keeps the preset's other knobs; flags override it.
    std::fs::write(&config, r#"{"nms_radius": 1, "half_size": 4}"#).unwrap();
    let p = parameters_for(&["--config", config.to_str().unwrap(), "--half-size", "5"]);
    assert_eq!(
        (&p["nms_radius"], &p["half_size"]),
        (&serde_json::json!(1), &serde_json::json!(5))
    );
    assert_eq!(
        p["edge_radius"],
        optcorner::DetectorConfig::default().edge_radius
    );

    // A flag can unset what the file set, or switch the thresholds' rule.
    std::fs::write(
        &config,
        r#"{"max_corners": 5, "tile_size": 64, "canny_low": 3, "canny_high": 9}"#,
    )
    .unwrap();
    let file = config.to_str().unwrap();
    let p = parameters_for(&[
        "--config",
        file,
        "--max-corners",
        "all",
        "--tile-size",
        "auto",
    ]);
    assert_eq!(
        (&p["max_corners"], &p["tile_size"]),
        (&Value::Null, &Value::Null)
    );
    assert_eq!(p["canny_low"], 3.0);
    let p = parameters_for(&[
        "--config",
        file,
        "--canny-noise-multiple",
        "3",
        "--threshold-abs",
        "2",
    ]);
    assert_eq!(p["canny_thresholds"], "adaptive");
    assert_eq!(
        (&p["canny_low"], &p["canny_noise_multiple"]),
        (&Value::Null, &serde_json::json!(3.0))
    );
    assert_eq!(p["threshold_absolute"], 2.0);

    // Bad files are usage errors naming the file and the knob.
    for (text, words) in [
        (r#"{"half_sise": 2}"#, "half_sise"),
        (r#"{"half_size": 40}"#, "half_size"),
        (r#"{"half_size": 2.5}"#, "half_size"),
        (
            r#"{"canny_low": 3, "canny_noise_multiple": 2}"#,
            "canny_noise_multiple",
        ),
        ("[1, 2]", "must be a JSON object keyed by knob name"),
        ("{", "not a JSON object of knobs"),
    ] {
        std::fs::write(&config, text).unwrap();
        let o = run_in(
            &t.0,
            &["detect", SAMPLE, "--config", config.to_str().unwrap()],
        );
        assert_eq!(o.status.code(), Some(2), "{text}: {}", stderr(&o));
        for needle in ["--config", "config.json", words] {
            assert!(stderr(&o).contains(needle), "{text}: {}", stderr(&o));
        }
        assert!(o.stdout.is_empty(), "{text}");
    }
    let o = run_in(&t.0, &["detect", SAMPLE, "--config", "missing.json"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("missing.json"), "{}", stderr(&o));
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

#[test]
fn parameters_name_every_knob() {
    let p = parameters_for(&[]);
    let mut keys: Vec<&str> = p.as_object().unwrap().keys().map(String::as_str).collect();
    let mut want: Vec<&str> = optcorner::knobs::KNOBS.iter().map(|k| k.name).collect();
    want.push("canny_thresholds_used");
    keys.sort();
    want.sort();
    assert_eq!(keys, want, "\"parameters\" must list every knob");
}

/// The first command a person types: corners on stdout, the summary on
/// stderr, nothing written to disk.
#[test]
fn without_out_the_corners_go_to_stdout() {
    let t = TempDir::new("first");
    put_sample(&t.join("photo.png"));
    let o = run_in(&t.0, &["detect", "photo.png", "--backend", "reference"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout.clone()).unwrap();
    assert_eq!(text.lines().count(), 1, "one JSON line: {text}");
    let v: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["image"], "photo.png");
    assert_eq!(corners_of(&v).len(), 17);
    assert!(
        stderr(&o).contains("1 image, 17 corners, 0 failed"),
        "summary on stderr: {}",
        stderr(&o)
    );
    assert_eq!(files_under(&t.0), ["photo.png"], "nothing written");
    let o = run_in(
        &t.0,
        &["detect", "photo.png", "-q", "--backend", "reference"],
    );
    assert_eq!(o.status.code(), Some(0));
    assert_eq!(stderr(&o), "", "-q silences the summary");
    assert_eq!(String::from_utf8(o.stdout).unwrap(), text);
}

/// `--format csv` on stdout: one header, then every good image's rows in
/// input order, its path (CSV-quoted where needed) in the first column; a
/// bad file is named on stderr and the table goes on.
#[test]
fn csv_on_stdout_is_one_table_with_an_image_column() {
    let t = TempDir::new("csvtable");
    let names = three_images(&t);
    std::fs::copy(t.join(&names[1]), t.join("odd, \"name\".png")).unwrap();
    std::fs::write(t.join("bad.png"), "nope").unwrap();
    let o = run_in(
        &t.0,
        &[
            "detect",
            &names[0],
            "bad.png",
            "odd, \"name\".png",
            &names[2],
            "--format",
            "csv",
            "--backend",
            "reference",
            "--jobs",
            "3",
        ],
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("bad.png: cannot decode"),
        "{}",
        stderr(&o)
    );
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(
        text.starts_with("image,x,y,response,type,type_name,opening_angle,bisector\n"),
        "{text}"
    );
    assert_eq!(text.matches("image,x").count(), 1, "one header");
    assert!(text.contains("\n\"odd, \"\"name\"\".png\","), "{text}");
    let rows = parse_csv(&text);
    let mut order: Vec<&str> = Vec::new();
    for r in &rows[1..] {
        if order.last() != Some(&r[0].as_str()) {
            order.push(&r[0]);
        }
    }
    assert_eq!(
        order,
        [names[0].as_str(), "odd, \"name\".png", names[2].as_str()]
    );
    // The same rows as each image's own JSON line.
    let lines = run_in(
        &t.0,
        &[
            "detect",
            &names[0],
            "odd, \"name\".png",
            &names[2],
            "--backend",
            "reference",
        ],
    );
    let from_json: usize = String::from_utf8(lines.stdout)
        .unwrap()
        .lines()
        .map(|l| corners_of(&serde_json::from_str(l).unwrap()).len())
        .sum();
    assert_eq!(rows.len() - 1, from_json);
    assert_eq!(files_under(&t.0).len(), 5, "nothing written");
}

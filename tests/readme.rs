//! README.md's example outputs are real runs: each block after a marker
//! line `<!-- example: NAME -->` is compared with what the command it shows
//! prints today, trimmed as README trims it. `OPTCORNER_BLESS=1 cargo test
//! --test readme` writes today's output into README instead (then read the
//! diff: a changed corner list is a changed detector).

use std::process::Output;

mod common;
use common::cli::{no_adapter_skip, optcorner_bin, stderr};
use common::temp_dir::TempDir;

const README: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/README.md");
const SAMPLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/data/blocks.png");

/// Runs `optcorner` in a folder holding the sample as `photo.png`, as
/// README's examples name it.
fn run_on_photo(args: &[&str]) -> Option<Output> {
    let dir = TempDir::new("readme");
    std::fs::copy(SAMPLE, dir.join("photo.png")).unwrap();
    let o = optcorner_bin()
        .args(args)
        .current_dir(&dir.0)
        .output()
        .expect("run optcorner");
    if no_adapter_skip(&o, "README example") {
        return None;
    }
    assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr(&o));
    Some(o)
}

/// The fenced block after `<!-- example: NAME -->` in `readme`: where its
/// body is (bytes), its fence's indentation (a block in a list item), and
/// its lines without that indentation.
struct Block {
    body: std::ops::Range<usize>,
    indent: String,
    lines: Vec<String>,
}

fn example_block(readme: &str, name: &str) -> Block {
    let marker = format!("<!-- example: {name} ");
    let at = readme
        .find(&marker)
        .unwrap_or_else(|| panic!("README.md has no `{marker}…-->`"));
    let fence = at
        + readme[at..]
            .find("```")
            .expect("a fenced block after the marker");
    let line_start = readme[..fence].rfind('\n').map_or(0, |i| i + 1);
    let indent = readme[line_start..fence].to_string();
    let start = fence + readme[fence..].find('\n').unwrap() + 1;
    let close = start
        + readme[start..]
            .find(&format!("{indent}```"))
            .expect("the block's closing fence");
    let lines = readme[start..close]
        .lines()
        .map(|l| l.strip_prefix(indent.as_str()).unwrap_or(l).to_string())
        .collect();
    Block {
        body: start..close,
        indent,
        lines,
    }
}

/// Checks README's block `name` against `expected`, or with
/// `OPTCORNER_BLESS=1` writes `expected` into README.
fn check_block(name: &str, expected: &[String], compare: impl Fn(&str, &str) -> bool) {
    // Tests run in parallel; blessing rewrites the one file.
    static README_FILE: std::sync::Mutex<()> = std::sync::Mutex::new(());
    let _file = README_FILE.lock().unwrap_or_else(|e| e.into_inner());
    let readme = std::fs::read_to_string(README).unwrap();
    let block = example_block(&readme, name);
    if std::env::var_os("OPTCORNER_BLESS").is_some_and(|v| v == "1") {
        let body: String = expected
            .iter()
            .map(|l| format!("{}{l}\n", block.indent))
            .collect();
        let (start, end) = (block.body.start, block.body.end);
        let blessed = format!("{}{body}{}", &readme[..start], &readme[end..]);
        std::fs::write(README, blessed).unwrap();
        return;
    }
    let shown = block.lines;
    assert_eq!(
        shown.len(),
        expected.len(),
        "README.md's example `{name}` has {} lines, a real run {}:\n{}\n(OPTCORNER_BLESS=1 \
         rewrites it)",
        shown.len(),
        expected.len(),
        expected.join("\n")
    );
    for (s, e) in shown.iter().zip(expected) {
        assert!(
            compare(s, e),
            "README.md's example `{name}` is stale:\n  README: {s}\n  today:  {e}\n\
             (OPTCORNER_BLESS=1 rewrites it)"
        );
    }
}

/// A JSON line as README shows it: the first two corners, then how many
/// more; the parameters' first four, then `… every knob …` and the Canny
/// thresholds used.
fn trim_json_line(line: &str) -> String {
    let (head, rest) = line.split_once("\"corners\":[").expect("corners");
    let (corners, rest) = rest.split_once("],").expect("the corners' end");
    // What comes between the corners and the parameters (the counts) is
    // shown whole.
    let (between, rest) = rest.split_once("\"parameters\":{").expect("parameters");
    let objects: Vec<&str> = corners
        .split("},{")
        .map(|c| c.trim_start_matches('{').trim_end_matches('}'))
        .collect();
    let mut shown: Vec<String> = objects.iter().take(2).map(|c| format!("{{{c}}}")).collect();
    if objects.len() > 2 {
        shown.push(format!("… {} more …", objects.len() - 2));
    }
    let (knobs, thresholds) = rest
        .split_once(",\"canny_thresholds_used\":")
        .expect("canny_thresholds_used");
    let first_knobs: Vec<&str> = knobs.split(',').take(4).collect();
    format!(
        "{head}\"corners\":[{}],{between}\"parameters\":{{{}, … every knob …,\"canny_thresholds_used\":{thresholds}",
        shown.join(","),
        first_knobs.join(",")
    )
}

/// The summary line with its times and rates as `#`: they differ run to run.
fn without_timings(line: &str) -> String {
    match line.split_once(" failed in ") {
        None => line.to_string(),
        Some((counts, times)) => {
            let mut out = String::new();
            let mut in_number = false;
            for ch in times.chars() {
                if ch.is_ascii_digit() || (in_number && ch == '.') {
                    if !in_number {
                        out.push('#');
                    }
                    in_number = true;
                } else {
                    in_number = false;
                    out.push(ch);
                }
            }
            format!("{counts} failed in {out}")
        }
    }
}

#[test]
fn readme_json_line_example_is_a_real_run() {
    let Some(o) = run_on_photo(&["detect", "photo.png"]) else {
        return;
    };
    let summary = stderr(&o);
    let line = String::from_utf8(o.stdout).unwrap();
    let expected = vec![
        "$ optcorner detect photo.png".to_string(),
        trim_json_line(line.trim_end()),
        summary.trim_end().to_string(),
    ];
    check_block("detect-jsonl", &expected, |shown, today| {
        shown == today || without_timings(shown) == without_timings(today)
    });
}

#[test]
fn readme_csv_example_is_a_real_run() {
    let Some(o) = run_on_photo(&["detect", "photo.png", "--format", "csv", "-q"]) else {
        return;
    };
    let table = String::from_utf8(o.stdout).unwrap();
    let expected: Vec<String> = table.lines().take(3).map(str::to_string).collect();
    check_block("detect-csv", &expected, |a, b| a == b);
}

#[test]
fn the_trimming_keeps_the_fields_readme_explains() {
    let line = r#"{"image":"a.png","width":3,"corners":[{"x":1,"y":2},{"x":3,"y":4},{"x":5,"y":6}],"counts":{"passed":3},"parameters":{"a":1,"b":2,"c":3,"d":4,"e":5,"canny_thresholds_used":{"low":1}}}"#;
    assert_eq!(
        trim_json_line(line),
        r#"{"image":"a.png","width":3,"corners":[{"x":1,"y":2},{"x":3,"y":4},… 1 more …],"counts":{"passed":3},"parameters":{"a":1,"b":2,"c":3,"d":4, … every knob …,"canny_thresholds_used":{"low":1}}}"#
    );
    assert_eq!(
        without_timings("1 image, 17 corners, 0 failed in 0.04 s: 27.9 images/s"),
        "1 image, 17 corners, 0 failed in # s: # images/s"
    );
}

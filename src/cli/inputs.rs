//! What `detect` reads and where each result goes.
//!
//! An input on the command line is a file (processed whatever its name), a
//! directory (its image files, sorted by name; subdirectories only with
//! `--recursive`, else counted and reported as skipped) or `-` (paths on standard input, one per line, each a file
//! or directory as on the command line). Each image gets an output key: its
//! path relative to the directory it was found under, without extension
//! (`in/a/x.png` → `a/x` when `in` was given), or just its stem for a file
//! given by name. Keys that collide get `-2`, `-3`, … in input order.
//!
//! `--mask-dir DIR` finds each image's region of interest at
//! `DIR/<relative path>` with the extension `.png` (`in/a/x.jpg` →
//! `DIR/a/x.png` when `in` was given, `DIR/x.png` for a file given by
//! name), before any collision suffix: the mask belongs to the image, not
//! to its output name.

use std::collections::HashSet;
use std::ffi::OsString;
use std::fs;
use std::io::{self, BufRead};
use std::path::{Path, PathBuf};

pub use optcorner::image_file::{IMAGE_EXTENSIONS, OVERLAY_SUFFIX};

#[derive(Debug, Clone)]
pub struct Input {
    /// Where to read the image.
    pub path: PathBuf,
    /// The output path relative to the output directory, without extension.
    pub key: PathBuf,
    /// The path relative to the directory it was found under (the file
    /// name for a file given by name), for `--mask-dir`.
    pub relative: PathBuf,
    /// Set when the input already failed (e.g. an unreadable directory).
    pub problem: Option<String>,
}

/// The inputs, and what was left out of them.
#[derive(Debug, Default)]
pub struct Expanded {
    pub inputs: Vec<Input>,
    /// Each directory input (in order) whose subdirectories were not
    /// descended into, without `--recursive`, and how many it has.
    pub skipped_subdirectories: Vec<(PathBuf, usize)>,
}

/// Expands the command line's inputs in order. `skip_dir` (the output
/// directory, canonical) is never descended into, nor counted as skipped.
pub fn expand(args: &[PathBuf], recursive: bool, skip_dir: Option<&Path>) -> io::Result<Expanded> {
    let mut expanded = Expanded::default();
    for arg in args {
        if arg.as_os_str() == "-" {
            for line in io::stdin().lock().lines() {
                let line = line?;
                let line = line.strip_suffix('\r').unwrap_or(&line);
                if !line.trim().is_empty() {
                    add(Path::new(line), recursive, skip_dir, &mut expanded);
                }
            }
        } else {
            add(arg, recursive, skip_dir, &mut expanded);
        }
    }
    assign_unique_keys(&mut expanded.inputs);
    Ok(expanded)
}

fn add(path: &Path, recursive: bool, skip_dir: Option<&Path>, expanded: &mut Expanded) {
    let inputs = &mut expanded.inputs;
    if fs::metadata(path).is_ok_and(|m| m.is_dir()) {
        let skipped = walk(path, path, recursive, skip_dir, inputs);
        if skipped > 0 {
            expanded
                .skipped_subdirectories
                .push((path.to_path_buf(), skipped));
        }
    } else {
        let key = path
            .file_stem()
            .map_or_else(|| PathBuf::from("image"), PathBuf::from);
        let relative = path
            .file_name()
            .map_or_else(|| PathBuf::from("image"), PathBuf::from);
        inputs.push(Input {
            path: path.to_path_buf(),
            key,
            relative,
            problem: None,
        });
    }
}

/// Depth-first, entries sorted by name; symlinked files are followed,
/// symlinked directories are not (no loops). Returns how many
/// subdirectories were left out for want of `recursive` (not counting
/// `skip_dir`).
fn walk(
    root: &Path,
    dir: &Path,
    recursive: bool,
    skip_dir: Option<&Path>,
    inputs: &mut Vec<Input>,
) -> usize {
    let entries = fs::read_dir(dir).and_then(|rd| rd.collect::<io::Result<Vec<_>>>());
    let mut entries = match entries {
        Ok(e) => e,
        Err(e) => {
            inputs.push(Input {
                path: dir.to_path_buf(),
                key: PathBuf::new(),
                relative: PathBuf::new(),
                problem: Some(format!("cannot list directory: {e}")),
            });
            return 0;
        }
    };
    entries.sort_by_key(|e| e.file_name());
    let mut skipped_subdirectories = 0;
    for entry in entries {
        let path = entry.path();
        let Ok(file_type) = entry.file_type() else {
            continue;
        };
        if file_type.is_dir() {
            let is_out = skip_dir.is_some_and(|s| fs::canonicalize(&path).is_ok_and(|c| c == s));
            if is_out {
                continue;
            }
            if recursive {
                walk(root, &path, recursive, skip_dir, inputs);
            } else {
                skipped_subdirectories += 1;
            }
            continue;
        }
        let is_file = file_type.is_file()
            || (file_type.is_symlink() && fs::metadata(&path).is_ok_and(|m| m.is_file()));
        if !is_file || !is_image_name(&entry.file_name()) {
            continue;
        }
        let rel = path.strip_prefix(root).unwrap_or(&path);
        let stem = rel.file_stem().map(PathBuf::from).unwrap_or_default();
        let key = match rel.parent() {
            Some(p) => p.join(stem),
            None => stem,
        };
        let relative = rel.to_path_buf();
        inputs.push(Input {
            path,
            key,
            relative,
            problem: None,
        });
    }
    skipped_subdirectories
}

/// Whether a directory entry's name has an image extension (and is not one
/// of our own overlays).
pub fn is_image_name(name: &std::ffi::OsStr) -> bool {
    let name = name.to_string_lossy().to_lowercase();
    if name.ends_with(OVERLAY_SUFFIX) {
        return false;
    }
    Path::new(&name)
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| IMAGE_EXTENSIONS.contains(&e))
}

/// The second and later inputs with the same key get `KEY-2`, `KEY-3`, …,
/// skipping any key another input has naturally.
fn assign_unique_keys(inputs: &mut [Input]) {
    let natural: HashSet<PathBuf> = inputs.iter().map(|i| i.key.clone()).collect();
    let mut taken = HashSet::new();
    for input in inputs.iter_mut().filter(|i| i.problem.is_none()) {
        if taken.insert(input.key.clone()) {
            continue;
        }
        let mut n = 2u64;
        let key = loop {
            let candidate = with_suffix(&input.key, &format!("-{n}"));
            if !natural.contains(&candidate) && !taken.contains(&candidate) {
                break candidate;
            }
            n += 1;
        };
        taken.insert(key.clone());
        input.key = key;
    }
}

/// `key` with `suffix` appended to its last component (`a/x` + `.json`).
pub fn with_suffix(key: &Path, suffix: &str) -> PathBuf {
    let mut s = OsString::from(key.as_os_str());
    s.push(suffix);
    PathBuf::from(s)
}

/// Where `--mask-dir` looks for the region of interest of `input`.
pub fn mask_path(mask_dir: &Path, input: &Input) -> PathBuf {
    mask_dir.join(input.relative.with_extension("png"))
}

/// Every name an input goes by (its canonical path, and its directory's
/// canonical path joined with its own name, for symlinks), so that no
/// output replaces one.
pub fn protected_names(inputs: &[Input]) -> HashSet<PathBuf> {
    let mut names = HashSet::new();
    for input in inputs {
        let p = &input.path;
        if let Ok(c) = fs::canonicalize(p) {
            names.insert(c);
        }
        if let Some(name) = p.file_name() {
            let parent = match p.parent() {
                Some(d) if !d.as_os_str().is_empty() => d,
                _ => Path::new("."),
            };
            if let Ok(d) = fs::canonicalize(parent) {
                names.insert(d.join(name));
            }
        }
    }
    names
}

#[cfg(test)]
mod tests {
    use super::*;

    fn input(key: &str) -> Input {
        Input {
            path: PathBuf::from(key),
            key: PathBuf::from(key),
            relative: PathBuf::from(key),
            problem: None,
        }
    }

    #[test]
    fn duplicate_keys_get_numbered_suffixes_in_order() {
        let mut v = vec![
            input("x"),
            input("a/x"),
            input("x"),
            input("x-2"),
            input("x"),
        ];
        assign_unique_keys(&mut v);
        let keys: Vec<_> = v
            .iter()
            .map(|i| i.key.to_string_lossy().into_owned())
            .collect();
        assert_eq!(keys, ["x", "a/x", "x-3", "x-2", "x-4"]);
    }

    #[test]
    fn masks_are_found_by_relative_path_with_png() {
        let mut i = input("a/x");
        i.relative = PathBuf::from("a/x.v2.jpg");
        assert_eq!(mask_path(Path::new("m"), &i), PathBuf::from("m/a/x.v2.png"));
    }

    #[test]
    fn image_names_by_extension_case_insensitive() {
        assert!(is_image_name("a.PNG".as_ref()));
        assert!(is_image_name("a.b.JpEg".as_ref()));
        assert!(is_image_name("x.pbm".as_ref()));
        assert!(!is_image_name("a.txt".as_ref()));
        assert!(!is_image_name("png".as_ref()));
        assert!(!is_image_name("a.overlay.png".as_ref()));
    }
}

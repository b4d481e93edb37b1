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

use optcorner::folder::{Entry, FolderWalk};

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
        let walk = FolderWalk {
            recursive,
            skip: skip_dir,
            also: &[],
        };
        let listing = walk.list(path);
        for entry in listing.entries {
            inputs.push(found_under(path, entry));
        }
        if listing.skipped_subfolders > 0 {
            expanded
                .skipped_subdirectories
                .push((path.to_path_buf(), listing.skipped_subfolders));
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

/// A folder listing's entry as an input: its key is its path under `root`
/// without the extension.
fn found_under(root: &Path, entry: Entry) -> Input {
    let path = match entry {
        Entry::Image(path) => path,
        Entry::Unreadable { folder, error } => {
            return Input {
                path: folder,
                key: PathBuf::new(),
                relative: PathBuf::new(),
                problem: Some(format!("cannot list directory: {error}")),
            }
        }
    };
    let rel = path.strip_prefix(root).unwrap_or(&path);
    let stem = rel.file_stem().map(PathBuf::from).unwrap_or_default();
    let key = match rel.parent() {
        Some(p) => p.join(stem),
        None => stem,
    };
    let relative = rel.to_path_buf();
    Input {
        path,
        key,
        relative,
        problem: None,
    }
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
}

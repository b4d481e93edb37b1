//! A folder's image files, listed the one way every front end lists them
//! (the CLI's `detect`, Python's `list_images`, the Dask example): entries
//! sorted by name, depth first; symlinked files followed, symlinked folders
//! not (no loops); a file is picked by its extension
//! ([`IMAGE_EXTENSIONS`], any case), never one of the CLI's overlays
//! ([`OVERLAY_SUFFIX`]).
//!
//! [`IMAGE_EXTENSIONS`]: crate::image_file::IMAGE_EXTENSIONS
//! [`OVERLAY_SUFFIX`]: crate::image_file::OVERLAY_SUFFIX
//!
//! ```
//! use optcorner::folder::FolderWalk;
//! let listing = FolderWalk::default().list("examples/data".as_ref());
//! assert!(listing.images().any(|p| p.ends_with("blocks.png")));
//! ```

use std::ffi::OsStr;
use std::fs;
use std::io;
use std::path::{Path, PathBuf};

use crate::image_file::{IMAGE_EXTENSIONS, OVERLAY_SUFFIX};

/// How a folder is walked.
#[derive(Clone, Copy, Debug, Default)]
pub struct FolderWalk<'a> {
    /// Descend into subfolders (else they are counted as skipped).
    pub recursive: bool,
    /// A folder never descended into nor counted, by its canonical path
    /// (the CLI's output folder).
    pub skip: Option<&'a Path>,
    /// Extensions picked besides [`IMAGE_EXTENSIONS`], any case (the Dask
    /// example's `npy`).
    pub also: &'a [&'a str],
}

/// One entry of a listing, in the walk's order.
#[derive(Debug)]
pub enum Entry {
    Image(PathBuf),
    /// A folder (the one walked, or one under it) that could not be read.
    Unreadable {
        folder: PathBuf,
        error: io::Error,
    },
}

/// What a walk found.
#[derive(Debug, Default)]
pub struct Listing {
    pub entries: Vec<Entry>,
    /// Subfolders left out for want of [`FolderWalk::recursive`] (not
    /// counting [`FolderWalk::skip`]).
    pub skipped_subfolders: usize,
}

impl Listing {
    /// The image files, in order.
    pub fn images(&self) -> impl Iterator<Item = &Path> {
        self.entries.iter().filter_map(|e| match e {
            Entry::Image(p) => Some(p.as_path()),
            Entry::Unreadable { .. } => None,
        })
    }
}

impl FolderWalk<'_> {
    /// The image files under `folder`.
    pub fn list(&self, folder: &Path) -> Listing {
        let mut listing = Listing::default();
        self.walk(folder, &mut listing);
        listing
    }

    /// Whether a folder entry's name has an image extension (or one of
    /// [`also`](Self::also)) and is not an overlay.
    pub fn picks(&self, name: &OsStr) -> bool {
        let name = name.to_string_lossy().to_lowercase();
        if name.ends_with(OVERLAY_SUFFIX) {
            return false;
        }
        Path::new(&name)
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| {
                IMAGE_EXTENSIONS.contains(&e) || self.also.iter().any(|a| a.eq_ignore_ascii_case(e))
            })
    }

    fn walk(&self, folder: &Path, listing: &mut Listing) {
        let entries = fs::read_dir(folder).and_then(|rd| rd.collect::<io::Result<Vec<_>>>());
        let mut entries = match entries {
            Ok(e) => e,
            Err(error) => {
                let folder = folder.to_path_buf();
                listing.entries.push(Entry::Unreadable { folder, error });
                return;
            }
        };
        entries.sort_by_key(|e| e.file_name());
        for entry in entries {
            let path = entry.path();
            let Ok(file_type) = entry.file_type() else {
                continue;
            };
            if file_type.is_dir() {
                let skipped = self
                    .skip
                    .is_some_and(|s| fs::canonicalize(&path).is_ok_and(|c| c == s));
                if skipped {
                    continue;
                }
                if self.recursive {
                    self.walk(&path, listing);
                } else {
                    listing.skipped_subfolders += 1;
                }
                continue;
            }
            let is_file = file_type.is_file()
                || (file_type.is_symlink() && fs::metadata(&path).is_ok_and(|m| m.is_file()));
            if is_file && self.picks(&entry.file_name()) {
                listing.entries.push(Entry::Image(path));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn image_names_by_extension_case_insensitive() {
        let walk = FolderWalk::default();
        assert!(walk.picks("a.PNG".as_ref()));
        assert!(walk.picks("a.b.JpEg".as_ref()));
        assert!(walk.picks("x.pbm".as_ref()));
        assert!(!walk.picks("a.txt".as_ref()));
        assert!(!walk.picks("png".as_ref()));
        assert!(!walk.picks("a.overlay.png".as_ref()));
        assert!(!walk.picks("a.npy".as_ref()));
        let npy = FolderWalk {
            also: &["NPY"],
            ..walk
        };
        assert!(npy.picks("a.npy".as_ref()));
        assert!(!npy.picks("a.npz".as_ref()));
    }

    #[test]
    fn sorted_depth_first_subfolders_only_when_recursive() {
        let root = std::env::temp_dir().join(format!("optcorner-folder-{}", std::process::id()));
        let _ = fs::remove_dir_all(&root);
        fs::create_dir_all(root.join("b/c")).unwrap();
        fs::create_dir_all(root.join("out")).unwrap();
        for name in [
            "z.png",
            "a.jpg",
            "b/c/x.tif",
            "b/y.pgm",
            "m.txt",
            "out/o.png",
        ] {
            fs::write(root.join(name), b"").unwrap();
        }
        // A symlinked file is listed, a dangling link and a symlinked
        // folder are not.
        #[cfg(unix)]
        {
            use std::os::unix::fs::symlink;
            symlink(root.join("z.png"), root.join("s.png")).unwrap();
            symlink(root.join("gone.png"), root.join("dangling.png")).unwrap();
            symlink(root.join("b"), root.join("linked")).unwrap();
        }
        let names = |l: &Listing| -> Vec<String> {
            l.images()
                .map(|p| p.strip_prefix(&root).unwrap().display().to_string())
                .collect()
        };
        let with_links: &[&str] = if cfg!(unix) {
            &["a.jpg", "s.png", "z.png"]
        } else {
            &["a.jpg", "z.png"]
        };
        let flat = FolderWalk::default().list(&root);
        assert_eq!(names(&flat), with_links);
        assert_eq!(flat.skipped_subfolders, 2);
        let out = fs::canonicalize(root.join("out")).unwrap();
        let skipping = FolderWalk {
            skip: Some(&out),
            ..FolderWalk::default()
        };
        // The skipped folder is not counted as left out.
        assert_eq!(skipping.list(&root).skipped_subfolders, 1);
        let deep = FolderWalk {
            recursive: true,
            ..skipping
        }
        .list(&root);
        let mut want = vec!["a.jpg", "b/c/x.tif", "b/y.pgm"];
        want.extend(&with_links[1..]);
        assert_eq!(names(&deep), want);
        let missing = FolderWalk::default().list(&root.join("nope"));
        assert!(matches!(
            &missing.entries[..],
            [Entry::Unreadable { error, .. }] if error.kind() == io::ErrorKind::NotFound
        ));
        fs::remove_dir_all(&root).unwrap();
    }
}

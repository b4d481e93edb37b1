//! The records `detect` writes (JSON, JSON lines, CSV) and how files are
//! written: to a hidden temporary file in the final directory, then renamed,
//! so no reader ever sees a half-written output.

use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

pub use optcorner::corner_record::{FieldValue, ImageOut, CORNER_FIELDS};
use optcorner::Corner;

/// What `--format` names: how each image's record is written.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// One JSON document per image (on stdout: a single image only).
    Json,
    /// One CSV file per image, or one table on stdout.
    Csv,
    /// One JSON line per image, on stdout or in one file.
    Jsonl,
}

pub fn json_pretty(record: &ImageOut) -> Vec<u8> {
    // Serializing plain structs of numbers and strings cannot fail.
    let mut bytes = serde_json::to_vec_pretty(record).unwrap_or_default();
    bytes.push(b'\n');
    bytes
}

pub fn json_line(record: &ImageOut) -> Vec<u8> {
    let mut bytes = serde_json::to_vec(record).unwrap_or_default();
    bytes.push(b'\n');
    bytes
}

/// The CSV header: `image,` (when `with_image`) then [`CORNER_FIELDS`].
pub fn csv_header(with_image: bool) -> Vec<u8> {
    let mut names: Vec<&str> = CORNER_FIELDS.iter().map(|f| f.name).collect();
    if with_image {
        names.insert(0, "image");
    }
    let mut text = names.join(",");
    text.push('\n');
    text.into_bytes()
}

/// One CSV row per corner, strongest first, starting with the image's path
/// when `image` is given; numbers in the shortest form that reads back to
/// the same `f32`, absent values as empty cells.
pub fn csv_rows(image: Option<&str>, corners: &[Corner]) -> Vec<u8> {
    let mut text = String::new();
    for c in corners {
        let mut cells: Vec<String> = Vec::with_capacity(CORNER_FIELDS.len() + 1);
        if let Some(image) = image {
            cells.push(csv_cell(image));
        }
        cells.extend(CORNER_FIELDS.iter().map(|f| match (f.value)(c) {
            FieldValue::Number(v) => v.to_string(),
            FieldValue::Integer(v) => v.to_string(),
            FieldValue::Text(v) => csv_cell(v),
            FieldValue::Absent => String::new(),
        }));
        text.push_str(&cells.join(","));
        text.push('\n');
    }
    text.into_bytes()
}

/// A per-image CSV file: the header and one row per corner (no image column).
pub fn csv(corners: &[Corner]) -> Vec<u8> {
    let mut bytes = csv_header(false);
    bytes.extend(csv_rows(None, corners));
    bytes
}

/// `text` as a CSV cell (RFC 4180): quoted, with quotes doubled, when it
/// holds a comma, a quote or a line break, or starts or ends with a space.
fn csv_cell(text: &str) -> String {
    let needs_quotes =
        text.contains([',', '"', '\n', '\r']) || text.starts_with(' ') || text.ends_with(' ');
    if needs_quotes {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

/// A file written under a temporary name in its final directory and renamed
/// into place by [`AtomicFile::commit`]; dropped uncommitted, it is removed.
pub struct AtomicFile {
    tmp: PathBuf,
    target: PathBuf,
    file: Option<BufWriter<File>>,
}

impl AtomicFile {
    pub fn create(target: &Path) -> io::Result<AtomicFile> {
        let dir = match target.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        fs::create_dir_all(dir)?;
        let base = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let pid = std::process::id();
        let mut attempt = 0u32;
        loop {
            let tmp = dir.join(format!(".{base}.{pid}.{attempt}.tmp"));
            match File::create_new(&tmp) {
                Ok(f) => {
                    return Ok(AtomicFile {
                        tmp,
                        target: target.to_path_buf(),
                        file: Some(BufWriter::new(f)),
                    })
                }
                Err(e) if e.kind() == io::ErrorKind::AlreadyExists && attempt < 1000 => {
                    attempt += 1
                }
                Err(e) => return Err(e),
            }
        }
    }

    pub fn write_all(&mut self, bytes: &[u8]) -> io::Result<()> {
        match &mut self.file {
            Some(f) => f.write_all(bytes),
            None => Err(io::Error::other("file already committed")),
        }
    }

    /// Flushes, syncs and renames the file into place.
    pub fn commit(mut self) -> io::Result<()> {
        let file = self
            .file
            .take()
            .ok_or_else(|| io::Error::other("file already committed"))?;
        let file = file.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        drop(file);
        fs::rename(&self.tmp, &self.target)
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.file.is_some() || self.tmp.exists() {
            self.file = None;
            let _ = fs::remove_file(&self.tmp);
        }
    }
}

/// Writes `bytes` to `target` atomically, creating its directory.
pub fn write_atomically(target: &Path, bytes: &[u8]) -> io::Result<()> {
    let mut file = AtomicFile::create(target)?;
    file.write_all(bytes)?;
    file.commit()
}

#[cfg(test)]
mod tests {
    use super::*;
    use optcorner::corner_record::CornerOut;
    use optcorner::{CornerAngle, CornerType};

    fn corner(angle: Option<CornerAngle>) -> Corner {
        Corner {
            x: 1.5,
            y: 2.25,
            response: 3.0,
            corner_type: CornerType::ALL[0],
            angle,
        }
    }

    #[test]
    fn json_and_csv_come_from_the_one_field_table() {
        let names: Vec<&str> = CORNER_FIELDS.iter().map(|f| f.name).collect();
        let c = corner(Some(CornerAngle {
            opening_degrees: 90.0,
            bisector_degrees: 45.0,
        }));
        let json = serde_json::to_value(CornerOut(c)).unwrap();
        let keys: Vec<&str> = json
            .as_object()
            .unwrap()
            .keys()
            .map(String::as_str)
            .collect();
        let mut sorted = names.clone();
        sorted.sort_unstable();
        let mut keys_sorted = keys.clone();
        keys_sorted.sort_unstable();
        assert_eq!(keys_sorted, sorted);
        let header = String::from_utf8(csv_header(true)).unwrap();
        assert_eq!(header.trim_end(), format!("image,{}", names.join(",")));
        let row = String::from_utf8(csv_rows(Some("a,b.png"), &[c])).unwrap();
        assert_eq!(row, "\"a,b.png\",1.5,2.25,3,1,quadrant-I,90,45\n");
    }

    #[test]
    fn absent_or_non_finite_angles_are_null_and_empty() {
        for angle in [
            None,
            Some(CornerAngle {
                opening_degrees: f32::NAN,
                bisector_degrees: f32::INFINITY,
            }),
        ] {
            let c = corner(angle);
            let json = serde_json::to_value(CornerOut(c)).unwrap();
            assert!(json["opening_angle"].is_null() && json["bisector"].is_null());
            let row = String::from_utf8(csv_rows(None, &[c])).unwrap();
            assert_eq!(row, "1.5,2.25,3,1,quadrant-I,,\n");
        }
    }

    #[test]
    fn csv_cells_are_quoted_only_when_needed() {
        assert_eq!(csv_cell("in/a.png"), "in/a.png");
        assert_eq!(csv_cell("say \"hi\".png"), "\"say \"\"hi\"\".png\"");
        assert_eq!(csv_cell("two\nlines"), "\"two\nlines\"");
    }
}

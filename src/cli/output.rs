//! The records `detect` writes (JSON, JSON lines, CSV) and how files are
//! written: to a hidden temporary file in the final directory, then renamed,
//! so no reader ever sees a half-written output.

use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

use optcorner::Corner;
use serde::Serialize;

use super::params::Parameters;

/// One image's result: the JSON file's object and the JSON-lines line.
#[derive(Serialize)]
pub struct ImageOut<'a> {
    pub image: &'a str,
    /// Displayed size: after the EXIF orientation.
    pub width: u32,
    pub height: u32,
    /// The EXIF orientation applied before detection (1: none; 6: the
    /// stored pixels were turned 90° clockwise, …). Corners are in the
    /// displayed orientation.
    pub orientation: u8,
    pub corners: Vec<CornerOut>,
    pub parameters: &'a Parameters,
}

#[derive(Serialize)]
pub struct CornerOut {
    pub x: f32,
    pub y: f32,
    pub response: f32,
    #[serde(rename = "type")]
    pub corner_type: u32,
    pub type_name: &'static str,
    /// Degrees between the two edges, through the bright side (null where
    /// unknown).
    pub opening_angle: Option<f32>,
    /// Degrees, counter-clockwise from +x with y up, into the bright side.
    pub bisector: Option<f32>,
}

impl From<&Corner> for CornerOut {
    fn from(c: &Corner) -> Self {
        CornerOut {
            x: c.x,
            y: c.y,
            response: c.response,
            corner_type: c.corner_type.number(),
            type_name: c.corner_type.name(),
            opening_angle: c.angle.map(|a| a.opening_degrees),
            bisector: c.angle.map(|a| a.bisector_degrees),
        }
    }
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

/// `x,y,response,type` and one row per corner, strongest first; numbers in
/// the shortest form that reads back to the same `f32`.
pub fn csv(corners: &[Corner]) -> Vec<u8> {
    let mut text = String::from("x,y,response,type\n");
    for c in corners {
        text.push_str(&format!(
            "{},{},{},{}\n",
            c.x,
            c.y,
            c.response,
            c.corner_type.number()
        ));
    }
    text.into_bytes()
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

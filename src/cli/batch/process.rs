//! One task of a batch, on a worker thread: decode the image (and its
//! mask), detect its corners on the shared engine, and write its files, or
//! return the record that the main thread writes in input order.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use optcorner::{Backend, Corner, Roi};

use super::engine::{Detected, Engine};
use super::task::{Settings, Task};
use crate::cli::decode::{decode, decode_mask, Decoded, MaskImage};
use crate::cli::output::{self, Format, ImageOut};
use crate::cli::overlay;

/// What a worker sends the main thread for one task.
pub struct Outcome {
    pub result: Result<Success, String>,
    /// Printed after the image's own line: what the batch does after a GPU
    /// error.
    pub notice: Option<String>,
}

pub struct Success {
    pub width: u32,
    pub height: u32,
    /// The backend that detected this image's corners.
    pub backend: Backend,
    pub corners: usize,
    /// The record for the main thread to write, where it is not a file of
    /// this task's own.
    pub line: Option<Vec<u8>>,
    pub decode: Duration,
    pub detect: Duration,
    pub write: Duration,
}

pub fn process(task: &Task, engine: &Engine, settings: &Settings) -> Outcome {
    let mut notice = None;
    let result = process_inner(task, engine, settings, &mut notice);
    Outcome { result, notice }
}

/// The task's steps; `notice` is set even where detection fails, since a
/// GPU error is what changes the engine.
fn process_inner(
    task: &Task,
    engine: &Engine,
    settings: &Settings,
    notice: &mut Option<String>,
) -> Result<Success, String> {
    if let Some(problem) = &task.input.problem {
        return Err(problem.clone());
    }
    refuse_protected_targets(task, settings)?;
    let t0 = Instant::now();
    let image = decode(
        &task.input.path,
        settings.max_pixels,
        task.overlay.is_some(),
    )?;
    let own_mask = own_mask(task, settings)?;
    // The image's own mask, else the batch's (`--mask`).
    let roi = region_of_interest(own_mask.as_ref().or(settings.mask.as_ref()), &image)?;
    let decode_time = t0.elapsed();
    let (detected, detect_time, backend, after) = engine.detect(&image.gray, roi);
    *notice = after;
    let detected = detected.map_err(|e| format!("detection failed: {e}"))?;
    refuse_non_finite(&detected.0)?;
    let t_write = Instant::now();
    let line = write_outputs(task, settings, &image, &detected)?;
    Ok(Success {
        width: image.width,
        height: image.height,
        backend,
        corners: detected.0.len(),
        line,
        decode: decode_time,
        detect: detect_time,
        write: t_write.elapsed(),
    })
}

/// No output may replace an input.
fn refuse_protected_targets(task: &Task, settings: &Settings) -> Result<(), String> {
    for (target, shown) in task.record.iter().chain(&task.overlay) {
        if settings.protected.contains(target) {
            return Err(format!(
                "refusing to write {}: that is an input file",
                shown.display()
            ));
        }
    }
    Ok(())
}

/// The task's own mask (`--mask-dir`), as shown, and read.
fn own_mask(task: &Task, settings: &Settings) -> Result<Option<(String, MaskImage)>, String> {
    let Some(path) = &task.mask else {
        return Ok(None);
    };
    decode_mask(path, settings.max_pixels)
        .map(|m| Some((path.display().to_string(), m)))
        .map_err(|e| format!("mask {}: {e}", path.display()))
}

/// The region of interest of `mask` (as shown, and read), which must be
/// the image's size.
fn region_of_interest<'a>(
    mask: Option<&'a (String, MaskImage)>,
    image: &Decoded,
) -> Result<Option<Roi<'a>>, String> {
    let Some((shown, m)) = mask else {
        return Ok(None);
    };
    if (m.width, m.height) != (image.width, image.height) {
        return Err(format!(
            "mask {shown} is {}×{} but the image is {}×{} (as displayed); \
             they must be the same size",
            m.width, m.height, image.width, image.height
        ));
    }
    Roi::new(m.width, m.height, &m.data)
        .map(Some)
        .map_err(|e| format!("mask {shown}: {e}"))
}

/// JSON has no NaN or infinity; never write a record that would need one.
fn refuse_non_finite(corners: &[Corner]) -> Result<(), String> {
    if corners
        .iter()
        .any(|c| !(c.x.is_finite() && c.y.is_finite() && c.response.is_finite()))
    {
        return Err("detection failed: a corner has a non-finite value".into());
    }
    Ok(())
}

/// Writes the task's files (its record, its overlay); returns the record
/// that goes to the batch's sink instead, if any.
fn write_outputs(
    task: &Task,
    settings: &Settings,
    image: &Decoded,
    (corners, thresholds, counts): &Detected,
) -> Result<Option<Vec<u8>>, String> {
    let record = ImageOut::new(
        &task.shown,
        (image.width, image.height),
        image.orientation,
        corners,
        counts,
        thresholds,
        &settings.parameters,
    );
    let mut line = None;
    match (settings.format, &task.record) {
        (Format::Json, Some(t)) => write(t, &output::json_pretty(&record))?,
        (Format::Csv, Some(t)) => write(t, &output::csv(corners))?,
        // On stdout (one image only, see `detect`).
        (Format::Json, None) => line = Some(output::json_pretty(&record)),
        (Format::Csv, None) => line = Some(output::csv_rows(Some(&task.shown), corners)),
        (Format::Jsonl, _) => line = Some(output::json_line(&record)),
    }
    if let (Some(t), Some(original)) = (&task.overlay, &image.original) {
        write(t, &overlay_png(original, corners)?)?;
    }
    Ok(line)
}

/// The image with its corners marked, as PNG.
fn overlay_png(original: &image::DynamicImage, corners: &[Corner]) -> Result<Vec<u8>, String> {
    let canvas = overlay::render(original, corners);
    let mut png = Vec::new();
    let encoder = image::codecs::png::PngEncoder::new_with_quality(
        &mut png,
        image::codecs::png::CompressionType::Fast,
        image::codecs::png::FilterType::Adaptive,
    );
    canvas
        .write_with_encoder(encoder)
        .map_err(|e| format!("cannot encode overlay: {e}"))?;
    Ok(png)
}

/// Writes `bytes` to a task's file (its canonical path, its path as shown).
fn write((target, shown): &(PathBuf, PathBuf), bytes: &[u8]) -> Result<(), String> {
    output::write_atomically(target, bytes)
        .map_err(|e| format!("cannot write {}: {e}", shown.display()))
}

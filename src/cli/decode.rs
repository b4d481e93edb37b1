//! Reading one input: the size from the header first (refusing images over
//! `--max-pixels` before decoding anything), then the pixels, brought to grey
//! at the source's own depth.
//!
//! Colour becomes grey with the image crate's luma weights, Rec. 709
//! (0.2126 R + 0.7152 G + 0.0722 B) applied to the stored values; alpha is
//! dropped. 16-bit sources stay 16-bit (`u16`), float sources stay float
//! (`f32`), everything else is 8-bit.

use std::fs;
use std::path::Path;

use image::{DynamicImage, ImageBuffer, ImageError, ImageReader, Luma};

/// A grey image at its source's depth.
pub enum Gray {
    U8(image::GrayImage),
    U16(ImageBuffer<Luma<u16>, Vec<u16>>),
    F32(ImageBuffer<Luma<f32>, Vec<f32>>),
}

pub struct Decoded {
    pub width: u32,
    pub height: u32,
    pub gray: Gray,
    /// The decoded image itself, kept only when an overlay is wanted.
    pub original: Option<DynamicImage>,
}

/// Reads and decodes `path` (format from its content, else its extension).
pub fn decode(path: &Path, max_pixels: u64, keep_original: bool) -> Result<Decoded, String> {
    let meta = fs::metadata(path).map_err(|e| format!("cannot read: {e}"))?;
    if meta.is_dir() {
        return Err("cannot read: is a directory".into());
    }
    if meta.len() == 0 {
        return Err("cannot decode: the file is empty".into());
    }
    let open = || {
        ImageReader::open(path)
            .and_then(|r| r.with_guessed_format())
            .map_err(|e| format!("cannot read: {e}"))
    };
    let reader = open()?;
    if reader.format().is_none() {
        return Err("cannot decode: not an image format this program reads".into());
    }
    let (width, height) = reader.into_dimensions().map_err(describe)?;
    let pixels = u64::from(width) * u64::from(height);
    if pixels > max_pixels {
        return Err(format!(
            "too large: {width}×{height} exceeds --max-pixels {max_pixels}"
        ));
    }
    let mut reader = open()?;
    // The size was checked above; the crate's default allocation limit
    // (512 MiB) would refuse images below --max-pixels.
    reader.no_limits();
    let image = reader.decode().map_err(describe)?;
    let gray = match &image {
        DynamicImage::ImageLuma16(_)
        | DynamicImage::ImageLumaA16(_)
        | DynamicImage::ImageRgb16(_)
        | DynamicImage::ImageRgba16(_) => Gray::U16(image.to_luma16()),
        DynamicImage::ImageRgb32F(_) | DynamicImage::ImageRgba32F(_) => {
            Gray::F32(image.to_luma32f())
        }
        _ => Gray::U8(image.to_luma8()),
    };
    Ok(Decoded {
        width: image.width(),
        height: image.height(),
        gray,
        original: keep_original.then_some(image),
    })
}

fn describe(e: ImageError) -> String {
    match e {
        ImageError::IoError(e) if e.kind() == std::io::ErrorKind::UnexpectedEof => {
            format!("cannot decode: the file is truncated ({e})")
        }
        ImageError::IoError(e) => format!("cannot read: {e}"),
        other => format!("cannot decode: {other}"),
    }
}

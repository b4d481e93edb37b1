//! Reading one input: the size from the header first (refusing images over
//! `--max-pixels` before decoding anything), then the pixels, brought to grey
//! at the source's own depth.
//!
//! Colour becomes grey with the image crate's luma weights, Rec. 709
//! (0.2126 R + 0.7152 G + 0.0722 B) applied to the stored values; alpha is
//! dropped. 16-bit sources stay 16-bit (`u16`), float sources stay float
//! (`f32`), everything else is 8-bit.
//!
//! An EXIF orientation (JPEG, TIFF, WebP, PNG `eXIf`) is applied after
//! decoding, as photo viewers do, so corners are found and reported in the
//! displayed orientation and the reported size is the displayed one.
//!
//! Only the formats in [`SUPPORTED`] are read; anything else the image crate
//! might recognise (GIF, ICO, TGA, HDR, EXR, DDS, QOI, AVIF, …) is refused as
//! an unsupported format rather than half-supported.

use std::fs;
use std::path::Path;

use image::metadata::Orientation;
use image::{DynamicImage, ImageBuffer, ImageDecoder, ImageError, ImageFormat, ImageReader, Luma};

/// The formats `detect` reads, whatever the file is called.
pub const SUPPORTED: [ImageFormat; 6] = [
    ImageFormat::Png,
    ImageFormat::Jpeg,
    ImageFormat::Tiff,
    ImageFormat::Bmp,
    ImageFormat::Pnm,
    ImageFormat::WebP,
];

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
    /// The EXIF orientation that was applied (1: none), as its EXIF number.
    pub orientation: u8,
    /// The decoded image itself (displayed orientation), kept only when an
    /// overlay is wanted.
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
    let format = match reader.format() {
        None => return Err("cannot decode: not a recognised image format".into()),
        Some(f) if !SUPPORTED.contains(&f) => {
            return Err(format!(
                "unsupported format: {} (supported: PNG, JPEG, TIFF, BMP, PNM, WebP)",
                format_name(f)
            ))
        }
        Some(f) => f,
    };
    let (width, height) = reader.into_dimensions().map_err(describe)?;
    let pixels = u64::from(width) * u64::from(height);
    if pixels > max_pixels {
        return Err(format!(
            "too large: {width}×{height} exceeds --max-pixels {max_pixels}"
        ));
    }
    if format == ImageFormat::Jpeg {
        check_jpeg_complete(path)?;
    }
    let mut reader = open()?;
    // The size was checked above; the crate's default allocation limit
    // (512 MiB) would refuse images below --max-pixels.
    reader.no_limits();
    let mut decoder = reader.into_decoder().map_err(describe)?;
    // Unreadable EXIF is ignored, as viewers do: the pixels are still fine.
    let orientation = decoder.orientation().unwrap_or(Orientation::NoTransforms);
    let mut image = DynamicImage::from_decoder(decoder).map_err(describe)?;
    image.apply_orientation(orientation);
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
        orientation: orientation.to_exif(),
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

fn format_name(format: ImageFormat) -> String {
    format
        .extensions_str()
        .first()
        .map_or_else(|| format!("{format:?}"), |e| e.to_uppercase())
}

/// The JPEG decoder fills a file cut short with grey rather than failing, so
/// a JPEG must have an end-of-image marker after its last start-of-scan
/// (an EXIF thumbnail's own marker comes before; bytes after the end, which
/// some cameras add, are allowed). Inside scan data 0xFF is always stuffed,
/// so neither marker can appear there by chance.
fn check_jpeg_complete(path: &Path) -> Result<(), String> {
    let bytes = fs::read(path).map_err(|e| format!("cannot read: {e}"))?;
    let is = |marker: u8| move |w: &[u8]| w == [0xFF, marker];
    let last_scan = bytes.windows(2).rposition(is(0xDA));
    let complete = last_scan.is_some_and(|s| bytes[s..].windows(2).any(is(0xD9)));
    if complete {
        Ok(())
    } else {
        Err(
            "cannot decode: the JPEG file is truncated (no end of image after its last scan)"
                .into(),
        )
    }
}

/// A region of interest read from an image file: a byte a pixel, nonzero
/// allowed (`--mask`, `--mask-dir`).
pub struct MaskImage {
    pub width: u32,
    pub height: u32,
    pub data: Vec<u8>,
}

/// Reads a mask as [`decode`] reads an image (so its EXIF orientation is
/// applied too, and colour is made grey): any nonzero grey level allows
/// corners; NaN and infinite float pixels forbid them, as they count as 0.
pub fn decode_mask(path: &Path, max_pixels: u64) -> Result<MaskImage, String> {
    let decoded = decode(path, max_pixels, false)?;
    let data = match decoded.gray {
        Gray::U8(i) => i.into_raw(),
        Gray::U16(i) => i.into_raw().into_iter().map(|v| u8::from(v != 0)).collect(),
        Gray::F32(i) => i
            .into_raw()
            .into_iter()
            .map(|v| u8::from(v.is_finite() && v != 0.0))
            .collect(),
    };
    Ok(MaskImage {
        width: decoded.width,
        height: decoded.height,
        data,
    })
}

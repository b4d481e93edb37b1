//! Reading an image file as the CLI's `detect` reads it, for every front end
//! (the CLI, the Python binding's `imread`): the size from the header first
//! (refusing images over a pixel limit before decoding anything), then the
//! pixels, brought to grey at the source's own depth ([`Gray`]).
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
//! Grey and grey-alpha TIFF that the image crate refuses (32-bit float, the
//! `F` mode of Pillow; 16- and 64-bit float; grey-alpha at 8 and 16 bits
//! and in float) are read with the `tiff` crate underneath it: the grey
//! sample of each pixel, alpha dropped, float kept as `f32`.
//!
//! Only the formats in [`SUPPORTED`] are read; anything else the image crate
//! might recognise (GIF, ICO, TGA, HDR, EXR, DDS, QOI, AVIF, …) is refused as
//! an unsupported format rather than half-supported.

/// Extensions of the files a folder's listing picks (by the CLI, the
/// Python package's and the Dask example's), compared case-insensitively.
/// A file named on its own is read whatever its name: the format comes
/// from the content.
pub const IMAGE_EXTENSIONS: [&str; 11] = [
    "png", "jpg", "jpeg", "tif", "tiff", "bmp", "pgm", "ppm", "pnm", "pbm", "webp",
];

/// The pixel limit front ends read files with unless told otherwise (the
/// CLI's `--max-pixels`, Python's `imread`): about a 22 000 × 22 000 image.
pub const DEFAULT_MAX_PIXELS: u64 = 500_000_000;

/// The suffix of the CLI's overlay images, which folder listings skip so
/// that a rerun into the input folder does not read its own overlays.
pub const OVERLAY_SUFFIX: &str = ".overlay.png";

use std::fmt;
use std::fs::{self, File};
use std::io::{self, BufRead, BufReader, Cursor, Seek};
use std::path::Path;

use image::metadata::Orientation;
use image::{
    imageops, DynamicImage, ImageBuffer, ImageDecoder, ImageError, ImageFormat, ImageReader, Luma,
    Pixel, Rgb,
};

use crate::input::Gray;

/// The formats the decoder reads, whatever the file is called.
pub const SUPPORTED: [ImageFormat; 6] = [
    ImageFormat::Png,
    ImageFormat::Jpeg,
    ImageFormat::Tiff,
    ImageFormat::Bmp,
    ImageFormat::Pnm,
    ImageFormat::WebP,
];

/// An image as read: grey at its source's depth, in the displayed
/// orientation.
pub struct Decoded {
    pub width: u32,
    pub height: u32,
    pub gray: Gray,
    /// The EXIF orientation that was applied (1: none), as its EXIF number.
    pub orientation: u8,
    /// The decoded image itself (displayed orientation), kept only when
    /// asked for (the CLI's overlays draw on it).
    pub original: Option<DynamicImage>,
}

/// What went wrong, for callers that sort failures (Python's `OSError`
/// against `ValueError`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DecodeErrorKind {
    /// The file could not be read (missing, a folder, no permission, an
    /// I/O error).
    Read,
    /// The bytes are not a readable image: empty, truncated, corrupt, or
    /// not an image format at all.
    Decode,
    /// A recognised format, or a variant of one, that is not read.
    Unsupported,
    /// More pixels than the limit allows (from the header).
    TooLarge {
        width: u32,
        height: u32,
        max_pixels: u64,
    },
}

/// Why an image could not be read; its text is the CLI's (`cannot read: …`,
/// `cannot decode: …`, `unsupported format: …`, `too large: …`).
#[derive(Debug)]
pub struct DecodeError {
    kind: DecodeErrorKind,
    message: String,
    os_error: Option<i32>,
}

impl DecodeError {
    fn new(kind: DecodeErrorKind, message: impl Into<String>) -> DecodeError {
        DecodeError {
            kind,
            message: message.into(),
            os_error: None,
        }
    }

    fn read(e: &io::Error) -> DecodeError {
        DecodeError {
            kind: DecodeErrorKind::Read,
            message: format!("cannot read: {e}"),
            os_error: e.raw_os_error(),
        }
    }

    pub fn kind(&self) -> DecodeErrorKind {
        self.kind
    }

    /// The operating system's error number, for a [`DecodeErrorKind::Read`]
    /// failure that has one.
    pub fn os_error(&self) -> Option<i32> {
        self.os_error
    }
}

impl fmt::Display for DecodeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for DecodeError {}

/// Reads and decodes the file at `path` (format from its content, else its
/// extension), refusing more than `max_pixels` pixels; `keep_original`
/// keeps the decoded image in [`Decoded::original`].
pub fn read(path: &Path, max_pixels: u64, keep_original: bool) -> Result<Decoded, DecodeError> {
    let meta = fs::metadata(path).map_err(|e| DecodeError::read(&e))?;
    if meta.is_dir() {
        return Err(DecodeError::new(
            DecodeErrorKind::Read,
            "cannot read: is a directory",
        ));
    }
    if meta.len() == 0 {
        return Err(empty());
    }
    let hint = ImageFormat::from_path(path).ok();
    let open = || {
        File::open(path)
            .map(BufReader::new)
            .map_err(|e| DecodeError::read(&e))
    };
    let all_bytes = || fs::read(path).map_err(|e| DecodeError::read(&e));
    decode_from(&open, hint, &all_bytes, max_pixels, keep_original)
}

/// [`read`] for an image already in memory (format from its
/// content).
pub fn read_bytes(
    bytes: &[u8],
    max_pixels: u64,
    keep_original: bool,
) -> Result<Decoded, DecodeError> {
    if bytes.is_empty() {
        return Err(empty());
    }
    let open = || Ok(Cursor::new(bytes));
    let all_bytes = || Ok(bytes.to_vec());
    decode_from(&open, None, &all_bytes, max_pixels, keep_original)
}

fn empty() -> DecodeError {
    DecodeError::new(DecodeErrorKind::Decode, "cannot decode: the file is empty")
}

fn decode_from<R: BufRead + Seek>(
    open: &dyn Fn() -> Result<R, DecodeError>,
    hint: Option<ImageFormat>,
    all_bytes: &dyn Fn() -> Result<Vec<u8>, DecodeError>,
    max_pixels: u64,
    keep_original: bool,
) -> Result<Decoded, DecodeError> {
    let reader = |r: R| {
        let mut reader = ImageReader::new(r);
        if let Some(f) = hint {
            reader.set_format(f);
        }
        reader
            .with_guessed_format()
            .map_err(|e| DecodeError::read(&e))
    };
    let first = reader(open()?)?;
    let format = match first.format() {
        None => {
            return Err(DecodeError::new(
                DecodeErrorKind::Decode,
                "cannot decode: not a recognised image format",
            ))
        }
        Some(f) if !SUPPORTED.contains(&f) => {
            return Err(DecodeError::new(
                DecodeErrorKind::Unsupported,
                format!(
                    "unsupported format: {} (supported: PNG, JPEG, TIFF, BMP, PNM, WebP)",
                    format_name(f)
                ),
            ))
        }
        Some(f) => f,
    };
    let (width, height) = match first.into_dimensions() {
        Ok(size) => size,
        Err(e) if format == ImageFormat::Tiff && is_unsupported(&e) => {
            return grey_tiff(open()?, max_pixels, keep_original).unwrap_or(Err(describe(e)))
        }
        Err(e) => return Err(describe(e)),
    };
    check_size(width, height, max_pixels)?;
    if format == ImageFormat::Jpeg {
        check_jpeg_complete(&all_bytes()?)?;
    }
    let mut reader = reader(open()?)?;
    // The size was checked above; the crate's default allocation limit
    // (512 MiB) would refuse images below the pixel limit.
    reader.no_limits();
    let mut decoder = reader.into_decoder().map_err(describe)?;
    // Unreadable EXIF is ignored, as viewers do: the pixels are still fine.
    let orientation = decoder.orientation().unwrap_or(Orientation::NoTransforms);
    let mut image = DynamicImage::from_decoder(decoder).map_err(describe)?;
    image.apply_orientation(orientation);
    Ok(Decoded {
        width: image.width(),
        height: image.height(),
        gray: Gray::from_dynamic(&image),
        orientation: orientation.to_exif(),
        original: keep_original.then_some(image),
    })
}

fn check_size(width: u32, height: u32, max_pixels: u64) -> Result<(), DecodeError> {
    if u64::from(width) * u64::from(height) > max_pixels {
        return Err(DecodeError::new(
            DecodeErrorKind::TooLarge {
                width,
                height,
                max_pixels,
            },
            format!("too large: {width}×{height} exceeds --max-pixels {max_pixels}"),
        ));
    }
    Ok(())
}

fn is_unsupported(e: &ImageError) -> bool {
    matches!(e, ImageError::Unsupported(_))
}

fn describe(e: ImageError) -> DecodeError {
    match e {
        ImageError::IoError(e) if e.kind() == io::ErrorKind::UnexpectedEof => DecodeError::new(
            DecodeErrorKind::Decode,
            format!("cannot decode: the file is truncated ({e})"),
        ),
        ImageError::IoError(e) => DecodeError::read(&e),
        e @ ImageError::Unsupported(_) => {
            DecodeError::new(DecodeErrorKind::Unsupported, format!("cannot decode: {e}"))
        }
        other => DecodeError::new(DecodeErrorKind::Decode, format!("cannot decode: {other}")),
    }
}

fn describe_tiff(e: tiff::TiffError) -> DecodeError {
    match e {
        tiff::TiffError::IoError(e) => describe(ImageError::IoError(e)),
        tiff::TiffError::UnsupportedError(e) => DecodeError::new(
            DecodeErrorKind::Unsupported,
            format!("cannot decode: TIFF: {e}"),
        ),
        other => DecodeError::new(
            DecodeErrorKind::Decode,
            format!("cannot decode: TIFF: {other}"),
        ),
    }
}

/// A grey or grey-alpha TIFF (one or two samples a pixel, 8 or 16 bits or
/// float) that the image crate refuses, read with the `tiff` crate; `None`
/// where it is none of those (the image crate's refusal then stands).
fn grey_tiff<R: BufRead + Seek>(
    r: R,
    max_pixels: u64,
    keep_original: bool,
) -> Option<Result<Decoded, DecodeError>> {
    use tiff::decoder::{Decoder, DecodingResult, Limits};
    use tiff::tags::{PhotometricInterpretation, Tag};
    // The size is checked below, before any pixel is read.
    let mut decoder = Decoder::new(r).ok()?.with_limits(Limits::unlimited());
    let samples = match decoder.colortype().ok()? {
        tiff::ColorType::Gray(8 | 16 | 32 | 64) => 1,
        tiff::ColorType::Multiband {
            bit_depth: 8 | 16 | 32 | 64,
            num_samples: 2,
        } => 2,
        _ => return None,
    };
    // `tiff` turns WhiteIsZero into BlackIsZero for one sample only.
    let photometric = decoder
        .find_tag_unsigned::<u16>(Tag::PhotometricInterpretation)
        .ok()
        .flatten()
        .and_then(PhotometricInterpretation::from_u16);
    if samples == 2 && photometric != Some(PhotometricInterpretation::BlackIsZero) {
        return None;
    }
    let mut read = || {
        let (width, height) = decoder.dimensions().map_err(describe_tiff)?;
        check_size(width, height, max_pixels)?;
        // Unreadable orientation is ignored, as for the other formats.
        let orientation = decoder
            .find_tag_unsigned::<u16>(Tag::Orientation)
            .ok()
            .flatten()
            .and_then(|v| Orientation::from_exif(v.min(255) as u8))
            .unwrap_or(Orientation::NoTransforms);
        let gray = match decoder.read_image().map_err(describe_tiff)? {
            DecodingResult::U8(v) => grey_of(width, height, samples, &v, |v| v).map(Gray::U8),
            DecodingResult::U16(v) => grey_of(width, height, samples, &v, |v| v).map(Gray::U16),
            DecodingResult::F16(v) => {
                grey_of(width, height, samples, &v, |v| v.to_f32()).map(Gray::F32)
            }
            DecodingResult::F32(v) => grey_of(width, height, samples, &v, |v| v).map(Gray::F32),
            DecodingResult::F64(v) => {
                grey_of(width, height, samples, &v, |v| v as f32).map(Gray::F32)
            }
            _ => {
                return Err(DecodeError::new(
                    DecodeErrorKind::Unsupported,
                    "cannot decode: TIFF of integer samples wider than 16 bits \
                     (8- and 16-bit integer, and float, are read)",
                ))
            }
        }
        .ok_or_else(|| {
            DecodeError::new(
                DecodeErrorKind::Decode,
                "cannot decode: TIFF: the pixel data does not fill the image",
            )
        })?;
        let gray = match gray {
            Gray::U8(i) => Gray::U8(orient(i, orientation)),
            Gray::U16(i) => Gray::U16(orient(i, orientation)),
            Gray::F32(i) => Gray::F32(orient(i, orientation)),
        };
        let original = keep_original.then(|| match &gray {
            Gray::U8(i) => DynamicImage::ImageLuma8(i.clone()),
            Gray::U16(i) => DynamicImage::ImageLuma16(i.clone()),
            // The image crate has no grey float image; overlays only draw
            // on it.
            Gray::F32(i) => {
                DynamicImage::ImageRgb32F(ImageBuffer::from_fn(i.width(), i.height(), |x, y| {
                    Rgb([i.get_pixel(x, y)[0]; 3])
                }))
            }
        });
        Ok(Decoded {
            width: gray.width(),
            height: gray.height(),
            gray,
            orientation: orientation.to_exif(),
            original,
        })
    };
    Some(read())
}

/// The first of every `samples` values of `v` as a `width × height` grey
/// image, converted by `f`; `None` where `v` does not fill it.
fn grey_of<S: Copy, T: image::Primitive>(
    width: u32,
    height: u32,
    samples: usize,
    v: &[S],
    f: impl Fn(S) -> T,
) -> Option<ImageBuffer<Luma<T>, Vec<T>>>
where
    Luma<T>: Pixel<Subpixel = T>,
{
    if v.len() != width as usize * height as usize * samples {
        return None;
    }
    ImageBuffer::from_raw(
        width,
        height,
        v.iter().step_by(samples).map(|&s| f(s)).collect(),
    )
}

/// `image` in the displayed orientation, as
/// [`DynamicImage::apply_orientation`] turns it.
fn orient<T: image::Primitive + 'static>(
    image: ImageBuffer<Luma<T>, Vec<T>>,
    orientation: Orientation,
) -> ImageBuffer<Luma<T>, Vec<T>>
where
    Luma<T>: Pixel<Subpixel = T>,
{
    match orientation {
        Orientation::NoTransforms => image,
        Orientation::Rotate90 => imageops::rotate90(&image),
        Orientation::Rotate180 => imageops::rotate180(&image),
        Orientation::Rotate270 => imageops::rotate270(&image),
        Orientation::FlipHorizontal => imageops::flip_horizontal(&image),
        Orientation::FlipVertical => imageops::flip_vertical(&image),
        Orientation::Rotate90FlipH => imageops::flip_horizontal(&imageops::rotate90(&image)),
        Orientation::Rotate270FlipH => imageops::flip_horizontal(&imageops::rotate270(&image)),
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
fn check_jpeg_complete(bytes: &[u8]) -> Result<(), DecodeError> {
    let is = |marker: u8| move |w: &[u8]| w == [0xFF, marker];
    let last_scan = bytes.windows(2).rposition(is(0xDA));
    let complete = last_scan.is_some_and(|s| bytes[s..].windows(2).any(is(0xD9)));
    if complete {
        Ok(())
    } else {
        Err(DecodeError::new(
            DecodeErrorKind::Decode,
            "cannot decode: the JPEG file is truncated (no end of image after its last scan)",
        ))
    }
}

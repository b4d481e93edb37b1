//! Reading one input, with the library's reader ([`optcorner::image_file`]:
//! the size checked against `--max-pixels` from the header, EXIF
//! orientation applied, grey at the source's depth), and reading a mask.

use std::path::Path;

pub use optcorner::image_file::Decoded;
pub use optcorner::Gray;

/// Reads and decodes `path` (format from its content, else its extension);
/// the error is the CLI's line for it (`cannot read: …`, `too large: …`).
pub fn decode(path: &Path, max_pixels: u64, keep_original: bool) -> Result<Decoded, String> {
    optcorner::image_file::read(path, max_pixels, keep_original).map_err(|e| e.to_string())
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

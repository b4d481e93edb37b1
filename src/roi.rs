//! A region of interest: where corners may be reported.
//!
//! The semantics are those of OpenCV's `goodFeaturesToTrack` mask: the
//! relative threshold's maximum is taken over allowed pixels only; a masked
//! pixel is never listed and never suppresses an allowed neighbour; and a
//! corner whose refined position lands on a masked pixel is dropped. The
//! filters (masks, Gaussian, Sobel, Canny and its thresholds) still read
//! every pixel: the region chooses where corners are reported, it does not
//! crop the image, so a corner just inside the region sees the edges just
//! outside it.

use crate::corner::Corner;
use crate::error::Error;

/// A `width × height` plane of bytes, row-major: nonzero allows corners at a
/// pixel, 0 forbids them. Borrowed, so a mask image is not copied.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Roi<'a> {
    width: u32,
    height: u32,
    data: &'a [u8],
}

impl<'a> Roi<'a> {
    /// `data` must hold exactly `width × height` bytes.
    pub fn new(width: u32, height: u32, data: &'a [u8]) -> Result<Roi<'a>, Error> {
        let expected = width as u64 * height as u64;
        if data.len() as u64 != expected {
            return Err(Error::RoiData {
                width,
                height,
                len: data.len(),
            });
        }
        Ok(Roi {
            width,
            height,
            data,
        })
    }

    pub fn width(&self) -> u32 {
        self.width
    }

    pub fn height(&self) -> u32 {
        self.height
    }

    /// The bytes, row-major.
    pub fn data(&self) -> &'a [u8] {
        self.data
    }

    /// Whether corners are allowed at pixel `(x, y)` (never outside).
    pub fn allows(&self, x: u32, y: u32) -> bool {
        x < self.width
            && y < self.height
            && self.data[(y as u64 * self.width as u64 + x as u64) as usize] != 0
    }

    /// Whether a corner at sub-pixel `(x, y)` (pixel centres at integers)
    /// is allowed: the pixel it rounds to, clamped to the image, since a
    /// refined corner may sit just beyond the border and an all-allowed
    /// region must keep every corner.
    pub fn allows_position(&self, x: f32, y: f32) -> bool {
        if self.width == 0 || self.height == 0 {
            return false;
        }
        let pixel = |v: f32, size: u32| {
            let v = v.round();
            // NaN and negatives go to 0 (`as` saturates).
            (v as u32).min(size - 1)
        };
        self.allows(pixel(x, self.width), pixel(y, self.height))
    }

    /// An error unless the region has the image's size.
    pub fn check_size(&self, width: u32, height: u32) -> Result<(), Error> {
        if (self.width, self.height) == (width, height) {
            return Ok(());
        }
        Err(Error::RoiSize {
            roi_width: self.width,
            roi_height: self.height,
            image_width: width,
            image_height: height,
        })
    }

    /// The last step of a masked run, after refinement and merging: drops
    /// the corners whose position the region forbids.
    pub(crate) fn retain_allowed(&self, corners: &mut Vec<Corner>) {
        corners.retain(|c| self.allows_position(c.x, c.y));
    }
}

impl<'a> From<&'a image::GrayImage> for Roi<'a> {
    fn from(image: &'a image::GrayImage) -> Roi<'a> {
        Roi {
            width: image.width(),
            height: image.height(),
            data: image.as_raw(),
        }
    }
}

impl<'a, 'b> From<&'b Roi<'a>> for Roi<'a> {
    fn from(roi: &'b Roi<'a>) -> Roi<'a> {
        *roi
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_round_to_their_pixel_and_clamp_to_the_image() {
        // 3×2: only (2, 0) and (0, 1) allowed.
        let data = [0, 0, 1, 1, 0, 0];
        let roi = Roi::new(3, 2, &data).unwrap();
        assert!(roi.allows_position(2.0, 0.0));
        assert!(roi.allows_position(1.6, 0.4));
        assert!(!roi.allows_position(1.4, 0.4));
        assert!(roi.allows_position(-0.7, 1.2));
        assert!(roi.allows_position(5.0, -3.0));
        assert!(!roi.allows_position(5.0, 9.0));
        assert!(!roi.allows(3, 0) && !roi.allows(0, 2));
        assert!(!Roi::new(0, 0, &[]).unwrap().allows_position(0.0, 0.0));
    }

    #[test]
    fn wrong_data_length_and_wrong_size_are_errors_naming_both() {
        let e = Roi::new(3, 2, &[0; 5]).unwrap_err().to_string();
        assert!(
            e.contains("3×2") && e.contains('6') && e.contains('5'),
            "{e}"
        );
        let data = [1; 6];
        let e = Roi::new(3, 2, &data)
            .unwrap()
            .check_size(4, 5)
            .unwrap_err()
            .to_string();
        assert!(e.contains("3×2") && e.contains("4×5"), "{e}");
    }
}

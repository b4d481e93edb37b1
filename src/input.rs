//! Grayscale images the detector accepts, and how their values are scaled.
//!
//! Every input is brought to grey levels on a 0–255 scale before anything
//! else, so thresholds mean the same for every pixel type: `u8` as is, `u16`
//! divided by 257 (65535 → 255, no truncation to 8 bits), `f32` multiplied by
//! 255 (so `0.0..=1.0` maps to `0..=255`). Non-finite `f32` pixels (NaN, ±∞)
//! count as 0.

use image::{DynamicImage, ImageBuffer, Luma};

/// The pixels of a grayscale image, borrowed.
#[derive(Clone, Copy, Debug)]
pub enum Pixels<'a> {
    U8(&'a [u8]),
    U16(&'a [u16]),
    F32(&'a [f32]),
}

/// A borrowed grayscale image: what `detect` takes.
#[derive(Clone, Copy, Debug)]
pub struct GrayInput<'a> {
    pub width: u32,
    pub height: u32,
    pub pixels: Pixels<'a>,
}

impl<'a> GrayInput<'a> {
    /// The factor that brings this pixel type to the 0–255 scale.
    pub fn scale(&self) -> f64 {
        match self.pixels {
            Pixels::U8(_) => 1.0,
            Pixels::U16(_) => 1.0 / 257.0,
            Pixels::F32(_) => 255.0,
        }
    }

    /// Pixel `i` (row-major) as stored, before scaling.
    pub fn raw(&self, i: usize) -> f64 {
        match self.pixels {
            Pixels::U8(p) => p[i] as f64,
            Pixels::U16(p) => p[i] as f64,
            Pixels::F32(p) => p[i] as f64,
        }
    }

    pub fn pixel_count(&self) -> usize {
        self.width as usize * self.height as usize
    }
}

/// Images `detect` accepts: the `image` crate's grayscale buffers in `u8`,
/// `u16` and `f32`.
pub trait AsGrayInput {
    fn as_gray_input(&self) -> GrayInput<'_>;
}

impl AsGrayInput for ImageBuffer<Luma<u8>, Vec<u8>> {
    fn as_gray_input(&self) -> GrayInput<'_> {
        GrayInput {
            width: self.width(),
            height: self.height(),
            pixels: Pixels::U8(self.as_raw()),
        }
    }
}

impl AsGrayInput for ImageBuffer<Luma<u16>, Vec<u16>> {
    fn as_gray_input(&self) -> GrayInput<'_> {
        GrayInput {
            width: self.width(),
            height: self.height(),
            pixels: Pixels::U16(self.as_raw()),
        }
    }
}

impl AsGrayInput for ImageBuffer<Luma<f32>, Vec<f32>> {
    fn as_gray_input(&self) -> GrayInput<'_> {
        GrayInput {
            width: self.width(),
            height: self.height(),
            pixels: Pixels::F32(self.as_raw()),
        }
    }
}

impl AsGrayInput for GrayInput<'_> {
    fn as_gray_input(&self) -> GrayInput<'_> {
        *self
    }
}

impl GrayInput<'_> {
    /// The pixels of columns `x0..x1` and rows `y0..y1`, copied at their
    /// depth (a tile's). The rectangle must lie within the image.
    pub fn crop(&self, x0: u32, y0: u32, x1: u32, y1: u32) -> Gray {
        fn part<P: image::Primitive>(
            p: &[P],
            stride: u32,
            (x0, y0): (u32, u32),
            (w, h): (u32, u32),
        ) -> ImageBuffer<Luma<P>, Vec<P>> {
            let mut part = ImageBuffer::new(w, h);
            if w > 0 {
                for (row, out) in part.chunks_exact_mut(w as usize).enumerate() {
                    let start = (y0 as usize + row) * stride as usize + x0 as usize;
                    out.copy_from_slice(&p[start..start + w as usize]);
                }
            }
            part
        }
        let (at, size) = ((x0, y0), (x1 - x0, y1 - y0));
        match self.pixels {
            Pixels::U8(p) => Gray::U8(part(p, self.width, at, size)),
            Pixels::U16(p) => Gray::U16(part(p, self.width, at, size)),
            Pixels::F32(p) => Gray::F32(part(p, self.width, at, size)),
        }
    }
}

/// An owned grayscale image at its source's depth: what the library's
/// decoder ([`crate::image_file`]) returns, the CLI runs and the Python binding
/// hands over, one type for all three.
#[derive(Clone, Debug, PartialEq)]
pub enum Gray {
    U8(ImageBuffer<Luma<u8>, Vec<u8>>),
    U16(ImageBuffer<Luma<u16>, Vec<u16>>),
    F32(ImageBuffer<Luma<f32>, Vec<f32>>),
}

impl Gray {
    /// `image` made grey at its own depth: 16-bit sources stay 16-bit
    /// (`u16`), float sources stay float (`f32`), everything else is 8-bit.
    /// Colour becomes grey with the image crate's luma weights, Rec. 709
    /// (0.2126 R + 0.7152 G + 0.0722 B) on the stored values; alpha is
    /// dropped.
    pub fn from_dynamic(image: &DynamicImage) -> Gray {
        match image {
            DynamicImage::ImageLuma16(_)
            | DynamicImage::ImageLumaA16(_)
            | DynamicImage::ImageRgb16(_)
            | DynamicImage::ImageRgba16(_) => Gray::U16(image.to_luma16()),
            DynamicImage::ImageRgb32F(_) | DynamicImage::ImageRgba32F(_) => {
                Gray::F32(image.to_luma32f())
            }
            _ => Gray::U8(image.to_luma8()),
        }
    }

    pub fn width(&self) -> u32 {
        self.as_gray_input().width
    }

    pub fn height(&self) -> u32 {
        self.as_gray_input().height
    }
}

impl AsGrayInput for Gray {
    fn as_gray_input(&self) -> GrayInput<'_> {
        match self {
            Gray::U8(i) => i.as_gray_input(),
            Gray::U16(i) => i.as_gray_input(),
            Gray::F32(i) => i.as_gray_input(),
        }
    }
}

impl From<ImageBuffer<Luma<u8>, Vec<u8>>> for Gray {
    fn from(image: ImageBuffer<Luma<u8>, Vec<u8>>) -> Gray {
        Gray::U8(image)
    }
}

impl From<ImageBuffer<Luma<u16>, Vec<u16>>> for Gray {
    fn from(image: ImageBuffer<Luma<u16>, Vec<u16>>) -> Gray {
        Gray::U16(image)
    }
}

impl From<ImageBuffer<Luma<f32>, Vec<f32>>> for Gray {
    fn from(image: ImageBuffer<Luma<f32>, Vec<f32>>) -> Gray {
        Gray::F32(image)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_crop_copies_the_rectangle_at_the_image_depth() {
        let wide =
            ImageBuffer::<Luma<u16>, Vec<u16>>::from_fn(7, 5, |x, y| Luma([(1000 * y + x) as u16]));
        let Gray::U16(part) = wide.as_gray_input().crop(2, 1, 6, 4) else {
            panic!("a u16 image crops to u16");
        };
        assert_eq!(part.dimensions(), (4, 3));
        for (x, y, p) in part.enumerate_pixels() {
            assert_eq!(p.0[0], (1000 * (y + 1) + x + 2) as u16, "({x}, {y})");
        }
        let flat = ImageBuffer::<Luma<f32>, Vec<f32>>::from_pixel(3, 3, Luma([0.5]));
        assert!(
            matches!(flat.as_gray_input().crop(0, 0, 3, 1), Gray::F32(p) if p.dimensions() == (3, 1))
        );
    }
}

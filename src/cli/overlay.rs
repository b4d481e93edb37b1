//! `--overlay`: the input with a marker at each corner, and a legend band
//! below it.
//!
//! A busy photo leaves no colour that stands out everywhere, so the photo is
//! drawn in grey at half its contrast (grey levels 64..=191) and every mark
//! is a coloured line between two black ones, with a white halo outside:
//! black shows on light ground, white on dark, the colour on grey. The type
//! is told twice, by shape (the number of quadrants the cone holds) and by
//! colour (the quadrant it starts in), so no mark needs twelve hues told
//! apart; where the opening angle was measured, two rays follow the edges.
//! The band under the image shows each type's mark beside its number, so an
//! overlay explains itself; the image above it keeps its pixels' places.

use image::{DynamicImage, Rgb, RgbImage};
use optcorner::Corner;

/// The colour of the quadrant a type's cone starts in (counter-clockwise,
/// I to IV), shared by the three shapes.
pub const QUADRANT_COLOURS: [(&str, [u8; 3]); 4] = [
    ("red", [255, 40, 40]),
    ("yellow", [255, 220, 0]),
    ("cyan", [0, 220, 255]),
    ("magenta", [255, 60, 255]),
];

/// The marks, by how many quadrants the cone holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Shape {
    /// Types 1–4, one quadrant: a square.
    Square,
    /// Types 5–8, two quadrants: a diamond.
    Diamond,
    /// Types 9–12, three quadrants (reflex): a ring.
    Ring,
}

impl Shape {
    fn of(type_number: u32) -> Shape {
        match type_number {
            1..=4 => Shape::Square,
            5..=8 => Shape::Diamond,
            _ => Shape::Ring,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Shape::Square => "square",
            Shape::Diamond => "diamond",
            Shape::Ring => "ring",
        }
    }
}

/// A type's colour and shape (type numbers 1..=12).
fn style(type_number: u32) -> (Shape, Rgb<u8>) {
    let k = type_number.clamp(1, 12);
    (
        Shape::of(k),
        Rgb(QUADRANT_COLOURS[((k - 1) % 4) as usize].1),
    )
}

/// The mark's radius in pixels, and the length of an edge ray.
const MARKER: i64 = 5;
const RAY: f32 = 14.0;

const BLACK: Rgb<u8> = Rgb([0, 0, 0]);
const WHITE: Rgb<u8> = Rgb([255, 255, 255]);

/// The overlay for `image` and its corners: the image's width, and its
/// height plus the legend band's.
pub fn render(image: &DynamicImage, corners: &[Corner]) -> RgbImage {
    let grey = image.to_luma8();
    let (width, height) = grey.dimensions();
    let band = legend_height(width);
    let mut canvas = RgbImage::from_pixel(width, height + band, Rgb([255, 255, 255]));
    for (x, y, p) in grey.enumerate_pixels() {
        let v = 64 + p.0[0] / 2;
        canvas.put_pixel(x, y, Rgb([v, v, v]));
    }
    // Weakest first, so the strongest corners are drawn on top.
    for c in corners.iter().rev() {
        let (shape, colour) = style(c.corner_type.number());
        let (cx, cy) = (c.x.round() as i64, c.y.round() as i64);
        if let Some(a) = c.angle {
            for side in [-0.5f32, 0.5] {
                let degrees = a.bisector_degrees + side * a.opening_degrees;
                let (s, co) = degrees.to_radians().sin_cos();
                // y up in the angle, y down in the image.
                let end = (c.x + RAY * co, c.y - RAY * s);
                layered(&mut canvas, colour, |canvas, colour, grow| {
                    line(canvas, (c.x, c.y), end, grow, colour)
                });
            }
        }
        layered(&mut canvas, colour, |canvas, colour, grow| {
            mark(canvas, shape, cx, cy, grow, colour)
        });
    }
    draw_legend(&mut canvas, height);
    canvas
}

/// Draws a figure four times, widest first: a white halo two pixels out,
/// black one pixel out, then the figure in its colour.
fn layered(canvas: &mut RgbImage, colour: Rgb<u8>, draw: impl Fn(&mut RgbImage, Rgb<u8>, i64)) {
    draw(canvas, WHITE, 2);
    draw(canvas, BLACK, 1);
    draw(canvas, colour, 0);
}

/// The outline of `shape` around `(cx, cy)`, `grow` pixels thicker on both
/// sides than its one-pixel-wide line.
fn mark(canvas: &mut RgbImage, shape: Shape, cx: i64, cy: i64, grow: i64, colour: Rgb<u8>) {
    let r = MARKER;
    // The diamond reaches r + 1 (its sides then pass the square's corners).
    let reach = r + 1 + grow;
    for dy in -reach..=reach {
        for dx in -reach..=reach {
            let inside = match shape {
                Shape::Square => {
                    let d = dx.abs().max(dy.abs());
                    (d - r).abs() <= grow
                }
                Shape::Diamond => {
                    let d = dx.abs() + dy.abs();
                    (d - r - 1).abs() <= grow
                }
                Shape::Ring => {
                    let d = ((dx * dx + dy * dy) as f32).sqrt();
                    (d - r as f32).abs() <= grow as f32 + 0.5
                }
            };
            if inside {
                put(canvas, cx + dx, cy + dy, colour);
            }
        }
    }
}

/// A line from `a` to `b`, `grow` pixels thicker on each side.
fn line(canvas: &mut RgbImage, a: (f32, f32), b: (f32, f32), grow: i64, colour: Rgb<u8>) {
    let steps = ((b.0 - a.0).abs().max((b.1 - a.1).abs()).ceil() as i64).max(1);
    // The ray starts outside the mark, so the mark stays readable.
    let first = (steps as f32 * (MARKER as f32 + 2.0) / RAY).ceil() as i64;
    for i in first..=steps {
        let t = i as f32 / steps as f32;
        let (x, y) = (
            (a.0 + t * (b.0 - a.0)).round() as i64,
            (a.1 + t * (b.1 - a.1)).round() as i64,
        );
        for dy in -grow..=grow {
            for dx in -grow..=grow {
                put(canvas, x + dx, y + dy, colour);
            }
        }
    }
}

fn put(canvas: &mut RgbImage, x: i64, y: i64, colour: Rgb<u8>) {
    if x >= 0 && y >= 0 && (x as u64) < canvas.width() as u64 && (y as u64) < canvas.height() as u64
    {
        canvas.put_pixel(x as u32, y as u32, colour);
    }
}

/// One legend entry: the mark, a gap, a number of up to two digits.
const ENTRY_WIDTH: u32 = 2 * (MARKER as u32 + 3) + 4 + 2 * DIGIT_WIDTH + 10;
const ENTRY_HEIGHT: u32 = 2 * (MARKER as u32 + 3) + 4;
/// Digits are drawn from a 3×5 font at twice its size.
const DIGIT_SCALE: u32 = 2;
const DIGIT_WIDTH: u32 = 4 * DIGIT_SCALE;

fn entries_per_row(width: u32) -> u32 {
    (width / ENTRY_WIDTH).clamp(1, 12)
}

/// The legend band's height for an image `width` pixels wide: the twelve
/// entries in as few rows as fit.
pub fn legend_height(width: u32) -> u32 {
    12u32.div_ceil(entries_per_row(width)) * ENTRY_HEIGHT
}

fn draw_legend(canvas: &mut RgbImage, top: u32) {
    let per_row = entries_per_row(canvas.width());
    for k in 1..=12u32 {
        let (row, column) = ((k - 1) / per_row, (k - 1) % per_row);
        let x0 = (column * ENTRY_WIDTH) as i64;
        let y0 = (top + row * ENTRY_HEIGHT) as i64;
        let (shape, colour) = style(k);
        let (cx, cy) = (x0 + MARKER + 4, y0 + ENTRY_HEIGHT as i64 / 2);
        layered(canvas, colour, |canvas, colour, grow| {
            mark(canvas, shape, cx, cy, grow, colour)
        });
        let digits = k.to_string();
        let tx = cx + MARKER + 6;
        for (i, d) in digits.bytes().enumerate() {
            digit(
                canvas,
                tx + (i as u32 * DIGIT_WIDTH) as i64,
                cy - (5 * DIGIT_SCALE / 2) as i64,
                d - b'0',
            );
        }
    }
}

/// Rows of a 3×5 font, most significant of three bits on the left.
const FONT: [[u8; 5]; 10] = [
    [0b111, 0b101, 0b101, 0b101, 0b111],
    [0b010, 0b110, 0b010, 0b010, 0b111],
    [0b111, 0b001, 0b111, 0b100, 0b111],
    [0b111, 0b001, 0b011, 0b001, 0b111],
    [0b101, 0b101, 0b111, 0b001, 0b001],
    [0b111, 0b100, 0b111, 0b001, 0b111],
    [0b111, 0b100, 0b111, 0b101, 0b111],
    [0b111, 0b001, 0b010, 0b010, 0b010],
    [0b111, 0b101, 0b111, 0b101, 0b111],
    [0b111, 0b101, 0b111, 0b001, 0b111],
];

fn digit(canvas: &mut RgbImage, x0: i64, y0: i64, d: u8) {
    let s = DIGIT_SCALE as i64;
    for (row, bits) in FONT[d as usize % 10].iter().enumerate() {
        for column in 0..3 {
            if bits & (0b100 >> column) != 0 {
                for dy in 0..s {
                    for dx in 0..s {
                        put(
                            canvas,
                            x0 + column * s + dx,
                            y0 + row as i64 * s + dy,
                            BLACK,
                        );
                    }
                }
            }
        }
    }
}

/// The legend for `--help` and README: shape by quadrant count, colour by
/// first quadrant.
pub fn legend() -> String {
    let shapes = [Shape::Square, Shape::Diamond, Shape::Ring]
        .map(|s| {
            let first = match s {
                Shape::Square => 1,
                Shape::Diamond => 5,
                Shape::Ring => 9,
            };
            format!("types {}-{} {}", first, first + 3, s.name())
        })
        .join(", ");
    let colours = QUADRANT_COLOURS
        .iter()
        .enumerate()
        .map(|(i, (name, [r, g, b]))| {
            format!(
                "{} {name} #{r:02x}{g:02x}{b:02x}",
                ["I", "II", "III", "IV"][i]
            )
        })
        .collect::<Vec<_>>()
        .join(", ");
    format!(
        "shape by the quadrants the bright side holds ({shapes}); colour by the \
         quadrant it starts in, counter-clockwise ({colours}: types 1, 5, 9 start in I, \
         2, 6, 10 in II, ...); rays along the two edges where the opening angle was \
         measured; the photo in grey at half contrast, and a legend band below it"
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_type_has_a_shape_and_colour_of_its_own() {
        let styles: Vec<_> = (1..=12).map(style).collect();
        for (i, a) in styles.iter().enumerate() {
            for b in &styles[i + 1..] {
                assert_ne!(a, b);
            }
        }
    }

    #[test]
    fn the_legend_fits_narrow_images() {
        assert_eq!(legend_height(10_000), ENTRY_HEIGHT);
        assert_eq!(legend_height(1), 12 * ENTRY_HEIGHT);
    }
}

//! `--overlay`: the input as RGB with a marker at each corner, coloured by
//! corner type, like the paper's figures.

use image::{DynamicImage, Rgb, RgbImage};
use optcorner::Corner;

/// One colour per corner type 1..=12 (index 0 is type 1), chosen to be
/// told apart easily; listed in `detect --help`.
pub const TYPE_COLOURS: [(&str, [u8; 3]); 12] = [
    ("red", [230, 25, 75]),
    ("green", [60, 180, 75]),
    ("yellow", [255, 225, 25]),
    ("blue", [0, 130, 200]),
    ("orange", [245, 130, 48]),
    ("purple", [145, 30, 180]),
    ("cyan", [70, 240, 240]),
    ("magenta", [240, 50, 230]),
    ("lime", [210, 245, 60]),
    ("pink", [250, 190, 212]),
    ("teal", [0, 128, 128]),
    ("brown", [170, 110, 40]),
];

/// The marker's half-width in pixels: a 9×9 square outline with a dot in
/// the middle, drawn over a black outline so it shows on any background.
const MARKER: i64 = 4;

/// The overlay for `image` and its corners (same width and height).
pub fn render(image: &DynamicImage, corners: &[Corner]) -> RgbImage {
    let mut canvas = image.to_rgb8();
    // Weakest first, so the strongest corners are drawn on top.
    for c in corners.iter().rev() {
        let index = (c.corner_type.number() as usize).clamp(1, 12) - 1;
        let colour = Rgb(TYPE_COLOURS[index].1);
        let (cx, cy) = (c.x.round() as i64, c.y.round() as i64);
        square(&mut canvas, cx, cy, MARKER + 1, Rgb([0, 0, 0]));
        square(&mut canvas, cx, cy, MARKER - 1, Rgb([0, 0, 0]));
        square(&mut canvas, cx, cy, MARKER, colour);
        put(&mut canvas, cx, cy, colour);
    }
    canvas
}

/// The outline of the square of half-width `r` around `(cx, cy)`, clipped.
fn square(canvas: &mut RgbImage, cx: i64, cy: i64, r: i64, colour: Rgb<u8>) {
    for d in -r..=r {
        put(canvas, cx + d, cy - r, colour);
        put(canvas, cx + d, cy + r, colour);
        put(canvas, cx - r, cy + d, colour);
        put(canvas, cx + r, cy + d, colour);
    }
}

fn put(canvas: &mut RgbImage, x: i64, y: i64, colour: Rgb<u8>) {
    if x >= 0 && y >= 0 && (x as u64) < canvas.width() as u64 && (y as u64) < canvas.height() as u64
    {
        canvas.put_pixel(x as u32, y as u32, colour);
    }
}

/// The legend for `--help`: `1 red #e6194b, 2 green #3cb44b, …`.
pub fn legend() -> String {
    TYPE_COLOURS
        .iter()
        .enumerate()
        .map(|(i, (name, [r, g, b]))| format!("{} {name} #{r:02x}{g:02x}{b:02x}", i + 1))
        .collect::<Vec<_>>()
        .join(", ")
}

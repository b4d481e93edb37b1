use optcorner::{Backend, Detector, DetectorConfig};
fn scene(f: impl Fn(f64, f64) -> bool) -> image::GrayImage {
    image::GrayImage::from_fn(64, 64, |c, r| {
        let mut n = 0;
        for sy in 0..8 {
            for sx in 0..8 {
                let x = c as f64 - 0.5 + (sx as f64 + 0.5) / 8.0;
                let y = r as f64 - 0.5 + (sy as f64 + 0.5) / 8.0;
                n += f(x, y) as u32;
            }
        }
        image::Luma([(50.0 + 100.0 * n as f64 / 64.0).round() as u8])
    })
}
fn main() {
    let d = Detector::new(DetectorConfig::default(), Backend::Reference).unwrap();
    for (name, img) in [
        ("slanted", scene(|x, y| x > 0.4 * y + 10.0)),
        ("slanted 2", scene(|x, y| x > 0.13 * y + 20.0)),
        (
            "disc r20",
            scene(|x, y| (x - 32.0).powi(2) + (y - 30.0).powi(2) < 400.0),
        ),
        (
            "wedge 150",
            scene(|x, y| {
                let (dx, dy) = (x - 20.0, y - 32.0);
                dx > 0.0 && dy.abs() < dx * (75f64.to_radians()).tan() && x < 60.0
            }),
        ),
        (
            "wedge 165",
            scene(|x, y| {
                let (dx, dy) = (x - 20.0, y - 32.0);
                dx > 0.0 && dy.abs() < dx * (82.5f64.to_radians()).tan() && x < 60.0
            }),
        ),
        (
            "wedge 90",
            scene(|x, y| {
                let (dx, dy) = (x - 20.0, y - 32.0);
                dx > 0.0 && dy.abs() < dx && x < 60.0
            }),
        ),
        (
            "disc r10",
            scene(|x, y| (x - 32.0).powi(2) + (y - 30.0).powi(2) < 100.0),
        ),
    ] {
        let c = d.detect(&img).unwrap();
        let pts: Vec<(f32, f32)> = c.iter().map(|k| (k.x, k.y)).collect();
        println!("  ratios {:?}", ratio_at(&img, &pts));
        println!(
            "{name}: {} corners {:?}",
            c.len(),
            c.iter()
                .take(3)
                .map(|k| (k.x, k.y, k.response, k.angle.map(|a| a.opening_degrees)))
                .collect::<Vec<_>>()
        );
    }
}
pub fn ratio_at(img: &image::GrayImage, pts: &[(f32, f32)]) -> Vec<f64> {
    use optcorner::reference::{self, evidence, ReferenceDetector};
    use optcorner::AsGrayInput;
    let r = ReferenceDetector::new(DetectorConfig::default()).unwrap();
    let image = reference::decode(&img.as_gray_input());
    let (g, _, _) = r.edges(&image);
    let t = evidence::structure_tensor(&g, 1.5);
    pts.iter()
        .map(|&(x, y)| {
            // best ratio within 2 px
            let mut best: f64 = 0.0;
            for dy in -2..=2 {
                for dx in -2..=2 {
                    let (c, rr) = (x.round() as i64 + dx, y.round() as i64 + dy);
                    if !t.contains(c, rr) {
                        continue;
                    }
                    let m = t.get(c, rr);
                    let l2 = evidence::smaller_eigenvalue(m);
                    let l1 = m[0] + m[2] - l2;
                    best = best.max((l2 / l1.max(1e-12)).sqrt());
                }
            }
            best
        })
        .collect()
}

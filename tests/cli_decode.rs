//! `optcorner detect` on the grey TIFF variants the image crate refuses
//! (32- and 64-bit float grey, the `F` mode Pillow writes; grey-alpha at 8
//! and 16 bits and in float), written here with the `tiff` crate: each
//! gives the corners of the same picture as an 8-bit PNG, exactly, where
//! the values match exactly (float 0.0 and 1.0 are 8-bit 0 and 255; 16-bit
//! `257 v` is 8-bit `v`), with its Orientation tag applied; and the
//! library's reader returns the stored values themselves (half floats too,
//! in a TIFF written by hand).

use std::fs::File;
use std::path::Path;

use image::{GrayImage, Luma};
use serde_json::Value;
use tiff::encoder::{colortype, TiffEncoder, TiffValue};
use tiff::tags::{PhotometricInterpretation, SampleFormat, Tag};

mod common;
use common::cli::{assert_no_panic, optcorner_bin, stderr};
use common::temp_dir::TempDir;

/// Grey and an alpha sample a pixel, of `BITS` each.
macro_rules! grey_alpha {
    ($name:ident, $inner:ty, $bits:expr, $format:expr) => {
        struct $name;
        impl colortype::ColorType for $name {
            type Inner = $inner;
            const TIFF_VALUE: PhotometricInterpretation = PhotometricInterpretation::BlackIsZero;
            const BITS_PER_SAMPLE: &'static [u16] = &[$bits, $bits];
            const SAMPLE_FORMAT: &'static [SampleFormat] = &[$format, $format];
            fn horizontal_predict(_: &[$inner], _: &mut Vec<$inner>) {
                unreachable!("written without a predictor")
            }
        }
    };
}
grey_alpha!(GrayA8, u8, 8, SampleFormat::Uint);
grey_alpha!(GrayA16, u16, 16, SampleFormat::Uint);
grey_alpha!(GrayA32Float, f32, 32, SampleFormat::IEEEFP);

/// Writes a TIFF of colour type `C` (grey-alpha ones get the ExtraSamples
/// tag), with an Orientation tag if given.
fn write_tiff<C: colortype::ColorType>(
    path: &Path,
    width: u32,
    height: u32,
    data: &[C::Inner],
    orientation: Option<u16>,
) where
    [C::Inner]: TiffValue,
{
    let mut encoder = TiffEncoder::new(File::create(path).unwrap()).unwrap();
    let mut image = encoder.new_image::<C>(width, height).unwrap();
    if C::BITS_PER_SAMPLE.len() == 2 {
        // 2: unassociated alpha.
        image.encoder().write_tag(Tag::ExtraSamples, 2u16).unwrap();
    }
    if let Some(o) = orientation {
        image.encoder().write_tag(Tag::Orientation, o).unwrap();
    }
    image.write_data(data).unwrap();
}

/// A picture of black and white only (so float 0/1 and 8-bit 0/255 are the
/// same values): two rectangles, a triangle and a notch, off-centre so that
/// each orientation moves them.
fn picture() -> GrayImage {
    GrayImage::from_fn(96, 64, |x, y| {
        let (x, y) = (x as i32, y as i32);
        let white = ((10..40).contains(&x) && (8..30).contains(&y) && !(x > 30 && y > 22))
            || ((50..86).contains(&x) && (36..58).contains(&y))
            || (y > 34 && y < 60 && x > 8 && x < 40 && x - 8 < y - 34);
        Luma([if white { 255 } else { 0 }])
    })
}

fn detect_json(dir: &Path, file: &str) -> Value {
    let o = optcorner_bin()
        .current_dir(dir)
        .args([
            "detect",
            file,
            "--out",
            "-",
            "--format",
            "json",
            "--backend",
            "reference",
        ])
        .output()
        .unwrap();
    assert_no_panic(&o);
    assert_eq!(o.status.code(), Some(0), "{file}: {}", stderr(&o));
    serde_json::from_slice(&o.stdout).unwrap()
}

/// The fields of the output that depend on the pixels.
fn result(v: &Value) -> (Value, Value, Value, Value) {
    (
        v["width"].clone(),
        v["height"].clone(),
        v["orientation"].clone(),
        v["corners"].clone(),
    )
}

#[test]
fn grey_float_and_grey_alpha_tiff_give_the_pngs_corners() {
    let t = TempDir::new("grey-tiff");
    let png = picture();
    let (w, h) = png.dimensions();
    png.save(t.join("picture.png")).unwrap();
    let v8 = png.as_raw();
    let f32s: Vec<f32> = v8.iter().map(|&v| f32::from(v) / 255.0).collect();
    let f64s: Vec<f64> = f32s.iter().map(|&v| f64::from(v)).collect();
    let u16s: Vec<u16> = v8.iter().map(|&v| u16::from(v) * 257).collect();
    // An alpha that varies, so that reading it as grey would show.
    let with_alpha = |grey: &[f32]| -> Vec<f32> {
        grey.iter()
            .enumerate()
            .flat_map(|(i, &v)| [v, (i % 7) as f32 / 6.0])
            .collect()
    };
    let interleave_u16: Vec<u16> = u16s
        .iter()
        .enumerate()
        .flat_map(|(i, &v)| [v, (i * 9973 % 65536) as u16])
        .collect();
    let interleave_u8: Vec<u8> = v8
        .iter()
        .enumerate()
        .flat_map(|(i, &v)| [v, (i * 31 % 256) as u8])
        .collect();
    write_tiff::<colortype::Gray32Float>(&t.join("f32.tif"), w, h, &f32s, None);
    write_tiff::<colortype::Gray64Float>(&t.join("f64.tif"), w, h, &f64s, None);
    write_tiff::<GrayA32Float>(&t.join("fa32.tif"), w, h, &with_alpha(&f32s), None);
    write_tiff::<GrayA16>(&t.join("la16.tif"), w, h, &interleave_u16, None);
    write_tiff::<GrayA8>(&t.join("la8.tif"), w, h, &interleave_u8, None);
    let want = result(&detect_json(&t.0, "picture.png"));
    assert!(
        want.3.as_array().unwrap().len() >= 8,
        "the picture has corners: {:?}",
        want.3
    );
    for file in ["f32.tif", "f64.tif", "fa32.tif", "la16.tif", "la8.tif"] {
        assert_eq!(result(&detect_json(&t.0, file)), want, "{file}");
    }

    // Orientation 6 (turn 90° clockwise to display) is applied: the corners
    // are those of the PNG of the turned picture.
    let turned = image::imageops::rotate90(&png);
    turned.save(t.join("turned.png")).unwrap();
    write_tiff::<colortype::Gray32Float>(&t.join("f32-o6.tif"), w, h, &f32s, Some(6));
    write_tiff::<GrayA16>(&t.join("la16-o6.tif"), w, h, &interleave_u16, Some(6));
    let (tw, th, _, corners) = result(&detect_json(&t.0, "turned.png"));
    assert_eq!((tw.as_u64(), th.as_u64()), (Some(h.into()), Some(w.into())));
    for file in ["f32-o6.tif", "la16-o6.tif"] {
        let got = result(&detect_json(&t.0, file));
        assert_eq!(
            got,
            (tw.clone(), th.clone(), Value::from(6), corners.clone()),
            "{file}"
        );
    }
}

#[test]
fn the_reader_keeps_float_values_as_stored() {
    let t = TempDir::new("grey-tiff-values");
    let (w, h) = (7, 5);
    // Values no 8- or 16-bit image holds, beyond 0–1, and non-finite ones.
    let mut values: Vec<f32> = (0..w * h).map(|i| i as f32 * 0.0371 - 0.2).collect();
    values[3] = f32::NAN;
    values[4] = f32::INFINITY;
    write_tiff::<colortype::Gray32Float>(&t.join("f.tif"), w, h, &values, None);
    write_tiff::<GrayA32Float>(
        &t.join("fa.tif"),
        w,
        h,
        &values.iter().flat_map(|&v| [v, 0.5]).collect::<Vec<_>>(),
        None,
    );
    for file in ["f.tif", "fa.tif"] {
        let decoded = optcorner::image_file::read(&t.join(file), u64::MAX, false).unwrap();
        let optcorner::Gray::F32(gray) = decoded.gray else {
            panic!("{file}: not read as float");
        };
        assert_eq!(gray.dimensions(), (w, h), "{file}");
        let same = gray
            .as_raw()
            .iter()
            .zip(&values)
            .all(|(a, b)| a.to_bits() == b.to_bits());
        assert!(same, "{file}: {:?} != {values:?}", gray.as_raw());
    }
    // Half floats (no encoder writes them): eighths, which f16 holds exactly.
    std::fs::write(t.join("f16.tif"), half_float_tiff(w, h)).unwrap();
    let decoded = optcorner::image_file::read(&t.join("f16.tif"), u64::MAX, false).unwrap();
    let optcorner::Gray::F32(gray) = decoded.gray else {
        panic!("f16.tif: not read as float");
    };
    let eighths: Vec<f32> = (0..w * h).map(|i| i as f32 / 8.0).collect();
    assert_eq!(gray.as_raw(), &eighths);
    // The pixel limit is checked on this path too, from the header.
    let o = optcorner_bin()
        .current_dir(&t.0)
        .args(["detect", "f.tif", "--out", "-", "--max-pixels", "34"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("too large: 7×5 exceeds --max-pixels 34"),
        "{}",
        stderr(&o)
    );
}

/// A little-endian grey TIFF of 16-bit IEEE floats, `i / 8` at pixel `i`,
/// written field by field.
fn half_float_tiff(width: u32, height: u32) -> Vec<u8> {
    let n = (width * height) as usize;
    // f16 of i/8 for i < 2048: exponent and mantissa built by hand.
    let half = |i: usize| -> u16 {
        if i == 0 {
            return 0;
        }
        let v = i as f32 / 8.0;
        let e = v.log2().floor() as i32;
        let mantissa = ((v / 2f32.powi(e) - 1.0) * 1024.0).round() as u16;
        (((e + 15) as u16) << 10) | mantissa
    };
    let data: Vec<u8> = (0..n).flat_map(|i| half(i).to_le_bytes()).collect();
    // (tag, type, value): type 3 SHORT, 4 LONG; one value each.
    let entries: [(u16, u16, u32); 10] = [
        (256, 3, width),
        (257, 3, height),
        (258, 3, 16), // BitsPerSample
        (259, 3, 1),  // no compression
        (262, 3, 1),  // BlackIsZero
        (273, 4, 0),  // StripOffsets, set below
        (277, 3, 1),  // SamplesPerPixel
        (278, 3, height),
        (279, 4, data.len() as u32),
        (339, 3, 3), // SampleFormat: IEEE float
    ];
    let data_offset = 8 + 2 + entries.len() as u32 * 12 + 4;
    let mut tiff = b"II*\0".to_vec();
    tiff.extend(8u32.to_le_bytes());
    tiff.extend((entries.len() as u16).to_le_bytes());
    for (tag, kind, value) in entries {
        let value = if tag == 273 { data_offset } else { value };
        tiff.extend(tag.to_le_bytes());
        tiff.extend(kind.to_le_bytes());
        tiff.extend(1u32.to_le_bytes());
        if kind == 3 {
            tiff.extend((value as u16).to_le_bytes());
            tiff.extend([0, 0]);
        } else {
            tiff.extend(value.to_le_bytes());
        }
    }
    tiff.extend(0u32.to_le_bytes());
    tiff.extend(data);
    tiff
}

// What every stage shares, prepended to each stage's file (see
// `src/gpu/shaders.rs`): the one uniform they read, which
// `src/gpu/params.rs` mirrors (a test holds the two to the same fields at
// the same offsets) and the host writes once per run, for the whole image or
// one tile. The constants the stages share with the reference backend come
// before it, written by the host (`contract` in `src/gpu/shaders.rs`).

struct Params {
    // This run's plane: the whole image, or a tile with its apron.
    width: u32,
    height: u32,
    // The plane's place in the whole image.
    origin_x: u32,
    origin_y: u32,
    image_width: u32,
    image_height: u32,
    // The part of the plane whose maximum, histogram and corners count:
    // [core_x0, core_x1) × [core_y0, core_y1).
    core_x0: u32,
    core_y0: u32,
    core_x1: u32,
    core_y1: u32,
    // How the input words hold the pixels (0: u8, 1: u16, 2: f32), and the
    // factor to grey levels.
    format: u32,
    scale: f32,
    // 1: only pixels the region of interest allows count.
    masked: u32,
    border_margin: u32,
    threshold_relative: f32,
    threshold_absolute: f32,
    // cos² of the angle tolerance.
    angle_cos2: f32,
    // Entries in the corner list.
    corner_capacity: u32,
    // Sub-pixel refinement's window radius, pixels. A uniform rather than an
    // override: unrolled, refine's window loops took most of the detector's
    // shader compilation (80 ms on lavapipe), for a stage over a few hundred
    // corners.
    refine_radius: u32,
    // The row length of the planes laid out four pixels to a vec4 (the
    // image, which the sub-mask stage and Sobel read): `width` rounded up to a
    // multiple of 4. On CPU drivers a pass costs its invocations and its
    // loads and stores, each lane by lane, so a vec4 of 4 pixels costs
    // about what one pixel did.
    padded_width: u32,
    // With max_corners, the survivors the strongest.wgsl cut keeps, at
    // least (`shared::strongest::wanted`); 0: no cut.
    strongest_wanted: u32,
    _pad2: u32,
    _pad3: u32,
    _pad4: u32,
}

@group(0) @binding(0) var<uniform> params: Params;

// The maximum's encoding, for the stages that write it (reduce_max.wgsl, or
// evidence.wgsl where it runs) and the one that reads it (candidates.wgsl):
// larger floats map to larger unsigned integers and every float maps above
// 0, so 0 means "no value yet" and atomicMax keeps the largest.
fn ordered(value: f32) -> u32 {
    let bits = bitcast<u32>(value);
    if (bits & 0x80000000u) != 0u {
        return ~bits;
    }
    return bits | 0x80000000u;
}

fn decode_ordered(encoded: u32) -> f32 {
    if (encoded & 0x80000000u) != 0u {
        return bitcast<f32>(encoded & 0x7fffffffu);
    }
    return bitcast<f32>(~encoded);
}

// Whether the region of interest (a byte a pixel, four to a word) allows
// pixel `i`, given its word `roi[i / 4u]`.
fn roi_allows(word: u32, i: u32) -> bool {
    return ((word >> ((i % 4u) * 8u)) & 0xffu) != 0u;
}

// Input stage: raw u8 / u16 / f32 pixels to f32 grey levels on the 0–255 scale.
// Non-finite f32 pixels (NaN, ±∞) become 0: one of them would otherwise turn
// every filter response around it, and the global maximum, into NaN.
// The host uploads the image's bytes as they are, so no per-pixel work runs on
// the CPU; u8 and u16 pixels are unpacked from little-endian u32 words.
//
// The image is laid out four pixels to a vec4, rows `padded_width` long; each
// invocation writes one vec4. Pixels past the row's end repeat its last
// pixel, so that passes reading whole vec4s see the clamped border there.

@group(0) @binding(1) var<storage, read> words: array<u32>;
@group(0) @binding(2) var<storage, read_write> image: array<vec4<f32>>;

// Pixel `i` of the input, row-major without padding.
fn grey_level(i: u32) -> f32 {
    var value: f32;
    switch params.format {
        case 0u: {
            value = f32((words[i / 4u] >> (8u * (i % 4u))) & 0xffu);
        }
        case 1u: {
            value = f32((words[i / 2u] >> (16u * (i % 2u))) & 0xffffu);
        }
        default: {
            let bits = words[i];
            // An exponent of all ones is NaN or ±∞ (tested on the bits, which
            // no float optimisation can assume away).
            if (bits & 0x7f800000u) == 0x7f800000u {
                value = 0.0;
            } else {
                value = bitcast<f32>(bits);
            }
        }
    }
    return value * params.scale;
}

@compute @workgroup_size(16, 16)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let quads = params.padded_width / 4u;
    if id.x >= quads || id.y >= params.height {
        return;
    }
    let row = id.y * params.width;
    let x0 = id.x * 4u;
    let last = params.width - 1u;
    image[id.y * quads + id.x] = vec4<f32>(
        grey_level(row + x0),
        grey_level(row + min(x0 + 1u, last)),
        grey_level(row + min(x0 + 2u, last)),
        grey_level(row + min(x0 + 3u, last)),
    );
}

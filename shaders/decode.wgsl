// Input stage: raw u8 / u16 / f32 pixels to f32 grey levels on the 0–255 scale.
// Non-finite f32 pixels (NaN, ±∞) become 0: one of them would otherwise turn
// every filter response around it, and the global maximum, into NaN.
// The host uploads the image's bytes as they are, so no per-pixel work runs on
// the CPU; u8 and u16 pixels are unpacked from little-endian u32 words.

@group(0) @binding(1) var<storage, read> words: array<u32>;
@group(0) @binding(2) var<storage, read_write> image: array<f32>;

@compute @workgroup_size(16, 16)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= params.width || id.y >= params.height {
        return;
    }
    let i = id.y * params.width + id.x;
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
    image[i] = value * params.scale;
}

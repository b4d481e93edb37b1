//! The Rust side of `shaders/params.wgsl`: the one uniform every stage
//! reads, written once per run (the whole image or one tile).

use bytemuck::{Pod, Zeroable};

use crate::config::{DetectorConfig, GateParams};

/// Mirrors `struct Params` in `shaders/params.wgsl`, field for field (a
/// test compares the two through naga).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub(super) struct Params {
    pub width: u32,
    pub height: u32,
    pub origin_x: u32,
    pub origin_y: u32,
    pub image_width: u32,
    pub image_height: u32,
    pub core_x0: u32,
    pub core_y0: u32,
    pub core_x1: u32,
    pub core_y1: u32,
    pub format: u32,
    pub scale: f32,
    pub masked: u32,
    pub border_margin: u32,
    pub threshold_relative: f32,
    pub threshold_absolute: f32,
    pub angle_cos2: f32,
    pub corner_capacity: u32,
    pub refine_radius: u32,
    pub padded_width: u32,
    pub strongest_wanted: u32,
    pub _pad: [u32; 3],
}

/// Where a run's plane lies in the whole image, and which part of it (the
/// core) counts: for the maximum, the histogram and the listed corners.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Placement {
    pub width: u32,
    pub height: u32,
    pub origin_x: u32,
    pub origin_y: u32,
    pub image_width: u32,
    pub image_height: u32,
    /// `[x0, y0, x1, y1)` in the plane's coordinates.
    pub core: [u32; 4],
}

impl Placement {
    /// The groups of four pixels in a row of the plane: one invocation each
    /// along rows in the stages that take four pixels at a time.
    pub fn quads(&self) -> u32 {
        padded_width(self.width) / 4
    }

    /// The whole image as one plane.
    pub fn whole(width: u32, height: u32) -> Placement {
        Placement {
            width,
            height,
            origin_x: 0,
            origin_y: 0,
            image_width: width,
            image_height: height,
            core: [0, 0, width, height],
        }
    }
}

/// How the input's words hold its pixels, and their factor to grey levels.
#[derive(Clone, Copy, Debug)]
pub(super) struct InputFormat {
    /// 0: u8, 1: u16, 2: f32 (`decode.wgsl`).
    pub format: u32,
    pub scale: f32,
}

/// `width` rounded up to a multiple of 4: the row length of the planes laid
/// out four pixels to a vec4 (`padded_width` in `shaders/params.wgsl`).
pub(super) fn padded_width(width: u32) -> u32 {
    width.div_ceil(4) * 4
}

impl Params {
    pub fn new(
        config: &DetectorConfig,
        at: &Placement,
        input: InputFormat,
        masked: bool,
        corner_capacity: u32,
        strongest_wanted: u32,
    ) -> Params {
        let gate = GateParams::new(config);
        let [core_x0, core_y0, core_x1, core_y1] = at.core;
        Params {
            width: at.width,
            height: at.height,
            origin_x: at.origin_x,
            origin_y: at.origin_y,
            image_width: at.image_width,
            image_height: at.image_height,
            core_x0,
            core_y0,
            core_x1,
            core_y1,
            format: input.format,
            scale: input.scale,
            masked: masked as u32,
            border_margin: gate.border_margin,
            threshold_relative: gate.threshold_relative as f32,
            threshold_absolute: gate.threshold_absolute as f32,
            angle_cos2: gate.angle_cos2 as f32,
            corner_capacity,
            refine_radius: config.refine_radius,
            padded_width: padded_width(at.width),
            strongest_wanted,
            _pad: [0; 3],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every field of the Rust struct with its byte offset, in order.
    fn rust_fields() -> Vec<(&'static str, usize)> {
        macro_rules! fields {
            ($($name:ident),*) => {
                vec![$((stringify!($name), std::mem::offset_of!(Params, $name))),*]
            };
        }
        let mut fields = fields!(
            width,
            height,
            origin_x,
            origin_y,
            image_width,
            image_height,
            core_x0,
            core_y0,
            core_x1,
            core_y1,
            format,
            scale,
            masked,
            border_margin,
            threshold_relative,
            threshold_absolute,
            angle_cos2,
            corner_capacity,
            refine_radius,
            padded_width,
            strongest_wanted
        );
        let pad = std::mem::offset_of!(Params, _pad);
        fields.extend((0..3).map(|i| (["_pad2", "_pad3", "_pad4"][i], pad + 4 * i)));
        fields
    }

    #[test]
    fn the_wgsl_params_and_the_rust_mirror_have_the_same_fields_at_the_same_offsets() {
        let source = include_str!("../../shaders/params.wgsl");
        let module = naga::front::wgsl::parse_str(source).expect("params.wgsl parses");
        let (_, params) = module
            .types
            .iter()
            .find(|(_, t)| t.name.as_deref() == Some("Params"))
            .expect("a struct Params");
        let naga::TypeInner::Struct { members, span } = &params.inner else {
            panic!("Params is not a struct");
        };
        let wgsl: Vec<(String, usize)> = members
            .iter()
            .map(|m| (m.name.clone().unwrap_or_default(), m.offset as usize))
            .collect();
        let rust: Vec<(String, usize)> = rust_fields()
            .into_iter()
            .map(|(n, o)| (n.to_string(), o))
            .collect();
        assert_eq!(wgsl, rust);
        assert_eq!(*span as usize, std::mem::size_of::<Params>());
    }
}

//! The input's pixels, as stored (u8, u16 or f32 words), to f32 grey
//! levels, four pixels to a vec4 (`shaders/decode.wgsl`). Twin:
//! `reference::decode::decode`.

use super::super::context::GpuContext;
use super::super::params::Placement;
use super::super::recorder::StageEncoder;
use super::super::resources::{groups, Buffers};
use super::super::shaders;

pub(in crate::gpu) struct Decode {
    pipeline: wgpu::ComputePipeline,
}

impl Decode {
    pub fn new(c: &GpuContext) -> Decode {
        Decode {
            pipeline: c.compute_pipeline("decode", &shaders::DECODE.source(), &[]),
        }
    }

    pub fn bind(&self, c: &GpuContext, b: &Buffers) -> wgpu::BindGroup {
        c.bind_group(&self.pipeline, &[&b.params, &b.words, &b.image])
    }

    pub fn record(&self, e: &mut StageEncoder, group: &wgpu::BindGroup, at: &Placement) {
        e.dispatch(&self.pipeline, group, groups(at.quads()), groups(at.height));
    }
}

//! The input's pixels, as stored (u8, u16 or f32 words), to f32 grey
//! levels, four pixels to a vec4 (`shaders/decode.wgsl`). Twin:
//! `reference::decode::decode`.

use super::super::context::GpuContext;
use super::super::recorder::StageEncoder;
use super::super::resources::groups;
use super::super::shaders::{shader, Shader};
use super::{Bindings, GpuStage, Run};
use crate::config::DetectorConfig;

pub(in crate::gpu) struct Decode {
    pipeline: wgpu::ComputePipeline,
}

impl GpuStage for Decode {
    const NAME: &'static str = "decode";
    const SHADER: Shader = shader!("decode.wgsl");
    type Groups = wgpu::BindGroup;

    fn new(c: &GpuContext, _: &DetectorConfig) -> Decode {
        Decode {
            pipeline: c.compute_pipeline("decode", &Self::SHADER.source(), &[]),
        }
    }

    fn bind(&self, b: &Bindings) -> wgpu::BindGroup {
        let p = b.buffers;
        b.context
            .bind_group(&self.pipeline, &[&p.params, &p.words, &p.image])
    }

    fn record(&self, e: &mut StageEncoder, group: &wgpu::BindGroup, run: &Run) {
        let at = run.at;
        e.dispatch(&self.pipeline, group, groups(at.quads()), groups(at.height));
    }
}

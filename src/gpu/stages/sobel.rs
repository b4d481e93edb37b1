//! Canny, step 2: the Sobel gradient of the smoothed image. Twin:
//! `reference::canny::sobel`.

use super::super::context::GpuContext;
use super::super::params::Placement;
use super::super::recorder::StageEncoder;
use super::super::resources::{groups, Buffers};
use super::super::shaders;

pub(in crate::gpu) struct Sobel {
    pipeline: wgpu::ComputePipeline,
}

impl Sobel {
    pub fn new(c: &GpuContext) -> Sobel {
        Sobel {
            pipeline: c.compute_pipeline("sobel", shaders::SOBEL, &[]),
        }
    }

    pub fn bind(&self, c: &GpuContext, b: &Buffers) -> wgpu::BindGroup {
        c.bind_group(&self.pipeline, &[&b.params, &b.smoothed, &b.gradient])
    }

    pub fn record(&self, e: &mut StageEncoder, group: &wgpu::BindGroup, at: &Placement) {
        e.dispatch(&self.pipeline, group, groups(at.width), groups(at.height));
    }
}

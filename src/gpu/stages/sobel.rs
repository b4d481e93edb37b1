//! Canny, step 2: the Sobel gradient of the smoothed image. Twin:
//! `reference::sobel::sobel`.

use super::super::context::GpuContext;
use super::super::params::Placement;
use super::super::recorder::StageEncoder;
use super::super::resources::{groups, Buffers};
use super::super::shaders;

/// Rows each invocation writes (`OUTPUTS` in the shader).
const OUTPUTS: u32 = 4;

pub(in crate::gpu) struct Sobel {
    pipeline: wgpu::ComputePipeline,
}

impl Sobel {
    pub fn new(c: &GpuContext) -> Sobel {
        Sobel {
            pipeline: c.compute_pipeline(
                "sobel",
                &shaders::with_const_u32(shaders::SOBEL, "OUTPUTS", OUTPUTS),
                &[],
            ),
        }
    }

    pub fn bind(&self, c: &GpuContext, b: &Buffers) -> wgpu::BindGroup {
        c.bind_group(&self.pipeline, &[&b.params, &b.smoothed, &b.gradient])
    }

    pub fn record(&self, e: &mut StageEncoder, group: &wgpu::BindGroup, at: &Placement) {
        let invocation_rows = at.height.div_ceil(OUTPUTS);
        e.dispatch(
            &self.pipeline,
            group,
            groups(at.quads()),
            groups(invocation_rows),
        );
    }
}

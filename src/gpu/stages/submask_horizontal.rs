//! Paper §6, first separable pass: along each row of the image, the sums
//! of the sub-masks' horizontal profiles. Twin:
//! `reference::submask::horizontal_pass`.

use super::super::context::GpuContext;
use super::super::params::Placement;
use super::super::recorder::StageEncoder;
use super::super::resources::{groups, Buffers};
use super::super::shaders;
use super::with_profiles;
use crate::config::DetectorConfig;

pub(in crate::gpu) struct SubmaskHorizontal {
    pipeline: wgpu::ComputePipeline,
    extension: u32,
}

impl SubmaskHorizontal {
    pub fn new(c: &GpuContext, config: &DetectorConfig) -> SubmaskHorizontal {
        let source = with_profiles(shaders::SUBMASK_HORIZONTAL, config);
        let half_size = [("HALF_SIZE", config.half_size as f64)];
        SubmaskHorizontal {
            pipeline: c.compute_pipeline("submask_horizontal", &source, &half_size),
            extension: config.half_size as u32 + 1,
        }
    }

    pub fn bind(&self, c: &GpuContext, b: &Buffers) -> wgpu::BindGroup {
        c.bind_group(&self.pipeline, &[&b.params, &b.image, &b.horizontal])
    }

    /// Over the extended columns `−W..width` (see [`crate::submask`]).
    pub fn record(&self, e: &mut StageEncoder, group: &wgpu::BindGroup, at: &Placement) {
        let columns = groups(at.width + self.extension);
        e.dispatch(&self.pipeline, group, columns, groups(at.height));
    }
}

//! Paper §6, second separable pass: down each column of the horizontal
//! pass, the sums that complete every block and ray of the twelve masks.
//! Twin: `reference::submask::vertical_pass`.

use super::super::context::GpuContext;
use super::super::params::Placement;
use super::super::recorder::StageEncoder;
use super::super::resources::{groups, Buffers};
use super::super::shaders;
use super::with_profiles;
use crate::config::DetectorConfig;

pub(in crate::gpu) struct SubmaskVertical {
    pipeline: wgpu::ComputePipeline,
    extension: u32,
}

impl SubmaskVertical {
    pub fn new(c: &GpuContext, config: &DetectorConfig) -> SubmaskVertical {
        let source = with_profiles(shaders::SUBMASK_VERTICAL, config);
        let half_size = [("HALF_SIZE", config.half_size as f64)];
        SubmaskVertical {
            pipeline: c.compute_pipeline("submask_vertical", &source, &half_size),
            extension: config.half_size as u32 + 1,
        }
    }

    pub fn bind(&self, c: &GpuContext, b: &Buffers) -> wgpu::BindGroup {
        let planes = [&b.params, &b.horizontal, &b.image, &b.plane_a, &b.plane_b];
        c.bind_group(&self.pipeline, &planes)
    }

    /// Over the extended plane `−W..width × −W..height`.
    pub fn record(&self, e: &mut StageEncoder, group: &wgpu::BindGroup, at: &Placement) {
        let (columns, rows) = (at.width + self.extension, at.height + self.extension);
        e.dispatch(&self.pipeline, group, groups(columns), groups(rows));
    }
}

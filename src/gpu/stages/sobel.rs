//! Canny, steps 1 and 2: the separable Gaussian, along rows then along
//! columns, and the Sobel gradient of the smoothed image, in one pass that
//! keeps the smoothed rows in registers (see `shaders/sobel.wgsl`). Twin:
//! `reference::sobel::smoothed_gradient`.

use super::super::context::GpuContext;
use super::super::params::Placement;
use super::super::recorder::StageEncoder;
use super::super::resources::Buffers;
use super::super::shaders;
use crate::config::DetectorConfig;

/// Rows of the strip each invocation walks down: each strip also smooths
/// the r + 1 rows either side of it that the kernel and Sobel reach, so
/// longer strips waste less, and at 64 a 1080p image still has 136
/// workgroups.
const STRIP_ROWS: u32 = 64;
/// Invocations per workgroup, side by side along a row
/// (`@workgroup_size` in the shader).
const WORKGROUP_COLUMNS: u32 = 64;

pub(in crate::gpu) struct Sobel {
    pipeline: wgpu::ComputePipeline,
}

impl Sobel {
    pub fn new(c: &GpuContext, config: &DetectorConfig) -> Sobel {
        let kernel = config.gaussian_kernel();
        let taps: Vec<String> = kernel.iter().map(|&k| shaders::float(k as f32)).collect();
        let source = shaders::with_const_array(shaders::SOBEL, "KERNEL", "f32", &taps);
        let source = shaders::with_const_u32(&source, "RADIUS", (kernel.len() / 2) as u32);
        let source = shaders::with_const_u32(&source, "STRIP", STRIP_ROWS);
        Sobel {
            pipeline: c.compute_pipeline("sobel", &source, &[]),
        }
    }

    pub fn bind(&self, c: &GpuContext, b: &Buffers) -> wgpu::BindGroup {
        c.bind_group(&self.pipeline, &[&b.params, &b.image, &b.gradient])
    }

    pub fn record(&self, e: &mut StageEncoder, group: &wgpu::BindGroup, at: &Placement) {
        let columns = at.quads().div_ceil(WORKGROUP_COLUMNS);
        let strips = at.height.div_ceil(STRIP_ROWS);
        e.dispatch(&self.pipeline, group, columns, strips);
    }
}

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

/// The columns each invocation walks (`COLUMNS` in the shader, whose
/// layout is for eight).
const COLUMNS: u32 = 8;

pub(in crate::gpu) struct Sobel {
    pipeline: wgpu::ComputePipeline,
}

impl Sobel {
    pub fn new(c: &GpuContext, config: &DetectorConfig) -> Sobel {
        let kernel = config.gaussian_kernel();
        let taps: Vec<String> = kernel.iter().map(|&k| shaders::float(k as f32)).collect();
        let source = shaders::with_const_array(&shaders::SOBEL.source(), "KERNEL", "f32", &taps);
        let source = shaders::with_const_u32(&source, "RADIUS", (kernel.len() / 2) as u32);
        let source = super::with_strip(&source);
        let source = shaders::with_const_u32(&source, "COLUMNS", COLUMNS);
        Sobel {
            pipeline: c.compute_pipeline("sobel", &source, &[]),
        }
    }

    pub fn bind(&self, c: &GpuContext, b: &Buffers) -> wgpu::BindGroup {
        c.bind_group(&self.pipeline, &[&b.params, &b.image, &b.gradient])
    }

    pub fn record(&self, e: &mut StageEncoder, group: &wgpu::BindGroup, at: &Placement) {
        let (columns, strips) = super::strip_groups(at.width.div_ceil(COLUMNS), at);
        e.dispatch(&self.pipeline, group, columns, strips);
    }
}

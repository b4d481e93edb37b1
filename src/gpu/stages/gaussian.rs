//! Canny, step 1: the separable Gaussian, along rows then along columns,
//! over clamped pixels, four pixels to a vec4 (`shaders/gaussian.wgsl`).
//! Twin: `reference::gaussian::gaussian_pass`.

use super::super::context::GpuContext;
use super::super::params::Placement;
use super::super::recorder::StageEncoder;
use super::super::resources::{groups, Buffers};
use super::super::shaders;
use crate::config::DetectorConfig;

/// Rows of vec4s each invocation writes along columns (`OUTPUTS` in the
/// shader; along rows it writes one vec4).
const OUTPUTS: u32 = 4;

pub(in crate::gpu) struct Gaussian {
    /// Along rows, then along columns.
    pipelines: [wgpu::ComputePipeline; 2],
}

impl Gaussian {
    pub fn new(c: &GpuContext, config: &DetectorConfig) -> Gaussian {
        let kernel = config.gaussian_kernel();
        let taps: Vec<String> = kernel.iter().map(|&k| shaders::float(k as f32)).collect();
        let source = shaders::with_const_array(shaders::GAUSSIAN, "KERNEL", "f32", &taps);
        let source = shaders::with_const_u32(&source, "RADIUS", (kernel.len() / 2) as u32);
        let source = shaders::with_const_u32(&source, "OUTPUTS", OUTPUTS);
        let pass = |vertical: bool| {
            let constants = [("VERTICAL", vertical as u8 as f64)];
            c.compute_pipeline("gaussian", &source, &constants)
        };
        Gaussian {
            pipelines: [pass(false), pass(true)],
        }
    }

    pub fn bind(&self, c: &GpuContext, b: &Buffers) -> [wgpu::BindGroup; 2] {
        [
            c.bind_group(&self.pipelines[0], &[&b.params, &b.image, &b.smoothed_rows]),
            c.bind_group(
                &self.pipelines[1],
                &[&b.params, &b.smoothed_rows, &b.smoothed],
            ),
        ]
    }

    pub fn record(&self, e: &mut StageEncoder, bound: &[wgpu::BindGroup; 2], at: &Placement) {
        let [rows, columns] = &self.pipelines;
        e.dispatch(rows, &bound[0], groups(at.quads()), groups(at.height));
        e.dispatch(
            columns,
            &bound[1],
            groups(at.quads()),
            groups(at.height.div_ceil(OUTPUTS)),
        );
    }
}

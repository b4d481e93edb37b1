//! Corner evidence: the structure tensor of the gradient under the window,
//! in one pass that keeps the rows' sums in registers (see
//! `shaders/evidence.wgsl`), its smaller eigenvalue, and the score in place
//! of the cornerness, with the score's maximum (so that `reduce_max` does
//! not run). Twins: `reference::evidence::evidence`,
//! `reference::reduce_max::max_response_within`.

use super::super::context::GpuContext;
use super::super::recorder::StageEncoder;
use super::super::shaders::{self, shader, Shader};
use super::{Bindings, GpuStage, Run, StripGeometry, StripShape};
use crate::config::DetectorConfig;

/// Its strip walk (the shader's columns come in fours).
const STRIPS: StripGeometry = StripGeometry::columns(8, 4);

pub(in crate::gpu) struct Evidence {
    pipeline: wgpu::ComputePipeline,
    strip: StripShape,
}

/// The source with the configuration's window written in.
fn with_window(source: &str, config: &DetectorConfig) -> String {
    let window = config.evidence_window();
    let weights: Vec<String> = window.iter().map(|&w| shaders::float(w as f32)).collect();
    let source = shaders::with_const_array(source, "WINDOW", "f32", &weights);
    shaders::with_const_u32(&source, "RADIUS", (window.len() / 2) as u32)
}

impl GpuStage for Evidence {
    const NAME: &'static str = "evidence";
    const SHADER: Shader = shader!("evidence.wgsl");
    type Groups = wgpu::BindGroup;

    fn runs_with(config: &DetectorConfig) -> bool {
        config.evidence_weight > 0.0
    }

    fn new(c: &GpuContext, config: &DetectorConfig) -> Evidence {
        let source = with_window(&Self::SHADER.source(), config);
        let strip = STRIPS.on(c.summary.geometry);
        let source = strip.written_into(&source, true);
        let constants = [
            ("WEIGHT", config.evidence_weight),
            ("FLOOR_MULTIPLE", config.evidence_noise_multiple),
            ("MIN_RATIO", config.evidence_min_ratio),
        ];
        Evidence {
            pipeline: c.compute_pipeline("evidence", &source, &constants),
            strip,
        }
    }

    fn bind(&self, b: &Bindings) -> wgpu::BindGroup {
        let p = b.buffers;
        let planes = [
            &p.params,
            &p.gradient,
            &b.statistics.thresholds,
            &p.cornerness,
            &p.roi,
            &p.maximum,
        ];
        b.context.bind_group(&self.pipeline, &planes)
    }

    fn record(&self, e: &mut StageEncoder, group: &wgpu::BindGroup, run: &Run) {
        let walks = run.at.width.div_ceil(self.strip.columns);
        let (columns, strips) = self.strip.workgroups(walks, run.at);
        e.encoder.clear_buffer(&run.buffers.maximum, 0, None);
        e.dispatch(&self.pipeline, group, columns, strips);
    }
}

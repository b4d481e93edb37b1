//! Paper §7 step 4 and the edge gate, over the candidates' list: edge
//! gating and gradient-angle gating, into the survivors plane. Twin:
//! `reference::gate::gate_within`.

use super::super::context::GpuContext;
use super::super::recorder::StageEncoder;
use super::super::shaders::{shader, Shader};
use super::{Bindings, GpuStage, Run};
use crate::config::DetectorConfig;

pub(in crate::gpu) struct Gate {
    pipeline: wgpu::ComputePipeline,
}

impl GpuStage for Gate {
    const NAME: &'static str = "gate";
    const SHADER: Shader = shader!("gate.wgsl");
    type Groups = wgpu::BindGroup;

    fn new(c: &GpuContext, config: &DetectorConfig) -> Gate {
        let constants = [
            ("EDGE_RADIUS", config.edge_radius as f64),
            ("EDGE_GATE", config.edge_gate as u8 as f64),
            ("ANGLE_GATE", config.angle_gate as u8 as f64),
        ];
        Gate {
            pipeline: c.compute_pipeline("gate", &Self::SHADER.source(), &constants),
        }
    }

    fn bind(&self, b: &Bindings) -> wgpu::BindGroup {
        let p = b.buffers;
        let planes = [
            &p.params,
            &p.cornerness,
            &p.gradient,
            &p.edges,
            &p.candidate_count,
            &p.pixel_list,
            &p.survivors,
        ];
        b.context.bind_group(&self.pipeline, &planes)
    }

    fn record(&self, e: &mut StageEncoder, group: &wgpu::BindGroup, run: &Run) {
        let dispatches = &run.buffers.dispatches;
        e.dispatch_indirect(&self.pipeline, group, &dispatches.candidates);
    }
}

//! Paper §7 step 4 and the edge gate, over the candidates' list: edge
//! gating and gradient-angle gating, into the survivors plane. Twin:
//! `reference::gate::gate_within`.

use super::super::context::GpuContext;
use super::super::recorder::StageEncoder;
use super::super::resources::Buffers;
use super::super::shaders;
use crate::config::DetectorConfig;

pub(in crate::gpu) struct Gate {
    pipeline: wgpu::ComputePipeline,
}

impl Gate {
    pub fn new(c: &GpuContext, config: &DetectorConfig) -> Gate {
        let constants = [
            ("EDGE_RADIUS", config.edge_radius as f64),
            ("EDGE_GATE", config.edge_gate as u8 as f64),
            ("ANGLE_GATE", config.angle_gate as u8 as f64),
        ];
        Gate {
            pipeline: c.compute_pipeline("gate", &shaders::GATE.source(), &constants),
        }
    }

    pub fn bind(&self, c: &GpuContext, b: &Buffers) -> wgpu::BindGroup {
        let planes = [
            &b.params,
            &b.cornerness,
            &b.gradient,
            &b.edges,
            &b.candidate_count,
            &b.pixel_list,
            &b.survivors,
        ];
        c.bind_group(&self.pipeline, &planes)
    }

    pub fn record(&self, e: &mut StageEncoder, group: &wgpu::BindGroup, b: &Buffers) {
        e.dispatch_indirect(&self.pipeline, group, &b.dispatches.candidates);
    }
}

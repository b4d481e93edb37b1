//! Paper §7 steps 2–3, the cheap half of the gate: threshold, border
//! margin, region of interest. Lists the pixels that pass, and clears the
//! survivors plane (a fill, cheaper than a store per invocation). Twin:
//! `reference::candidates::candidates`.

use super::super::context::GpuContext;
use super::super::recorder::StageEncoder;
use super::super::resources::groups;
use super::super::shaders::{shader, Shader};
use super::{Bindings, GpuStage, Run};
use crate::config::DetectorConfig;

pub(in crate::gpu) struct Candidates {
    pipeline: wgpu::ComputePipeline,
}

pub(in crate::gpu) struct CandidateGroups {
    list: wgpu::BindGroup,
    workgroups: wgpu::BindGroup,
}

impl GpuStage for Candidates {
    const NAME: &'static str = "candidates";
    const SHADER: Shader = shader!("candidates.wgsl");
    type Groups = CandidateGroups;

    fn new(c: &GpuContext, _: &DetectorConfig) -> Candidates {
        Candidates {
            pipeline: c.compute_pipeline("candidates", &Self::SHADER.source(), &[]),
        }
    }

    fn bind(&self, b: &Bindings) -> CandidateGroups {
        let (c, p) = (b.context, b.buffers);
        let planes = [
            &p.params,
            &p.cornerness,
            &p.maximum,
            &p.roi,
            &p.candidate_count,
            &p.pixel_list,
        ];
        CandidateGroups {
            list: c.bind_group(&self.pipeline, &planes),
            workgroups: b
                .lists
                .bind(c, &p.candidate_count, &p.dispatches.candidates),
        }
    }

    fn record(&self, e: &mut StageEncoder, g: &CandidateGroups, run: &Run) {
        let (b, at) = (run.buffers, run.at);
        e.encoder.clear_buffer(&b.candidate_count, 0, None);
        e.encoder.clear_buffer(&b.survivors, 0, None);
        e.dispatch(
            &self.pipeline,
            &g.list,
            groups(at.quads()),
            groups(at.height),
        );
        run.lists.record(e, &g.workgroups);
    }
}

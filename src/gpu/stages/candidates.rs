//! Paper §7 steps 2–3, the cheap half of the gate: threshold, border
//! margin, region of interest. Lists the pixels that pass, and clears the
//! survivors plane (a fill, cheaper than a store per invocation). Twin:
//! `reference::candidates::candidates`.

use super::super::context::GpuContext;
use super::super::params::Placement;
use super::super::recorder::StageEncoder;
use super::super::resources::{groups, Buffers};
use super::super::shaders;
use super::list_dispatch::ListDispatch;

pub(in crate::gpu) struct Candidates {
    pipeline: wgpu::ComputePipeline,
}

pub(in crate::gpu) struct CandidateGroups {
    list: wgpu::BindGroup,
    workgroups: wgpu::BindGroup,
}

impl Candidates {
    pub fn new(c: &GpuContext) -> Candidates {
        Candidates {
            pipeline: c.compute_pipeline("candidates", &shaders::CANDIDATES.source(), &[]),
        }
    }

    pub fn bind(&self, c: &GpuContext, b: &Buffers, lists: &ListDispatch) -> CandidateGroups {
        let planes = [
            &b.params,
            &b.cornerness,
            &b.maximum,
            &b.roi,
            &b.candidate_count,
            &b.pixel_list,
        ];
        CandidateGroups {
            list: c.bind_group(&self.pipeline, &planes),
            workgroups: lists.bind(c, &b.candidate_count, &b.dispatches.candidates),
        }
    }

    pub fn record(
        &self,
        e: &mut StageEncoder,
        g: &CandidateGroups,
        b: &Buffers,
        lists: &ListDispatch,
        at: &Placement,
    ) {
        e.encoder.clear_buffer(&b.candidate_count, 0, None);
        e.encoder.clear_buffer(&b.survivors, 0, None);
        e.dispatch(
            &self.pipeline,
            &g.list,
            groups(at.quads()),
            groups(at.height),
        );
        lists.record(e, &g.workgroups);
    }
}

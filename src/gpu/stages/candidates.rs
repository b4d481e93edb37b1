//! Paper §7 steps 2–3, the cheap half of the gate: threshold, border
//! margin, region of interest (and with `max_corners`, the strongest cut:
//! see `strongest`). Lists the pixels that pass, and clears the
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
            pipeline: Candidates::pipeline(c, false),
        }
    }

    fn bind(&self, b: &Bindings) -> CandidateGroups {
        let (c, p) = (b.context, b.buffers);
        CandidateGroups {
            list: Candidates::bind_group(b, &self.pipeline),
            workgroups: b
                .lists
                .bind(c, &p.candidate_count, &p.dispatches.candidates),
        }
    }

    fn record(&self, e: &mut StageEncoder, g: &CandidateGroups, run: &Run) {
        // The cut, where the strongest stage found one, is already in `cut`.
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

impl Candidates {
    /// `candidates.wgsl` listing the pixels that pass (at or above the
    /// strongest cut), or, `counting`, adding them to the histogram of
    /// responses that the strongest stage finds the cut from.
    pub fn pipeline(c: &GpuContext, counting: bool) -> wgpu::ComputePipeline {
        let constants = [("COUNT", counting as u8 as f64)];
        c.compute_pipeline("candidates", &Self::SHADER.source(), &constants)
    }

    /// Its bindings, for either pipeline.
    pub fn bind_group(b: &Bindings, pipeline: &wgpu::ComputePipeline) -> wgpu::BindGroup {
        let p = b.buffers;
        let planes = [
            &p.params,
            &p.cornerness,
            &p.maximum,
            &p.roi,
            &p.candidate_count,
            &p.pixel_list,
            &p.response_histogram,
            &p.cut,
        ];
        b.context.bind_group(pipeline, &planes)
    }
}

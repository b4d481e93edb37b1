//! With `max_corners`, the cut below which candidates are not listed
//! (`shared::strongest`): the candidates' responses counted into a
//! histogram (`candidates.wgsl`, counting: the candidate rule stays in one
//! file), then the cut from it (`strongest.wgsl`). Twin:
//! `reference::strongest::cut`.

use super::super::context::GpuContext;
use super::super::recorder::StageEncoder;
use super::super::resources::groups;
use super::super::shaders::{shader, Shader};
use super::candidates::Candidates;
use super::{Bindings, GpuStage, Run};
use crate::config::DetectorConfig;

pub(in crate::gpu) struct Strongest {
    /// Counts the candidates into the histogram (`candidates.wgsl`).
    count: wgpu::ComputePipeline,
    /// Finds the cut.
    find_cut: wgpu::ComputePipeline,
}

pub(in crate::gpu) struct StrongestGroups {
    count: wgpu::BindGroup,
    find_cut: wgpu::BindGroup,
}

impl GpuStage for Strongest {
    const NAME: &'static str = "strongest";
    const SHADER: Shader = shader!("strongest.wgsl");
    const WHOLE_IMAGE: bool = true;
    type Groups = StrongestGroups;

    fn runs_with(config: &DetectorConfig) -> bool {
        config.max_corners.is_some()
    }

    fn new(c: &GpuContext, _: &DetectorConfig) -> Strongest {
        Strongest {
            count: Candidates::pipeline(c, true),
            find_cut: c.compute_pipeline("strongest", &Self::SHADER.source(), &[]),
        }
    }

    fn bind(&self, b: &Bindings) -> StrongestGroups {
        let p = b.buffers;
        StrongestGroups {
            count: Candidates::bind_group(b, &self.count),
            find_cut: b
                .context
                .bind_group(&self.find_cut, &[&p.params, &p.response_histogram, &p.cut]),
        }
    }

    fn record(&self, e: &mut StageEncoder, g: &StrongestGroups, run: &Run) {
        let (b, at) = (run.buffers, run.at);
        e.encoder.clear_buffer(&b.response_histogram, 0, None);
        e.dispatch(&self.count, &g.count, groups(at.quads()), groups(at.height));
        e.dispatch(&self.find_cut, &g.find_cut, 1, 1);
    }
}

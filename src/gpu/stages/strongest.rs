//! With `max_corners`, the cut below which survivors are neither selected
//! nor refined (`shared::strongest`): a histogram of the survivors'
//! responses over the candidates' list, then the cut from it. Twin:
//! `reference::strongest::cut`.

use super::super::context::GpuContext;
use super::super::recorder::StageEncoder;
use super::super::shaders::{shader, Shader};
use super::{Bindings, GpuStage, Run};
use crate::config::DetectorConfig;

pub(in crate::gpu) struct Strongest {
    /// Counts the survivors into the histogram.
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
    type Groups = StrongestGroups;

    fn runs_with(config: &DetectorConfig) -> bool {
        config.max_corners.is_some()
    }

    fn new(c: &GpuContext, _: &DetectorConfig) -> Strongest {
        let pass = |find_cut: bool| {
            let constants = [("FIND_CUT", find_cut as u8 as f64)];
            c.compute_pipeline("strongest", &Self::SHADER.source(), &constants)
        };
        Strongest {
            count: pass(false),
            find_cut: pass(true),
        }
    }

    fn bind(&self, b: &Bindings) -> StrongestGroups {
        let p = b.buffers;
        let planes = [
            &p.params,
            &p.survivors,
            &p.candidate_count,
            &p.pixel_list,
            &p.response_histogram,
            &p.cut,
        ];
        StrongestGroups {
            count: b.context.bind_group(&self.count, &planes),
            find_cut: b.context.bind_group(&self.find_cut, &planes),
        }
    }

    fn record(&self, e: &mut StageEncoder, g: &StrongestGroups, run: &Run) {
        let b = run.buffers;
        e.encoder.clear_buffer(&b.response_histogram, 0, None);
        e.dispatch_indirect(&self.count, &g.count, &b.dispatches.candidates);
        e.dispatch(&self.find_cut, &g.find_cut, 1, 1);
    }
}

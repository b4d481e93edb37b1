//! Canny, step 3: non-maximum suppression across the edge and the double
//! threshold, into edge classes, listing the weak pixels for hysteresis.
//! Twin: `reference::canny_nms::non_maximum_suppression`.

use super::super::context::GpuContext;
use super::super::params::Placement;
use super::super::recorder::StageEncoder;
use super::super::resources::{groups, Buffers};
use super::super::shaders::{shader, Shader};
use super::{Bindings, GpuStage, Run};
use crate::config::DetectorConfig;

pub(in crate::gpu) struct CannyNms {
    /// Classify, then list the weak pixels.
    classify: wgpu::ComputePipeline,
    /// List the weak pixels of the classes as they are.
    list: wgpu::ComputePipeline,
}

pub(in crate::gpu) struct CannyNmsGroups {
    classify: wgpu::BindGroup,
    list: wgpu::BindGroup,
}

impl GpuStage for CannyNms {
    const NAME: &'static str = "canny nms";
    const SHADER: Shader = shader!("canny_nms.wgsl");
    const WHOLE_IMAGE: bool = true;
    type Groups = CannyNmsGroups;

    fn runs_with(config: &DetectorConfig) -> bool {
        config.gates_read_edges()
    }

    fn new(c: &GpuContext, _: &DetectorConfig) -> CannyNms {
        let pass = |classify: bool| {
            let constants = [("CLASSIFY", classify as u8 as f64)];
            c.compute_pipeline("canny_nms", &Self::SHADER.source(), &constants)
        };
        CannyNms {
            classify: pass(true),
            list: pass(false),
        }
    }

    fn bind(&self, b: &Bindings) -> CannyNmsGroups {
        let p = b.buffers;
        let planes = [
            &p.params,
            &p.gradient,
            &p.edges,
            &b.statistics.thresholds,
            &p.weak_count,
            &p.pixel_list,
        ];
        CannyNmsGroups {
            classify: b.context.bind_group(&self.classify, &planes),
            list: b.context.bind_group(&self.list, &planes),
        }
    }

    /// Classifies the pixels and lists the weak ones.
    fn record(&self, e: &mut StageEncoder, g: &CannyNmsGroups, run: &Run) {
        self.record_pass(e, &self.classify, &g.classify, run.buffers, run.at);
    }
}

impl CannyNms {
    /// Lists the weak pixels of the classes as they are (for tiles, whose
    /// classes the host writes, and for runs that go on from the host,
    /// where the candidates have taken the list's place).
    pub fn record_weak_list(
        &self,
        e: &mut StageEncoder,
        g: &CannyNmsGroups,
        b: &Buffers,
        at: &Placement,
    ) {
        self.record_pass(e, &self.list, &g.list, b, at);
    }

    fn record_pass(
        &self,
        e: &mut StageEncoder,
        pipeline: &wgpu::ComputePipeline,
        group: &wgpu::BindGroup,
        b: &Buffers,
        at: &Placement,
    ) {
        e.encoder.clear_buffer(&b.weak_count, 0, None);
        e.dispatch(pipeline, group, groups(at.quads()), groups(at.height));
    }
}

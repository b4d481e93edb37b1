//! Canny, step 4: hysteresis, in place on the edge classes: passes over
//! the list of weak pixels that `canny_nms` writes, alternating
//! direction, each run only while the one before it changed something
//! (`go`, a copy of `changed`). Twin:
//! `reference::hysteresis::hysteresis`.

use super::super::context::GpuContext;
use super::super::recorder::StageEncoder;
use super::super::resources::Buffers;
use super::super::shaders::{shader, Shader};
use super::list_dispatch::ListDispatch;
use super::{Bindings, GpuStage, Run};
use crate::config::DetectorConfig;

pub(in crate::gpu) struct Hysteresis {
    /// Forward and backward through the list.
    passes: [wgpu::ComputePipeline; 2],
}

pub(in crate::gpu) struct HysteresisGroups {
    workgroups: wgpu::BindGroup,
    passes: [wgpu::BindGroup; 2],
}

impl GpuStage for Hysteresis {
    const NAME: &'static str = "hysteresis";
    const SHADER: Shader = shader!("hysteresis.wgsl");
    const WHOLE_IMAGE: bool = true;
    type Groups = HysteresisGroups;

    fn runs_with(config: &DetectorConfig) -> bool {
        config.gates_read_edges()
    }

    fn new(c: &GpuContext, _: &DetectorConfig) -> Hysteresis {
        let pass = |backwards: bool| {
            let constants = [("BACKWARDS", backwards as u8 as f64)];
            c.compute_pipeline("hysteresis", &Self::SHADER.source(), &constants)
        };
        Hysteresis {
            passes: [pass(false), pass(true)],
        }
    }

    fn bind(&self, b: &Bindings) -> HysteresisGroups {
        let (c, p) = (b.context, b.buffers);
        let pass = [
            &p.params,
            &p.edges,
            &p.weak_count,
            &p.pixel_list,
            &p.changed,
            &p.go,
        ];
        HysteresisGroups {
            workgroups: b.lists.bind(c, &p.weak_count, &p.dispatches.weak),
            passes: self.passes.each_ref().map(|pipeline| c.bind_group(pipeline, &pass)),
        }
    }

    /// The passes' workgroups, then as many passes as the run records ahead.
    fn record(&self, e: &mut StageEncoder, g: &HysteresisGroups, run: &Run) {
        self.record_workgroups(e, g, run.lists);
        self.record_passes(e, g, run.buffers, run.hysteresis_passes);
    }
}

impl Hysteresis {
    /// The passes' workgroup count, from the weak pixels' count.
    pub fn record_workgroups(
        &self,
        e: &mut StageEncoder,
        g: &HysteresisGroups,
        lists: &ListDispatch,
    ) {
        lists.record(e, &g.workgroups);
    }

    /// `passes` passes, forward and backward in turn, each after a copy of
    /// `changed` into `go`: a pass runs only if the one before it changed
    /// something, so the passes after the fixed point cost next to
    /// nothing (one pass with no change is the fixed point: every weak
    /// pixel was judged against its neighbours as they stand).
    pub fn record_passes(
        &self,
        e: &mut StageEncoder,
        g: &HysteresisGroups,
        b: &Buffers,
        passes: usize,
    ) {
        for i in 0..passes {
            e.encoder.copy_buffer_to_buffer(&b.changed, 0, &b.go, 0, 4);
            e.encoder.clear_buffer(&b.changed, 0, None);
            let direction = i % 2;
            let (pipeline, group) = (&self.passes[direction], &g.passes[direction]);
            e.dispatch_indirect(pipeline, group, &b.dispatches.weak);
        }
    }
}

//! Canny, step 4: hysteresis, in place on the edge classes: passes over
//! the list of weak pixels that `canny_nms` writes, alternating
//! direction, each run only while the one before it changed something
//! (`go`, a copy of `changed`). Twin:
//! `reference::hysteresis::hysteresis`.

use super::super::context::GpuContext;
use super::super::recorder::StageEncoder;
use super::super::resources::Buffers;
use super::super::shaders;
use super::list_dispatch::ListDispatch;

pub(in crate::gpu) struct Hysteresis {
    /// Forward and backward through the list.
    passes: [wgpu::ComputePipeline; 2],
}

pub(in crate::gpu) struct HysteresisGroups {
    workgroups: wgpu::BindGroup,
    passes: [wgpu::BindGroup; 2],
}

impl Hysteresis {
    pub fn new(c: &GpuContext) -> Hysteresis {
        let pass = |backwards: bool| {
            let constants = [("BACKWARDS", backwards as u8 as f64)];
            c.compute_pipeline("hysteresis", &shaders::HYSTERESIS.source(), &constants)
        };
        Hysteresis {
            passes: [pass(false), pass(true)],
        }
    }

    pub fn bind(&self, c: &GpuContext, b: &Buffers, lists: &ListDispatch) -> HysteresisGroups {
        let pass = [
            &b.params,
            &b.edges,
            &b.weak_count,
            &b.pixel_list,
            &b.changed,
            &b.go,
        ];
        HysteresisGroups {
            workgroups: lists.bind(c, &b.weak_count, &b.dispatches.weak),
            passes: self.passes.each_ref().map(|p| c.bind_group(p, &pass)),
        }
    }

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

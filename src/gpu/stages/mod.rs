//! The GPU pipeline's stages, one file each (its pipeline, its bindings,
//! its dispatch), and the one list of them in the order they run, which the
//! detector, tiling and the stage tests all read. Each stage's f64 twin is
//! in the [`crate::reference`] module of the same name, and named in its file.

mod candidates;
mod canny_nms;
mod decode;
mod edge_thresholds;
mod evidence;
mod gate;
mod gradient_histogram;
mod hysteresis;
mod list_dispatch;
mod reduce_max;
mod refine;
mod select;
mod sobel;
mod submask;

use super::context::GpuContext;
use super::params::Placement;
use super::recorder::Recorder;
use super::resources::{Buffers, EdgeStatistics, SizedResources};
use crate::config::{DetectorConfig, EdgeThresholds};
use crate::Error;

use candidates::{CandidateGroups, Candidates};
use canny_nms::{CannyNms, CannyNmsGroups};
use decode::Decode;
use edge_thresholds::EdgeThresholdRule;
use evidence::Evidence;
use gate::Gate;
use gradient_histogram::GradientHistogram;
use hysteresis::{Hysteresis, HysteresisGroups};
use list_dispatch::ListDispatch;
use reduce_max::ReduceMax;
use refine::{Refine, RefineGroups};
use select::Select;
use sobel::Sobel;
use submask::Submask;

/// Hysteresis passes recorded between two reads of its `changed` flag where
/// the host drives it (tiles, and runs that go on from the host).
const HOST_PASSES: usize = 4;

/// Rows of the strip each invocation of a strip walk (submask, sobel,
/// evidence) walks down. Each strip also sums the rows around it that its
/// sums reach, so longer strips waste less; at 64 a 1080p image still has
/// 510 workgroups of walks one column wide (submask) and 68 of walks
/// eight wide (sobel, evidence). (128 and 256 rows were no faster at 1080p
/// on lavapipe.)
const STRIP_ROWS: u32 = 64;
/// Invocations per workgroup of a strip walk, side by side along a row
/// (`@workgroup_size(64, 1)` in its shader).
const STRIP_WORKGROUP: u32 = 64;

/// A strip walk's source with the strip's length (`STRIP`) written in.
fn with_strip(source: &str) -> String {
    super::shaders::with_const_u32(source, "STRIP", STRIP_ROWS)
}

/// The workgroups, along rows and down the strips, of a strip walk over
/// the plane `at` with `walks` invocations side by side along a row.
fn strip_groups(walks: u32, at: &Placement) -> (u32, u32) {
    (
        walks.div_ceil(STRIP_WORKGROUP),
        at.height.div_ceil(STRIP_ROWS),
    )
}

/// A stage of the GPU pipeline.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    Decode,
    Submask,
    Sobel,
    GradientHistogram,
    EdgeThresholds,
    Evidence,
    ReduceMax,
    CannyNms,
    Hysteresis,
    Candidates,
    Gate,
    Select,
    Refine,
}

impl Stage {
    /// Every stage, in the order a run records them.
    pub const ORDER: [Stage; 13] = [
        Stage::Decode,
        Stage::Submask,
        Stage::Sobel,
        Stage::GradientHistogram,
        Stage::EdgeThresholds,
        Stage::Evidence,
        Stage::ReduceMax,
        Stage::CannyNms,
        Stage::Hysteresis,
        Stage::Candidates,
        Stage::Gate,
        Stage::Select,
        Stage::Refine,
    ];

    /// Whether it runs after `other`.
    pub fn after(self, other: Stage) -> bool {
        let position = |s: Stage| Stage::ORDER.iter().position(|&o| o == s);
        position(self) > position(other)
    }

    /// Its name in timings and in the stage tests.
    pub fn name(self) -> &'static str {
        match self {
            Stage::Decode => "decode",
            Stage::Submask => "submask",
            Stage::ReduceMax => "reduce max",
            Stage::Sobel => "sobel",
            Stage::GradientHistogram => "gradient histogram",
            Stage::EdgeThresholds => "edge thresholds",
            Stage::Evidence => "evidence",
            Stage::CannyNms => "canny nms",
            Stage::Hysteresis => "hysteresis",
            Stage::Candidates => "candidates",
            Stage::Gate => "gate",
            Stage::Select => "select",
            Stage::Refine => "refine",
        }
    }

    /// Whether a run with this configuration records it: the histogram
    /// and the rule are for adaptive Canny thresholds or an evidence floor
    /// (which follows the gradient's noise level), the evidence for an
    /// evidence weight above 0 (which then also takes the maximum, in place
    /// of reduce max), Canny's suppression and hysteresis for a gate that
    /// reads the edges, refinement for a radius above 0.
    pub fn runs_with(self, config: &DetectorConfig) -> bool {
        let adaptive = matches!(config.canny.thresholds, EdgeThresholds::Adaptive { .. });
        let evidence = config.evidence_weight > 0.0;
        match self {
            Stage::GradientHistogram | Stage::EdgeThresholds => {
                adaptive || (evidence && config.evidence_noise_multiple > 0.0)
            }
            Stage::Evidence => evidence,
            Stage::ReduceMax => !evidence,
            Stage::CannyNms | Stage::Hysteresis => config.gates_read_edges(),
            Stage::Refine => config.refine_radius > 0,
            _ => true,
        }
    }
}

/// Every stage's pipelines, built once per detector: those a configuration
/// never runs (see [`Stage::runs_with`]) are not built.
pub(super) struct Stages {
    decode: Decode,
    submask: Submask,
    sobel: Sobel,
    gradient_histogram: Option<GradientHistogram>,
    edge_thresholds: Option<EdgeThresholdRule>,
    evidence: Option<Evidence>,
    reduce_max: Option<ReduceMax>,
    canny_nms: Option<CannyNms>,
    hysteresis: Option<Hysteresis>,
    candidates: Candidates,
    gate: Gate,
    select: Select,
    refine: Option<Refine>,
    list_dispatch: ListDispatch,
}

/// Every stage's bind groups over one set of buffers.
pub(super) struct StageGroups {
    decode: wgpu::BindGroup,
    submask: wgpu::BindGroup,
    sobel: wgpu::BindGroup,
    gradient_histogram: Option<wgpu::BindGroup>,
    edge_thresholds: Option<wgpu::BindGroup>,
    evidence: Option<wgpu::BindGroup>,
    reduce_max: Option<wgpu::BindGroup>,
    canny_nms: Option<CannyNmsGroups>,
    hysteresis: Option<HysteresisGroups>,
    candidates: CandidateGroups,
    gate: wgpu::BindGroup,
    select: wgpu::BindGroup,
    refine: Option<RefineGroups>,
}

impl Stages {
    /// Compiling the shaders is most of a detector's start-up, and each
    /// compiles on its own, so they compile on threads of their own.
    pub fn new(c: &GpuContext, config: &DetectorConfig) -> Stages {
        let runs = |stage: Stage| stage.runs_with(config);
        side_by_side::scope(|scope| {
            use side_by_side::spawn;
            let submask = spawn(scope, || Submask::new(c, config));
            let sobel = spawn(scope, || Sobel::new(c, config));
            let edge_thresholds = spawn(scope, || {
                runs(Stage::EdgeThresholds).then(|| EdgeThresholdRule::new(c, config))
            });
            let evidence = spawn(scope, || {
                runs(Stage::Evidence).then(|| Evidence::new(c, config))
            });
            let hysteresis = spawn(scope, || {
                runs(Stage::Hysteresis).then(|| Hysteresis::new(c))
            });
            let gate = spawn(scope, || Gate::new(c, config));
            let select = spawn(scope, || Select::new(c, config));
            let refine = spawn(scope, || runs(Stage::Refine).then(|| Refine::new(c)));
            // The small ones on this thread while the large ones compile.
            let decode = Decode::new(c);
            let reduce_max = runs(Stage::ReduceMax).then(|| ReduceMax::new(c));
            let gradient_histogram =
                runs(Stage::GradientHistogram).then(|| GradientHistogram::new(c));
            let canny_nms = runs(Stage::CannyNms).then(|| CannyNms::new(c));
            let candidates = Candidates::new(c);
            let list_dispatch = ListDispatch::new(c);
            Stages {
                decode,
                submask: submask.join(),
                sobel: sobel.join(),
                gradient_histogram,
                edge_thresholds: edge_thresholds.join(),
                evidence: evidence.join(),
                reduce_max,
                canny_nms,
                hysteresis: hysteresis.join(),
                candidates,
                gate: gate.join(),
                select: select.join(),
                refine: refine.join(),
                list_dispatch,
            }
        })
    }

    /// Records `stage` for a run over the plane `at` describes (a stage
    /// this configuration does not run records nothing).
    /// `hysteresis_passes`: how many passes of hysteresis to record ahead.
    pub async fn record(
        &self,
        stage: Stage,
        rec: &mut Recorder<'_>,
        s: &SizedResources,
        at: &Placement,
        hysteresis_passes: usize,
    ) -> Result<(), Error> {
        let (g, b) = (&s.groups, &s.buffers);
        let lists = &self.list_dispatch;
        let capacity = s.capacity_width as u64 * s.capacity_height as u64;
        rec.stage(stage.name(), |e| match stage {
            Stage::Decode => self.decode.record(e, &g.decode, at),
            Stage::Submask => self.submask.record(e, &g.submask, at),
            Stage::Sobel => self.sobel.record(e, &g.sobel, at),
            Stage::GradientHistogram => {
                if let (Some(k), Some(g)) = (&self.gradient_histogram, &g.gradient_histogram) {
                    k.record(e, g, at)
                }
            }
            Stage::EdgeThresholds => {
                if let (Some(k), Some(g)) = (&self.edge_thresholds, &g.edge_thresholds) {
                    k.record(e, g)
                }
            }
            Stage::Evidence => {
                if let (Some(k), Some(g)) = (&self.evidence, &g.evidence) {
                    k.record(e, g, b, at)
                }
            }
            Stage::ReduceMax => {
                if let (Some(k), Some(g)) = (&self.reduce_max, &g.reduce_max) {
                    k.record(e, g, b, capacity)
                }
            }
            Stage::CannyNms => {
                if let (Some(k), Some(g)) = (&self.canny_nms, &g.canny_nms) {
                    k.record(e, g, b, at)
                }
            }
            Stage::Hysteresis => {
                if let (Some(k), Some(g)) = (&self.hysteresis, &g.hysteresis) {
                    k.record_workgroups(e, g, lists);
                    k.record_passes(e, g, b, hysteresis_passes);
                }
            }
            Stage::Candidates => self.candidates.record(e, &g.candidates, b, lists, at),
            Stage::Gate => self.gate.record(e, &g.gate, b),
            Stage::Select => self.select.record(e, &g.select, b),
            Stage::Refine => {
                if let (Some(k), Some(g)) = (&self.refine, &g.refine) {
                    k.record(e, g, b, lists)
                }
            }
        })
        .await
    }

    /// Hysteresis over the edge classes as they are: lists their weak pixels
    /// again, then runs [`HOST_PASSES`] passes.
    pub async fn record_hysteresis_from_edges(
        &self,
        rec: &mut Recorder<'_>,
        s: &SizedResources,
        at: &Placement,
    ) -> Result<(), Error> {
        let (nms, hysteresis, nms_groups, groups) = self.edge_stages(s)?;
        let b = &s.buffers;
        rec.stage(Stage::Hysteresis.name(), |e| {
            nms.record_weak_list(e, nms_groups, b, at);
            hysteresis.record_workgroups(e, groups, &self.list_dispatch);
            hysteresis.record_passes(e, groups, b, HOST_PASSES);
        })
        .await
    }

    /// [`HOST_PASSES`] more hysteresis passes over the weak pixels listed.
    pub async fn record_hysteresis_passes(
        &self,
        rec: &mut Recorder<'_>,
        s: &SizedResources,
    ) -> Result<(), Error> {
        let (_, hysteresis, _, groups) = self.edge_stages(s)?;
        rec.stage(Stage::Hysteresis.name(), |e| {
            hysteresis.record_passes(e, groups, &s.buffers, HOST_PASSES)
        })
        .await
    }

    /// Canny's suppression and hysteresis with their bind groups, which a
    /// configuration whose gates read no edges does not build.
    fn edge_stages<'a>(
        &'a self,
        s: &'a SizedResources,
    ) -> Result<
        (
            &'a CannyNms,
            &'a Hysteresis,
            &'a CannyNmsGroups,
            &'a HysteresisGroups,
        ),
        Error,
    > {
        let g = &s.groups;
        match (
            &self.canny_nms,
            &self.hysteresis,
            &g.canny_nms,
            &g.hysteresis,
        ) {
            (Some(n), Some(h), Some(ng), Some(hg)) => Ok((n, h, ng, hg)),
            _ => Err(Error::Gpu(
                "hysteresis was asked for, but no gate reads the edges".into(),
            )),
        }
    }
}

impl StageGroups {
    pub fn new(
        c: &GpuContext,
        k: &Stages,
        b: &Buffers,
        statistics: &EdgeStatistics,
    ) -> StageGroups {
        let lists = &k.list_dispatch;
        StageGroups {
            decode: k.decode.bind(c, b),
            submask: k.submask.bind(c, b),
            sobel: k.sobel.bind(c, b),
            gradient_histogram: k
                .gradient_histogram
                .as_ref()
                .map(|h| h.bind(c, b, statistics)),
            edge_thresholds: k.edge_thresholds.as_ref().map(|r| r.bind(c, statistics)),
            evidence: k.evidence.as_ref().map(|v| v.bind(c, b, statistics)),
            reduce_max: k.reduce_max.as_ref().map(|r| r.bind(c, b)),
            canny_nms: k.canny_nms.as_ref().map(|n| n.bind(c, b, statistics)),
            hysteresis: k.hysteresis.as_ref().map(|h| h.bind(c, b, lists)),
            candidates: k.candidates.bind(c, b, lists),
            gate: k.gate.bind(c, b),
            select: k.select.bind(c, b),
            refine: k.refine.as_ref().map(|r| r.bind(c, b, lists)),
        }
    }
}

/// Work done side by side on threads of its own where there are threads,
/// and in turn where there is one (the browser's).
#[cfg(not(target_arch = "wasm32"))]
mod side_by_side {
    pub use std::thread::scope;
    use std::thread::{Scope, ScopedJoinHandle};

    pub struct Pending<'s, T>(ScopedJoinHandle<'s, T>);

    pub fn spawn<'s, T: Send + 's>(
        scope: &'s Scope<'s, '_>,
        work: impl FnOnce() -> T + Send + 's,
    ) -> Pending<'s, T> {
        Pending(scope.spawn(work))
    }

    impl<T> Pending<'_, T> {
        /// The work's result (a panic there goes on here).
        pub fn join(self) -> T {
            self.0
                .join()
                .unwrap_or_else(|panic| std::panic::resume_unwind(panic))
        }
    }
}

#[cfg(target_arch = "wasm32")]
mod side_by_side {
    use std::marker::PhantomData;

    pub struct Scope<'s>(PhantomData<&'s ()>);
    pub struct Pending<'s, T>(T, PhantomData<&'s ()>);

    pub fn scope<R>(work: impl for<'s> FnOnce(&'s Scope<'s>) -> R) -> R {
        work(&Scope(PhantomData))
    }

    pub fn spawn<'s, T>(_: &'s Scope<'s>, work: impl FnOnce() -> T) -> Pending<'s, T> {
        Pending(work(), PhantomData)
    }

    impl<T> Pending<'_, T> {
        pub fn join(self) -> T {
            self.0
        }
    }
}

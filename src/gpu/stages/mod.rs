//! The GPU pipeline's stages, one file each (its shader, when it runs, its
//! pipeline, its bindings, its dispatch, as one [`GpuStage`]), and the one
//! list of them in the order they run ([`pipeline!`] below), from which the
//! stage enum, its order and names, the pipelines a detector builds, their
//! bind groups and the recording are all derived. Each stage's f64 twin is
//! in the [`crate::reference`] module of the same name, and named in its file.

mod list_dispatch;

use super::context::GpuContext;
use super::geometry::Geometry;
use super::params::Placement;
use super::recorder::{Recorder, StageEncoder};
use super::resources::{Buffers, EdgeStatistics, SizedBuffers};
use super::shaders::Shader;
use crate::config::{DetectorConfig, EdgeThresholds};
use crate::error::Error;

use canny_nms::{CannyNms, CannyNmsGroups};
use hysteresis::{Hysteresis, HysteresisGroups};
use list_dispatch::ListDispatch;

/// Hysteresis passes recorded between two reads of its `changed` flag where
/// the host drives it (tiles, and runs that go on from the host).
const HOST_PASSES: usize = 4;

/// Invocations per workgroup of a strip walk, side by side along a row
/// (`@workgroup_size(64, 1)` in its shader).
const STRIP_WORKGROUP: u32 = 64;

/// A strip walk's shape: each invocation walks down `rows` rows (`STRIP`
/// in its shader), `columns` wide (`COLUMNS`, in the shaders that have
/// it). Each strip also sums the rows around it that its sums reach, so
/// longer strips waste less work but give fewer invocations.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct StripShape {
    rows: u32,
    columns: u32,
}

/// A strip walk's shape for each [`Geometry`]: part of the stage's
/// declaration.
struct StripGeometry {
    cpu: StripShape,
    gpu: StripShape,
}

/// Rows of a strip on a CPU adapter: at 64 a 1080p image still has 510
/// workgroups of walks one column wide (submask) and 68 of walks eight wide
/// (sobel, evidence); 128 and 256 rows were no faster at 1080p on lavapipe.
const CPU_STRIP_ROWS: u32 = 64;
/// Rows of a strip on a GPU: four times the invocations of the CPU shape,
/// each re-reading a larger share of the rows around its strip (untimed on
/// a discrete GPU: BENCHMARKS.md, Speed, issue 28).
const GPU_STRIP_ROWS: u32 = 16;

impl StripGeometry {
    /// Strips `cpu_columns` wide on a CPU adapter and `gpu_columns` on a
    /// GPU, each as many rows long as the geometry's strips are.
    const fn columns(cpu_columns: u32, gpu_columns: u32) -> StripGeometry {
        StripGeometry {
            cpu: StripShape {
                rows: CPU_STRIP_ROWS,
                columns: cpu_columns,
            },
            gpu: StripShape {
                rows: GPU_STRIP_ROWS,
                columns: gpu_columns,
            },
        }
    }

    fn on(&self, geometry: Geometry) -> StripShape {
        match geometry {
            Geometry::Cpu => self.cpu,
            Geometry::Gpu => self.gpu,
        }
    }
}

impl StripShape {
    /// `source` with the strip's length written in, and its width where
    /// `with_columns` (a shader that walks one column has no `COLUMNS`).
    fn written_into(self, source: &str, with_columns: bool) -> String {
        let source = super::shaders::with_const_u32(source, "STRIP", self.rows);
        if with_columns {
            super::shaders::with_const_u32(&source, "COLUMNS", self.columns)
        } else {
            source
        }
    }

    /// The workgroups, along rows and down the strips, of this walk over
    /// the plane `at` with `walks` invocations side by side along a row.
    fn workgroups(self, walks: u32, at: &Placement) -> (u32, u32) {
        (
            walks.div_ceil(STRIP_WORKGROUP),
            at.height.div_ceil(self.rows),
        )
    }
}

/// Whether a run measures the gradient's statistics (the histogram and the
/// rule): for adaptive Canny thresholds, or for an evidence floor, which
/// follows the noise level.
fn measures_edge_statistics(config: &DetectorConfig) -> bool {
    let adaptive = matches!(config.canny.thresholds, EdgeThresholds::Adaptive { .. });
    adaptive || (config.evidence_weight > 0.0 && config.evidence_noise_multiple > 0.0)
}

/// Buffers for planes up to a capacity size and every stage's bind groups
/// over them, made together and reused while planes fit.
pub(super) struct SizedResources {
    pub buffers: SizedBuffers,
    pub groups: StageGroups,
}

impl std::ops::Deref for SizedResources {
    type Target = SizedBuffers;

    fn deref(&self) -> &SizedBuffers {
        &self.buffers
    }
}

impl SizedResources {
    pub fn new(
        c: &GpuContext,
        stages: &Stages,
        config: &DetectorConfig,
        statistics: &EdgeStatistics,
        capacity_width: u32,
        capacity_height: u32,
    ) -> Result<SizedResources, Error> {
        let buffers = SizedBuffers::new(c, config, capacity_width, capacity_height);
        let groups = StageGroups::new(c, stages, &buffers, statistics);
        c.take_error()?;
        Ok(SizedResources { buffers, groups })
    }
}

/// What a stage's bind groups are made from.
struct Bindings<'a> {
    context: &'a GpuContext,
    buffers: &'a Buffers,
    statistics: &'a EdgeStatistics,
    lists: &'a ListDispatch,
}

/// What a stage's recording reads besides its own bind groups.
struct Run<'a> {
    buffers: &'a Buffers,
    lists: &'a ListDispatch,
    /// The plane the run is over.
    at: &'a Placement,
    /// The pixels the buffers hold.
    capacity: u64,
    /// Hysteresis passes to record ahead.
    hysteresis_passes: usize,
}

/// One stage of the pipeline: all that the rest of the GPU backend knows
/// of it.
trait GpuStage: Sized {
    /// Its name in timings and in the stage tests.
    const NAME: &'static str;
    /// Its shader, the stage's own file under `shaders/`.
    const SHADER: Shader;
    /// Whether, over tiles, what it computes must be the whole image's, so
    /// that a tile's run leaves it out: the edge statistics, the edges and
    /// the maximum, which tiling computes in steps of its own, and the
    /// strongest cut, which tiles do without (they list every candidate).
    const WHOLE_IMAGE: bool = false;
    /// Its bind groups over one set of buffers.
    type Groups;

    /// Whether a run with this configuration records it (a stage that
    /// does not is not built either).
    fn runs_with(_config: &DetectorConfig) -> bool {
        true
    }

    /// Its pipelines, compiled for this configuration.
    fn new(c: &GpuContext, config: &DetectorConfig) -> Self;

    fn bind(&self, b: &Bindings) -> Self::Groups;

    fn record(&self, e: &mut StageEncoder, groups: &Self::Groups, run: &Run);
}

/// Declares the pipeline from its list of stages, in the order a run
/// records them: one row a stage, its variant of [`Stage`] and its type
/// (a [`GpuStage`], in the module of the stage's name).
macro_rules! pipeline {
    ($($variant:ident => $module:ident::$kind:ident,)*) => {
        $(mod $module;)*

        /// A stage of the GPU pipeline.
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum Stage {
            $($variant,)*
        }

        const STAGE_COUNT: usize = [$(stringify!($variant)),*].len();

        impl Stage {
            /// Every stage, in the order a run records them.
            pub const ORDER: [Stage; STAGE_COUNT] = [$(Stage::$variant),*];

            /// Its name in timings and in the stage tests.
            pub fn name(self) -> &'static str {
                match self {
                    $(Stage::$variant => <$module::$kind as GpuStage>::NAME,)*
                }
            }

            /// Whether a run with this configuration records it.
            pub fn runs_with(self, config: &DetectorConfig) -> bool {
                match self {
                    $(Stage::$variant => <$module::$kind as GpuStage>::runs_with(config),)*
                }
            }

            /// Whether, over tiles, what it computes must be the whole
            /// image's, so that a tile's run leaves it out.
            pub fn whole_image(self) -> bool {
                match self {
                    $(Stage::$variant => <$module::$kind as GpuStage>::WHOLE_IMAGE,)*
                }
            }

            /// Its shader.
            pub fn shader(self) -> Shader {
                match self {
                    $(Stage::$variant => <$module::$kind as GpuStage>::SHADER,)*
                }
            }
        }

        /// Every stage's pipelines, built once per detector: those a
        /// configuration never runs (see [`Stage::runs_with`]) are not built.
        pub(super) struct Stages {
            $($module: Option<$module::$kind>,)*
            list_dispatch: ListDispatch,
        }

        /// Every stage's bind groups over one set of buffers.
        pub(super) struct StageGroups {
            $($module: Option<<$module::$kind as GpuStage>::Groups>,)*
        }

        impl Stages {
            /// Compiling the shaders is most of a detector's start-up, and
            /// each compiles on its own, so they compile side by side.
            pub fn new(c: &GpuContext, config: &DetectorConfig) -> Stages {
                side_by_side::scope(|scope| {
                    $(let $module = side_by_side::spawn(scope, || {
                        Stage::$variant
                            .runs_with(config)
                            .then(|| <$module::$kind as GpuStage>::new(c, config))
                    });)*
                    let list_dispatch = ListDispatch::new(c);
                    Stages {
                        $($module: $module.join(),)*
                        list_dispatch,
                    }
                })
            }

            /// Records `stage` for a run over the plane `at` describes (a
            /// stage this configuration does not run records nothing).
            /// `hysteresis_passes`: how many passes of hysteresis to record
            /// ahead.
            pub async fn record(
                &self,
                stage: Stage,
                rec: &mut Recorder<'_>,
                s: &SizedResources,
                at: &Placement,
                hysteresis_passes: usize,
            ) -> Result<(), Error> {
                let run = Run {
                    buffers: &s.buffers,
                    lists: &self.list_dispatch,
                    at,
                    capacity: s.capacity_width as u64 * s.capacity_height as u64,
                    hysteresis_passes,
                };
                let groups = &s.groups;
                rec.stage(stage.name(), |e| match stage {
                    $(Stage::$variant => {
                        if let (Some(k), Some(g)) = (&self.$module, &groups.$module) {
                            k.record(e, g, &run)
                        }
                    })*
                })
                .await
            }
        }

        impl StageGroups {
            pub fn new(
                c: &GpuContext,
                k: &Stages,
                b: &Buffers,
                statistics: &EdgeStatistics,
            ) -> StageGroups {
                let bindings = Bindings {
                    context: c,
                    buffers: b,
                    statistics,
                    lists: &k.list_dispatch,
                };
                StageGroups {
                    $($module: k.$module.as_ref().map(|stage| stage.bind(&bindings)),)*
                }
            }
        }
    };
}

pipeline! {
    Decode => decode::Decode,
    Submask => submask::Submask,
    Sobel => sobel::Sobel,
    GradientHistogram => gradient_histogram::GradientHistogram,
    EdgeThresholds => edge_thresholds::EdgeThresholdRule,
    Evidence => evidence::Evidence,
    ReduceMax => reduce_max::ReduceMax,
    CannyNms => canny_nms::CannyNms,
    Hysteresis => hysteresis::Hysteresis,
    Strongest => strongest::Strongest,
    Candidates => candidates::Candidates,
    Gate => gate::Gate,
    Select => select::Select,
    Refine => refine::Refine,
}

impl Stage {
    /// Whether it runs after `other`.
    pub fn after(self, other: Stage) -> bool {
        let position = |s: Stage| Stage::ORDER.iter().position(|&o| o == s);
        position(self) > position(other)
    }
}

/// Every shader the pipeline compiles: each stage's, in their order, then
/// the list dispatch's (which the stages that walk a list record).
pub fn every_shader() -> Vec<Shader> {
    let mut shaders: Vec<Shader> = Stage::ORDER.iter().map(|s| s.shader()).collect();
    shaders.push(ListDispatch::SHADER);
    shaders
}

impl Stages {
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

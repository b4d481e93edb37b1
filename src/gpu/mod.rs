//! The GPU backend: WGSL compute shaders run through wgpu.

pub mod context;
mod detector;
mod geometry;
mod params;
mod pipeline_cache;
mod recorder;
mod resources;
mod run;
pub mod shaders;
mod snapshot;
mod stages;
mod tiling;

pub use crate::request::{Detection, RunStats, StageTiming};
pub use context::{AdapterSummary, GpuContext};
pub use detector::GpuDetector;
pub use geometry::Geometry;
#[cfg(feature = "stage-snapshots")]
pub use snapshot::GpuStages;
pub use stages::{every_shader, Stage};

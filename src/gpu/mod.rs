//! The GPU backend: WGSL compute shaders run through wgpu.

pub mod context;
mod detector;
mod pipeline_cache;
mod pipelines;
mod recorder;
mod resources;
pub mod shaders;
mod stages;
mod tiling;

pub use context::{AdapterSummary, GpuContext};
pub use detector::{GpuDetector, RunStats};
pub use recorder::StageTiming;
pub use stages::GpuStages;

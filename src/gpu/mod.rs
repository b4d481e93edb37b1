//! The GPU backend: WGSL compute shaders run through wgpu.

pub mod context;
mod detector;
mod recorder;
pub mod shaders;

pub use context::{AdapterSummary, GpuContext};
pub use detector::{GpuDetector, GpuStages};
pub use recorder::StageTiming;

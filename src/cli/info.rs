//! `optcorner info`: what adapter the GPU backend would run on.

use std::fmt::Write;
use std::process::ExitCode;

use optcorner::gpu::GpuContext;

use super::{emit, report_error};

pub fn run() -> ExitCode {
    let context = match GpuContext::new() {
        Ok(c) => c,
        Err(e) => {
            report_error(e);
            return ExitCode::FAILURE;
        }
    };
    let s = &context.summary;
    let mut text = String::new();
    let _ = writeln!(text, "optcorner {}", env!("CARGO_PKG_VERSION"));
    let _ = writeln!(text, "adapter: {}", s.name);
    let _ = writeln!(text, "backend: {}", s.backend);
    let _ = writeln!(text, "device type: {}", s.device_type);
    let _ = writeln!(text, "driver: {}", s.driver);
    let _ = writeln!(text, "dispatch geometry: {}", s.geometry.name());
    let _ = writeln!(
        text,
        "max storage buffer binding size: {} bytes",
        s.max_storage_buffer_binding_size
    );
    let _ = writeln!(text, "max buffer size: {} bytes", s.max_buffer_size);
    let _ = writeln!(
        text,
        "max compute workgroups per dimension: {}",
        s.max_compute_workgroups_per_dimension
    );
    let _ = writeln!(
        text,
        "timestamp queries: {}",
        if s.timestamp_queries { "yes" } else { "no" }
    );
    let _ = writeln!(
        text,
        "pipeline cache: {}",
        s.pipeline_cache
            .as_ref()
            .map_or("none".to_string(), |p| p.display().to_string())
    );
    emit(&text)
}

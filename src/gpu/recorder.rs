//! Records the stages of one run into command buffers. In profiling mode
//! each stage is submitted on its own and timed by the wall clock around its
//! submit and, where the adapter has timestamp queries, by the GPU.

use std::time::Instant;

use super::context::GpuContext;
use crate::error::Error;
use crate::request::StageTiming;

const MAX_STAGES: usize = 32;

pub(super) struct Recorder<'a> {
    context: &'a GpuContext,
    encoder: Option<wgpu::CommandEncoder>,
    profile: bool,
    queries: Option<wgpu::QuerySet>,
    timings: Vec<StageTiming>,
    begun: Vec<bool>,
}

/// The encoder handed to one stage; its passes carry the stage's timestamps.
pub(super) struct StageEncoder<'e> {
    pub encoder: &'e mut wgpu::CommandEncoder,
    timestamps: Option<(&'e wgpu::QuerySet, u32)>,
    begun: &'e mut bool,
}

impl StageEncoder<'_> {
    pub fn dispatch(
        &mut self,
        pipeline: &wgpu::ComputePipeline,
        group: &wgpu::BindGroup,
        x: u32,
        y: u32,
    ) {
        let mut pass = self.pass();
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, group, &[]);
        pass.dispatch_workgroups(x, y, 1);
    }

    /// A dispatch whose workgroup counts a shader wrote into `counts`.
    pub fn dispatch_indirect(
        &mut self,
        pipeline: &wgpu::ComputePipeline,
        group: &wgpu::BindGroup,
        counts: &wgpu::Buffer,
    ) {
        let mut pass = self.pass();
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, group, &[]);
        pass.dispatch_workgroups_indirect(counts, 0);
    }

    fn pass(&mut self) -> wgpu::ComputePass<'_> {
        let timestamp_writes =
            self.timestamps
                .map(|(query_set, stage)| wgpu::ComputePassTimestampWrites {
                    query_set,
                    beginning_of_pass_write_index: (!*self.begun).then_some(2 * stage),
                    end_of_pass_write_index: Some(2 * stage + 1),
                });
        *self.begun = true;
        self.encoder
            .begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: None,
                timestamp_writes,
            })
    }
}

impl<'a> Recorder<'a> {
    pub fn new(context: &'a GpuContext, profile: bool) -> Self {
        let queries = (profile && context.summary.timestamp_queries).then(|| {
            context.device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("stage timestamps"),
                ty: wgpu::QueryType::Timestamp,
                count: 2 * MAX_STAGES as u32,
            })
        });
        Recorder {
            context,
            encoder: None,
            profile,
            queries,
            timings: Vec::new(),
            begun: Vec::new(),
        }
    }

    /// Records `name`; a stage recorded again right after itself (a loop)
    /// adds to the same timing.
    pub async fn stage(
        &mut self,
        name: &'static str,
        f: impl FnOnce(&mut StageEncoder),
    ) -> Result<(), Error> {
        if self.timings.last().map(|t| t.stage) != Some(name) {
            self.timings.push(StageTiming {
                stage: name,
                wall_ms: 0.0,
                gpu_ms: None,
            });
            self.begun.push(false);
        }
        let index = self.timings.len() - 1;
        // Only a profiled run reads the clock (the browser's has no
        // `Instant`, and profiling is not offered there).
        let started = self.profile.then(Instant::now);
        let device = &self.context.device;
        let encoder = self
            .encoder
            .get_or_insert_with(|| device.create_command_encoder(&Default::default()));
        let timestamps = self.queries.as_ref().filter(|_| index < MAX_STAGES);
        f(&mut StageEncoder {
            encoder,
            timestamps: timestamps.map(|q| (q, index as u32)),
            begun: &mut self.begun[index],
        });
        if let Some(started) = started {
            self.flush().await?;
            self.timings[index].wall_ms += started.elapsed().as_secs_f64() * 1e3;
        }
        Ok(())
    }

    /// Times host work (read-back) as a stage of its own.
    pub async fn host<T>(
        &mut self,
        name: &'static str,
        work: impl std::future::Future<Output = Result<T, Error>>,
    ) -> Result<T, Error> {
        let started = self.profile.then(Instant::now);
        let out = work.await?;
        if let Some(started) = started {
            self.timings.push(StageTiming {
                stage: name,
                wall_ms: started.elapsed().as_secs_f64() * 1e3,
                gpu_ms: None,
            });
            self.begun.push(false);
        }
        Ok(out)
    }

    pub async fn flush(&mut self) -> Result<(), Error> {
        match self.encoder.take() {
            Some(e) => self.context.submit_and_wait(e).await,
            None => Ok(()),
        }
    }

    /// The timings of a profiled run (empty otherwise).
    pub async fn finish(mut self) -> Result<Vec<StageTiming>, Error> {
        self.flush().await?;
        if !self.profile {
            return Ok(Vec::new());
        }
        if let Some(queries) = &self.queries {
            let stages = self.timings.len().min(MAX_STAGES);
            let bytes = (2 * stages * 8) as u64;
            let resolved = self.context.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("resolved timestamps"),
                size: bytes,
                usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            });
            let mut encoder = self
                .context
                .device
                .create_command_encoder(&Default::default());
            encoder.resolve_query_set(queries, 0..2 * stages as u32, &resolved, 0);
            self.context.submit_and_wait(encoder).await?;
            let ticks: Vec<u64> = self.context.read(&resolved, 0, bytes).await?;
            let period = self.context.queue.get_timestamp_period() as f64;
            for (i, timing) in self.timings.iter_mut().enumerate().take(stages) {
                if self.begun[i] {
                    let span = ticks[2 * i + 1].saturating_sub(ticks[2 * i]);
                    timing.gpu_ms = Some(span as f64 * period / 1e6);
                }
            }
        }
        Ok(self.timings)
    }
}

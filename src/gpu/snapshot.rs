//! The stage tests' view of a GPU run (the `stage-snapshots` feature, which
//! only the tests turn on): every intermediate buffer poisoned before the
//! run, the planes a later stage overwrites copied as they are written, and
//! every plane read back. Without the feature no run can ask for any of it.

#[cfg(feature = "stage-snapshots")]
pub use with_snapshots::GpuStages;
#[cfg(feature = "stage-snapshots")]
pub(super) use with_snapshots::Snapshots;
#[cfg(not(feature = "stage-snapshots"))]
pub(super) use without_snapshots::Snapshots;

#[cfg(not(feature = "stage-snapshots"))]
mod without_snapshots {
    use super::super::context::GpuContext;
    use super::super::params::Placement;
    use super::super::recorder::Recorder;
    use super::super::resources::EdgeStatistics;
    use super::super::stages::{SizedResources, Stage};
    use crate::error::Error;

    /// No value: a production run has no snapshots.
    pub enum Snapshots {}

    impl Snapshots {
        pub fn poison(&self, _: &GpuContext, _: &SizedResources, _: &EdgeStatistics) {
            match *self {}
        }

        pub async fn keep_after(
            &self,
            _: Stage,
            _: &mut Recorder<'_>,
            _: &SizedResources,
            _: &Placement,
        ) -> Result<(), Error> {
            match *self {}
        }
    }
}

#[cfg(feature = "stage-snapshots")]
mod with_snapshots {
    use super::super::context::GpuContext;
    use super::super::params::{padded_width, Placement};
    use super::super::recorder::Recorder;
    use super::super::resources::EdgeStatistics;
    use super::super::stages::{SizedResources, Stage};
    use crate::config::EdgeThresholdsUsed;
    use crate::corner::Corner;
    use crate::error::Error;
    use crate::plane::Plane;

    /// Copies of the planes a later stage overwrites in place, taken as the
    /// stage that wrote them finishes (poisoned until then).
    pub struct Snapshots {
        /// The sub-mask stage's cornerness, which the evidence stage turns into the score.
        cornerness: wgpu::Buffer,
        /// The edge classes before hysteresis changes them.
        nms_classes: wgpu::Buffer,
    }

    impl Snapshots {
        pub fn new(c: &GpuContext, s: &SizedResources) -> Snapshots {
            let snapshot = |label: &str, of: &wgpu::Buffer| {
                let b = c.storage(label, of.size());
                poison(c, &b);
                b
            };
            Snapshots {
                cornerness: snapshot("cornerness snapshot", &s.cornerness),
                nms_classes: snapshot("edge classes before hysteresis", &s.edges),
            }
        }

        /// Fills every buffer a stage writes with `0xFFFFFFFF` (NaN as f32), so
        /// that an element a shader failed to write fails its test; the
        /// strongest cut too, which the strongest stage writes, or the run
        /// itself where none runs.
        pub fn poison(&self, c: &GpuContext, s: &SizedResources, statistics: &EdgeStatistics) {
            let statistics = [&statistics.histogram, &statistics.thresholds];
            for b in s.intermediates().into_iter().chain(statistics) {
                poison(c, b);
            }
            poison(c, &s.cut);
        }

        /// Keeps what `stage`, just recorded, wrote that a later one overwrites.
        pub async fn keep_after(
            &self,
            stage: Stage,
            rec: &mut Recorder<'_>,
            s: &SizedResources,
            at: &Placement,
        ) -> Result<(), Error> {
            let pixels = at.width as u64 * at.height as u64;
            let (from, to, bytes) = match stage {
                Stage::Submask => (&s.cornerness, &self.cornerness, pixels * 4),
                Stage::CannyNms => (&s.edges, &self.nms_classes, pixels * 4),
                _ => return Ok(()),
            };
            rec.stage(stage.name(), |e| {
                e.encoder.copy_buffer_to_buffer(from, 0, to, 0, bytes)
            })
            .await
        }
    }

    /// Fills `b` with `0xFFFFFFFF` words (NaN as f32).
    fn poison(c: &GpuContext, b: &wgpu::Buffer) {
        c.queue.write_buffer(b, 0, &vec![0xFFu8; b.size() as usize]);
    }

    /// Every intermediate plane of one GPU run.
    pub struct GpuStages {
        pub image: Plane<f32>,
        /// The sub-mask stage's cornerness.
        pub cornerness: Plane<f32>,
        pub types: Plane<u32>,
        /// What the maximum, the gates and the suppression rank: the evidence
        /// score where the evidence stage ran, else the cornerness.
        pub score: Plane<f32>,
        /// The reduction's result, decoded (`None` when it wrote nothing).
        pub maximum: Option<f32>,
        pub gradient: Plane<[f32; 2]>,
        /// Edge classes after non-maximum suppression, before hysteresis.
        pub nms_classes: Plane<u32>,
        /// Edge classes after hysteresis.
        pub edges: Plane<u32>,
        /// The pixels (row-major indices) that passed the cheap half of the
        /// gate, in the order listed.
        pub candidates: Vec<u32>,
        /// For the weak pixels, the candidates and the corners: the list's
        /// length and the workgroup counts `list_dispatch.wgsl` wrote for it.
        pub list_dispatches: [(u32, [u32; 3]); 3],
        /// The gate's output: the cornerness where a pixel survives, else 0.
        pub survivors: Plane<f32>,
        /// The histograms of |g|² keys and of (N * I)² keys, one after the
        /// other (adaptive thresholds or the evidence floor only; else empty).
        pub histogram: Vec<u32>,
        /// The Canny thresholds the run used.
        pub edge_thresholds: EdgeThresholdsUsed,
        /// The cut below which the run selected no survivor (0: none; see
        /// `shared::strongest`).
        pub strongest_cut: f32,
        /// The gated corners, sorted, before the list's last cut
        /// (`corner::keep_strongest`: the spacing, the grid, `max_corners`).
        pub corners: Vec<Corner>,
    }

    /// The float whose order-preserving encoding `reduce_max.wgsl` wrote.
    fn decode_ordered(encoded: u32) -> Option<f32> {
        match encoded {
            0 => None,
            e if e & 0x8000_0000 != 0 => Some(f32::from_bits(e & 0x7fff_ffff)),
            e => Some(f32::from_bits(!e)),
        }
    }

    impl GpuStages {
        pub(in crate::gpu) fn read(
            c: &GpuContext,
            s: &SizedResources,
            snapshots: &Snapshots,
            (width, height): (usize, usize),
            corners: Vec<Corner>,
            (histogram, edge_thresholds): (Vec<u32>, EdgeThresholdsUsed),
        ) -> Result<GpuStages, Error> {
            let pixels = (width * height) as u64;
            let read = |b: &wgpu::Buffer, elements: u64, size: u64| -> Result<Vec<f32>, Error> {
                pollster::block_on(c.read(b, 0, elements * size))
            };
            let read_u32 = |b: &wgpu::Buffer| -> Result<Vec<u32>, Error> {
                pollster::block_on(c.read(b, 0, pixels * 4))
            };
            let maximum: Vec<u32> = pollster::block_on(c.read(&s.maximum, 0, 4))?;
            let candidate_count: Vec<u32> = pollster::block_on(c.read(&s.candidate_count, 0, 4))?;
            let candidates =
                pollster::block_on(c.read(&s.pixel_list, 0, candidate_count[0] as u64 * 4))?;
            let dispatch = |count: &wgpu::Buffer, counts: &wgpu::Buffer| -> Result<_, Error> {
                let n: Vec<u32> = pollster::block_on(c.read(count, 0, 4))?;
                let args: Vec<u32> = pollster::block_on(c.read(counts, 0, 12))?;
                Ok((n[0], [args[0], args[1], args[2]]))
            };
            let list_dispatches = [
                dispatch(&s.weak_count, &s.dispatches.weak)?,
                dispatch(&s.candidate_count, &s.dispatches.candidates)?,
                dispatch(&s.count, &s.dispatches.corners)?,
            ];
            let gradient = read(&s.gradient, pixels, 8)?;
            // A plane laid out four pixels to a vec4, without its padding.
            let padded = |b: &wgpu::Buffer| -> Result<Plane<f32>, Error> {
                let stride = padded_width(width as u32) as usize;
                let raw = read(b, (stride * height) as u64, 4)?;
                let rows = raw.chunks(stride).flat_map(|row| &row[..width]);
                Ok(Plane::new(width, height, rows.copied().collect()))
            };
            Ok(GpuStages {
                image: padded(&s.image)?,
                cornerness: Plane::new(width, height, read(&snapshots.cornerness, pixels, 4)?),
                types: Plane::new(width, height, read_u32(&s.types)?),
                score: Plane::new(width, height, read(&s.cornerness, pixels, 4)?),
                maximum: decode_ordered(maximum[0]),
                gradient: Plane::new(
                    width,
                    height,
                    gradient.chunks(2).map(|g| [g[0], g[1]]).collect(),
                ),
                nms_classes: Plane::new(width, height, read_u32(&snapshots.nms_classes)?),
                edges: Plane::new(width, height, read_u32(&s.edges)?),
                candidates,
                list_dispatches,
                survivors: Plane::new(width, height, read(&s.survivors, pixels, 4)?),
                strongest_cut: read(&s.cut, 1, 4)?[0],
                histogram,
                edge_thresholds,
                corners,
            })
        }
    }
}

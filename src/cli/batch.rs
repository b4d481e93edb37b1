//! The batch pipeline: `--jobs` worker threads each take the next input,
//! decode it, run the one shared detector (GPU runs are serialized on a
//! lock, so decoding and writing on the other threads overlap them), and
//! write its files. The main thread reports results in input order, writes
//! JSON lines in input order, drives the progress bar and prints the summary.
//!
//! A GPU error while detecting one image (a lost device, say) fails that
//! image; the GPU detector is then rebuilt for the images that follow, or,
//! when that fails, the rest of the batch runs on the reference backend.
//!
//! Test hooks, compiled in only with the `test-hooks` cargo feature (which
//! only the tests enable; a release build ignores these variables), for the
//! tests of that recovery: `OPTCORNER_TEST_FAIL_GPU_AT=K` makes the K-th
//! detect call of the run (0-based, in the order the calls are made, which is
//! input order with `--jobs 1`) return `Error::Gpu("test: simulated device
//! loss")` before touching the GPU; `OPTCORNER_TEST_DESTROY_DEVICE_AT=K`
//! destroys the GPU device (`wgpu::Device::destroy`) just before the K-th
//! detect call runs, so that call meets wgpu's own device-loss path;
//! `OPTCORNER_TEST_FAIL_GPU_REBUILD=1` makes rebuilding the GPU detector
//! fail, so the batch goes on on the reference backend.

use std::collections::BTreeMap;
use std::io::{self, Write};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{mpsc, Arc, Mutex, RwLock};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use optcorner::{
    Backend, Corner, Detector, DetectorConfig, EdgeThresholdsUsed, Error, ListCounts, Roi,
};

use super::decode::{decode, decode_mask, Gray, MaskImage};
use super::detect::Format;
use super::inputs::Input;
use super::output::{self, AtomicFile, CornerOut, CountsOut, ImageOut};
use super::params::Parameters;
use super::{overlay, report_error};

/// The test hooks (see the module documentation): read from the environment
/// only with the `test-hooks` feature; otherwise they never fire.
struct Hooks {
    #[cfg(feature = "test-hooks")]
    calls: AtomicUsize,
    #[cfg(feature = "test-hooks")]
    fail_at: Option<usize>,
    #[cfg(feature = "test-hooks")]
    destroy_at: Option<usize>,
    #[cfg(feature = "test-hooks")]
    fail_rebuild: bool,
}

#[cfg(feature = "test-hooks")]
impl Hooks {
    const FAIL_GPU_AT_VAR: &str = "OPTCORNER_TEST_FAIL_GPU_AT";
    const DESTROY_DEVICE_AT_VAR: &str = "OPTCORNER_TEST_DESTROY_DEVICE_AT";
    const FAIL_GPU_REBUILD_VAR: &str = "OPTCORNER_TEST_FAIL_GPU_REBUILD";

    fn from_env() -> Result<Hooks, String> {
        let call_number = |var: &str| match std::env::var(var) {
            Ok(v) => v
                .trim()
                .parse()
                .map(Some)
                .map_err(|_| format!("{var}={v}: not a call number")),
            Err(_) => Ok(None),
        };
        Ok(Hooks {
            calls: AtomicUsize::new(0),
            fail_at: call_number(Self::FAIL_GPU_AT_VAR)?,
            destroy_at: call_number(Self::DESTROY_DEVICE_AT_VAR)?,
            fail_rebuild: std::env::var_os(Self::FAIL_GPU_REBUILD_VAR).is_some_and(|v| v == "1"),
        })
    }

    /// Counts a detect call on `detector`; the simulated error if it is the
    /// one to fail. Destroys its device if it is the one to lose it.
    fn detect_call(&self, detector: &Detector) -> Option<Error> {
        let call = self.calls.fetch_add(1, Ordering::SeqCst);
        if self.destroy_at == Some(call) {
            detector.destroy_gpu_device_for_tests();
        }
        (self.fail_at == Some(call)).then(|| Error::Gpu("test: simulated device loss".into()))
    }

    /// The simulated error if rebuilding the GPU detector is to fail.
    fn rebuild(&self) -> Option<Error> {
        self.fail_rebuild
            .then(|| Error::Gpu("test: simulated rebuild failure".into()))
    }
}

#[cfg(not(feature = "test-hooks"))]
impl Hooks {
    fn from_env() -> Result<Hooks, String> {
        Ok(Hooks {})
    }

    fn detect_call(&self, _detector: &Detector) -> Option<Error> {
        None
    }

    fn rebuild(&self) -> Option<Error> {
        None
    }
}

static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Ctrl-C (and SIGTERM) ask the batch to stop after the images in progress.
pub fn install_interrupt_handler() {
    let _ = ctrlc::set_handler(|| INTERRUPTED.store(true, Ordering::SeqCst));
}

/// One input and the files it produces (canonical path, path as shown).
pub struct Task {
    pub input: Input,
    pub shown: String,
    pub record: Option<(PathBuf, PathBuf)>,
    pub overlay: Option<(PathBuf, PathBuf)>,
    /// This image's own region of interest (`--mask-dir`).
    pub mask: Option<PathBuf>,
}

#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Verbosity {
    Quiet,
    Normal,
    Verbose,
}

pub struct Settings {
    pub format: Format,
    pub max_pixels: u64,
    pub jobs: usize,
    pub verbosity: Verbosity,
    pub progress: bool,
    pub parameters: Parameters,
    pub protected: std::collections::HashSet<PathBuf>,
    /// The region of interest of every image (`--mask`), as shown, and read.
    pub mask: Option<(String, MaskImage)>,
}

/// The detector the batch runs, replaced when the GPU fails.
pub struct Engine {
    current: RwLock<Arc<Detector>>,
    config: DetectorConfig,
    /// Serializes GPU runs (and rebuilds), so the time inside is the GPU's.
    gpu_lock: Mutex<()>,
    hooks: Hooks,
}

/// An image's corners and the Canny thresholds it ran with.
type Detected = (Vec<Corner>, EdgeThresholdsUsed, ListCounts);

impl Engine {
    pub fn new(detector: Detector, config: DetectorConfig) -> Result<Engine, String> {
        Ok(Engine {
            current: RwLock::new(Arc::new(detector)),
            config,
            gpu_lock: Mutex::new(()),
            hooks: Hooks::from_env()?,
        })
    }

    fn current(&self) -> Arc<Detector> {
        Arc::clone(&self.current.read().unwrap_or_else(|e| e.into_inner()))
    }

    pub fn backend(&self) -> Backend {
        self.current().backend()
    }

    /// Detects `gray`'s corners, saying which backend ran; after a GPU
    /// error, also a notice saying what the following images run on.
    fn detect(
        &self,
        gray: &Gray,
        roi: Option<Roi>,
    ) -> (Result<Detected, Error>, Duration, Backend, Option<String>) {
        // For the GPU the clock runs inside the lock: time on the device,
        // not time waiting for it.
        let _guard = (self.backend() == Backend::Gpu)
            .then(|| self.gpu_lock.lock().unwrap_or_else(|e| e.into_inner()));
        // Read after the lock: a detector replaced while this thread waited
        // is not used again.
        let detector = self.current();
        let t = Instant::now();
        let result = match self.hooks.detect_call(&detector) {
            Some(simulated) => Err(simulated),
            None => match roi {
                None => detector.detect_with_counts(gray),
                Some(r) => detector.detect_masked_with_counts(gray, r),
            },
        };
        let elapsed = t.elapsed();
        // A lost device fails every later call too, whatever this one said.
        let lost = matches!(
            result,
            Err(Error::Gpu(_) | Error::Device { .. } | Error::DeviceLost(_))
        ) || detector.is_device_lost();
        let notice = (lost && detector.backend() == Backend::Gpu)
            .then(|| self.replace(&detector))
            .flatten();
        (result, elapsed, detector.backend(), notice)
    }

    /// Replaces `failed` (unless another thread already did) with a fresh
    /// GPU detector, or the reference one if none can be built. Called with
    /// the GPU lock held, so no GPU run is in flight.
    fn replace(&self, failed: &Arc<Detector>) -> Option<String> {
        let mut current = self.current.write().unwrap_or_else(|e| e.into_inner());
        if !Arc::ptr_eq(&current, failed) {
            return None;
        }
        let fresh = match self.hooks.rebuild() {
            Some(simulated) => Err(simulated),
            None => Detector::new(self.config, Backend::Gpu),
        };
        let (detector, notice) = match fresh {
            Ok(d) => (
                d,
                "rebuilt the GPU device after a GPU error; continuing on the GPU".to_string(),
            ),
            Err(e) => match Detector::new(self.config, Backend::Reference) {
                Ok(d) => (
                    d,
                    format!(
                        "cannot rebuild the GPU device after a GPU error ({e}); \
                         continuing on the reference backend"
                    ),
                ),
                // The configuration was valid a moment ago; keep the old
                // detector and let each image report what happens.
                Err(e2) => return Some(format!("cannot rebuild the detector: {e}; {e2}")),
            },
        };
        *current = Arc::new(detector);
        Some(notice)
    }
}

/// Where the records that are not files of their own go: JSON lines, or
/// anything on stdout (where CSV rows follow one header).
pub enum Sink {
    /// Every task writes its own file.
    Files,
    Stdout,
    File(AtomicFile),
}

#[derive(Default)]
pub struct Summary {
    pub done: usize,
    pub failed: usize,
    pub corners: usize,
    pub megapixels: f64,
    pub interrupted: bool,
    pub broken_pipe: bool,
}

struct Success {
    width: u32,
    height: u32,
    /// The backend that detected this image's corners.
    backend: Backend,
    corners: usize,
    line: Option<Vec<u8>>,
    decode: Duration,
    detect: Duration,
    write: Duration,
}

pub fn run(tasks: &[Task], engine: &Engine, settings: &Settings, mut sink: Sink) -> Summary {
    let start = Instant::now();
    let bar = progress_bar(settings.progress, tasks.len());
    let next = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    let (sender, receiver) = mpsc::channel::<(usize, Outcome)>();
    let mut summary = Summary::default();
    let mut detect_total = Duration::ZERO;
    // One CSV table on stdout: its header first, even with no rows.
    if matches!(sink, Sink::Stdout) && settings.format == Format::Csv {
        if let Err(e) = emit_line(&mut sink, &output::csv_header(true)) {
            stop.store(true, Ordering::SeqCst);
            if e.kind() == io::ErrorKind::BrokenPipe {
                summary.broken_pipe = true;
            } else {
                summary.failed += 1;
                report_error(format_args!("cannot write to standard output: {e}"));
            }
        }
    }
    std::thread::scope(|scope| {
        for _ in 0..settings.jobs.clamp(1, tasks.len().max(1)) {
            let sender = sender.clone();
            let (next, stop) = (&next, &stop);
            scope.spawn(move || loop {
                if INTERRUPTED.load(Ordering::SeqCst) || stop.load(Ordering::SeqCst) {
                    break;
                }
                let i = next.fetch_add(1, Ordering::SeqCst);
                let Some(task) = tasks.get(i) else { break };
                let outcome = process(task, engine, settings);
                if sender.send((i, outcome)).is_err() {
                    break;
                }
            });
        }
        drop(sender);
        // Results arrive in any order; they are reported in input order.
        let mut pending = BTreeMap::new();
        let mut emitted = 0usize;
        for (i, outcome) in receiver {
            bar.inc(1);
            pending.insert(i, outcome);
            while let Some(outcome) = pending.remove(&emitted) {
                let task = &tasks[emitted];
                emitted += 1;
                match outcome.result {
                    Ok(s) => {
                        summary.done += 1;
                        summary.corners += s.corners;
                        summary.megapixels += f64::from(s.width) * f64::from(s.height) / 1e6;
                        detect_total += s.detect;
                        if let Some(line) = &s.line {
                            if let Err(e) = emit_line(&mut sink, line) {
                                stop.store(true, Ordering::SeqCst);
                                if e.kind() == io::ErrorKind::BrokenPipe {
                                    summary.broken_pipe = true;
                                } else {
                                    summary.failed += 1;
                                    bar.suspend(|| report_error(format_args!("{e}")));
                                }
                            }
                        }
                        if settings.verbosity == Verbosity::Verbose {
                            bar.suspend(|| verbose_line(task, &s));
                        }
                    }
                    Err(reason) => {
                        summary.failed += 1;
                        bar.suspend(|| report_error(format_args!("{}: {reason}", task.shown)));
                    }
                }
                if let Some(notice) = &outcome.notice {
                    bar.suspend(|| {
                        let _ = writeln!(io::stderr().lock(), "warning: {notice}");
                    });
                }
            }
        }
    });
    bar.finish_and_clear();
    summary.interrupted = INTERRUPTED.load(Ordering::SeqCst);
    if let Err(e) = finish_sink(sink) {
        summary.failed += 1;
        report_error(e);
    }
    let wall = start.elapsed();
    if summary.interrupted {
        report_error(format_args!(
            "interrupted: {} of {} inputs done; finished outputs are kept",
            summary.done + summary.failed,
            tasks.len()
        ));
    }
    if settings.verbosity == Verbosity::Quiet {
        // Quiet prints errors only: the count of failures, not the summary.
        if summary.failed > 0 {
            report_error(format_args!(
                "{} of {} inputs failed",
                summary.failed,
                tasks.len()
            ));
        }
    } else {
        print_summary(&summary, tasks.len(), wall, detect_total, engine.backend());
    }
    summary
}

fn progress_bar(shown: bool, total: usize) -> ProgressBar {
    if !shown {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::stderr());
    if let Ok(style) = ProgressStyle::with_template(
        "{elapsed_precise} {wide_bar} {pos}/{len} images {rate} ETA {eta}",
    ) {
        // indicatif's own `{per_sec}` prints four decimals (`18.6457/s`).
        let style = style.with_key(
            "rate",
            |state: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                let _ = write!(w, "{:.1}/s", state.per_sec());
            },
        );
        bar.set_style(style);
    }
    bar
}

struct Outcome {
    result: Result<Success, String>,
    /// Printed after the image's own line: what the batch does after a GPU
    /// error.
    notice: Option<String>,
}

fn process(task: &Task, engine: &Engine, settings: &Settings) -> Outcome {
    let mut notice = None;
    let result = process_inner(task, engine, settings, &mut notice);
    Outcome { result, notice }
}

fn process_inner(
    task: &Task,
    engine: &Engine,
    settings: &Settings,
    notice: &mut Option<String>,
) -> Result<Success, String> {
    if let Some(problem) = &task.input.problem {
        return Err(problem.clone());
    }
    for (target, shown) in task.record.iter().chain(&task.overlay) {
        if settings.protected.contains(target) {
            return Err(format!(
                "refusing to write {}: that is an input file",
                shown.display()
            ));
        }
    }
    let t0 = Instant::now();
    let image = decode(
        &task.input.path,
        settings.max_pixels,
        task.overlay.is_some(),
    )?;
    let own_mask = match &task.mask {
        Some(path) => Some(
            decode_mask(path, settings.max_pixels)
                .map(|m| (path.display().to_string(), m))
                .map_err(|e| format!("mask {}: {e}", path.display()))?,
        ),
        None => None,
    };
    let mask = own_mask.as_ref().or(settings.mask.as_ref());
    let roi = match mask {
        None => None,
        Some((shown, m)) => {
            if (m.width, m.height) != (image.width, image.height) {
                return Err(format!(
                    "mask {shown} is {}×{} but the image is {}×{} (as displayed); \
                     they must be the same size",
                    m.width, m.height, image.width, image.height
                ));
            }
            Some(Roi::new(m.width, m.height, &m.data).map_err(|e| format!("mask {shown}: {e}"))?)
        }
    };
    let decode_time = t0.elapsed();
    let (corners, detect_time, backend, after) = engine.detect(&image.gray, roi);
    *notice = after;
    let (corners, thresholds, counts) = corners.map_err(|e| format!("detection failed: {e}"))?;
    // JSON has no NaN or infinity; never write a record that would need one.
    if corners
        .iter()
        .any(|c| !(c.x.is_finite() && c.y.is_finite() && c.response.is_finite()))
    {
        return Err("detection failed: a corner has a non-finite value".into());
    }
    let t_write = Instant::now();
    let record = ImageOut {
        image: &task.shown,
        width: image.width,
        height: image.height,
        orientation: image.orientation,
        corners: corners.iter().map(CornerOut::from).collect(),
        counts: CountsOut::new(&counts, &settings.parameters.config),
        parameters: &settings.parameters.with_thresholds(&thresholds),
    };
    let mut line = None;
    let write = |(target, shown): &(PathBuf, PathBuf), bytes: &[u8]| {
        output::write_atomically(target, bytes)
            .map_err(|e| format!("cannot write {}: {e}", shown.display()))
    };
    match (settings.format, &task.record) {
        (Format::Json, Some(t)) => write(t, &output::json_pretty(&record))?,
        (Format::Csv, Some(t)) => write(t, &output::csv(&corners))?,
        // On stdout (one image only, see `detect`).
        (Format::Json, None) => line = Some(output::json_pretty(&record)),
        (Format::Csv, None) => line = Some(output::csv_rows(Some(&task.shown), &corners)),
        (Format::Jsonl, _) => line = Some(output::json_line(&record)),
    }
    if let (Some(t), Some(original)) = (&task.overlay, &image.original) {
        let canvas = overlay::render(original, &corners);
        let mut png = Vec::new();
        let encoder = image::codecs::png::PngEncoder::new_with_quality(
            &mut png,
            image::codecs::png::CompressionType::Fast,
            image::codecs::png::FilterType::Adaptive,
        );
        canvas
            .write_with_encoder(encoder)
            .map_err(|e| format!("cannot encode overlay: {e}"))?;
        write(t, &png)?;
    }
    Ok(Success {
        width: image.width,
        height: image.height,
        backend,
        corners: corners.len(),
        line,
        decode: decode_time,
        detect: detect_time,
        write: t_write.elapsed(),
    })
}

fn emit_line(sink: &mut Sink, line: &[u8]) -> io::Result<()> {
    match sink {
        Sink::Files => Ok(()),
        Sink::Stdout => io::stdout().lock().write_all(line),
        Sink::File(f) => f
            .write_all(line)
            .map_err(|e| io::Error::new(e.kind(), format!("cannot write corners.jsonl: {e}"))),
    }
}

fn finish_sink(sink: Sink) -> Result<(), String> {
    match sink {
        Sink::Files => Ok(()),
        Sink::Stdout => match io::stdout().lock().flush() {
            Err(e) if e.kind() != io::ErrorKind::BrokenPipe => {
                Err(format!("cannot write to standard output: {e}"))
            }
            _ => Ok(()),
        },
        Sink::File(f) => f
            .commit()
            .map_err(|e| format!("cannot write corners.jsonl: {e}")),
    }
}

fn verbose_line(task: &Task, s: &Success) {
    let to: String = [&task.record, &task.overlay]
        .into_iter()
        .flatten()
        .map(|(_, shown)| format!(" -> {}", shown.display()))
        .collect();
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    let backend = match s.backend {
        Backend::Gpu => "gpu",
        Backend::Reference => "reference",
    };
    let _ = writeln!(
        io::stderr().lock(),
        "{}: {} corners{to} ({}×{}; {backend}; decode {:.1} ms, detect {:.1} ms, write {:.1} ms)",
        task.shown,
        s.corners,
        s.width,
        s.height,
        ms(s.decode),
        ms(s.detect),
        ms(s.write)
    );
}

/// The run's last line: counts, then rates where any image was done.
fn print_summary(s: &Summary, inputs: usize, wall: Duration, detect: Duration, backend: Backend) {
    let secs = wall.as_secs_f64().max(1e-9);
    let failed = if s.failed == 0 {
        "0 failed".to_string()
    } else {
        format!("{} of {inputs} inputs failed", s.failed)
    };
    let images = format!("{} image{}", s.done, if s.done == 1 { "" } else { "s" });
    if s.done == 0 {
        let _ = writeln!(io::stderr().lock(), "{images}, {failed} in {secs:.2} s");
        return;
    }
    let share = match backend {
        Backend::Gpu => format!(
            "GPU detect {:.2} s, {:.0}% of wall time",
            detect.as_secs_f64(),
            100.0 * detect.as_secs_f64() / secs
        ),
        Backend::Reference => format!(
            "reference detect {:.2} s summed over threads",
            detect.as_secs_f64()
        ),
    };
    let _ = writeln!(
        io::stderr().lock(),
        "{images}, {} corners, {failed} in {:.2} s: {:.1} images/s, {:.2} megapixels/s; {share}",
        s.corners,
        secs,
        s.done as f64 / secs,
        s.megapixels / secs,
    );
}

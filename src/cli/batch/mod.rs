//! The batch pipeline: `--jobs` worker threads each take the next input
//! and process it ([`process`]: decode, detect on the one shared
//! [`Engine`], write its files). GPU runs are serialized on the engine's
//! lock, so decoding and writing on the other threads overlap them. The
//! main thread reports results in input order, writes the records that go
//! to the [`Sink`] in input order, drives the progress bar and prints the
//! summary.

mod engine;
mod process;
mod sink;
mod task;

use std::collections::BTreeMap;
use std::io::{self, Write};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use optcorner::Backend;

use super::output::{self, Format};
use super::report_error;
use process::{process, Outcome, Success};

pub use engine::Engine;
pub use sink::Sink;
pub use task::{Settings, Task, Verbosity};

static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Ctrl-C (and SIGTERM) ask the batch to stop after the images in progress.
pub fn install_interrupt_handler() {
    let _ = ctrlc::set_handler(|| INTERRUPTED.store(true, Ordering::SeqCst));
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

pub fn run(tasks: &[Task], engine: &Engine, settings: &Settings, sink: Sink) -> Summary {
    let start = Instant::now();
    let stop = AtomicBool::new(false);
    let mut report = Report {
        bar: progress_bar(settings.progress, tasks.len()),
        verbose: settings.verbosity == Verbosity::Verbose,
        sink,
        stop: &stop,
        summary: Summary::default(),
        detect_total: Duration::ZERO,
    };
    // One CSV table on stdout: its header first, even with no rows.
    if matches!(report.sink, Sink::Stdout) && settings.format == Format::Csv {
        if let Err(e) = report.sink.emit(&output::csv_header(true)) {
            if report.sink_failed(&e) {
                report_error(format_args!("cannot write to standard output: {e}"));
            }
        }
    }
    let next = AtomicUsize::new(0);
    let (sender, receiver) = mpsc::channel::<(usize, Outcome)>();
    std::thread::scope(|scope| {
        for _ in 0..settings.jobs.clamp(1, tasks.len().max(1)) {
            let sender = sender.clone();
            let (next, stop) = (&next, &stop);
            scope.spawn(move || work(tasks, engine, settings, next, stop, sender));
        }
        drop(sender);
        // Results arrive in any order; they are reported in input order.
        let mut pending = BTreeMap::new();
        let mut emitted = 0usize;
        for (i, outcome) in receiver {
            report.bar.inc(1);
            pending.insert(i, outcome);
            while let Some(outcome) = pending.remove(&emitted) {
                report.outcome(&tasks[emitted], outcome);
                emitted += 1;
            }
        }
    });
    let Report {
        bar,
        sink,
        mut summary,
        detect_total,
        ..
    } = report;
    bar.finish_and_clear();
    summary.interrupted = INTERRUPTED.load(Ordering::SeqCst);
    if let Err(e) = sink.finish() {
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
    if summary.broken_pipe && settings.verbosity != Verbosity::Quiet {
        let _ = writeln!(
            io::stderr().lock(),
            "note: standard output closed: {} of {} inputs written, the run stopped",
            summary.done,
            tasks.len()
        );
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

/// One worker: takes the next task until there is none, or the batch stops.
fn work(
    tasks: &[Task],
    engine: &Engine,
    settings: &Settings,
    next: &AtomicUsize,
    stop: &AtomicBool,
    sender: mpsc::Sender<(usize, Outcome)>,
) {
    loop {
        if INTERRUPTED.load(Ordering::SeqCst) || stop.load(Ordering::SeqCst) {
            break;
        }
        let i = next.fetch_add(1, Ordering::SeqCst);
        let Some(task) = tasks.get(i) else { break };
        let outcome = process(task, engine, settings);
        if sender.send((i, outcome)).is_err() {
            break;
        }
    }
}

/// The main thread's side of a batch: what it has reported so far.
struct Report<'a> {
    bar: ProgressBar,
    verbose: bool,
    sink: Sink,
    /// Set when the sink can take no more: the workers stop.
    stop: &'a AtomicBool,
    summary: Summary,
    detect_total: Duration,
}

impl Report<'_> {
    /// Counts one task's outcome, writes its record to the sink, prints its
    /// error, verbose line and notice.
    fn outcome(&mut self, task: &Task, outcome: Outcome) {
        match outcome.result {
            Ok(s) => {
                // An image counts as done once its record is written.
                let written = match &s.line {
                    Some(line) => match self.sink.emit(line) {
                        Ok(()) => true,
                        Err(e) => {
                            if self.sink_failed(&e) {
                                self.bar.suspend(|| report_error(format_args!("{e}")));
                            }
                            false
                        }
                    },
                    None => true,
                };
                if written {
                    self.summary.done += 1;
                    self.summary.corners += s.corners;
                    self.summary.megapixels += f64::from(s.width) * f64::from(s.height) / 1e6;
                    self.detect_total += s.detect;
                    if self.verbose {
                        self.bar.suspend(|| verbose_line(task, &s));
                    }
                }
            }
            Err(reason) => {
                self.summary.failed += 1;
                self.bar
                    .suspend(|| report_error(format_args!("{}: {reason}", task.shown)));
            }
        }
        if let Some(notice) = &outcome.notice {
            self.bar.suspend(|| {
                let _ = writeln!(io::stderr().lock(), "warning: {notice}");
            });
        }
    }

    /// The sink failed: the batch stops. A closed pipe ends it quietly;
    /// any other error counts as a failure, to be reported (true).
    fn sink_failed(&mut self, e: &io::Error) -> bool {
        self.stop.store(true, Ordering::SeqCst);
        if e.kind() == io::ErrorKind::BrokenPipe {
            self.summary.broken_pipe = true;
            false
        } else {
            self.summary.failed += 1;
            true
        }
    }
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

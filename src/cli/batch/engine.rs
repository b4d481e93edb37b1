//! The detector a batch runs, shared by its worker threads, and its
//! recovery: a GPU error while detecting one image (a lost device, say)
//! fails that image; the GPU detector is then rebuilt for the images that
//! follow, or, when that fails, the rest of the batch runs on the reference
//! backend.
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

#[cfg(feature = "test-hooks")]
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, RwLock};
use std::time::{Duration, Instant};

use optcorner::{
    Backend, Corner, Detector, DetectorConfig, EdgeThresholdsUsed, Error, ListCounts, Roi,
};

use crate::cli::decode::Gray;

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

/// The detector the batch runs, replaced when the GPU fails.
pub struct Engine {
    current: RwLock<Arc<Detector>>,
    config: DetectorConfig,
    /// Serializes GPU runs (and rebuilds), so the time inside is the GPU's.
    gpu_lock: Mutex<()>,
    hooks: Hooks,
}

/// An image's corners and the Canny thresholds it ran with.
pub type Detected = (Vec<Corner>, EdgeThresholdsUsed, ListCounts);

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
    pub fn detect(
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

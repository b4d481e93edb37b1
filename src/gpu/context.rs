//! The least ceremony for a headless compute device: adapter, device, buffers,
//! pipelines, dispatch and read-back, behind one small type.

use std::sync::{Arc, Mutex};

use super::geometry::Geometry;
use super::pipeline_cache::DiskPipelineCache;

use bytemuck::Pod;
use wgpu::util::DeviceExt;

use crate::error::{Error, NoAdapter};

/// What the CLI's `info` and the benchmarks report about the adapter.
#[derive(Clone, Debug)]
pub struct AdapterSummary {
    pub name: String,
    pub backend: String,
    pub device_type: String,
    pub driver: String,
    pub max_storage_buffer_binding_size: u64,
    pub max_buffer_size: u64,
    pub max_compute_workgroups_per_dimension: u32,
    pub timestamp_queries: bool,
    /// The file that keeps compiled pipelines between processes, where the
    /// adapter has a pipeline cache and there is a cache directory (see
    /// `src/gpu/pipeline_cache.rs`).
    pub pipeline_cache: Option<std::path::PathBuf>,
    /// The dispatch shapes detectors on this context build (chosen by the
    /// adapter's type; see [`GpuContext::with_geometry`]).
    pub geometry: Geometry,
}

/// A device and queue on the first adapter found, with errors captured
/// instead of panicking.
pub struct GpuContext {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub summary: AdapterSummary,
    errors: Arc<Mutex<Vec<String>>>,
    /// Why the device was lost, once it is. wgpu drops the errors of calls
    /// on a lost device (they are "surfaced via the device-lost callback"),
    /// so this, not `errors`, is what tells a lost device apart.
    lost: Arc<Mutex<Option<String>>>,
    pipeline_cache: Option<DiskPipelineCache>,
}

/// The window-system surface extensions that wgpu-hal enables on every
/// Vulkan instance it creates on Linux and the BSDs.
#[cfg(all(unix, not(target_os = "android"), not(target_vendor = "apple")))]
const WSI_SURFACE_EXTENSIONS: [&std::ffi::CStr; 3] = [
    c"VK_KHR_xlib_surface",
    c"VK_KHR_xcb_surface",
    c"VK_KHR_wayland_surface",
];

/// A wgpu instance for compute only: on Linux and the BSDs, a Vulkan
/// instance without the window-system surface extensions.
///
/// wgpu-hal enables `VK_KHR_{xlib,xcb,wayland}_surface` whenever the loader
/// offers them. Mesa's implicit `VK_LAYER_MESA_device_select` layer (Mesa
/// 22.3 and others) takes an enabled `VK_KHR_wayland_surface` to mean "a
/// Wayland client" and calls `wl_display_connect(NULL)` in each
/// `vkEnumeratePhysicalDevices` to find the compositor's GPU (and
/// `xcb_connect` for `VK_KHR_xcb_surface`). Without a session,
/// libwayland-client then prints `error: XDG_RUNTIME_DIR is invalid or not
/// set in the environment.` on stderr, once per enumeration (twice per
/// run). A detector never presents to a window, so it asks for none of
/// them; the layer then skips its window-system probes.
///
/// Elsewhere, where `desc` leaves out Vulkan, or where this instance cannot
/// be made, it is `wgpu::Instance::new(desc)` as before (which then reports
/// the same failure as no adapter).
fn headless_instance(desc: wgpu::InstanceDescriptor) -> wgpu::Instance {
    #[cfg(all(unix, not(target_os = "android"), not(target_vendor = "apple")))]
    if desc.backends.contains(wgpu::Backends::VULKAN) {
        use wgpu::hal::vulkan;
        let hal_desc = wgpu::hal::InstanceDescriptor {
            // What wgpu-core names its own instances.
            name: "wgpu",
            flags: desc.flags,
            memory_budget_thresholds: desc.memory_budget_thresholds,
            backend_options: desc.backend_options.clone(),
            telemetry: None,
            display: None,
        };
        let without_wsi: Box<vulkan::CreateInstanceCallback> = Box::new(|args| {
            args.extensions
                .retain(|name| !WSI_SURFACE_EXTENSIONS.contains(name));
        });
        // SAFETY: `init_with_callback` asks the callback not to remove
        // extensions, since wgpu-hal may assume an available one enabled.
        // These three are the exception: wgpu-hal 30 uses them only to
        // create xlib/xcb/Wayland surfaces, and it checks the instance's
        // list of enabled extensions (this list, after the callback) first,
        // answering an error when one is missing. This context creates no
        // surface. (Recheck on a wgpu upgrade: wgpu-hal's
        // `vulkan::Instance::desired_extensions` and its users.)
        let made = unsafe { vulkan::Instance::init_with_callback(&hal_desc, Some(without_wsi)) };
        if let Ok(hal) = made {
            // SAFETY: a Vulkan instance just made by wgpu-hal, handed over
            // whole to a wgpu-core instance that owns it.
            let mut global = unsafe {
                wgpu::wgc::global::Global::from_hal_instance::<wgpu::hal::api::Vulkan>("wgpu", hal)
            };
            // wgpu-core gives an instance made from a hal one its default
            // flags; give it `desc.flags` (with the `WGPU_VALIDATION`,
            // `WGPU_ALLOW_UNDERLYING_NONCOMPLIANT_ADAPTER`… variables), as
            // `wgpu::Instance::new` would. The emptied `global` holds nothing.
            let mut core = std::mem::take(&mut global.instance);
            core.flags = desc.flags;
            // SAFETY: the instance is whole and no longer shared with `global`.
            return unsafe { wgpu::Instance::from_core(core) };
        }
    }
    wgpu::Instance::new(desc)
}

impl GpuContext {
    /// Opens the adapter chosen by wgpu's defaults (and the `WGPU_*`
    /// environment variables, e.g. `WGPU_ADAPTER_NAME=llvmpipe`).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn new() -> Result<GpuContext, Error> {
        pollster::block_on(Self::new_async())
    }

    /// [`new`](Self::new), awaited: the one way in the browser, where
    /// nothing may block.
    pub async fn new_async() -> Result<GpuContext, Error> {
        let instance =
            headless_instance(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapter = instance
            .request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                ..Default::default()
            })
            .await
            .map_err(|e| Error::NoAdapter(NoAdapter::from_wgpu_message(&e.to_string())))?;
        let info = adapter.get_info();
        let limits = adapter.limits();
        let timestamp_queries = adapter.features().contains(wgpu::Features::TIMESTAMP_QUERY);
        let required_features =
            adapter.features() & (wgpu::Features::TIMESTAMP_QUERY | wgpu::Features::PIPELINE_CACHE);
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("optcorner"),
                required_features,
                required_limits: limits.clone(),
                ..Default::default()
            })
            .await
            .map_err(|e| Error::Device {
                adapter: info.name.clone(),
                reason: e.to_string(),
            })?;
        let errors = Arc::new(Mutex::new(Vec::new()));
        let sink = errors.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            sink.lock()
                .unwrap_or_else(|p| p.into_inner())
                .push(e.to_string());
        }));
        let lost = Arc::new(Mutex::new(None));
        let lost_sink = lost.clone();
        device.set_device_lost_callback(move |reason, message| {
            let why = match (reason, message.trim()) {
                (wgpu::DeviceLostReason::Destroyed, "") => "the device was destroyed".to_string(),
                (wgpu::DeviceLostReason::Destroyed, m) => format!("the device was destroyed: {m}"),
                (_, "") => "reason unknown".to_string(),
                (_, m) => m.to_string(),
            };
            lost_sink
                .lock()
                .unwrap_or_else(|p| p.into_inner())
                .get_or_insert(why);
        });
        let pipeline_cache = DiskPipelineCache::open(&device, &info);
        let summary = AdapterSummary {
            name: info.name.clone(),
            backend: format!("{:?}", info.backend),
            device_type: format!("{:?}", info.device_type),
            driver: format!("{} {}", info.driver, info.driver_info)
                .trim()
                .to_string(),
            max_storage_buffer_binding_size: limits.max_storage_buffer_binding_size as u64,
            max_buffer_size: limits.max_buffer_size,
            max_compute_workgroups_per_dimension: limits.max_compute_workgroups_per_dimension,
            timestamp_queries,
            pipeline_cache: pipeline_cache.as_ref().map(|c| c.path().to_path_buf()),
            geometry: Geometry::for_device_type(info.device_type),
        };
        Ok(GpuContext {
            device,
            queue,
            summary,
            errors,
            lost,
            pipeline_cache,
        })
    }

    /// This context with detectors built in `geometry` instead of the one
    /// its adapter's type picks: to compare the two on one adapter. Either
    /// gives the same corners, up to f32 rounding.
    pub fn with_geometry(mut self, geometry: Geometry) -> GpuContext {
        self.summary.geometry = geometry;
        self
    }

    /// Whether the device was lost; nothing runs on it again.
    pub fn is_lost(&self) -> bool {
        self.lost_error().is_some()
    }

    /// [`Error::DeviceLost`] once the device is lost.
    pub fn check_lost(&self) -> Result<(), Error> {
        match self.lost_error() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    fn lost_error(&self) -> Option<Error> {
        let lost = self.lost.lock().unwrap_or_else(|p| p.into_inner());
        lost.as_ref().map(|why| Error::DeviceLost(why.clone()))
    }

    #[cfg(not(target_arch = "wasm32"))]
    fn mark_lost(&self, why: String) {
        self.lost
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .get_or_insert(why);
    }

    /// The first GPU error since the last call, if any; a lost device
    /// first, since the errors after a loss are only its echoes (a
    /// read-back buffer that could not be made, say).
    pub fn take_error(&self) -> Result<(), Error> {
        self.check_lost()?;
        let mut errors = self.errors.lock().unwrap_or_else(|p| p.into_inner());
        let first = errors.drain(..).next();
        match first {
            Some(e) => Err(Error::Gpu(e)),
            None => Ok(()),
        }
    }

    /// A pipeline for the shader's `main`, with its `override` constants set.
    /// Loop bounds are overrides so that the driver can unroll them.
    ///
    /// The shaders are this crate's own (`source` is one of
    /// [`super::shaders`], with constants the host writes from a validated
    /// configuration), so wgpu's loop bounding is off: on lavapipe its
    /// counters in every loop doubled the time to build the pipelines
    /// (BENCHMARKS.md, Speed). Bounds checks stay on.
    pub(super) fn compute_pipeline(
        &self,
        label: &str,
        source: &str,
        constants: &[(&str, f64)],
    ) -> wgpu::ComputePipeline {
        let mut checks = wgpu::ShaderRuntimeChecks::checked();
        checks.force_loop_bounding = false;
        let descriptor = shader_descriptor(label, source);
        // SAFETY: every loop in `shaders/` ends. Each runs to a constant, to
        // a radius of at most `config::MAX_RADIUS`, over a strip of the plane, or
        // up a list's count by a stride of at least one (its workgroups
        // times their size). That is all that unbounded loops need; the
        // other checks (bounds) stay on.
        let module = unsafe { self.device.create_shader_module_trusted(descriptor, checks) };
        self.pipeline_for(label, &module, constants)
    }

    /// [`compute_pipeline`](Self::compute_pipeline) with wgpu's loop
    /// bounding on, for the one shader that runs faster with it (the
    /// sub-mask stage's strip walk: 12 % on lavapipe, BENCHMARKS.md, Speed),
    /// at the cost of a longer build.
    pub(super) fn compute_pipeline_loop_bounded(
        &self,
        label: &str,
        source: &str,
        constants: &[(&str, f64)],
    ) -> wgpu::ComputePipeline {
        let module = self
            .device
            .create_shader_module(shader_descriptor(label, source));
        self.pipeline_for(label, &module, constants)
    }

    fn pipeline_for(
        &self,
        label: &str,
        module: &wgpu::ShaderModule,
        constants: &[(&str, f64)],
    ) -> wgpu::ComputePipeline {
        self.device
            .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(label),
                layout: None,
                module,
                entry_point: Some("main"),
                compilation_options: wgpu::PipelineCompilationOptions {
                    constants,
                    // Every shader writes its workgroup memory before reading it.
                    zero_initialize_workgroup_memory: false,
                },
                cache: self.pipeline_cache.as_ref().map(|c| &c.cache),
            })
    }

    /// Keeps what the pipeline cache learnt for the next process.
    pub fn save_pipeline_cache(&self) {
        if let Some(cache) = &self.pipeline_cache {
            cache.save();
        }
    }

    /// A storage buffer of `size` bytes that can also be cleared, written and
    /// read back.
    pub fn storage(&self, label: &str, size: u64) -> wgpu::Buffer {
        self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size: size.max(4),
            usage: wgpu::BufferUsages::STORAGE
                | wgpu::BufferUsages::COPY_DST
                | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        })
    }

    /// Three workgroup counts that a shader writes and
    /// `dispatch_workgroups_indirect` reads.
    pub fn indirect(&self, label: &str) -> wgpu::Buffer {
        self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size: 12,
            usage: wgpu::BufferUsages::STORAGE
                | wgpu::BufferUsages::INDIRECT
                | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        })
    }

    pub fn storage_init<T: Pod>(&self, label: &str, data: &[T]) -> wgpu::Buffer {
        self.device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: bytemuck::cast_slice(data),
                usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            })
    }

    pub fn uniform<T: Pod>(&self, label: &str, value: &[T]) -> wgpu::Buffer {
        self.device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: bytemuck::cast_slice(value),
                usage: wgpu::BufferUsages::UNIFORM,
            })
    }

    /// A bind group whose binding `i` is `buffers[i]`, for a pipeline with an
    /// automatic layout.
    pub fn bind_group(
        &self,
        pipeline: &wgpu::ComputePipeline,
        buffers: &[&wgpu::Buffer],
    ) -> wgpu::BindGroup {
        self.bind_group_from(pipeline, 0, buffers)
    }

    /// Like [`bind_group`](Self::bind_group), from binding `first` on: for
    /// the shaders that do not read the shared uniform at binding 0.
    pub fn bind_group_from(
        &self,
        pipeline: &wgpu::ComputePipeline,
        first: u32,
        buffers: &[&wgpu::Buffer],
    ) -> wgpu::BindGroup {
        let entries: Vec<wgpu::BindGroupEntry> = buffers
            .iter()
            .enumerate()
            .map(|(i, b)| wgpu::BindGroupEntry {
                binding: first + i as u32,
                resource: b.as_entire_binding(),
            })
            .collect();
        self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout: &pipeline.get_bind_group_layout(0),
            entries: &entries,
        })
    }

    /// Submits `encoder` and waits for it.
    pub async fn submit_and_wait(&self, encoder: wgpu::CommandEncoder) -> Result<(), Error> {
        self.queue.submit([encoder.finish()]);
        self.wait().await
    }

    /// Waits for the work submitted so far; the GPU errors it raised, if any.
    pub async fn wait(&self) -> Result<(), Error> {
        // Nothing completes on a lost device: fail before waiting on it.
        self.check_lost()?;
        self.wait_for_queue().await?;
        self.take_error()
    }

    #[cfg(not(target_arch = "wasm32"))]
    async fn wait_for_queue(&self) -> Result<(), Error> {
        // wgpu 30's `Device::poll` answers a timeout as an error but panics
        // on any other (`handle_error_fatal`), and a device lost in the
        // driver (`VK_ERROR_DEVICE_LOST`) is such an error. wgpu-core has
        // already marked the device lost by the time it panics, so the
        // device is not used again; the panic hook still prints the message.
        let polled = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            self.device.poll(wgpu::PollType::wait_indefinitely())
        }));
        match polled {
            Ok(Ok(_)) => {}
            Ok(Err(e)) => return Err(Error::Gpu(e.to_string())),
            Err(panic) => {
                let message = panic
                    .downcast_ref::<String>()
                    .map(String::as_str)
                    .or_else(|| panic.downcast_ref::<&str>().copied())
                    .unwrap_or("Device::poll panicked");
                self.mark_lost(message.trim().to_string());
            }
        }
        Ok(())
    }

    /// The browser's queue says when its work is done (`poll` does
    /// nothing there): the callback runs on its event loop.
    #[cfg(target_arch = "wasm32")]
    async fn wait_for_queue(&self) -> Result<(), Error> {
        let (done, finished) = futures_channel::oneshot::channel();
        self.queue.on_submitted_work_done(move || {
            let _ = done.send(());
        });
        // A dropped callback (a lost device) ends the wait too.
        let _ = finished.await;
        Ok(())
    }

    /// Copies `bytes` bytes of `buffer` from `offset` into host memory.
    pub async fn read<T: Pod>(
        &self,
        buffer: &wgpu::Buffer,
        offset: u64,
        bytes: u64,
    ) -> Result<Vec<T>, Error> {
        if bytes == 0 {
            return Ok(Vec::new());
        }
        let staging = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("read-back"),
            size: bytes,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut encoder = self.device.create_command_encoder(&Default::default());
        encoder.copy_buffer_to_buffer(buffer, offset, &staging, 0, bytes);
        self.submit_and_wait(encoder).await?;
        self.map_read(&staging, bytes).await
    }

    /// The first `bytes` bytes of a `MAP_READ` buffer whose copies have been
    /// submitted and waited for.
    pub async fn map_read<T: Pod>(
        &self,
        staging: &wgpu::Buffer,
        bytes: u64,
    ) -> Result<Vec<T>, Error> {
        self.map_read_with(staging, bytes, |view| bytemuck::cast_slice(view).to_vec())
            .await
    }

    /// `f` of the first `bytes` bytes of a `MAP_READ` buffer whose copies
    /// have been submitted and waited for, read where they are mapped.
    pub async fn map_read_with<R>(
        &self,
        staging: &wgpu::Buffer,
        bytes: u64,
        f: impl FnOnce(&[u8]) -> R,
    ) -> Result<R, Error> {
        let (sender, mut receiver) = futures_channel::oneshot::channel();
        staging
            .slice(..bytes)
            .map_async(wgpu::MapMode::Read, move |r| {
                let _ = sender.send(r);
            });
        self.wait().await?;
        // Natively the wait above ran the callback, whatever became of the
        // mapping: awaiting a callback wgpu kept and never ran would block
        // for good. In the browser it runs on the event loop, awaited.
        #[cfg(not(target_arch = "wasm32"))]
        let mapped = receiver.try_recv().ok().flatten();
        #[cfg(target_arch = "wasm32")]
        let mapped = (&mut receiver).await.ok();
        mapped
            .ok_or_else(|| {
                self.lost_error()
                    .unwrap_or_else(|| Error::Gpu("the read-back's mapping never completed".into()))
            })?
            .map_err(|e| {
                self.lost_error()
                    .unwrap_or_else(|| Error::Gpu(e.to_string()))
            })?;
        let view = staging
            .slice(..bytes)
            .get_mapped_range()
            .map_err(|e| Error::Gpu(e.to_string()))?;
        let out = f(&view);
        drop(view);
        staging.unmap();
        Ok(out)
    }

    /// The whole of `buffer`.
    pub async fn read_all<T: Pod>(&self, buffer: &wgpu::Buffer) -> Result<Vec<T>, Error> {
        self.read(buffer, 0, buffer.size()).await
    }
}

fn shader_descriptor<'a>(label: &'a str, source: &'a str) -> wgpu::ShaderModuleDescriptor<'a> {
    wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    }
}

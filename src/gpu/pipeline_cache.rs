//! wgpu's pipeline cache, kept on disk between processes where the adapter
//! has one (Vulkan), so that a second run skips most of the shader
//! compilation that dominates a detector's start-up.
//!
//! The file lives in `$OPTCORNER_CACHE_DIR`, else `$XDG_CACHE_HOME/optcorner`,
//! else `~/.cache/optcorner`, named by [`wgpu::util::pipeline_cache_key`] (the
//! adapter, the driver and wgpu's cache format). `OPTCORNER_CACHE_DIR=` (set
//! and empty) turns it off. The cache is an accelerator only: a file that
//! cannot be read, is stale or cannot be written changes nothing else.

use std::path::PathBuf;

/// A pipeline cache and the file it came from and goes back to.
pub(super) struct DiskPipelineCache {
    pub cache: wgpu::PipelineCache,
    path: PathBuf,
    /// The size of the data it was created from, to skip rewriting it
    /// unchanged.
    loaded_bytes: usize,
}

/// The directory for cache files, if any.
fn cache_dir() -> Option<PathBuf> {
    match std::env::var_os("OPTCORNER_CACHE_DIR") {
        Some(dir) if dir.is_empty() => None,
        Some(dir) => Some(PathBuf::from(dir)),
        None => std::env::var_os("XDG_CACHE_HOME")
            .filter(|d| !d.is_empty())
            .map(PathBuf::from)
            .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache")))
            .map(|d| d.join("optcorner")),
    }
}

impl DiskPipelineCache {
    /// The cache for this adapter, from its file where there is one; `None`
    /// where the device has no pipeline cache or there is no cache directory.
    pub fn open(device: &wgpu::Device, info: &wgpu::AdapterInfo) -> Option<DiskPipelineCache> {
        if !device.features().contains(wgpu::Features::PIPELINE_CACHE) {
            return None;
        }
        let key = wgpu::util::pipeline_cache_key(info)?;
        let path = cache_dir()?.join(key);
        let data = std::fs::read(&path).ok();
        // SAFETY: the data is what `get_data` returned for an adapter with
        // the same cache key (the file's name), written whole by `save`;
        // wgpu checks its header, and `fallback` makes data it rejects
        // start an empty cache instead of failing.
        let cache = unsafe {
            device.create_pipeline_cache(&wgpu::PipelineCacheDescriptor {
                label: Some("optcorner pipelines"),
                data: data.as_deref(),
                fallback: true,
            })
        };
        Some(DiskPipelineCache {
            cache,
            path,
            loaded_bytes: data.map_or(0, |d| d.len()),
        })
    }

    pub fn path(&self) -> &std::path::Path {
        &self.path
    }

    /// Writes the cache back when it grew: to a temporary file renamed over
    /// the old one, so that a reader never sees half a file.
    pub fn save(&self) {
        let Some(data) = self.cache.get_data() else {
            return;
        };
        if data.len() <= self.loaded_bytes {
            return;
        }
        let Some(dir) = self.path.parent() else {
            return;
        };
        let temporary = self
            .path
            .with_extension(format!("{}.tmp", std::process::id()));
        let written = std::fs::create_dir_all(dir)
            .and_then(|()| std::fs::write(&temporary, &data))
            .and_then(|()| std::fs::rename(&temporary, &self.path));
        if written.is_err() {
            let _ = std::fs::remove_file(&temporary);
        }
    }
}

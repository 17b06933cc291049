//! The device the renderer draws with: adapter, device and queue, what they can draw, and
//! the errors the device reports outside error scopes.

use std::sync::{Arc, Mutex};

use super::error::RenderError;
use super::pipelines::DEPTH_FORMAT;

/// An open device and the log of errors it reported outside error scopes (device loss,
/// say), taken and returned by the next frame instead of wgpu's default panic.
pub(crate) struct Gpu {
    // Kept alive for the adapter and device it made (`None` for a caller's device).
    _instance: Option<wgpu::Instance>,
    pub adapter: wgpu::Adapter,
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    errors: Arc<Mutex<Vec<String>>>,
}

/// Human-readable names of the backends in `b`.
pub(crate) fn backend_names(b: wgpu::Backends) -> String {
    let names: Vec<&str> = [
        (wgpu::Backends::VULKAN, "Vulkan"),
        (wgpu::Backends::GL, "OpenGL"),
        (wgpu::Backends::METAL, "Metal"),
        (wgpu::Backends::DX12, "DirectX 12"),
        (wgpu::Backends::BROWSER_WEBGPU, "WebGPU"),
    ]
    .iter()
    .filter(|(f, _)| b.contains(*f))
    .map(|&(_, n)| n)
    .collect();
    if names.is_empty() {
        "no backend".into()
    } else {
        names.join(", ")
    }
}

fn open_adapter(backends: wgpu::Backends) -> Option<(wgpu::Instance, wgpu::Adapter)> {
    if backends.is_empty() {
        return None;
    }
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
    desc.backends = backends;
    desc.flags = wgpu::InstanceFlags::from_build_config().with_env();
    let instance = wgpu::Instance::new(desc);
    let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
        power_preference: wgpu::PowerPreference::HighPerformance,
        force_fallback_adapter: false,
        compatible_surface: None,
        apply_limit_buckets: false,
    }))
    .ok()?;
    Some((instance, adapter))
}

impl Gpu {
    /// Opens the best adapter among `backends` and a device on it with every limit the
    /// adapter offers, so large images work where the hardware allows.
    pub(crate) fn open(backends: wgpu::Backends) -> Result<Gpu, RenderError> {
        let (instance, adapter) = open_adapter(backends).ok_or_else(|| RenderError::NoAdapter {
            tried: backend_names(backends),
        })?;
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("shellfold render"),
            required_limits: adapter.limits(),
            ..wgpu::DeviceDescriptor::default()
        }))
        .map_err(|e| RenderError::Device(e.to_string()))?;
        Ok(Gpu::with_device(Some(instance), adapter, device, queue))
    }

    /// Takes over `device`: its uncaptured errors and its loss go to the error log.
    pub(crate) fn with_device(
        instance: Option<wgpu::Instance>,
        adapter: wgpu::Adapter,
        device: wgpu::Device,
        queue: wgpu::Queue,
    ) -> Gpu {
        let errors = Arc::new(Mutex::new(Vec::new()));
        let sink = Arc::clone(&errors);
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            if let Ok(mut v) = sink.lock() {
                v.push(e.to_string());
            }
        }));
        let sink = Arc::clone(&errors);
        device.set_device_lost_callback(move |reason, message| {
            if let Ok(mut v) = sink.lock() {
                v.push(format!("device lost ({reason:?}): {message}"));
            }
        });
        Gpu {
            _instance: instance,
            adapter,
            device,
            queue,
            errors,
        }
    }

    /// Returns, as one error, what the device reported outside error scopes since the last
    /// call.
    pub(crate) fn take_errors(&self) -> Result<(), RenderError> {
        let errors = match self.errors.lock() {
            Ok(mut v) => std::mem::take(&mut *v),
            Err(_) => vec!["error log poisoned".into()],
        };
        if errors.is_empty() {
            Ok(())
        } else {
            Err(RenderError::Device(errors.join("; ")))
        }
    }

    /// Refuses sizes the device cannot draw.
    pub(crate) fn check_size(&self, width: u32, height: u32) -> Result<(), RenderError> {
        let max = self.device.limits().max_texture_dimension_2d;
        let reason = if width == 0 || height == 0 {
            Some("width and height must be at least 1".to_string())
        } else if width > max || height > max {
            Some(format!("this device draws at most {max} pixels a side"))
        } else {
            None
        };
        match reason {
            Some(reason) => Err(RenderError::InvalidSize {
                width,
                height,
                reason,
            }),
            None => Ok(()),
        }
    }

    /// Refuses colour formats the frame cannot be drawn into as it is drawn into an image:
    /// sRGB formats (the colours are sRGB already and would be encoded twice), and formats
    /// this adapter cannot render into or blend.
    pub(crate) fn check_format(&self, format: wgpu::TextureFormat) -> Result<(), RenderError> {
        let features = self.adapter.get_texture_format_features(format);
        let refused = if format.is_srgb() {
            Some(format!(
                "{format:?} is sRGB and would encode the sRGB colours again: draw into a view \
                 of format {:?}",
                format.remove_srgb_suffix()
            ))
        } else if !features
            .allowed_usages
            .contains(wgpu::TextureUsages::RENDER_ATTACHMENT)
            || !features
                .flags
                .contains(wgpu::TextureFormatFeatureFlags::BLENDABLE)
        {
            Some(format!(
                "this device cannot draw into {format:?} with blending"
            ))
        } else {
            None
        };
        refused.map_or(Ok(()), |m| Err(RenderError::InvalidTarget(m)))
    }

    /// Samples per pixel for frames drawn into `format`: 4 where both it and the depth
    /// format allow it (every Vulkan driver; some GL ones do not), else 1.
    pub(crate) fn samples(&self, format: wgpu::TextureFormat) -> u32 {
        let msaa = |f| {
            self.adapter
                .get_texture_format_features(f)
                .flags
                .sample_count_supported(4)
        };
        if msaa(format) && msaa(DEPTH_FORMAT) {
            4
        } else {
            1
        }
    }
}

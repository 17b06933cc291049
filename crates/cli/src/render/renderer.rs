//! The renderer: one device and its pipelines, made once, drawing many frames.

use std::sync::{Arc, Mutex};

use super::camera::Camera;
use super::error::RenderError;
use super::pipelines::{Pipelines, COLOR_FORMAT, DEPTH_FORMAT};
use super::prepare::{prepare_diagram, prepare_scene};
use super::scene::{Diagram, Scene};
use super::style::{DiagramStyle, Style};
use super::target::Target;

/// A headless renderer: owns the wgpu instance, adapter, device and pipelines. Frames are
/// drawn offscreen and read back as RGBA images; no window or surface is involved.
pub struct Renderer {
    // Kept alive for the adapter and device it made.
    _instance: wgpu::Instance,
    pub(crate) adapter: wgpu::Adapter,
    pub(crate) device: wgpu::Device,
    pub(crate) queue: wgpu::Queue,
    pub(crate) pipelines: Pipelines,
    pub(crate) samples: u32,
    pub(crate) target: Option<Target>,
    /// Errors the device reported outside an error scope (device loss, say), taken and
    /// returned by the next frame instead of wgpu's default panic.
    pub(crate) errors: Arc<Mutex<Vec<String>>>,
}

/// Human-readable names of the backends in `b`.
fn backend_names(b: wgpu::Backends) -> String {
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

impl Renderer {
    /// Opens the best adapter: the backends named by `WGPU_BACKEND` when that is set, else
    /// Vulkan (a GPU's driver, or lavapipe on a machine without one), else any backend.
    ///
    /// # Errors
    /// [`RenderError::NoAdapter`] when no adapter is found; [`RenderError::Device`] when the
    /// adapter cannot open a device.
    pub fn new() -> Result<Renderer, RenderError> {
        if let Some(b) = wgpu::Backends::from_env() {
            return Renderer::with_backends(b);
        }
        match Renderer::with_backends(wgpu::Backends::VULKAN) {
            Err(RenderError::NoAdapter { .. }) => Renderer::with_backends(wgpu::Backends::all())
                .map_err(|e| match e {
                    RenderError::NoAdapter { tried } => RenderError::NoAdapter {
                        tried: format!("Vulkan, then {tried}"),
                    },
                    e => e,
                }),
            r => r,
        }
    }

    /// Opens the best adapter among `backends` only (see [`wgpu::Backends`], re-exported
    /// as [`super::Backends`]).
    ///
    /// # Errors
    /// [`RenderError::NoAdapter`] when none of `backends` has an adapter here (always for an
    /// empty set); [`RenderError::Device`] when the adapter cannot open a device.
    pub fn with_backends(backends: wgpu::Backends) -> Result<Renderer, RenderError> {
        let (instance, adapter) = open_adapter(backends).ok_or_else(|| RenderError::NoAdapter {
            tried: backend_names(backends),
        })?;
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("shellfold render"),
            // Whatever the adapter offers, so large images work where the hardware allows.
            required_limits: adapter.limits(),
            ..wgpu::DeviceDescriptor::default()
        }))
        .map_err(|e| RenderError::Device(e.to_string()))?;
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
        // 4× multisampling where both formats allow it (every Vulkan driver; some GL ones
        // do not), else none.
        let msaa = |f| {
            adapter
                .get_texture_format_features(f)
                .flags
                .sample_count_supported(4)
        };
        let samples = if msaa(COLOR_FORMAT) && msaa(DEPTH_FORMAT) {
            4
        } else {
            1
        };
        let pipelines = Pipelines::new(&device, samples);
        let renderer = Renderer {
            _instance: instance,
            adapter,
            device,
            queue,
            pipelines,
            samples,
            target: None,
            errors,
        };
        take_errors(&renderer.errors)?;
        Ok(renderer)
    }

    /// Draws `scene` as seen by `camera` and returns the image (`camera.width` ×
    /// `camera.height`, RGBA, opaque).
    ///
    /// # Errors
    /// [`RenderError::EmptyScene`] without triangles; [`RenderError::InvalidScene`] for an
    /// index out of range or a non-finite coordinate; [`RenderError::InvalidCamera`] and
    /// [`RenderError::InvalidSize`] for an unusable camera; [`RenderError::Device`] and
    /// [`RenderError::Readback`] when the device fails.
    pub fn render(
        &mut self,
        scene: &Scene,
        style: &Style,
        camera: &Camera,
    ) -> Result<image::RgbaImage, RenderError> {
        self.check_size(camera.width, camera.height)?;
        let frame = prepare_scene(scene, style, camera)?;
        self.draw(&frame)
    }

    /// Draws the flat crease pattern `diagram` seen from above (orthographic, x right, y up),
    /// fitted into a `width`×`height` image: the sheet with its outline, valleys dashed,
    /// mountains dash-dotted.
    ///
    /// # Errors
    /// As [`Renderer::render`].
    pub fn render_diagram(
        &mut self,
        diagram: &Diagram,
        style: &DiagramStyle,
        width: u32,
        height: u32,
    ) -> Result<image::RgbaImage, RenderError> {
        self.check_size(width, height)?;
        let frame = prepare_diagram(diagram, style, width, height)?;
        self.draw(&frame)
    }

    /// The adapter in words, e.g. "llvmpipe (LLVM 19.1.7, 256 bits) via Vulkan (driver
    /// Mesa 25.0.7)".
    pub fn adapter_info(&self) -> String {
        let i = self.adapter.get_info();
        let mut s = format!("{} via {}", i.name, backend_names(i.backend.into()));
        let driver = [i.driver.as_str(), i.driver_info.as_str()]
            .into_iter()
            .filter(|s| !s.is_empty())
            .collect::<Vec<_>>()
            .join(" ");
        if !driver.is_empty() {
            s.push_str(&format!(" (driver {driver})"));
        }
        s
    }
}

/// Returns, as one error, what the device reported outside error scopes since the last call.
pub(crate) fn take_errors(errors: &Mutex<Vec<String>>) -> Result<(), RenderError> {
    let errors = match errors.lock() {
        Ok(mut v) => std::mem::take(&mut *v),
        Err(_) => vec!["error log poisoned".into()],
    };
    if errors.is_empty() {
        Ok(())
    } else {
        Err(RenderError::Device(errors.join("; ")))
    }
}

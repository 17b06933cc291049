//! The renderer, the module's front: one device and its pipelines, made once, drawing many
//! frames, into images read back from the device or into a caller's texture (a window
//! surface's, say).

use super::camera::Camera;
use super::draw::{check_buffers, encode, scoped};
use super::error::RenderError;
use super::gpu::{backend_names, Gpu};
use super::light::shadow_map_size;
use super::pipelines::Pipelines;
use super::prepare::{prepare_diagram, prepare_scene, Prepared};
use super::scene::{Diagram, Scene};
use super::shadow::ShadowMap;
use super::style::{DiagramStyle, Style};
use super::target::{strip_padding, Attachments, Readback, IMAGE_FORMAT};

/// A renderer: owns the wgpu device and pipelines. Frames are drawn into images
/// ([`Renderer::render`], offscreen, no window involved) or into a texture the caller
/// holds ([`Renderer::render_to`]), such as a window surface's current texture; both give
/// the same pixels.
pub struct Renderer {
    gpu: Gpu,
    /// Pipelines for each colour format drawn into so far, the image format's first.
    pipelines: Vec<Pipelines>,
    /// The key light's shadow map, drawn anew for each frame with shadows; kept between
    /// frames that ask for one of the same size.
    shadow: ShadowMap,
    /// Kept between frames of one size and format.
    attachments: Option<Attachments>,
    /// Kept between images of one size.
    readback: Option<Readback>,
}

/// A texture to draw a frame into: a window surface's current texture, or any texture
/// made with [`wgpu::TextureUsages::RENDER_ATTACHMENT`] on the renderer's
/// [`Renderer::device`].
#[derive(Clone, Copy, Debug)]
pub struct ViewTarget<'a> {
    /// A view of the texture (one mip level, one layer).
    pub view: &'a wgpu::TextureView,
    /// The view's format: not sRGB (the colours are sRGB already), renderable and
    /// blendable, e.g. `Bgra8Unorm` or `Rgba8Unorm`.
    pub format: wgpu::TextureFormat,
    /// Width of the texture in pixels.
    pub width: u32,
    /// Height of the texture in pixels.
    pub height: u32,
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
        Renderer::on(Gpu::open(backends)?)
    }

    /// A renderer on a device the caller opened, e.g. on the adapter a window's surface
    /// asked for. The renderer takes over the device's uncaptured-error handler and its
    /// device-lost callback: what they report comes back as an error of the next frame.
    ///
    /// # Errors
    /// [`RenderError::Device`] when the device reports an error while the pipelines are made.
    pub fn from_device(
        adapter: wgpu::Adapter,
        device: wgpu::Device,
        queue: wgpu::Queue,
    ) -> Result<Renderer, RenderError> {
        Renderer::on(Gpu::with_device(None, adapter, device, queue))
    }

    fn on(gpu: Gpu) -> Result<Renderer, RenderError> {
        let pipelines = Pipelines::new(&gpu.device, IMAGE_FORMAT, gpu.samples(IMAGE_FORMAT));
        let shadow = ShadowMap::new(&gpu.device, shadow_map_size(1, 1));
        gpu.take_errors()?;
        Ok(Renderer {
            gpu,
            pipelines: vec![pipelines],
            shadow,
            attachments: None,
            readback: None,
        })
    }

    /// The device frames are drawn with: make [`ViewTarget`] textures (and configure a
    /// window's surface) with it.
    pub fn device(&self) -> &wgpu::Device {
        &self.gpu.device
    }

    /// The queue frames are submitted to.
    pub fn queue(&self) -> &wgpu::Queue {
        &self.gpu.queue
    }

    /// The adapter the device was opened on.
    pub fn adapter(&self) -> &wgpu::Adapter {
        &self.gpu.adapter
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
        self.gpu.check_size(camera.width, camera.height)?;
        let frame = prepare_scene(scene, style, camera)?;
        self.draw_image(&frame)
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
        self.gpu.check_size(width, height)?;
        let frame = prepare_diagram(diagram, style, width, height)?;
        self.draw_image(&frame)
    }

    /// Draws `scene` as seen by `camera` into `target`, whose size replaces the camera's,
    /// and submits the work without waiting for it: present a surface texture afterwards.
    /// The pixels are those [`Renderer::render`] returns, in the target's channel order.
    ///
    /// # Errors
    /// As [`Renderer::render`] (no readback), and [`RenderError::InvalidTarget`] for a
    /// format the frame cannot be drawn into.
    pub fn render_to(
        &mut self,
        scene: &Scene,
        style: &Style,
        camera: &Camera,
        target: &ViewTarget,
    ) -> Result<(), RenderError> {
        let camera = Camera {
            width: target.width,
            height: target.height,
            ..camera.clone()
        };
        self.gpu.check_size(camera.width, camera.height)?;
        let frame = prepare_scene(scene, style, &camera)?;
        self.draw_view(&frame, target)
    }

    /// Draws the crease-pattern `diagram` into `target`, as [`Renderer::render_diagram`]
    /// draws it into an image of the target's size.
    ///
    /// # Errors
    /// As [`Renderer::render_to`].
    pub fn render_diagram_to(
        &mut self,
        diagram: &Diagram,
        style: &DiagramStyle,
        target: &ViewTarget,
    ) -> Result<(), RenderError> {
        self.gpu.check_size(target.width, target.height)?;
        let frame = prepare_diagram(diagram, style, target.width, target.height)?;
        self.draw_view(&frame, target)
    }

    /// The adapter in words, e.g. "llvmpipe (LLVM 19.1.7, 256 bits) via Vulkan (driver
    /// Mesa 25.0.7)".
    pub fn adapter_info(&self) -> String {
        let i = self.gpu.adapter.get_info();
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

    /// The index of the pipelines drawing into `format`, made on first use.
    fn pipelines_for(&mut self, format: wgpu::TextureFormat) -> Result<usize, RenderError> {
        if let Some(k) = self.pipelines.iter().position(|p| p.format == format) {
            return Ok(k);
        }
        self.gpu.check_format(format)?;
        let samples = self.gpu.samples(format);
        let made = scoped(&self.gpu, || {
            Pipelines::new(&self.gpu.device, format, samples)
        })?;
        self.pipelines.push(made);
        Ok(self.pipelines.len() - 1)
    }

    /// Draws `frame` into `target` and submits it.
    fn draw_view(&mut self, frame: &Prepared, target: &ViewTarget) -> Result<(), RenderError> {
        check_buffers(&self.gpu, frame)?;
        let k = self.pipelines_for(target.format)?;
        let size = (frame.width, frame.height);
        let drawn = scoped(&self.gpu, || {
            let pipelines = &self.pipelines[k];
            let attachments =
                attachments_for(&mut self.attachments, &self.gpu.device, size, pipelines);
            if let Some(side) = frame.shadow_map {
                self.shadow.fit(&self.gpu.device, side);
            }
            let mut encoder = self.gpu.device.create_command_encoder(&Default::default());
            encode(
                &self.gpu.device,
                &mut encoder,
                (pipelines, &self.shadow),
                attachments,
                frame,
                target.view,
            );
            self.gpu.queue.submit([encoder.finish()]);
        });
        if drawn.is_err() {
            self.attachments = None;
        }
        drawn
    }

    /// Draws `frame` and returns its pixels.
    fn draw_image(&mut self, frame: &Prepared) -> Result<image::RgbaImage, RenderError> {
        let r = self.read_frame(frame);
        if r.is_err() {
            // A failed frame may leave the readback buffer mapped or pending: start afresh.
            self.readback = None;
            self.attachments = None;
        }
        r
    }

    fn read_frame(&mut self, frame: &Prepared) -> Result<image::RgbaImage, RenderError> {
        check_buffers(&self.gpu, frame)?;
        let (width, height) = (frame.width, frame.height);
        if !matches!(&self.readback, Some(r) if r.width == width && r.height == height) {
            self.readback = None;
        }
        let (polled, mapped) = scoped(&self.gpu, || {
            let device = &self.gpu.device;
            let pipelines = &self.pipelines[0];
            let readback = self
                .readback
                .get_or_insert_with(|| Readback::new(device, width, height));
            let attachments =
                attachments_for(&mut self.attachments, device, (width, height), pipelines);
            if let Some(side) = frame.shadow_map {
                self.shadow.fit(device, side);
            }
            let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("frame"),
            });
            encode(
                device,
                &mut encoder,
                (pipelines, &self.shadow),
                attachments,
                frame,
                &readback.view,
            );
            readback.copy(&mut encoder);
            let index = self.gpu.queue.submit([encoder.finish()]);
            request_map(device, readback, index)
        })?;
        let readback = self
            .readback
            .as_ref()
            .ok_or_else(|| RenderError::Readback("the readback buffer is gone".into()))?;
        finish_map(readback, polled, &mapped)
    }

    /// A texture of the image format, `width`×`height`, to draw into (a frame with
    /// [`Renderer::render_to`] and its [`Capture::target`], then anything else on the
    /// renderer's device, a window's panel say) and read back as an image: a screenshot of
    /// what a window shows, on drivers whose surface textures cannot be read.
    pub fn capture(&self, width: u32, height: u32) -> Capture {
        Capture {
            readback: Readback::new(&self.gpu.device, width, height),
        }
    }

    /// The image drawn into `capture` so far (after the work drawing it was submitted).
    ///
    /// # Errors
    /// [`RenderError::Device`] and [`RenderError::Readback`] when the device fails.
    pub fn read_capture(&self, capture: &Capture) -> Result<image::RgbaImage, RenderError> {
        let device = &self.gpu.device;
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("capture"),
        });
        capture.readback.copy(&mut encoder);
        let index = self.gpu.queue.submit([encoder.finish()]);
        let (polled, mapped) = request_map(device, &capture.readback, index);
        finish_map(&capture.readback, polled, &mapped)
    }
}

/// A texture drawn into and read back as an image ([`Renderer::capture`]).
pub struct Capture {
    readback: Readback,
}

impl Capture {
    /// The format of a capture's texture (and of images): what a UI drawn into it must use.
    pub const FORMAT: wgpu::TextureFormat = IMAGE_FORMAT;

    /// Where to draw: the capture's texture, of the image format.
    pub fn target(&self) -> ViewTarget<'_> {
        ViewTarget {
            view: &self.readback.view,
            format: IMAGE_FORMAT,
            width: self.readback.width,
            height: self.readback.height,
        }
    }
}

type Mapped = std::sync::mpsc::Receiver<Result<(), wgpu::BufferAsyncError>>;

/// Asks for `readback`'s buffer once submission `index` is done, and waits for it.
fn request_map(
    device: &wgpu::Device,
    readback: &Readback,
    index: wgpu::SubmissionIndex,
) -> (Result<wgpu::PollStatus, wgpu::PollError>, Mapped) {
    let (tx, rx) = std::sync::mpsc::channel();
    readback
        .buffer
        .slice(..)
        .map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
    let polled = device.poll(wgpu::PollType::Wait {
        submission_index: Some(index),
        timeout: None,
    });
    (polled, rx)
}

/// The image in `readback`'s mapped buffer; unmaps it.
fn finish_map(
    readback: &Readback,
    polled: Result<wgpu::PollStatus, wgpu::PollError>,
    mapped: &Mapped,
) -> Result<image::RgbaImage, RenderError> {
    polled.map_err(|e| RenderError::Device(e.to_string()))?;
    match mapped.try_recv() {
        Ok(Ok(())) => {}
        Ok(Err(e)) => return Err(RenderError::Readback(e.to_string())),
        Err(_) => return Err(RenderError::Readback("the buffer was never mapped".into())),
    }
    let (width, height) = (readback.width, readback.height);
    let pixels = readback
        .buffer
        .slice(..)
        .get_mapped_range()
        .map(|view| strip_padding(&view, width, height, readback.padded_row))
        .map_err(|e| RenderError::Readback(e.to_string()));
    readback.buffer.unmap();
    image::RgbaImage::from_raw(width, height, pixels?)
        .ok_or_else(|| RenderError::Readback("frame has the wrong size".into()))
}

/// The attachments in `slot` when they fit a `size` frame drawn with `pipelines`, else new
/// ones put there.
fn attachments_for<'a>(
    slot: &'a mut Option<Attachments>,
    device: &wgpu::Device,
    size: (u32, u32),
    pipelines: &Pipelines,
) -> &'a Attachments {
    if !matches!(slot, Some(a) if a.fits(size, pipelines.format, pipelines.samples)) {
        *slot = None;
    }
    slot.get_or_insert_with(|| Attachments::new(device, size, pipelines.format, pipelines.samples))
}

//! The window: winit for the window and its events, wgpu for the surface (the renderer
//! draws the sheet into it, egui the panel over it), and the frame loop that feeds input
//! (a person's or a replay's) to the [`View`] and the worker's snapshots to the screen.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use winit::application::ApplicationHandler;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop, EventLoopProxy};
use winit::keyboard::{Key, NamedKey};
use winit::window::{Window, WindowId};

use crate::render::{wgpu, Capture, Renderer, Style, ViewTarget};
use crate::{CliError, EXIT_FAILED, EXIT_NO_IMAGES};

use super::input::{egui_events, inputs_of, AppKey, Input};
use super::replay::{Button, Replay, ReplayEvent, DEFAULT_SIZE};
use super::snapshot::Snapshot;
use super::source::Source;
use super::stats::FrameStats;
use super::ui::{Action, View};
use super::worker::{Command, Published};

/// Everything the window needs besides the sheet.
pub struct Options {
    /// The window's title.
    pub title: String,
    /// The look of the sheet.
    pub style: Style,
    /// Where the trackball starts.
    pub view: View,
    /// Input to replay instead of a person's.
    pub replay: Option<Replay>,
    /// Where Save writes the script (and where it goes on exit).
    pub save: Option<PathBuf>,
    /// Where the final state goes as FOLD on exit.
    pub export: Option<PathBuf>,
    /// Where the script also goes on exit (for the recording `--record` makes of it).
    pub script_copy: Option<PathBuf>,
    /// Write frame times and fold latency here (JSON) on exit, and print them.
    pub stats: Option<PathBuf>,
}

/// Where Save writes without `--save`.
pub const DEFAULT_SAVE: &str = "shellfold-view.toml";

/// The wake-up the worker sends after publishing.
#[derive(Debug, Clone, Copy)]
pub struct Wake;

struct Gfx {
    window: Arc<Window>,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    renderer: Renderer,
    egui: egui::Context,
    egui_state: egui_winit::State,
    egui_renderer: egui_wgpu::Renderer,
    /// The panel drawn into screenshots (their format may differ from the window's).
    capture_renderer: egui_wgpu::Renderer,
}

struct ReplayState {
    events: std::vec::IntoIter<ReplayEvent>,
    current: Option<ReplayEvent>,
    idle_since: Option<Instant>,
}

struct App {
    opts: Options,
    source: Option<Source>,
    proxy: EventLoopProxy<Wake>,
    gfx: Option<Gfx>,
    replay: Option<ReplayState>,
    /// Commands sent to the worker (the replay waits until all are handled).
    sent: u64,
    outcome: Result<u8, CliError>,
    stats: FrameStats,
    /// Frames drawn so far (a replay starts once the panel has been laid out once).
    frames: u64,
}

/// Opens the window on `source` and runs until it is closed. Returns the exit status.
///
/// # Errors
/// [`EXIT_NO_IMAGES`] without a display or a graphics adapter; [`EXIT_FAILED`] when saving
/// fails or the device fails.
pub fn run(source: Source, opts: Options) -> Result<u8, CliError> {
    let event_loop = EventLoop::<Wake>::with_user_event().build().map_err(|e| {
        no_window(format!(
            "no display to open a window on ({e}): set DISPLAY, or run under Xvfb"
        ))
    })?;
    let replay = opts.replay.clone().map(|r| ReplayState {
        events: r.events.into_iter(),
        current: None,
        idle_since: None,
    });
    let mut app = App {
        proxy: event_loop.create_proxy(),
        opts,
        source: Some(source),
        gfx: None,
        replay,
        sent: 0,
        outcome: Ok(0),
        stats: FrameStats::default(),
        frames: 0,
    };
    event_loop
        .run_app(&mut app)
        .map_err(|e| no_window(format!("the window's event loop failed: {e}")))?;
    if let Some(path) = &app.opts.stats {
        eprintln!("{}", app.stats.report());
        let text = format!("{:#}\n", app.stats.json());
        std::fs::write(path, text).map_err(|e| failed(format!("{}: {e}", path.display())))?;
    }
    app.outcome
}

fn no_window(message: String) -> CliError {
    CliError {
        message,
        status: EXIT_NO_IMAGES,
    }
}

fn failed(message: String) -> CliError {
    CliError {
        message,
        status: EXIT_FAILED,
    }
}

impl App {
    fn size(&self) -> [u32; 2] {
        self.opts
            .replay
            .as_ref()
            .and_then(|r| r.size)
            .unwrap_or(DEFAULT_SIZE)
    }

    fn open(&mut self, el: &ActiveEventLoop) -> Result<Gfx, CliError> {
        let [w, h] = self.size();
        let attrs = Window::default_attributes()
            .with_title(self.opts.title.clone())
            .with_inner_size(winit::dpi::PhysicalSize::new(w, h));
        let window = Arc::new(
            el.create_window(attrs)
                .map_err(|e| no_window(format!("cannot open a window: {e}")))?,
        );
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
        desc.backends =
            wgpu::Backends::from_env().unwrap_or(wgpu::Backends::VULKAN | wgpu::Backends::GL);
        desc.flags = wgpu::InstanceFlags::from_build_config().with_env();
        let instance = wgpu::Instance::new(desc);
        let surface = instance
            .create_surface(Arc::clone(&window))
            .map_err(|e| no_window(format!("cannot draw into the window: {e}")))?;
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: Some(&surface),
            apply_limit_buckets: false,
        }))
        .map_err(|e| {
            no_window(format!(
                "no graphics adapter for the window ({e}): install mesa-vulkan-drivers for software rendering"
            ))
        })?;
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("shellfold view"),
            required_limits: adapter.limits(),
            ..wgpu::DeviceDescriptor::default()
        }))
        .map_err(|e| no_window(format!("cannot open the graphics device: {e}")))?;
        let caps = surface.get_capabilities(&adapter);
        let format = caps
            .formats
            .iter()
            .copied()
            .find(|f| {
                matches!(
                    f,
                    wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Rgba8Unorm
                )
            })
            .ok_or_else(|| {
                no_window(format!(
                    "the window offers no plain 8-bit format ({:?})",
                    caps.formats
                ))
            })?;
        let size = window.inner_size();
        let mut config = surface
            .get_default_config(&adapter, size.width.max(1), size.height.max(1))
            .ok_or_else(|| no_window("the window's surface does not fit the adapter".into()))?;
        config.format = format;
        config.view_formats = vec![];
        config.present_mode = wgpu::PresentMode::AutoVsync;
        surface.configure(&device, &config);
        let renderer = Renderer::from_device(adapter, device, queue)
            .map_err(|e| no_window(format!("the renderer cannot start: {e}")))?;
        let egui = egui::Context::default();
        let egui_state = egui_winit::State::new(
            egui.clone(),
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            None,
            Some(renderer.device().limits().max_texture_dimension_2d as usize),
        );
        let options = egui_wgpu::RendererOptions {
            dithering: false,
            ..egui_wgpu::RendererOptions::default()
        };
        let egui_renderer = egui_wgpu::Renderer::new(renderer.device(), format, options);
        let capture_renderer =
            egui_wgpu::Renderer::new(renderer.device(), Capture::FORMAT, options);
        Ok(Gfx {
            window,
            surface,
            config,
            renderer,
            egui,
            egui_state,
            egui_renderer,
            capture_renderer,
        })
    }

    fn published(&self) -> Published {
        self.source
            .as_ref()
            .map(Source::published)
            .unwrap_or_default()
    }

    fn send(&mut self, c: Command) {
        if let Some(s) = &mut self.source {
            if s.send(c) {
                self.sent += 1;
            }
        }
    }

    /// The inputs of the next replay event, or what it asks (wait, screenshot, quit).
    fn replay_step(&mut self, el: &ActiveEventLoop) -> (Vec<Input>, Option<PathBuf>) {
        let p = self.published();
        let sent = self.sent;
        let Some(r) = self.replay.as_mut().filter(|_| self.frames > 0) else {
            return (Vec::new(), None);
        };
        if r.current.is_none() {
            r.current = r.events.next();
            r.idle_since = None;
        }
        let Some(ev) = r.current.clone() else {
            // The replay ran out: close as a person would.
            self.close(el);
            return (Vec::new(), None);
        };
        match &ev {
            ReplayEvent::Wait { seconds } => {
                let idle = p.handled >= sent && !p.running;
                if !idle {
                    r.idle_since = None;
                    return (Vec::new(), None);
                }
                let since = *r.idle_since.get_or_insert_with(Instant::now);
                if since.elapsed() < Duration::from_secs_f64(*seconds) {
                    return (Vec::new(), None);
                }
                r.current = None;
                (Vec::new(), None)
            }
            ReplayEvent::Screenshot { path } => {
                r.current = None;
                (Vec::new(), Some(path.clone()))
            }
            ReplayEvent::Resize { size } => {
                r.current = None;
                if let Some(g) = &self.gfx {
                    let _ = g
                        .window
                        .request_inner_size(winit::dpi::PhysicalSize::new(size[0], size[1]));
                }
                (Vec::new(), None)
            }
            ReplayEvent::Quit => {
                r.current = None;
                self.close(el);
                (Vec::new(), None)
            }
            e => {
                let inputs = inputs_of(e);
                r.current = None;
                (inputs, None)
            }
        }
    }

    fn frame(&mut self, el: &ActiveEventLoop) {
        let started = Instant::now();
        let (inputs, screenshot) = self.replay_step(el);
        if self.gfx.is_none() || self.source.is_none() {
            return;
        }
        let published = self.published();
        let snap = Arc::clone(&published.snapshot);
        let mut actions = Vec::new();
        let mut extra = Vec::new();
        {
            let g = self.gfx.as_ref().expect("window open");
            let keyboard_free = !g.egui.egui_wants_keyboard_input();
            let ppp = g.egui.pixels_per_point();
            for i in &inputs {
                extra.extend(egui_events(i, 1.0 / ppp));
                actions.extend(self.opts.view.input(i, &snap, keyboard_free));
            }
        }
        let g = self.gfx.as_mut().expect("window open");
        let mut raw = g.egui_state.take_egui_input(&g.window);
        raw.events.extend(extra);
        self.opts.view.pixels_per_point = g.egui.pixels_per_point();
        let save_name = self
            .opts
            .save
            .as_ref()
            .and_then(|p| p.file_name())
            .map_or(DEFAULT_SAVE.to_string(), |n| {
                n.to_string_lossy().into_owned()
            });
        let view = &mut self.opts.view;
        let mut out = g.egui.run_pass(raw, |ctx| {
            actions.extend(view.ui(ctx, &published, &save_name))
        });
        g.egui_state
            .handle_platform_output(&g.window, std::mem::take(&mut out.platform_output));
        let drawn = draw(
            g,
            &self.opts.style,
            &self.opts.view,
            &snap,
            &out,
            screenshot.as_deref(),
        );
        for r in [&mut g.egui_renderer, &mut g.capture_renderer] {
            for id in &out.textures_delta.free {
                r.free_texture(id);
            }
        }
        out.textures_delta.clear();
        if let Err(e) = drawn {
            self.outcome = Err(failed(format!("drawing the window failed: {e}")));
            self.close(el);
            return;
        }
        self.stats
            .frame(started.elapsed(), &snap, published.running);
        self.frames += 1;
        self.act(el, actions, &snap);
    }

    /// Carries out what input or the panel asked, on the state `snap` showed.
    fn act(&mut self, el: &ActiveEventLoop, actions: Vec<Action>, snap: &Snapshot) {
        for a in actions {
            match a {
                Action::Worker(c) => {
                    if matches!(c, Command::Push(shell_core::script::Step::Fold(_))) {
                        self.stats.fold_sent(snap);
                    }
                    self.send(c);
                }
                Action::Save => {
                    let path = self
                        .opts
                        .save
                        .clone()
                        .unwrap_or_else(|| PathBuf::from(DEFAULT_SAVE));
                    self.opts.view.status = match self.source.as_ref().map(|s| s.save(&path)) {
                        Some(Ok(())) => format!("saved {}", path.display()),
                        Some(Err(e)) => e,
                        None => String::new(),
                    };
                }
                Action::Quit => self.close(el),
            }
        }
    }

    /// Saves what `--save` and `--export` ask, stops the worker and ends the loop.
    fn close(&mut self, el: &ActiveEventLoop) {
        if let Some(mut source) = self.source.take() {
            if let Some(path) = &self.opts.save {
                if let Err(e) = source.save(path) {
                    self.outcome = Err(failed(e));
                }
            }
            if let Some(path) = &self.opts.export {
                if let Err(e) = source.export(path) {
                    self.outcome = Err(failed(e));
                }
            }
            if let Some(path) = &self.opts.script_copy {
                if let Err(e) = source.save(path) {
                    self.outcome = Err(failed(e));
                }
            }
            source.stop();
        }
        el.exit();
    }
}

/// Draws the sheet and the panel into the window (and, for a screenshot, into a texture
/// that is saved as PNG).
fn draw(
    g: &mut Gfx,
    style: &Style,
    view: &View,
    snap: &Snapshot,
    out: &egui::FullOutput,
    screenshot: Option<&std::path::Path>,
) -> Result<(), String> {
    let jobs = g.egui.tessellate(out.shapes.clone(), out.pixels_per_point);
    let device = g.renderer.device().clone();
    let queue = g.renderer.queue().clone();
    for r in [&mut g.egui_renderer, &mut g.capture_renderer] {
        for (id, deltas) in &out.textures_delta.set {
            for delta in deltas {
                r.update_texture(&device, &queue, *id, delta);
            }
        }
    }
    let (w, h) = (g.config.width, g.config.height);
    let screen = egui_wgpu::ScreenDescriptor {
        size_in_pixels: [w, h],
        pixels_per_point: out.pixels_per_point,
    };
    let parts = FrameParts {
        scene: snap.frame.scene(),
        style,
        camera: &view.trackball.camera,
        jobs: &jobs,
        screen: &screen,
    };
    if let Some(path) = screenshot {
        let cap = g.renderer.capture(w, h);
        paint(
            &mut g.renderer,
            &mut g.capture_renderer,
            &cap.target(),
            &parts,
        )?;
        let img = g.renderer.read_capture(&cap).map_err(|e| e.to_string())?;
        crate::render::save_png(&img, path).map_err(|e| e.to_string())?;
    }
    let frame = match g.surface.get_current_texture() {
        wgpu::CurrentSurfaceTexture::Success(t) | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
        wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
            g.surface.configure(g.renderer.device(), &g.config);
            return Ok(());
        }
        _ => return Ok(()),
    };
    let tex_view = frame
        .texture
        .create_view(&wgpu::TextureViewDescriptor::default());
    let target = ViewTarget {
        view: &tex_view,
        format: g.config.format,
        width: w,
        height: h,
    };
    paint(&mut g.renderer, &mut g.egui_renderer, &target, &parts)?;
    g.window.pre_present_notify();
    queue.present(frame);
    Ok(())
}

/// What one frame draws: the sheet and the panel.
struct FrameParts<'a> {
    scene: crate::render::Scene<'a>,
    style: &'a Style,
    camera: &'a crate::render::Camera,
    jobs: &'a [egui::ClippedPrimitive],
    screen: &'a egui_wgpu::ScreenDescriptor,
}

/// Draws the sheet into `target`, then the panel over it.
fn paint(
    renderer: &mut Renderer,
    egui_renderer: &mut egui_wgpu::Renderer,
    target: &ViewTarget,
    parts: &FrameParts,
) -> Result<(), String> {
    renderer
        .render_to(&parts.scene, parts.style, parts.camera, target)
        .map_err(|e| e.to_string())?;
    let device = renderer.device().clone();
    let queue = renderer.queue().clone();
    paint_egui(
        egui_renderer,
        &device,
        &queue,
        target.view,
        parts.jobs,
        parts.screen,
    );
    Ok(())
}

fn paint_egui(
    r: &mut egui_wgpu::Renderer,
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    target: &wgpu::TextureView,
    jobs: &[egui::ClippedPrimitive],
    screen: &egui_wgpu::ScreenDescriptor,
) {
    let mut enc = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
        label: Some("egui"),
    });
    let extra = r.update_buffers(device, queue, &mut enc, jobs, screen);
    {
        let pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("egui"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: target,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Load,
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        r.render(&mut pass.forget_lifetime(), jobs, screen);
    }
    queue.submit(extra.into_iter().chain([enc.finish()]));
}

fn button_of(b: MouseButton) -> Option<Button> {
    match b {
        MouseButton::Left => Some(Button::Left),
        MouseButton::Middle => Some(Button::Middle),
        MouseButton::Right => Some(Button::Right),
        _ => None,
    }
}

fn key_of(k: &Key) -> Option<AppKey> {
    match k {
        Key::Named(NamedKey::Space) => Some(AppKey::Space),
        Key::Named(NamedKey::Enter) => Some(AppKey::Enter),
        Key::Named(NamedKey::Escape) => Some(AppKey::Escape),
        Key::Named(NamedKey::Tab) => Some(AppKey::Tab),
        Key::Named(NamedKey::Backspace) => Some(AppKey::Backspace),
        Key::Character(s) => {
            let mut c = s.chars();
            match (c.next(), c.next()) {
                (Some(l), None) if l.is_ascii_alphabetic() => {
                    Some(AppKey::Letter(l.to_ascii_lowercase()))
                }
                _ => None,
            }
        }
        _ => None,
    }
}

impl ApplicationHandler<Wake> for App {
    fn resumed(&mut self, el: &ActiveEventLoop) {
        if self.gfx.is_some() {
            return;
        }
        match self.open(el) {
            Ok(g) => {
                let [w, h] = [g.config.width, g.config.height];
                self.opts.view.trackball.resize(w, h);
                g.window.request_redraw();
                self.gfx = Some(g);
                if let Some(s) = &mut self.source {
                    let proxy = self.proxy.clone();
                    s.start(move || {
                        let _ = proxy.send_event(Wake);
                    });
                }
            }
            Err(e) => {
                self.outcome = Err(e);
                self.source = None;
                el.exit();
            }
        }
    }

    fn user_event(&mut self, _el: &ActiveEventLoop, _wake: Wake) {
        if let Some(g) = &self.gfx {
            g.window.request_redraw();
        }
    }

    fn window_event(&mut self, el: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        match &event {
            WindowEvent::CloseRequested => {
                self.close(el);
                return;
            }
            WindowEvent::Resized(size) => {
                if let Some(g) = &mut self.gfx {
                    g.config.width = size.width.max(1);
                    g.config.height = size.height.max(1);
                    g.surface.configure(g.renderer.device(), &g.config);
                    self.opts
                        .view
                        .trackball
                        .resize(g.config.width, g.config.height);
                    g.window.request_redraw();
                }
            }
            WindowEvent::RedrawRequested => {
                self.frame(el);
                let p = self.published();
                let playing = p.timeline.is_some() && p.running;
                if self.replay.is_some() || playing {
                    if let Some(g) = &self.gfx {
                        g.window.request_redraw();
                    }
                }
                return;
            }
            _ => {}
        }
        if self.replay.is_some() {
            // A replay owns the input: a person's events would make it differ run to run.
            return;
        }
        let Some(g) = self.gfx.as_mut() else {
            return;
        };
        let consumed = g.egui_state.on_window_event(&g.window, &event).consumed;
        g.window.request_redraw();
        let input = match &event {
            WindowEvent::CursorMoved { position, .. } => {
                Some(Input::Moved([position.x, position.y]))
            }
            WindowEvent::MouseInput { state, button, .. } => button_of(*button).map(|button| {
                let at = self.opts.view.cursor().unwrap_or([0.0, 0.0]);
                Input::Button {
                    button,
                    pressed: *state == ElementState::Pressed,
                    at,
                    shift: g.egui.input(|i| i.modifiers.shift),
                }
            }),
            WindowEvent::MouseWheel { delta, .. } => {
                let lines = match delta {
                    MouseScrollDelta::LineDelta(_, y) => f64::from(*y),
                    MouseScrollDelta::PixelDelta(p) => p.y / 40.0,
                };
                let at = self.opts.view.cursor().unwrap_or([0.0, 0.0]);
                Some(Input::Wheel { at, lines })
            }
            WindowEvent::KeyboardInput { event, .. }
                if event.state == ElementState::Pressed && !consumed =>
            {
                key_of(&event.logical_key).map(Input::Key)
            }
            _ => None,
        };
        if let Some(i) = input {
            let snap = Arc::clone(&self.published().snapshot);
            let keyboard_free = !self
                .gfx
                .as_ref()
                .is_some_and(|g| g.egui.egui_wants_keyboard_input());
            let actions = self.opts.view.input(&i, &snap, keyboard_free);
            self.act(el, actions, &snap);
        }
    }

    fn about_to_wait(&mut self, el: &ActiveEventLoop) {
        el.set_control_flow(if self.replay.is_some() {
            ControlFlow::Poll
        } else {
            ControlFlow::Wait
        });
    }
}

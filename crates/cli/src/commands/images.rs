//! The images of a run: the final state as PNG, `--frames N` stills spread over the run and
//! `--animation` (an animated GIF of the whole fold). A renderer that cannot start (no
//! adapter) or fails costs the images only: the run and its other outputs go on.

use std::path::{Path, PathBuf};

use image::RgbaImage;
use shell_core::Simulation;

use crate::picture::Frame;
use crate::render::{save_png, write_animation, Camera, Renderer, Style};
use crate::view::ViewSpec;

/// Which images a run writes.
#[derive(Copy, Clone, Debug)]
pub(crate) struct ImageOptions {
    /// `DIR/<name>.png` of the final state.
    pub png: bool,
    /// `DIR/<name>-frame-NNN.png`, this many, evenly spaced in simulated time.
    pub frames: usize,
    /// `DIR/<name>.gif`, the whole fold.
    pub animation: bool,
}

impl ImageOptions {
    fn any(&self) -> bool {
        self.png || self.frames > 0 || self.animation
    }
}

/// Animation frames per simulated second, and their size (smaller than stills: a GIF of
/// 1024² frames is large and slow to encode).
const ANIMATION_FPS: f64 = 10.0;
const ANIMATION_SIZE: u32 = 384;

/// Renders as a run goes.
pub(crate) struct Imager {
    opts: ImageOptions,
    renderer: Option<Renderer>,
    error: Option<String>,
    style: Style,
    camera: Camera,
    out: PathBuf,
    stem: String,
    /// Simulated times of the `--frames` stills, and how many are done.
    still_times: Vec<f64>,
    stills_done: usize,
    animation: Vec<RgbaImage>,
    next_animation: f64,
    written: Vec<PathBuf>,
}

impl Imager {
    /// Starts the renderer if any image is wanted; `planned` is the run's longest simulated
    /// time (the stills are spread over it).
    pub fn new(
        opts: ImageOptions,
        view: &ViewSpec,
        out: &Path,
        stem: &str,
        planned: f64,
    ) -> Imager {
        let (renderer, error) = if opts.any() {
            match Renderer::new() {
                Ok(r) => (Some(r), None),
                Err(e) => (None, Some(e.to_string())),
            }
        } else {
            (None, None)
        };
        let n = opts.frames;
        let still_times = (0..n)
            .map(|k| {
                if n > 1 {
                    planned * k as f64 / (n - 1) as f64
                } else {
                    planned
                }
            })
            .collect();
        Imager {
            opts,
            renderer,
            error,
            style: view.style(),
            camera: view.camera(),
            out: out.to_path_buf(),
            stem: stem.to_string(),
            still_times,
            stills_done: 0,
            animation: Vec::new(),
            next_animation: 0.0,
            written: Vec::new(),
        }
    }

    fn render(&mut self, sim: &Simulation, camera: &Camera) -> Option<RgbaImage> {
        let r = self.renderer.as_mut()?;
        match r.render(&Frame::of_simulation(sim).scene(), &self.style, camera) {
            Ok(img) => Some(img),
            Err(e) => {
                self.error.get_or_insert(e.to_string());
                // One failure is enough: do not retry every frame.
                self.renderer = None;
                None
            }
        }
    }

    fn still(&mut self, sim: &Simulation, k: usize) {
        let camera = self.camera.clone();
        if let Some(img) = self.render(sim, &camera) {
            let path = self.out.join(format!("{}-frame-{k:03}.png", self.stem));
            self.save(&img, path);
        }
    }

    fn save(&mut self, img: &RgbaImage, path: PathBuf) {
        match save_png(img, &path) {
            Ok(()) => self.written.push(path),
            Err(e) => {
                self.error.get_or_insert(e.to_string());
            }
        }
    }

    /// Called with the state at the start and after every step.
    pub fn observe(&mut self, sim: &Simulation) {
        if self.renderer.is_none() {
            return;
        }
        let t = sim.state().t;
        let eps = 1e-9 * (1.0 + t.abs());
        while self.stills_done < self.still_times.len()
            && self.still_times[self.stills_done] <= t + eps
        {
            self.still(sim, self.stills_done);
            self.stills_done += 1;
        }
        if self.opts.animation && t + eps >= self.next_animation {
            let camera = Camera {
                width: ANIMATION_SIZE,
                height: ANIMATION_SIZE,
                ..self.camera.clone()
            };
            if let Some(img) = self.render(sim, &camera) {
                self.animation.push(img);
            }
            while self.next_animation <= t + eps {
                self.next_animation += 1.0 / ANIMATION_FPS;
            }
        }
    }

    /// Renders what is left from the final state (the PNG, stills a settle that ended early
    /// did not reach) and writes the animation. Returns the files written and the first
    /// rendering error.
    pub fn finish(mut self, sim: &Simulation) -> (Vec<PathBuf>, Option<String>) {
        while self.renderer.is_some() && self.stills_done < self.still_times.len() {
            self.still(sim, self.stills_done);
            self.stills_done += 1;
        }
        if self.opts.png {
            let camera = self.camera.clone();
            if let Some(img) = self.render(sim, &camera) {
                let path = self.out.join(format!("{}.png", self.stem));
                self.save(&img, path);
            }
        }
        if self.opts.animation && !self.animation.is_empty() {
            let path = self.out.join(format!("{}.gif", self.stem));
            let delay = (1000.0 / ANIMATION_FPS).round() as u32;
            match write_animation(&self.animation, delay, &path) {
                Ok(()) => self.written.push(path),
                Err(e) => {
                    self.error.get_or_insert(e.to_string());
                }
            }
        }
        (self.written, self.error)
    }
}

//! Headless rendering of folded paper with wgpu: images of a sheet in 3D (two-sided paper,
//! smooth inside panels and sharp across creases, creases drawn as lines) and flat
//! crease-pattern diagrams, plus PNG and animation output.
//!
//! The renderer takes plain data ([`Scene`], [`Diagram`]), not simulation types. It draws
//! offscreen (no window) on whatever adapter wgpu finds: a GPU, or the lavapipe software
//! Vulkan driver (Debian's `mesa-vulkan-drivers`). Frames are deterministic: the same input
//! gives the same bytes on the same driver.

mod camera;
mod draw;
mod error;
mod geometry;
mod math;
mod normals;
mod output;
mod pipelines;
mod prepare;
mod renderer;
mod scene;
mod style;
mod target;

pub use camera::{Camera, Projection};
pub use error::RenderError;
pub use output::{encode_png, save_png, write_animation};
pub use renderer::Renderer;
pub use scene::{Diagram, DiagramLine, Line, LineKind, Scene};
pub use style::{DiagramStyle, Style};
/// Backend sets for [`Renderer::with_backends`].
pub use wgpu::Backends;

//! Headless rendering of folded paper with wgpu: images of a sheet in 3D (two-sided paper,
//! smooth inside panels and sharp across creases, creases drawn as lines, shadows of the
//! key light and darkening where layers lie close) and flat crease-pattern diagrams, plus
//! PNG and animation output.
//!
//! The renderer takes plain data ([`Scene`], [`Diagram`]), not simulation types. It draws
//! offscreen on whatever adapter wgpu finds (a GPU, or the lavapipe software Vulkan driver,
//! Debian's `mesa-vulkan-drivers`) and reads images back, or draws into a texture the
//! caller holds ([`ViewTarget`]: a window surface's, on a device the caller opened with
//! [`Renderer::from_device`]). Frames are deterministic: the same input gives the same bytes
//! on the same driver, into an image or a texture alike.
//!
//! Inside, each module uses only those listed before it: errors, plain data and maths
//! (`error`, `math`, `scene`, `style`, `camera`, `light`, `geometry`, `normals`,
//! `occlusion`), the frame built on the CPU (`prepare`), the device and what it draws with
//! (`pipelines`, `shadow`, `gpu`, `target`), recording a frame (`draw`), and the front,
//! [`Renderer`]. Files (`output`) need errors only.

mod camera;
mod draw;
mod error;
mod geometry;
mod gpu;
mod light;
mod math;
mod normals;
mod occlusion;
mod output;
mod pipelines;
mod prepare;
mod renderer;
mod scene;
mod shadow;
mod style;
mod target;

pub use camera::{Camera, Framing, Projection, Projector, Ray};
pub use error::RenderError;
pub use output::{encode_png, save_png, write_animation};
pub(crate) use prepare::bounds;
pub use renderer::{Capture, Renderer, ViewTarget};
pub use scene::{Diagram, DiagramLine, Line, LineKind, Scene};
pub use style::{DiagramStyle, Style};
/// The wgpu the renderer is built on, for the devices and textures of [`ViewTarget`].
pub use wgpu;
/// Backend sets for [`Renderer::with_backends`].
pub use wgpu::Backends;

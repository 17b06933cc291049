//! What can go wrong while rendering.

/// A rendering failure. Nothing in the renderer panics on bad input or a failing device:
/// every failure ends up here.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No graphics adapter (GPU or software rasteriser) could be opened.
    #[error(
        "no graphics adapter found (tried {tried}); for software rendering on Debian/Ubuntu \
         install the lavapipe Vulkan driver: apt-get install mesa-vulkan-drivers libvulkan1"
    )]
    NoAdapter {
        /// The backends that were tried, e.g. "Vulkan, then all backends".
        tried: String,
    },
    /// The adapter was found but a device could not be opened on it, or the device reported
    /// an error (out of memory, validation, device lost) while rendering.
    #[error("graphics device: {0}")]
    Device(String),
    /// The rendered frame could not be read back from the device.
    #[error("reading the frame back: {0}")]
    Readback(String),
    /// The scene has no triangles to draw.
    #[error("empty scene: no triangles to draw")]
    EmptyScene,
    /// The scene's data is unusable (an index out of range, a non-finite coordinate).
    #[error("invalid scene: {0}")]
    InvalidScene(String),
    /// The camera cannot be used (zero direction, non-finite values, bad field of view).
    #[error("invalid camera: {0}")]
    InvalidCamera(String),
    /// The image size is zero or larger than the device allows.
    #[error("invalid image size {width}x{height}: {reason}")]
    InvalidSize {
        /// Requested width in pixels.
        width: u32,
        /// Requested height in pixels.
        height: u32,
        /// Why it is refused.
        reason: String,
    },
    /// The texture to draw into has a format the frame cannot be drawn into.
    #[error("invalid target: {0}")]
    InvalidTarget(String),
    /// Encoding or writing an image or animation failed.
    #[error("writing {path}: {message}")]
    Output {
        /// The file (or `<memory>` when encoding in memory).
        path: String,
        /// What went wrong.
        message: String,
    },
}

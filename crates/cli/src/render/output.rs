//! Images and animations to bytes and files.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use image::codecs::gif::{GifEncoder, Repeat};
use image::{Delay, Frame, RgbaImage};

use super::error::RenderError;

fn output_error(path: &Path, e: impl std::fmt::Display) -> RenderError {
    RenderError::Output {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// `img` as PNG bytes.
///
/// # Errors
/// [`RenderError::Output`] when encoding fails.
pub fn encode_png(img: &RgbaImage) -> Result<Vec<u8>, RenderError> {
    let mut out = Vec::new();
    img.write_to(&mut std::io::Cursor::new(&mut out), image::ImageFormat::Png)
        .map_err(|e| output_error(Path::new("<memory>"), e))?;
    Ok(out)
}

/// Writes `img` to `path` as PNG.
///
/// # Errors
/// [`RenderError::Output`] when encoding or writing fails.
pub fn save_png(img: &RgbaImage, path: &Path) -> Result<(), RenderError> {
    let bytes = encode_png(img)?;
    std::fs::write(path, bytes).map_err(|e| output_error(path, e))
}

/// Writes `frames` as an endlessly looping animation with `delay_ms` between frames: GIF
/// when `path` ends in `.gif`, APNG when it ends in `.png` or `.apng`. All frames must have
/// the size of the first.
///
/// # Errors
/// [`RenderError::Output`] for no frames, frames of different sizes, another extension, or
/// when encoding or writing fails.
pub fn write_animation(
    frames: &[RgbaImage],
    delay_ms: u32,
    path: &Path,
) -> Result<(), RenderError> {
    let err = |m: &str| output_error(path, m);
    let first = frames.first().ok_or_else(|| err("no frames"))?;
    if frames.iter().any(|f| f.dimensions() != first.dimensions()) {
        return Err(err("frames differ in size"));
    }
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let file = File::create(path).map_err(|e| output_error(path, e))?;
    let mut w = BufWriter::new(file);
    match ext.as_deref() {
        Some("gif") => write_gif(frames, delay_ms, &mut w).map_err(|e| output_error(path, e))?,
        Some("png" | "apng") => {
            write_apng(frames, delay_ms, &mut w).map_err(|e| output_error(path, e))?;
        }
        _ => return Err(err("unknown animation format: use .gif, .png or .apng")),
    }
    w.flush().map_err(|e| output_error(path, e))
}

fn write_gif(frames: &[RgbaImage], delay_ms: u32, w: impl Write) -> image::ImageResult<()> {
    // Speed 10 of 1–30: paper renders have few colours, and 1 is very slow at 1024².
    let mut enc = GifEncoder::new_with_speed(w, 10);
    enc.set_repeat(Repeat::Infinite)?;
    let delay = Delay::from_numer_denom_ms(delay_ms, 1);
    for f in frames {
        enc.encode_frame(Frame::from_parts(f.clone(), 0, 0, delay))?;
    }
    Ok(())
}

fn write_apng(
    frames: &[RgbaImage],
    delay_ms: u32,
    w: impl Write,
) -> Result<(), png::EncodingError> {
    let (width, height) = frames[0].dimensions();
    let mut enc = png::Encoder::new(w, width, height);
    enc.set_color(png::ColorType::Rgba);
    enc.set_depth(png::BitDepth::Eight);
    let n = u32::try_from(frames.len()).unwrap_or(u32::MAX);
    enc.set_animated(n, 0)?;
    // The delay is a fraction of seconds with u16 parts: milliseconds up to 65.5 s.
    let delay = u16::try_from(delay_ms).unwrap_or(u16::MAX);
    enc.set_frame_delay(delay, 1000)?;
    let mut writer = enc.write_header()?;
    for f in frames {
        writer.write_image_data(f.as_raw())?;
    }
    writer.finish()
}

//! Images and animations to bytes and files. Files are written whole or not at all
//! ([`crate::files`]): a failure leaves no file, and its error names the path and the
//! system's reason.

use std::io::Write;
use std::path::Path;

use image::codecs::gif::{GifEncoder, Repeat};
use image::{Delay, Frame, RgbaImage};

use super::error::RenderError;
use crate::files::{write_whole, Output, WriteError};

fn output_error(path: &Path, e: impl std::fmt::Display) -> RenderError {
    RenderError::Output {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

fn write_error(e: WriteError) -> RenderError {
    output_error(&e.path, e.source)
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
    write_whole(path, |w| w.write_all(&bytes)).map_err(write_error)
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
    let format = animation_format(path)
        .ok_or_else(|| err("unknown animation format: use .gif, .png or .apng"))?;
    let out = Output::create(path).map_err(write_error)?;
    write_animation_into(frames, delay_ms, format, out)
}

/// The animation formats, by file extension.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
enum AnimationFormat {
    Gif,
    Apng,
}

fn animation_format(path: &Path) -> Option<AnimationFormat> {
    let ext = path.extension()?.to_str()?.to_ascii_lowercase();
    match ext.as_str() {
        "gif" => Some(AnimationFormat::Gif),
        "png" | "apng" => Some(AnimationFormat::Apng),
        _ => None,
    }
}

/// Encodes `frames` into `out` and commits it; on failure `out` is dropped, so its part is
/// removed.
fn write_animation_into(
    frames: &[RgbaImage],
    delay_ms: u32,
    format: AnimationFormat,
    mut out: Output,
) -> Result<(), RenderError> {
    let path = out.path().to_path_buf();
    let encoded = match format {
        AnimationFormat::Gif => write_gif(frames, delay_ms, &mut out).map_err(|e| e.to_string()),
        AnimationFormat::Apng => write_apng(frames, delay_ms, &mut out).map_err(|e| e.to_string()),
    };
    encoded.map_err(|m| output_error(&path, m))?;
    out.commit().map_err(write_error)
}

fn write_gif(frames: &[RgbaImage], delay_ms: u32, w: &mut impl Write) -> image::ImageResult<()> {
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
    w: &mut impl Write,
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::files::tests::{names, no_space, temp, FullAfter};

    #[test]
    fn an_animation_on_a_full_disk_names_the_file_and_the_reason_and_leaves_nothing() {
        let frames: Vec<RgbaImage> = (0..3u8)
            .map(|k| {
                RgbaImage::from_fn(64, 64, |x, y| image::Rgba([k * 80, x as u8, y as u8, 255]))
            })
            .collect();
        for (name, format) in [
            ("a.gif", AnimationFormat::Gif),
            ("a.png", AnimationFormat::Apng),
        ] {
            let dir = temp(&format!("anim-{name}"));
            let path = dir.join(name);
            let out = Output::create_with(&path, FullAfter::wrap(300)).unwrap();
            let e = write_animation_into(&frames, 100, format, out)
                .unwrap_err()
                .to_string();
            assert!(
                e.starts_with(&format!("writing {}: ", path.display())),
                "{e}"
            );
            assert!(e.ends_with(&no_space()), "{e}");
            assert!(names(&dir).is_empty(), "{name}: {:?}", names(&dir));
            // With room, the same frames make the file.
            write_animation(&frames, 100, &path).unwrap();
            assert_eq!(names(&dir), [name]);
        }
        // An unknown extension writes nothing.
        let dir = temp("anim-bmp");
        assert!(write_animation(&frames, 100, &dir.join("a.bmp")).is_err());
        assert!(names(&dir).is_empty());
    }
}

//! Offscreen render targets of one size and the buffer the frame is read back through.

use super::pipelines::{COLOR_FORMAT, DEPTH_FORMAT};

/// Bytes per pixel of [`COLOR_FORMAT`].
const BYTES_PER_PIXEL: u32 = 4;

/// Textures for `width`×`height` frames, kept between frames of the same size.
pub(crate) struct Target {
    pub width: u32,
    pub height: u32,
    /// Multisampled colour (the resolve target when `resolve` is set).
    pub color: wgpu::TextureView,
    /// The single-sample texture read back: the resolved `color`, or `color` itself.
    pub resolve: Option<wgpu::TextureView>,
    pub readable: wgpu::Texture,
    pub depth: wgpu::TextureView,
    pub readback: wgpu::Buffer,
    /// Row pitch in the readback buffer: a multiple of `COPY_BYTES_PER_ROW_ALIGNMENT`.
    pub padded_row: u32,
}

impl Target {
    pub(crate) fn new(device: &wgpu::Device, width: u32, height: u32, samples: u32) -> Target {
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let texture = |label, format, samples, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let attach = wgpu::TextureUsages::RENDER_ATTACHMENT;
        let readable = texture(
            "frame",
            COLOR_FORMAT,
            1,
            attach | wgpu::TextureUsages::COPY_SRC,
        );
        let view = |t: &wgpu::Texture| t.create_view(&wgpu::TextureViewDescriptor::default());
        let (color, resolve) = if samples > 1 {
            let ms = texture("frame msaa", COLOR_FORMAT, samples, attach);
            (view(&ms), Some(view(&readable)))
        } else {
            (view(&readable), None)
        };
        let depth = view(&texture("depth", DEPTH_FORMAT, samples, attach));
        let padded_row = padded_row(width);
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: u64::from(padded_row) * u64::from(height),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        Target {
            width,
            height,
            color,
            resolve,
            readable,
            depth,
            readback,
            padded_row,
        }
    }
}

/// Bytes per row of a `width`-pixel frame, rounded up to the copy alignment.
pub(crate) fn padded_row(width: u32) -> u32 {
    let row = width * BYTES_PER_PIXEL;
    let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    row.div_ceil(align) * align
}

/// The tightly packed rows of a padded readback.
pub(crate) fn strip_padding(data: &[u8], width: u32, height: u32, padded_row: u32) -> Vec<u8> {
    let row = (width * BYTES_PER_PIXEL) as usize;
    let mut out = Vec::with_capacity(row * height as usize);
    for r in data.chunks(padded_row as usize).take(height as usize) {
        out.extend_from_slice(&r[..row.min(r.len())]);
    }
    out
}

//! What a frame is drawn with besides the colour view it ends up in: the multisampled
//! colour and depth attachments of one size and format, and for images the texture and
//! buffer the frame is read back through.

use super::pipelines::DEPTH_FORMAT;

/// The colour format of images: plain unorm, so the bytes read back are the colours given.
pub(crate) const IMAGE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// Bytes per pixel of [`IMAGE_FORMAT`].
const BYTES_PER_PIXEL: u32 = 4;

/// The attachments of `width`×`height` frames drawn into `format`, kept between frames
/// that share all four.
pub(crate) struct Attachments {
    pub width: u32,
    pub height: u32,
    pub format: wgpu::TextureFormat,
    pub samples: u32,
    /// Multisampled colour, resolved into the frame's view; `None` at one sample, when the
    /// frame is drawn straight into its view.
    pub color: Option<wgpu::TextureView>,
    pub depth: wgpu::TextureView,
}

fn texture(
    device: &wgpu::Device,
    label: &str,
    (width, height): (u32, u32),
    format: wgpu::TextureFormat,
    samples: u32,
    usage: wgpu::TextureUsages,
) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: samples,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage,
        view_formats: &[],
    })
}

fn view(t: &wgpu::Texture) -> wgpu::TextureView {
    t.create_view(&wgpu::TextureViewDescriptor::default())
}

impl Attachments {
    pub(crate) fn new(
        device: &wgpu::Device,
        (width, height): (u32, u32),
        format: wgpu::TextureFormat,
        samples: u32,
    ) -> Attachments {
        let attach = wgpu::TextureUsages::RENDER_ATTACHMENT;
        let size = (width, height);
        let color = (samples > 1).then(|| {
            view(&texture(
                device,
                "frame msaa",
                size,
                format,
                samples,
                attach,
            ))
        });
        let depth = view(&texture(
            device,
            "depth",
            size,
            DEPTH_FORMAT,
            samples,
            attach,
        ));
        Attachments {
            width,
            height,
            format,
            samples,
            color,
            depth,
        }
    }

    /// Whether these attachments serve a frame of this size, format and sample count.
    pub(crate) fn fits(
        &self,
        (width, height): (u32, u32),
        format: wgpu::TextureFormat,
        samples: u32,
    ) -> bool {
        (self.width, self.height, self.format, self.samples) == (width, height, format, samples)
    }
}

/// The single-sample image texture a frame is drawn into and the buffer it is copied to.
pub(crate) struct Readback {
    pub width: u32,
    pub height: u32,
    pub texture: wgpu::Texture,
    pub view: wgpu::TextureView,
    pub buffer: wgpu::Buffer,
    /// Row pitch in the buffer: a multiple of `COPY_BYTES_PER_ROW_ALIGNMENT`.
    pub padded_row: u32,
}

impl Readback {
    pub(crate) fn new(device: &wgpu::Device, width: u32, height: u32) -> Readback {
        let usage = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC;
        let texture = texture(device, "frame", (width, height), IMAGE_FORMAT, 1, usage);
        let padded_row = padded_row(width);
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: u64::from(padded_row) * u64::from(height),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        Readback {
            width,
            height,
            view: view(&texture),
            texture,
            buffer,
            padded_row,
        }
    }

    /// Records the copy of the drawn texture into the buffer.
    pub(crate) fn copy(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &self.texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &self.buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(self.padded_row),
                    rows_per_image: Some(self.height),
                },
            },
            wgpu::Extent3d {
                width: self.width,
                height: self.height,
                depth_or_array_layers: 1,
            },
        );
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

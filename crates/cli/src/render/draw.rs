//! Drawing one prepared frame offscreen and reading it back.

use wgpu::util::DeviceExt;

use super::error::RenderError;
use super::geometry::{LineVertex, MeshVertex, Uniforms};
use super::renderer::{take_errors, Renderer};
use super::target::{strip_padding, Target};

/// Everything a frame needs, built on the CPU.
pub(crate) struct Prepared {
    pub width: u32,
    pub height: u32,
    pub background: [u8; 3],
    pub mesh: Vec<MeshVertex>,
    pub lines: Vec<LineVertex>,
    pub uniforms: Uniforms,
}

impl Renderer {
    /// Refuses sizes the device cannot draw.
    pub(crate) fn check_size(&self, width: u32, height: u32) -> Result<(), RenderError> {
        let max = self.device.limits().max_texture_dimension_2d;
        let reason = if width == 0 || height == 0 {
            Some("width and height must be at least 1".to_string())
        } else if width > max || height > max {
            Some(format!("this device draws at most {max} pixels a side"))
        } else {
            None
        };
        match reason {
            Some(reason) => Err(RenderError::InvalidSize {
                width,
                height,
                reason,
            }),
            None => Ok(()),
        }
    }

    /// Draws `frame` and returns its pixels.
    pub(crate) fn draw(&mut self, frame: &Prepared) -> Result<image::RgbaImage, RenderError> {
        let r = self.draw_frame(frame);
        if r.is_err() {
            // A failed frame may leave the readback buffer mapped or pending: start afresh.
            self.target = None;
        }
        r
    }

    fn draw_frame(&mut self, frame: &Prepared) -> Result<image::RgbaImage, RenderError> {
        take_errors(&self.errors)?;
        let (width, height) = (frame.width, frame.height);
        let bytes = |n: usize, size: usize| (n as u64).saturating_mul(size as u64);
        let max_buffer = self.device.limits().max_buffer_size;
        if bytes(frame.mesh.len(), size_of::<MeshVertex>()) > max_buffer
            || bytes(frame.lines.len(), size_of::<LineVertex>()) > max_buffer
        {
            return Err(RenderError::InvalidScene(
                "too large for one vertex buffer on this device".into(),
            ));
        }
        if !matches!(&self.target, Some(t) if t.width == width && t.height == height) {
            self.target = None;
        }

        // Everything the device reports from here on comes back as an error, not a panic.
        let validation = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let oom = self.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let internal = self.device.push_error_scope(wgpu::ErrorFilter::Internal);

        let target = self
            .target
            .get_or_insert_with(|| Target::new(&self.device, width, height, self.samples));
        let device = &self.device;
        let uniforms = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("uniforms"),
            contents: bytemuck::bytes_of(&frame.uniforms),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("uniforms"),
            layout: &self.pipelines.layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: uniforms.as_entire_binding(),
            }],
        });
        let vertices = |label, contents: &[u8]| {
            (!contents.is_empty()).then(|| {
                device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some(label),
                    contents,
                    usage: wgpu::BufferUsages::VERTEX,
                })
            })
        };
        let mesh = vertices("paper", bytemuck::cast_slice(&frame.mesh));
        let lines = vertices("lines", bytemuck::cast_slice(&frame.lines));

        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("frame"),
        });
        {
            let [r, g, b] = frame.background.map(|c| f64::from(c) / 255.0);
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("frame"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &target.color,
                    depth_slice: None,
                    resolve_target: target.resolve.as_ref(),
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color { r, g, b, a: 1.0 }),
                        // Only the resolved image is read.
                        store: if target.resolve.is_some() {
                            wgpu::StoreOp::Discard
                        } else {
                            wgpu::StoreOp::Store
                        },
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &target.depth,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_bind_group(0, &bind, &[]);
            if let Some(buf) = &mesh {
                pass.set_pipeline(&self.pipelines.mesh);
                pass.set_vertex_buffer(0, buf.slice(..));
                pass.draw(0..frame.mesh.len() as u32, 0..1);
            }
            if let Some(buf) = &lines {
                pass.set_pipeline(&self.pipelines.lines);
                pass.set_vertex_buffer(0, buf.slice(..));
                pass.draw(0..frame.lines.len() as u32, 0..1);
            }
        }
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &target.readable,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &target.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(target.padded_row),
                    rows_per_image: Some(height),
                },
            },
            wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
        );
        let index = self.queue.submit([encoder.finish()]);

        let (tx, rx) = std::sync::mpsc::channel();
        let slice = target.readback.slice(..);
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        let polled = device.poll(wgpu::PollType::Wait {
            submission_index: Some(index),
            timeout: None,
        });

        let mut scope_errors = Vec::new();
        for scope in [internal, oom, validation] {
            if let Some(e) = pollster::block_on(scope.pop()) {
                scope_errors.push(e.to_string());
            }
        }
        if !scope_errors.is_empty() {
            return Err(RenderError::Device(scope_errors.join("; ")));
        }
        polled.map_err(|e| RenderError::Device(e.to_string()))?;
        take_errors(&self.errors)?;
        match rx.try_recv() {
            Ok(Ok(())) => {}
            Ok(Err(e)) => return Err(RenderError::Readback(e.to_string())),
            Err(_) => return Err(RenderError::Readback("the buffer was never mapped".into())),
        }
        let pixels = slice
            .get_mapped_range()
            .map(|view| strip_padding(&view, width, height, target.padded_row))
            .map_err(|e| RenderError::Readback(e.to_string()));
        target.readback.unmap();
        image::RgbaImage::from_raw(width, height, pixels?)
            .ok_or_else(|| RenderError::Readback("frame has the wrong size".into()))
    }
}

//! Recording one prepared frame: its vertex and uniform buffers and the render pass that
//! draws it into a colour view; and the error scopes that turn what the device reports
//! while drawing into errors.

use wgpu::util::DeviceExt;

use super::error::RenderError;
use super::geometry::{LineVertex, MeshVertex};
use super::gpu::Gpu;
use super::pipelines::Pipelines;
use super::prepare::Prepared;
use super::shadow::ShadowMap;
use super::target::Attachments;

/// Refuses frames whose vertices do not fit one buffer of the device.
pub(crate) fn check_buffers(gpu: &Gpu, frame: &Prepared) -> Result<(), RenderError> {
    let bytes = |n: usize, size: usize| (n as u64).saturating_mul(size as u64);
    let max_buffer = gpu.device.limits().max_buffer_size;
    if bytes(frame.mesh.len(), size_of::<MeshVertex>()) > max_buffer
        || bytes(frame.lines.len(), size_of::<LineVertex>()) > max_buffer
    {
        return Err(RenderError::InvalidScene(
            "too large for one vertex buffer on this device".into(),
        ));
    }
    Ok(())
}

/// Runs `f` with the device's validation, out-of-memory and internal errors captured:
/// whatever the device reports meanwhile, or reported before outside any scope, comes back
/// as an error instead of a panic.
pub(crate) fn scoped<T>(gpu: &Gpu, f: impl FnOnce() -> T) -> Result<T, RenderError> {
    gpu.take_errors()?;
    let validation = gpu.device.push_error_scope(wgpu::ErrorFilter::Validation);
    let oom = gpu.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
    let internal = gpu.device.push_error_scope(wgpu::ErrorFilter::Internal);
    let out = f();
    let mut errors = Vec::new();
    for scope in [internal, oom, validation] {
        if let Some(e) = pollster::block_on(scope.pop()) {
            errors.push(e.to_string());
        }
    }
    if !errors.is_empty() {
        return Err(RenderError::Device(errors.join("; ")));
    }
    gpu.take_errors()?;
    Ok(out)
}

/// Records `frame` into `encoder`: the shadow map when the frame has shadows (`shadow` of
/// the frame's size), then the paper and the lines, drawn with `attachments` and resolved
/// into `view` (or drawn straight into it at one sample per pixel). `view` has the
/// pipelines' format and the attachments' size.
pub(crate) fn encode(
    device: &wgpu::Device,
    encoder: &mut wgpu::CommandEncoder,
    (pipelines, shadow): (&Pipelines, &ShadowMap),
    attachments: &Attachments,
    frame: &Prepared,
    view: &wgpu::TextureView,
) {
    let uniforms = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("uniforms"),
        contents: bytemuck::bytes_of(&frame.uniforms),
        usage: wgpu::BufferUsages::UNIFORM,
    });
    let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("uniforms and shadow map"),
        layout: &pipelines.layout,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: uniforms.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: wgpu::BindingResource::TextureView(&shadow.view),
            },
            wgpu::BindGroupEntry {
                binding: 2,
                resource: wgpu::BindingResource::Sampler(&shadow.sampler),
            },
        ],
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
    if let (Some(_), Some(buf)) = (frame.shadow_map, &mesh) {
        shadow.encode(device, encoder, &uniforms, buf, frame.mesh.len() as u32);
    }

    let [r, g, b] = frame.background.map(|c| f64::from(c) / 255.0);
    // Multisampled: draw into the attachment, resolve into the view and keep only that.
    let (color, resolve_target, store) = match &attachments.color {
        Some(ms) => (ms, Some(view), wgpu::StoreOp::Discard),
        None => (view, None, wgpu::StoreOp::Store),
    };
    let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("frame"),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view: color,
            depth_slice: None,
            resolve_target,
            ops: wgpu::Operations {
                load: wgpu::LoadOp::Clear(wgpu::Color { r, g, b, a: 1.0 }),
                store,
            },
        })],
        depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
            view: &attachments.depth,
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
        pass.set_pipeline(&pipelines.mesh);
        pass.set_vertex_buffer(0, buf.slice(..));
        pass.draw(0..frame.mesh.len() as u32, 0..1);
    }
    if let Some(buf) = &lines {
        pass.set_pipeline(&pipelines.lines);
        pass.set_vertex_buffer(0, buf.slice(..));
        pass.draw(0..frame.lines.len() as u32, 0..1);
    }
}

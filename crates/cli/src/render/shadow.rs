//! The key light's shadow map on the device: a depth texture drawn from the light before a
//! frame with shadows, the comparison sampler the paper reads it with, and the depth-only
//! pipeline that draws it.
//!
//! The map covers the model's bounding sphere (see `light`), with a side in texels that
//! follows the image's; it is kept between frames that ask for the same side. Both sides of the paper cast shadows (no
//! culling). The rasterizer adds a slope-scaled depth bias, so paper seen steeply from the
//! light does not shadow itself across its own depth steps; the constant part of the bias
//! is the shader's, in texels. A lookup is lit where its depth is at most the map's
//! (`LessEqual`), filtered linearly over 2×2 texels.

use std::mem::size_of;

use super::geometry::MeshVertex;
use super::pipelines::{uniform_entry, MESH_ATTRIBUTES};

/// Depth format of the shadow map.
const SHADOW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// Slope-scaled depth bias of the shadow pass (the depth slope's multiple added).
const SLOPE_BIAS: f32 = 1.0;

pub(crate) struct ShadowMap {
    /// Texels a side of the map.
    pub size: u32,
    /// The map, to draw into and to read.
    pub view: wgpu::TextureView,
    pub sampler: wgpu::Sampler,
    /// The shadow pass's bind group layout: the uniforms only.
    pub layout: wgpu::BindGroupLayout,
    pub pipeline: wgpu::RenderPipeline,
}

fn map_view(device: &wgpu::Device, size: u32) -> wgpu::TextureView {
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("shadow map"),
        size: wgpu::Extent3d {
            width: size,
            height: size,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: SHADOW_FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    });
    texture.create_view(&wgpu::TextureViewDescriptor::default())
}

fn comparison_sampler(device: &wgpu::Device) -> wgpu::Sampler {
    device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("shadow map"),
        address_mode_u: wgpu::AddressMode::ClampToEdge,
        address_mode_v: wgpu::AddressMode::ClampToEdge,
        address_mode_w: wgpu::AddressMode::ClampToEdge,
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        compare: Some(wgpu::CompareFunction::LessEqual),
        ..wgpu::SamplerDescriptor::default()
    })
}

fn depth_pipeline(device: &wgpu::Device, layout: &wgpu::BindGroupLayout) -> wgpu::RenderPipeline {
    let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("shellfold shadow"),
        source: wgpu::ShaderSource::Wgsl(include_str!("shader.wgsl").into()),
    });
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("shadow"),
        bind_group_layouts: &[Some(layout)],
        immediate_size: 0,
    });
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("shadow"),
        layout: Some(&pipeline_layout),
        vertex: wgpu::VertexState {
            module: &shader,
            entry_point: Some("vs_shadow"),
            compilation_options: wgpu::PipelineCompilationOptions::default(),
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: size_of::<MeshVertex>() as wgpu::BufferAddress,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &MESH_ATTRIBUTES,
            })],
        },
        primitive: wgpu::PrimitiveState {
            cull_mode: None,
            ..wgpu::PrimitiveState::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: SHADOW_FORMAT,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Less),
            stencil: wgpu::StencilState::default(),
            bias: wgpu::DepthBiasState {
                constant: 0,
                slope_scale: SLOPE_BIAS,
                clamp: 0.0,
            },
        }),
        multisample: wgpu::MultisampleState::default(),
        fragment: None,
        multiview_mask: None,
        cache: None,
    })
}

impl ShadowMap {
    /// The pipeline and sampler, and a map of `size` texels a side.
    pub(crate) fn new(device: &wgpu::Device, size: u32) -> ShadowMap {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("shadow uniforms"),
            entries: &[uniform_entry()],
        });
        ShadowMap {
            size,
            view: map_view(device, size),
            sampler: comparison_sampler(device),
            pipeline: depth_pipeline(device, &layout),
            layout,
        }
    }

    /// Makes the map `size` texels a side, anew if it is not.
    pub(crate) fn fit(&mut self, device: &wgpu::Device, size: u32) {
        if self.size != size {
            self.view = map_view(device, size);
            self.size = size;
        }
    }

    /// Records the shadow pass: the `count` paper corners in `mesh` seen from the light,
    /// with `uniforms` (the frame's buffer).
    pub(crate) fn encode(
        &self,
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        uniforms: &wgpu::Buffer,
        mesh: &wgpu::Buffer,
        count: u32,
    ) {
        let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("shadow uniforms"),
            layout: &self.layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: uniforms.as_entire_binding(),
            }],
        });
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("shadow"),
            color_attachments: &[],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &self.view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &bind, &[]);
        pass.set_vertex_buffer(0, mesh.slice(..));
        pass.draw(0..count, 0..1);
    }
}

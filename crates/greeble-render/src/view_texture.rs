//! A view's own textures: a [`Renderer`] draws a frame into them (an sRGB
//! colour texture and a depth texture, remade when the view's size
//! changes; with four samples where the GPU allows, resolved into a
//! single-sampled colour texture), and the frame is then copied into
//! another pass, such as egui's, one texel per pixel.
//!
//! The textures keep their frame: a view draws again only when what it
//! shows has changed ([`Renderer::changes`]) or its size has, so the frames
//! in which only the rest of the UI changes (a menu, a panel, the node
//! editor) cost a copy, however many instances the view holds.
//!
//! Why not draw straight into that pass: egui's target is not an sRGB
//! format, so the instances' shader would have to encode every fragment it
//! shades, and under overdraw a pixel is shaded many times (software
//! rasterisers such as SwiftShader shade every covered fragment, hidden or
//! not: for the frame benchmark's 10k overlapping cubes that encoding was a
//! sixth of the frame; docs/performance.md). Drawn into an sRGB texture the
//! store encodes, and the copy encodes each pixel once.
//!
//! A view can start in a plain 8-bit texture instead
//! ([`ViewTexture::for_first_frame`]), the shader encoding, until its
//! samples are set: the same picture, to within rounding, and on
//! SwiftShader a first frame that costs the GPU process about 0.2 s less
//! CPU (its first sRGB store and load cost more than the shader's
//! encoding in one frame; docs/performance.md, "The start in a browser
//! already open, to the GPU's finish").

use crate::renderer::{DEPTH_FORMAT, Renderer, TargetFormat};

/// The colour format a view's frames are drawn in.
const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

/// The WGSL source of the copy.
pub const PRESENT_SOURCE: &str = concat!(include_str!("srgb.wgsl"), include_str!("present.wgsl"));

/// The textures of one view and the pipeline that copies them into a pass
/// of the output format given to [`ViewTexture::new`].
pub struct ViewTexture {
    shader: wgpu::ShaderModule,
    layout: wgpu::BindGroupLayout,
    pipeline_layout: wgpu::PipelineLayout,
    output: wgpu::TextureFormat,
    present: wgpu::RenderPipeline,
    target: TargetFormat,
    frame: Option<FrameTextures>,
}

/// The textures at one size.
struct FrameTextures {
    size: [u32; 2],
    /// The [`Renderer::changes`] the textures hold a frame of.
    drawn: Option<u64>,
    /// The finished frame, single-sampled: what [`ViewTexture::present`] copies.
    colour: wgpu::TextureView,
    /// Where the frame is drawn when the view has more than one sample,
    /// resolved into `colour` at the end of its pass.
    multisampled: Option<wgpu::TextureView>,
    depth: wgpu::TextureView,
    bind_group: wgpu::BindGroup,
}

impl ViewTexture {
    /// The formats of a first frame drawn by [`ViewTexture::for_first_frame`]:
    /// a plain 8-bit colour texture, which the shader encodes into, and one sample.
    pub const FIRST_FRAME: TargetFormat =
        TargetFormat { color: wgpu::TextureFormat::Rgba8Unorm, depth: DEPTH_FORMAT, samples: 1 };

    /// The formats of the renderer that draws into a view texture of
    /// `samples` samples.
    pub const fn target(samples: u32) -> TargetFormat {
        TargetFormat { color: COLOR_FORMAT, depth: DEPTH_FORMAT, samples }
    }

    /// The samples a view draws with on `adapter`: four (the edges
    /// anti-aliased) where its colour and depth formats can be
    /// multisampled and resolved, one otherwise.
    pub fn samples_on(adapter: &wgpu::Adapter) -> u32 {
        crate::renderer::four_samples_if_supported(adapter, COLOR_FORMAT)
    }

    /// A view drawn with `samples` samples (1 or what
    /// [`ViewTexture::samples_on`] gives) whose frames are copied into
    /// passes with a colour target of `output` and no depth attachment,
    /// single-sampled.
    pub fn new(device: &wgpu::Device, output: wgpu::TextureFormat, samples: u32) -> ViewTexture {
        ViewTexture::with_target(device, output, ViewTexture::target(samples))
    }

    /// A view whose frames are drawn in [`ViewTexture::FIRST_FRAME`]'s
    /// formats until [`ViewTexture::set_samples`] is called, and then as
    /// [`ViewTexture::new`]'s: for the first frame of an app's start, which
    /// waits for the first use of every pipeline and format it draws with.
    pub fn for_first_frame(device: &wgpu::Device, output: wgpu::TextureFormat) -> ViewTexture {
        ViewTexture::with_target(device, output, ViewTexture::FIRST_FRAME)
    }

    fn with_target(device: &wgpu::Device, output: wgpu::TextureFormat, target: TargetFormat) -> ViewTexture {
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("greeble present"),
            source: wgpu::ShaderSource::Wgsl(PRESENT_SOURCE.into()),
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("greeble present"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: false },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                count: None,
            }],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("greeble present"),
            bind_group_layouts: &[Some(&layout)],
            ..Default::default()
        });
        let present = present_pipeline(device, &shader, &pipeline_layout, target.color, output);
        ViewTexture { shader, layout, pipeline_layout, output, present, target, frame: None }
    }

    /// The formats of the renderer that draws into this view.
    pub fn target_format(&self) -> TargetFormat {
        self.target
    }

    /// Draws with `samples` samples, into the sRGB texture, from now on (its
    /// textures are made anew by the next [`ViewTexture::render`]); the
    /// renderer must follow ([`Renderer::set_target`] with
    /// [`ViewTexture::target_format`]).
    pub fn set_samples(&mut self, device: &wgpu::Device, samples: u32) {
        let target = ViewTexture::target(samples);
        if self.target == target {
            return;
        }
        if self.target.color != target.color {
            self.present = present_pipeline(device, &self.shader, &self.pipeline_layout, target.color, self.output);
        }
        self.target = target;
        self.frame = None;
    }

    /// Draws `renderer`'s frame (its instances and [`Renderer::prepare`]'s
    /// uniforms, for a viewport of `size`) into the view's textures, making
    /// them anew when the size changed, and submits it; returns whether it
    /// drew, which it does not when the textures already hold this frame
    /// (neither the size nor [`Renderer::changes`] changed). `renderer` must
    /// have been made for [`ViewTexture::target_format`].
    ///
    /// It submits its own commands rather than recording into the caller's
    /// encoder because the frame is then kept: egui drops its frame's
    /// encoder when the surface is lost or outdated, and a draw recorded
    /// there would be counted as kept but never made (a black or stale view
    /// until something in it changed).
    pub fn render(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, renderer: &Renderer, size: [u32; 2]) -> bool {
        let max = device.limits().max_texture_dimension_2d;
        let size = size.map(|side| side.clamp(1, max));
        if self.frame.as_ref().is_none_or(|frame| frame.size != size) {
            self.frame = Some(self.textures(device, size));
        }
        let Some(frame) = &mut self.frame else { return false };
        if frame.drawn == Some(renderer.changes()) {
            return false;
        }
        let mut encoder =
            device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("greeble view") });
        match &frame.multisampled {
            Some(multisampled) => renderer.paint_cleared(&mut encoder, multisampled, Some(&frame.colour), &frame.depth),
            None => renderer.paint_cleared(&mut encoder, &frame.colour, None, &frame.depth),
        }
        queue.submit([encoder.finish()]);
        frame.drawn = Some(renderer.changes());
        true
    }

    /// Records the copy of the last frame [`ViewTexture::render`] drew into
    /// `pass`, over the pass's viewport (nothing before the first frame).
    pub fn present(&self, pass: &mut wgpu::RenderPass<'_>) {
        let Some(frame) = &self.frame else { return };
        pass.set_pipeline(&self.present);
        pass.set_bind_group(0, &frame.bind_group, &[]);
        pass.draw(0..3, 0..1);
    }

    fn textures(&self, device: &wgpu::Device, size: [u32; 2]) -> FrameTextures {
        let texture = |label, format, samples, usage| {
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size: wgpu::Extent3d { width: size[0], height: size[1], depth_or_array_layers: 1 },
                    mip_level_count: 1,
                    sample_count: samples,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage,
                    view_formats: &[],
                })
                .create_view(&wgpu::TextureViewDescriptor::default())
        };
        let colour = texture(
            "greeble view colour",
            self.target.color,
            1,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
        );
        let samples = self.target.samples;
        let multisampled = (samples > 1).then(|| {
            texture("greeble view samples", self.target.color, samples, wgpu::TextureUsages::RENDER_ATTACHMENT)
        });
        let depth = texture("greeble view depth", self.target.depth, samples, wgpu::TextureUsages::RENDER_ATTACHMENT);
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("greeble present"),
            layout: &self.layout,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(&colour) }],
        });
        FrameTextures { size, drawn: None, colour, multisampled, depth, bind_group }
    }
}

/// The copy of a frame stored in `stored` into passes of `output`: the
/// texels as they read, or encoded, or decoded, so that the pass holds what
/// an sRGB store of the frame's linear colours would.
fn present_pipeline(
    device: &wgpu::Device,
    shader: &wgpu::ShaderModule,
    layout: &wgpu::PipelineLayout,
    stored: wgpu::TextureFormat,
    output: wgpu::TextureFormat,
) -> wgpu::RenderPipeline {
    // An sRGB frame reads back linear; a plain one holds the shader's encoded values.
    let entry_point = match (stored.is_srgb(), output.is_srgb()) {
        (true, true) | (false, false) => "fs_present_as_read",
        (true, false) => "fs_present_encoded",
        (false, true) => "fs_present_decoded",
    };
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("greeble present"),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module: shader,
            entry_point: Some("vs_present"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: None,
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState {
            module: shader,
            entry_point: Some(entry_point),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: output,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

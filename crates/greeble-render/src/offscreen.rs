//! Rendering without a window: a device of its own, a colour target (with
//! MSAA where the adapter supports it), and read-back to RGBA8 pixels. Used
//! by `greeble render`, the image tests and the benchmarks.

use greeble::Instances;

use crate::camera::OrbitCamera;
use crate::renderer::{DEPTH_FORMAT, Renderer, TargetFormat, UploadError, UploadStats, ViewStyle};

/// Why offscreen rendering could not start or finish.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No GPU or software adapter at all.
    #[error(
        "no graphics adapter found ({0}); install a Vulkan or OpenGL driver (Mesa's lavapipe or llvmpipe works without a GPU)"
    )]
    NoAdapter(String),
    #[error("the graphics device could not be opened: {0}")]
    Device(String),
    #[error("image size {width}x{height} is outside 1..{max}")]
    InvalidSize { width: u32, height: u32, max: u32 },
    #[error(transparent)]
    Upload(#[from] UploadError),
}

/// The colour format of offscreen images (sRGB-encoded RGBA8).
pub const OFFSCREEN_COLOR: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

fn request_adapter(backends: wgpu::Backends) -> Result<wgpu::Adapter, RenderError> {
    let mut descriptor = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
    descriptor.backends = backends;
    let instance = wgpu::Instance::new(descriptor);
    pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
        power_preference: wgpu::PowerPreference::HighPerformance,
        force_fallback_adapter: false,
        compatible_surface: None,
        apply_limit_buckets: false,
    }))
    .map_err(|e| RenderError::NoAdapter(e.to_string()))
}

/// An offscreen device and renderer.
pub struct Offscreen {
    device: wgpu::Device,
    queue: wgpu::Queue,
    adapter_info: wgpu::AdapterInfo,
    renderer: Renderer,
    /// The revision of the last instances given to [`Offscreen::update`].
    revision: u64,
}

impl Offscreen {
    /// Opens the default adapter (any backend wgpu finds, software included).
    pub fn new() -> Result<Offscreen, RenderError> {
        // WGPU_BACKEND (vulkan, gl, ...) picks a backend. By default the
        // primary ones (Vulkan, Metal, DX12) are tried first and GL only if
        // they have no adapter: probing GL talks to the windowing system.
        let adapter = match wgpu::Backends::from_env() {
            Some(backends) => request_adapter(backends),
            None => request_adapter(wgpu::Backends::PRIMARY).or_else(|_| request_adapter(wgpu::Backends::GL)),
        }?;
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("greeble offscreen"),
            required_limits: wgpu::Limits::downlevel_webgl2_defaults().using_resolution(adapter.limits()),
            ..Default::default()
        }))
        .map_err(|e| RenderError::Device(e.to_string()))?;
        let samples = crate::renderer::four_samples_if_supported(&adapter, OFFSCREEN_COLOR);
        let renderer = Renderer::new(&device, TargetFormat { color: OFFSCREEN_COLOR, depth: DEPTH_FORMAT, samples });
        Ok(Offscreen { device, queue, adapter_info: adapter.get_info(), renderer, revision: 0 })
    }

    /// The adapter's name and backend, for reports.
    pub fn adapter(&self) -> String {
        format!("{} ({:?})", self.adapter_info.name, self.adapter_info.backend)
    }

    pub fn renderer(&self) -> &Renderer {
        &self.renderer
    }

    /// Sets the meshes mesh instances are drawn with (the program's mesh
    /// table; see [`Renderer::set_meshes`]).
    pub fn set_meshes(&mut self, meshes: &[std::sync::Arc<greeble::MeshAsset>]) {
        self.renderer.set_meshes(&self.device, meshes);
    }

    /// Sets the materials instances refer to (see [`Renderer::set_materials`]).
    pub fn set_materials(&mut self, table: &[greeble::Material], of_meshes: &[greeble::Material]) {
        self.renderer.set_materials(&self.queue, table, of_meshes);
    }

    /// Uploads instances as a new revision, waiting for the GPU.
    pub fn update(&mut self, instances: &Instances) -> Result<UploadStats, UploadError> {
        self.revision += 1;
        self.upload(instances, self.revision)
    }

    /// Uploads instances under the caller's revision (see
    /// [`Renderer::update_instances`]), waiting for the GPU.
    pub fn upload(&mut self, instances: &Instances, revision: u64) -> Result<UploadStats, UploadError> {
        let stats = self.renderer.update_instances(&self.device, &self.queue, instances, revision)?;
        self.queue.submit([]);
        let _ = self.device.poll(wgpu::PollType::wait_indefinitely());
        Ok(stats)
    }

    /// Outlines the instances program-node `origin` made among `instances`
    /// (those last uploaded; see [`Renderer::update_highlight`]).
    pub fn highlight(&mut self, instances: &Instances, origin: Option<u32>) {
        self.renderer.update_highlight(&self.device, &self.queue, instances, origin);
        self.queue.submit([]);
    }

    /// The renderer, to change how it uploads.
    pub fn renderer_mut(&mut self) -> &mut Renderer {
        &mut self.renderer
    }

    /// Renders a frame and reads it back as tightly packed RGBA8 rows (sRGB).
    pub fn render(
        &mut self,
        camera: &OrbitCamera,
        width: u32,
        height: u32,
        style: &ViewStyle,
    ) -> Result<Vec<u8>, RenderError> {
        let max = self.device.limits().max_texture_dimension_2d;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(RenderError::InvalidSize { width, height, max });
        }
        let target = self.renderer.target();
        let size = wgpu::Extent3d { width, height, depth_or_array_layers: 1 };
        let texture = |format, samples, usage| {
            self.device.create_texture(&wgpu::TextureDescriptor {
                label: Some("greeble offscreen"),
                size,
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let resolved = texture(target.color, 1, wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC);
        let resolved_view = resolved.create_view(&Default::default());
        let msaa =
            (target.samples > 1).then(|| texture(target.color, target.samples, wgpu::TextureUsages::RENDER_ATTACHMENT));
        let msaa_view = msaa.as_ref().map(|t| t.create_view(&Default::default()));
        let depth = texture(target.depth, target.samples, wgpu::TextureUsages::RENDER_ATTACHMENT);
        let depth_view = depth.create_view(&Default::default());
        self.renderer.prepare(&self.queue, camera, [width, height], style);
        let mut encoder = self.device.create_command_encoder(&Default::default());
        match &msaa_view {
            Some(msaa) => self.renderer.paint_cleared(&mut encoder, msaa, Some(&resolved_view), &depth_view),
            None => self.renderer.paint_cleared(&mut encoder, &resolved_view, None, &depth_view),
        }
        self.queue.submit([encoder.finish()]);
        self.read_back(&resolved)
    }

    /// The device, for callers that make GPU objects beside the renderer's
    /// (their own targets, a view texture copied into a pass of theirs).
    pub fn device(&self) -> &wgpu::Device {
        &self.device
    }

    /// The queue, to submit work of those objects.
    pub fn queue(&self) -> &wgpu::Queue {
        &self.queue
    }

    /// Reads a 4-byte-per-texel colour texture (with `COPY_SRC`) back as
    /// tightly packed rows, after the work submitted so far.
    pub fn read_back(&self, texture: &wgpu::Texture) -> Result<Vec<u8>, RenderError> {
        let size = texture.size();
        let (width, height) = (size.width, size.height);
        let mut encoder = self.device.create_command_encoder(&Default::default());
        // Rows are copied at 256-byte strides, then packed.
        let row = width * 4;
        let padded = row.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let readback = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("greeble readback"),
            size: (padded * height) as u64,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        encoder.copy_texture_to_buffer(
            texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded),
                    rows_per_image: Some(height),
                },
            },
            size,
        );
        self.queue.submit([encoder.finish()]);
        let slice = readback.slice(..);
        slice.map_async(wgpu::MapMode::Read, |_| {});
        self.device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| RenderError::Device(e.to_string()))?;
        let mapped = slice.get_mapped_range().map_err(|e| RenderError::Device(e.to_string()))?;
        let mut pixels = Vec::with_capacity((row * height) as usize);
        for y in 0..height as usize {
            pixels.extend_from_slice(&mapped[y * padded as usize..y * padded as usize + row as usize]);
        }
        drop(mapped);
        readback.unmap();
        Ok(pixels)
    }
}

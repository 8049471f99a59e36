//! The instanced renderer: GPU resources for the primitives and the
//! instances, and the draw calls, recorded into a render pass someone else
//! owns (the editor's egui paint callback, or [`crate::Offscreen`]).
//!
//! Per shape (the three primitives, then each of the document's meshes, in
//! [`Shape::slot`] order) there is one vertex and index buffer per level of
//! detail (meshes have one: the artist's own), and two instance buffers
//! (world matrices, and origin/depth), uploaded straight from the core's
//! per-shape [`greeble::ShapeBatch`] bytes. A frame is one uniform upload
//! and one instanced draw per shape, plus the ground grid.
//!
//! The highlighted node's instances (the editor's selection) get an outline:
//! their matrices are gathered into small buffers of their own when the
//! highlight or the instances change, and drawn once more, grown by a few
//! pixels on screen and pushed back to their centres' depth, so that only a
//! ring around their silhouettes shows and their own colour stays.

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use glam::{Mat4, Vec3};
use greeble::{Aabb, Instances, MAX_MATERIALS, Material, Mesh, MeshAsset, Shape, Tessellation};
use wgpu::util::DeviceExt;

use crate::camera::OrbitCamera;

/// The depth format of every Greeble pass (offscreen images, thumbnails,
/// the editor's view texture).
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth24Plus;

/// The formats of the pass the renderer draws into.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TargetFormat {
    pub color: wgpu::TextureFormat,
    pub depth: wgpu::TextureFormat,
    /// MSAA sample count of the pass (1 = none).
    pub samples: u32,
}

/// Four samples where `adapter` can draw `color` and [`DEPTH_FORMAT`] with
/// four and resolve `color`, else one: the anti-aliasing of every Greeble
/// pass that has a choice (offscreen images, the editor's view).
pub(crate) fn four_samples_if_supported(adapter: &wgpu::Adapter, color: wgpu::TextureFormat) -> u32 {
    let colour = adapter.get_texture_format_features(color).flags;
    let depth = adapter.get_texture_format_features(DEPTH_FORMAT).flags;
    let four = colour.sample_count_supported(4)
        && colour.contains(wgpu::TextureFormatFeatureFlags::MULTISAMPLE_RESOLVE)
        && depth.sample_count_supported(4);
    if four { 4 } else { 1 }
}

/// How instances are coloured.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ColorScheme {
    /// The nodes' materials (base and emitted colour) over each mesh's own
    /// over the shape colours.
    #[default]
    Material,
    Shape,
    Depth,
}

/// What a frame shows besides the instances themselves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewStyle {
    pub colors: ColorScheme,
    pub grid: bool,
}

impl Default for ViewStyle {
    fn default() -> Self {
        ViewStyle { colors: ColorScheme::Material, grid: true }
    }
}

/// The background colour the renderer is designed against (linear RGB).
pub const BACKGROUND: wgpu::Color = wgpu::Color { r: 0.045, g: 0.05, b: 0.06, a: 1.0 };

/// A linear colour sRGB-encoded, alpha kept: what a target that is not sRGB
/// must be given to show it.
fn encoded([r, g, b, a]: [f32; 4]) -> [f32; 4] {
    let [r, g, b] = [r, g, b].map(greeble::material::linear_to_srgb);
    [r, g, b, a]
}

/// Segment counts of the levels of detail of cylinders and spheres, coarse to fine.
pub const LOD_TESSELLATIONS: [Tessellation; 3] = [
    Tessellation { segments: 8, rings: 5 },
    Tessellation { segments: 16, rings: 9 },
    Tessellation { segments: 32, rings: 16 },
];

/// How far outlines reach past the highlighted silhouettes, in pixels of the target.
const OUTLINE_PIXELS: f32 = 2.5;

/// Projected radii (in pixels) above which the next finer level is used.
const LOD_PIXEL_THRESHOLDS: [f32; 2] = [6.0, 28.0];

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct FrameUniform {
    view_proj: [[f32; 4]; 4],
    eye: [f32; 4],
    key_dir: [f32; 4],
    fill_dir: [f32; 4],
    params: [f32; 4],
    params2: [f32; 4],
    /// Cube, cylinder, sphere, then the mesh tones.
    shape_colours: [[f32; 4]; 8],
    depth_colours: [[f32; 4]; 8],
    /// As the target stores it (encoded when it is not an sRGB format).
    highlight_colour: [f32; 4],
    /// Encoded, with the grid's opacity.
    grid_colour: [f32; 4],
    /// [`BACKGROUND`], encoded and linear (a per-frame constant, not a per-fragment conversion).
    background: [f32; 4],
    background_linear: [f32; 4],
    /// Metallic and roughness of everything when colouring by shape or depth.
    plain_finish: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Vertex {
    position: [f32; 3],
    normal: [f32; 3],
}

struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
}

/// One shape's instance buffers and what was last uploaded to them.
#[derive(Default)]
struct InstanceBuffers {
    transforms: Option<wgpu::Buffer>,
    info: Option<wgpu::Buffer>,
    /// Capacity in instances.
    capacity: usize,
    count: usize,
    /// How many of them are mirrored (a negative determinant): their
    /// triangles wind the other way on screen, so they are drawn apart.
    mirrored: usize,
    /// A typical instance's world half-extent, for choosing the level of detail.
    typical_radius: f32,
}

/// The highlighted instances of one shape, gathered for their outline.
#[derive(Default)]
struct HighlightBuffer {
    transforms: Option<wgpu::Buffer>,
    /// Capacity in instances.
    capacity: usize,
    count: usize,
}

/// Counts of what the last [`Renderer::update_instances`] did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct UploadStats {
    pub uploaded_bytes: u64,
    pub reallocations: u32,
    /// The revision was the one uploaded already: nothing was sent.
    pub skipped: bool,
}

/// Why instances could not be uploaded. The instances uploaded before stay
/// (and are what is drawn), so a caller can say so.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum UploadError {
    #[error(
        "{count} {shape} instances need a {} buffer, more than this GPU's limit of {}; lower the budget",
        human_bytes(*.bytes),
        human_bytes(*.limit)
    )]
    TooLarge { shape: Shape, count: usize, bytes: u64, limit: u64 },
    #[error("the GPU ran out of memory for the instance buffers ({0}); lower the budget")]
    OutOfMemory(String),
}

/// The renderer. Create one per device and target format.
pub struct Renderer {
    target: TargetFormat,
    pipelines: Pipelines,
    frame_buffer: wgpu::Buffer,
    frame_bind_group: wgpu::BindGroup,
    /// The program's material table, as [`GpuMaterial`]s.
    materials_buffer: wgpu::Buffer,
    /// What was written to it last (and to the draw uniforms' own looks).
    materials: Materials,
    draw_layout: wgpu::BindGroupLayout,
    /// Per shape, in [`Shape::slot`] order: the primitives, then the meshes
    /// of [`Renderer::set_meshes`].
    slots: Vec<ShapeSlot>,
    /// The meshes the slots past the primitives were made from.
    meshes: Vec<Arc<MeshAsset>>,
    /// The (instances revision, origin) the highlight buffers hold.
    highlight: Option<(u64, u32)>,
    /// The caller's revision of the instances uploaded last.
    uploaded: Option<u64>,
    /// The revision whose upload ran out of GPU memory: not tried again
    /// (the editor asks every frame), so the GPU is not made to allocate
    /// and fail each frame while that evaluation is current.
    out_of_memory: Option<u64>,
    /// The largest instance buffer allowed, below the device's own limit.
    buffer_limit: u64,
    /// An out-of-memory error the GPU reported for the last allocation
    /// (GPU errors arrive asynchronously in the browser).
    allocation_error: std::sync::Arc<std::sync::Mutex<Option<String>>>,
    bounds: Option<Aabb>,
    /// Names the state of what a frame shows (see [`Renderer::changes`]).
    changes: u64,
    /// What [`Renderer::prepare`] wrote last: the frame's uniforms and each
    /// shape's level of detail.
    prepared: Option<(FrameUniform, Vec<usize>)>,
}

/// A material as the shader reads it: the base colour and the emitted
/// colour, each with `w` = 1 when the material sets it, and the finish
/// (metallic, roughness, then 1 for each that is set).
#[repr(C)]
#[derive(Clone, Copy, Default, bytemuck::Pod, bytemuck::Zeroable)]
struct GpuMaterial {
    colour: [f32; 4],
    emissive: [f32; 4],
    finish: [f32; 4],
}

impl GpuMaterial {
    fn new(m: &Material) -> GpuMaterial {
        let set = |c: Option<[f32; 3]>| c.map_or([0.0; 4], |[r, g, b]| [r, g, b, 1.0]);
        let factor = |v: Option<f32>| v.map_or((0.0, 0.0), |v| (v, 1.0));
        let ((metallic, metallic_set), (roughness, roughness_set)) = (factor(m.metallic), factor(m.roughness));
        GpuMaterial {
            colour: set(m.color),
            emissive: set(m.emissive),
            finish: [metallic, roughness, metallic_set, roughness_set],
        }
    }

    /// A material with every field set.
    fn resolved(look: &greeble::ResolvedMaterial) -> GpuMaterial {
        let [r, g, b] = look.color;
        let [er, eg, eb] = look.emissive;
        GpuMaterial {
            colour: [r, g, b, 1.0],
            emissive: [er, eg, eb, 1.0],
            finish: [look.metallic, look.roughness, 1.0, 1.0],
        }
    }
}

/// Per draw: the shape's colour index and its own look (the mesh's
/// material over the shape colour), which the nodes' materials override.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct DrawUniform {
    shape: [u32; 4],
    base: GpuMaterial,
}

impl DrawUniform {
    fn new(shape: Shape, own: Option<&Material>) -> DrawUniform {
        // The colour index: 0 cube, 1 cylinder, 2 sphere, then the mesh tones, cycled.
        let colour = match shape.mesh() {
            None => shape.slot(),
            Some(id) => Shape::PRIMITIVE_COUNT + id.0 as usize % greeble::palette::MESH.len(),
        } as u32;
        DrawUniform {
            shape: [colour, 0, 0, 0],
            base: GpuMaterial::resolved(&greeble::material::look(shape, None, own)),
        }
    }
}

/// The materials instances refer to, as last given to [`Renderer::set_materials`].
#[derive(Default)]
struct Materials {
    table: Vec<Material>,
    of_meshes: Vec<Material>,
}

/// What the renderer holds for one shape.
struct ShapeSlot {
    /// Says which colour the shape has.
    draw_bind_group: wgpu::BindGroup,
    draw_buffer: wgpu::Buffer,
    /// Per level of detail, coarse to fine (the cube and meshes have one).
    levels: Vec<GpuMesh>,
    instances: InstanceBuffers,
    highlighted: HighlightBuffer,
    /// The level of detail drawn in the last prepared frame.
    lod: usize,
}

impl ShapeSlot {
    fn new(
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        shape: Shape,
        own: Option<&Material>,
        levels: Vec<GpuMesh>,
    ) -> ShapeSlot {
        let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("greeble draw uniform"),
            contents: bytemuck::bytes_of(&DrawUniform::new(shape, own)),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let draw_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("greeble draw"),
            layout,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: buffer.as_entire_binding() }],
        });
        ShapeSlot {
            draw_bind_group,
            draw_buffer: buffer,
            levels,
            instances: InstanceBuffers::default(),
            highlighted: HighlightBuffer::default(),
            lod: 0,
        }
    }
}

/// The GPU copy of a mesh.
fn upload_mesh(device: &wgpu::Device, mesh: &Mesh) -> GpuMesh {
    let vertices: Vec<Vertex> =
        mesh.positions.iter().zip(&mesh.normals).map(|(p, n)| Vertex { position: *p, normal: *n }).collect();
    GpuMesh {
        vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("greeble mesh vertices"),
            contents: bytemuck::cast_slice(&vertices),
            usage: wgpu::BufferUsages::VERTEX,
        }),
        indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("greeble mesh indices"),
            contents: bytemuck::cast_slice(&mesh.indices),
            usage: wgpu::BufferUsages::INDEX,
        }),
        index_count: mesh.indices.len() as u32,
    }
}

/// The pipelines made on demand: by the first upload that needs each.
#[derive(Clone, Copy, Debug)]
enum OnDemand {
    /// Instances of imported meshes, both sides.
    TwoSided,
    /// Instances of primitives, back faces culled: upright ones, and
    /// mirrored ones (which wind the other way on screen).
    Upright,
    Mirrored,
    /// The ring around the selected detail's instances.
    Outline,
}

impl OnDemand {
    const ALL: [OnDemand; 4] = [OnDemand::TwoSided, OnDemand::Upright, OnDemand::Mirrored, OnDemand::Outline];

    fn stages(self) -> Stages {
        match self {
            // Imported meshes may be open or wound either way: both sides drawn.
            // The primitives are closed and wound counter-clockwise seen from
            // outside, so their back faces are culled (half the rasterising),
            // upright and mirrored instances in separate draws.
            OnDemand::TwoSided => instances("greeble instances, two-sided", "vs_instance", None, wgpu::FrontFace::Ccw),
            OnDemand::Upright => instances(
                "greeble instances, upright",
                "vs_instance_upright",
                Some(wgpu::Face::Back),
                wgpu::FrontFace::Ccw,
            ),
            OnDemand::Mirrored => instances(
                "greeble instances, mirrored",
                "vs_instance_mirrored",
                Some(wgpu::Face::Back),
                wgpu::FrontFace::Cw,
            ),
            OnDemand::Outline => Stages {
                label: "greeble outline",
                vertex: "vs_outline",
                fragment: "fs_outline",
                buffers: 2,
                primitive: wgpu::PrimitiveState { cull_mode: None, ..Default::default() },
                // Tested but not written: the ring hides behind nearer parts and
                // never hides what is drawn after it.
                depth_write: false,
                blend: None,
            },
        }
    }

    fn label(self) -> &'static str {
        self.stages().label
    }
}

/// Whether a placement is mirrored (its triangles wind the other way on
/// screen): the vertex shader's own test, the sign of `x . (y x z)` over the
/// matrix's axes (its determinant, the matrices being affine), so that the
/// count agrees with the draws that drop instances by it.
fn is_mirrored(m: &Mat4) -> bool {
    m.x_axis.truncate().dot(m.y_axis.truncate().cross(m.z_axis.truncate())) < 0.0
}

/// The pipelines that draw a shape's `count` instances, `mirrored` of them
/// mirrored: one, or two when a primitive has both kinds (each culled draw
/// drops the instances the other one draws). The upload makes them and the
/// paint draws with them, so both ask here.
fn draws_of(shape: Shape, count: usize, mirrored: usize) -> (OnDemand, Option<OnDemand>) {
    if shape.mesh().is_some() {
        (OnDemand::TwoSided, None)
    } else if mirrored == 0 {
        (OnDemand::Upright, None)
    } else if mirrored == count {
        (OnDemand::Mirrored, None)
    } else {
        (OnDemand::Upright, Some(OnDemand::Mirrored))
    }
}

/// The renderer's pipelines. Making one compiles its shaders (tens of
/// milliseconds in a browser, and the app's first frame waits for them), and
/// most documents need only some of them (no imported meshes, no mirrored
/// instances, nothing outlined): so the instances' and the outline's are made
/// by the first upload that needs each. The grid, drawn every frame, is made
/// at once.
struct Pipelines {
    layout: wgpu::PipelineLayout,
    shader: wgpu::ShaderModule,
    target: TargetFormat,
    grid: wgpu::RenderPipeline,
    /// In [`OnDemand`] order.
    made: [Option<wgpu::RenderPipeline>; 4],
}

/// What differs between the renderer's pipelines.
struct Stages {
    label: &'static str,
    vertex: &'static str,
    fragment: &'static str,
    /// How many of the vertex buffers (mesh, transforms, info) it reads.
    buffers: usize,
    primitive: wgpu::PrimitiveState,
    depth_write: bool,
    blend: Option<wgpu::BlendState>,
}

impl Pipelines {
    fn new(
        device: &wgpu::Device,
        target: TargetFormat,
        layout: wgpu::PipelineLayout,
        shader: wgpu::ShaderModule,
    ) -> Self {
        let grid = Self::create(device, &layout, &shader, target, &grid());
        Pipelines { layout, shader, target, grid, made: Default::default() }
    }

    /// Makes `kind`'s pipeline, unless it was made before.
    fn make(&mut self, device: &wgpu::Device, kind: OnDemand) {
        if self.get(kind).is_some() {
            return;
        }
        let stages = kind.stages();
        let pipeline = Self::create(device, &self.layout, &self.shader, self.target, &stages);
        self.made[kind as usize] = Some(pipeline);
    }

    fn get(&self, kind: OnDemand) -> Option<&wgpu::RenderPipeline> {
        self.made[kind as usize].as_ref()
    }

    /// The same pipelines (the grid's and those made so far) for `target`.
    fn for_target(&self, device: &wgpu::Device, target: TargetFormat) -> Pipelines {
        let mut pipelines = Pipelines::new(device, target, self.layout.clone(), self.shader.clone());
        for kind in OnDemand::ALL.into_iter().filter(|kind| self.get(*kind).is_some()) {
            pipelines.make(device, kind);
        }
        pipelines
    }

    fn create(
        device: &wgpu::Device,
        layout: &wgpu::PipelineLayout,
        shader: &wgpu::ShaderModule,
        target: TargetFormat,
        stages: &Stages,
    ) -> wgpu::RenderPipeline {
        let vertex_layouts = [
            Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<Vertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3],
            }),
            Some(wgpu::VertexBufferLayout {
                array_stride: 64,
                step_mode: wgpu::VertexStepMode::Instance,
                attributes: &wgpu::vertex_attr_array![2 => Float32x4, 3 => Float32x4, 4 => Float32x4, 5 => Float32x4],
            }),
            Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<greeble::InstanceInfo>() as u64,
                step_mode: wgpu::VertexStepMode::Instance,
                attributes: &wgpu::vertex_attr_array![6 => Uint32x3],
            }),
        ];
        device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(stages.label),
            layout: Some(layout),
            vertex: wgpu::VertexState {
                module: shader,
                entry_point: Some(stages.vertex),
                compilation_options: Default::default(),
                buffers: &vertex_layouts[..stages.buffers],
            },
            primitive: stages.primitive,
            depth_stencil: Some(wgpu::DepthStencilState {
                format: target.depth,
                depth_write_enabled: Some(stages.depth_write),
                depth_compare: Some(wgpu::CompareFunction::LessEqual),
                stencil: wgpu::StencilState::default(),
                bias: wgpu::DepthBiasState::default(),
            }),
            multisample: wgpu::MultisampleState { count: target.samples, mask: !0, alpha_to_coverage_enabled: false },
            fragment: Some(wgpu::FragmentState {
                module: shader,
                // Encoded in the shader only for targets whose store does not encode.
                entry_point: Some(match stages.fragment {
                    "fs_instance" if !target.color.is_srgb() => "fs_instance_encoded",
                    "fs_grid" if !target.color.is_srgb() => "fs_grid_encoded",
                    fragment => fragment,
                }),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: target.color,
                    blend: stages.blend,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        })
    }
}

/// The stages of an instances pipeline.
fn instances(
    label: &'static str,
    vertex: &'static str,
    cull_mode: Option<wgpu::Face>,
    front_face: wgpu::FrontFace,
) -> Stages {
    Stages {
        label,
        vertex,
        fragment: "fs_instance",
        buffers: 3,
        primitive: wgpu::PrimitiveState { cull_mode, front_face, ..Default::default() },
        depth_write: true,
        blend: None,
    }
}

/// The ground grid's stages: blended over the instances, no depth written.
fn grid() -> Stages {
    Stages {
        label: "greeble grid",
        vertex: "vs_grid",
        fragment: "fs_grid",
        buffers: 0,
        primitive: wgpu::PrimitiveState::default(),
        depth_write: false,
        // Its fragments are premultiplied (see fs_grid).
        blend: Some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING),
    }
}

/// The WGSL source of the renderer's shaders.
pub const SHADER_SOURCE: &str = concat!(include_str!("srgb.wgsl"), include_str!("shader.wgsl"));

impl Renderer {
    pub fn new(device: &wgpu::Device, target: TargetFormat) -> Renderer {
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("greeble shader"),
            source: wgpu::ShaderSource::Wgsl(SHADER_SOURCE.into()),
        });
        let uniform_entry = |binding| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        // The frame's uniforms and the material table.
        let frame_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("greeble frame"),
            entries: &[uniform_entry(0), uniform_entry(1)],
        });
        let draw_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("greeble draw"),
            entries: &[uniform_entry(0)],
        });
        let frame_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("greeble frame uniform"),
            size: std::mem::size_of::<FrameUniform>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        // Materials past the table's end cannot occur: a program holds at most MAX_MATERIALS.
        let materials_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("greeble materials uniform"),
            size: (MAX_MATERIALS * std::mem::size_of::<GpuMaterial>()) as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let frame_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("greeble frame"),
            layout: &frame_layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: frame_buffer.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: materials_buffer.as_entire_binding() },
            ],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("greeble"),
            bind_group_layouts: &[Some(&frame_layout), Some(&draw_layout)],
            ..Default::default()
        });
        let pipelines = Pipelines::new(device, target, layout, shader);
        let slots = Shape::PRIMITIVES
            .into_iter()
            .map(|shape| {
                let levels = match shape {
                    Shape::Cube => vec![upload_mesh(device, &Mesh::primitive(shape, Tessellation::EXPORT))],
                    _ => LOD_TESSELLATIONS.iter().map(|t| upload_mesh(device, &Mesh::primitive(shape, *t))).collect(),
                };
                ShapeSlot::new(device, &draw_layout, shape, None, levels)
            })
            .collect();
        Renderer {
            target,
            pipelines,
            frame_buffer,
            frame_bind_group,
            materials_buffer,
            materials: Materials::default(),
            draw_layout,
            slots,
            meshes: Vec::new(),
            highlight: None,
            uploaded: None,
            out_of_memory: None,
            buffer_limit: u64::MAX,
            allocation_error: Default::default(),
            bounds: None,
            changes: next_change(),
            prepared: None,
        }
    }

    /// Sets the meshes that [`Shape::Mesh`] instances are drawn with (the
    /// program's mesh table, in order). Each is uploaded once: calling this
    /// every frame with the same meshes does nothing. Instances of a mesh
    /// not given are not drawn.
    pub fn set_meshes(&mut self, device: &wgpu::Device, meshes: &[Arc<MeshAsset>]) {
        let same = meshes.len() == self.meshes.len() && meshes.iter().zip(&self.meshes).all(|(a, b)| Arc::ptr_eq(a, b));
        if same {
            return;
        }
        self.changes = next_change();
        // Keep the slots of meshes that stay in place; their instances are uploaded anew anyway.
        let kept = meshes.iter().zip(&self.meshes).take_while(|(a, b)| Arc::ptr_eq(a, b)).count();
        self.slots.truncate(Shape::PRIMITIVE_COUNT + kept);
        for (k, mesh) in meshes.iter().enumerate().skip(kept) {
            let shape = Shape::Mesh(greeble::MeshId(k as u32));
            let levels = vec![upload_mesh(device, mesh.mesh())];
            let own = self.materials.of_meshes.get(k);
            self.slots.push(ShapeSlot::new(device, &self.draw_layout, shape, own, levels));
        }
        self.meshes = meshes.to_vec();
        // The instances of the new slots must be uploaded again.
        self.uploaded = None;
        self.highlight = None;
    }

    /// Sets the materials the instances refer to: the program's table
    /// ([`greeble::InstanceInfo::material`] indexes it from 1) and each
    /// mesh's own material. Writes only when they change.
    pub fn set_materials(&mut self, queue: &wgpu::Queue, table: &[Material], of_meshes: &[Material]) {
        if self.materials.table == table && self.materials.of_meshes == of_meshes {
            return;
        }
        self.changes = next_change();
        let gpu: Vec<GpuMaterial> = table.iter().take(MAX_MATERIALS).map(GpuMaterial::new).collect();
        if !gpu.is_empty() {
            queue.write_buffer(&self.materials_buffer, 0, bytemuck::cast_slice(&gpu));
        }
        for (index, slot) in self.slots.iter().enumerate() {
            let shape = Shape::from_slot(index);
            let own = shape.mesh().and_then(|id| of_meshes.get(id.0 as usize));
            queue.write_buffer(&slot.draw_buffer, 0, bytemuck::bytes_of(&DrawUniform::new(shape, own)));
        }
        self.materials = Materials { table: table.to_vec(), of_meshes: of_meshes.to_vec() };
    }

    pub fn target(&self) -> TargetFormat {
        self.target
    }

    /// Draws into passes of `target` from now on (another sample count, or
    /// an sRGB colour format instead of a plain one): its pipelines are made
    /// again for it, and what it holds (meshes, materials, instances) stays
    /// uploaded. The next frame counts as a change ([`Renderer::changes`]).
    pub fn set_target(&mut self, device: &wgpu::Device, target: TargetFormat) {
        if self.target == target {
            return;
        }
        self.target = target;
        self.pipelines = self.pipelines.for_target(device, self.target);
        self.changes = next_change();
    }

    /// The bounds of the uploaded instances (for framing the camera).
    pub fn bounds(&self) -> Option<Aabb> {
        self.bounds
    }

    /// How many instances of each shape are uploaded, in [`Shape::slot`] order.
    pub fn instance_counts(&self) -> Vec<usize> {
        self.slots.iter().map(|s| s.instances.count).collect()
    }

    /// The level of detail each shape was drawn with in the last frame (0 coarsest).
    pub fn lods(&self) -> Vec<usize> {
        self.slots.iter().map(|s| s.lod).collect()
    }

    /// Uploads the instances, which the caller names by a revision that
    /// changes whenever they do: the revision already uploaded is skipped,
    /// and so is one whose upload ran out of memory
    /// ([`Renderer::take_allocation_error`] said so).
    /// Buffers grow geometrically and are reused when they are big enough.
    /// Instances that do not fit the device's buffer limit are refused
    /// before anything is touched, so what was drawn before stays drawn.
    pub fn update_instances(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        instances: &Instances,
        revision: u64,
    ) -> Result<UploadStats, UploadError> {
        let mut stats = UploadStats::default();
        if self.uploaded == Some(revision) || self.out_of_memory == Some(revision) {
            stats.skipped = true;
            return Ok(stats);
        }
        let limit = device.limits().max_buffer_size.min(self.buffer_limit);
        for (shape, batch) in instances.batches() {
            let count = batch.len();
            let bytes = count as u64 * 64;
            if bytes > limit {
                // Refused before anything changed: the frame stays as it was.
                return Err(UploadError::TooLarge { shape, count, bytes, limit });
            }
        }
        self.changes = next_change();
        let scope = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        self.bounds = instances.bounds();
        for (index, shape_slot) in self.slots.iter_mut().enumerate() {
            let batch = instances.batch(Shape::from_slot(index));
            let slot = &mut shape_slot.instances;
            let transforms = batch.transform_bytes();
            let info: &[u8] = bytemuck::cast_slice(batch.info());
            if batch.len() > slot.capacity {
                // Doubling, but never past the limit (checked above to hold the batch).
                let capacity = batch.len().next_power_of_two().max(1024).min((limit / 64) as usize).max(batch.len());
                let buffer = |label, stride: usize| {
                    device.create_buffer(&wgpu::BufferDescriptor {
                        label: Some(label),
                        size: (capacity * stride) as u64,
                        usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                        mapped_at_creation: false,
                    })
                };
                slot.transforms = Some(buffer("greeble instance transforms", 64));
                slot.info = Some(buffer("greeble instance info", std::mem::size_of::<greeble::InstanceInfo>()));
                slot.capacity = capacity;
                stats.reallocations += 1;
            }
            if let (Some(t), Some(i)) = (&slot.transforms, &slot.info)
                && !batch.is_empty()
            {
                queue.write_buffer(t, 0, transforms);
                queue.write_buffer(i, 0, info);
                stats.uploaded_bytes += (transforms.len() + info.len()) as u64;
            }
            slot.count = batch.len();
            // Only the culled primitives' draws depend on it (meshes are drawn two-sided).
            let culled = Shape::from_slot(index).is_primitive();
            slot.mirrored = if culled { batch.transforms().iter().filter(|m| is_mirrored(m)).count() } else { 0 };
            slot.typical_radius = typical_radius(batch.transforms());
        }
        for (index, shape_slot) in self.slots.iter().enumerate() {
            let slot = &shape_slot.instances;
            if slot.count == 0 {
                continue;
            }
            let (first, second) = draws_of(Shape::from_slot(index), slot.count, slot.mirrored);
            for kind in std::iter::once(first).chain(second) {
                self.pipelines.make(device, kind);
            }
        }
        self.uploaded = Some(revision);
        self.watch_allocation(scope.pop());
        match self.take_allocation_error() {
            Some(error) => Err(error),
            None => Ok(stats),
        }
    }

    /// Outlines the instances that program-node `origin` made (`None`: none).
    /// `instances` are those last uploaded; their matrices for `origin` are
    /// gathered (one pass over the instance info) only when the origin or
    /// the uploaded revision changed, so calling this every frame is cheap.
    pub fn update_highlight(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        instances: &Instances,
        origin: Option<u32>,
    ) {
        let key = self.uploaded.zip(origin);
        if key == self.highlight {
            return;
        }
        self.changes = next_change();
        self.highlight = key;
        for (index, shape_slot) in self.slots.iter_mut().enumerate() {
            let slot = &mut shape_slot.highlighted;
            slot.count = 0;
            let Some(origin) = key.map(|(_, origin)| origin) else { continue };
            let batch = instances.batch(Shape::from_slot(index));
            let chosen: Vec<Mat4> = batch
                .info()
                .iter()
                .zip(batch.transforms())
                .filter(|(info, _)| info.origin == origin)
                .map(|(_, transform)| *transform)
                .collect();
            if chosen.is_empty() {
                continue;
            }
            if chosen.len() > slot.capacity {
                // Never larger than the shape's own instance buffer, which fitted the limits.
                let capacity =
                    chosen.len().next_power_of_two().max(64).min(shape_slot.instances.capacity).max(chosen.len());
                slot.transforms = Some(device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("greeble highlighted transforms"),
                    size: (capacity * 64) as u64,
                    usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                }));
                slot.capacity = capacity;
            }
            if let Some(buffer) = &slot.transforms {
                queue.write_buffer(buffer, 0, bytemuck::cast_slice(&chosen));
                slot.count = chosen.len();
            }
        }
        if self.slots.iter().any(|s| s.highlighted.count > 0) {
            self.pipelines.make(device, OnDemand::Outline);
        }
    }

    /// The pipelines made so far, by label (for tests: they are made by the
    /// first upload that needs each, besides the grid's).
    pub fn pipelines_made(&self) -> Vec<&'static str> {
        let made =
            OnDemand::ALL.into_iter().filter(|kind| self.pipelines.get(*kind).is_some()).map(|kind| kind.label());
        std::iter::once(grid().label).chain(made).collect()
    }

    /// How many instances of each shape are outlined, in [`Shape::slot`] order.
    pub fn highlighted_counts(&self) -> Vec<usize> {
        self.slots.iter().map(|s| s.highlighted.count).collect()
    }

    /// Keeps each instance buffer at most `bytes` large (besides the
    /// device's own limit), to bound the GPU memory instances take.
    pub fn set_buffer_limit(&mut self, bytes: u64) {
        self.buffer_limit = bytes;
    }

    /// The revision of the instances uploaded last (what is drawn).
    pub fn uploaded_revision(&self) -> Option<u64> {
        self.uploaded
    }

    /// An out-of-memory error the GPU reported after the last upload (in
    /// the browser it arrives a little later than the upload). The failed
    /// buffers are dropped then, so nothing half-allocated is drawn.
    pub fn take_allocation_error(&mut self) -> Option<UploadError> {
        let message = self.allocation_error.lock().ok()?.take()?;
        self.changes = next_change();
        for slot in &mut self.slots {
            slot.instances = InstanceBuffers::default();
            slot.highlighted = HighlightBuffer::default();
        }
        self.highlight = None;
        // The last upload is the one that failed (in the browser the error
        // arrives after it, before the next).
        self.out_of_memory = self.uploaded.take();
        Some(UploadError::OutOfMemory(message))
    }

    /// Records the allocation's error, when the GPU reports one.
    fn watch_allocation(&self, error: impl std::future::Future<Output = Option<wgpu::Error>> + 'static) {
        let slot = self.allocation_error.clone();
        let record = async move {
            if let Some(e) = error.await
                && let Ok(mut slot) = slot.lock()
            {
                *slot = Some(e.to_string());
            }
        };
        #[cfg(target_arch = "wasm32")]
        wasm_bindgen_futures::spawn_local(record);
        #[cfg(not(target_arch = "wasm32"))]
        pollster::block_on(record);
    }

    /// Uploads the frame's uniforms: camera, style, and the grid under the scene.
    pub fn prepare(&mut self, queue: &wgpu::Queue, camera: &OrbitCamera, viewport: [u32; 2], style: &ViewStyle) {
        let aspect = viewport[0].max(1) as f32 / viewport[1].max(1) as f32;
        let bounds = self.bounds.unwrap_or(Aabb { min: Vec3::splat(-1.0), max: Vec3::splat(1.0) });
        let radius = (bounds.extent().length() * 0.5).max(1e-3);
        // Far enough for the grid, which reaches well past the scene.
        let scene_radius = radius + camera.target.distance(bounds.centre()) + radius * 3.0;
        let view_proj: Mat4 = camera.view_projection(aspect, scene_radius);
        let eye = camera.eye();
        let grid_spacing = 10f32.powf((radius * 0.5).log10().floor());
        let background = [BACKGROUND.r as f32, BACKGROUND.g as f32, BACKGROUND.b as f32, 1.0];
        let srgb_target = self.target.color.is_srgb();
        // Flat colours as the target stores them: encoded unless the store encodes.
        let stored = |colour: [f32; 4]| if srgb_target { colour } else { encoded(colour) };
        let uniform = FrameUniform {
            view_proj: view_proj.to_cols_array_2d(),
            eye: eye.extend(1.0).to_array(),
            key_dir: Vec3::new(0.45, 0.8, 0.35).normalize().extend(0.0).to_array(),
            fill_dir: Vec3::new(-0.6, 0.25, -0.5).normalize().extend(0.0).to_array(),
            params: [
                match style.colors {
                    ColorScheme::Shape => 0.0,
                    ColorScheme::Depth => 1.0,
                    ColorScheme::Material => 2.0,
                },
                // Unused.
                0.0,
                bounds.min.y,
                grid_spacing,
            ],
            params2: [
                if style.grid { (radius * 4.0).max(bounds.centre().length() + radius * 2.0) } else { 0.0 },
                OUTLINE_PIXELS,
                viewport[0].max(1) as f32,
                viewport[1].max(1) as f32,
            ],
            shape_colours: std::array::from_fn(|slot| greeble::palette::shape_colour(Shape::from_slot(slot))),
            depth_colours: greeble::palette::DEPTH,
            highlight_colour: stored([1.0, 0.85, 0.1, 1.0]),
            grid_colour: encoded([0.55, 0.6, 0.65, 1.0]),
            background: encoded(background),
            background_linear: background,
            plain_finish: {
                let plain = greeble::ResolvedMaterial::plain([0.0; 3]);
                [plain.metallic, plain.roughness, 0.0, 0.0]
            },
        };
        // Choose each shape's level of detail from a typical instance's projected size.
        let pixels_per_unit = viewport[1] as f32 * 0.5 / (camera.fov_y * 0.5).tan();
        let distance = eye.distance(bounds.centre()).max(1e-3);
        for slot in &mut self.slots {
            let projected = slot.instances.typical_radius * pixels_per_unit / distance;
            let lod = LOD_PIXEL_THRESHOLDS.iter().filter(|&&t| projected > t).count();
            slot.lod = lod.min(slot.levels.len().saturating_sub(1));
        }
        // Compared without a list of its own each frame: most frames change nothing.
        let unchanged = self.prepared.as_ref().is_some_and(|(last, last_lods)| {
            bytemuck::bytes_of(last) == bytemuck::bytes_of(&uniform)
                && last_lods.iter().copied().eq(self.slots.iter().map(|slot| slot.lod))
        });
        if !unchanged {
            queue.write_buffer(&self.frame_buffer, 0, bytemuck::bytes_of(&uniform));
            self.prepared = Some((uniform, self.lods()));
            self.changes = next_change();
        }
    }

    /// A number that changes whenever what a frame shows does: the meshes,
    /// the materials, the instances, the highlight, or [`Renderer::prepare`]'s
    /// camera, size and style. A frame drawn at one number looks the same as
    /// one drawn later at the same number, so a view that keeps its last
    /// frame ([`crate::ViewTexture`]) draws again only when it has changed.
    /// No two renderers in a process share a number, so a frame kept from
    /// one is never taken for another's.
    pub fn changes(&self) -> u64 {
        self.changes
    }

    /// Records a pass of its own: clears `color` to [`BACKGROUND`] (resolving
    /// into `resolve` when `color` is multisampled, and then discarding the
    /// samples) and `depth` to far, then paints. For drawing into textures
    /// (offscreen images, thumbnails). A target that is not sRGB stores the
    /// clear colour as given, so it is given encoded: the background looks
    /// the same in either.
    pub fn paint_cleared(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        color: &wgpu::TextureView,
        resolve: Option<&wgpu::TextureView>,
        depth: &wgpu::TextureView,
    ) {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("greeble"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: color,
                depth_slice: None,
                resolve_target: resolve,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(self.stored_background()),
                    // The samples are read only by the resolve: a tiled GPU
                    // need not write them back to memory.
                    store: if resolve.is_some() { wgpu::StoreOp::Discard } else { wgpu::StoreOp::Store },
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: depth,
                depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Discard }),
                stencil_ops: None,
            }),
            ..Default::default()
        });
        self.paint(&mut pass);
    }

    /// [`BACKGROUND`] as this renderer's colour target stores it.
    pub fn stored_background(&self) -> wgpu::Color {
        if self.target.color.is_srgb() {
            return BACKGROUND;
        }
        let [r, g, b, a] = encoded([BACKGROUND.r, BACKGROUND.g, BACKGROUND.b, BACKGROUND.a].map(|c| c as f32));
        wgpu::Color { r: r.into(), g: g.into(), b: b.into(), a: a.into() }
    }

    /// Records the draws into a pass of [`Renderer::target`]'s formats.
    pub fn paint(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_bind_group(0, &self.frame_bind_group, &[]);
        for (index, shape_slot) in self.slots.iter().enumerate() {
            let slot = &shape_slot.instances;
            let (Some(transforms), Some(info)) = (&slot.transforms, &slot.info) else { continue };
            let Some(mesh) = shape_slot.levels.get(shape_slot.lod) else { continue };
            if slot.count == 0 {
                continue;
            }
            let (first, second) = draws_of(Shape::from_slot(index), slot.count, slot.mirrored);
            pass.set_bind_group(1, &shape_slot.draw_bind_group, &[]);
            pass.set_vertex_buffer(0, mesh.vertices.slice(..));
            pass.set_vertex_buffer(1, transforms.slice(..));
            pass.set_vertex_buffer(2, info.slice(..));
            pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
            // The upload that filled the slot made its pipelines.
            for pipeline in std::iter::once(first).chain(second).filter_map(|kind| self.pipelines.get(kind)) {
                pass.set_pipeline(pipeline);
                pass.draw_indexed(0..mesh.index_count, 0, 0..slot.count as u32);
            }
        }
        pass.set_pipeline(&self.pipelines.grid);
        pass.set_bind_group(1, &self.slots[0].draw_bind_group, &[]);
        pass.draw(0..6, 0..1);
        // After the grid, which does not write depth and would cross the ring.
        let Some(outline) = self.pipelines.get(OnDemand::Outline) else { return };
        pass.set_pipeline(outline);
        for shape_slot in &self.slots {
            let slot = &shape_slot.highlighted;
            let Some(transforms) = &slot.transforms else { continue };
            let Some(mesh) = shape_slot.levels.get(shape_slot.lod) else { continue };
            if slot.count == 0 {
                continue;
            }
            pass.set_bind_group(1, &shape_slot.draw_bind_group, &[]);
            pass.set_vertex_buffer(0, mesh.vertices.slice(..));
            pass.set_vertex_buffer(1, transforms.slice(..));
            pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..mesh.index_count, 0, 0..slot.count as u32);
        }
    }
}

/// A size for people: `7.6 KB`, `256 MB`.
fn human_bytes(bytes: u64) -> String {
    match bytes {
        b if b < 1 << 20 => format!("{:.1} KB", b as f64 / 1024.0),
        b if b < 1 << 30 => format!("{:.0} MB", b as f64 / (1 << 20) as f64),
        b => format!("{:.1} GB", b as f64 / (1 << 30) as f64),
    }
}

/// A number no renderer in this process has had for [`Renderer::changes`].
fn next_change() -> u64 {
    static NEXT: AtomicU64 = AtomicU64::new(0);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

/// The half-extent that decides a shape's level of detail: the largest over
/// the first 64 instances (the canonical order puts the big, shallow ones
/// first) and a sample of up to 256 more, so that a few large instances are
/// drawn smooth while a million tiny ones stay coarse. Sampling keeps this
/// off the per-instance path.
fn typical_radius(transforms: &[Mat4]) -> f32 {
    let step = (transforms.len() / 256).max(1);
    let head = transforms.iter().take(64);
    let sample = transforms.iter().step_by(step);
    head.chain(sample)
        .map(|m| m.x_axis.truncate().length().max(m.y_axis.truncate().length()).max(m.z_axis.truncate().length()))
        .fold(0.0, f32::max)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, reason = "a test: a failure is a bug to see, with its message")]

    use super::*;

    /// What the GPU's report of an out-of-memory upload leaves: nothing
    /// drawn, the failed revision not uploaded again (and the frame not
    /// changed by asking), the next revision uploaded.
    #[test]
    fn a_revision_that_ran_out_of_memory_is_not_uploaded_again() {
        let offscreen = crate::Offscreen::new().unwrap();
        let (device, queue) = (offscreen.device(), offscreen.queue());
        let mut renderer = Renderer::new(device, crate::ViewTexture::target(1));
        // One cube (the cube's batch comes first).
        let cube = greeble::ShapeBatch::from_parts(vec![Mat4::IDENTITY], vec![bytemuck::Zeroable::zeroed()], vec![0]);
        let instances = Instances::from_batches(vec![cube.unwrap()]);
        renderer.update_instances(device, queue, &instances, 1).unwrap();
        // As the error scope's callback records it when the GPU reports one.
        *renderer.allocation_error.lock().unwrap() = Some("out of memory".into());
        assert!(matches!(renderer.take_allocation_error(), Some(UploadError::OutOfMemory(_))));
        assert_eq!(renderer.uploaded_revision(), None);
        let changes = renderer.changes();
        assert!(renderer.update_instances(device, queue, &instances, 1).unwrap().skipped);
        assert_eq!(renderer.changes(), changes);
        assert_eq!(renderer.uploaded_revision(), None);
        assert!(!renderer.update_instances(device, queue, &instances, 2).unwrap().skipped);
        assert_eq!(renderer.uploaded_revision(), Some(2));
    }
}

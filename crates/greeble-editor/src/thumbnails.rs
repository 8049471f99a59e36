//! Thumbnails of the library's subgraphs, drawn by a renderer of their own
//! (greeble-render's, beside the viewport's) into small textures that egui shows as images.
//!
//! A subgraph's thumbnail is one instance of it, with its parameters at
//! their defaults, on the world, framed from the viewport's default angle.
//! It is evaluated like the document, off the UI thread through the
//! evaluation client (one job at a time, after the document's), and drawn
//! when its answer arrives. Thumbnails are redrawn when the library or the
//! settings change, once they have stayed unchanged for a moment (dragging
//! a default does not redraw every frame). A mesh's thumbnail is the mesh
//! alone, drawn at once the first time the library shows it (nothing to
//! evaluate), keyed by [`crate::library::asset_thumbnail_key`].

use std::collections::HashMap;

use eframe::egui;
use eframe::egui_wgpu;
use greeble_graph::{Document, InstanceNode, Node, NodeKind, Settings, Subgraph, Wire};
use greeble_render::{DEPTH_FORMAT, OrbitCamera, Renderer, TargetFormat, ViewStyle};
use greeble_worker::{Limits, Outcome};

use crate::editor::Materials;
use crate::evaluation::{Job, Purpose};

/// The library must stay unchanged this long before thumbnails are redrawn,
/// and redraws are this far apart.
const SETTLE_MS: f64 = 300.0;

/// Thumbnail size in pixels.
pub const SIZE: u32 = 96;
/// The keys of the variations gallery's thumbnails start so (the gallery
/// frees them when their generation goes).
pub const VARIANT_KEY: &str = "variant/";
/// A thumbnail shows at most this many instances.
const BUDGET: u64 = 50_000;
/// A thumbnail's evaluation stops after this long.
const DEADLINE_MS: f64 = 2_000.0;
/// Thumbnails are drawn for the library's first this many subgraphs, and
/// as many meshes (each is a texture of 36 KB: a document of a few
/// megabytes listing thousands of subgraphs must not take the GPU's memory,
/// nor their evaluations the worker for hours). The others are listed
/// without one.
pub const MAX_THUMBNAILS: usize = 256;
/// egui samples a native texture as encoded (gamma) values, as it does its
/// own, so thumbnails are drawn into a plain 8-bit target, the renderer
/// encoding what it stores: drawn into an sRGB one, the sampler decoded
/// them and egui showed the linear values as if encoded (the background,
/// (60, 63, 69) in the viewport, showed as (12, 13, 16)).
const TARGET: TargetFormat = TargetFormat { color: wgpu::TextureFormat::Rgba8Unorm, depth: DEPTH_FORMAT, samples: 1 };

struct Thumbnail {
    texture: wgpu::Texture,
    id: egui::TextureId,
    /// Drawn for the current library.
    fresh: bool,
}

/// The thumbnails egui can show, by key (a subgraph's id, an asset's
/// thumbnail key, a variant's key).
pub type TextureIds = HashMap<String, egui::TextureId>;

/// The textures, keyed by subgraph id.
#[derive(Default)]
pub struct Thumbnails {
    renderer: Option<Renderer>,
    depth: Option<wgpu::TextureView>,
    thumbnails: HashMap<String, Thumbnail>,
    /// The library and settings the thumbnails are drawn for, and its revision.
    drawn_for: Option<(Vec<Subgraph>, Settings)>,
    library_revision: u64,
    /// The document revision last looked at, and when it changed.
    seen: Option<(u64, f64)>,
    last_job_ms: f64,
    /// The subgraph being evaluated.
    in_flight: Option<String>,
    /// Draws so far (the renderer's upload revision).
    draws: u64,
    /// The geometry each mesh thumbnail was drawn from (its address), by key.
    meshes_drawn: HashMap<String, usize>,
    /// Some thumbnail still waits to be drawn (the app wakes up for it).
    pub pending: bool,
}

impl Thumbnails {
    /// The next thumbnail to evaluate, once the library has settled: one
    /// subgraph whose thumbnail is missing or stale.
    pub fn next_job(&mut self, doc: &Document, revision: u64, now_ms: f64) -> Option<Job> {
        if self.seen.is_none_or(|(r, _)| r != revision) {
            self.seen = Some((revision, now_ms));
            let library = (doc.subgraphs.clone(), doc.settings.clone());
            if self.drawn_for.as_ref() != Some(&library) {
                self.thumbnails.values_mut().for_each(|t| t.fresh = false);
                self.drawn_for = Some(library);
                self.library_revision += 1;
            }
        }
        let stale = |t: &Self, s: &Subgraph| t.thumbnails.get(&s.id).is_none_or(|t| !t.fresh);
        self.pending = doc.subgraphs.iter().take(MAX_THUMBNAILS).any(|s| stale(self, s));
        let settled = self.seen.is_some_and(|(_, since)| now_ms - since >= SETTLE_MS) || self.thumbnails.is_empty();
        if !settled || now_ms - self.last_job_ms < SETTLE_MS || self.in_flight.is_some() {
            return None;
        }
        let subgraph = doc.subgraphs.iter().take(MAX_THUMBNAILS).find(|s| stale(self, s))?.id.clone();
        self.last_job_ms = now_ms;
        self.in_flight = Some(subgraph.clone());
        let limits = Limits { max_instances: Some(BUDGET), deadline_ms: DEADLINE_MS };
        let document = one_instance(doc, &subgraph);
        Some(Job { purpose: Purpose::Thumbnail { subgraph, revision: self.library_revision }, document, limits })
    }

    /// Draws the thumbnail of `subgraph` from its evaluation (the background
    /// only, when it does not evaluate); `meshes` are the document's.
    pub fn draw(
        &mut self,
        render_state: &egui_wgpu::RenderState,
        subgraph: &str,
        revision: u64,
        outcome: Outcome,
        meshes: &[std::sync::Arc<greeble::MeshAsset>],
    ) {
        self.in_flight = None;
        let (instances, materials) = outcome.evaluated.map_or_else(Default::default, |e| {
            (e.evaluation.instances, Materials { table: e.materials, of_meshes: e.mesh_materials })
        });
        // An answer for an older library is drawn, and drawn again later.
        let fresh = revision == self.library_revision;
        self.render(render_state, subgraph, &instances, meshes, &materials, fresh);
    }

    /// Draws a variant of the gallery from its evaluation, under `key`.
    pub fn draw_variant(
        &mut self,
        render_state: &egui_wgpu::RenderState,
        key: &str,
        snapshot: &crate::editor::Snapshot,
    ) {
        self.render(render_state, key, &snapshot.evaluation.instances, &snapshot.meshes, &snapshot.materials, true);
    }

    /// Frees the thumbnails under `keys` (a gallery generation that went).
    pub fn forget(&mut self, render_state: &egui_wgpu::RenderState, keys: &[String]) {
        for key in keys {
            if let Some(t) = self.thumbnails.remove(key) {
                render_state.renderer.write().free_texture(&t.id);
            }
        }
    }

    /// Draws one mesh alone into the thumbnail under `key`.
    fn draw_mesh(
        &mut self,
        render_state: &egui_wgpu::RenderState,
        key: &str,
        mesh: &std::sync::Arc<greeble::MeshAsset>,
        own: greeble::Material,
    ) {
        let shape = greeble::Shape::Mesh(greeble::MeshId(0));
        let batch = greeble::ShapeBatch::from_parts(
            vec![glam::Mat4::IDENTITY],
            vec![greeble::InstanceInfo { origin: 0, depth: 0, material: 0 }],
            vec![0],
        );
        let mut batches = vec![greeble::ShapeBatch::default(); shape.slot() + 1];
        if let Some(batch) = batch {
            batches[shape.slot()] = batch;
        }
        let instances = greeble::Instances::from_batches(batches);
        let materials = Materials { table: Vec::new(), of_meshes: vec![own] };
        self.render(render_state, key, &instances, std::slice::from_ref(mesh), &materials, true);
        self.meshes_drawn.insert(key.to_owned(), std::sync::Arc::as_ptr(mesh) as usize);
    }

    fn render(
        &mut self,
        render_state: &egui_wgpu::RenderState,
        key: &str,
        instances: &greeble::Instances,
        meshes: &[std::sync::Arc<greeble::MeshAsset>],
        materials: &Materials,
        fresh: bool,
    ) {
        let (device, queue) = (&render_state.device, &render_state.queue);
        let renderer = self.renderer.get_or_insert_with(|| Renderer::new(device, TARGET));
        let depth = self.depth.get_or_insert_with(|| texture(device, TARGET.depth).create_view(&Default::default()));
        let thumbnail = self.thumbnails.entry(key.to_owned()).or_insert_with(|| {
            let texture = texture(device, TARGET.color);
            let id = render_state.renderer.write().register_native_texture(
                device,
                &texture.create_view(&Default::default()),
                wgpu::FilterMode::Linear,
            );
            Thumbnail { texture, id, fresh: false }
        });
        thumbnail.fresh = fresh;
        self.draws += 1;
        renderer.set_meshes(device, meshes);
        renderer.set_materials(queue, &materials.table, &materials.of_meshes);
        if let Err(e) = renderer.update_instances(device, queue, instances, self.draws) {
            log::warn!("the thumbnail of {key} cannot be drawn: {e}");
            return;
        }
        let mut camera = OrbitCamera::default();
        if let Some(bounds) = instances.bounds() {
            camera.frame(&bounds, 1.0);
        }
        renderer.prepare(queue, &camera, [SIZE, SIZE], &ViewStyle { grid: false, ..ViewStyle::default() });
        let mut encoder = device.create_command_encoder(&Default::default());
        renderer.paint_cleared(&mut encoder, &thumbnail.texture.create_view(&Default::default()), None, depth);
        queue.submit([encoder.finish()]);
    }

    /// The thumbnail of each subgraph of `doc` that has one; frees those of
    /// subgraphs that are gone (or past the first [`MAX_THUMBNAILS`]).
    pub fn textures(&mut self, render_state: &egui_wgpu::RenderState, doc: &Document) -> TextureIds {
        let assets = &doc.assets[..doc.assets.len().min(MAX_THUMBNAILS)];
        let kept: std::collections::HashSet<String> = doc
            .subgraphs
            .iter()
            .take(MAX_THUMBNAILS)
            .map(|s| s.id.clone())
            .chain(assets.iter().map(|a| crate::library::asset_thumbnail_key(&a.id)))
            .collect();
        let keep = |key: &str| key.starts_with(VARIANT_KEY) || kept.contains(key);
        let gone: Vec<String> = self.thumbnails.keys().filter(|key| !keep(key)).cloned().collect();
        for key in gone {
            self.meshes_drawn.remove(&key);
            if let Some(t) = self.thumbnails.remove(&key) {
                render_state.renderer.write().free_texture(&t.id);
            }
        }
        for asset in assets {
            let key = crate::library::asset_thumbnail_key(&asset.id);
            if self.meshes_drawn.get(&key) != Some(&(std::sync::Arc::as_ptr(asset.mesh()) as usize)) {
                self.draw_mesh(render_state, &key, asset.mesh(), asset.own_material());
            }
        }
        self.thumbnails.iter().map(|(id, t)| (id.clone(), t.id)).collect()
    }
}

fn texture(device: &wgpu::Device, format: wgpu::TextureFormat) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some("greeble thumbnail"),
        size: wgpu::Extent3d { width: SIZE, height: SIZE, depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    })
}

/// A document holding one instance of `subgraph` on the world, with the
/// subgraphs of `doc`'s library that it needs (not the whole library: a
/// job is sent to the worker as JSON) and `doc`'s settings (its budget
/// capped for a thumbnail).
pub fn one_instance(doc: &Document, subgraph: &str) -> Document {
    let mut scene = Document::new("thumbnail");
    let kind = NodeKind::Instance(InstanceNode { subgraph: subgraph.to_owned(), params: Default::default() });
    let instance = Node::new("thumbnail", kind);
    let needed = greeble_graph::refactor::subgraphs_instanced_by(doc, std::slice::from_ref(&instance));
    scene.subgraphs = doc.subgraphs.iter().filter(|s| needed.contains(s.id.as_str())).cloned().collect();
    scene.settings = Settings { budget: doc.settings.budget.min(BUDGET), ..doc.settings.clone() };
    scene.graph.nodes.push(instance);
    scene.graph.wires.push(Wire::new("root", "thumbnail"));
    scene
}

//! Thumbnails of the library's subgraphs, drawn by the viewport's renderer
//! (greeble-render) into small textures that egui shows as images.
//!
//! A subgraph's thumbnail is one instance of it, with its parameters at
//! their defaults, on the world, framed from the viewport's default angle.
//! Thumbnails are redrawn when the library or the settings change, once
//! they have stayed unchanged for a moment (dragging a default does not
//! redraw every frame), and one at a time, so a large library never stalls
//! the UI.

use std::collections::HashMap;

use eframe::egui;
use eframe::egui_wgpu;
use greeble_graph::{Document, InstanceNode, Node, NodeKind, Settings, Subgraph, Wire};
use greeble_render::{OrbitCamera, Renderer, TargetFormat, ViewStyle};

/// The library must stay unchanged this long before thumbnails are redrawn,
/// and redraws are this far apart.
const SETTLE_MS: f64 = 300.0;

/// Thumbnail size in pixels.
pub const SIZE: u32 = 96;
/// A thumbnail shows at most this many instances.
const BUDGET: u64 = 50_000;
const COLOR: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
const DEPTH: wgpu::TextureFormat = wgpu::TextureFormat::Depth24Plus;

struct Thumbnail {
    texture: wgpu::Texture,
    id: egui::TextureId,
    /// Drawn for the current library.
    fresh: bool,
}

/// The textures, keyed by subgraph id.
#[derive(Default)]
pub struct Thumbnails {
    renderer: Option<Renderer>,
    depth: Option<wgpu::TextureView>,
    thumbnails: HashMap<String, Thumbnail>,
    /// The library and settings the thumbnails were drawn for.
    drawn_for: Option<(Vec<Subgraph>, Settings)>,
    /// The document revision last looked at, and when it changed.
    seen: Option<(u64, f64)>,
    last_draw_ms: f64,
    /// Some thumbnail still waits to be drawn (the app wakes up for it).
    pub pending: bool,
}

impl Thumbnails {
    /// The thumbnail of each subgraph of `doc` (at `revision`) that has one;
    /// draws at most one, once the library has settled.
    pub fn update(
        &mut self,
        render_state: &egui_wgpu::RenderState,
        doc: &Document,
        revision: u64,
        now_ms: f64,
    ) -> HashMap<String, egui::TextureId> {
        if self.seen.is_none_or(|(r, _)| r != revision) {
            self.seen = Some((revision, now_ms));
            let library = (doc.subgraphs.clone(), doc.settings.clone());
            if self.drawn_for.as_ref() != Some(&library) {
                self.thumbnails.values_mut().for_each(|t| t.fresh = false);
                self.drawn_for = Some(library);
            }
        }
        let settled = self.seen.is_some_and(|(_, since)| now_ms - since >= SETTLE_MS) || self.thumbnails.is_empty();
        if settled
            && now_ms - self.last_draw_ms >= SETTLE_MS
            && let Some(stale) = doc.subgraphs.iter().find(|s| self.thumbnails.get(&s.id).is_none_or(|t| !t.fresh))
        {
            let id = stale.id.clone();
            self.draw(render_state, doc, &id);
            self.last_draw_ms = now_ms;
        }
        self.pending = doc.subgraphs.iter().any(|s| self.thumbnails.get(&s.id).is_none_or(|t| !t.fresh));
        let gone: Vec<String> = self.thumbnails.keys().filter(|id| doc.subgraph(id).is_none()).cloned().collect();
        for id in gone {
            if let Some(t) = self.thumbnails.remove(&id) {
                render_state.renderer.write().free_texture(&t.id);
            }
        }
        self.thumbnails.iter().map(|(id, t)| (id.clone(), t.id)).collect()
    }

    fn draw(&mut self, render_state: &egui_wgpu::RenderState, doc: &Document, subgraph: &str) {
        let (device, queue) = (&render_state.device, &render_state.queue);
        let renderer = self
            .renderer
            .get_or_insert_with(|| Renderer::new(device, TargetFormat { color: COLOR, depth: DEPTH, samples: 1 }));
        let depth = self.depth.get_or_insert_with(|| texture(device, DEPTH).create_view(&Default::default()));
        let thumbnail = self.thumbnails.entry(subgraph.to_owned()).or_insert_with(|| {
            let texture = texture(device, COLOR);
            let id = render_state.renderer.write().register_native_texture(
                device,
                &texture.create_view(&Default::default()),
                wgpu::FilterMode::Linear,
            );
            Thumbnail { texture, id, fresh: false }
        });
        thumbnail.fresh = true;
        // One that does not compile shows the background only.
        let instances = one_instance(doc, subgraph).unwrap_or_default();
        renderer.update_instances(device, queue, &instances);
        let mut camera = OrbitCamera::default();
        if let Some(bounds) = instances.bounds() {
            camera.frame(&bounds, 1.0);
        }
        renderer.prepare(queue, &camera, [SIZE, SIZE], &ViewStyle { grid: false, ..ViewStyle::default() });
        let mut encoder = device.create_command_encoder(&Default::default());
        renderer.paint_cleared(&mut encoder, &thumbnail.texture.create_view(&Default::default()), None, depth);
        queue.submit([encoder.finish()]);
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

/// The instances of one instance of `subgraph` on the world (none when it does not compile).
pub fn one_instance(doc: &Document, subgraph: &str) -> Option<greeble::Instances> {
    let mut scene = Document::new("thumbnail");
    scene.subgraphs = doc.subgraphs.clone();
    scene.settings = Settings { budget: doc.settings.budget.min(BUDGET), ..doc.settings.clone() };
    let kind = NodeKind::Instance(InstanceNode { subgraph: subgraph.to_owned(), params: Default::default() });
    scene.graph.nodes.push(Node::new("thumbnail", kind));
    scene.graph.wires.push(Wire::new("root", "thumbnail"));
    Some(scene.compile().ok()?.evaluate().instances)
}

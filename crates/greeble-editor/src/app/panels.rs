//! The app's areas: the banner, the side panel (properties, library,
//! problems), the graph panel (with the breadcrumb back from a subgraph)
//! and the viewport panel (with its notices and picking).

use eframe::egui::{self, Ui};

use super::App;
use crate::notices::Level;
use crate::{library, properties, viewport};

impl App {
    /// The floating notice of what autosave restored (the layout does not jump).
    pub(super) fn banner(&mut self, ctx: &egui::Context) {
        let Some(banner) = self.banner.clone() else { return };
        egui::Area::new(egui::Id::new("banner")).anchor(egui::Align2::CENTER_TOP, egui::vec2(0.0, 30.0)).show(
            ctx,
            |ui| {
                egui::Frame::popup(ui.style()).show(ui, |ui| {
                    ui.horizontal(|ui| {
                        ui.label(egui::RichText::new(banner).color(egui::Color32::from_rgb(140, 200, 255)));
                        if ui.small_button("dismiss").clicked() {
                            self.banner = None;
                        }
                    });
                });
            },
        );
    }

    pub(super) fn side_panel(&mut self, ui: &mut Ui, thumbnails: &crate::thumbnails::TextureIds) {
        egui::ScrollArea::vertical().show(ui, |ui| {
            properties::show(ui, &mut self.editor);
            ui.separator();
            egui::CollapsingHeader::new(egui::RichText::new("Library").strong())
                .default_open(true)
                .show(ui, |ui| library::show(ui, &mut self.editor, thumbnails));
            ui.separator();
            self.problems_list(ui);
        });
    }

    /// Every problem; a click selects and frames its node.
    fn problems_list(&mut self, ui: &mut Ui) {
        /// More would only slow the panel; the status counts them all.
        const SHOWN: usize = 200;
        ui.strong("Problems");
        let problems = self.editor.problems();
        let not_drawn = self.viewport.shown().error;
        if let Some(error) = &not_drawn {
            ui.colored_label(
                egui::Color32::from_rgb(230, 90, 80),
                format!("error: the viewport cannot draw this result: {error}"),
            );
        }
        if problems.is_empty() && not_drawn.is_none() {
            ui.weak("none");
        }
        let mut clicked = None;
        for p in problems.iter().take(SHOWN) {
            let colour =
                if p.is_error() { egui::Color32::from_rgb(230, 90, 80) } else { egui::Color32::from_rgb(230, 180, 70) };
            let label = egui::Label::new(egui::RichText::new(p.to_string()).color(colour)).sense(egui::Sense::click());
            if ui.add(label).on_hover_text("select and frame the node").clicked() {
                clicked = p.node.clone();
            }
        }
        if problems.len() > SHOWN {
            ui.weak(format!("…and {} more", problems.len() - SHOWN));
        }
        if let Some(node) = clicked {
            self.editor.enter(node.subgraph.clone());
            self.editor.selection_mut().select_only(&node.node);
            self.graph.frame_node = Some(node.node);
        }
    }

    pub(super) fn graph_panel(&mut self, ui: &mut Ui) {
        if let Some(scope) = self.editor.scope().map(str::to_owned) {
            // The breadcrumb back from a subgraph opened in place.
            ui.horizontal(|ui| {
                if ui.link("Main graph").clicked() {
                    self.editor.enter(None);
                }
                let name = self.editor.document().subgraph(&scope).map_or(scope.clone(), |s| s.name.clone());
                ui.label(format!("› {name} (subgraph: every instance changes)"));
            });
        }
        crate::layout::record(ui.ctx(), "graph", ui.available_rect_before_wrap());
        self.graph.show(ui, &mut self.editor);
    }

    pub(super) fn viewport_panel(&mut self, ui: &mut Ui) {
        if !self.has_renderer {
            ui.centered_and_justified(|ui| {
                ui.label("No GPU renderer is available in this browser (neither WebGPU nor WebGL2).")
            });
            return;
        }
        // The node under the pointer in the node editor, else the active one.
        let highlighted = self.graph.hovered().or(self.editor.selection().active()).map(str::to_owned);
        self.viewport.highlight = highlighted.and_then(|id| self.editor.origin_of(&id));
        // A selected detail shows where it stands: its points, normals and `up`.
        self.viewport.marked = self.editor.selection().active().and_then(|id| {
            let greeble_graph::NodeKind::Detail(detail) = &self.editor.graph().node(id)?.kind else { return None };
            let [x, y, z] = detail.up.components().map(greeble_graph::Num::as_const);
            // An `up` read from values differs per placement: +Y stands for it.
            let up = x.zip(y).zip(z).map_or(glam::Vec3::Y, |((x, y), z)| glam::vec3(x as f32, y as f32, z as f32));
            Some(crate::markers::Marked { origin: self.editor.origin_of(id)?, up })
        });
        // A variant hovered in the gallery shows instead of the document.
        let snapshot = self.gallery.preview().or(self.editor.snapshot()).cloned();
        let viewport_rect = ui.available_rect_before_wrap();
        crate::layout::record(ui.ctx(), "viewport", viewport_rect);
        let picks = self.viewport.show(ui, snapshot.as_ref());
        egui::Area::new(egui::Id::new("limits-notice"))
            .fixed_pos(viewport_rect.min + egui::vec2(8.0, 8.0))
            .show(ui.ctx(), |ui| viewport::limits_notice(ui, &mut self.editor));
        if let Some(reason) = self.editor.stale_reason() {
            viewport::stale_notice(ui.ctx(), viewport_rect, &reason);
        }
        if self.viewport.style.colors == greeble_render::ColorScheme::Depth {
            viewport::depth_legend(ui.ctx(), viewport_rect);
        }
        if let Some(origin) = picks.clicked {
            self.select_origin(origin);
        }
        self.hover = picks.hovered.and_then(|o| self.origin_name(o));
        if let Some(name) = &self.hover {
            egui::Tooltip::always_open(
                ui.ctx().clone(),
                ui.layer_id(),
                egui::Id::new("pick-hover"),
                egui::PopupAnchor::Pointer,
            )
            .show(|ui| ui.label(name));
        }
    }

    /// Selects the node that made a picked instance (opening its subgraph when it is inside one).
    fn select_origin(&mut self, origin: Option<u32>) {
        let Some(node) = origin.and_then(|o| self.editor.snapshot()?.origins.get(o as usize).cloned()) else {
            self.editor.selection_mut().clear();
            return;
        };
        self.editor.enter(node.subgraph.clone());
        self.editor.selection_mut().select_only(&node.node);
        self.graph.frame_node = Some(node.node.clone());
        let graph = self.editor.graph();
        let index = greeble_graph::index::GraphIndex::new(graph);
        let path: Vec<String> = graph
            .path_to(&node.node)
            .iter()
            .map(|id| index.node_by_id(id).map_or(id.clone(), |n| n.label().to_owned()))
            .collect();
        self.editor.notify(Level::Info, format!("picked {}", path.join(" › ")));
    }

    /// The name of the node behind an instance origin, for the hover label.
    fn origin_name(&self, origin: u32) -> Option<String> {
        let node = self.editor.snapshot()?.origins.get(origin as usize)?;
        let label = self.editor.document().label_of(node).to_owned();
        Some(match &node.subgraph {
            Some(s) => format!("{label} (in {s})"),
            None => label,
        })
    }
}

//! The Variations window (Edit › Variations…): the strengths and pins (the
//! selected nodes, or single numbers of the active one) of the next generation, the gallery of the generation shown (thumbnails as
//! they arrive), the way to earlier generations, and what a variant offers:
//! hover to preview it in the viewport, click to adopt it (one undo step),
//! "More like this" to breed from it, marks to cross several.

use eframe::egui::{self, Ui};

use super::App;
use crate::gallery::{Slot, quality_of};
use crate::layout;
use crate::notices::Level;

/// How large a variant's thumbnail is shown (points).
const TILE: f32 = 96.0;

/// How a variant is kept without adopting it.
enum Keep {
    File,
    Link,
}

impl App {
    /// Starts a generation from the document as it is now.
    pub(super) fn vary_document(&mut self) {
        let Some(snapshot) = self.editor.snapshot() else {
            self.editor.notify(Level::Warning, "The document has not evaluated yet: vary it once it shows.");
            return;
        };
        let document = self.editor.document().clone();
        let quality = quality_of(&document, snapshot);
        self.start_generation(vec![(document, quality)], "the document".into());
    }

    fn start_generation(
        &mut self,
        parents: Vec<(greeble_graph::Document, greeble_graph::variations::Quality)>,
        origin: String,
    ) {
        self.gallery.settings.scope = self.editor.scope().map(str::to_owned);
        let now = crate::files::now_ms();
        match self.gallery.start(parents, origin, now) {
            Ok(gone) => {
                if let Some(render_state) = &self.render_state {
                    self.thumbnails.forget(render_state, &gone);
                }
                // The first candidate goes to the worker now, not a frame later.
                let ctx = self.repaint.clone();
                self.start_next_job(&ctx, now);
            }
            Err(e) => self.editor.notify(Level::Error, format!("Cannot make variations: {e}")),
        }
    }

    /// The window, while it is open.
    pub(super) fn variations_window(&mut self, ctx: &egui::Context, textures: &crate::thumbnails::TextureIds) {
        // The viewport previews what this frame finds under the pointer, if anything.
        self.gallery.hovered = None;
        if !self.show_variations {
            return;
        }
        let mut open = true;
        egui::Window::new("Variations")
            .id(egui::Id::new("variations"))
            .open(&mut open)
            .default_width(4.0 * (TILE + 12.0))
            .show(ctx, |ui| {
                self.variation_settings(ui);
                ui.separator();
                self.generation_bar(ui);
                self.variant_grid(ui, textures);
            });
        self.show_variations = open;
        if self.gallery.running() {
            ctx.request_repaint_after(std::time::Duration::from_millis(100));
        }
    }

    fn variation_settings(&mut self, ui: &mut Ui) {
        let settings = &mut self.gallery.settings;
        egui::Grid::new("variation-settings").num_columns(4).show(ui, |ui| {
            ui.label("variants").on_hover_text("how many variants a generation makes");
            ui.add(egui::DragValue::new(&mut settings.count).range(1..=48));
            ui.label("seed")
                .on_hover_text("the next generation's seed: the same seed and settings give the same variants");
            ui.add(egui::DragValue::new(&mut settings.seed));
            ui.end_row();
            ui.label("re-seed").on_hover_text("the chance that a variant gets a new document seed (new random picks)");
            ui.add(egui::Slider::new(&mut settings.reseed, 0.0..=1.0));
            ui.label("jitter").on_hover_text("the chance that each number moves, and how far (up to ±50%)");
            ui.add(egui::Slider::new(&mut settings.jitter, 0.0..=1.0));
            ui.end_row();
            ui.label("structure").on_hover_text(
                "the chance of swapping shapes and selections, and of duplicating, removing or swapping branches",
            );
            ui.add(egui::Slider::new(&mut settings.structure, 0.0..=1.0));
            ui.end_row();
        });
        ui.horizontal(|ui| {
            let selected = self.editor.selection().nodes().to_vec();
            let pins = &mut self.gallery.settings.pins;
            let pin = ui.add_enabled(!selected.is_empty(), egui::Button::new("Pin the selected nodes"));
            if pin.on_hover_text("pinned nodes never change in a variant: their kind, numbers and wire in").clicked() {
                pins.nodes.extend(selected);
            }
            // One number of the active node.
            let active = self.editor.selection().active().and_then(|id| self.editor.graph().node(id)).cloned();
            if let Some(mut node) = active {
                let labels: Vec<String> = node.kind.numbers_mut().into_iter().map(|(label, _)| label).collect();
                let combo = egui::ComboBox::from_id_salt("pin-a-number").selected_text("Pin a number of it");
                combo.show_ui(ui, |ui| {
                    for label in labels {
                        let key = (node.id.clone(), label.clone());
                        let mut pinned = pins.numbers.contains(&key);
                        if ui.checkbox(&mut pinned, &label).changed() {
                            if pinned {
                                pins.numbers.insert(key);
                            } else {
                                pins.numbers.remove(&key);
                            }
                        }
                    }
                });
            }
            let pinned = pins.nodes.len() + pins.numbers.len();
            if pinned > 0 {
                let names: Vec<String> = pins
                    .nodes
                    .iter()
                    .cloned()
                    .chain(pins.numbers.iter().map(|(node, label)| format!("{node} {label}")))
                    .collect();
                ui.weak(format!("{pinned} pinned")).on_hover_text(names.join("\n"));
                if ui.small_button("clear").clicked() {
                    pins.nodes.clear();
                    pins.numbers.clear();
                }
            }
        });
        // Candidates are evaluated within what the editor holds: past it,
        // some the command keeps are cut here, and the variants differ.
        let (budget, allowance) = (self.editor.document().settings.budget, self.editor.allowance());
        if budget > allowance {
            ui.colored_label(
                egui::Color32::from_rgb(230, 180, 70),
                format!(
                    "The budget ({budget} instances) is over what the editor evaluates ({allowance}): variants that \
                     make more are passed over, so they may differ from `greeble variations`."
                ),
            );
            if ui.button(format!("Evaluate up to {budget} instances")).clicked() {
                crate::viewport::raise_budget(&mut self.editor, budget);
            }
        }
        ui.horizontal(|ui| {
            let generate = ui.button("Generate from the document");
            layout::record(ui.ctx(), "variations/generate", generate.rect);
            if generate.on_hover_text("variants of the document as it is now").clicked() {
                self.vary_document();
            }
            let marked = self.gallery.marked.len();
            let cross = ui.add_enabled(marked >= 2, egui::Button::new(format!("Cross the marked ({marked})")));
            if cross
                .on_hover_text("variants made by grafting branches of the marked variants into each other")
                .clicked()
            {
                let parents = self.gallery.marked_parents();
                self.gallery.marked.clear();
                self.start_generation(parents, format!("{marked} marked crossed"));
            }
            if self.gallery.running() && ui.button("Stop").clicked() {
                self.gallery.stop();
            }
        });
    }

    /// Which generation is shown, and the way to earlier ones.
    fn generation_bar(&mut self, ui: &mut Ui) {
        let count = self.gallery.generations.len();
        let Some(generation) = self.gallery.generations.get(self.gallery.shown) else {
            ui.weak("No variations yet: generate some from the document.");
            return;
        };
        let made = generation.made();
        let text = format!(
            "generation {} of {count}, from {}: {made} of {} made",
            self.gallery.shown + 1,
            generation.origin,
            generation.slots.len()
        );
        ui.horizontal(|ui| {
            if ui.add_enabled(self.gallery.shown > 0, egui::Button::new("◀")).clicked() {
                self.gallery.shown -= 1;
            }
            if ui.add_enabled(self.gallery.shown + 1 < count, egui::Button::new("▶")).clicked() {
                self.gallery.shown += 1;
            }
            let label = ui.label(text);
            layout::record(ui.ctx(), "variations/generation", label.rect);
        });
    }

    fn variant_grid(&mut self, ui: &mut Ui, textures: &crate::thumbnails::TextureIds) {
        let g = self.gallery.shown;
        let Some(generation) = self.gallery.generations.get(g) else { return };
        let mut adopt = None;
        let mut breed = None;
        let mut mark = None;
        let mut keep = None;
        let mut hovered = None;
        ui.horizontal_wrapped(|ui| {
            for (k, slot) in generation.slots.iter().enumerate() {
                let (rect, response) = ui.allocate_exact_size(egui::vec2(TILE, TILE + 16.0), egui::Sense::click());
                layout::record(ui.ctx(), format!("variations/variant/{}", k + 1), rect);
                let image = egui::Rect::from_min_size(rect.min, egui::vec2(TILE, TILE));
                let painter = ui.painter();
                painter.rect_filled(image, 4.0, ui.visuals().extreme_bg_color);
                let caption = match slot {
                    Slot::Made(made) => {
                        if let Some(&texture) = textures.get(&made.key) {
                            let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
                            painter.image(texture, image, uv, egui::Color32::WHITE);
                        }
                        format!("{}", k + 1)
                    }
                    Slot::Waiting { .. } | Slot::Evaluating { .. } => format!("{} …", k + 1),
                    Slot::Stopped => format!("{} stopped", k + 1),
                };
                if self.gallery.is_marked(g, k) {
                    painter.rect_stroke(
                        image,
                        4.0,
                        egui::Stroke::new(2.0, egui::Color32::from_rgb(230, 150, 60)),
                        egui::StrokeKind::Inside,
                    );
                }
                painter.text(
                    egui::pos2(rect.center().x, rect.bottom() - 8.0),
                    egui::Align2::CENTER_CENTER,
                    caption,
                    egui::TextStyle::Small.resolve(ui.style()),
                    ui.visuals().text_color(),
                );
                let Slot::Made(made) = slot else { continue };
                if response.hovered() {
                    hovered = Some(k);
                }
                let response = response.on_hover_text(format!(
                    "{}\nclick: adopt it · right-click: more like this, mark for crossing",
                    made.changes.join("\n")
                ));
                if response.clicked() {
                    adopt = Some(k);
                }
                response.context_menu(|ui| {
                    if ui.button("More like this").clicked() {
                        breed = Some(k);
                        ui.close();
                    }
                    let marked = self.gallery.is_marked(g, k);
                    if ui.button(if marked { "Unmark" } else { "Mark for crossing" }).clicked() {
                        mark = Some(k);
                        ui.close();
                    }
                    if ui.button("Adopt").clicked() {
                        adopt = Some(k);
                        ui.close();
                    }
                    if ui.button("Save as a file").clicked() {
                        keep = Some((k, Keep::File));
                        ui.close();
                    }
                    if ui.button("Copy share link").clicked() {
                        keep = Some((k, Keep::Link));
                        ui.close();
                    }
                });
            }
        });
        self.gallery.hovered = hovered.map(|k| (g, k));
        if let Some(k) = mark {
            self.gallery.toggle_mark(g, k);
        }
        if let Some(k) = adopt
            && let Some(made) = self.gallery.made(g, k)
        {
            let document = made.document.clone();
            self.editor.replace(document, &format!("adopt variant {}", k + 1));
        }
        if let Some((k, how)) = keep
            && let Some(made) = self.gallery.made(g, k)
        {
            let document = made.document.clone();
            match how {
                Keep::Link => self.copy_share_link_of(ui.ctx(), &document),
                Keep::File => {
                    let name = format!("{}-variant-{}.json", crate::export::file_stem(&document.name), k + 1);
                    match crate::files::save(&name, "application/json", document.to_json().as_bytes()) {
                        Ok(message) => self.editor.notify(Level::Info, message),
                        Err(e) => self.editor.notify(Level::Error, e),
                    }
                }
            }
        }
        if let Some(k) = breed
            && let Some(made) = self.gallery.made(g, k)
        {
            let parent = (made.document.clone(), quality_of(&made.document, &made.snapshot));
            self.start_generation(vec![parent], format!("more like {}", k + 1));
        }
    }
}

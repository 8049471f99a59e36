//! The library panel: the document's subgraphs, each with its thumbnail
//! (drag it onto the node editor, or click it, to add an instance), buttons to add an instance, open it in
//! place and delete it, and its exposed parameters (rename, default,
//! reorder, remove, add).

use std::collections::HashMap;

use eframe::egui::{self, Ui};

use greeble_graph::Edit;

use crate::editor::Editor;

/// What a thumbnail carries while dragged: the subgraph's id.
pub struct LibraryDrag(pub String);

pub fn show(ui: &mut Ui, editor: &mut Editor, thumbnails: &HashMap<String, egui::TextureId>) {
    let subgraphs = editor.document().subgraphs.clone();
    if subgraphs.is_empty() {
        ui.weak("No subgraphs yet: select nodes and press Ctrl+G to group them, or import a library (File).");
        return;
    }
    for sub in subgraphs {
        let id = sub.id.clone();
        ui.push_id(&id, |ui| {
            ui.horizontal(|ui| {
                let mut add = false;
                if let Some(&texture) = thumbnails.get(&id) {
                    let size = egui::vec2(crate::thumbnails::SIZE as f32, crate::thumbnails::SIZE as f32) / 2.0;
                    let drag =
                        ui.dnd_drag_source(egui::Id::new(("library-drag", &id)), LibraryDrag(id.clone()), |ui| {
                            ui.add(egui::Image::new((texture, size)))
                        });
                    crate::layout::record(ui.ctx(), format!("library/{id}"), drag.response.rect);
                    add |= drag
                        .response
                        .on_hover_text("drag onto the node editor, or click, to add an instance")
                        .clicked();
                }
                // The name above the buttons, as wide as the panel, so long names show whole.
                ui.vertical(|ui| {
                    let mut name = sub.name.clone();
                    let field = egui::TextEdit::singleline(&mut name).desired_width(ui.available_width());
                    if ui.add(field).on_hover_text(&sub.name).changed() {
                        editor.apply_or_report(Edit::RenameSubgraph { id: id.clone(), name });
                    }
                    ui.horizontal(|ui| {
                        add |= ui.button("Add").on_hover_text("place an instance below the selected node").clicked();
                        if ui.button("Edit").on_hover_text("open it in the node editor").clicked() {
                            editor.enter(Some(id.clone()));
                        }
                        if ui.button("🗑").on_hover_text("delete (only when nothing instances it)").clicked() {
                            editor.apply_or_report(Edit::DeleteSubgraph(id.clone()));
                        }
                    });
                });
                if add {
                    let parent =
                        editor.selection().active().map(str::to_owned).filter(|s| editor.graph().node(s).is_some());
                    let position = parent
                        .as_ref()
                        .and_then(|p| editor.graph().node(p))
                        .map_or([0.0, 0.0], |p| [p.position[0] + 200.0, p.position[1] + 60.0]);
                    if let Some(node) = editor.instance_node(&id, position) {
                        editor.apply_or_report(Edit::AddNode { node, from: parent });
                    }
                }
            });
            let count = sub.params.len();
            for (i, param) in sub.params.iter().enumerate() {
                ui.horizontal(|ui| {
                    ui.add_space(12.0);
                    // Renames apply when the field is left, so a half-typed name never renames.
                    let key = ui.id().with(("rename", &param.name));
                    let mut text = ui.data_mut(|d| d.get_temp::<String>(key)).unwrap_or_else(|| param.name.clone());
                    let field = ui.add(egui::TextEdit::singleline(&mut text).desired_width(80.0));
                    if field.changed() {
                        ui.data_mut(|d| d.insert_temp(key, text.clone()));
                    }
                    if field.lost_focus() {
                        ui.data_mut(|d| d.remove::<String>(key));
                        if text != param.name {
                            editor.apply_or_report(Edit::RenameParam {
                                subgraph: id.clone(),
                                from: param.name.clone(),
                                to: text,
                            });
                        }
                    }
                    let mut default = param.default;
                    if ui.add(egui::DragValue::new(&mut default).speed(0.01)).on_hover_text("default").changed() {
                        editor.apply_or_report(Edit::SetParamDefault {
                            subgraph: id.clone(),
                            name: param.name.clone(),
                            default,
                        });
                    }
                    if ui.add_enabled(i > 0, egui::Button::new("⏶").small()).clicked() {
                        editor.apply_or_report(Edit::MoveParam {
                            subgraph: id.clone(),
                            name: param.name.clone(),
                            by: -1,
                        });
                    }
                    if ui.add_enabled(i + 1 < count, egui::Button::new("⏷").small()).clicked() {
                        editor.apply_or_report(Edit::MoveParam {
                            subgraph: id.clone(),
                            name: param.name.clone(),
                            by: 1,
                        });
                    }
                    if ui.small_button("🗑").on_hover_text("remove: its default takes its place").clicked() {
                        editor.apply_or_report(Edit::RemoveParam { subgraph: id.clone(), name: param.name.clone() });
                    }
                });
            }
            if ui.small_button("+ parameter").clicked() {
                // Of n + 1 names, at least one is not among n parameters.
                let name = (1..=sub.params.len() + 1)
                    .map(|i| format!("p{i}"))
                    .find(|n| sub.params.iter().all(|p| &p.name != n))
                    .unwrap_or_default();
                editor.apply_or_report(Edit::AddParam { subgraph: id.clone(), name, default: 0.0 });
            }
        });
        ui.separator();
    }
}

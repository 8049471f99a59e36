//! The library panel: the document's meshes (assets: thumbnail, name, size,
//! buttons to place one and to delete it, replacing it where it is used),
//! then its subgraphs, each with its thumbnail (drag it onto the node
//! editor, or click it, to add an instance), buttons to add an instance,
//! open it in place and delete it, and its exposed parameters (rename,
//! default, reorder, remove, add).

use eframe::egui::{self, Ui};

use greeble_graph::{Edit, ShapeRef};

use crate::editor::Editor;

/// What a thumbnail carries while dragged: the subgraph's id.
pub struct LibraryDrag(pub String);

/// The key of an asset's thumbnail (subgraphs use their ids).
pub fn asset_thumbnail_key(id: &str) -> String {
    format!("asset:{id}")
}

pub fn show(ui: &mut Ui, editor: &mut Editor, thumbnails: &crate::thumbnails::TextureIds) {
    assets(ui, editor, thumbnails);
    subgraphs(ui, editor, thumbnails);
}

/// How tall a library row is taken to be before it has been drawn (points).
const ROW_ESTIMATE: f32 = 56.0;

/// The document's meshes.
fn assets(ui: &mut Ui, editor: &mut Editor, thumbnails: &crate::thumbnails::TextureIds) {
    ui.strong("Meshes");
    let count = editor.document().assets.len();
    if count == 0 {
        ui.weak("No meshes yet: File > Import mesh, or drop a .glb, .gltf or .obj file onto the window.");
    }
    crate::rows::in_view(ui, "library-asset", count, ROW_ESTIMATE, |ui, k| {
        let Some(asset) = editor.document().assets.get(k).cloned() else { return };
        let asset = &asset;
        let id = asset.id.clone();
        ui.push_id(("asset", &id), |ui| {
            ui.horizontal(|ui| {
                if let Some(&texture) = thumbnails.get(&asset_thumbnail_key(&id)) {
                    let size = egui::vec2(crate::thumbnails::SIZE as f32, crate::thumbnails::SIZE as f32) / 2.0;
                    let image = ui.add(egui::Image::new((texture, size)));
                    crate::layout::record(ui.ctx(), format!("library/asset/{id}"), image.rect);
                }
                ui.vertical(|ui| {
                    let mut name = asset.name.clone();
                    let field = egui::TextEdit::singleline(&mut name)
                        .char_limit(greeble_graph::MAX_TEXT_CHARS)
                        .desired_width(ui.available_width());
                    let from = if asset.source.is_empty() { String::new() } else { format!(", from {}", asset.source) };
                    let field = ui.add(field).on_hover_text(format!("mesh `{id}`{from}"));
                    crate::layout::record(ui.ctx(), format!("library/asset/{id}/name"), field.rect);
                    if field.changed() {
                        editor.apply_or_report(Edit::RenameAsset { id: id.clone(), name });
                    }
                    ui.weak(format!("{} triangles{from}", asset.triangle_count()));
                    ui.horizontal(|ui| {
                        let add = ui.button("Add").on_hover_text("place it below the selected node, at its centre");
                        crate::layout::record(ui.ctx(), format!("library/asset/{id}/add"), add.rect);
                        if add.clicked() {
                            add_mesh_detail(editor, asset);
                        }
                        let users = editor.document().uses_of_asset(&id).count();
                        if users == 0 {
                            if ui.button("🗑").on_hover_text("delete (nothing places it)").clicked() {
                                editor.apply_or_report(Edit::RemoveAsset(id.clone()));
                            }
                        } else {
                            // In use: deleting means choosing what its details place instead.
                            ui.menu_button("🗑…", |ui| {
                                ui.label(format!("{users} detail(s) place it; replace it by:"));
                                let mut with: Vec<(String, ShapeRef)> = greeble::Shape::PRIMITIVES
                                    .into_iter()
                                    .map(|s| (s.name().to_owned(), ShapeRef::Primitive(s)))
                                    .collect();
                                with.extend(
                                    editor
                                        .document()
                                        .assets
                                        .iter()
                                        .filter(|a| a.id != id)
                                        .map(|a| (a.name.clone(), ShapeRef::Mesh(a.id.clone()))),
                                );
                                for (label, shape) in with {
                                    if ui.button(label).clicked() {
                                        editor.apply_or_report(Edit::ReplaceAsset { id: id.clone(), with: shape });
                                        ui.close();
                                    }
                                }
                            })
                            .response
                            .on_hover_text("delete: its details get another shape");
                        }
                    });
                });
            });
        });
    });
    ui.separator();
}

/// Adds a detail placing `asset` below the selected node (or the root).
fn add_mesh_detail(editor: &mut Editor, asset: &greeble_graph::Asset) {
    let parent = editor.selection().active().map(str::to_owned).filter(|s| editor.graph().node(s).is_some());
    let position = parent
        .as_ref()
        .and_then(|p| editor.graph().node(p))
        .map_or([0.0, 0.0], |p| [p.position[0] + 200.0, p.position[1] + 60.0]);
    let template = crate::templates::Template::mesh(asset);
    let id = editor.new_id(template.id_stem());
    let node = template.node(id, position);
    editor.apply_or_report(Edit::AddNode { node, from: parent, to: None });
}

/// The document's subgraphs.
fn subgraphs(ui: &mut Ui, editor: &mut Editor, thumbnails: &crate::thumbnails::TextureIds) {
    ui.strong("Subgraphs");
    let count = editor.document().subgraphs.len();
    if count == 0 {
        ui.weak("No subgraphs yet: select nodes and press Ctrl+G to group them, or import a library (File).");
        return;
    }
    crate::rows::in_view(ui, "library-subgraph", count, ROW_ESTIMATE, |ui, k| {
        let Some(sub) = editor.document().subgraphs.get(k).cloned() else { return };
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
                    let field = egui::TextEdit::singleline(&mut name)
                        .char_limit(greeble_graph::MAX_TEXT_CHARS)
                        .desired_width(ui.available_width());
                    let field = ui.add(field).on_hover_text(&sub.name);
                    crate::layout::record(ui.ctx(), format!("library/{id}/name"), field.rect);
                    if field.changed() {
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
                        editor.apply_or_report(Edit::AddNode { node, from: parent, to: None });
                    }
                }
            });
            let params = sub.params.len();
            for (i, param) in sub.params.iter().enumerate() {
                ui.horizontal(|ui| {
                    ui.add_space(12.0);
                    // Renames apply when the field is left, so a half-typed name never renames.
                    let key = ui.id().with(("rename", &param.name));
                    let mut text = ui.data_mut(|d| d.get_temp::<String>(key)).unwrap_or_else(|| param.name.clone());
                    let field = ui.add(
                        egui::TextEdit::singleline(&mut text)
                            .char_limit(greeble_graph::MAX_TEXT_CHARS)
                            .desired_width(80.0),
                    );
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
                    if ui.add_enabled(i + 1 < params, egui::Button::new("⏷").small()).clicked() {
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
    });
}

//! The properties panel: every parameter of the selected node, as drag
//! values, combo boxes and typed expressions (`0.2 * h`). Changes are
//! collected into one [`Edit::SetKind`] per frame.

use eframe::egui::{self, Ui};
use greeble::Face;
use greeble::Shape;
use greeble_graph::{Expr, NodeKind, Num, SelectionParam, ValueList, Vec3Param};

use crate::templates::selection_name;
use greeble_graph::Edit;

use crate::editor::Editor;

pub fn show(ui: &mut Ui, editor: &mut Editor) {
    let Some(id) = editor.selection().active().map(str::to_owned) else {
        ui.weak("Select a node to edit it.");
        return;
    };
    let Some(node) = editor.graph().node(&id).cloned() else {
        editor.selection_mut().clear();
        return;
    };
    ui.heading(node.label());
    ui.weak(format!("id: {id}"));
    let mut name = node.name.clone().unwrap_or_default();
    if ui
        .horizontal(|ui| {
            ui.label("name");
            ui.text_edit_singleline(&mut name).changed()
        })
        .inner
    {
        editor.apply_or_report(Edit::SetName { id: id.clone(), name: Some(name) });
    }
    let mut kind = node.kind.clone();
    let changed = match &mut kind {
        NodeKind::Detail(d) => {
            let mut changed = false;
            egui::ComboBox::from_label("shape").selected_text(d.shape.name()).show_ui(ui, |ui| {
                for s in Shape::ALL {
                    changed |= ui.selectable_value(&mut d.shape, s, s.name()).changed();
                }
            });
            changed |= selection_editor(ui, &id, &mut d.selection);
            changed |= vec3_editor(ui, &format!("{id}/scale"), "scale", &mut d.scale);
            changed |= vec3_editor(ui, &format!("{id}/size"), "size", &mut d.size);
            changed |= vec3_editor(ui, &format!("{id}/up"), "up", &mut d.up);
            ui.collapsing("variation (seeded)", |ui| {
                changed |= num_slider(ui, &format!("{id}/keep"), "keep", &mut d.variation.keep, 0.0..=1.0);
                changed |=
                    num_slider(ui, &format!("{id}/sj"), "scale jitter", &mut d.variation.scale_jitter, 0.0..=0.99);
                changed |= num_slider(
                    ui,
                    &format!("{id}/spin"),
                    "spin jitter",
                    &mut d.variation.spin_jitter,
                    0.0..=std::f64::consts::PI,
                );
            });
            changed
        }
        NodeKind::Values(v) => {
            let mut changed = ui
                .horizontal(|ui| {
                    ui.label("variable");
                    ui.text_edit_singleline(&mut v.variable).changed()
                })
                .inner;
            match &mut v.values {
                ValueList::List(list) => {
                    for (i, n) in list.iter_mut().enumerate() {
                        changed |= num_editor(ui, &format!("{id}/v{i}"), &format!("value {}", i + 1), n, 0.05);
                    }
                    ui.horizontal(|ui| {
                        if ui.button("+ value").clicked() {
                            list.push(list.last().cloned().unwrap_or(Num::Const(0.0)));
                            changed = true;
                        }
                        if list.len() > 1 && ui.button("- value").clicked() {
                            list.pop();
                            changed = true;
                        }
                    });
                }
                ValueList::Range(r) => {
                    changed |= num_editor(ui, &format!("{id}/from"), "from", &mut r.from, 0.05);
                    changed |= num_editor(ui, &format!("{id}/to"), "to", &mut r.to, 0.05);
                    changed |= num_editor(ui, &format!("{id}/count"), "count", &mut r.count, 1.0);
                }
            }
            changed
        }
        NodeKind::Random(r) => {
            let outgoing = editor.graph().children(&id).count();
            while r.weights.len() < outgoing {
                r.weights.push(Num::Const(1.0));
            }
            let mut changed = false;
            for (i, w) in r.weights.iter_mut().enumerate().take(outgoing) {
                changed |= num_editor(ui, &format!("{id}/w{i}"), &format!("weight {}", i + 1), w, 0.1);
            }
            changed
        }
        NodeKind::Instance(inst) => {
            let defaults: Vec<(String, f64)> = editor
                .document()
                .subgraph(&inst.subgraph)
                .map(|s| s.params.iter().map(|p| (p.name.clone(), p.default)).collect())
                .unwrap_or_default();
            ui.weak(format!("instance of {}", inst.subgraph));
            let recursive = greeble_graph::refactor::recurses(editor.document(), &inst.subgraph);
            if recursive {
                limits_editor(ui, editor);
            }
            let mut changed = false;
            for (name, default) in defaults {
                let mut value = inst.params.get(&name).cloned().unwrap_or(Num::Const(default));
                if num_editor(ui, &format!("{id}/p/{name}"), &name, &mut value, 0.01) {
                    inst.params.insert(name, value);
                    changed = true;
                }
            }
            changed
        }
        _ => {
            ui.weak("This node has no parameters.");
            false
        }
    };
    if changed {
        editor.apply_or_report(Edit::SetKind { id: id.clone(), kind });
    }
    let problems: Vec<String> = editor.problems_of(&id).map(|p| p.to_string()).collect();
    for p in problems {
        ui.colored_label(egui::Color32::from_rgb(230, 150, 70), p);
    }
}

/// The evaluation's depth limit and minimum size, shown on a recursive
/// subgraph's instance (where they decide when it stops). They are the
/// document's settings, so every recursion shares them.
fn limits_editor(ui: &mut Ui, editor: &mut Editor) {
    let mut settings = editor.document().settings.clone();
    ui.label("recursion stops at (document settings):");
    let mut changed = false;
    ui.horizontal(|ui| {
        ui.label("depth limit");
        changed |=
            ui.add(egui::DragValue::new(&mut settings.max_depth).range(1..=greeble::eval::MAX_DEPTH_LIMIT)).changed();
    });
    ui.horizontal(|ui| {
        ui.label("minimum size");
        changed |= ui.add(egui::DragValue::new(&mut settings.min_size).speed(0.001).range(0.0..=10.0)).changed();
    });
    if changed {
        editor.apply_or_report(Edit::SetSettings(settings));
    }
}

fn selection_editor(ui: &mut Ui, id: &str, selection: &mut SelectionParam) -> bool {
    let mut changed = false;
    let options: [(&str, SelectionParam); 13] = [
        ("centre", SelectionParam::Centre),
        ("face_right", SelectionParam::FaceRight),
        ("face_left", SelectionParam::FaceLeft),
        ("face_up", SelectionParam::FaceUp),
        ("face_down", SelectionParam::FaceDown),
        ("face_front", SelectionParam::FaceFront),
        ("face_back", SelectionParam::FaceBack),
        ("cube_faces", SelectionParam::CubeFaces { axes: "x".into() }),
        ("cylinder_loop", SelectionParam::CylinderLoop { n: Num::Const(6.0), h: Num::Const(0.0) }),
        ("sphere_loop", SelectionParam::SphereLoop { n: Num::Const(8.0), p: Num::Const(0.0) }),
        ("grid", SelectionParam::Grid { face: Face::Up, n: Num::Const(3.0), m: Num::Const(3.0) }),
        ("row", SelectionParam::Row { axis: greeble::Axis::X, n: Num::Const(5.0) }),
        ("scatter", SelectionParam::Scatter { n: Num::Const(10.0) }),
    ];
    egui::ComboBox::from_label("selection").selected_text(selection_name(selection)).show_ui(ui, |ui| {
        for (name, default) in options {
            if ui.selectable_label(selection_name(selection) == name, name).clicked()
                && selection_name(selection) != name
            {
                *selection = default;
                changed = true;
            }
        }
    });
    match selection {
        SelectionParam::CubeFaces { axes } => {
            changed |= ui
                .horizontal(|ui| {
                    ui.label("axes");
                    ui.text_edit_singleline(axes).changed()
                })
                .inner;
        }
        SelectionParam::CylinderLoop { n, h } => {
            changed |= num_editor(ui, &format!("{id}/n"), "n", n, 1.0);
            changed |= num_editor(ui, &format!("{id}/h"), "h", h, 0.02);
        }
        SelectionParam::SphereLoop { n, p } => {
            changed |= num_editor(ui, &format!("{id}/n"), "n", n, 1.0);
            changed |= num_editor(ui, &format!("{id}/p"), "p (rad)", p, 0.02);
        }
        SelectionParam::Grid { face, n, m } => {
            egui::ComboBox::from_label("face").selected_text(format!("{face:?}")).show_ui(ui, |ui| {
                for f in Face::ALL {
                    changed |= ui.selectable_value(face, f, format!("{f:?}")).changed();
                }
            });
            changed |= num_editor(ui, &format!("{id}/n"), "n", n, 1.0);
            changed |= num_editor(ui, &format!("{id}/m"), "m", m, 1.0);
        }
        SelectionParam::Row { axis, n } => {
            egui::ComboBox::from_label("axis").selected_text(format!("{axis:?}")).show_ui(ui, |ui| {
                for a in [greeble::Axis::X, greeble::Axis::Y, greeble::Axis::Z] {
                    changed |= ui.selectable_value(axis, a, format!("{a:?}")).changed();
                }
            });
            changed |= num_editor(ui, &format!("{id}/n"), "n", n, 1.0);
        }
        SelectionParam::Scatter { n } => changed |= num_editor(ui, &format!("{id}/n"), "n", n, 1.0),
        _ => {}
    }
    changed
}

fn vec3_editor(ui: &mut Ui, key: &str, label: &str, v: &mut Vec3Param) -> bool {
    let mut changed = false;
    ui.horizontal(|ui| {
        ui.label(label);
        let mut uniform = matches!(v, Vec3Param::Uniform(_));
        if ui.checkbox(&mut uniform, "uniform").changed() {
            *v = match v.clone() {
                Vec3Param::Uniform(n) => Vec3Param::PerAxis([n.clone(), n.clone(), n]),
                Vec3Param::PerAxis([x, _, _]) => Vec3Param::Uniform(x),
            };
            changed = true;
        }
    });
    match v {
        Vec3Param::Uniform(n) => changed |= num_editor(ui, &format!("{key}/u"), "  xyz", n, 0.01),
        Vec3Param::PerAxis([x, y, z]) => {
            changed |= num_editor(ui, &format!("{key}/x"), "  x", x, 0.01);
            changed |= num_editor(ui, &format!("{key}/y"), "  y", y, 0.01);
            changed |= num_editor(ui, &format!("{key}/z"), "  z", z, 0.01);
        }
    }
    changed
}

/// A number: a drag value, or (after clicking ƒ) a typed expression.
fn num_editor(ui: &mut Ui, key: &str, label: &str, n: &mut Num, speed: f64) -> bool {
    number(ui, key, label, n, Widget::Drag(speed))
}

/// A number between bounds (a share, an angle): a slider, or an expression.
fn num_slider(ui: &mut Ui, key: &str, label: &str, n: &mut Num, range: std::ops::RangeInclusive<f64>) -> bool {
    number(ui, key, label, n, Widget::Slider(range))
}

/// How a constant is edited.
enum Widget {
    Drag(f64),
    Slider(std::ops::RangeInclusive<f64>),
}

fn number(ui: &mut Ui, key: &str, label: &str, n: &mut Num, widget: Widget) -> bool {
    let mut replacement = None;
    let mut changed = false;
    let mut field = None;
    ui.horizontal(|ui| {
        ui.label(label);
        match n {
            Num::Const(v) => {
                let response = match widget {
                    Widget::Drag(speed) => ui.add(egui::DragValue::new(v).speed(speed)),
                    Widget::Slider(range) => ui.add(egui::Slider::new(v, range)),
                };
                changed |= response.changed();
                field = Some(response.rect);
                if ui.small_button("ƒ").on_hover_text("type an expression (e.g. 0.2 * h)").clicked() {
                    replacement = Expr::parse(&format!("{v}")).ok().map(Num::Expr);
                }
            }
            Num::Expr(e) => {
                let id = ui.id().with(key);
                let mut text = ui.data_mut(|d| d.get_temp::<String>(id)).unwrap_or_else(|| e.text().to_owned());
                let response = ui.add(egui::TextEdit::singleline(&mut text).desired_width(120.0));
                field = Some(response.rect);
                if response.changed() {
                    ui.data_mut(|d| d.insert_temp(id, text.clone()));
                }
                match Expr::parse(&text) {
                    Ok(expr) if expr.text() != e.text() => replacement = Some(Num::Expr(expr)),
                    Ok(_) => {}
                    Err(err) => {
                        ui.colored_label(egui::Color32::from_rgb(230, 80, 70), "✖").on_hover_text(err.to_string());
                    }
                }
                if ui.small_button("#").on_hover_text("back to a number").clicked() {
                    let value = e.eval(|_| None).unwrap_or(0.0);
                    ui.data_mut(|d| d.remove::<String>(id));
                    replacement = Some(Num::Const(if value.is_finite() { value } else { 0.0 }));
                }
            }
        }
    });
    // Named by the parameter's path without the node's id (`field/scale/u`).
    if let Some(rect) = field {
        let path = key.split_once('/').map_or(key, |(_, rest)| rest);
        crate::layout::record(ui.ctx(), format!("field/{path}"), rect);
    }
    if let Some(new) = replacement {
        *n = new;
        changed = true;
    }
    changed
}

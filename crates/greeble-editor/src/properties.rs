//! The properties panel: every parameter of the active node, as drag
//! values, sliders for bounded ones, combo boxes and typed expressions
//! (`0.2 * h`), each with a tooltip saying what it does in the paper's
//! terms; a detail's material (presets, colour pickers); and, for the root,
//! the document's settings. Changes are collected
//! into one edit per frame. A typed expression that does not read is kept
//! in its field and reported as a problem of its node until it is fixed.

use std::f64::consts::{FRAC_PI_2, PI};

use eframe::egui::{self, Ui};
use greeble::{Axis, Face, Shape};
use greeble_graph::{
    Bound, ColorParam, Edit, Expr, FacingParam, NodeKind, Num, SelectionParam, Settings, ShapeRef, Srgb, ValueList,
    Vec3Param,
};

use crate::editor::Editor;
use crate::templates::{selection_name, selections};

/// What each parameter does, in the paper's terms.
mod tips {
    pub const NAME: &str = "What the node is called in the editor, the viewport's hover and exports; its id stays.";
    pub const GRID_FACE: &str = "The face of the parent's unit box the grid's cells lie on.";
    pub const ROW_AXIS: &str = "The axis of the parent's unit box the points are spaced along, end to end.";
    pub const AXES: &str = "Distinct letters from xyz: for each, the + face then the - face of the parent's unit box.";
    pub const SHAPE: &str = "What is placed: a primitive or one of the document's meshes, unit-sized in its own frame (inside [-1, 1] on every axis; a mesh is fitted so that its largest half-extent is 1).";
    pub const SPACING: &str = "Points closer than this to an earlier one are drawn again (Poisson-disk), in the parent's unit frame; 0 allows any.";
    pub const FACING: &str = "Only where the parent's surface faces this way, within the largest angle.";
    pub const MAX_ANGLE: &str = "The largest angle, in radians, between a point's normal and the facing direction.";
    pub const MIN_AREA: &str = "Faces smaller than this (in the parent's unit frame) are left out.";
    pub const MIN_ANGLE: &str = "Only edges whose faces meet at more than this angle (radians); borders always count.";
    pub const ALONG_EDGE: &str =
        "Turn the detail's up along the edge (for pipes and trims) instead of onto its faces' normal.";
    pub const SELECTION: &str = "Where on its parent it is placed: the points (and their normals) this selection yields on the parent's unit frame.";
    pub const SCALE: &str = "Carried: multiplies into the frame every child inherits (the paper's g-scale).";
    pub const SIZE: &str = "The detail's own: stretches its mesh and spreads the points its children stand on, but no child inherits it (the paper's p-scale).";
    pub const UP: &str = "The direction in the detail's own frame that is turned onto the normal of the point it stands on (+X is the paper's \"fwd\").";
    pub const KEEP: &str = "The chance that each selected point is kept (seeded: lowering it only removes points).";
    pub const SCALE_JITTER: &str = "The carried scale is multiplied by a seeded factor in [1 - j, 1 + j].";
    pub const SPIN_JITTER: &str = "The detail is turned about the point's normal by a seeded angle in [-s, s] radians.";
    pub const COUNT: &str = "How many points (a whole number).";
    pub const HEIGHT: &str = "Height on the cylinder: -1 is the bottom rim, 1 the top.";
    pub const LATITUDE: &str = "Latitude on the sphere in radians: 0 is the equator, ±π/2 the poles.";
    pub const VALUE: &str =
        "What follows is placed once per value, which expressions below read by the variable's name.";
    pub const WEIGHT: &str = "How likely this wire's node is picked, relative to the others.";
    pub const SEED: &str = "Seeds every random decision: the same seed gives the same detail.";
    pub const DEPTH: &str = "Details are placed at most this many levels below the root (at most 256).";
    pub const MIN_SIZE: &str = "A placement smaller than this (its longest half-extent, in world units) is dropped with everything below it; 0 keeps all.";
    pub const BUDGET: &str = "Evaluation stops after this many instances and says it was truncated.";
    pub const HUE_JITTER: &str = "Each placement's material colour turns by a seeded part of this around the colour wheel (in turns; one of 8 variants). Needs a material colour.";
    pub const VALUE_JITTER: &str = "Each placement's material colour is darkened or lightened by a seeded factor in [1 - v, 1 + v] (one of 8 variants). Needs a material colour.";
    pub const COLOR: &str =
        "The base colour of its placements (sRGB, as pickers show it); unset: the mesh's own, or the shape colour.";
    pub const METALLIC: &str = "0 is paint, plastic or rubber; 1 is bare metal (glTF's metallic factor).";
    pub const ROUGHNESS: &str = "0 is a mirror, 1 a matte surface (glTF's roughness factor).";
    pub const EMISSIVE: &str = "Light the surface gives off (sRGB): vents, lamps, screens. Black gives none.";
}

/// A ready-made material (sRGB colours; an emissive of black emits nothing).
struct MaterialPreset {
    name: &'static str,
    color: [u8; 3],
    metallic: f64,
    roughness: f64,
    emissive: [u8; 3],
}

const fn preset(
    name: &'static str,
    color: [u8; 3],
    metallic: f64,
    roughness: f64,
    emissive: [u8; 3],
) -> MaterialPreset {
    MaterialPreset { name, color, metallic, roughness, emissive }
}

const MATERIAL_PRESETS: [MaterialPreset; 5] = [
    preset("steel", [0x8c, 0x92, 0x99], 1.0, 0.35, [0; 3]),
    preset("painted metal", [0xf2, 0xc5, 0x00], 0.3, 0.45, [0; 3]),
    preset("dark plate", [0x3a, 0x3f, 0x45], 0.8, 0.5, [0; 3]),
    preset("rubber", [0x1e, 0x1e, 0x1e], 0.0, 0.9, [0; 3]),
    preset("glow", [0x20, 0x20, 0x20], 0.0, 0.6, [0x40, 0xd0, 0xff]),
];

/// A node's material: presets, then each field, set or left to the mesh.
fn material_editor(ui: &mut Ui, fields: &mut Fields<'_>, m: &mut greeble_graph::MaterialParam) -> bool {
    let mut changed = false;
    ui.horizontal_wrapped(|ui| {
        for MaterialPreset { name, color, metallic, roughness, emissive } in MATERIAL_PRESETS {
            let response = ui.button(name).on_hover_text(format!("colour, metallic {metallic}, roughness {roughness}"));
            crate::layout::record(ui.ctx(), format!("material/{name}"), response.rect);
            if response.clicked() {
                *m = greeble_graph::MaterialParam {
                    color: Some(ColorParam::Hex(Srgb(color))),
                    metallic: Some(Num::Const(metallic)),
                    roughness: Some(Num::Const(roughness)),
                    emissive: (emissive != [0; 3]).then_some(ColorParam::Hex(Srgb(emissive))),
                };
                changed = true;
            }
        }
        if !m.is_empty() {
            let response = ui.button("none").on_hover_text("the mesh's own look (or the shape colour)");
            crate::layout::record(ui.ctx(), "material/none".to_owned(), response.rect);
            if response.clicked() {
                *m = greeble_graph::MaterialParam::default();
                changed = true;
            }
        }
    });
    changed |= colour_field(ui, fields, ColourField::BASE, &mut m.color);
    for (field, label, tip, value, default) in [
        ("metallic", "metallic", tips::METALLIC, &mut m.metallic, 0.0),
        ("roughness", "roughness", tips::ROUGHNESS, &mut m.roughness, 0.6),
    ] {
        match value {
            Some(n) => {
                let unset = ui
                    .horizontal(|ui| {
                        changed |= fields.number(ui, field, label, tip, n, Widget::Slider(0.0..=1.0));
                        ui.small_button("×").on_hover_text("unset: the mesh's own").clicked()
                    })
                    .inner;
                if unset {
                    *value = None;
                    changed = true;
                }
            }
            None => {
                if ui.button(format!("set {label}")).on_hover_text(tip).clicked() {
                    *value = Some(Num::Const(default));
                    changed = true;
                }
            }
        }
    }
    changed |= colour_field(ui, fields, ColourField::EMISSIVE, &mut m.emissive);
    changed
}

/// One of a material's two colours, as its field shows it.
struct ColourField {
    label: &'static str,
    tip: &'static str,
    /// What "set" starts from.
    default: [u8; 3],
    emissive: bool,
}

impl ColourField {
    const BASE: ColourField = ColourField { label: "colour", tip: tips::COLOR, default: [0xb0; 3], emissive: false };
    const EMISSIVE: ColourField =
        ColourField { label: "emissive", tip: tips::EMISSIVE, default: [0x40, 0xd0, 0xff], emissive: true };
}

/// What a colour field's buttons ask for.
enum ColourAction {
    Set,
    Unset,
    /// From a picked colour to numbers (its hue, saturation and value).
    ToNumbers([u8; 3]),
    /// From numbers back to a picker.
    ToPicker,
}

/// An optional colour: a picker (`#rrggbb`) or three numbers (hue,
/// saturation, value, which may read values and subgraph parameters), a
/// button to switch between the two and one to unset it; or a button to set it.
fn colour_field(ui: &mut Ui, fields: &mut Fields<'_>, field: ColourField, colour: &mut Option<ColorParam>) -> bool {
    let ColourField { label, tip, default, emissive } = field;
    let mut changed = false;
    let mut action = None;
    ui.horizontal(|ui| {
        ui.label(label).on_hover_text(tip);
        match colour {
            Some(ColorParam::Hex(Srgb(rgb))) => {
                let response = ui.color_edit_button_srgb(rgb);
                crate::layout::record(ui.ctx(), format!("field/{label}"), response.rect);
                changed |= response.changed();
                let numbers = ui.small_button("ƒ").on_hover_text(
                    "drive it by numbers (hue, saturation, value) that may read values and subgraph parameters",
                );
                if numbers.clicked() {
                    action = Some(ColourAction::ToNumbers(*rgb));
                }
            }
            Some(_) => {
                if ui.small_button("#").on_hover_text("pick the colour instead (from the numbers' values)").clicked() {
                    action = Some(ColourAction::ToPicker);
                }
            }
            None => {
                if ui.button("set").on_hover_text(tip).clicked() {
                    action = Some(ColourAction::Set);
                }
            }
        }
        if colour.is_some() && ui.small_button("×").on_hover_text("unset: the mesh's own").clicked() {
            action = Some(ColourAction::Unset);
        }
    });
    if let Some(c) = colour.as_mut() {
        let names = c.channels(emissive).map(|c| c.map(|(name, _, bound)| (name, bound)));
        if let (Some(names), ColorParam::Hsv(numbers) | ColorParam::Rgb(numbers)) = (names, &mut *c) {
            for ((name, bound), n) in names.into_iter().zip(numbers.iter_mut()) {
                let widget = match bound {
                    Bound::Unit => Widget::Slider(0.0..=1.0),
                    Bound::Turns => Widget::Drag(0.005),
                };
                let short = name.rsplit(' ').next().unwrap_or(name);
                changed |= fields.number(ui, name, &format!("  {short}"), tip, n, widget);
            }
        }
    }
    let Some(action) = action else { return changed };
    *colour = match action {
        ColourAction::Set => Some(ColorParam::Hex(Srgb(default))),
        ColourAction::Unset => None,
        ColourAction::ToNumbers(rgb) => {
            let hsv = greeble::material::hsv_from_rgb(rgb.map(|c| f32::from(c) / 255.0));
            Some(ColorParam::Hsv(hsv.map(|c| Num::Const(f64::from(c)))))
        }
        // The numbers' colour when they are constants, else the default.
        ColourAction::ToPicker => {
            let constants = colour.as_ref().and_then(|c| match c {
                ColorParam::Hsv(n) | ColorParam::Rgb(n) => {
                    Some((c, [n[0].as_const()?, n[1].as_const()?, n[2].as_const()?]))
                }
                ColorParam::Hex(_) => None,
            });
            let rgb = constants.map_or(default, |(c, values)| greeble::material::srgb8_from_linear(c.linear(values)));
            Some(ColorParam::Hex(Srgb(rgb)))
        }
    };
    true
}

/// How a constant is edited.
enum Widget {
    Drag(f64),
    Slider(std::ops::RangeInclusive<f64>),
    /// A whole number from 0.
    Count,
}

/// The fields drawn for one node this frame, and those that do not read.
struct Fields<'a> {
    node: &'a str,
    errors: Vec<(String, String)>,
}

impl Fields<'_> {
    /// A number: a drag value, slider or count, or (after clicking ƒ) a typed expression.
    fn number(&mut self, ui: &mut Ui, field: &str, label: &str, tip: &str, n: &mut Num, widget: Widget) -> bool {
        let key = format!("{}/{field}", self.node);
        let mut replacement = None;
        let mut changed = false;
        let mut rect = None;
        ui.horizontal(|ui| {
            ui.label(label).on_hover_text(tip);
            match n {
                Num::Const(v) => {
                    let response = match widget {
                        Widget::Drag(speed) => ui.add(egui::DragValue::new(v).speed(speed)),
                        Widget::Slider(range) => ui.add(egui::Slider::new(v, range)),
                        Widget::Count => {
                            // Whole numbers show and drag as whole numbers.
                            let mut whole = v.max(0.0).round() as u64;
                            let response = ui.add(egui::DragValue::new(&mut whole).speed(0.2).range(0..=1_048_576));
                            if response.changed() {
                                *v = whole as f64;
                            }
                            response
                        }
                    };
                    changed |= response.changed();
                    rect = Some(response.rect);
                    response.on_hover_text(tip);
                    if ui.small_button("ƒ").on_hover_text("type an expression (e.g. 0.2 * h)").clicked() {
                        replacement = Expr::parse(&format!("{v}")).ok().map(Num::Expr);
                    }
                }
                Num::Expr(e) => {
                    let id = ui.id().with(&key);
                    let mut text = ui.data_mut(|d| d.get_temp::<String>(id)).unwrap_or_else(|| e.text().to_owned());
                    let response = ui.add(
                        egui::TextEdit::singleline(&mut text)
                            .char_limit(greeble_graph::expr::MAX_EXPRESSION_CHARS)
                            .desired_width(120.0),
                    );
                    rect = Some(response.rect);
                    if response.changed() {
                        ui.data_mut(|d| d.insert_temp(id, text.clone()));
                    }
                    match Expr::parse(&text) {
                        Ok(expr) => {
                            if expr.text() != e.text() {
                                replacement = Some(Num::Expr(expr));
                            }
                        }
                        Err(err) => {
                            ui.colored_label(egui::Color32::from_rgb(230, 80, 70), "✖").on_hover_text(err.to_string());
                            self.errors.push((label.trim().to_owned(), err.to_string()));
                        }
                    }
                    if ui.small_button("#").on_hover_text("back to a number").clicked() {
                        let value = e.eval(|_| None).unwrap_or(0.0);
                        ui.data_mut(|d| d.remove::<String>(id));
                        replacement = Some(Num::Const(if value.is_finite() { value } else { 0.0 }));
                        self.errors.retain(|(l, _)| l != label.trim());
                    }
                }
            }
        });
        if let Some(rect) = rect {
            crate::layout::record(ui.ctx(), format!("field/{field}"), rect);
        }
        if let Some(new) = replacement {
            *n = new;
            changed = true;
        }
        changed
    }

    /// Three numbers (or one for all three axes).
    fn vector(&mut self, ui: &mut Ui, field: &str, label: &str, tip: &str, v: &mut Vec3Param) -> bool {
        let mut changed = false;
        ui.horizontal(|ui| {
            ui.label(label).on_hover_text(tip);
            let mut uniform = matches!(v, Vec3Param::Uniform(_));
            if ui.checkbox(&mut uniform, "uniform").on_hover_text("one number for all three axes").changed() {
                *v = match v.clone() {
                    Vec3Param::Uniform(n) => Vec3Param::PerAxis([n.clone(), n.clone(), n]),
                    Vec3Param::PerAxis([x, _, _]) => Vec3Param::Uniform(x),
                };
                changed = true;
            }
        });
        match v {
            Vec3Param::Uniform(n) => {
                changed |= self.number(ui, &format!("{field}/u"), "  xyz", tip, n, Widget::Drag(0.01))
            }
            Vec3Param::PerAxis([x, y, z]) => {
                changed |= self.number(ui, &format!("{field}/x"), "  x", tip, x, Widget::Drag(0.01));
                changed |= self.number(ui, &format!("{field}/y"), "  y", tip, y, Widget::Drag(0.01));
                changed |= self.number(ui, &format!("{field}/z"), "  z", tip, z, Widget::Drag(0.01));
            }
        }
        changed
    }

    /// A direction: presets for the six axes, and its three components.
    fn direction(&mut self, ui: &mut Ui, field: &str, label: &str, tip: &str, v: &mut Vec3Param) -> bool {
        let mut changed = false;
        if let Vec3Param::Uniform(n) = v {
            *v = Vec3Param::PerAxis([n.clone(), n.clone(), n.clone()]);
        }
        ui.horizontal(|ui| {
            ui.label(label).on_hover_text(tip);
            for (name, d) in [("+X", [1.0, 0.0, 0.0]), ("+Y", [0.0, 1.0, 0.0]), ("+Z", [0.0, 0.0, 1.0])]
                .into_iter()
                .chain([("-X", [-1.0, 0.0, 0.0]), ("-Y", [0.0, -1.0, 0.0]), ("-Z", [0.0, 0.0, -1.0])])
            {
                let current = v.components().map(Num::as_const) == d.map(Some);
                if ui.selectable_label(current, name).clicked() && !current {
                    *v = Vec3Param::new(d[0], d[1], d[2]);
                    changed = true;
                }
            }
        });
        if let Vec3Param::PerAxis([x, y, z]) = v {
            changed |= self.number(ui, &format!("{field}/x"), "  x", tip, x, Widget::Drag(0.01));
            changed |= self.number(ui, &format!("{field}/y"), "  y", tip, y, Widget::Drag(0.01));
            changed |= self.number(ui, &format!("{field}/z"), "  z", tip, z, Widget::Drag(0.01));
        }
        changed
    }
}

pub fn show(ui: &mut Ui, editor: &mut Editor) {
    let Some(id) = editor.selection().active().map(str::to_owned) else {
        ui.weak("Select a node to edit it (the root holds the document's settings).");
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
            ui.label("name").on_hover_text(tips::NAME);
            ui.add(egui::TextEdit::singleline(&mut name).char_limit(greeble_graph::MAX_TEXT_CHARS))
                .on_hover_text(tips::NAME)
                .changed()
        })
        .inner
    {
        editor.apply_or_report(Edit::SetName { id: id.clone(), name: Some(name) });
    }
    let mut fields = Fields { node: &id, errors: Vec::new() };
    let mut kind = node.kind.clone();
    let changed = match &mut kind {
        NodeKind::Detail(d) => {
            let mut changed = false;
            let assets = &editor.document().assets;
            let shape_label = |shape: &ShapeRef| match shape {
                ShapeRef::Primitive(s) => s.name().to_owned(),
                ShapeRef::Mesh(id) => assets
                    .iter()
                    .find(|a| &a.id == id)
                    .map_or_else(|| format!("missing mesh `{id}`"), |a| format!("{} (mesh)", a.name)),
            };
            egui::ComboBox::from_label("shape")
                .selected_text(shape_label(&d.shape))
                .show_ui(ui, |ui| {
                    for s in Shape::PRIMITIVES {
                        changed |= ui.selectable_value(&mut d.shape, ShapeRef::Primitive(s), s.name()).changed();
                    }
                    if !assets.is_empty() {
                        ui.separator();
                    }
                    for asset in assets {
                        let mesh = ShapeRef::Mesh(asset.id.clone());
                        let label = shape_label(&mesh);
                        changed |= ui.selectable_value(&mut d.shape, mesh, label).changed();
                    }
                })
                .response
                .on_hover_text(tips::SHAPE);
            changed |= selection_editor(ui, &mut fields, &mut d.selection);
            changed |= fields.vector(ui, "scale", "scale", tips::SCALE, &mut d.scale);
            changed |= fields.vector(ui, "size", "size", tips::SIZE, &mut d.size);
            changed |= fields.direction(ui, "up", "up", tips::UP, &mut d.up);
            egui::CollapsingHeader::new("material").default_open(true).show(ui, |ui| {
                changed |= material_editor(ui, &mut fields, &mut d.material);
            });
            ui.collapsing("variation (seeded)", |ui| {
                let v = &mut d.variation;
                changed |= fields.number(ui, "keep", "keep", tips::KEEP, &mut v.keep, Widget::Slider(0.0..=1.0));
                let jitter = Widget::Slider(0.0..=0.99);
                changed |= fields.number(ui, "sj", "scale jitter", tips::SCALE_JITTER, &mut v.scale_jitter, jitter);
                let spin = Widget::Slider(0.0..=PI);
                changed |= fields.number(ui, "spin", "spin jitter", tips::SPIN_JITTER, &mut v.spin_jitter, spin);
                let hue = Widget::Slider(0.0..=0.5);
                changed |= fields.number(ui, "hue", "hue jitter", tips::HUE_JITTER, &mut v.hue_jitter, hue);
                let value = Widget::Slider(0.0..=1.0);
                changed |= fields.number(ui, "value", "value jitter", tips::VALUE_JITTER, &mut v.value_jitter, value);
            });
            changed
        }
        NodeKind::Values(v) => {
            let mut changed = ui
                .horizontal(|ui| {
                    ui.label("variable").on_hover_text(tips::VALUE);
                    ui.add(egui::TextEdit::singleline(&mut v.variable).char_limit(greeble_graph::MAX_TEXT_CHARS))
                        .changed()
                })
                .inner;
            match &mut v.values {
                ValueList::List(list) => {
                    let row = ui.spacing().interact_size.y;
                    crate::rows::in_view(ui, "values", list.len(), row, |ui, i| {
                        let label = format!("value {}", i + 1);
                        let n = &mut list[i];
                        changed |= fields.number(ui, &format!("v{i}"), &label, tips::VALUE, n, Widget::Drag(0.05));
                    });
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
                    changed |= fields.number(ui, "from", "from", tips::VALUE, &mut r.from, Widget::Drag(0.05));
                    changed |= fields.number(ui, "to", "to", tips::VALUE, &mut r.to, Widget::Drag(0.05));
                    changed |= fields.number(ui, "count", "count", tips::COUNT, &mut r.count, Widget::Count);
                }
            }
            changed
        }
        NodeKind::Random(r) => {
            // Each weight belongs to a wire, in wire order: say which (by
            // its node's name, looked up once: a random node may pick
            // among thousands).
            let graph = editor.graph();
            let index = greeble_graph::index::GraphIndex::new(graph);
            let children: Vec<&str> =
                graph.children(&id).map(|c| index.node_by_id(c).map_or(c, |n| n.label())).collect();
            while r.weights.len() < children.len() {
                r.weights.push(Num::Const(1.0));
            }
            let mut changed = false;
            if children.is_empty() {
                ui.weak("Wire the nodes to pick among below this one.");
            }
            let row = ui.spacing().interact_size.y;
            crate::rows::in_view(ui, "weights", children.len(), row, |ui, i| {
                let label = format!("weight → {}", children[i]);
                let w = &mut r.weights[i];
                changed |= fields.number(ui, &format!("w{i}"), &label, tips::WEIGHT, w, Widget::Drag(0.1));
            });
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
                ui.label("recursion stops at (document settings, shared by every recursion):");
                settings_editor(ui, editor, false);
            }
            let mut changed = false;
            for (name, default) in defaults {
                let mut value = inst.params.get(&name).cloned().unwrap_or(Num::Const(default));
                let tip = "a parameter of the subgraph (its default is in the library)";
                if fields.number(ui, &format!("p/{name}"), &name, tip, &mut value, Widget::Drag(0.01)) {
                    inst.params.insert(name, value);
                    changed = true;
                }
            }
            changed
        }
        NodeKind::Root => {
            ui.label("The document's settings:");
            settings_editor(ui, editor, true);
            false
        }
        NodeKind::Reroute => {
            ui.weak("A reroute passes its wires through: what it is wired to stands on what its parents place.");
            false
        }
        _ => {
            ui.weak("This node has no parameters.");
            false
        }
    };
    let errors = std::mem::take(&mut fields.errors);
    editor.set_field_problems(&id, errors);
    if changed {
        editor.apply_or_report(Edit::SetKind { id: id.clone(), kind });
    }
    let problems: Vec<String> = editor.problems_of(&id).map(|p| p.to_string()).collect();
    for p in problems {
        ui.colored_label(egui::Color32::from_rgb(230, 150, 70), p);
    }
}

/// The document's evaluation settings (undoable, one step per drag).
fn settings_editor(ui: &mut Ui, editor: &mut Editor, everything: bool) {
    let mut settings: Settings = editor.document().settings.clone();
    let mut changed = false;
    let mut row = |ui: &mut Ui, label: &str, tip: &str, add: &mut dyn FnMut(&mut Ui) -> egui::Response| {
        ui.horizontal(|ui| {
            ui.label(label).on_hover_text(tip);
            let response = add(ui).on_hover_text(tip);
            crate::layout::record(ui.ctx(), format!("settings/{label}"), response.rect);
            changed |= response.changed();
        });
    };
    if everything {
        row(ui, "seed", tips::SEED, &mut |ui| ui.add(egui::DragValue::new(&mut settings.seed)));
    }
    let max_depth = greeble::eval::MAX_DEPTH_LIMIT;
    row(ui, "depth limit", tips::DEPTH, &mut |ui| {
        ui.add(egui::DragValue::new(&mut settings.max_depth).range(1..=max_depth))
    });
    row(ui, "minimum size", tips::MIN_SIZE, &mut |ui| {
        ui.add(egui::DragValue::new(&mut settings.min_size).speed(0.001).range(0.0..=10.0))
    });
    let raised = if everything {
        let before = settings.budget;
        let max = greeble_graph::MAX_BUDGET;
        row(ui, "budget", tips::BUDGET, &mut |ui| {
            ui.add(egui::DragValue::new(&mut settings.budget).speed(1000.0).range(0..=max))
        });
        (settings.budget != before).then_some(settings.budget)
    } else {
        None
    };
    if changed {
        // Setting the budget here is raising it explicitly: evaluations may make that many.
        if let Some(budget) = raised {
            editor.allow_instances(budget.max(crate::editor::DEFAULT_INSTANCE_ALLOWANCE));
        }
        editor.apply_or_report(Edit::SetSettings(settings));
    }
    if everything && editor.document().settings.budget > editor.allowance() {
        ui.weak(format!("this browser evaluates at most {} instances until you raise the budget", editor.allowance()));
    }
}

fn selection_editor(ui: &mut Ui, fields: &mut Fields<'_>, selection: &mut SelectionParam) -> bool {
    let mut changed = false;
    egui::ComboBox::from_label("selection")
        .selected_text(selection_name(selection))
        .height(480.0)
        .show_ui(ui, |ui| {
            for (default, what) in selections() {
                let name = selection_name(&default);
                let current = selection_name(selection) == name;
                if ui.selectable_label(current, name).on_hover_text(what).clicked() && !current {
                    *selection = default;
                    changed = true;
                }
            }
        })
        .response
        .on_hover_text(tips::SELECTION);
    match selection {
        SelectionParam::CubeFaces { axes } => {
            changed |= ui
                .horizontal(|ui| {
                    ui.label("axes").on_hover_text(tips::AXES);
                    ui.add(egui::TextEdit::singleline(axes).char_limit(greeble_graph::MAX_TEXT_CHARS)).changed()
                })
                .inner;
        }
        SelectionParam::CylinderLoop { n, h } => {
            changed |= fields.number(ui, "n", "n", tips::COUNT, n, Widget::Count);
            changed |= fields.number(ui, "h", "h (-1 to 1)", tips::HEIGHT, h, Widget::Slider(-1.0..=1.0));
        }
        SelectionParam::SphereLoop { n, p } => {
            changed |= fields.number(ui, "n", "n", tips::COUNT, n, Widget::Count);
            let range = Widget::Slider(-FRAC_PI_2..=FRAC_PI_2);
            changed |= fields.number(ui, "p", "p (-π/2 to π/2 rad)", tips::LATITUDE, p, range);
        }
        SelectionParam::Grid { face, n, m } => {
            egui::ComboBox::from_label("face")
                .selected_text(face_name(*face))
                .show_ui(ui, |ui| {
                    for f in Face::ALL {
                        changed |= ui.selectable_value(face, f, face_name(f)).changed();
                    }
                })
                .response
                .on_hover_text(tips::GRID_FACE);
            changed |= fields.number(ui, "n", "n", tips::COUNT, n, Widget::Count);
            changed |= fields.number(ui, "m", "m", tips::COUNT, m, Widget::Count);
        }
        SelectionParam::Row { axis, n } => {
            egui::ComboBox::from_label("axis")
                .selected_text(axis_name(*axis))
                .show_ui(ui, |ui| {
                    for a in [Axis::X, Axis::Y, Axis::Z] {
                        changed |= ui.selectable_value(axis, a, axis_name(a)).changed();
                    }
                })
                .response
                .on_hover_text(tips::ROW_AXIS);
            changed |= fields.number(ui, "n", "n", tips::COUNT, n, Widget::Count);
        }
        SelectionParam::Scatter { n, spacing, facing } => {
            changed |= fields.number(ui, "n", "n", tips::COUNT, n, Widget::Count);
            changed |= optional_number(ui, fields, "spacing", tips::SPACING, spacing, 0.1, Widget::Drag(0.01));
            changed |= facing_editor(ui, fields, facing);
        }
        SelectionParam::Faces { facing, min_area } => {
            changed |= facing_editor(ui, fields, facing);
            changed |= optional_number(ui, fields, "min_area", tips::MIN_AREA, min_area, 0.01, Widget::Drag(0.005));
        }
        SelectionParam::Vertices { facing } => changed |= facing_editor(ui, fields, facing),
        SelectionParam::Edges { min_angle, along_edge } => {
            let angle = Widget::Slider(0.0..=PI);
            let default = f64::from(greeble::DEFAULT_EDGE_ANGLE);
            changed |= optional_number(ui, fields, "min_angle", tips::MIN_ANGLE, min_angle, default, angle);
            changed |= ui.checkbox(along_edge, "up along the edge").on_hover_text(tips::ALONG_EDGE).changed();
        }
        _ => {}
    }
    changed
}

/// A number a selection may leave out: a checkbox, then the number.
fn optional_number(
    ui: &mut Ui,
    fields: &mut Fields<'_>,
    name: &str,
    tip: &str,
    value: &mut Option<Num>,
    default: f64,
    widget: Widget,
) -> bool {
    let mut on = value.is_some();
    let mut changed = ui.checkbox(&mut on, name).on_hover_text(tip).changed();
    match (on, value.as_mut()) {
        (true, Some(n)) => changed |= fields.number(ui, name, name, tip, n, widget),
        (true, None) => *value = Some(Num::Const(default)),
        (false, _) => *value = None,
    }
    changed
}

/// The facing filter: off, or a direction (presets) and a largest angle.
fn facing_editor(ui: &mut Ui, fields: &mut Fields<'_>, facing: &mut Option<FacingParam>) -> bool {
    let mut on = facing.is_some();
    let mut changed = ui.checkbox(&mut on, "only facing").on_hover_text(tips::FACING).changed();
    if !on {
        *facing = None;
        return changed;
    }
    let f = facing.get_or_insert_with(|| FacingParam { direction: [0.0, 1.0, 0.0], max_angle: Num::Const(0.5) });
    ui.horizontal(|ui| {
        for (label, direction) in [
            ("+Y", [0.0, 1.0, 0.0]),
            ("-Y", [0.0, -1.0, 0.0]),
            ("+X", [1.0, 0.0, 0.0]),
            ("-X", [-1.0, 0.0, 0.0]),
            ("+Z", [0.0, 0.0, 1.0]),
            ("-Z", [0.0, 0.0, -1.0]),
        ] {
            changed |= ui.selectable_value(&mut f.direction, direction, label).changed();
        }
    });
    changed |=
        fields.number(ui, "max_angle", "within (rad)", tips::MAX_ANGLE, &mut f.max_angle, Widget::Slider(0.0..=PI));
    changed
}

/// A face as documents and the selection list name it (`face_up`).
fn face_name(face: Face) -> &'static str {
    face.name()
}

fn axis_name(axis: Axis) -> &'static str {
    match axis {
        Axis::X => "x",
        Axis::Y => "y",
        Axis::Z => "z",
    }
}

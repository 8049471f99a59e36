//! The node editor: an egui-snarl canvas that shows the document's main
//! graph. The snarl is a view, rebuilt whenever the document's nodes or wires
//! change; what the artist does in it (wiring, deleting, moving) is turned
//! into [`Edit`]s and applied to the document.

use std::collections::HashMap;

use eframe::egui::{self, Color32, Id, Pos2, Ui};
use egui_snarl::ui::{PinInfo, SnarlStyle, SnarlViewer, SnarlWidget, get_selected_nodes};
use egui_snarl::{InPin, InPinId, NodeId, OutPin, OutPinId, Snarl};
use greeble_graph::{NodeKind, Severity};

use crate::state::{Edit, Editor, Template};

/// The snarl's id, so that selection can be read from outside the widget.
pub const GRAPH_ID: &str = "greeble-graph";

/// The canvas and its mapping to document node ids.
pub struct GraphView {
    snarl: Snarl<String>,
    ids: HashMap<String, NodeId>,
    built_for: Option<u64>,
    style: SnarlStyle,
    /// Where the add menu was opened (graph coordinates), and its search text.
    add_menu: Option<(Pos2, String)>,
    last_selection: Vec<String>,
    /// A node to bring to the middle of the canvas next frame (a problem or a pick).
    pub frame_node: Option<String>,
    /// Fit every node into the canvas next frame (Home).
    pub frame_all: bool,
    /// Graph space to screen, as snarl drew the last frame.
    to_global: egui::emath::TSTransform,
}

impl Default for GraphView {
    fn default() -> Self {
        let mut style = SnarlStyle::new();
        style.collapsible = Some(false);
        GraphView {
            snarl: Snarl::new(),
            ids: HashMap::new(),
            built_for: None,
            style,
            add_menu: None,
            last_selection: Vec::new(),
            frame_node: None,
            frame_all: false,
            to_global: Default::default(),
        }
    }
}

impl GraphView {
    /// The selected document node ids.
    pub fn selected(&self, ctx: &egui::Context) -> Vec<String> {
        get_selected_nodes(Id::new(GRAPH_ID), ctx).into_iter().filter_map(|n| self.snarl.get_node(n).cloned()).collect()
    }

    fn rebuild(&mut self, editor: &Editor) {
        let graph = editor.graph();
        self.snarl = Snarl::new();
        self.ids.clear();
        for node in &graph.nodes {
            let id = self.snarl.insert_node(Pos2::new(node.position[0], node.position[1]), node.id.clone());
            self.ids.insert(node.id.clone(), id);
        }
        for w in &graph.wires {
            if let (Some(&from), Some(&to)) = (self.ids.get(&w.from), self.ids.get(&w.to)) {
                self.snarl.connect(OutPinId { node: from, output: 0 }, InPinId { node: to, input: 0 });
            }
        }
        self.built_for = Some(editor.structure_version());
    }

    pub fn show(&mut self, ui: &mut Ui, editor: &mut Editor) {
        if self.built_for != Some(editor.structure_version()) {
            self.rebuild(editor);
        }
        let frame = self.frame_target(editor, ui.available_rect_before_wrap());
        let mut viewer =
            Viewer { editor, edits: Vec::new(), open_menu: None, clicked: None, frame, to_global: self.to_global };
        let response =
            SnarlWidget::new().id(Id::new(GRAPH_ID)).style(self.style).show(&mut self.snarl, &mut viewer, ui);
        let Viewer { edits, open_menu, clicked, to_global, .. } = viewer;
        self.to_global = to_global;
        // A library thumbnail dropped here: an instance where it was dropped.
        if let Some(drag) = response.dnd_release_payload::<crate::library::LibraryDrag>()
            && let Some(at) = ui.input(|i| i.pointer.interact_pos())
        {
            let at = self.to_global.inverse() * at;
            if let Some(node) = editor.instance_node(&drag.0, [at.x, at.y]) {
                editor.apply_or_report(Edit::AddNode { node, from: None });
            }
        }
        if let Some(id) = clicked {
            editor.selected = Some(id);
        }
        // Node positions live in the document too (what is saved is what is seen).
        let mut moves = Vec::new();
        for (pos, doc_id) in self.snarl.nodes_pos_ids().map(|(_, p, d)| (p, d.clone())) {
            if let Some(node) = editor.graph().node(&doc_id)
                && (node.position[0] - pos.x).abs() + (node.position[1] - pos.y).abs() > 0.01
            {
                moves.push(Edit::MoveNode { id: doc_id, position: [pos.x, pos.y] });
            }
        }
        for edit in edits.into_iter().chain(moves) {
            editor.apply_or_report(edit);
        }
        // Selecting one node in the canvas selects it for the properties panel
        // and the viewport's highlight (when the canvas selection changes, so a
        // selection made elsewhere, in the problems list, is kept).
        let selection = self.selected(ui.ctx());
        if selection != self.last_selection {
            if let [only] = selection.as_slice() {
                editor.selected = Some(only.clone());
            }
            self.last_selection = selection;
        }
        if let Some(pos) = open_menu {
            self.add_menu = Some((pos, String::new()));
        }
        // Keyboard: Shift+A or Space opens the add menu; X or Delete deletes; Shift+D duplicates.
        if response.hovered() || response.has_focus() {
            let (add, delete, duplicate, home) = ui.input(|i| {
                (
                    i.key_pressed(egui::Key::Space) || (i.modifiers.shift && i.key_pressed(egui::Key::A)),
                    i.key_pressed(egui::Key::Delete) || (!i.modifiers.any() && i.key_pressed(egui::Key::X)),
                    i.modifiers.shift && i.key_pressed(egui::Key::D),
                    i.key_pressed(egui::Key::Home),
                )
            });
            self.frame_all |= home;
            let selected = self.selected(ui.ctx());
            if add {
                let pointer = ui.input(|i| i.pointer.hover_pos()).unwrap_or(response.rect.center());
                self.add_menu = Some((pointer, String::new()));
            }
            if delete && !selected.is_empty() {
                editor.apply_or_report(Edit::RemoveNodes(selected.clone()));
            }
            if duplicate && !selected.is_empty() {
                editor.apply_or_report(Edit::Duplicate { ids: selected, offset: [40.0, 40.0] });
            }
        }
        self.show_add_menu(ui, editor);
    }

    /// Where to move the view this frame: (graph-space rect to show, the
    /// canvas's screen rect, a fixed zoom or `None` to fit).
    fn frame_target(&mut self, editor: &Editor, screen: egui::Rect) -> Option<(egui::Rect, egui::Rect, Option<f32>)> {
        /// About the size of a node in graph space.
        const NODE: egui::Vec2 = egui::vec2(160.0, 80.0);
        if let Some(id) = self.frame_node.take() {
            let node = editor.graph().node(&id)?;
            let at = Pos2::new(node.position[0], node.position[1]) + NODE / 2.0;
            return Some((egui::Rect::from_center_size(at, NODE), screen, Some(1.0)));
        }
        if std::mem::take(&mut self.frame_all) {
            let mut bounds = egui::Rect::NOTHING;
            for n in &editor.graph().nodes {
                let at = Pos2::new(n.position[0], n.position[1]);
                bounds = bounds.union(egui::Rect::from_min_size(at, NODE));
            }
            return bounds.is_positive().then_some((bounds.expand(40.0), screen, None));
        }
        None
    }

    /// The searchable add menu.
    fn show_add_menu(&mut self, ui: &mut Ui, editor: &mut Editor) {
        let Some((pos, mut search)) = self.add_menu.take() else { return };
        let mut close = false;
        let mut chosen: Option<Choice> = None;
        let subgraphs: Vec<(String, String)> =
            editor.document().subgraphs.iter().map(|s| (s.id.clone(), s.name.clone())).collect();
        egui::Window::new("Add node")
            .id(Id::new("greeble-add-menu"))
            .fixed_pos(pos)
            .collapsible(false)
            .resizable(false)
            .show(ui.ctx(), |ui| {
                let field = ui.text_edit_singleline(&mut search);
                field.request_focus();
                let query = search.to_lowercase();
                let mut matches: Vec<(String, Choice)> = Template::ALL
                    .into_iter()
                    .filter(|t| t.label().to_lowercase().contains(&query))
                    .map(|t| (t.label().to_owned(), Choice::Template(t)))
                    .collect();
                matches.extend(
                    subgraphs
                        .iter()
                        .map(|(id, name)| (format!("Subgraph: {name}"), Choice::Subgraph(id.clone())))
                        .filter(|(label, _)| label.to_lowercase().contains(&query)),
                );
                for (label, choice) in &matches {
                    if ui.button(label).clicked() {
                        chosen = Some(choice.clone());
                    }
                }
                if ui.input(|i| i.key_pressed(egui::Key::Enter)) {
                    chosen = matches.first().map(|(_, c)| c.clone());
                }
                if ui.input(|i| i.key_pressed(egui::Key::Escape)) || ui.button("Cancel").clicked() {
                    close = true;
                }
            });
        if let Some(choice) = chosen {
            // Wired below the selected node, as artists usually want, and placed to its right.
            let parent = editor
                .selected
                .clone()
                .and_then(|s| editor.graph().node(&s).cloned())
                .filter(|n| !matches!(n.kind, NodeKind::Done | NodeKind::Output));
            // To the parent's right, below the children it already has.
            let position = parent.as_ref().map_or([pos.x, pos.y], |p| {
                let siblings = editor.graph().children(&p.id).count() as f32;
                [p.position[0] + 200.0, p.position[1] + 40.0 + 90.0 * siblings]
            });
            let node = match choice {
                Choice::Template(t) => Some(t.node(editor, position)),
                Choice::Subgraph(id) => editor.instance_node(&id, position),
            };
            if let Some(node) = node {
                editor.apply_or_report(Edit::AddNode { node, from: parent.map(|p| p.id) });
            }
        } else if !close {
            self.add_menu = Some((pos, search));
        }
    }
}

/// An entry of the add menu.
#[derive(Clone)]
enum Choice {
    Template(Template),
    Subgraph(String),
}

struct Viewer<'e> {
    editor: &'e mut Editor,
    edits: Vec<Edit>,
    open_menu: Option<Pos2>,
    /// The node the artist clicked this frame (snarl itself selects only on Shift+click).
    clicked: Option<String>,
    frame: Option<(egui::Rect, egui::Rect, Option<f32>)>,
    to_global: egui::emath::TSTransform,
}

const FLOW: Color32 = Color32::from_rgb(120, 170, 230);
const VALUE_FLOW: Color32 = Color32::from_rgb(230, 190, 90);

impl SnarlViewer<String> for Viewer<'_> {
    fn current_transform(&mut self, to_global: &mut egui::emath::TSTransform, _snarl: &mut Snarl<String>) {
        // `to_global` maps graph space to the screen: put the target's centre
        // at the canvas's centre, at a zoom that fits it (or the fixed one).
        if let Some((target, screen, zoom)) = self.frame.take() {
            let fit = (screen.width() / target.width()).min(screen.height() / target.height());
            let scaling = zoom.unwrap_or(fit).clamp(0.2, 2.0);
            *to_global =
                egui::emath::TSTransform::new(screen.center().to_vec2() - scaling * target.center().to_vec2(), scaling);
        }
        self.to_global = *to_global;
    }

    fn title(&mut self, node: &String) -> String {
        self.editor.graph().node(node).map_or_else(|| node.clone(), |n| n.label().to_owned())
    }

    fn inputs(&mut self, node: &String) -> usize {
        match self.editor.graph().node(node).map(|n| &n.kind) {
            Some(NodeKind::Root | NodeKind::Input) | None => 0,
            _ => 1,
        }
    }

    fn outputs(&mut self, node: &String) -> usize {
        match self.editor.graph().node(node).map(|n| &n.kind) {
            Some(NodeKind::Done | NodeKind::Output) | None => 0,
            _ => 1,
        }
    }

    fn show_input(
        &mut self,
        _pin: &InPin,
        ui: &mut Ui,
        _snarl: &mut Snarl<String>,
    ) -> impl egui_snarl::ui::SnarlPin + 'static {
        ui.label("on");
        PinInfo::circle().with_fill(FLOW)
    }

    fn show_output(
        &mut self,
        pin: &OutPin,
        ui: &mut Ui,
        snarl: &mut Snarl<String>,
    ) -> impl egui_snarl::ui::SnarlPin + 'static {
        let id = &snarl[pin.id.node];
        let values = matches!(self.editor.graph().node(id).map(|n| &n.kind), Some(NodeKind::Values(_)));
        ui.label(if values { "each value" } else { "below" });
        PinInfo::circle().with_fill(if values { VALUE_FLOW } else { FLOW })
    }

    fn has_body(&mut self, _node: &String) -> bool {
        true
    }

    fn show_body(
        &mut self,
        node: NodeId,
        _inputs: &[InPin],
        _outputs: &[OutPin],
        ui: &mut Ui,
        snarl: &mut Snarl<String>,
    ) {
        let id = snarl[node].clone();
        let Some(text) = self.editor.graph().node(&id).map(|n| summary(&n.kind)) else { return };
        let problems: Vec<greeble_graph::Problem> = self.editor.problems_of(&id).cloned().collect();
        ui.vertical(|ui| {
            ui.label(egui::RichText::new(text).small());
            if !problems.is_empty() {
                let error = problems.iter().any(|p| p.severity == Severity::Error);
                let (text, colour) = if error {
                    ("⚠ error", Color32::from_rgb(230, 80, 70))
                } else {
                    ("⚠ warning", Color32::from_rgb(230, 180, 60))
                };
                let tip: Vec<String> = problems.iter().map(|p| p.message.clone()).collect();
                ui.label(egui::RichText::new(text).color(colour)).on_hover_text(tip.join("\n"));
            }
        });
    }

    fn final_node_rect(&mut self, node: NodeId, rect: egui::Rect, ui: &mut Ui, snarl: &mut Snarl<String>) {
        // The canvas is a transformed (pannable, zoomable) layer: bring the pointer into it.
        let to_canvas = ui.ctx().layer_transform_from_global(ui.layer_id()).unwrap_or_default();
        let clicked = ui.input(|i| {
            i.pointer.primary_clicked() && i.pointer.interact_pos().is_some_and(|p| rect.contains(to_canvas * p))
        });
        if clicked {
            self.clicked = Some(snarl[node].clone());
        }
    }

    fn connect(&mut self, from: &OutPin, to: &InPin, snarl: &mut Snarl<String>) {
        let (from, to) = (snarl[from.id.node].clone(), snarl[to.id.node].clone());
        self.edits.push(Edit::Connect { from, to });
    }

    fn disconnect(&mut self, from: &OutPin, to: &InPin, snarl: &mut Snarl<String>) {
        let (from, to) = (snarl[from.id.node].clone(), snarl[to.id.node].clone());
        self.edits.push(Edit::Disconnect { from, to });
    }

    fn drop_outputs(&mut self, pin: &OutPin, snarl: &mut Snarl<String>) {
        for remote in &pin.remotes {
            self.edits.push(Edit::Disconnect { from: snarl[pin.id.node].clone(), to: snarl[remote.node].clone() });
        }
    }

    fn drop_inputs(&mut self, pin: &InPin, snarl: &mut Snarl<String>) {
        for remote in &pin.remotes {
            self.edits.push(Edit::Disconnect { from: snarl[remote.node].clone(), to: snarl[pin.id.node].clone() });
        }
    }

    fn has_graph_menu(&mut self, _pos: Pos2, _snarl: &mut Snarl<String>) -> bool {
        true
    }

    fn show_graph_menu(&mut self, pos: Pos2, ui: &mut Ui, _snarl: &mut Snarl<String>) {
        if ui.button("Add node…").clicked() {
            self.open_menu = Some(pos);
            ui.close();
        }
    }

    fn has_node_menu(&mut self, _node: &String) -> bool {
        true
    }

    fn show_node_menu(
        &mut self,
        node: NodeId,
        _inputs: &[InPin],
        _outputs: &[OutPin],
        ui: &mut Ui,
        snarl: &mut Snarl<String>,
    ) {
        let id = snarl[node].clone();
        if ui.button("Duplicate").clicked() {
            self.edits.push(Edit::Duplicate { ids: vec![id.clone()], offset: [40.0, 40.0] });
            ui.close();
        }
        if ui.button("Delete").clicked() {
            self.edits.push(Edit::RemoveNodes(vec![id]));
            ui.close();
        }
    }
}

/// One line saying what a node does.
pub fn summary(kind: &NodeKind) -> String {
    match kind {
        NodeKind::Root => "the world".into(),
        NodeKind::Detail(d) => format!("{} on {}", d.shape, selection_name(&d.selection)),
        NodeKind::Values(v) => format!(
            "{} = {}",
            v.variable,
            match &v.values {
                greeble_graph::ValueList::List(l) => format!("{} values", l.len()),
                greeble_graph::ValueList::Range(_) => "a range".into(),
            }
        ),
        NodeKind::Random(r) => format!("random pick ({} weights)", r.weights.len()),
        NodeKind::Done => "nothing below".into(),
        NodeKind::Instance(i) => format!("subgraph {}", i.subgraph),
        NodeKind::Input => "input".into(),
        NodeKind::Output => "output".into(),
    }
}

pub fn selection_name(s: &greeble_graph::SelectionParam) -> &'static str {
    use greeble_graph::SelectionParam::*;
    match s {
        Centre => "centre",
        FaceRight => "face_right",
        FaceLeft => "face_left",
        FaceUp => "face_up",
        FaceDown => "face_down",
        FaceFront => "face_front",
        FaceBack => "face_back",
        CubeFaces { .. } => "cube_faces",
        CylinderLoop { .. } => "cylinder_loop",
        SphereLoop { .. } => "sphere_loop",
        Grid { .. } => "grid",
        Row { .. } => "row",
        Scatter { .. } => "scatter",
    }
}

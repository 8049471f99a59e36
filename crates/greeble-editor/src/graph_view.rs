//! The node editor: an egui-snarl canvas that shows the graph being edited.
//! The snarl is a view, rebuilt whenever the document's nodes or wires
//! change; what the artist does in it (clicking, box-selecting, wiring,
//! deleting, moving) becomes selection changes and [`Edit`]s.
//!
//! The editor's [`crate::selection::Selection`] is the only selection: the
//! snarl's own is hidden and ignored (a click, a Shift/Ctrl click and a
//! Shift+drag box are handled here), and dragging a node moves the
//! selection it belongs to, or that node alone.

use std::collections::HashMap;

use eframe::egui::{self, Color32, Id, Pos2, Ui};
use egui_snarl::ui::{PinInfo, SelectionStyle, SnarlStyle, SnarlViewer, SnarlWidget, WireLayer};
use egui_snarl::{InPin, InPinId, NodeId, OutPin, OutPinId, Snarl};
use greeble_graph::{Edit, NodeKind, Severity, Wire};

use crate::editor::Editor;
use crate::templates::{Template, selection_name};

/// The snarl's id.
pub const GRAPH_ID: &str = "greeble-graph";

/// The selection's outline and the active node's, in the canvas.
const SELECTED: Color32 = Color32::from_rgb(230, 150, 60);
const ACTIVE: Color32 = Color32::from_rgb(255, 200, 90);

/// A node of the graph being edited as the canvas holds it: its id, and
/// its index in the graph's node list when the canvas was built (valid
/// until the structure changes, which rebuilds the canvas).
#[derive(Clone, Debug)]
pub struct ViewNode {
    id: String,
    index: usize,
}

/// The zoom at which node text is the size of the UI's text: opening a
/// document never frames it smaller.
pub const READABLE_ZOOM: f32 = 1.0;

/// About how far below a node's top its pins are, and how wide it is
/// (graph units): a node made for a dropped wire has its pin at the drop.
const DROPPED_PIN_DEPTH: f32 = 36.0;
const DROPPED_NODE_WIDTH: f32 = 160.0;

/// The minimap draws at most this many nodes.
const MINIMAP_DOTS: usize = 2_000;

/// How wide a node's text may grow before it wraps (graph units).
const NODE_TEXT_WIDTH: f32 = 112.0;

/// Graphs with more nodes than this show the nodes near the view only (a
/// canvas of tens of thousands of nodes would take seconds per frame).
pub const FULL_VIEW_LIMIT: usize = 400;

/// The add menu's state: where it was opened (graph coordinates), its
/// search text, and the wire it was opened for.
struct AddMenu {
    at: Pos2,
    search: String,
    wire: Option<DroppedWire>,
}

/// A wire dragged from a pin and dropped on empty space: the node the add
/// menu makes is wired to its pin.
#[derive(Clone, Debug, PartialEq)]
pub enum DroppedWire {
    /// From this node's output: the new node goes below it.
    Below(String),
    /// From this node's input: the new node goes above it.
    Above(String),
}

/// The canvas and its mapping to document node ids.
pub struct GraphView {
    snarl: Snarl<ViewNode>,
    ids: HashMap<String, NodeId>,
    /// The structure revision the canvas was built for.
    built_for: Option<u64>,
    /// For a large graph: the graph-space window whose nodes the canvas holds.
    window: Option<egui::Rect>,
    /// How many of the graph's nodes the canvas holds.
    shown_nodes: usize,
    style: SnarlStyle,
    /// The add menu, while it is open.
    add_menu: Option<AddMenu>,
    /// A node to bring to the middle of the canvas next frame (a problem or a pick).
    pub frame_node: Option<String>,
    /// Fit every node into the canvas next frame (Home), however small.
    pub frame_all: bool,
    /// For how many more frames to frame the graph at a zoom where node
    /// text is readable (opening a document): all of it when it fits, else
    /// from its entry. See [`GraphView::frame_readably`].
    frame_readable: u8,
    /// Pan to bring a node into view next frame (a node just added).
    pub reveal: Option<String>,
    /// Centre the view on this graph point next frame (a click in the minimap).
    pan_to: Option<Pos2>,
    /// Graph space to screen, as snarl drew the last frame.
    to_global: egui::emath::TSTransform,
    /// Each node's index and its rect as drawn last frame.
    places: NodePlaces,
    /// Frames' titles and comments as drawn last frame (a press may drag one).
    handles: Vec<crate::organisation::Handle>,
    /// The frame or comment being dragged.
    dragging: Option<crate::organisation::Dragging>,
    /// Where the last right-click on the canvas was (graph space): the
    /// canvas menu adds there.
    context_at: Option<Pos2>,
    /// Where a Shift+drag box started (screen), while it is drawn.
    box_from: Option<Pos2>,
    /// The node the primary button went down on, while it is held.
    pressed_node: Option<String>,
    /// The node under the pointer (not while a button is held), whose
    /// instances the viewport highlights.
    hovered: Option<String>,
}

impl Default for GraphView {
    fn default() -> Self {
        let mut style = SnarlStyle::new();
        style.collapsible = Some(false);
        // Wires over nodes, so that a wire is never hidden behind the node it passes.
        style.wire_layer = Some(WireLayer::AboveNodes);
        // The snarl's own selection is not the editor's: draw nothing for it.
        style.select_style = Some(SelectionStyle {
            margin: egui::Margin::ZERO,
            rounding: egui::CornerRadius::ZERO,
            fill: Color32::TRANSPARENT,
            stroke: egui::Stroke::NONE,
        });
        GraphView {
            snarl: Snarl::new(),
            ids: HashMap::new(),
            built_for: None,
            window: None,
            shown_nodes: 0,
            style,
            add_menu: None,
            frame_node: None,
            frame_all: false,
            // The first frames show the startup document readably.
            frame_readable: 5,
            reveal: None,
            pan_to: None,
            to_global: Default::default(),
            places: NodePlaces::default(),
            box_from: None,
            context_at: None,
            handles: Vec::new(),
            dragging: None,
            pressed_node: None,
            hovered: None,
        }
    }
}

impl GraphView {
    /// Builds the canvas from the graph: every node, or for a large graph
    /// the nodes near `window` (graph space), nearest first up to the limit.
    fn rebuild(&mut self, editor: &Editor, window: egui::Rect) {
        let graph = editor.graph();
        let included: Vec<usize> = if graph.nodes.len() <= FULL_VIEW_LIMIT {
            (0..graph.nodes.len()).collect()
        } else {
            let centre = window.center();
            let mut near: Vec<(f32, usize)> = graph
                .nodes
                .iter()
                .enumerate()
                .map(|(i, n)| (Pos2::new(n.position[0], n.position[1]), i))
                .filter(|(p, _)| window.contains(*p))
                .map(|(p, i)| (p.distance_sq(centre), i))
                .collect();
            near.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut included: Vec<usize> = near.into_iter().take(FULL_VIEW_LIMIT).map(|(_, i)| i).collect();
            included.sort_unstable();
            included
        };
        self.snarl = Snarl::new();
        self.ids.clear();
        for index in included {
            let node = &graph.nodes[index];
            let view = ViewNode { id: node.id.clone(), index };
            let id = self.snarl.insert_node(Pos2::new(node.position[0], node.position[1]), view);
            self.ids.insert(node.id.clone(), id);
        }
        for w in &graph.wires {
            if let (Some(&from), Some(&to)) = (self.ids.get(&w.from), self.ids.get(&w.to)) {
                self.snarl.connect(OutPinId { node: from, output: 0 }, InPinId { node: to, input: 0 });
            }
        }
        self.shown_nodes = self.ids.len();
        self.places.index = graph.nodes.iter().enumerate().rev().map(|(i, n)| (n.id.clone(), i)).collect();
        self.built_for = Some(editor.revisions().structure);
        self.window = (graph.nodes.len() > FULL_VIEW_LIMIT).then_some(window);
    }

    /// Rebuilds the canvas when the structure changed or, for a large graph,
    /// when the view moved well away from the window it was built for.
    fn refresh(&mut self, editor: &Editor, canvas: egui::Rect) {
        // The view, and as much again around it, in graph space.
        let view = self.to_global.inverse() * canvas;
        let window = view.expand2(view.size());
        let moved = self.window.is_some_and(|built| {
            let shift = (built.center() - window.center()).length();
            let zoom = built.width() / window.width().max(1e-3);
            shift > built.width().min(built.height()) * 0.2 || !(0.8..=1.25).contains(&zoom)
        });
        if self.built_for != Some(editor.revisions().structure) || moved {
            self.rebuild(editor, window);
        }
    }

    /// The node under the pointer, if any (its instances are highlighted).
    pub fn hovered(&self) -> Option<&str> {
        self.hovered.as_deref()
    }

    /// Screen pixels per graph unit, as drawn last frame (1 is [`READABLE_ZOOM`]).
    pub fn zoom(&self) -> f32 {
        self.to_global.scaling
    }

    /// Opens the graph readably next frame (a document just opened). It is
    /// framed twice: first from estimated node sizes, then from the sizes
    /// the first frame drew.
    pub fn frame_readably(&mut self) {
        self.frame_readable = 2;
    }

    /// Where a node of the graph is on screen, as last drawn.
    pub fn node_rect(&self, id: &str) -> Option<egui::Rect> {
        self.places.drawn(id)
    }

    fn node_at(&self, at: Pos2) -> Option<String> {
        // The last drawn is on top.
        self.places.drawn.iter().rev().find(|(_, r)| r.contains(at)).map(|(n, _)| n.clone())
    }

    pub fn show(&mut self, ui: &mut Ui, editor: &mut Editor) {
        let total = editor.graph().nodes.len();
        if total > FULL_VIEW_LIMIT {
            ui.weak(format!(
                "showing {} of {total} nodes: those near the view (pan or zoom to see others)",
                self.shown_nodes
            ));
        }
        let canvas = ui.available_rect_before_wrap();
        self.refresh(editor, canvas);
        let (pointer, modifiers, pressed, released, press_origin) = ui.input(|i| {
            let p = &i.pointer;
            (p.interact_pos(), i.modifiers, p.primary_pressed(), p.primary_released(), p.press_origin())
        });
        // A press on a frame's title or a comment takes hold of it; else
        // selection by clicks and boxes, from what the last frame drew. From
        // where the button went down: the pointer may have moved since in
        // the same frame (a browser sends a press and moves together).
        // Only a press the canvas gets: none on a window or menu above it.
        let on_canvas = |p: &Pos2| {
            canvas.contains(*p) && ui.ctx().layer_id_at(*p).is_none_or(|layer| layer.order == egui::Order::Background)
        };
        if pressed && let Some(at) = press_origin.or(pointer).filter(on_canvas) {
            if let Some(handle) = self.handles.iter().rev().find(|h| h.rect.contains(at)) {
                let (graph, places) = (editor.graph(), &self.places);
                let position = |id: &str| places.node(graph, id).map(|n| n.position);
                self.dragging = crate::organisation::Dragging::new(at, &handle.held, graph, position);
                // egui gives a drag to what is under the pointer where it is
                // now, and after a quick move that is the canvas, which would
                // pan: the drag is the handle's, where the button went down.
                if self.dragging.is_some() {
                    ui.ctx().set_dragged_id(handle.widget);
                }
            } else {
                self.pressed_node = self.node_at(at);
                if modifiers.shift && self.pressed_node.is_none() {
                    self.box_from = Some(at);
                }
            }
        }
        let frame = self.frame_target(editor, canvas);
        // Each node's problems, looked up once per frame rather than per node.
        let mut problems: HashMap<String, Vec<greeble_graph::Problem>> = HashMap::new();
        for p in editor.problems() {
            if let Some(node) = p.node.as_ref().filter(|n| n.subgraph.as_deref() == editor.scope()) {
                problems.entry(node.node.clone()).or_default().push(p.clone());
            }
        }
        let frames = crate::organisation::frame_boxes(editor.graph(), |id| {
            self.places.graph_rect(editor.graph(), self.to_global, id)
        });
        if ui.input(|i| i.pointer.secondary_pressed()) {
            self.context_at = pointer.filter(|p| canvas.contains(*p)).map(|p| self.to_global.inverse() * p);
        }
        let mut viewer = Viewer {
            problems,
            frames,
            context_at: self.context_at,
            new_comment: None,
            frame_selection: false,
            editor,
            edits: Vec::new(),
            open_menu: None,
            dropped_wire: None,
            frame,
            to_global: self.to_global,
            rects: Vec::new(),
        };
        let response =
            SnarlWidget::new().id(Id::new(GRAPH_ID)).style(self.style).show(&mut self.snarl, &mut viewer, ui);
        let Viewer {
            mut edits, open_menu, dropped_wire, to_global, rects, frames, new_comment, frame_selection, ..
        } = viewer;
        let (menu_edits, handles) = crate::organisation::show(ui.ctx(), editor.graph(), &frames, to_global, canvas);
        edits.extend(menu_edits);
        self.handles = handles;
        if let Some(dragging) = &self.dragging
            && let Some(now) = ui.input(|i| i.pointer.latest_pos())
        {
            edits.push(dragging.edit(now, to_global.scaling));
        }
        if released || !ui.input(|i| i.pointer.primary_down()) {
            self.dragging = None;
        }
        if let Some(position) = new_comment {
            edits.push(Edit::AddComment { text: "A note".into(), position: [position.x, position.y] });
        }
        self.to_global = to_global;
        self.places.set_drawn(rects);
        let held = ui.input(|i| i.pointer.any_down());
        self.hovered = pointer
            .filter(|p| canvas.contains(*p) && !held && response.contains_pointer())
            .and_then(|p| self.node_at(p));
        if released {
            let dragged = ui.input(|i| i.pointer.press_origin()).zip(pointer).is_some_and(|(a, b)| a.distance(b) > 4.0);
            if let (Some(from), Some(to)) = (self.box_from.take(), pointer) {
                let area = egui::Rect::from_two_pos(from, to);
                let inside: std::collections::HashSet<&str> =
                    self.places.drawn.iter().filter(|(_, r)| area.intersects(*r)).map(|(n, _)| n.as_str()).collect();
                // In document order (drawing order changes as nodes are brought to the top).
                let boxed: Vec<String> = editor
                    .graph()
                    .nodes
                    .iter()
                    .filter(|n| inside.contains(n.id.as_str()))
                    .map(|n| n.id.clone())
                    .collect();
                if modifiers.command {
                    editor.selection_mut().remove_all(&boxed);
                } else {
                    editor.selection_mut().set(boxed);
                }
            } else if !dragged && let Some(id) = self.pressed_node.clone() {
                if modifiers.shift || modifiers.command {
                    editor.selection_mut().toggle(&id);
                } else {
                    editor.selection_mut().select_only(&id);
                }
            } else if !dragged && response.clicked() && !modifiers.any() {
                editor.selection_mut().clear();
            }
        }
        // A library thumbnail dropped here: an instance where it was dropped.
        if let Some(drag) = response.dnd_release_payload::<crate::library::LibraryDrag>()
            && let Some(at) = ui.input(|i| i.pointer.interact_pos())
        {
            let at = self.to_global.inverse() * at;
            if let Some(node) = editor.instance_node(&drag.0, [at.x, at.y]) {
                editor.apply_or_report(Edit::AddNode { node, from: None, to: None });
            }
        }
        let moves = self.moves(editor);
        for edit in edits.into_iter().chain(moves) {
            editor.apply_or_report(edit);
        }
        if released {
            self.pressed_node = None;
        }
        // The canvas shows nodes where the document has them (a frame's drag,
        // an undo and the snarl's own drags all end up there); a canvas whose
        // structure changed this frame is rebuilt next frame instead.
        if self.built_for == Some(editor.revisions().structure) {
            self.sync_positions(editor);
        }
        if let Some(at) = open_menu {
            self.add_menu = Some(AddMenu { at, search: String::new(), wire: None });
        }
        if let Some(wire) = dropped_wire {
            // Where the wire was let go (the snarl's menu position is not in graph space).
            let at = self.to_global.inverse() * pointer.unwrap_or(response.rect.center());
            self.add_menu = Some(AddMenu { at, search: String::new(), wire: Some(wire) });
        }
        // Keyboard: Shift+A, Tab or Space opens the add menu; X or Delete deletes; Shift+D duplicates.
        // Not while a text field (the add menu's search, a name) takes the keys.
        let typing = ui.ctx().egui_wants_keyboard_input();
        let mut frame_selected = frame_selection;
        if (response.contains_pointer() || response.has_focus()) && !typing {
            let (add, delete, duplicate, home, frame) = ui.input(|i| {
                (
                    i.key_pressed(egui::Key::Space)
                        || i.key_pressed(egui::Key::Tab)
                        || (i.modifiers.shift && i.key_pressed(egui::Key::A)),
                    i.key_pressed(egui::Key::Delete) || (!i.modifiers.any() && i.key_pressed(egui::Key::X)),
                    i.modifiers.shift && i.key_pressed(egui::Key::D),
                    i.key_pressed(egui::Key::Home),
                    i.modifiers.command && i.key_pressed(egui::Key::J),
                )
            });
            frame_selected |= frame;
            self.frame_all |= home;
            let selected = editor.selection().nodes().to_vec();
            if add {
                let pointer = ui.input(|i| i.pointer.hover_pos()).unwrap_or(response.rect.center());
                self.add_menu =
                    Some(AddMenu { at: self.to_global.inverse() * pointer, search: String::new(), wire: None });
            }
            if delete && !selected.is_empty() {
                editor.apply_or_report(Edit::RemoveNodes(selected.clone()));
            }
            if duplicate && !selected.is_empty() {
                editor.apply_or_report(Edit::Duplicate { ids: selected, offset: [40.0, 40.0] });
            }
        }
        if frame_selected {
            let nodes = editor.selection().nodes().to_vec();
            editor.apply_or_report(Edit::AddFrame { title: "Frame".into(), nodes });
        }
        self.show_minimap(ui, editor, canvas);
        self.show_add_menu(ui, editor);
    }

    /// Puts every canvas node where the document has it.
    fn sync_positions(&mut self, editor: &Editor) {
        let graph = editor.graph();
        for node in self.snarl.nodes_info_mut() {
            let view = &node.value;
            if let Some(n) = graph.nodes.get(view.index).filter(|n| n.id == view.id) {
                node.pos = Pos2::new(n.position[0], n.position[1]);
            }
        }
    }

    /// The moves of this frame's drag as one edit: the dragged node's
    /// selection moves with it (or the node alone when it is not selected);
    /// anything else the snarl moved goes back.
    fn moves(&mut self, editor: &Editor) -> Option<Edit> {
        let graph = editor.graph();
        let at = |view: &ViewNode| {
            graph.nodes.get(view.index).filter(|n| n.id == view.id).map(|n| Pos2::new(n.position[0], n.position[1]))
        };
        let mut delta = None;
        let mut moved = Vec::new();
        for (pos, view) in self.snarl.nodes_pos() {
            if let Some(was) = at(view) {
                let d = pos - was;
                if d.length() > 0.01 {
                    delta.get_or_insert(d);
                    moved.push(view.id.clone());
                }
            }
        }
        let delta = delta?;
        let dragged = self.pressed_node.clone().filter(|n| moved.contains(n));
        let dragged = dragged.or_else(|| moved.first().cloned())?;
        let group: Vec<String> =
            if editor.selection().contains(&dragged) { editor.selection().nodes().to_vec() } else { vec![dragged] };
        let in_group: std::collections::HashSet<&str> = group.iter().map(String::as_str).collect();
        // Put every node where the document (plus this move) has it.
        for node in self.snarl.nodes_info_mut() {
            if let Some(was) = at(&node.value) {
                node.pos = if in_group.contains(node.value.id.as_str()) { was + delta } else { was };
            }
        }
        let index: HashMap<&str, &greeble_graph::Node> = graph.nodes.iter().map(|n| (n.id.as_str(), n)).collect();
        let moves: Vec<(String, [f32; 2])> = group
            .iter()
            .filter_map(|id| {
                let node = index.get(id.as_str())?;
                Some((id.clone(), [node.position[0] + delta.x, node.position[1] + delta.y]))
            })
            .collect();
        (!moves.is_empty()).then_some(Edit::MoveNodes(moves))
    }

    /// Where to move the view this frame, as the new graph-to-screen transform.
    fn frame_target(&mut self, editor: &Editor, screen: egui::Rect) -> Option<egui::emath::TSTransform> {
        use egui::emath::TSTransform;
        let fit = |target: egui::Rect, zoom: Option<f32>| {
            let fit = (screen.width() / target.width()).min(screen.height() / target.height());
            let scaling = zoom.unwrap_or(fit).clamp(0.2, 2.0);
            TSTransform::new(screen.center().to_vec2() - scaling * target.center().to_vec2(), scaling)
        };
        let (places, to_global, graph) = (&self.places, self.to_global, editor.graph());
        let node_rect = |id: &str| places.graph_rect(graph, to_global, id);
        if let Some(id) = self.frame_node.take() {
            return Some(fit(node_rect(&id)?, Some(1.0)));
        }
        if let Some(at) = self.pan_to.take() {
            let scaling = self.to_global.scaling;
            return Some(TSTransform::new(screen.center().to_vec2() - scaling * at.to_vec2(), scaling));
        }
        let bounds = || places.bounds(graph, to_global).map(|b| b.expand(40.0));
        if std::mem::take(&mut self.frame_all) {
            return bounds().map(|b| fit(b, None));
        }
        if self.frame_readable > 0 {
            self.frame_readable -= 1;
            let bounds = bounds()?;
            let whole = (screen.width() / bounds.width()).min(screen.height() / bounds.height());
            if whole >= READABLE_ZOOM {
                return Some(fit(bounds, Some(whole.min(1.25))));
            }
            // Too big to read whole: readable zoom, the graph's left edge at
            // the canvas's, its entry in the middle (the artist pans on).
            let graph = editor.graph();
            let entry = graph
                .nodes
                .iter()
                .find(|n| matches!(n.kind, NodeKind::Root | NodeKind::Input))
                .and_then(|n| node_rect(&n.id))
                .map_or(bounds.center(), |r| r.center());
            let x = screen.left() - READABLE_ZOOM * bounds.left();
            let y = if READABLE_ZOOM * bounds.height() <= screen.height() {
                screen.center().y - READABLE_ZOOM * bounds.center().y
            } else {
                // No empty room above the graph's top nor below its bottom.
                (screen.center().y - READABLE_ZOOM * entry.y)
                    .min(screen.top() - READABLE_ZOOM * bounds.top())
                    .max(screen.bottom() - READABLE_ZOOM * bounds.bottom())
            };
            return Some(TSTransform::new(egui::vec2(x, y), READABLE_ZOOM));
        }
        if let Some(id) = self.reveal.take() {
            // Pan (keeping the zoom) just enough to bring the node into view.
            let on_screen = self.to_global * node_rect(&id)?;
            let room = screen.shrink(16.0);
            let dx = (room.left() - on_screen.left()).max(0.0) + (room.right() - on_screen.right()).min(0.0);
            let dy = (room.top() - on_screen.top()).max(0.0) + (room.bottom() - on_screen.bottom()).min(0.0);
            if dx != 0.0 || dy != 0.0 {
                return Some(TSTransform::new(self.to_global.translation + egui::vec2(dx, dy), self.to_global.scaling));
            }
        }
        None
    }

    /// The overview of a graph larger than the view, in the canvas's
    /// bottom-right corner: every node as a dot, the view as a frame; a
    /// click or drag in it centres the view there.
    fn show_minimap(&mut self, ui: &Ui, editor: &Editor, canvas: egui::Rect) {
        /// The overview's largest size on screen.
        const SIZE: egui::Vec2 = egui::vec2(180.0, 120.0);
        let graph = editor.graph();
        let Some(nodes) = self.places.bounds(graph, self.to_global) else { return };
        let view = self.to_global.inverse() * canvas;
        // Only when some of the graph is out of view.
        if view.contains_rect(nodes) {
            return;
        }
        let world = nodes.union(view).expand(40.0);
        let scale = (SIZE.x / world.width()).min(SIZE.y / world.height());
        let size = world.size() * scale;
        let map = egui::Rect::from_min_size(canvas.max - size - egui::vec2(10.0, 10.0), size);
        let to_map = |p: Pos2| map.min + (p - world.min) * scale;
        let (places, to_global) = (&self.places, self.to_global);
        let from_map = |p: Pos2| world.min + (p - map.min) / scale;
        // In the canvas's own order (Background), so that windows stay above it.
        let shown = egui::Area::new(Id::new("graph-minimap")).order(egui::Order::Background).fixed_pos(map.min).show(
            ui.ctx(),
            |ui| {
                let (rect, response) = ui.allocate_exact_size(size, egui::Sense::click_and_drag());
                let painter = ui.painter();
                let visuals = ui.visuals();
                painter.rect_filled(rect, 4.0, visuals.extreme_bg_color.gamma_multiply(0.85));
                painter.rect_stroke(rect, 4.0, visuals.widgets.noninteractive.bg_stroke, egui::StrokeKind::Inside);
                let selection = editor.selection();
                // A sample of a huge graph's nodes is as good an overview, and keeps the frame quick.
                let stride = graph.nodes.len().div_ceil(MINIMAP_DOTS);
                for node in graph.nodes.iter().step_by(stride) {
                    let colour = if selection.contains(&node.id) { SELECTED } else { visuals.weak_text_color() };
                    let drawn = places.rect_of(node, to_global);
                    let dot = egui::Rect::from_min_max(to_map(drawn.min), to_map(drawn.max));
                    painter.rect_filled(dot.intersect(rect), 1.0, colour);
                }
                let frame = egui::Rect::from_min_max(to_map(view.min), to_map(view.max)).intersect(rect);
                painter.rect_stroke(
                    frame,
                    2.0,
                    egui::Stroke::new(1.5, visuals.strong_text_color()),
                    egui::StrokeKind::Inside,
                );
                crate::layout::record(ui.ctx(), "graph/minimap", rect);
                if let Some(at) = response.interact_pointer_pos().filter(|_| response.clicked() || response.dragged()) {
                    self.pan_to = Some(from_map(at));
                    ui.ctx().request_repaint();
                }
                response.on_hover_text("the whole graph: click or drag to look there");
            },
        );
        // Above the frame titles and comments, which share its order.
        ui.ctx().move_to_top(shown.response.layer_id);
    }

    /// The searchable add menu. Opened for a dropped wire, it lists only the
    /// nodes that can take the wire (a parent needs an output) and wires the
    /// node made; else the node goes below the active one.
    fn show_add_menu(&mut self, ui: &mut Ui, editor: &mut Editor) {
        let Some(AddMenu { at: pos, mut search, wire }) = self.add_menu.take() else { return };
        let needs_output = matches!(wire, Some(DroppedWire::Above(_)));
        let mut close = false;
        let mut chosen: Option<Choice> = None;
        let subgraphs: Vec<(String, String)> =
            editor.document().subgraphs.iter().map(|s| (s.id.clone(), s.name.clone())).collect();
        let at_screen = self.to_global * pos;
        let title = match &wire {
            Some(DroppedWire::Below(_)) => "Add a node below",
            Some(DroppedWire::Above(_)) => "Add a node above",
            None => "Add node",
        };
        egui::Window::new(title)
            .id(Id::new("greeble-add-menu"))
            .fixed_pos(at_screen)
            .collapsible(false)
            .resizable(false)
            .show(ui.ctx(), |ui| {
                let field = ui.text_edit_singleline(&mut search);
                field.request_focus();
                crate::layout::record(ui.ctx(), "add-menu/search", field.rect);
                let query = search.trim();
                let assets = &editor.document().assets;
                let templates = if query.is_empty() { Template::menu(assets) } else { Template::searchable(assets) };
                let mut matches: Vec<(String, String, Choice)> = templates
                    .into_iter()
                    .filter(|t| t.matches(query) && !(needs_output && t.is_leaf()))
                    .map(|t| (t.label.clone(), t.description.clone(), Choice::Template(Box::new(t))))
                    .collect();
                matches.extend(subgraphs.iter().filter_map(|(id, name)| {
                    let label = format!("Subgraph: {name}");
                    let description = "an instance of this subgraph from the library".to_owned();
                    let matching = query.split_whitespace().all(|w| label.to_lowercase().contains(&w.to_lowercase()));
                    matching.then(|| (label, description, Choice::Subgraph(id.clone())))
                }));
                // Entries whose label has every typed word as a whole word come
                // first: "bolt faces" is "Bolt on faces" before "Bolt on cube_faces".
                matches.sort_by_key(|(label, _, _)| !crate::templates::whole_words_match(label, query));
                egui::ScrollArea::vertical().max_height(320.0).show(ui, |ui| {
                    for (rank, (label, description, choice)) in matches.iter().enumerate() {
                        let entry = ui.button(label);
                        // By rank, so automation can tell which entry Enter takes.
                        crate::layout::record(ui.ctx(), format!("add-menu/{rank}/{label}"), entry.rect);
                        if entry.on_hover_text(description).clicked() {
                            chosen = Some(choice.clone());
                        }
                    }
                });
                if ui.input(|i| i.key_pressed(egui::Key::Enter)) {
                    chosen = matches.first().map(|(_, _, c)| c.clone());
                }
                if ui.input(|i| i.key_pressed(egui::Key::Escape)) || ui.button("Cancel").clicked() {
                    close = true;
                }
            });
        if let Some(choice) = chosen {
            let (parent, child, position) = match &wire {
                // Its pin where the wire was dropped: the node's input for a
                // child (the node to the right), its output for a parent (to the left).
                Some(DroppedWire::Below(from)) => {
                    (editor.graph().node(from).cloned(), None, [pos.x, pos.y - DROPPED_PIN_DEPTH])
                }
                Some(DroppedWire::Above(to)) => {
                    (None, Some(to.clone()), [pos.x - DROPPED_NODE_WIDTH, pos.y - DROPPED_PIN_DEPTH])
                }
                None => {
                    // Wired below the active node, as artists usually want, and placed to its right.
                    let parent = editor
                        .selection()
                        .active()
                        .and_then(|s| editor.graph().node(s).cloned())
                        .filter(|n| !matches!(n.kind, NodeKind::Done | NodeKind::Output));
                    // To the parent's right, below the children it already has (as drawn).
                    let position = parent.as_ref().map_or([pos.x, pos.y], |p| {
                        let graph = editor.graph();
                        let below = graph
                            .children(&p.id)
                            .filter_map(|c| self.places.graph_rect(graph, self.to_global, c))
                            .map(|r| r.bottom() + 20.0)
                            .fold(p.position[1], f32::max);
                        [p.position[0] + 200.0, below]
                    });
                    (parent, None, position)
                }
            };
            let node = match choice {
                Choice::Template(t) => {
                    let id = editor.new_id(t.id_stem());
                    Some(t.node(id, position))
                }
                Choice::Subgraph(id) => editor.instance_node(&id, position),
            };
            if let Some(node) = node {
                let id = node.id.clone();
                if editor.apply_or_report(Edit::AddNode { node, from: parent.map(|p| p.id), to: child }) {
                    self.reveal = Some(id);
                }
            }
        } else if !close {
            self.add_menu = Some(AddMenu { at: pos, search, wire });
        }
    }
}

/// Where the graph's nodes are, for what a frame asks of every node or
/// member (frames' boxes, the graph's bounds, the minimap): lookups, never
/// scans, so a frame's work stays linear in the graph's size.
#[derive(Default)]
struct NodePlaces {
    /// Each node's index in the graph by id (the first with an id), built
    /// with the canvas: valid until the structure changes, which rebuilds it.
    index: HashMap<String, usize>,
    /// Each drawn node's rect on screen last frame, in drawing order (the
    /// last is on top).
    drawn: Vec<(String, egui::Rect)>,
    /// Where each node is in `drawn`.
    drawn_at: HashMap<String, usize>,
}

impl NodePlaces {
    /// About the size of a node in graph space, for one not drawn yet.
    const NODE: egui::Vec2 = egui::vec2(180.0, 100.0);

    fn set_drawn(&mut self, drawn: Vec<(String, egui::Rect)>) {
        self.drawn_at = drawn.iter().enumerate().map(|(i, (id, _))| (id.clone(), i)).collect();
        self.drawn = drawn;
    }

    /// A node's rect on screen as drawn last frame.
    fn drawn(&self, id: &str) -> Option<egui::Rect> {
        self.drawn_at.get(id).map(|&i| self.drawn[i].1)
    }

    fn node<'g>(&self, graph: &'g greeble_graph::Graph, id: &str) -> Option<&'g greeble_graph::Node> {
        self.index.get(id).and_then(|&i| graph.nodes.get(i)).filter(|n| n.id == id)
    }

    /// A node's rect in graph space: at its position, of the size it was
    /// drawn last frame (on screen through `to_global`), or about a node's
    /// size when it was not drawn.
    fn graph_rect(
        &self,
        graph: &greeble_graph::Graph,
        to_global: egui::emath::TSTransform,
        id: &str,
    ) -> Option<egui::Rect> {
        let node = self.node(graph, id)?;
        Some(self.rect_of(node, to_global))
    }

    fn rect_of(&self, node: &greeble_graph::Node, to_global: egui::emath::TSTransform) -> egui::Rect {
        let at = Pos2::new(node.position[0], node.position[1]);
        // The size as drawn, where the document has the node now (it may have moved since).
        let size = self.drawn(&node.id).map(|r| (to_global.inverse() * r).size());
        egui::Rect::from_min_size(at, size.unwrap_or(Self::NODE))
    }

    /// The box around every node of the graph (graph space).
    fn bounds(&self, graph: &greeble_graph::Graph, to_global: egui::emath::TSTransform) -> Option<egui::Rect> {
        let bounds =
            graph.nodes.iter().map(|n| self.rect_of(n, to_global)).fold(egui::Rect::NOTHING, egui::Rect::union);
        bounds.is_positive().then_some(bounds)
    }
}

/// An entry of the add menu.
#[derive(Clone)]
enum Choice {
    Template(Box<Template>),
    Subgraph(String),
}

struct Viewer<'e> {
    editor: &'e mut Editor,
    /// Each node's problems (by id).
    problems: HashMap<String, Vec<greeble_graph::Problem>>,
    edits: Vec<Edit>,
    open_menu: Option<Pos2>,
    /// A wire dropped on empty space this frame.
    dropped_wire: Option<DroppedWire>,
    /// The frames' boxes (graph space), drawn behind the nodes.
    frames: Vec<crate::organisation::FrameBox>,
    /// Where the canvas menu was opened (graph space).
    context_at: Option<Pos2>,
    /// A comment asked for from the canvas menu, where.
    new_comment: Option<Pos2>,
    /// "Frame the selection" was chosen from a node's menu.
    frame_selection: bool,
    frame: Option<egui::emath::TSTransform>,
    to_global: egui::emath::TSTransform,
    /// Each node's rect on screen, in drawing order.
    rects: Vec<(String, egui::Rect)>,
}

/// A pin that records where it is drawn in the layout (`pin-in/ID`, `pin-out/ID`).
struct NamedPin {
    info: PinInfo,
    name: String,
}

impl egui_snarl::ui::SnarlPin for NamedPin {
    fn draw(
        self,
        snarl_style: &SnarlStyle,
        style: &egui::Style,
        rect: egui::Rect,
        painter: &egui::Painter,
    ) -> egui_snarl::ui::PinWireInfo {
        let to_screen = painter.ctx().layer_transform_to_global(painter.layer_id()).unwrap_or_default();
        crate::layout::record(painter.ctx(), self.name, to_screen * rect);
        self.info.draw(snarl_style, style, rect, painter)
    }
}

const FLOW: Color32 = Color32::from_rgb(120, 170, 230);
const VALUE_FLOW: Color32 = Color32::from_rgb(230, 190, 90);

impl Viewer<'_> {
    fn is_reroute(&self, view: &ViewNode) -> bool {
        matches!(self.node(view).map(|n| &n.kind), Some(NodeKind::Reroute))
    }

    /// The document node a canvas node shows (the canvas is rebuilt for the
    /// structure before it is drawn, so its indices hold).
    fn node(&self, view: &ViewNode) -> Option<&greeble_graph::Node> {
        self.editor.graph().nodes.get(view.index).filter(|n| n.id == view.id)
    }
}

impl SnarlViewer<ViewNode> for Viewer<'_> {
    fn current_transform(&mut self, to_global: &mut egui::emath::TSTransform, _snarl: &mut Snarl<ViewNode>) {
        // `to_global` maps graph space to the screen.
        if let Some(target) = self.frame.take() {
            *to_global = target;
        }
        self.to_global = *to_global;
    }

    fn title(&mut self, node: &ViewNode) -> String {
        self.node(node).map_or_else(|| node.id.clone(), |n| n.label().to_owned())
    }

    fn node_frame(
        &mut self,
        default: egui::Frame,
        node: NodeId,
        _inputs: &[InPin],
        _outputs: &[OutPin],
        snarl: &Snarl<ViewNode>,
    ) -> egui::Frame {
        let view = &snarl[node];
        // A reroute: a small round dot.
        let default = if self.is_reroute(view) {
            default.corner_radius(egui::CornerRadius::same(10)).inner_margin(egui::Margin::same(2))
        } else {
            default
        };
        let id = &view.id;
        let selection = self.editor.selection();
        if selection.active() == Some(id.as_str()) {
            default.stroke(egui::Stroke::new(3.0, ACTIVE))
        } else if selection.contains(id) {
            default.stroke(egui::Stroke::new(2.0, SELECTED))
        } else {
            default
        }
    }

    fn inputs(&mut self, node: &ViewNode) -> usize {
        match self.node(node).map(|n| &n.kind) {
            Some(NodeKind::Root | NodeKind::Input) | None => 0,
            _ => 1,
        }
    }

    fn outputs(&mut self, node: &ViewNode) -> usize {
        match self.node(node).map(|n| &n.kind) {
            Some(NodeKind::Done | NodeKind::Output) | None => 0,
            _ => 1,
        }
    }

    fn show_input(
        &mut self,
        pin: &InPin,
        _ui: &mut Ui,
        snarl: &mut Snarl<ViewNode>,
    ) -> impl egui_snarl::ui::SnarlPin + 'static {
        // No label: an input is always what the node is placed on, and the
        // node's width goes to its values (documents space nodes about 180 apart).
        NamedPin { info: PinInfo::circle().with_fill(FLOW), name: format!("pin-in/{}", snarl[pin.id.node].id) }
    }

    fn show_output(
        &mut self,
        pin: &OutPin,
        _ui: &mut Ui,
        snarl: &mut Snarl<ViewNode>,
    ) -> impl egui_snarl::ui::SnarlPin + 'static {
        let view = &snarl[pin.id.node];
        let (id, values) = (&view.id, matches!(self.node(view).map(|n| &n.kind), Some(NodeKind::Values(_))));
        // No label either (the node's width goes to its values): a values
        // node's output is coloured apart, as it runs what is below once per value.
        let info = PinInfo::circle().with_fill(if values { VALUE_FLOW } else { FLOW });
        NamedPin { info, name: format!("pin-out/{id}") }
    }

    fn has_body(&mut self, node: &ViewNode) -> bool {
        !self.is_reroute(node)
    }

    /// A reroute is drawn as a dot: no title, a round frame between its pins.
    fn show_header(
        &mut self,
        node: NodeId,
        _inputs: &[InPin],
        _outputs: &[OutPin],
        ui: &mut Ui,
        snarl: &mut Snarl<ViewNode>,
    ) {
        let view = snarl[node].clone();
        if self.is_reroute(&view) {
            // The header's room, and a target to drag the dot by.
            ui.add_space(4.0);
        } else {
            ui.label(self.title(&view));
        }
    }

    fn show_body(
        &mut self,
        node: NodeId,
        _inputs: &[InPin],
        _outputs: &[OutPin],
        ui: &mut Ui,
        snarl: &mut Snarl<ViewNode>,
    ) {
        let view = snarl[node].clone();
        let Some(lines) = self.node(&view).map(|n| summary(&n.kind)) else { return };
        let problems = self.problems.get(&view.id).cloned().unwrap_or_default();
        let count = self.editor.instance_count(&view.id);
        ui.vertical(|ui| {
            // Long values wrap rather than widen the node over its neighbours
            // (documents space nodes about 180 units apart).
            ui.set_max_width(NODE_TEXT_WIDTH);
            for line in lines {
                ui.add(egui::Label::new(line).wrap());
            }
            if let Some(count) = count {
                ui.weak(instances_label(count));
            }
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

    fn final_node_rect(&mut self, node: NodeId, rect: egui::Rect, ui: &mut Ui, snarl: &mut Snarl<ViewNode>) {
        let id = snarl[node].id.clone();
        // The canvas is a transformed (pannable, zoomable) layer: bring the rect to the screen.
        let to_screen = ui.ctx().layer_transform_to_global(ui.layer_id()).unwrap_or_default();
        let rect = to_screen * rect;
        crate::layout::record(ui.ctx(), format!("node/{id}"), rect);
        self.rects.push((id, rect));
    }

    fn connect(&mut self, from: &OutPin, to: &InPin, snarl: &mut Snarl<ViewNode>) {
        let (from, to) = (snarl[from.id.node].id.clone(), snarl[to.id.node].id.clone());
        self.edits.push(Edit::Connect { from, to });
    }

    fn disconnect(&mut self, from: &OutPin, to: &InPin, snarl: &mut Snarl<ViewNode>) {
        let (from, to) = (snarl[from.id.node].id.clone(), snarl[to.id.node].id.clone());
        self.edits.push(Edit::Disconnect { from, to });
    }

    /// Right-clicking an output pin removes its wires: one undo step, with a message.
    fn drop_outputs(&mut self, pin: &OutPin, snarl: &mut Snarl<ViewNode>) {
        let from = snarl[pin.id.node].id.clone();
        let wires: Vec<Wire> = pin.remotes.iter().map(|r| Wire::new(&from, &snarl[r.node].id)).collect();
        if !wires.is_empty() {
            self.edits.push(Edit::Unwire(wires));
        }
    }

    /// Right-clicking an input pin removes its wires: one undo step, with a message.
    fn drop_inputs(&mut self, pin: &InPin, snarl: &mut Snarl<ViewNode>) {
        let to = snarl[pin.id.node].id.clone();
        let wires: Vec<Wire> = pin.remotes.iter().map(|r| Wire::new(&snarl[r.node].id, &to)).collect();
        if !wires.is_empty() {
            self.edits.push(Edit::Unwire(wires));
        }
    }

    fn has_graph_menu(&mut self, _pos: Pos2, _snarl: &mut Snarl<ViewNode>) -> bool {
        true
    }

    fn show_graph_menu(&mut self, pos: Pos2, ui: &mut Ui, _snarl: &mut Snarl<ViewNode>) {
        // Where the right-click was (the snarl's `pos` is not in graph space).
        let at = self.context_at.unwrap_or(pos);
        if ui.button("Add node…").clicked() {
            self.open_menu = Some(at);
            ui.close();
        }
        if ui.button("Add comment").clicked() {
            self.new_comment = Some(at);
            ui.close();
        }
    }

    /// The frames behind everything, over the canvas's pattern.
    fn draw_background(
        &mut self,
        background: Option<&egui_snarl::ui::BackgroundPattern>,
        viewport: &egui::Rect,
        snarl_style: &SnarlStyle,
        style: &egui::Style,
        painter: &egui::Painter,
        _snarl: &Snarl<ViewNode>,
    ) {
        if let Some(background) = background {
            background.draw(viewport, snarl_style, style, painter);
        }
        crate::organisation::paint_frames(painter, &self.frames);
    }

    fn has_dropped_wire_menu(&mut self, _pins: egui_snarl::ui::AnyPins<'_>, _snarl: &mut Snarl<ViewNode>) -> bool {
        true
    }

    /// A wire dropped on empty space opens the add menu for it (the snarl's
    /// own menu closes at once: the add menu is searchable).
    fn show_dropped_wire_menu(
        &mut self,
        _pos: Pos2,
        ui: &mut Ui,
        pins: egui_snarl::ui::AnyPins<'_>,
        snarl: &mut Snarl<ViewNode>,
    ) {
        let wire = match pins {
            egui_snarl::ui::AnyPins::Out(pins) => pins.first().map(|p| DroppedWire::Below(snarl[p.node].id.clone())),
            egui_snarl::ui::AnyPins::In(pins) => pins.first().map(|p| DroppedWire::Above(snarl[p.node].id.clone())),
        };
        self.dropped_wire = wire;
        ui.close();
    }

    fn has_node_menu(&mut self, _node: &ViewNode) -> bool {
        true
    }

    fn show_node_menu(
        &mut self,
        node: NodeId,
        _inputs: &[InPin],
        _outputs: &[OutPin],
        ui: &mut Ui,
        snarl: &mut Snarl<ViewNode>,
    ) {
        let id = snarl[node].id.clone();
        if ui.button("Duplicate").clicked() {
            self.edits.push(Edit::Duplicate { ids: vec![id.clone()], offset: [40.0, 40.0] });
            ui.close();
        }
        if ui.button("Frame the selection (Ctrl+J)").clicked() {
            self.frame_selection = true;
            ui.close();
        }
        if ui.button("Delete").clicked() {
            self.edits.push(Edit::RemoveNodes(vec![id]));
            ui.close();
        }
    }
}

/// What a node does, in the lines its body shows: its kind and shape, its
/// selection with its counts, and the values that change what it places.
pub fn summary(kind: &NodeKind) -> Vec<String> {
    use greeble_graph::ValueList;
    let list = |nums: &[greeble_graph::Num]| {
        /// A long list shows its first values and how many there are.
        const SHOWN: usize = 4;
        let mut text = nums.iter().take(SHOWN).map(ToString::to_string).collect::<Vec<_>>().join(", ");
        if nums.len() > SHOWN {
            text.push_str(&format!(", … ({} values)", nums.len()));
        }
        text
    };
    match kind {
        NodeKind::Root => vec!["the world".into()],
        NodeKind::Detail(d) => {
            let mut lines = vec![format!("{} on {}", d.shape, selection_with_counts(&d.selection))];
            // Scale and size when they change anything (1 is their default).
            let one = greeble_graph::Vec3Param::splat(1.0);
            let sizes: Vec<String> = [("scale", &d.scale), ("size", &d.size)]
                .into_iter()
                .filter(|(_, v)| **v != one && **v != greeble_graph::Vec3Param::new(1.0, 1.0, 1.0))
                .map(|(name, v)| format!("{name} {v}"))
                .collect();
            if !sizes.is_empty() {
                lines.push(sizes.join(" · "));
            }
            lines
        }
        NodeKind::Values(v) => vec![match &v.values {
            ValueList::List(l) => format!("{} = {}", v.variable, list(l)),
            ValueList::Range(r) => format!("{} = {} values from {} to {}", v.variable, r.count, r.from, r.to),
        }],
        NodeKind::Random(r) if r.weights.is_empty() => vec!["random pick (equal weights)".into()],
        NodeKind::Random(r) => vec![format!("random pick, weights {}", list(&r.weights))],
        NodeKind::Done => vec!["nothing below".into()],
        NodeKind::Instance(i) => {
            let mut lines = vec![format!("subgraph {}", i.subgraph)];
            lines.extend(i.params.iter().map(|(name, value)| format!("{name} = {value}")));
            lines
        }
        NodeKind::Input => vec!["input".into()],
        NodeKind::Output => vec!["output".into()],
        NodeKind::Reroute => Vec::new(),
    }
}

/// A selection's name with the numbers that say how many points it makes
/// and where: "cylinder_loop n=6 h=0.5", "grid up 3×4".
fn selection_with_counts(selection: &greeble_graph::SelectionParam) -> String {
    use greeble_graph::SelectionParam as S;
    let name = selection_name(selection);
    match selection {
        S::CubeFaces { axes } => format!("{name} {axes}"),
        S::CylinderLoop { n, h } => format!("{name} n={n} h={h}"),
        S::SphereLoop { n, p } => format!("{name} n={n} p={p}"),
        S::Grid { face, n, m } => format!("{name} {} {n}×{m}", face.name()),
        S::Row { axis, n } => format!("{name} {} n={n}", format!("{axis:?}").to_lowercase()),
        S::Scatter { n, spacing: Some(spacing), .. } => format!("{name} n={n} spacing {spacing}"),
        S::Scatter { n, .. } => format!("{name} n={n}"),
        S::Faces { min_area: Some(area), .. } => format!("{name} ≥ {area}"),
        S::Edges { min_angle: Some(angle), .. } => format!("{name} ≥ {angle}°"),
        _ => name.to_owned(),
    }
}

/// "1 instance", "12,345 instances".
fn instances_label(count: usize) -> String {
    let digits = count.to_string();
    let mut grouped = String::new();
    for (i, digit) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            grouped.push(',');
        }
        grouped.push(digit);
    }
    format!("{grouped} instance{}", if count == 1 { "" } else { "s" })
}

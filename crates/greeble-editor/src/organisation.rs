//! The node editor's frames and comments: a frame is drawn behind its
//! nodes (a titled, coloured box around wherever they are) and dragged by
//! its title, which moves its nodes; a comment is a note on the canvas,
//! dragged where it helps. Both become [`Edit`]s; what they hold lives in
//! the document's graph (`Graph::frames`, `Graph::comments`).

use eframe::egui::{self, Color32, Id, Pos2, Rect};
use egui::emath::TSTransform;
use greeble_graph::{Edit, Graph, Srgb};

/// Room around a frame's nodes, and the height of its title band (graph units).
const MARGIN: f32 = 16.0;
const TITLE: f32 = 26.0;
/// How wide a comment grows before its text wraps (points).
const COMMENT_WIDTH: f32 = 220.0;
/// At most this many frame titles and this many comments are drawn, those
/// first in the document among the ones in view (each is an egui area: a
/// hostile document piling thousands into view must not stall the frame).
pub const MAX_DRAWN: usize = 200;
/// Titles and comments are areas in the panels' order, above the canvas
/// they belong to (snarl's layer, which is a sublayer of the panel's) and
/// below every window and menu.
const CANVAS_ORDER: egui::Order = egui::Order::Background;

/// A frame as drawn this frame: its id and its box in graph space.
pub struct FrameBox {
    pub id: String,
    pub title: String,
    pub color: Color32,
    pub rect: Rect,
}

fn colour(srgb: Srgb) -> Color32 {
    Color32::from_rgb(srgb.0[0], srgb.0[1], srgb.0[2])
}

/// Each frame's box around its nodes (`node_rect` gives a node's rect in
/// graph space); a frame none of whose nodes exist is not drawn.
pub fn frame_boxes(graph: &Graph, node_rect: impl Fn(&str) -> Option<Rect>) -> Vec<FrameBox> {
    graph
        .frames
        .iter()
        .filter_map(|frame| {
            let around = frame.nodes.iter().filter_map(|n| node_rect(n)).reduce(Rect::union)?;
            let rect = Rect::from_min_max(
                around.min - egui::vec2(MARGIN, MARGIN + TITLE),
                around.max + egui::vec2(MARGIN, MARGIN),
            );
            Some(FrameBox { id: frame.id.clone(), title: frame.title.clone(), color: colour(frame.color), rect })
        })
        .collect()
}

/// Paints the frames' boxes, in graph space, behind the nodes.
pub fn paint_frames(painter: &egui::Painter, frames: &[FrameBox]) {
    for frame in frames {
        painter.rect_filled(frame.rect, 8.0, frame.color.gamma_multiply(0.35));
        painter.rect_stroke(frame.rect, 8.0, egui::Stroke::new(1.5, frame.color), egui::StrokeKind::Inside);
    }
}

/// What a frame's title or a comment moves when dragged.
#[derive(Clone, Debug, PartialEq)]
pub enum Held {
    /// A frame's nodes.
    Frame(String),
    Comment(String),
}

/// What a drag holds: where what it moves was when it began.
#[derive(Clone, Debug)]
enum Grab {
    Frame(Vec<(String, [f32; 2])>),
    Comment { id: String, from: [f32; 2] },
}

/// A frame or comment being dragged: where the button went down (screen)
/// and where what it moves was then. The graph view follows the pointer
/// itself, from the press, so the move is the pointer's exactly.
#[derive(Clone, Debug)]
pub struct Dragging {
    origin: Pos2,
    grab: Grab,
}

impl Dragging {
    /// Takes hold of a frame's nodes or a comment where the button went
    /// down (`origin`, screen); `position` is where a node of the graph is.
    pub fn new(origin: Pos2, held: &Held, graph: &Graph, position: impl Fn(&str) -> Option<[f32; 2]>) -> Option<Self> {
        let grab = match held {
            Held::Frame(id) => {
                let frame = graph.frames.iter().find(|f| f.id == *id)?;
                Grab::Frame(frame.nodes.iter().filter_map(|n| Some((n.clone(), position(n)?))).collect())
            }
            Held::Comment(id) => {
                let comment = graph.comments.iter().find(|c| c.id == *id)?;
                Grab::Comment { id: id.clone(), from: comment.position }
            }
        };
        Some(Dragging { origin, grab })
    }

    /// The edit that puts what is held where the pointer (`now`, screen)
    /// has taken it, at `zoom`.
    pub fn edit(&self, now: Pos2, zoom: f32) -> Edit {
        let by = (now - self.origin) / zoom;
        match &self.grab {
            Grab::Frame(nodes) => {
                Edit::MoveNodes(nodes.iter().map(|(id, p)| (id.clone(), [p[0] + by.x, p[1] + by.y])).collect())
            }
            Grab::Comment { id, from } => {
                Edit::MoveComment { id: id.clone(), position: [from[0] + by.x, from[1] + by.y] }
            }
        }
    }
}

/// A frame's title or a comment as drawn: where it is on screen, its
/// widget, and what a press on it takes hold of.
pub struct Handle {
    pub rect: Rect,
    pub widget: Id,
    pub held: Held,
}

/// The frames' titles (right-click to retitle, recolour or remove one) and
/// the comments (right-click to edit or remove one). Returns
/// the edits made from their menus, and the handles a press may drag (see
/// [`Dragging`]).
pub fn show(
    ctx: &egui::Context,
    graph: &Graph,
    frames: &[FrameBox],
    to_global: TSTransform,
    canvas: Rect,
) -> (Vec<Edit>, Vec<Handle>) {
    let mut edits = Vec::new();
    let mut handles = Vec::new();
    let in_view = frames.iter().filter(|f| canvas.intersects(to_global * f.rect));
    for frame in in_view.take(MAX_DRAWN) {
        let at = to_global * frame.rect.min;
        let area = egui::Area::new(Id::new(("frame-title", &frame.id)))
            .order(CANVAS_ORDER)
            .fixed_pos(at + egui::vec2(8.0, 4.0))
            .constrain_to(canvas);
        area.show(ctx, |ui| {
            let title = if frame.title.is_empty() { "Frame" } else { frame.title.as_str() };
            let label = egui::Label::new(
                egui::RichText::new(format!("▣ {title}")).strong().color(ui.visuals().strong_text_color()),
            )
            .sense(egui::Sense::click_and_drag())
            .selectable(false);
            let response = ui.add(label).on_hover_text("drag to move the frame with its nodes; right-click to edit");
            crate::layout::record(ctx, format!("frame/{}", frame.id), response.rect);
            handles.push(Handle { rect: response.rect, widget: response.id, held: Held::Frame(frame.id.clone()) });
            response.context_menu(|ui| frame_menu(ui, graph, &frame.id, &mut edits));
        });
    }
    let at = |c: &greeble_graph::Comment| to_global * Pos2::new(c.position[0], c.position[1]);
    let in_view = graph.comments.iter().filter(|c| canvas.expand(COMMENT_WIDTH).contains(at(c)));
    for comment in in_view.take(MAX_DRAWN) {
        let at = at(comment);
        let area =
            egui::Area::new(Id::new(("comment", &comment.id))).order(CANVAS_ORDER).fixed_pos(at).constrain_to(canvas);
        area.show(ctx, |ui| {
            let note = egui::Frame::popup(ui.style()).fill(Color32::from_rgb(0xf2, 0xe2, 0x9b)).show(ui, |ui| {
                ui.set_max_width(COMMENT_WIDTH);
                let text = if comment.text.is_empty() { "(empty comment)" } else { comment.text.as_str() };
                ui.add(
                    egui::Label::new(egui::RichText::new(text).color(Color32::from_gray(30))).wrap().selectable(false),
                )
            });
            let response = ui
                .interact(note.response.rect, Id::new(("comment-menu", &comment.id)), egui::Sense::click_and_drag())
                .on_hover_text("drag to move; right-click to edit");
            crate::layout::record(ctx, format!("comment/{}", comment.id), note.response.rect);
            let held = Held::Comment(comment.id.clone());
            handles.push(Handle { rect: note.response.rect, widget: response.id, held });
            response.context_menu(|ui| {
                let mut text = comment.text.clone();
                ui.label("Comment:");
                if ui
                    .add(
                        egui::TextEdit::multiline(&mut text)
                            .char_limit(greeble_graph::MAX_NOTE_CHARS)
                            .desired_width(COMMENT_WIDTH),
                    )
                    .changed()
                {
                    edits.push(Edit::SetComment { id: comment.id.clone(), text });
                }
                if ui.button("Remove comment").clicked() {
                    edits.push(Edit::RemoveComment(comment.id.clone()));
                    ui.close();
                }
            });
        });
    }
    (edits, handles)
}

/// A frame's context menu: its title, its colour, and removing it.
fn frame_menu(ui: &mut egui::Ui, graph: &Graph, id: &str, edits: &mut Vec<Edit>) {
    let Some(frame) = graph.frames.iter().find(|f| f.id == id) else { return };
    let (mut title, mut rgb) = (frame.title.clone(), frame.color.0);
    let mut changed = false;
    ui.horizontal(|ui| {
        ui.label("title");
        changed |= ui.add(egui::TextEdit::singleline(&mut title).char_limit(greeble_graph::MAX_TEXT_CHARS)).changed();
    });
    ui.horizontal(|ui| {
        ui.label("colour");
        changed |= ui.color_edit_button_srgb(&mut rgb).changed();
    });
    if changed {
        edits.push(Edit::SetFrame { id: id.to_owned(), title, color: Srgb(rgb) });
    }
    if ui.button("Remove frame (its nodes stay)").clicked() {
        edits.push(Edit::RemoveFrame(id.to_owned()));
        ui.close();
    }
}

//! Where a selected detail stands: a marker on each of its placements (the
//! points its selection yields on each of its parent's placements), with
//! the normal its `up` was turned onto and a tangent showing how it is
//! turned about that normal, so that an artist sees what a selection and
//! `up` do before adding anything below it. Drawn over the viewport by
//! egui (screen-sized, so tiny details still show).

use eframe::egui::{self, Color32, Pos2, Stroke};
use glam::{Mat4, Vec3};
use greeble_render::OrbitCamera;

use crate::editor::Snapshot;

/// At most this many markers are drawn (the first placements in order).
pub const MAX_MARKERS: usize = 2_000;
/// The normal's colour: magenta, which no default colouring uses.
pub const NORMAL: Color32 = Color32::from_rgb(255, 60, 230);
/// The tangent's colour.
pub const TANGENT: Color32 = Color32::from_rgb(80, 230, 120);

/// What to mark: the placements of one instance origin, and the detail's
/// `up` in its own frame (what lands on the normal).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Marked {
    pub origin: u32,
    pub up: Vec3,
}

/// One placement's marker, in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Marker {
    pub at: Vec3,
    /// Where the detail's `up` points: the normal of the point it stands on.
    pub normal: Vec3,
    /// A direction across the normal in the detail's own frame, as placed.
    pub tangent: Vec3,
}

/// The markers of a snapshot, kept while the snapshot and what is marked stay.
#[derive(Default)]
pub struct Markers {
    key: Option<(u64, Marked)>,
    markers: Vec<Marker>,
    /// How many placements there are (more than drawn when over the cap).
    total: usize,
}

impl Markers {
    /// The markers of `marked` in `snapshot` (computed once per pair).
    pub fn of(&mut self, snapshot: &Snapshot, marked: Marked) -> (&[Marker], usize) {
        if self.key != Some((snapshot.revision, marked)) {
            self.key = Some((snapshot.revision, marked));
            (self.markers, self.total) = collect(snapshot, marked);
        }
        (&self.markers, self.total)
    }
}

/// Each placement of `marked.origin`: the mesh matrix maps the detail's
/// frame (times its size, which a direction's sign and an axis's direction
/// ignore) to the world.
fn collect(snapshot: &Snapshot, marked: Marked) -> (Vec<Marker>, usize) {
    let up = if marked.up.length_squared() > 0.0 { marked.up.normalize() } else { Vec3::Y };
    // Across the normal: the shape's own +Y, or +X when +Y is what was turned onto it.
    let across = if up.cross(Vec3::Y).length_squared() < 1e-6 { Vec3::X } else { Vec3::Y };
    let mut markers = Vec::new();
    let mut total = 0;
    for (_, batch) in snapshot.evaluation.instances.batches() {
        for (transform, info) in batch.transforms().iter().zip(batch.info()) {
            if info.origin != marked.origin {
                continue;
            }
            total += 1;
            if markers.len() < MAX_MARKERS {
                markers.push(marker(transform, up, across));
            }
        }
    }
    (markers, total)
}

fn marker(transform: &Mat4, up: Vec3, across: Vec3) -> Marker {
    Marker {
        at: transform.w_axis.truncate(),
        normal: transform.transform_vector3(up).normalize_or_zero(),
        tangent: transform.transform_vector3(across).normalize_or_zero(),
    }
}

/// Draws `markers` over the viewport `rect` as `camera` sees them: a dot,
/// a normal 24 points long and a tangent 12 long, whatever the detail's size.
pub fn paint(painter: &egui::Painter, rect: egui::Rect, camera: &OrbitCamera, scene_radius: f32, markers: &[Marker]) {
    let view_projection = camera.view_projection(rect.width() / rect.height().max(1.0), scene_radius);
    let to_screen = |p: Vec3| -> Option<Pos2> {
        let clip = view_projection * p.extend(1.0);
        (clip.w > 1e-6).then(|| {
            let ndc = clip.truncate() / clip.w;
            Pos2::new(rect.min.x + (ndc.x + 1.0) * 0.5 * rect.width(), rect.min.y + (1.0 - ndc.y) * 0.5 * rect.height())
        })
    };
    // A step small against the scene, to find which way a direction goes on screen.
    let step = scene_radius * 1e-3;
    let towards = |from: Pos2, at: Vec3, direction: Vec3, length: f32| -> Option<Pos2> {
        let to = to_screen(at + direction * step)?;
        let on_screen = (to - from).normalized();
        (on_screen.length() > 0.5).then(|| from + on_screen * length)
    };
    let eye = camera.eye();
    // Markers are drawn over the scene without its depth; those on surfaces
    // facing away (the far side of a part) are drawn faint, after the
    // others, so that the near ones read on top.
    let far_then_near = [true, false].into_iter().flat_map(|faint| markers.iter().map(move |m| (m, faint)));
    for (m, faint) in far_then_near.filter(|(m, faint)| m.faces(eye) != *faint) {
        let Some(at) = to_screen(m.at).filter(|p| rect.expand(24.0).contains(*p)) else { continue };
        let tone = |colour: Color32| if faint { colour.gamma_multiply(FAR_SIDE_OPACITY) } else { colour };
        if let Some(end) = towards(at, m.at, m.tangent, 12.0) {
            painter.line_segment([at, end], Stroke::new(2.0, tone(TANGENT)));
        }
        if let Some(end) = towards(at, m.at, m.normal, 24.0) {
            painter.line_segment([at, end], Stroke::new(2.5, tone(NORMAL)));
            painter.circle_filled(end, 2.5, tone(NORMAL));
        }
        painter.circle(at, 3.5, tone(Color32::WHITE), Stroke::new(1.0, tone(Color32::from_black_alpha(200))));
    }
}

/// How opaque a marker on a surface facing away from the camera is drawn.
pub const FAR_SIDE_OPACITY: f32 = 0.3;

impl Marker {
    /// Whether the surface the marker stands on faces a camera at `eye`
    /// (a marker without a normal counts as facing it).
    pub fn faces(&self, eye: Vec3) -> bool {
        self.normal.dot(eye - self.at) >= 0.0
    }
}

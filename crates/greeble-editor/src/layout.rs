//! Where named parts of the UI were drawn this frame (graph nodes and their
//! pins, menu entries, property fields), so that automation finds them by
//! name rather than by coordinates: in the browser the app mirrors them
//! into the page's hidden `#layout` element as JSON (`name: [x, y, w, h]`
//! in CSS pixels). Drawing code records; nothing else reads it.

use eframe::egui;

/// The names and rects recorded this frame, in drawing order.
#[derive(Clone, Default)]
struct Recorded(Vec<(String, egui::Rect)>);

fn id() -> egui::Id {
    egui::Id::new("greeble-layout")
}

/// Records where `name` was drawn (screen coordinates, in points).
pub fn record(ctx: &egui::Context, name: impl Into<String>, rect: egui::Rect) {
    let name = name.into();
    ctx.data_mut(|d| d.get_temp_mut_or_default::<Recorded>(id()).0.push((name, rect)));
}

/// What was recorded since the last call (the last frame's layout).
pub fn take(ctx: &egui::Context) -> Vec<(String, egui::Rect)> {
    ctx.data_mut(|d| std::mem::take(&mut d.get_temp_mut_or_default::<Recorded>(id()).0))
}

/// The layout as JSON: each name with `[x, y, width, height]` (egui's
/// points, which are the page's CSS pixels).
pub fn to_json(entries: &[(String, egui::Rect)]) -> String {
    let map: serde_json::Map<String, serde_json::Value> = entries
        .iter()
        .map(|(name, r)| {
            let values = [r.min.x, r.min.y, r.width(), r.height()].map(|v| (v * 10.0).round() / 10.0);
            (name.clone(), serde_json::json!(values))
        })
        .collect();
    serde_json::Value::Object(map).to_string()
}

//! Long lists in a panel drawn by the rows in view only (a document's
//! library, a random node's weights, a values node's list): what a frame
//! costs stays what it shows, whatever the document lists.

use eframe::egui::{self, Ui};

/// Draws rows `0..count` with `row`, only those in view: a row out of view
/// takes the height it had when last drawn (kept in egui's memory; before
/// that, `estimate` points), so the
/// scroll bar stays put while a library of thousands costs a frame only
/// the rows it shows (and a sum of the others' heights).
pub fn in_view(ui: &mut Ui, salt: &str, count: usize, estimate: f32, mut row: impl FnMut(&mut Ui, usize)) {
    let id = ui.id().with(salt);
    let mut heights: Vec<f32> = ui.data_mut(|d| std::mem::take(d.get_temp_mut_or_default::<Vec<f32>>(id)));
    heights.resize(count, estimate);
    let spacing = ui.spacing().item_spacing.y;
    let clip = ui.clip_rect();
    let mut skipped = 0.0;
    for (k, height) in heights.iter_mut().enumerate() {
        let top = ui.cursor().top() + skipped;
        if top > clip.bottom() || top + *height < clip.top() {
            skipped += *height + spacing;
            continue;
        }
        if skipped > 0.0 {
            ui.allocate_space(egui::vec2(ui.available_width(), skipped - spacing));
            skipped = 0.0;
        }
        // Drawn straight into `ui` (a scope would add spacing): its height is
        // how far it moved the cursor, less the spacing after it.
        let before = ui.cursor().top();
        row(ui, k);
        *height = (ui.cursor().top() - before - spacing).max(0.0);
    }
    if skipped > 0.0 {
        ui.allocate_space(egui::vec2(ui.available_width(), skipped - spacing));
    }
    ui.data_mut(|d| d.insert_temp(id, heights));
}

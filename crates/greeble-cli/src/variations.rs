//! `greeble variations`: variants of a document (docs/variations.md)
//! written as `DIR/variant-NN.json`, with a contact sheet
//! (`DIR/contact-sheet.png`): each variant rendered in a grid, labelled with
//! its number.

use std::path::Path;

use greeble_graph::variations::{Pins, VariationError, VariationSettings, check, each_variation};
use greeble_graph::{Compiled, Document};

/// A contact sheet's tile: a render and, below it, its label.
const TILE: [u32; 2] = [256, 192];
const LABEL_HEIGHT: u32 = 22;
/// The sheet's background and the labels' ink.
const PAPER: [u8; 4] = [24, 26, 30, 255];
const INK: [u8; 4] = [230, 232, 236, 255];

/// Reads `--pin` values: a node id, or `ID:LABEL` for one of its numbers.
pub fn pins(values: &[String]) -> Pins {
    let mut pins = Pins::default();
    for value in values {
        match value.split_once(':') {
            Some((node, label)) => pins.numbers.insert((node.to_owned(), label.to_owned())),
            None => pins.nodes.insert(value.clone()),
        };
    }
    pins
}

/// Writes the variants and (unless `sheet` is false) their contact sheet;
/// returns one line per variant saying what changed.
pub fn write(
    parents: &[Document],
    settings: &VariationSettings,
    dir: &Path,
    sheet: bool,
) -> Result<Vec<String>, String> {
    check(parents, settings).map_err(|e| e.to_string())?;
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot make {}: {e}", dir.display()))?;
    let mut sheet = sheet.then(|| ContactSheet::new(settings.count)).transpose()?;
    let mut lines = Vec::with_capacity(settings.count);
    each_variation(parents, settings, |variant, compiled, evaluation| {
        let k = lines.len();
        let name = format!("variant-{:02}.json", k + 1);
        crate::atomic_write(&dir.join(&name), |file| {
            std::io::Write::write_all(file, variant.document.to_json().as_bytes())
        })
        .map_err(|e| Message(e.message()))?;
        if let Some(sheet) = &mut sheet {
            sheet.draw(k, compiled, evaluation).map_err(Message)?;
        }
        let changes = if variant.changes.is_empty() { "as it was".to_owned() } else { variant.changes.join("; ") };
        lines.push(format!("{name}: {changes}"));
        Ok(())
    })
    .map_err(|Message(m)| m)?;
    if let Some(sheet) = sheet {
        crate::write_png(&dir.join("contact-sheet.png"), sheet.size, &sheet.pixels).map_err(|e| e.message())?;
    }
    Ok(lines)
}

/// The command's error message (variations' own errors in their words).
struct Message(String);

impl From<VariationError> for Message {
    fn from(e: VariationError) -> Message {
        Message(e.to_string())
    }
}

/// The variants rendered in a grid (as square as it goes), each labelled
/// `#N` below its render, drawn as they are made.
struct ContactSheet {
    offscreen: greeble_render::Offscreen,
    columns: u32,
    size: [u32; 2],
    /// RGBA.
    pixels: Vec<u8>,
}

impl ContactSheet {
    fn new(count: usize) -> Result<ContactSheet, String> {
        let count = count.max(1) as u32;
        let columns = (1..=count).find(|c| c * c >= count).unwrap_or(1);
        let rows = count.div_ceil(columns);
        let size = [columns * TILE[0], rows * (TILE[1] + LABEL_HEIGHT)];
        let offscreen = greeble_render::Offscreen::new().map_err(|e| e.to_string())?;
        Ok(ContactSheet { offscreen, columns, size, pixels: PAPER.repeat((size[0] * size[1]) as usize) })
    }

    /// Draws variant `k` (from 0) into its tile.
    fn draw(&mut self, k: usize, compiled: &Compiled, evaluation: &greeble::Evaluation) -> Result<(), String> {
        let tile =
            crate::render_pixels(&mut self.offscreen, compiled, evaluation, TILE, None, crate::ColorsArg::Material)
                .map_err(|e| e.message())?;
        let (column, row) = (k as u32 % self.columns, k as u32 / self.columns);
        let origin = [column * TILE[0], row * (TILE[1] + LABEL_HEIGHT)];
        let stride = (TILE[0] * 4) as usize;
        for y in 0..TILE[1] {
            let from = (y * TILE[0] * 4) as usize;
            let to = (((origin[1] + y) * self.size[0] + origin[0]) * 4) as usize;
            self.pixels[to..to + stride].copy_from_slice(&tile[from..from + stride]);
        }
        draw_text(&mut self.pixels, self.size[0], [origin[0] + 8, origin[1] + TILE[1] + 4], &format!("#{}", k + 1));
        Ok(())
    }
}

/// 5 x 7 glyphs for the labels, one row per byte (bit 4 is the left column).
fn glyph(c: char) -> Option<[u8; 7]> {
    Some(match c {
        '0' => [0x0e, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0e],
        '1' => [0x04, 0x0c, 0x04, 0x04, 0x04, 0x04, 0x0e],
        '2' => [0x0e, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1f],
        '3' => [0x1f, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0e],
        '4' => [0x02, 0x06, 0x0a, 0x12, 0x1f, 0x02, 0x02],
        '5' => [0x1f, 0x10, 0x1e, 0x01, 0x01, 0x11, 0x0e],
        '6' => [0x06, 0x08, 0x10, 0x1e, 0x11, 0x11, 0x0e],
        '7' => [0x1f, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08],
        '8' => [0x0e, 0x11, 0x11, 0x0e, 0x11, 0x11, 0x0e],
        '9' => [0x0e, 0x11, 0x11, 0x0f, 0x01, 0x02, 0x0c],
        '#' => [0x0a, 0x0a, 0x1f, 0x0a, 0x1f, 0x0a, 0x0a],
        _ => return None,
    })
}

/// Draws `text` at `at` (top left, pixels) in the labels' glyphs, twice
/// their size; characters without a glyph are left out.
fn draw_text(pixels: &mut [u8], width: u32, at: [u32; 2], text: &str) {
    const SCALE: u32 = 2;
    let mut x = at[0];
    for rows in text.chars().filter_map(glyph) {
        for (row, bits) in rows.iter().enumerate() {
            for column in 0..5 {
                if bits & (0x10 >> column) == 0 {
                    continue;
                }
                for dy in 0..SCALE {
                    for dx in 0..SCALE {
                        let (px, py) = (x + column * SCALE + dx, at[1] + row as u32 * SCALE + dy);
                        let i = ((py * width + px) * 4) as usize;
                        if let Some(pixel) = pixels.get_mut(i..i + 4) {
                            pixel.copy_from_slice(&INK);
                        }
                    }
                }
            }
        }
        x += 6 * SCALE;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_are_drawn_in_ink_where_their_glyphs_are() {
        let width = 40;
        let mut pixels = PAPER.repeat((width * 20) as usize);
        draw_text(&mut pixels, width, [1, 1], "#1");
        let ink = |x: u32, y: u32| pixels[((y * width + x) * 4) as usize..][..4] == INK;
        // '#': its top row has columns 1 and 3 set (2 px each at scale 2).
        assert!(ink(1 + 2, 1) && ink(1 + 6, 1) && !ink(1, 1));
        // '1' starts 12 px on: its top row is column 2 only.
        assert!(ink(13 + 4, 1) && !ink(13, 1));
        let inked = pixels.chunks(4).filter(|p| *p == INK).count();
        // 20 set cells in '#' and 10 in '1', 4 pixels each.
        assert_eq!(inked, (20 + 10) * 4);
    }
}

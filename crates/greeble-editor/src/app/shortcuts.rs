//! Keyboard shortcuts and clipboard events that act on the document (undo,
//! redo, group, ungroup, copy, cut, paste). Text fields keep their own: a
//! focused field gets Ctrl+Z and paste.

use eframe::egui::{self, Key, KeyboardShortcut, Modifiers};
use greeble_graph::{Edit, NodeKind, refactor};

use super::App;
use crate::notices::Level;

const UNDO: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::Z);
const REDO: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND.plus(Modifiers::SHIFT), Key::Z);
const REDO_Y: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::Y);
const GROUP: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::G);
const UNGROUP: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND.plus(Modifiers::SHIFT), Key::G);
const SAVE: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::S);
const OPEN: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::O);

/// Tab over the node editor opens its add menu, as in Blender: egui would
/// instead move the keyboard focus to the first field (the title), so the
/// move is cancelled before anything takes the focus.
pub(super) fn keep_tab_for_the_graph(ctx: &egui::Context, graph: egui::Rect) {
    let over_graph = ctx.input(|i| i.pointer.hover_pos().is_some_and(|p| graph.contains(p)));
    let tab =
        ctx.input(|i| i.events.iter().any(|e| matches!(e, egui::Event::Key { key: Key::Tab, pressed: true, .. })));
    if over_graph && tab && ctx.memory(|m| m.focused().is_none()) {
        ctx.memory_mut(|m| m.move_focus(egui::FocusDirection::None));
    }
}

impl App {
    pub(super) fn shortcuts(&mut self, ctx: &egui::Context) {
        if ctx.memory(|m| m.focused().is_some()) || self.group_dialog.is_some() || self.pending_open.is_some() {
            return;
        }
        // Count the presses: at a low frame rate several arrive in one frame.
        let presses = |shortcuts: &[KeyboardShortcut]| {
            ctx.input_mut(|i| {
                shortcuts.iter().map(|s| i.count_and_consume_key(s.modifiers, s.logical_key)).sum::<usize>()
            })
        };
        for _ in 0..presses(&[REDO, REDO_Y]) {
            if !self.editor.redo() {
                self.editor.notify(Level::Info, "nothing to redo");
            }
        }
        for _ in 0..presses(&[UNDO]) {
            if !self.editor.undo() {
                self.editor.notify(Level::Info, "nothing to undo");
            }
        }
        if ctx.input_mut(|i| i.consume_shortcut(&SAVE)) {
            self.save();
        }
        if ctx.input_mut(|i| i.consume_shortcut(&OPEN)) {
            self.pick_file();
        }
        let (ungroup, group) = ctx.input_mut(|i| (i.consume_shortcut(&UNGROUP), i.consume_shortcut(&GROUP)));
        if ungroup {
            self.ungroup();
        } else if group {
            self.open_group_dialog();
        }
        let events = ctx.input(|i| i.events.clone());
        for event in events {
            match event {
                egui::Event::Copy | egui::Event::Cut => self.copy_nodes(ctx, matches!(event, egui::Event::Cut)),
                egui::Event::Paste(text) => {
                    self.editor.apply_or_report(Edit::Paste { text, offset: [60.0, 60.0] });
                }
                _ => {}
            }
        }
    }

    /// Ungroups the active node (a subgraph instance).
    pub(super) fn ungroup(&mut self) {
        match self.editor.selection().active().map(str::to_owned) {
            Some(id) => {
                self.editor.apply_or_report(Edit::Ungroup(id));
            }
            None => self.editor.notify(Level::Warning, "select a subgraph instance to ungroup"),
        }
    }

    /// Puts the selected nodes (with their wires and subgraphs) on the system clipboard as JSON.
    pub(super) fn copy_nodes(&mut self, ctx: &egui::Context, cut: bool) {
        let ids = self.editor.selection().nodes().to_vec();
        match refactor::copy_fragment(self.editor.document(), self.editor.graph(), &ids) {
            Some(text) => {
                ctx.copy_text(text);
                self.editor.notify(Level::Info, format!("copied {} node(s)", ids.len()));
                if cut {
                    // The graph's start (root or input) is never copied, so it is not cut either.
                    let index = greeble_graph::index::GraphIndex::new(self.editor.graph());
                    let removable = ids
                        .into_iter()
                        .filter(|id| {
                            index.node_by_id(id).is_some_and(|n| !matches!(n.kind, NodeKind::Root | NodeKind::Input))
                        })
                        .collect();
                    self.editor.apply_or_report(Edit::RemoveNodes(removable));
                }
            }
            None => self.editor.notify(Level::Warning, "select nodes to copy first"),
        }
    }
}

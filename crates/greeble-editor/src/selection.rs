//! The one selection of the graph being edited: the nodes every command
//! acts on (Delete, Ctrl+G, Ctrl+C, the add menu's parent), in the order
//! they were selected. The last one is the active node (as in Blender):
//! the properties panel shows it and it is drawn distinct from the others.
//!
//! Every frame asks whether each drawn node is selected, and a selection
//! may hold a whole graph (Ctrl+A, a box around thousands), so membership
//! is a set lookup and every change is linear in what it touches.

use std::collections::HashSet;

use greeble_graph::Graph;

#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Selection {
    /// In selection order, the active one last.
    nodes: Vec<String>,
    /// The same ids, for membership.
    members: HashSet<String>,
}

impl Selection {
    /// The selected node ids, the active one last.
    pub fn nodes(&self) -> &[String] {
        &self.nodes
    }

    /// The active node: the one selected last.
    pub fn active(&self) -> Option<&str> {
        self.nodes.last().map(String::as_str)
    }

    pub fn contains(&self, id: &str) -> bool {
        self.members.contains(id)
    }

    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// A plain click: only this node.
    pub fn select_only(&mut self, id: &str) {
        self.set(vec![id.to_owned()]);
    }

    /// A Shift or Ctrl click: an unselected node is added (and becomes
    /// active), a selected one becomes active, the active one is deselected.
    pub fn toggle(&mut self, id: &str) {
        if self.members.insert(id.to_owned()) {
            self.nodes.push(id.to_owned());
            return;
        }
        match self.nodes.iter().position(|n| n == id) {
            None => {}
            Some(i) if i + 1 == self.nodes.len() => {
                self.nodes.pop();
                self.members.remove(id);
            }
            Some(i) => {
                let node = self.nodes.remove(i);
                self.nodes.push(node);
            }
        }
    }

    /// Adds nodes (a box selection with Shift); the last added becomes active.
    pub fn extend(&mut self, ids: impl IntoIterator<Item = String>) {
        let added: Vec<String> = ids.into_iter().collect();
        let mut nodes = std::mem::take(&mut self.nodes);
        nodes.extend(added);
        // Each node where it was added last, so the last added is active.
        let mut seen = HashSet::new();
        let mut order: Vec<String> = nodes.into_iter().rev().filter(|n| seen.insert(n.clone())).collect();
        order.reverse();
        self.nodes = order;
        self.members = seen;
    }

    /// Removes nodes (a box selection with Ctrl).
    pub fn remove_all(&mut self, ids: &[String]) {
        for id in ids {
            self.members.remove(id);
        }
        let members = &self.members;
        self.nodes.retain(|n| members.contains(n));
    }

    /// Exactly these nodes, the last active.
    pub fn set(&mut self, ids: Vec<String>) {
        let mut members = HashSet::with_capacity(ids.len());
        self.nodes = ids;
        self.nodes.retain(|n| members.insert(n.clone()));
        self.members = members;
    }

    pub fn clear(&mut self) {
        self.nodes.clear();
        self.members.clear();
    }

    /// Forgets nodes the graph no longer has (after undo, delete).
    pub fn retain_existing(&mut self, graph: &Graph) {
        let ids: HashSet<&str> = graph.nodes.iter().map(|n| n.id.as_str()).collect();
        self.nodes.retain(|n| ids.contains(n.as_str()));
        self.members.retain(|n| ids.contains(n.as_str()));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ids(s: &Selection) -> Vec<&str> {
        s.nodes().iter().map(String::as_str).collect()
    }

    #[test]
    fn a_click_replaces_and_a_modified_click_adds_then_activates_then_removes() {
        let mut s = Selection::default();
        s.extend(["a".to_owned(), "b".to_owned()]);
        assert_eq!(s.active(), Some("b"));
        s.select_only("c");
        assert_eq!(ids(&s), ["c"], "a click replaces a box selection");
        s.toggle("a");
        assert_eq!((ids(&s), s.active()), (vec!["c", "a"], Some("a")));
        s.toggle("c");
        assert_eq!(s.active(), Some("c"), "a selected node becomes active");
        s.toggle("c");
        assert_eq!(ids(&s), ["a"], "the active node is deselected");
        assert!(!s.contains("c") && s.contains("a"));
    }

    #[test]
    fn extending_keeps_each_node_once_where_it_was_added_last() {
        let mut s = Selection::default();
        s.set(vec!["a".into(), "b".into(), "a".into()]);
        assert_eq!(ids(&s), ["a", "b"], "a repeated id is kept where it came first");
        s.extend(["c".to_owned(), "a".to_owned()]);
        assert_eq!((ids(&s), s.active()), (vec!["b", "c", "a"], Some("a")));
        s.remove_all(&["b".to_owned(), "z".to_owned()]);
        assert_eq!(ids(&s), ["c", "a"]);
        assert!(!s.contains("b") && s.contains("c"));
        s.clear();
        assert!(s.is_empty() && !s.contains("a"));
    }
}

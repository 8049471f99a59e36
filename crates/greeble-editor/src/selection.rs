//! The one selection of the graph being edited: the nodes every command
//! acts on (Delete, Ctrl+G, Ctrl+C, the add menu's parent), in the order
//! they were selected. The last one is the active node (as in Blender):
//! the properties panel shows it and it is drawn distinct from the others.

use greeble_graph::Graph;

#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Selection {
    nodes: Vec<String>,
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
        self.nodes.iter().any(|n| n == id)
    }

    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// A plain click: only this node.
    pub fn select_only(&mut self, id: &str) {
        self.nodes.clear();
        self.nodes.push(id.to_owned());
    }

    /// A Shift or Ctrl click: an unselected node is added (and becomes
    /// active), a selected one becomes active, the active one is deselected.
    pub fn toggle(&mut self, id: &str) {
        match self.nodes.iter().position(|n| n == id) {
            None => self.nodes.push(id.to_owned()),
            Some(i) if i + 1 == self.nodes.len() => {
                self.nodes.pop();
            }
            Some(i) => {
                let node = self.nodes.remove(i);
                self.nodes.push(node);
            }
        }
    }

    /// Adds nodes (a box selection with Shift); the last added becomes active.
    pub fn extend(&mut self, ids: impl IntoIterator<Item = String>) {
        for id in ids {
            self.nodes.retain(|n| *n != id);
            self.nodes.push(id);
        }
    }

    /// Removes nodes (a box selection with Ctrl).
    pub fn remove_all(&mut self, ids: &[String]) {
        self.nodes.retain(|n| !ids.contains(n));
    }

    /// Exactly these nodes, the last active.
    pub fn set(&mut self, ids: Vec<String>) {
        self.nodes = ids;
        let mut seen = std::collections::HashSet::new();
        self.nodes.retain(|n| seen.insert(n.clone()));
    }

    pub fn clear(&mut self) {
        self.nodes.clear();
    }

    /// Forgets nodes the graph no longer has (after undo, delete).
    pub fn retain_existing(&mut self, graph: &Graph) {
        let ids: std::collections::HashSet<&str> = graph.nodes.iter().map(|n| n.id.as_str()).collect();
        self.nodes.retain(|n| ids.contains(n.as_str()));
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
    }
}

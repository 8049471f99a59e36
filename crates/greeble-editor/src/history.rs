//! Undo and redo. A step stores what an edit changed, not a copy of the
//! document: each list of the document (main-graph nodes, wires, frames,
//! comments, subgraphs) keeps only the run that differs between before and after (a splice;
//! assets are shared, so a splice of them holds no copy of a mesh), so
//! dragging one parameter costs one node per step, whatever the document's
//! size. Steps that continue one gesture (a drag, typing in one field) merge
//! into one until the gesture is sealed. The history is bounded in steps and
//! in the items it holds; the oldest steps go first.

use greeble_graph::{Asset, Comment, Document, Frame, Graph, Node, Settings, Subgraph, Wire};

/// At most this many steps are kept.
pub const MAX_STEPS: usize = 500;
/// At most this many nodes, wires and subgraphs are held by all steps together.
pub const MAX_ITEMS: usize = 200_000;

/// The run of a list that differs between two versions: `before[..]` at
/// `at` became `after[..]`.
#[derive(Clone, Debug, PartialEq)]
struct Splice<T> {
    at: usize,
    before: Vec<T>,
    after: Vec<T>,
}

impl<T: Clone + PartialEq> Splice<T> {
    /// The splice turning `a` into `b`, or `None` when they are equal.
    fn between(a: &[T], b: &[T]) -> Option<Splice<T>> {
        let prefix = a.iter().zip(b).take_while(|(x, y)| x == y).count();
        if prefix == a.len() && prefix == b.len() {
            return None;
        }
        let suffix = a[prefix..].iter().rev().zip(b[prefix..].iter().rev()).take_while(|(x, y)| x == y).count();
        Some(Splice {
            at: prefix,
            before: a[prefix..a.len() - suffix].to_vec(),
            after: b[prefix..b.len() - suffix].to_vec(),
        })
    }

    /// Turns `before` into `after` (`forward`), or back.
    fn apply(&self, list: &mut Vec<T>, forward: bool) {
        let (from, to) = if forward { (&self.before, &self.after) } else { (&self.after, &self.before) };
        list.splice(self.at..self.at + from.len(), to.iter().cloned());
    }

    fn items(&self) -> usize {
        self.before.len() + self.after.len()
    }
}

/// What one step changed in a document.
#[derive(Clone, Debug, PartialEq)]
struct Change {
    name: Option<(String, String)>,
    settings: Option<(Settings, Settings)>,
    nodes: Option<Splice<Node>>,
    wires: Option<Splice<Wire>>,
    frames: Option<Splice<Frame>>,
    comments: Option<Splice<Comment>>,
    subgraphs: Option<Splice<Subgraph>>,
    assets: Option<Splice<Asset>>,
}

impl Change {
    fn between(a: &Document, b: &Document) -> Option<Change> {
        let change = Change {
            name: (a.name != b.name).then(|| (a.name.clone(), b.name.clone())),
            settings: (a.settings != b.settings).then(|| (a.settings.clone(), b.settings.clone())),
            nodes: Splice::between(&a.graph.nodes, &b.graph.nodes),
            wires: Splice::between(&a.graph.wires, &b.graph.wires),
            frames: Splice::between(&a.graph.frames, &b.graph.frames),
            comments: Splice::between(&a.graph.comments, &b.graph.comments),
            subgraphs: Splice::between(&a.subgraphs, &b.subgraphs),
            assets: Splice::between(&a.assets, &b.assets),
        };
        let empty = change.name.is_none()
            && change.settings.is_none()
            && change.nodes.is_none()
            && change.wires.is_none()
            && change.frames.is_none()
            && change.comments.is_none()
            && change.subgraphs.is_none()
            && change.assets.is_none();
        (!empty).then_some(change)
    }

    /// Redoes the change on `doc` (`forward`), or undoes it.
    fn apply(&self, doc: &mut Document, forward: bool) {
        fn side<T: Clone>((before, after): &(T, T), forward: bool) -> T {
            if forward { after.clone() } else { before.clone() }
        }
        if let Some(name) = &self.name {
            doc.name = side(name, forward);
        }
        if let Some(settings) = &self.settings {
            doc.settings = side(settings, forward);
        }
        let Graph { nodes, wires, frames, comments } = &mut doc.graph;
        self.nodes.iter().for_each(|s| s.apply(nodes, forward));
        self.wires.iter().for_each(|s| s.apply(wires, forward));
        self.frames.iter().for_each(|s| s.apply(frames, forward));
        self.comments.iter().for_each(|s| s.apply(comments, forward));
        self.subgraphs.iter().for_each(|s| s.apply(&mut doc.subgraphs, forward));
        self.assets.iter().for_each(|s| s.apply(&mut doc.assets, forward));
    }

    /// Nodes, wires and subgraphs held (a subgraph counts its nodes too).
    fn items(&self) -> usize {
        self.nodes.as_ref().map_or(0, Splice::items)
            + self.wires.as_ref().map_or(0, Splice::items)
            + self.frames.as_ref().map_or(0, Splice::items)
            + self.comments.as_ref().map_or(0, Splice::items)
            + self.assets.as_ref().map_or(0, Splice::items)
            + self.subgraphs.as_ref().map_or(0, |s| {
                s.before.iter().chain(&s.after).map(|g| 1 + g.graph.nodes.len() + g.graph.wires.len()).sum()
            })
    }
}

#[derive(Clone, Debug)]
struct Step {
    change: Change,
    /// What the step was ("move", "edit cube-1"), shown in the Edit menu.
    label: String,
    /// Edits with the same key continue this step until the history is sealed.
    merge: Option<String>,
}

/// The undo and redo stacks.
#[derive(Debug, Default)]
pub struct History {
    done: Vec<Step>,
    undone: Vec<Step>,
    /// Set when the gesture that made the last step has ended.
    sealed: bool,
    items: usize,
}

impl History {
    /// Records that `before` became `after`. An edit whose `merge` key equals
    /// the last step's, while that step's gesture is still going on, extends
    /// it instead of adding a step.
    pub fn record(&mut self, before: &Document, after: &Document, label: &str, merge: Option<String>) {
        self.undone.clear();
        let continues = !self.sealed && merge.is_some() && self.done.last().is_some_and(|s| s.merge == merge);
        if let Some(last) = self.done.pop_if(|_| continues) {
            self.items -= last.change.items();
            let mut start = before.clone();
            last.change.apply(&mut start, false);
            if let Some(change) = Change::between(&start, after) {
                self.push(Step { change, label: last.label, merge });
            }
        } else if let Some(change) = Change::between(before, after) {
            self.push(Step { change, label: label.to_owned(), merge });
        }
        self.sealed = false;
    }

    fn push(&mut self, step: Step) {
        self.items += step.change.items();
        self.done.push(step);
        while self.done.len() > MAX_STEPS || (self.items > MAX_ITEMS && self.done.len() > 1) {
            let oldest = self.done.remove(0);
            self.items -= oldest.change.items();
        }
    }

    /// Ends the current gesture: the next edit starts a new step.
    pub fn seal(&mut self) {
        self.sealed = true;
    }

    /// Undoes the last step on `doc`; returns its label, or `None` when there is nothing to undo.
    pub fn undo(&mut self, doc: &mut Document) -> Option<String> {
        let step = self.done.pop()?;
        step.change.apply(doc, false);
        self.items -= step.change.items();
        let label = step.label.clone();
        self.undone.push(step);
        self.sealed = true;
        Some(label)
    }

    /// Redoes the last undone step on `doc`; returns its label.
    pub fn redo(&mut self, doc: &mut Document) -> Option<String> {
        let step = self.undone.pop()?;
        step.change.apply(doc, true);
        let label = step.label.clone();
        self.items += step.change.items();
        self.done.push(step);
        self.sealed = true;
        Some(label)
    }

    pub fn undo_label(&self) -> Option<&str> {
        self.done.last().map(|s| s.label.as_str())
    }
    pub fn redo_label(&self) -> Option<&str> {
        self.undone.last().map(|s| s.label.as_str())
    }
    pub fn len(&self) -> usize {
        self.done.len()
    }
    pub fn is_empty(&self) -> bool {
        self.done.is_empty()
    }
    /// Nodes, wires and subgraphs held by the undo stack.
    pub fn items(&self) -> usize {
        self.items
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_splice_holds_only_the_run_that_changed() {
        let a = [1, 2, 3, 4, 5];
        let b = [1, 2, 9, 4, 5];
        let s = Splice::between(&a, &b).unwrap();
        assert_eq!((s.at, s.before.as_slice(), s.after.as_slice()), (2, &[3][..], &[9][..]));
        let mut list = a.to_vec();
        s.apply(&mut list, true);
        assert_eq!(list, b);
        s.apply(&mut list, false);
        assert_eq!(list, a);
        let appended = Splice::between(&a, &[1, 2, 3, 4, 5, 6]).unwrap();
        assert_eq!((appended.at, appended.before.len(), appended.after.as_slice()), (5, 0, &[6][..]));
        assert!(Splice::between(&a, &a).is_none());
    }
}

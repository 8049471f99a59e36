//! A graph's wires resolved to node indices, built once per pass
//! (validation, compilation) so that every question a pass asks about a
//! node (its id's node, its children, its parents) is a lookup, never a
//! scan: passes stay linear in the size of the graph.

use std::collections::HashMap;

use crate::document::{Graph, Node, NodeKind};

/// Node indices and wire lists of one graph.
pub struct GraphIndex<'g> {
    pub graph: &'g Graph,
    /// The first node with each id.
    by_id: HashMap<&'g str, usize>,
    /// Per node, the nodes its wires lead to, in wire (branch) order.
    /// Wires with an end that does not exist are left out.
    pub children: Vec<Vec<usize>>,
    /// Per node, the nodes wired into it, in wire order.
    pub parents: Vec<Vec<usize>>,
    /// The first root (main graph) or input (subgraph) node.
    pub entry: Option<usize>,
}

impl<'g> GraphIndex<'g> {
    pub fn new(graph: &'g Graph) -> GraphIndex<'g> {
        let mut by_id = HashMap::with_capacity(graph.nodes.len());
        for (i, n) in graph.nodes.iter().enumerate() {
            by_id.entry(n.id.as_str()).or_insert(i);
        }
        let mut children = vec![Vec::new(); graph.nodes.len()];
        let mut parents = vec![Vec::new(); graph.nodes.len()];
        for w in &graph.wires {
            if let (Some(&from), Some(&to)) = (by_id.get(w.from.as_str()), by_id.get(w.to.as_str())) {
                children[from].push(to);
                parents[to].push(from);
            }
        }
        let entry = graph.nodes.iter().position(|n| matches!(n.kind, NodeKind::Root | NodeKind::Input));
        GraphIndex { graph, by_id, children, parents, entry }
    }

    /// The index of the node with this id.
    pub fn index_of(&self, id: &str) -> Option<usize> {
        self.by_id.get(id).copied()
    }

    /// The node with this id (a lookup: [`Graph::node`] scans).
    pub fn node_by_id(&self, id: &str) -> Option<&'g Node> {
        self.index_of(id).map(|i| &self.graph.nodes[i])
    }

    /// The node at an index from this index.
    pub fn node(&self, index: usize) -> &'g Node {
        &self.graph.nodes[index]
    }

    /// How many nodes the graph has.
    pub fn len(&self) -> usize {
        self.graph.nodes.len()
    }

    pub fn is_empty(&self) -> bool {
        self.graph.nodes.is_empty()
    }

    /// A topological order of the nodes (every wire goes forward), or a node
    /// on a cycle. Nodes with duplicated ids are ordered by their first copy.
    pub fn topological_order(&self) -> Result<Vec<usize>, usize> {
        let n = self.len();
        let mut indegree: Vec<usize> = self.parents.iter().map(Vec::len).collect();
        let mut ready: Vec<usize> = (0..n).rev().filter(|&i| indegree[i] == 0).collect();
        let mut order = Vec::with_capacity(n);
        while let Some(i) = ready.pop() {
            order.push(i);
            // Children in reverse so that the first child is ordered first.
            for &child in self.children[i].iter().rev() {
                indegree[child] -= 1;
                if indegree[child] == 0 {
                    ready.push(child);
                }
            }
        }
        if order.len() == n {
            return Ok(order);
        }
        // Walk back along wires between unordered nodes until a node repeats:
        // that node is on a cycle (not merely downstream of one).
        let mut ordered = vec![false; n];
        order.iter().for_each(|&i| ordered[i] = true);
        let mut at = (0..n).find(|&i| !ordered[i]).unwrap_or(0);
        let mut visited = vec![false; n];
        while !visited[at] {
            visited[at] = true;
            match self.parents[at].iter().find(|&&p| !ordered[p]) {
                Some(&parent) => at = parent,
                None => break,
            }
        }
        Err(at)
    }

    /// Whether `to` can be reached from `from` along wires.
    pub fn reaches(&self, from: usize, to: usize) -> bool {
        let mut seen = vec![false; self.len()];
        let mut stack = vec![from];
        while let Some(i) = stack.pop() {
            if i == to {
                return true;
            }
            if std::mem::replace(&mut seen[i], true) {
                continue;
            }
            stack.extend(self.children[i].iter().copied().filter(|&c| !seen[c]));
        }
        false
    }
}

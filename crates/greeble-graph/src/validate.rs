//! Validation: every problem in a document, each with the node it concerns.
//!
//! Errors stop compilation; warnings do not. Checks that need values (an
//! expression for a count that turns out negative) are made again, with the
//! real values, by the compiler, which reports them the same way.

use std::collections::{BTreeSet, HashMap, HashSet};

use greeble::{Axes, MAX_SELECTION_POINTS, Shape};

use crate::document::{Document, Graph, NodeKind, SelectionParam, ValueList};
use crate::expr::Num;
use crate::problem::{NodeRef, Problem};
use crate::selection::selection_for_check;

impl Document {
    /// Every problem in the document: errors first, then warnings, each in
    /// document order.
    pub fn validate(&self) -> Vec<Problem> {
        let mut problems = Vec::new();
        check_settings(self, &mut problems);
        let mut subgraph_ids = HashSet::new();
        for sub in &self.subgraphs {
            if !subgraph_ids.insert(sub.id.as_str()) {
                problems.push(Problem::error(None, format!("two subgraphs have the id `{}`", sub.id)));
            }
            let mut names = HashSet::new();
            for p in &sub.params {
                if !is_identifier(&p.name) {
                    problems.push(Problem::error(
                        None,
                        format!("subgraph `{}`: parameter name `{}` is not an identifier", sub.id, p.name),
                    ));
                }
                if !names.insert(p.name.as_str()) {
                    problems.push(Problem::error(
                        None,
                        format!("subgraph `{}`: two parameters are named `{}`", sub.id, p.name),
                    ));
                }
                if !p.default.is_finite() {
                    problems.push(Problem::error(
                        None,
                        format!(
                            "subgraph `{}`: parameter `{}` has a default that is not a finite number",
                            sub.id, p.name
                        ),
                    ));
                }
            }
            let params: BTreeSet<String> = sub.params.iter().map(|p| p.name.clone()).collect();
            GraphCheck { doc: self, graph: &sub.graph, subgraph: Some(&sub.id), problems: &mut problems }.run(params);
        }
        GraphCheck { doc: self, graph: &self.graph, subgraph: None, problems: &mut problems }.run(BTreeSet::new());
        problems.sort_by_key(|p| std::cmp::Reverse(p.severity));
        problems
    }
}

fn check_settings(doc: &Document, problems: &mut Vec<Problem>) {
    let s = &doc.settings;
    if s.max_depth > greeble::eval::MAX_DEPTH_LIMIT {
        problems.push(Problem::error(
            None,
            format!("settings: max_depth {} is above the limit {}", s.max_depth, greeble::eval::MAX_DEPTH_LIMIT),
        ));
    }
    if !(s.min_size.is_finite() && s.min_size >= 0.0) {
        problems.push(Problem::error(None, format!("settings: min_size {} is not a finite number >= 0", s.min_size)));
    }
    if s.budget > crate::document::MAX_BUDGET {
        problems.push(Problem::warning(
            None,
            format!("settings: the budget {} is capped at {}", s.budget, crate::document::MAX_BUDGET),
        ));
    }
    if s.budget == 0 {
        problems.push(Problem::warning(None, "settings: the budget is 0, so nothing is placed".into()));
    }
}

/// Whether `name` can be read by an expression (letters, digits, `_`; not
/// starting with a digit).
pub fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

struct GraphCheck<'a> {
    doc: &'a Document,
    graph: &'a Graph,
    subgraph: Option<&'a str>,
    problems: &'a mut Vec<Problem>,
}

impl GraphCheck<'_> {
    fn at(&self, id: &str) -> NodeRef {
        NodeRef::new(self.subgraph, id)
    }
    fn error(&mut self, id: &str, message: String) {
        let node = Some(self.at(id));
        self.problems.push(Problem::error(node, message));
    }
    fn warning(&mut self, id: &str, message: String) {
        let node = Some(self.at(id));
        self.problems.push(Problem::warning(node, message));
    }

    fn run(mut self, params: BTreeSet<String>) {
        let graph = self.graph;
        let mut ids = HashSet::new();
        let mut unique = true;
        for node in &graph.nodes {
            if !ids.insert(node.id.as_str()) {
                self.error(&node.id, "another node has the same id".into());
                unique = false;
            }
        }
        self.check_entry_nodes();
        self.check_wires();
        for node in &graph.nodes {
            self.check_fields(&node.id, &node.kind);
        }
        if !unique {
            return; // wires to a duplicated id are ambiguous: fix the ids first
        }
        let order = match topological_order(graph) {
            Ok(order) => order,
            Err(on_cycle) => {
                self.error(
                    &on_cycle,
                    "this node is on a cycle of wires; use a subgraph that instances itself for recursion".into(),
                );
                return;
            }
        };
        self.check_reachability();
        self.check_scopes(&order, params);
        self.check_suitability(&order);
    }

    fn check_entry_nodes(&mut self) {
        let graph = self.graph;
        let count = |kind: &str| graph.nodes.iter().filter(|n| n.kind.name() == kind).count();
        match self.subgraph {
            None => {
                if count("root") != 1 {
                    self.problems.push(Problem::error(
                        None,
                        format!("the document needs exactly one root node; it has {}", count("root")),
                    ));
                }
                for n in graph.nodes.iter().filter(|n| matches!(n.kind, NodeKind::Input | NodeKind::Output)) {
                    self.error(&n.id, format!("{} nodes belong inside subgraphs", n.kind.name()));
                }
            }
            Some(sub) => {
                if count("input") != 1 {
                    self.problems.push(Problem::error(
                        None,
                        format!("subgraph `{sub}` needs exactly one input node; it has {}", count("input")),
                    ));
                }
                for n in graph.nodes.iter().filter(|n| matches!(n.kind, NodeKind::Root)) {
                    self.error(&n.id, "a root node belongs in the main graph, not in a subgraph".into());
                }
            }
        }
    }

    fn check_wires(&mut self) {
        let graph = self.graph;
        let mut seen = HashSet::new();
        for wire in &graph.wires {
            let (from, to) = (graph.node(&wire.from), graph.node(&wire.to));
            match (from, to) {
                (None, None) => self.problems.push(Problem::error(
                    None,
                    format!("a wire joins `{}` to `{}`, neither of which exists", wire.from, wire.to),
                )),
                (None, Some(_)) => {
                    self.error(&wire.to, format!("a wire comes from `{}`, which does not exist", wire.from))
                }
                (Some(_), None) => {
                    self.error(&wire.from, format!("a wire goes to `{}`, which does not exist", wire.to))
                }
                (Some(from), Some(to)) => {
                    if matches!(to.kind, NodeKind::Root | NodeKind::Input) {
                        self.error(
                            &to.id,
                            format!("nothing can be wired into a {} node (wire from `{}`)", to.kind.name(), from.id),
                        );
                    }
                    if matches!(from.kind, NodeKind::Done | NodeKind::Output) {
                        self.error(
                            &from.id,
                            format!("a {} node cannot be wired to anything (wire to `{}`)", from.kind.name(), to.id),
                        );
                    }
                    if from.id == to.id && !matches!(from.kind, NodeKind::Done | NodeKind::Output) {
                        self.error(&from.id, "the node is wired to itself".into());
                    }
                    if !seen.insert((wire.from.as_str(), wire.to.as_str())) {
                        self.warning(&from.id, format!("wired to `{}` twice, so it is placed twice", to.id));
                    }
                }
            }
        }
    }

    fn check_fields(&mut self, id: &str, kind: &NodeKind) {
        match kind {
            NodeKind::Detail(d) => {
                let parts = [("scale", &d.scale), ("size", &d.size), ("up", &d.up)];
                for (name, v) in parts {
                    for c in v.components() {
                        self.check_finite(id, name, c);
                    }
                }
                if d.up.components().iter().all(|c| c.as_const() == Some(0.0)) {
                    self.error(id, "up is the zero vector".into());
                }
                self.check_selection(id, &d.selection);
                let v = &d.variation;
                self.check_finite(id, "keep", &v.keep);
                self.check_finite(id, "scale_jitter", &v.scale_jitter);
                self.check_finite(id, "spin_jitter", &v.spin_jitter);
                if let Some(keep) = v.keep.as_const().filter(|k| !(0.0..=1.0).contains(k)) {
                    self.error(id, format!("keep {keep} is not a probability in [0, 1]"));
                }
                if let Some(j) = v.scale_jitter.as_const().filter(|j| !(0.0..1.0).contains(j)) {
                    self.error(id, format!("scale_jitter {j} is not in [0, 1)"));
                }
            }
            NodeKind::Values(v) => {
                if !is_identifier(&v.variable) {
                    self.error(
                        id,
                        format!("the value name `{}` is not an identifier (letters, digits, _)", v.variable),
                    );
                }
                match &v.values {
                    ValueList::List(list) => {
                        if list.is_empty() {
                            self.warning(id, "the values list is empty, so nothing is placed below it".into());
                        }
                        for n in list {
                            self.check_finite(id, "value", n);
                        }
                    }
                    ValueList::Range(r) => {
                        self.check_finite(id, "from", &r.from);
                        self.check_finite(id, "to", &r.to);
                        self.check_count(id, "count", &r.count, MAX_SELECTION_POINTS);
                    }
                }
            }
            NodeKind::Random(r) => {
                let outgoing = self.graph.children(id).count();
                for w in &r.weights {
                    self.check_finite(id, "weight", w);
                    if let Some(w) = w.as_const().filter(|w| *w < 0.0) {
                        self.error(id, format!("weight {w} is negative"));
                    }
                }
                if r.weights.len() > outgoing {
                    self.warning(
                        id,
                        format!(
                            "{} weights but {outgoing} outgoing wires; the extra weights are ignored",
                            r.weights.len()
                        ),
                    );
                }
            }
            NodeKind::Instance(inst) => match self.doc.subgraph(&inst.subgraph) {
                None => self.error(id, format!("instances the subgraph `{}`, which does not exist", inst.subgraph)),
                Some(sub) => {
                    for (name, value) in &inst.params {
                        if !sub.params.iter().any(|p| &p.name == name) {
                            self.error(id, format!("subgraph `{}` has no parameter `{name}`", sub.id));
                        }
                        self.check_finite(id, name, value);
                    }
                }
            },
            NodeKind::Root | NodeKind::Done | NodeKind::Input | NodeKind::Output => {}
        }
    }

    fn check_finite(&mut self, id: &str, what: &str, n: &Num) {
        if let Some(v) = n.as_const().filter(|v| !v.is_finite()) {
            self.error(id, format!("{what} is {v}, not a finite number"));
        }
    }

    fn check_count(&mut self, id: &str, what: &str, n: &Num, max: u64) {
        if let Some(v) = n.as_const() {
            if let Err(message) = count_from(v, max) {
                self.error(id, format!("{what}: {message}"));
            }
        }
    }

    fn check_selection(&mut self, id: &str, selection: &SelectionParam) {
        let max = MAX_SELECTION_POINTS;
        match selection {
            SelectionParam::CubeFaces { axes } => {
                if Axes::parse(axes).is_none() {
                    self.error(id, format!("cube_faces axes `{axes}` must be distinct letters from `xyz`"));
                }
            }
            SelectionParam::CylinderLoop { n, h } => {
                self.check_count(id, "n", n, max);
                self.check_finite(id, "h", h);
            }
            SelectionParam::SphereLoop { n, p } => {
                self.check_count(id, "n", n, max);
                self.check_finite(id, "p", p);
            }
            SelectionParam::Grid { n, m, .. } => {
                self.check_count(id, "n", n, max);
                self.check_count(id, "m", m, max);
                if let (Some(n), Some(m)) = (n.as_const(), m.as_const())
                    && n * m > max as f64
                {
                    self.error(id, format!("the grid has {} points; at most {max} are allowed", n * m));
                }
            }
            SelectionParam::Row { n, .. } | SelectionParam::Scatter { n } => self.check_count(id, "n", n, max),
            _ => {}
        }
    }

    fn check_reachability(&mut self) {
        let graph = self.graph;
        let entry = graph.nodes.iter().find(|n| matches!(n.kind, NodeKind::Root | NodeKind::Input));
        let Some(entry) = entry else { return };
        let mut reached = HashSet::from([entry.id.as_str()]);
        let mut stack = vec![entry.id.as_str()];
        while let Some(id) = stack.pop() {
            for child in graph.children(id) {
                if reached.insert(child) {
                    stack.push(child);
                }
            }
        }
        for n in &graph.nodes {
            if !reached.contains(n.id.as_str()) {
                let from = if self.subgraph.is_some() { "the input" } else { "the root" };
                self.warning(&n.id, format!("not connected to {from}, so it places nothing"));
            }
        }
    }

    /// Every name an expression reads must flow into its node on every path.
    fn check_scopes(&mut self, order: &[&str], params: BTreeSet<String>) {
        let graph = self.graph;
        let mut scope_out: HashMap<&str, BTreeSet<String>> = HashMap::new();
        for &id in order {
            let node = graph.node(id).expect("ordered ids exist");
            let scope_in = match node.kind {
                NodeKind::Root => BTreeSet::new(),
                NodeKind::Input => params.clone(),
                _ => {
                    let mut parents = graph.parents(id).filter_map(|p| scope_out.get(p));
                    match parents.next() {
                        None => continue, // unreachable: reported elsewhere
                        Some(first) => parents.fold(first.clone(), |acc, s| acc.intersection(s).cloned().collect()),
                    }
                }
            };
            for name in read_names(&node.kind) {
                if !scope_in.contains(name) {
                    self.error(id, format!("reads `{name}`, but no values node or parameter named `{name}` is upstream on every path to this node"));
                }
            }
            let mut out = scope_in;
            if let NodeKind::Values(v) = &node.kind {
                out.insert(v.variable.clone());
            }
            scope_out.insert(id, out);
        }
    }

    /// The paper's missing check: a selection that does not suit the shape
    /// of the detail it is placed on.
    fn check_suitability(&mut self, order: &[&str]) {
        let graph = self.graph;
        // For each node, the details it may be placed on within this graph.
        let mut parents_of: HashMap<&str, Vec<(&str, Shape)>> = HashMap::new();
        for &id in order {
            let node = graph.node(id).expect("ordered ids exist");
            let mut placed_on: Vec<(&str, Shape)> = Vec::new();
            for p in graph.parents(id) {
                match graph.node(p).map(|n| &n.kind) {
                    Some(NodeKind::Detail(d)) => placed_on.push((p, d.shape)),
                    Some(NodeKind::Values(_) | NodeKind::Random(_)) => {
                        placed_on.extend(parents_of.get(p).into_iter().flatten().copied())
                    }
                    _ => {}
                }
            }
            placed_on.dedup();
            if let NodeKind::Detail(d) = &node.kind
                && let Some(selection) = selection_for_check(&d.selection)
            {
                for (parent, shape) in &placed_on {
                    if !selection.suits(*shape) {
                        let problem = Problem::warning(
                            Some(self.at(id)),
                            format!("its selection does not lie on the surface of its parent `{parent}`, a {shape}"),
                        )
                        .with_related(self.at(parent));
                        self.problems.push(problem);
                    }
                }
            }
            parents_of.insert(id, placed_on);
        }
    }
}

/// Reads a count: a whole number from 0 to `max`.
pub fn count_from(v: f64, max: u64) -> Result<u32, String> {
    if !v.is_finite() {
        Err(format!("{v} is not a finite number"))
    } else if v < 0.0 {
        Err(format!("{v} is negative; a count must be 0 or more"))
    } else if v.fract() != 0.0 {
        Err(format!("{v} is not a whole number"))
    } else if v > max as f64 {
        Err(format!("{v} is more than the {max} allowed"))
    } else {
        Ok(v as u32)
    }
}

/// The names a node's own parameters read.
pub fn read_names(kind: &NodeKind) -> BTreeSet<&str> {
    let mut nums: Vec<&Num> = Vec::new();
    match kind {
        NodeKind::Detail(d) => {
            for v in [&d.scale, &d.size, &d.up] {
                nums.extend(v.components());
            }
            nums.extend([&d.variation.keep, &d.variation.scale_jitter, &d.variation.spin_jitter]);
            match &d.selection {
                SelectionParam::CylinderLoop { n, h } => nums.extend([n, h]),
                SelectionParam::SphereLoop { n, p } => nums.extend([n, p]),
                SelectionParam::Grid { n, m, .. } => nums.extend([n, m]),
                SelectionParam::Row { n, .. } | SelectionParam::Scatter { n } => nums.push(n),
                _ => {}
            }
        }
        NodeKind::Values(v) => match &v.values {
            ValueList::List(list) => nums.extend(list),
            ValueList::Range(r) => nums.extend([&r.from, &r.to, &r.count]),
        },
        NodeKind::Random(r) => nums.extend(&r.weights),
        NodeKind::Instance(i) => nums.extend(i.params.values()),
        NodeKind::Root | NodeKind::Done | NodeKind::Input | NodeKind::Output => {}
    }
    nums.into_iter().flat_map(|n| n.variables()).map(String::as_str).collect()
}

/// The node ids in an order where every wire goes forward, or a node on a cycle.
pub fn topological_order(graph: &Graph) -> Result<Vec<&str>, String> {
    let mut indegree: HashMap<&str, usize> = graph.nodes.iter().map(|n| (n.id.as_str(), 0)).collect();
    for w in &graph.wires {
        if indegree.contains_key(w.from.as_str())
            && let Some(d) = indegree.get_mut(w.to.as_str())
        {
            *d += 1;
        }
    }
    let mut ready: Vec<&str> = graph.nodes.iter().map(|n| n.id.as_str()).filter(|id| indegree[id] == 0).collect();
    ready.reverse();
    let mut order = Vec::with_capacity(graph.nodes.len());
    let mut seen = HashSet::new();
    while let Some(id) = ready.pop() {
        if !seen.insert(id) {
            continue;
        }
        order.push(id);
        for child in graph.children(id) {
            if let Some(d) = indegree.get_mut(child) {
                *d -= 1;
                if *d == 0 {
                    ready.push(child);
                }
            }
        }
    }
    if order.len() < indegree.len() {
        // Walk back along wires between unordered nodes until a node repeats:
        // that node is on a cycle (not merely downstream of one).
        let mut at = graph.nodes.iter().map(|n| n.id.as_str()).find(|id| !seen.contains(id)).unwrap_or_default();
        let mut visited = HashSet::new();
        while visited.insert(at) {
            match graph.parents(at).find(|p| !seen.contains(p) && indegree.contains_key(p)) {
                Some(parent) => at = parent,
                None => break,
            }
        }
        return Err(at.to_owned());
    }
    Ok(order)
}

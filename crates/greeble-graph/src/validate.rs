//! Validation: every problem in a document, each with its kind and the node
//! it concerns.
//!
//! Errors stop compilation; warnings do not. Checks that need values (an
//! expression for a count that turns out negative) are made again, with the
//! real values, by the compiler, which reports them the same way.
//!
//! Validation is linear in the document: each graph is indexed once
//! ([`GraphIndex`]), and the names in scope at each node are bit sets over
//! the graph's value names, of which a graph may define at most
//! [`MAX_VALUE_NAMES`].

use std::collections::{BTreeSet, HashSet};

use greeble::{Axes, MAX_SELECTION_POINTS, Shape};

use crate::document::{Document, NodeKind, SelectionParam, ValueList};
use crate::expr::{Num, is_reserved};
use crate::index::GraphIndex;
use crate::problem::{NodeRef, Problem, ProblemKind, sort_for_display};
use crate::selection::selection_for_check;

/// The most distinct value and parameter names one graph may define.
pub const MAX_VALUE_NAMES: usize = 1024;

/// A selection is checked against at most this many distinct parent shapes.
const MAX_PARENT_SHAPES: usize = 16;

impl Document {
    /// Every problem in the document: errors first, then warnings, each in
    /// document order.
    pub fn validate(&self) -> Vec<Problem> {
        let mut problems = Vec::new();
        check_settings(self, &mut problems);
        let mut subgraph_ids = HashSet::new();
        for sub in &self.subgraphs {
            if !subgraph_ids.insert(sub.id.as_str()) {
                let message = format!("two subgraphs have the id `{}`", sub.id);
                problems.push(Problem::error(ProblemKind::DuplicateSubgraph, None, message));
            }
            let mut names = HashSet::new();
            for p in &sub.params {
                let at =
                    |kind, message: String| Problem::error(kind, None, format!("subgraph `{}`: {message}", sub.id));
                if !is_identifier(&p.name) {
                    problems
                        .push(at(ProblemKind::BadName, format!("parameter name `{}` is not an identifier", p.name)));
                } else if is_reserved(&p.name) {
                    let message = format!("parameter name `{}` is a function or constant of expressions", p.name);
                    problems.push(at(ProblemKind::BadName, message));
                }
                if !names.insert(p.name.as_str()) {
                    let message = format!("two parameters are named `{}`", p.name);
                    problems.push(at(ProblemKind::DuplicateParameter, message));
                }
                if !p.default.is_finite() {
                    let message = format!("parameter `{}` has a default that is not a finite number", p.name);
                    problems.push(at(ProblemKind::NotFinite, message));
                }
            }
            let params: Vec<&str> = sub.params.iter().map(|p| p.name.as_str()).collect();
            let index = GraphIndex::new(&sub.graph);
            GraphCheck { doc: self, index: &index, subgraph: Some(&sub.id), problems: &mut problems }.run(&params);
        }
        let index = GraphIndex::new(&self.graph);
        GraphCheck { doc: self, index: &index, subgraph: None, problems: &mut problems }.run(&[]);
        sort_for_display(&mut problems);
        problems
    }
}

fn check_settings(doc: &Document, problems: &mut Vec<Problem>) {
    let s = &doc.settings;
    let limit = greeble::eval::MAX_DEPTH_LIMIT;
    if s.max_depth > limit {
        let message = format!("settings: max_depth {} is above the limit {limit}", s.max_depth);
        problems.push(Problem::error(ProblemKind::Settings, None, message));
    }
    if !(s.min_size.is_finite() && s.min_size >= 0.0) {
        let message = format!("settings: min_size {} is not a finite number >= 0", s.min_size);
        problems.push(Problem::error(ProblemKind::Settings, None, message));
    }
    if s.budget > crate::document::MAX_BUDGET {
        let message = format!("settings: the budget {} is capped at {}", s.budget, crate::document::MAX_BUDGET);
        problems.push(Problem::warning(ProblemKind::BudgetCapped, None, message));
    }
    if s.budget == 0 {
        let message = "settings: the budget is 0, so nothing is placed".into();
        problems.push(Problem::warning(ProblemKind::NothingPlaced, None, message));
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
    index: &'a GraphIndex<'a>,
    subgraph: Option<&'a str>,
    problems: &'a mut Vec<Problem>,
}

impl GraphCheck<'_> {
    fn at(&self, i: usize) -> NodeRef {
        NodeRef::new(self.subgraph, &self.index.node(i).id)
    }
    fn error(&mut self, i: usize, kind: ProblemKind, message: String) {
        let node = Some(self.at(i));
        self.problems.push(Problem::error(kind, node, message));
    }
    fn warning(&mut self, i: usize, kind: ProblemKind, message: String) {
        let node = Some(self.at(i));
        self.problems.push(Problem::warning(kind, node, message));
    }
    fn graph_error(&mut self, kind: ProblemKind, message: String) {
        let message = match self.subgraph {
            Some(s) => format!("subgraph `{s}`: {message}"),
            None => message,
        };
        self.problems.push(Problem::error(kind, None, message));
    }

    fn run(mut self, params: &[&str]) {
        let index = self.index;
        let mut unique = true;
        let mut ids = HashSet::with_capacity(index.len());
        for (i, node) in index.graph.nodes.iter().enumerate() {
            if !ids.insert(node.id.as_str()) {
                self.error(i, ProblemKind::DuplicateId, "another node has the same id".into());
                unique = false;
            }
        }
        self.check_entry_nodes();
        self.check_wires();
        self.check_organisation();
        for i in 0..index.len() {
            self.check_fields(i);
        }
        if !unique {
            return; // wires to a duplicated id are ambiguous: fix the ids first
        }
        let order = match index.topological_order() {
            Ok(order) => order,
            Err(on_cycle) => {
                let message = "this node is on a cycle of wires; use a subgraph that instances itself for recursion";
                self.error(on_cycle, ProblemKind::Cycle, message.into());
                return;
            }
        };
        self.check_reachability();
        self.check_scopes(&order, params);
        self.check_suitability(&order);
    }

    fn check_entry_nodes(&mut self) {
        let index = self.index;
        let count = |f: fn(&NodeKind) -> bool| index.graph.nodes.iter().filter(|n| f(&n.kind)).count();
        match self.subgraph {
            None => {
                let roots = count(|k| matches!(k, NodeKind::Root));
                if roots != 1 {
                    self.graph_error(
                        ProblemKind::EntryNodes,
                        format!("the document needs exactly one root node; it has {roots}"),
                    );
                }
                for (i, n) in index.graph.nodes.iter().enumerate() {
                    if matches!(n.kind, NodeKind::Input | NodeKind::Output) {
                        self.error(
                            i,
                            ProblemKind::MisplacedNode,
                            format!("{} nodes belong inside subgraphs", n.kind.name()),
                        );
                    }
                }
            }
            Some(_) => {
                let inputs = count(|k| matches!(k, NodeKind::Input));
                if inputs != 1 {
                    self.graph_error(ProblemKind::EntryNodes, format!("needs exactly one input node; it has {inputs}"));
                }
                for (i, n) in index.graph.nodes.iter().enumerate() {
                    if matches!(n.kind, NodeKind::Root) {
                        let message = "a root node belongs in the main graph, not in a subgraph".into();
                        self.error(i, ProblemKind::MisplacedNode, message);
                    }
                }
            }
        }
    }

    /// Frames and comments: unique ids, and frames holding nodes of this
    /// graph (a missing one is only a warning: it is drawn around the rest).
    fn check_organisation(&mut self) {
        let graph = self.index.graph;
        let mut ids = HashSet::new();
        let all = graph.frames.iter().map(|f| f.id.as_str()).chain(graph.comments.iter().map(|c| c.id.as_str()));
        for id in all {
            if !ids.insert(id) {
                self.graph_error(ProblemKind::DuplicateId, format!("two frames or comments have the id `{id}`"));
            }
        }
        for frame in &graph.frames {
            for member in frame.nodes.iter().filter(|m| self.index.index_of(m).is_none()) {
                let place = self.subgraph.map_or(String::new(), |s| format!("subgraph `{s}`: "));
                let message =
                    format!("{place}frame `{}` holds `{member}`, which is not a node of this graph", frame.id);
                self.problems.push(Problem::warning(ProblemKind::DanglingWire, None, message));
            }
        }
    }

    fn check_wires(&mut self) {
        let index = self.index;
        let mut seen = HashSet::with_capacity(index.graph.wires.len());
        for wire in &index.graph.wires {
            match (index.index_of(&wire.from), index.index_of(&wire.to)) {
                (None, None) => self.graph_error(
                    ProblemKind::DanglingWire,
                    format!("a wire joins `{}` to `{}`, neither of which exists", wire.from, wire.to),
                ),
                (None, Some(to)) => self.error(
                    to,
                    ProblemKind::DanglingWire,
                    format!("a wire comes from `{}`, which does not exist", wire.from),
                ),
                (Some(from), None) => self.error(
                    from,
                    ProblemKind::DanglingWire,
                    format!("a wire goes to `{}`, which does not exist", wire.to),
                ),
                (Some(from), Some(to)) => {
                    let (from_kind, to_kind) = (&index.node(from).kind, &index.node(to).kind);
                    if matches!(to_kind, NodeKind::Root | NodeKind::Input) {
                        let message =
                            format!("nothing can be wired into a {} node (wire from `{}`)", to_kind.name(), wire.from);
                        self.error(to, ProblemKind::WireIntoEntry, message);
                    }
                    if matches!(from_kind, NodeKind::Done | NodeKind::Output) {
                        let message =
                            format!("a {} node cannot be wired to anything (wire to `{}`)", from_kind.name(), wire.to);
                        self.error(from, ProblemKind::WireFromEnd, message);
                    }
                    if from == to && !matches!(from_kind, NodeKind::Done | NodeKind::Output) {
                        self.error(from, ProblemKind::SelfWire, "the node is wired to itself".into());
                    }
                    if !seen.insert((from, to)) {
                        let message = format!("wired to `{}` twice, so it is placed twice", wire.to);
                        self.warning(from, ProblemKind::DuplicateWire, message);
                    }
                }
            }
        }
    }

    fn check_fields(&mut self, i: usize) {
        let index = self.index;
        match &index.node(i).kind {
            NodeKind::Detail(d) => {
                let parts = [("scale", &d.scale), ("size", &d.size), ("up", &d.up)];
                for (name, v) in parts {
                    for c in v.components() {
                        self.check_finite(i, name, c);
                    }
                }
                if d.up.components().iter().all(|c| c.as_const() == Some(0.0)) {
                    self.error(i, ProblemKind::ZeroUp, "up is the zero vector".into());
                }
                self.check_selection(i, &d.selection);
                if let Some(asset) = d.shape.mesh()
                    && self.doc.asset(asset).is_none()
                {
                    let message = format!("places the mesh `{asset}`, but the document has no asset with that id");
                    self.error(i, ProblemKind::MissingAsset, message);
                }
                let v = &d.variation;
                self.check_finite(i, "keep", &v.keep);
                self.check_finite(i, "scale_jitter", &v.scale_jitter);
                self.check_finite(i, "spin_jitter", &v.spin_jitter);
                self.check_finite(i, "hue_jitter", &v.hue_jitter);
                self.check_finite(i, "value_jitter", &v.value_jitter);
                if let Some(j) = v.hue_jitter.as_const().filter(|j| !(0.0..=0.5).contains(j)) {
                    self.error(i, ProblemKind::OutOfRange, format!("hue_jitter {j} is not in [0, 0.5]"));
                }
                if let Some(j) = v.value_jitter.as_const().filter(|j| !(0.0..=1.0).contains(j)) {
                    self.error(i, ProblemKind::OutOfRange, format!("value_jitter {j} is not in [0, 1]"));
                }
                if let Some(keep) = v.keep.as_const().filter(|k| !(0.0..=1.0).contains(k)) {
                    self.error(i, ProblemKind::OutOfRange, format!("keep {keep} is not a probability in [0, 1]"));
                }
                if let Some(j) = v.scale_jitter.as_const().filter(|j| !(0.0..1.0).contains(j)) {
                    self.error(i, ProblemKind::OutOfRange, format!("scale_jitter {j} is not in [0, 1)"));
                }
                for (name, n, bound) in d.material.nums() {
                    self.check_finite(i, name, n);
                    if let Some(Err(message)) = n.as_const().filter(|v| v.is_finite()).map(|v| bound.check(name, v)) {
                        self.error(i, ProblemKind::OutOfRange, message);
                    }
                }
            }
            NodeKind::Values(v) => {
                if !is_identifier(&v.variable) {
                    let message = format!("the value name `{}` is not an identifier (letters, digits, _)", v.variable);
                    self.error(i, ProblemKind::BadName, message);
                } else if is_reserved(&v.variable) {
                    let message =
                        format!("`{}` is a function or constant of expressions; name the value otherwise", v.variable);
                    self.error(i, ProblemKind::BadName, message);
                }
                match &v.values {
                    ValueList::List(list) => {
                        if list.is_empty() {
                            let message = "the values list is empty, so nothing is placed below it".into();
                            self.warning(i, ProblemKind::EmptyValues, message);
                        }
                        for n in list {
                            self.check_finite(i, "value", n);
                        }
                    }
                    ValueList::Range(r) => {
                        self.check_finite(i, "from", &r.from);
                        self.check_finite(i, "to", &r.to);
                        self.check_count(i, "count", &r.count, MAX_SELECTION_POINTS);
                    }
                }
            }
            NodeKind::Random(r) => {
                let outgoing = index.children[i].len();
                for w in &r.weights {
                    self.check_finite(i, "weight", w);
                    if let Some(w) = w.as_const().filter(|w| *w < 0.0) {
                        self.error(i, ProblemKind::OutOfRange, format!("weight {w} is negative"));
                    }
                }
                if r.weights.len() > outgoing {
                    let message = format!(
                        "{} weights but {outgoing} outgoing wires; the extra weights are ignored",
                        r.weights.len()
                    );
                    self.warning(i, ProblemKind::ExtraWeights, message);
                }
            }
            NodeKind::Instance(inst) => match self.doc.subgraph(&inst.subgraph) {
                None => {
                    let message = format!("instances the subgraph `{}`, which does not exist", inst.subgraph);
                    self.error(i, ProblemKind::MissingSubgraph, message);
                }
                Some(sub) => {
                    for (name, value) in &inst.params {
                        if !sub.params.iter().any(|p| &p.name == name) {
                            let message = format!("subgraph `{}` has no parameter `{name}`", sub.id);
                            self.error(i, ProblemKind::UnknownParameter, message);
                        }
                        self.check_finite(i, name, value);
                    }
                }
            },
            NodeKind::Root | NodeKind::Done | NodeKind::Input | NodeKind::Output | NodeKind::Reroute => {}
        }
    }

    fn check_finite(&mut self, i: usize, what: &str, n: &Num) {
        if let Some(v) = n.as_const().filter(|v| !v.is_finite()) {
            self.error(i, ProblemKind::NotFinite, format!("{what} is {v}, not a finite number"));
        }
    }

    fn check_count(&mut self, i: usize, what: &str, n: &Num, max: u64) {
        if let Some(v) = n.as_const()
            && let Err(message) = count_from(v, max)
        {
            self.error(i, ProblemKind::BadCount, format!("{what}: {message}"));
        }
    }

    fn check_selection(&mut self, i: usize, selection: &SelectionParam) {
        let max = MAX_SELECTION_POINTS;
        match selection {
            SelectionParam::CubeFaces { axes } if Axes::parse(axes).is_none() => {
                let message = format!("cube_faces axes `{axes}` must be distinct letters from `xyz`");
                self.error(i, ProblemKind::BadAxes, message);
            }
            SelectionParam::CylinderLoop { n, h } => {
                self.check_count(i, "n", n, max);
                self.check_finite(i, "h", h);
            }
            SelectionParam::SphereLoop { n, p } => {
                self.check_count(i, "n", n, max);
                self.check_finite(i, "p", p);
            }
            SelectionParam::Grid { n, m, .. } => {
                self.check_count(i, "n", n, max);
                self.check_count(i, "m", m, max);
                if let (Some(n), Some(m)) = (n.as_const(), m.as_const())
                    && n * m > max as f64
                {
                    self.error(
                        i,
                        ProblemKind::BadCount,
                        format!("the grid has {} points; at most {max} are allowed", n * m),
                    );
                }
            }
            SelectionParam::Row { n, .. } => self.check_count(i, "n", n, max),
            SelectionParam::Scatter { n, spacing, facing } => {
                self.check_count(i, "n", n, max);
                if let Some(spacing) = spacing {
                    self.check_finite(i, "spacing", spacing);
                }
                self.check_facing(i, facing.as_ref());
            }
            SelectionParam::Faces { facing, min_area } => {
                if let Some(min_area) = min_area {
                    self.check_finite(i, "min_area", min_area);
                }
                self.check_facing(i, facing.as_ref());
            }
            SelectionParam::Vertices { facing } => self.check_facing(i, facing.as_ref()),
            SelectionParam::Edges { min_angle: Some(angle), .. } => self.check_finite(i, "min_angle", angle),
            _ => {}
        }
    }

    fn check_facing(&mut self, i: usize, facing: Option<&crate::document::FacingParam>) {
        let Some(facing) = facing else { return };
        self.check_finite(i, "facing max_angle", &facing.max_angle);
        let direction = facing.direction;
        if !direction.iter().all(|c| c.is_finite()) || direction.iter().all(|c| *c == 0.0) {
            let message = format!("facing direction {direction:?} must be a finite, non-zero vector");
            self.error(i, ProblemKind::NotFinite, message);
        }
    }

    fn check_reachability(&mut self) {
        let index = self.index;
        let Some(entry) = index.entry else { return };
        let mut reached = vec![false; index.len()];
        reached[entry] = true;
        let mut stack = vec![entry];
        while let Some(i) = stack.pop() {
            for &child in &index.children[i] {
                if !std::mem::replace(&mut reached[child], true) {
                    stack.push(child);
                }
            }
        }
        let from = if self.subgraph.is_some() { "the input" } else { "the root" };
        for i in (0..index.len()).filter(|&i| !reached[i]) {
            self.warning(i, ProblemKind::Unreachable, format!("not connected to {from}, so it places nothing"));
        }
    }

    /// Every name an expression reads must flow into its node on every path.
    fn check_scopes(&mut self, order: &[usize], params: &[&str]) {
        let index = self.index;
        // Number the graph's names (parameters, then values in document order).
        let mut names: Vec<&str> = Vec::new();
        let mut id_of = std::collections::HashMap::new();
        let defined = params.iter().copied().chain(index.graph.nodes.iter().filter_map(|n| match &n.kind {
            NodeKind::Values(v) => Some(v.variable.as_str()),
            _ => None,
        }));
        for name in defined {
            if !id_of.contains_key(name) {
                if names.len() == MAX_VALUE_NAMES {
                    let message = format!("defines more than {MAX_VALUE_NAMES} different value names");
                    self.graph_error(ProblemKind::TooLarge, message);
                    return;
                }
                id_of.insert(name, names.len());
                names.push(name);
            }
        }
        let words = names.len().div_ceil(64).max(1);
        let param_bits: Vec<u64> = {
            let mut bits = vec![0u64; words];
            for p in params {
                if let Some(&k) = id_of.get(p) {
                    bits[k / 64] |= 1 << (k % 64);
                }
            }
            bits
        };
        // Per node, the names flowing out of it (None: not reached from the entry).
        let mut scope_out: Vec<Option<Vec<u64>>> = vec![None; index.len()];
        for &i in order {
            let node = index.node(i);
            let scope_in = match node.kind {
                NodeKind::Root => vec![0u64; words],
                NodeKind::Input => param_bits.clone(),
                _ => {
                    let mut parents = index.parents[i].iter().filter_map(|&p| scope_out[p].as_ref());
                    let Some(first) = parents.next() else { continue }; // unreachable: reported elsewhere
                    let mut scope = first.clone();
                    for other in parents {
                        scope.iter_mut().zip(other).for_each(|(a, b)| *a &= b);
                    }
                    scope
                }
            };
            for name in read_names(&node.kind) {
                let known = id_of.get(name).is_some_and(|&k| scope_in[k / 64] & (1 << (k % 64)) != 0);
                if !known {
                    let message = format!(
                        "reads `{name}`, but no values node or parameter named `{name}` is upstream on every path to this node"
                    );
                    self.error(i, ProblemKind::UnboundValue, message);
                }
            }
            let mut out = scope_in;
            if let NodeKind::Values(v) = &node.kind
                && let Some(&k) = id_of.get(v.variable.as_str())
            {
                out[k / 64] |= 1 << (k % 64);
            }
            scope_out[i] = Some(out);
        }
    }

    /// The paper's missing check: a selection that does not suit the shape
    /// of the detail it is placed on.
    fn check_suitability(&mut self, order: &[usize]) {
        let index = self.index;
        // For each node, the shapes it may be placed on within this graph,
        // each with one detail of that shape (the one named in the warning).
        let mut placed_on: Vec<Vec<(Shape, usize)>> = vec![Vec::new(); index.len()];
        for &i in order {
            let mut shapes: Vec<(Shape, usize)> = Vec::new();
            for &p in &index.parents[i] {
                let add = |shapes: &mut Vec<(Shape, usize)>, entry: (Shape, usize)| {
                    if shapes.len() < MAX_PARENT_SHAPES && !shapes.iter().any(|(s, _)| *s == entry.0) {
                        shapes.push(entry);
                    }
                };
                match &index.node(p).kind {
                    NodeKind::Detail(d) => add(&mut shapes, (d.shape.kind(), p)),
                    NodeKind::Values(_) | NodeKind::Random(_) | NodeKind::Reroute => {
                        for &entry in &placed_on[p] {
                            add(&mut shapes, entry);
                        }
                    }
                    _ => {}
                }
            }
            if let NodeKind::Detail(d) = &index.node(i).kind
                && let Some(selection) = selection_for_check(&d.selection)
            {
                for &(shape, parent) in &shapes {
                    if !selection.suits(shape) {
                        let parent_ref = self.at(parent);
                        let message = match shape {
                            Shape::Mesh(_) => format!(
                                "its selection acts on the bounding box of its parent `{}`, a mesh, so its points are \
                                 not on the mesh's surface (faces, vertices, edges and scatter follow the mesh)",
                                parent_ref.node
                            ),
                            _ => format!(
                                "its selection does not lie on the surface of its parent `{}`, a {shape}",
                                parent_ref.node
                            ),
                        };
                        let problem = Problem::warning(ProblemKind::UnsuitedSelection, Some(self.at(i)), message)
                            .with_related(parent_ref);
                        self.problems.push(problem);
                    }
                }
            }
            placed_on[i] = shapes;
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
            let v = &d.variation;
            nums.extend([&v.keep, &v.scale_jitter, &v.spin_jitter, &v.hue_jitter, &v.value_jitter]);
            nums.extend(d.material.nums().map(|(_, n, _)| n));
            match &d.selection {
                SelectionParam::CylinderLoop { n, h } => nums.extend([n, h]),
                SelectionParam::SphereLoop { n, p } => nums.extend([n, p]),
                SelectionParam::Grid { n, m, .. } => nums.extend([n, m]),
                SelectionParam::Row { n, .. } => nums.push(n),
                SelectionParam::Scatter { n, spacing, facing } => {
                    nums.push(n);
                    nums.extend(spacing);
                    nums.extend(facing.iter().map(|f| &f.max_angle));
                }
                SelectionParam::Faces { facing, min_area } => {
                    nums.extend(min_area);
                    nums.extend(facing.iter().map(|f| &f.max_angle));
                }
                SelectionParam::Vertices { facing } => nums.extend(facing.iter().map(|f| &f.max_angle)),
                SelectionParam::Edges { min_angle, .. } => nums.extend(min_angle),
                _ => {}
            }
        }
        NodeKind::Values(v) => match &v.values {
            ValueList::List(list) => nums.extend(list),
            ValueList::Range(r) => nums.extend([&r.from, &r.to, &r.count]),
        },
        NodeKind::Random(r) => nums.extend(&r.weights),
        NodeKind::Instance(i) => nums.extend(i.params.values()),
        NodeKind::Root | NodeKind::Done | NodeKind::Input | NodeKind::Output | NodeKind::Reroute => {}
    }
    nums.into_iter().flat_map(|n| n.variables()).map(String::as_str).collect()
}

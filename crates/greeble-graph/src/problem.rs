//! Problems found in a document, each naming the node it concerns and
//! saying, in a machine-readable [`ProblemKind`], what sort of problem it
//! is (so that callers compare problems by kind and node, never by text).

use std::fmt;

use serde::{Deserialize, Serialize};

/// A node in a document: its id, and the subgraph it belongs to (`None`
/// for the main graph). Displayed as `id` or `subgraph/id`.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct NodeRef {
    pub subgraph: Option<String>,
    pub node: String,
}

impl NodeRef {
    pub fn new(subgraph: Option<&str>, node: &str) -> NodeRef {
        NodeRef { subgraph: subgraph.map(str::to_owned), node: node.to_owned() }
    }
    /// A node of the main graph.
    pub fn main(node: &str) -> NodeRef {
        NodeRef::new(None, node)
    }
}

impl fmt::Display for NodeRef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.subgraph {
            Some(s) => write!(f, "{s}/{}", self.node),
            None => f.write_str(&self.node),
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Severity {
    /// The document still compiles; the result may not be what was meant.
    Warning,
    /// The document cannot be compiled until this is fixed.
    Error,
}

/// What sort of problem a [`Problem`] is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ProblemKind {
    /// A node, field or list that cannot be read as the format says.
    Malformed,
    /// A field the format does not have (a typo must not pass silently).
    UnknownField,
    /// The main graph needs one root, a subgraph one input.
    EntryNodes,
    /// A node of a kind that does not belong in its graph (an input in the main graph).
    MisplacedNode,
    DuplicateId,
    /// A wire to or from a node that does not exist.
    DanglingWire,
    /// A wire into a root or input node.
    WireIntoEntry,
    /// A wire out of a `done` or `output` node.
    WireFromEnd,
    /// A node wired to itself.
    SelfWire,
    /// The same wire twice (a warning: the node is placed twice).
    DuplicateWire,
    /// A cycle of wires.
    Cycle,
    /// A node the root (or the input) does not reach (a warning).
    Unreachable,
    /// A number that is infinite or NaN.
    NotFinite,
    /// A number outside its range (a probability above 1, a negative weight).
    OutOfRange,
    /// A count that is negative, fractional or too large.
    BadCount,
    /// `up` is the zero vector.
    ZeroUp,
    /// `cube_faces` axes that are not distinct letters from `xyz`.
    BadAxes,
    /// A value or parameter name that expressions cannot read.
    BadName,
    /// An expression that cannot be read.
    Expression,
    /// An expression reads a name that does not flow to its node.
    UnboundValue,
    /// A values node without values (a warning).
    EmptyValues,
    /// More weights than wires on a random node (a warning).
    ExtraWeights,
    /// An instance of a subgraph that does not exist.
    MissingSubgraph,
    /// A detail places a mesh the document has no asset for.
    MissingAsset,
    /// An asset whose geometry cannot be read or used (malformed, too large).
    BadAsset,
    /// An instance passes a parameter its subgraph does not have.
    UnknownParameter,
    DuplicateSubgraph,
    DuplicateParameter,
    /// An evaluation setting out of range.
    Settings,
    /// The budget asked for is more than a document may have (a warning).
    BudgetCapped,
    /// The budget is 0 (a warning).
    NothingPlaced,
    /// A selection whose points are not on its parent's surface (a warning).
    UnsuitedSelection,
    /// The document expands past a limit (program nodes, work, names).
    TooLarge,
    /// The document nests past a limit (graph depth, expression nesting).
    TooDeep,
    /// Subgraph instances nest deeper than the depth limit; the deeper ones are cut (a warning).
    NestingCut,
    /// Placements reach the depth limit; the deeper ones are cut (a warning).
    DepthCut,
    /// The evaluation failed or was stopped (it took too long, or ran out of memory).
    Evaluation,
}

impl ProblemKind {
    /// Whether an edit that introduces this problem is refused rather than
    /// shown: these make the graph meaningless, while the others (an
    /// unconnected node, a value not yet flowing) are normal while building.
    pub fn refuses_edit(self) -> bool {
        matches!(
            self,
            ProblemKind::Cycle | ProblemKind::WireIntoEntry | ProblemKind::WireFromEnd | ProblemKind::SelfWire
        )
    }
}

/// One problem: how bad, what sort, where, and what in words.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Problem {
    pub severity: Severity,
    pub kind: ProblemKind,
    /// The node concerned (`None`: the document as a whole).
    pub node: Option<NodeRef>,
    /// A second node involved (e.g. the parent a selection does not suit).
    pub related: Option<NodeRef>,
    pub message: String,
}

impl Problem {
    pub fn error(kind: ProblemKind, node: Option<NodeRef>, message: String) -> Problem {
        Problem { severity: Severity::Error, kind, node, related: None, message }
    }
    pub fn warning(kind: ProblemKind, node: Option<NodeRef>, message: String) -> Problem {
        Problem { severity: Severity::Warning, kind, node, related: None, message }
    }
    pub fn with_related(mut self, related: NodeRef) -> Problem {
        self.related = Some(related);
        self
    }
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
    /// What identifies a problem across edits: its kind and its node.
    pub fn identity(&self) -> (ProblemKind, Option<&NodeRef>) {
        (self.kind, self.node.as_ref())
    }
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let severity = match self.severity {
            Severity::Error => "error",
            Severity::Warning => "warning",
        };
        match &self.node {
            Some(node) => write!(f, "{severity}: node `{node}`: {}", self.message),
            None => write!(f, "{severity}: {}", self.message),
        }
    }
}

/// Sorts problems for showing: errors first, then warnings, each in the order found.
pub fn sort_for_display(problems: &mut [Problem]) {
    problems.sort_by_key(|p| std::cmp::Reverse(p.severity));
}

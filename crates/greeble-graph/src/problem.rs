//! Problems found in a document, each naming the node it concerns.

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
pub enum Severity {
    /// The document still compiles; the result may not be what was meant.
    Warning,
    /// The document cannot be compiled until this is fixed.
    Error,
}

/// One problem: how bad, where, and what.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Problem {
    pub severity: Severity,
    /// The node concerned (`None`: the document as a whole).
    pub node: Option<NodeRef>,
    /// A second node involved (e.g. the parent a selection does not suit).
    pub related: Option<NodeRef>,
    pub message: String,
}

impl Problem {
    pub fn error(node: Option<NodeRef>, message: String) -> Problem {
        Problem { severity: Severity::Error, node, related: None, message }
    }
    pub fn warning(node: Option<NodeRef>, message: String) -> Problem {
        Problem { severity: Severity::Warning, node, related: None, message }
    }
    pub fn with_related(mut self, related: NodeRef) -> Problem {
        self.related = Some(related);
        self
    }
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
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

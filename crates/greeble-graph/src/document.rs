//! The document artists edit and share, as data: nodes, wires and
//! subgraphs, and the questions about them that every layer asks (which
//! node has this id, what is wired below it, the path from the root).
//!
//! Reading and writing its JSON form is `json.rs`; what the nodes mean is
//! `docs/semantics.md`; validation and compilation have their own modules.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::asset::Asset;
use crate::expr::{Num, Vec3Param};
use crate::material::MaterialParam;
use crate::problem::NodeRef;
use greeble::{Face, Shape};

/// The value of the top-level `"format"` field.
pub const FORMAT_NAME: &str = "greeble";
/// The version this build writes; older ones are migrated on load.
pub const FORMAT_VERSION: u64 = 5;

/// A whole Greeble document.
#[derive(Clone, Debug, PartialEq)]
pub struct Document {
    pub name: String,
    pub settings: Settings,
    /// The main graph, which holds the one root node.
    pub graph: Graph,
    /// Reusable subgraph definitions, instanced by `instance` nodes.
    pub subgraphs: Vec<Subgraph>,
    /// The meshes detail nodes may place and stand on (`"shape": {"mesh": ID}`).
    pub assets: Vec<Asset>,
}

/// The largest budget a document may set: each instance costs 76 bytes in
/// memory and more on the GPU, and past this a browser tab runs out of memory.
/// A larger budget is capped (with a warning).
pub const MAX_BUDGET: u64 = 32_000_000;

/// Evaluation settings stored with the document.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Settings {
    pub seed: u64,
    pub max_depth: u32,
    pub min_size: f64,
    pub budget: u64,
}

impl Default for Settings {
    fn default() -> Self {
        let core = greeble::EvalOptions::default();
        Settings {
            seed: core.seed,
            max_depth: core.max_depth,
            min_size: core.min_size as f64,
            budget: core.budget as u64,
        }
    }
}

/// Nodes and the wires between them, and the frames and comments that
/// organise them in the editor (which mean nothing to what is placed).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Graph {
    pub nodes: Vec<Node>,
    pub wires: Vec<Wire>,
    pub frames: Vec<Frame>,
    pub comments: Vec<Comment>,
}

/// A titled, coloured box around nodes in the editor. It is drawn around
/// its nodes wherever they are, and moving it moves them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Frame {
    /// Unique among the graph's frames and comments.
    pub id: String,
    #[serde(default)]
    pub title: String,
    #[serde(default = "frame_color")]
    pub color: crate::material::Srgb,
    /// The ids of the nodes it holds, in the graph.
    pub nodes: Vec<String>,
}

/// The colour of a new frame: a muted blue that reads on light and dark.
pub fn frame_color() -> crate::material::Srgb {
    crate::material::Srgb([0x4a, 0x6a, 0x8c])
}

/// A note placed on the editor's canvas.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Comment {
    /// Unique among the graph's frames and comments.
    pub id: String,
    pub text: String,
    /// Its top-left corner, in the editor's graph coordinates.
    pub position: [f32; 2],
}

impl Graph {
    /// The node with this id.
    pub fn node(&self, id: &str) -> Option<&Node> {
        self.nodes.iter().find(|n| n.id == id)
    }
    /// The targets of the wires leaving `id`, in branch order.
    pub fn children<'a>(&'a self, id: &'a str) -> impl Iterator<Item = &'a str> + 'a {
        self.wires.iter().filter(move |w| w.from == id).map(|w| w.to.as_str())
    }
    /// The sources of the wires entering `id`.
    pub fn parents<'a>(&'a self, id: &'a str) -> impl Iterator<Item = &'a str> + 'a {
        self.wires.iter().filter(move |w| w.to == id).map(|w| w.from.as_str())
    }

    /// The chain of node ids from the graph's start (root or input) down to
    /// `node`, following each node's first parent; a cycle or an
    /// unconnected node ends the chain where it is. `node` is last.
    pub fn path_to(&self, node: &str) -> Vec<String> {
        let mut first_parent: std::collections::HashMap<&str, &str> = std::collections::HashMap::new();
        for w in &self.wires {
            first_parent.entry(w.to.as_str()).or_insert(w.from.as_str());
        }
        let mut path = vec![node.to_owned()];
        let mut seen = std::collections::HashSet::from([node]);
        let mut at = node;
        while let Some(&parent) = first_parent.get(at) {
            if !seen.insert(parent) {
                break;
            }
            path.push(parent.to_owned());
            at = parent;
        }
        path.reverse();
        path
    }

    /// Removes the nodes `gone` names, their wires and their places in
    /// frames (a frame left empty goes too): what deleting them means
    /// wherever it happens (an edit, a variation).
    pub fn remove_nodes(&mut self, gone: &std::collections::HashSet<&str>) {
        self.nodes.retain(|n| !gone.contains(n.id.as_str()));
        self.wires.retain(|w| !gone.contains(w.from.as_str()) && !gone.contains(w.to.as_str()));
        self.remove_frame_members(|id| gone.contains(id));
    }

    /// Takes the nodes that are `gone` out of their frames; a frame left empty goes.
    pub(crate) fn remove_frame_members(&mut self, gone: impl Fn(&str) -> bool) {
        for frame in &mut self.frames {
            frame.nodes.retain(|n| !gone(n));
        }
        self.frames.retain(|f| !f.nodes.is_empty());
    }

    /// A fresh id for a frame or comment: the first of `stem-1`, `stem-2`, …
    /// that no frame or comment of the graph has.
    pub(crate) fn organisation_id(&self, stem: &str) -> String {
        let taken: std::collections::HashSet<&str> =
            self.frames.iter().map(|f| f.id.as_str()).chain(self.comments.iter().map(|c| c.id.as_str())).collect();
        (1..).map(|k| format!("{stem}-{k}")).find(|id| !taken.contains(id.as_str())).unwrap_or_else(|| stem.to_owned())
    }

    /// The frames that copies of some of the graph's nodes take with them:
    /// for each frame all of whose nodes were copied (`copies` maps each
    /// copied node's id to its copy's; a member that is not a node of the
    /// graph does not count), a frame of the copies with its title and
    /// colour, under the original's id until [`Graph::add_frames`] gives it
    /// its own.
    pub(crate) fn frames_of_copies(&self, copies: &std::collections::HashMap<String, String>) -> Vec<Frame> {
        let nodes: std::collections::HashSet<&str> = self.nodes.iter().map(|n| n.id.as_str()).collect();
        self.frames
            .iter()
            .filter_map(|frame| {
                let members = frame.nodes.iter().filter(|m| nodes.contains(m.as_str()));
                let copied: Option<Vec<String>> = members.map(|m| copies.get(m).cloned()).collect();
                let copied = copied.filter(|c| !c.is_empty())?;
                Some(Frame { nodes: copied, ..frame.clone() })
            })
            .collect()
    }

    /// Adds `frames`, each under an id fresh in this graph; a node one of
    /// them holds leaves the frame it was in (a node is in one frame at
    /// most), and a frame left empty goes.
    pub(crate) fn add_frames(&mut self, frames: Vec<Frame>) {
        let framed: std::collections::HashSet<&str> =
            frames.iter().flat_map(|f| &f.nodes).map(String::as_str).collect();
        for frame in &mut self.frames {
            frame.nodes.retain(|n| !framed.contains(n.as_str()));
        }
        self.frames.retain(|f| !f.nodes.is_empty());
        for frame in frames {
            let id = self.organisation_id("frame");
            self.frames.push(Frame { id, ..frame });
        }
    }

    /// For each framed node, the index of the frame holding it.
    pub(crate) fn frame_index(&self) -> std::collections::HashMap<&str, usize> {
        let mut index = std::collections::HashMap::new();
        for (k, frame) in self.frames.iter().enumerate() {
            index.extend(frame.nodes.iter().map(|n| (n.as_str(), k)));
        }
        index
    }
}

/// A reusable piece of graph with exposed parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct Subgraph {
    pub id: String,
    pub name: String,
    pub params: Vec<ParamDef>,
    /// Holds one `input` node (where an instance's parent enters) and any
    /// number of `output` nodes (where what follows the instance is grafted).
    pub graph: Graph,
}

/// An exposed parameter of a subgraph, read inside it like a value.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParamDef {
    pub name: String,
    pub default: f64,
}

/// A wire: `to` is placed on every placement (or value) of `from`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Wire {
    pub from: String,
    pub to: String,
}

impl Wire {
    pub fn new(from: &str, to: &str) -> Wire {
        Wire { from: from.into(), to: to.into() }
    }
}

/// A node: identity, editor layout, and what it does.
#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    /// Unique within its graph and stable across edits (wires, random
    /// streams and highlighting refer to it).
    pub id: String,
    /// A label for people; the id is shown when absent.
    pub name: Option<String>,
    /// Where the editor draws it.
    pub position: [f32; 2],
    pub kind: NodeKind,
}

impl Node {
    pub fn new(id: &str, kind: NodeKind) -> Node {
        Node { id: id.into(), name: None, position: [0.0, 0.0], kind }
    }
    /// The label to show: the name, or else the id.
    pub fn label(&self) -> &str {
        self.name.as_deref().unwrap_or(&self.id)
    }
}

/// What a node does.
#[derive(Clone, Debug, PartialEq)]
#[allow(clippy::large_enum_variant, reason = "details are most nodes; boxing them would add an allocation to each")]
pub enum NodeKind {
    /// The implicit root (world frame, size 1): what it is wired to stands on the world.
    Root,
    Detail(DetailNode),
    /// The paper's `pure_branch`: one open end per value, read downstream by name.
    Values(ValuesNode),
    /// A random pick among the nodes it is wired to, one per placement.
    Random(RandomNode),
    /// Closes the end: nothing is placed below it.
    Done,
    /// An instance of a subgraph.
    Instance(InstanceNode),
    /// Inside a subgraph: the instance's parent.
    Input,
    /// Inside a subgraph: where what follows the instance is grafted.
    Output,
    /// A dot that passes wires through: what it is wired to stands on what
    /// its parents place, as if wired to them (it means nothing to compilation).
    Reroute,
}

impl NodeKind {
    /// Every number parameter of the node with a label that names it
    /// (`scale`, `scale.x`, `selection.n`, `value 2`, `weight 1`, `param length`),
    /// for exposing, substituting and renaming.
    pub fn numbers_mut(&mut self) -> Vec<(String, &mut Num)> {
        fn vec3<'a>(name: &str, v: &'a mut Vec3Param, out: &mut Vec<(String, &'a mut Num)>) {
            match v {
                Vec3Param::Uniform(n) => out.push((name.to_owned(), n)),
                Vec3Param::PerAxis(axes) => {
                    for (axis, n) in ["x", "y", "z"].into_iter().zip(axes.iter_mut()) {
                        out.push((format!("{name}.{axis}"), n));
                    }
                }
            }
        }
        let mut out = Vec::new();
        match self {
            NodeKind::Detail(d) => {
                match &mut d.selection {
                    SelectionParam::CylinderLoop { n, h } => {
                        out.extend([("selection.n".into(), n), ("selection.h".into(), h)])
                    }
                    SelectionParam::SphereLoop { n, p } => {
                        out.extend([("selection.n".into(), n), ("selection.p".into(), p)])
                    }
                    SelectionParam::Grid { n, m, .. } => {
                        out.extend([("selection.n".into(), n), ("selection.m".into(), m)])
                    }
                    SelectionParam::Row { n, .. } => out.push(("selection.n".into(), n)),
                    SelectionParam::Scatter { n, spacing, facing } => {
                        out.push(("selection.n".into(), n));
                        out.extend(spacing.as_mut().map(|n| ("selection.spacing".into(), n)));
                        out.extend(facing.as_mut().map(|f| ("selection.max_angle".into(), &mut f.max_angle)));
                    }
                    SelectionParam::Faces { facing, min_area } => {
                        out.extend(min_area.as_mut().map(|n| ("selection.min_area".into(), n)));
                        out.extend(facing.as_mut().map(|f| ("selection.max_angle".into(), &mut f.max_angle)));
                    }
                    SelectionParam::Vertices { facing } => {
                        out.extend(facing.as_mut().map(|f| ("selection.max_angle".into(), &mut f.max_angle)));
                    }
                    SelectionParam::Edges { min_angle, .. } => {
                        out.extend(min_angle.as_mut().map(|n| ("selection.min_angle".into(), n)));
                    }
                    _ => {}
                }
                vec3("scale", &mut d.scale, &mut out);
                vec3("size", &mut d.size, &mut out);
                vec3("up", &mut d.up, &mut out);
                let v = &mut d.variation;
                out.extend([
                    ("keep".into(), &mut v.keep),
                    ("scale jitter".into(), &mut v.scale_jitter),
                    ("spin jitter".into(), &mut v.spin_jitter),
                    ("hue jitter".into(), &mut v.hue_jitter),
                    ("value jitter".into(), &mut v.value_jitter),
                ]);
                out.extend(d.material.nums_mut().map(|(name, n)| (name.into(), n)));
            }
            NodeKind::Values(v) => match &mut v.values {
                ValueList::List(list) => {
                    out.extend(list.iter_mut().enumerate().map(|(i, n)| (format!("value {}", i + 1), n)))
                }
                ValueList::Range(r) => {
                    out.extend([("from".into(), &mut r.from), ("to".into(), &mut r.to), ("count".into(), &mut r.count)])
                }
            },
            NodeKind::Random(r) => {
                out.extend(r.weights.iter_mut().enumerate().map(|(i, n)| (format!("weight {}", i + 1), n)))
            }
            NodeKind::Instance(i) => out.extend(i.params.iter_mut().map(|(name, n)| (format!("param {name}"), n))),
            NodeKind::Root | NodeKind::Done | NodeKind::Input | NodeKind::Output | NodeKind::Reroute => {}
        }
        out
    }

    /// The `"kind"` name in JSON.
    pub fn name(&self) -> &'static str {
        match self {
            NodeKind::Root => "root",
            NodeKind::Detail(_) => "detail",
            NodeKind::Values(_) => "values",
            NodeKind::Random(_) => "random",
            NodeKind::Done => "done",
            NodeKind::Instance(_) => "instance",
            NodeKind::Input => "input",
            NodeKind::Output => "output",
            NodeKind::Reroute => "reroute",
        }
    }
}

/// What a detail node places: a primitive, or one of the document's
/// assets by id. Written `"cube"` or `{"mesh": "hull"}`.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum ShapeRef {
    /// Only [`Shape::Cube`], [`Shape::Cylinder`] or [`Shape::Sphere`].
    Primitive(Shape),
    /// The id of an asset of the document.
    Mesh(String),
}

impl ShapeRef {
    /// The primitive, when this is one.
    pub fn primitive(&self) -> Option<Shape> {
        match self {
            ShapeRef::Primitive(shape) => Some(*shape),
            ShapeRef::Mesh(_) => None,
        }
    }
    /// The asset id, when this is a mesh.
    pub fn mesh(&self) -> Option<&str> {
        match self {
            ShapeRef::Primitive(_) => None,
            ShapeRef::Mesh(id) => Some(id),
        }
    }
    /// The core shape, for the checks that depend only on whether it is a
    /// primitive (a mesh stands for any mesh).
    pub fn kind(&self) -> Shape {
        match self {
            ShapeRef::Primitive(shape) => *shape,
            ShapeRef::Mesh(_) => Shape::Mesh(greeble::MeshId(0)),
        }
    }
}

impl From<Shape> for ShapeRef {
    /// A primitive (a core mesh shape, which has no id, becomes the cube).
    fn from(shape: Shape) -> ShapeRef {
        ShapeRef::Primitive(if shape.is_primitive() { shape } else { Shape::Cube })
    }
}

impl std::fmt::Display for ShapeRef {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ShapeRef::Primitive(shape) => f.write_str(shape.name()),
            ShapeRef::Mesh(id) => write!(f, "mesh `{id}`"),
        }
    }
}

impl Serialize for ShapeRef {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        match self {
            ShapeRef::Primitive(shape) => s.serialize_str(shape.name()),
            ShapeRef::Mesh(id) => {
                let mut map = s.serialize_map(Some(1))?;
                map.serialize_entry("mesh", id)?;
                map.end()
            }
        }
    }
}

impl<'de> Deserialize<'de> for ShapeRef {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<ShapeRef, D::Error> {
        struct Visitor;
        const EXPECTED: &str = "`cube`, `cylinder`, `sphere` or {\"mesh\": \"ASSET ID\"}";
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = ShapeRef;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(EXPECTED)
            }
            fn visit_str<E: serde::de::Error>(self, name: &str) -> Result<ShapeRef, E> {
                Shape::from_name(name)
                    .map(ShapeRef::Primitive)
                    .ok_or_else(|| E::custom(format!("unknown shape `{name}`, expected {EXPECTED}")))
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<ShapeRef, A::Error> {
                use serde::de::Error;
                let mut id: Option<String> = None;
                while let Some(key) = map.next_key::<String>()? {
                    if key != "mesh" || id.is_some() {
                        return Err(A::Error::custom(format!("a mesh shape has only `mesh`, not `{key}`")));
                    }
                    id = Some(map.next_value()?);
                }
                match id {
                    Some(id) if !id.is_empty() => Ok(ShapeRef::Mesh(id)),
                    _ => Err(A::Error::custom("a mesh shape needs the asset's id: {\"mesh\": \"ID\"}")),
                }
            }
        }
        d.deserialize_any(Visitor)
    }
}

/// A detail step, with parameters that may read values.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DetailNode {
    pub shape: ShapeRef,
    pub selection: SelectionParam,
    #[serde(default = "one")]
    pub scale: Vec3Param,
    #[serde(default = "one")]
    pub size: Vec3Param,
    /// Defaults to +Y, the primitive's own up; the editor writes the paper's +X
    /// for the nodes it adds (docs/semantics.md §2).
    #[serde(default = "plus_y")]
    pub up: Vec3Param,
    #[serde(default, skip_serializing_if = "VariationParam::is_default")]
    pub variation: VariationParam,
    /// How its placements look; never where they go.
    #[serde(default, skip_serializing_if = "MaterialParam::is_empty")]
    pub material: MaterialParam,
    /// Names the node's random streams; defaults to the node's id.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub key: Option<String>,
}

fn one() -> Vec3Param {
    Vec3Param::splat(1.0)
}
fn plus_y() -> Vec3Param {
    Vec3Param::new(0.0, 1.0, 0.0)
}

impl DetailNode {
    /// A detail with scale and size 1 and up +Y.
    pub fn new(shape: impl Into<ShapeRef>, selection: SelectionParam) -> DetailNode {
        DetailNode {
            shape: shape.into(),
            selection,
            scale: one(),
            size: one(),
            up: plus_y(),
            variation: VariationParam::default(),
            material: MaterialParam::default(),
            key: None,
        }
    }
}

/// Seeded variation of a detail (see `docs/semantics.md`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VariationParam {
    pub keep: Num,
    pub scale_jitter: Num,
    /// Radians.
    pub spin_jitter: Num,
    /// Turns of the colour wheel, in [0, 0.5]; varies the material's colour.
    #[serde(skip_serializing_if = "Num::is_zero")]
    pub hue_jitter: Num,
    /// In [0, 1]; varies the material colour's value (brightness).
    #[serde(skip_serializing_if = "Num::is_zero")]
    pub value_jitter: Num,
}

impl Default for VariationParam {
    fn default() -> Self {
        VariationParam {
            keep: Num::Const(1.0),
            scale_jitter: Num::Const(0.0),
            spin_jitter: Num::Const(0.0),
            hue_jitter: Num::Const(0.0),
            value_jitter: Num::Const(0.0),
        }
    }
}

impl VariationParam {
    fn is_default(&self) -> bool {
        *self == VariationParam::default()
    }
}

/// A selection whose numbers may read values.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum SelectionParam {
    Centre,
    FaceRight,
    FaceLeft,
    FaceUp,
    FaceDown,
    FaceFront,
    FaceBack,
    /// `axes`: letters from `xyz`, e.g. `"xz"`.
    CubeFaces {
        axes: String,
    },
    CylinderLoop {
        n: Num,
        h: Num,
    },
    /// `p` in radians, 0 = equator.
    SphereLoop {
        n: Num,
        p: Num,
    },
    Grid {
        face: Face,
        n: Num,
        m: Num,
    },
    Row {
        axis: greeble::Axis,
        n: Num,
    },
    /// `n` points by area over the parent's surface; `spacing`: at least
    /// this far apart (Poisson-disk); `facing`: only where the surface faces so.
    Scatter {
        n: Num,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        spacing: Option<Num>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        facing: Option<FacingParam>,
    },
    /// One point per face of the parent's mesh (areas in its unit frame).
    Faces {
        #[serde(default, skip_serializing_if = "Option::is_none")]
        facing: Option<FacingParam>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        min_area: Option<Num>,
    },
    /// Every welded vertex of the parent's mesh.
    Vertices {
        #[serde(default, skip_serializing_if = "Option::is_none")]
        facing: Option<FacingParam>,
    },
    /// The midpoints of the parent's feature edges (`min_angle` radians,
    /// 30 degrees when absent); with `along_edge`, `up` follows the edge.
    Edges {
        #[serde(default, skip_serializing_if = "Option::is_none")]
        min_angle: Option<Num>,
        #[serde(default, skip_serializing_if = "std::ops::Not::not")]
        along_edge: bool,
    },
}

/// Which way selected points must face: within `max_angle` radians of
/// `direction` (in the parent's unit frame).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FacingParam {
    #[serde(default = "up_direction")]
    pub direction: [f64; 3],
    pub max_angle: Num,
}

fn up_direction() -> [f64; 3] {
    [0.0, 1.0, 0.0]
}

impl SelectionParam {
    /// A plain scatter of `n` points.
    pub fn scatter(n: f64) -> SelectionParam {
        SelectionParam::Scatter { n: Num::Const(n), spacing: None, facing: None }
    }
}

/// Values for the open ends of a values node: a JSON list, or
/// `{"from", "to", "count"}` for `count` values evenly spaced from `from` to
/// `to`, both included.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ValueList {
    List(Vec<Num>),
    Range(ValueRange),
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ValueRange {
    pub from: Num,
    pub to: Num,
    pub count: Num,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ValuesNode {
    /// The name downstream expressions read the value by.
    pub variable: String,
    pub values: ValueList,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct RandomNode {
    /// One weight per outgoing wire, in wire order; missing weights are 1.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub weights: Vec<Num>,
    /// Names the node's random stream; defaults to the node's id.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub key: Option<String>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InstanceNode {
    /// The id of the subgraph instanced.
    pub subgraph: String,
    /// Values for its exposed parameters; missing ones take their defaults.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub params: BTreeMap<String, Num>,
}

impl Document {
    /// An empty document holding only a root.
    pub fn new(name: &str) -> Document {
        Document {
            name: name.into(),
            settings: Settings::default(),
            graph: Graph { nodes: vec![Node::new("root", NodeKind::Root)], ..Graph::default() },
            subgraphs: Vec::new(),
            assets: Vec::new(),
        }
    }

    /// The asset with this id.
    pub fn asset(&self, id: &str) -> Option<&Asset> {
        self.assets.iter().find(|a| a.id == id)
    }

    /// The detail nodes (of every graph) whose shape is the asset `asset`,
    /// as (subgraph, node id).
    pub fn uses_of_asset<'a>(&'a self, asset: &'a str) -> impl Iterator<Item = (Option<&'a str>, &'a str)> + 'a {
        let graphs =
            std::iter::once((None, &self.graph)).chain(self.subgraphs.iter().map(|s| (Some(s.id.as_str()), &s.graph)));
        graphs.flat_map(move |(scope, graph)| {
            graph.nodes.iter().filter_map(move |n| match &n.kind {
                NodeKind::Detail(d) if d.shape.mesh() == Some(asset) => Some((scope, n.id.as_str())),
                _ => None,
            })
        })
    }

    /// The subgraph with this id.
    pub fn subgraph(&self, id: &str) -> Option<&Subgraph> {
        self.subgraphs.iter().find(|s| s.id == id)
    }

    /// The main graph (`scope` `None`) or the graph of the subgraph `scope`;
    /// `None` when there is no such subgraph.
    pub fn graph_of(&self, scope: Option<&str>) -> Option<&Graph> {
        match scope {
            None => Some(&self.graph),
            Some(id) => self.subgraph(id).map(|s| &s.graph),
        }
    }

    /// What the artist calls `node`: its name, or its id where it has none
    /// (or where the document has no such node).
    pub fn label_of<'a>(&'a self, node: &'a NodeRef) -> &'a str {
        self.graph_of(node.subgraph.as_deref()).and_then(|g| g.node(&node.node)).map_or(node.node.as_str(), Node::label)
    }

    /// What exported files call each of `nodes`: its id as a [`NodeRef`]
    /// shows it (`subgraph/id`), which traces a placement back, and the
    /// artist's name for it ([`Document::label_of`], `subgraph/name`). Each
    /// graph is indexed once, so that naming every origin of a large
    /// document is not a scan of its graph per origin.
    pub fn ids_and_labels(&self, nodes: &[NodeRef]) -> (Vec<String>, Vec<String>) {
        let main = crate::index::GraphIndex::new(&self.graph);
        let subgraphs: std::collections::HashMap<&str, crate::index::GraphIndex<'_>> =
            self.subgraphs.iter().map(|s| (s.id.as_str(), crate::index::GraphIndex::new(&s.graph))).collect();
        let label = |node: &NodeRef| -> String {
            let index = match &node.subgraph {
                None => Some(&main),
                Some(id) => subgraphs.get(id.as_str()),
            };
            let name = index.and_then(|i| i.node_by_id(&node.node)).map_or(node.node.as_str(), Node::label);
            match &node.subgraph {
                Some(subgraph) => format!("{subgraph}/{name}"),
                None => name.to_owned(),
            }
        };
        (nodes.iter().map(ToString::to_string).collect(), nodes.iter().map(label).collect())
    }

    /// [`Document::graph_of`], to change it.
    pub fn graph_of_mut(&mut self, scope: Option<&str>) -> Option<&mut Graph> {
        match scope {
            None => Some(&mut self.graph),
            Some(id) => self.subgraphs.iter_mut().find(|s| s.id == id).map(|s| &mut s.graph),
        }
    }
}

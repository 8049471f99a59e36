//! A structure-aware generator of plausible documents: fuzzer bytes become
//! a [`GraphSpec`] (through `arbitrary`), and that a document with a root,
//! nodes of every kind, wires that mostly run forward (some backward, which
//! validation must refuse), subgraphs with parameters that instance each
//! other, and expressions over a few value names. Random bytes alone would
//! rarely get past the JSON parser; these reach validation, compilation and
//! evaluation.

use std::collections::BTreeMap;

use arbitrary::Arbitrary;
use greeble::{Axis, Face, Shape};
use greeble_graph::{
    Asset, ColorParam, DetailNode, Document, Expr, FacingParam, Graph, InstanceNode, MeshData, Node, NodeKind, Num,
    ParamDef, RandomNode, SelectionParam, Settings, ShapeRef, Subgraph, ValueList, ValueRange, ValuesNode,
    VariationParam, Vec3Param, Wire,
};

/// The value and parameter names expressions read.
const NAMES: [&str; 5] = ["a", "b", "h", "t", "x"];
/// At most this many nodes per graph and subgraphs per document.
const MAX_NODES: usize = 40;
const MAX_SUBGRAPHS: usize = 3;

#[derive(Arbitrary, Debug)]
pub struct GraphSpec {
    settings: SettingsSpec,
    main: PartSpec,
    subgraphs: Vec<PartSpec>,
}

#[derive(Arbitrary, Debug)]
struct SettingsSpec {
    seed: u8,
    max_depth: u8,
    min_size: u8,
    budget: u16,
}

/// A detail's material: colour, metallic, roughness, and the two colour jitters.
#[derive(Arbitrary, Debug)]
struct MaterialSpec {
    color: [u8; 3],
    /// A colour of numbers (which may read values and parameters) instead of `color`.
    hsv: Option<[NumSpec; 3]>,
    emissive_rgb: Option<[NumSpec; 3]>,
    metallic: NumSpec,
    roughness: NumSpec,
    jitter: [NumSpec; 2],
}

#[derive(Arbitrary, Debug)]
struct PartSpec {
    nodes: Vec<NodeSpec>,
    wires: Vec<(u8, u8)>,
    params: Vec<(u8, i8)>,
    /// Frames: a colour and the nodes each holds (some past the end: missing nodes).
    frames: Vec<([u8; 3], Vec<u8>)>,
    /// Comments: a text choice and a position.
    comments: Vec<(u8, i16, i16)>,
}

#[derive(Arbitrary, Debug)]
enum NodeSpec {
    Detail {
        shape: u8,
        selection: SelectionSpec,
        scale: NumSpec,
        size: Option<[NumSpec; 3]>,
        up: u8,
        variation: Option<[NumSpec; 3]>,
        /// Boxed: large, and the other variants need none of it.
        material: Option<Box<MaterialSpec>>,
    },
    Values {
        name: u8,
        values: Vec<NumSpec>,
    },
    Range {
        name: u8,
        from: NumSpec,
        to: NumSpec,
        count: NumSpec,
    },
    Random {
        weights: Vec<NumSpec>,
    },
    Done,
    Instance {
        subgraph: u8,
        params: Vec<(u8, NumSpec)>,
    },
    Reroute,
}

#[derive(Arbitrary, Debug)]
enum SelectionSpec {
    Centre,
    Face(u8),
    CubeFaces(u8),
    CylinderLoop(NumSpec, NumSpec),
    SphereLoop(NumSpec, NumSpec),
    Grid(u8, NumSpec, NumSpec),
    Row(u8, NumSpec),
    Scatter(NumSpec),
    ScatterSpaced(NumSpec, NumSpec, Option<NumSpec>),
    Faces(Option<NumSpec>, Option<NumSpec>),
    Vertices(Option<NumSpec>),
    Edges(Option<NumSpec>, bool),
}

#[derive(Arbitrary, Debug)]
enum NumSpec {
    Small(i8),
    Fraction(u8),
    Float(f64),
    Expr(ExprSpec),
}

#[derive(Arbitrary, Debug)]
enum ExprSpec {
    Number(i8),
    Name(u8),
    Add(Box<ExprSpec>, Box<ExprSpec>),
    Subtract(Box<ExprSpec>, Box<ExprSpec>),
    Multiply(Box<ExprSpec>, Box<ExprSpec>),
    Divide(Box<ExprSpec>, Box<ExprSpec>),
    Power(Box<ExprSpec>, Box<ExprSpec>),
    Negate(Box<ExprSpec>),
    Function(u8, Box<ExprSpec>),
    Pair(u8, Box<ExprSpec>, Box<ExprSpec>),
}

impl ExprSpec {
    /// The expression's text, nested at most `depth` deep.
    fn text(&self, depth: u32) -> String {
        const FUNCTIONS: [&str; 6] = ["sin", "cos", "abs", "sqrt", "floor", "exp"];
        const PAIRS: [&str; 3] = ["min", "max", "atan2"];
        if depth == 0 {
            return "1".into();
        }
        let d = depth - 1;
        match self {
            ExprSpec::Number(v) => format!("{}", *v as f64 / 8.0),
            ExprSpec::Name(i) => NAMES[*i as usize % NAMES.len()].into(),
            ExprSpec::Add(a, b) => format!("{} + {}", a.text(d), b.text(d)),
            ExprSpec::Subtract(a, b) => format!("{} - ({})", a.text(d), b.text(d)),
            ExprSpec::Multiply(a, b) => format!("({}) * ({})", a.text(d), b.text(d)),
            ExprSpec::Divide(a, b) => format!("({}) / ({})", a.text(d), b.text(d)),
            ExprSpec::Power(a, b) => format!("({}) ^ ({})", a.text(d), b.text(d)),
            ExprSpec::Negate(a) => format!("-({})", a.text(d)),
            ExprSpec::Function(f, a) => format!("{}({})", FUNCTIONS[*f as usize % FUNCTIONS.len()], a.text(d)),
            ExprSpec::Pair(f, a, b) => format!("{}({}, {})", PAIRS[*f as usize % PAIRS.len()], a.text(d), b.text(d)),
        }
    }
}

impl NumSpec {
    fn num(&self) -> Num {
        match self {
            NumSpec::Small(v) => Num::Const(*v as f64),
            NumSpec::Fraction(v) => Num::Const(*v as f64 / 255.0),
            // Documents only ever hold finite numbers (JSON has no others).
            NumSpec::Float(v) => Num::Const(if v.is_finite() { *v } else { 0.0 }),
            NumSpec::Expr(e) => Expr::parse(&e.text(5)).map_or(Num::Const(1.0), Num::Expr),
        }
    }
}

impl SelectionSpec {
    fn selection(&self) -> SelectionParam {
        let face = |f: &u8| Face::ALL[*f as usize % 6];
        match self {
            SelectionSpec::Centre => SelectionParam::Centre,
            SelectionSpec::Face(f) => match face(f) {
                Face::Right => SelectionParam::FaceRight,
                Face::Left => SelectionParam::FaceLeft,
                Face::Up => SelectionParam::FaceUp,
                Face::Down => SelectionParam::FaceDown,
                Face::Front => SelectionParam::FaceFront,
                Face::Back => SelectionParam::FaceBack,
            },
            SelectionSpec::CubeFaces(a) => {
                const AXES: [&str; 8] = ["x", "y", "z", "xy", "xz", "yz", "xyz", "xx"];
                SelectionParam::CubeFaces { axes: AXES[*a as usize % AXES.len()].into() }
            }
            SelectionSpec::CylinderLoop(n, h) => SelectionParam::CylinderLoop { n: n.num(), h: h.num() },
            SelectionSpec::SphereLoop(n, p) => SelectionParam::SphereLoop { n: n.num(), p: p.num() },
            SelectionSpec::Grid(f, n, m) => SelectionParam::Grid { face: face(f), n: n.num(), m: m.num() },
            SelectionSpec::Row(a, n) => {
                SelectionParam::Row { axis: [Axis::X, Axis::Y, Axis::Z][*a as usize % 3], n: n.num() }
            }
            SelectionSpec::Scatter(n) => SelectionParam::Scatter { n: n.num(), spacing: None, facing: None },
            SelectionSpec::ScatterSpaced(n, spacing, facing) => SelectionParam::Scatter {
                n: n.num(),
                spacing: Some(spacing.num()),
                facing: facing.as_ref().map(up_facing),
            },
            SelectionSpec::Faces(facing, min_area) => SelectionParam::Faces {
                facing: facing.as_ref().map(up_facing),
                min_area: min_area.as_ref().map(NumSpec::num),
            },
            SelectionSpec::Vertices(facing) => SelectionParam::Vertices { facing: facing.as_ref().map(up_facing) },
            SelectionSpec::Edges(min_angle, along_edge) => {
                SelectionParam::Edges { min_angle: min_angle.as_ref().map(NumSpec::num), along_edge: *along_edge }
            }
        }
    }
}

/// Facing up within the angle `max_angle`.
fn up_facing(max_angle: &NumSpec) -> FacingParam {
    FacingParam { direction: [0.0, 1.0, 0.0], max_angle: max_angle.num() }
}

/// The asset every generated document carries: a tetrahedron, small enough
/// that building it costs nothing next to the evaluation.
pub const KIT_ASSET: &str = "kit";

fn kit_asset() -> Asset {
    let data = MeshData {
        positions: vec![[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 3.0]],
        indices: vec![0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3],
        ..MeshData::default()
    };
    #[allow(clippy::expect_used, reason = "a fixed, valid mesh")]
    Asset::new(KIT_ASSET.into(), "Kit part".into(), "generated".into(), data).expect("the kit asset is valid")
}

impl NodeSpec {
    fn kind(&self, subgraphs: usize) -> NodeKind {
        match self {
            NodeSpec::Detail { shape, selection, scale, size, up, variation, material } => {
                let ups = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0]];
                let [x, y, z] = ups[*up as usize % ups.len()];
                let shape = match *shape as usize % 4 {
                    3 => ShapeRef::Mesh(KIT_ASSET.into()),
                    k => ShapeRef::Primitive(Shape::PRIMITIVES[k]),
                };
                let mut d = DetailNode::new(shape, selection.selection());
                d.scale = Vec3Param::Uniform(scale.num());
                if let Some([x, y, z]) = size {
                    d.size = Vec3Param::PerAxis([x.num(), y.num(), z.num()]);
                }
                d.up = Vec3Param::new(x, y, z);
                if let Some([keep, scale_jitter, spin_jitter]) = variation {
                    d.variation = VariationParam {
                        keep: keep.num(),
                        scale_jitter: scale_jitter.num(),
                        spin_jitter: spin_jitter.num(),
                        ..VariationParam::default()
                    };
                }
                if let Some(MaterialSpec { color, hsv, emissive_rgb, metallic, roughness, jitter: [hue, value] }) =
                    material.as_deref()
                {
                    let numbers = |n: &[NumSpec; 3]| [n[0].num(), n[1].num(), n[2].num()];
                    d.material = greeble_graph::MaterialParam {
                        color: Some(
                            hsv.as_ref()
                                .map_or(ColorParam::Hex(greeble_graph::Srgb(*color)), |n| ColorParam::Hsv(numbers(n))),
                        ),
                        metallic: Some(metallic.num()),
                        roughness: Some(roughness.num()),
                        emissive: emissive_rgb.as_ref().map(|n| ColorParam::Rgb(numbers(n))),
                    };
                    d.variation.hue_jitter = hue.num();
                    d.variation.value_jitter = value.num();
                }
                NodeKind::Detail(d)
            }
            NodeSpec::Values { name, values } => NodeKind::Values(ValuesNode {
                variable: NAMES[*name as usize % NAMES.len()].into(),
                values: ValueList::List(values.iter().take(6).map(NumSpec::num).collect()),
            }),
            NodeSpec::Range { name, from, to, count } => NodeKind::Values(ValuesNode {
                variable: NAMES[*name as usize % NAMES.len()].into(),
                values: ValueList::Range(ValueRange { from: from.num(), to: to.num(), count: count.num() }),
            }),
            NodeSpec::Random { weights } => {
                NodeKind::Random(RandomNode { weights: weights.iter().take(8).map(NumSpec::num).collect(), key: None })
            }
            NodeSpec::Done => NodeKind::Done,
            NodeSpec::Reroute => NodeKind::Reroute,
            NodeSpec::Instance { subgraph, params } => {
                // Now and then an instance of a subgraph that does not exist.
                let id = if subgraphs == 0 || *subgraph == u8::MAX {
                    "missing".to_owned()
                } else {
                    format!("s{}", *subgraph as usize % subgraphs)
                };
                let params: BTreeMap<String, Num> = params
                    .iter()
                    .take(4)
                    .map(|(n, v)| (NAMES[*n as usize % NAMES.len()].to_owned(), v.num()))
                    .collect();
                NodeKind::Instance(InstanceNode { subgraph: id, params })
            }
        }
    }
}

impl PartSpec {
    /// The graph: `first` (root or input) first, the nodes, then (in a
    /// subgraph) an output; wires mostly forward.
    fn graph(&self, first: NodeKind, output: bool, subgraphs: usize) -> Graph {
        let mut nodes = vec![Node::new(first.name(), first)];
        for (i, spec) in self.nodes.iter().take(MAX_NODES).enumerate() {
            let mut node = Node::new(&format!("n{i}"), spec.kind(subgraphs));
            node.position = [i as f32 * 160.0, (i % 4) as f32 * 90.0];
            nodes.push(node);
        }
        if output {
            nodes.push(Node::new("out", NodeKind::Output));
        }
        let n = nodes.len();
        let wires = self
            .wires
            .iter()
            .take(MAX_NODES * 2)
            .map(|&(a, b)| {
                let (from, to) = (a as usize % n, b as usize % n);
                // Backward only when the high bit says so (cycles, which must be refused).
                let (from, to) = if from > to && a & 0x80 == 0 { (to, from) } else { (from, to) };
                Wire::new(&nodes[from].id, &nodes[to].id)
            })
            .collect();
        // A node is in one frame at most, and a frame holds one at least
        // (documents that break either are refused); some ids name no node.
        let mut framed = std::collections::HashSet::new();
        let mut frames = Vec::new();
        for (k, (color, members)) in self.frames.iter().take(4).enumerate() {
            let members: Vec<String> =
                members.iter().take(6).filter(|&&m| framed.insert(m)).map(|&m| format!("n{m}")).collect();
            if members.is_empty() || framed.len() > nodes.len() {
                continue;
            }
            frames.push(greeble_graph::Frame {
                id: format!("frame-{k}"),
                title: ["", "Bolts", "a \"quoted\" title"][k % 3].to_owned(),
                color: greeble_graph::Srgb(*color),
                nodes: members,
            });
        }
        let comments = self
            .comments
            .iter()
            .take(4)
            .enumerate()
            .map(|(k, &(text, x, y))| greeble_graph::Comment {
                id: format!("comment-{k}"),
                text: ["", "note", "two\nlines", "ünïcode ✓"][text as usize % 4].to_owned(),
                position: [f32::from(x) * 0.5, f32::from(y) * 0.25],
            })
            .collect();
        Graph { nodes, wires, frames, comments }
    }
}

impl GraphSpec {
    /// The document this spec describes.
    pub fn document(&self) -> Document {
        let subgraphs = self.subgraphs.len().min(MAX_SUBGRAPHS);
        let s = &self.settings;
        let settings = Settings {
            seed: s.seed as u64,
            max_depth: (s.max_depth % 12) as u32,
            min_size: s.min_size as f64 / 512.0,
            budget: s.budget as u64,
        };
        let library = self
            .subgraphs
            .iter()
            .take(MAX_SUBGRAPHS)
            .enumerate()
            .map(|(i, part)| Subgraph {
                id: format!("s{i}"),
                name: format!("Subgraph {i}"),
                params: part
                    .params
                    .iter()
                    .take(3)
                    .map(|(n, d)| ParamDef { name: NAMES[*n as usize % NAMES.len()].into(), default: *d as f64 / 16.0 })
                    .collect(),
                graph: part.graph(NodeKind::Input, true, subgraphs),
            })
            .collect();
        Document {
            name: "generated".into(),
            settings,
            graph: self.main.graph(NodeKind::Root, false, subgraphs),
            subgraphs: library,
            assets: vec![kit_asset()],
        }
    }
}

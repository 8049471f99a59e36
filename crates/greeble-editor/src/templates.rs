//! The nodes the add menu offers: each with a label, a one-line description
//! in the artist's words, and what a search finds it by. Detail nodes come
//! in one entry per shape and, for searches, one per shape and selection
//! ("scatter" finds "Cube on scatter"); the document's meshes are shapes
//! like the primitives ("Hull" places the asset `hull`). New details get
//! the paper's up (+X, its "fwd"), written explicitly (docs/semantics.md §2);
//! new mesh details keep the mesh's own up (+Y) and size.

use greeble::{Axis, Face, Shape};
use greeble_graph::{
    Asset, DetailNode, FacingParam, Node, NodeKind, Num, RandomNode, SelectionParam, ShapeRef, ValueList, ValuesNode,
    Vec3Param,
};

/// What a template makes.
#[derive(Clone, Debug, PartialEq)]
pub enum TemplateKind {
    Detail { shape: ShapeRef, selection: SelectionParam },
    Values,
    Random,
    Reroute,
    Done,
}

/// One entry of the add menu.
#[derive(Clone, Debug, PartialEq)]
pub struct Template {
    pub label: String,
    pub description: String,
    /// Words a search matches besides the label.
    keywords: String,
    pub kind: TemplateKind,
}

/// Every selection, with its document name and what it does.
pub fn selections() -> [(SelectionParam, &'static str); 16] {
    let n = |v: f64| Num::Const(v);
    [
        (SelectionParam::Centre, "one point at the parent's centre, pointing up"),
        (SelectionParam::FaceUp, "the centre of the parent's top face"),
        (SelectionParam::FaceDown, "the centre of the parent's bottom face"),
        (SelectionParam::FaceRight, "the centre of the parent's +X face"),
        (SelectionParam::FaceLeft, "the centre of the parent's -X face"),
        (SelectionParam::FaceFront, "the centre of the parent's +Z face"),
        (SelectionParam::FaceBack, "the centre of the parent's -Z face"),
        (SelectionParam::CubeFaces { axes: "xz".into() }, "both faces of each chosen axis"),
        (SelectionParam::CylinderLoop { n: n(6.0), h: n(0.0) }, "n points around a cylinder at height h"),
        (SelectionParam::SphereLoop { n: n(8.0), p: n(0.0) }, "n points around a sphere at latitude p"),
        (SelectionParam::Grid { face: Face::Up, n: n(3.0), m: n(3.0) }, "an n by m grid of cells on one face"),
        (SelectionParam::Row { axis: Axis::X, n: n(5.0) }, "n evenly spaced points along an axis"),
        (SelectionParam::scatter(10.0), "n random points over the parent's surface"),
        (
            SelectionParam::Faces {
                facing: Some(FacingParam { direction: [0.0, 1.0, 0.0], max_angle: n(0.5) }),
                min_area: None,
            },
            "one point per face of the parent's mesh (here: the faces looking up)",
        ),
        (SelectionParam::Vertices { facing: None }, "every corner of the parent's mesh"),
        (
            SelectionParam::Edges { min_angle: None, along_edge: true },
            "the middle of every sharp edge of the parent's mesh, up along the edge",
        ),
    ]
}

/// Whether every word of `query` is a whole word of `label` (case aside).
pub fn whole_words_match(label: &str, query: &str) -> bool {
    let label = label.to_lowercase();
    let words: Vec<&str> = label.split_whitespace().collect();
    query.to_lowercase().split_whitespace().all(|q| words.contains(&q))
}

/// The document name of a selection (`face_up`, `cylinder_loop`).
pub fn selection_name(s: &SelectionParam) -> &'static str {
    match s {
        SelectionParam::Centre => "centre",
        SelectionParam::FaceRight => "face_right",
        SelectionParam::FaceLeft => "face_left",
        SelectionParam::FaceUp => "face_up",
        SelectionParam::FaceDown => "face_down",
        SelectionParam::FaceFront => "face_front",
        SelectionParam::FaceBack => "face_back",
        SelectionParam::CubeFaces { .. } => "cube_faces",
        SelectionParam::CylinderLoop { .. } => "cylinder_loop",
        SelectionParam::SphereLoop { .. } => "sphere_loop",
        SelectionParam::Grid { .. } => "grid",
        SelectionParam::Row { .. } => "row",
        SelectionParam::Scatter { .. } => "scatter",
        SelectionParam::Faces { .. } => "faces",
        SelectionParam::Vertices { .. } => "vertices",
        SelectionParam::Edges { .. } => "edges",
    }
}

fn capitalised(name: &str) -> String {
    let mut chars = name.chars();
    chars.next().map_or_else(String::new, |first| first.to_uppercase().chain(chars).collect())
}

impl Template {
    /// A detail of `shape` on its parent's top face (the menu's first entries).
    pub fn detail(shape: Shape) -> Template {
        Template {
            label: capitalised(shape.name()),
            description: format!(
                "places a {shape} on each placement of its parent (on the top face; change the selection below)"
            ),
            keywords: format!("detail {shape} shape primitive"),
            kind: TemplateKind::Detail { shape: shape.into(), selection: SelectionParam::FaceUp },
        }
    }

    /// A detail placing one of the document's meshes, at its parent's centre
    /// (a hull stands where its parent is; a kit part is then moved onto faces).
    pub fn mesh(asset: &Asset) -> Template {
        Template {
            label: capitalised(&asset.name),
            description: format!(
                "places the mesh {} ({} triangles, from {}) at its parent's centre",
                asset.name,
                asset.triangle_count(),
                if asset.source.is_empty() { "this document" } else { &asset.source }
            ),
            keywords: format!("detail mesh asset kit part {} {}", asset.id, asset.source),
            kind: TemplateKind::Detail { shape: ShapeRef::Mesh(asset.id.clone()), selection: SelectionParam::Centre },
        }
    }

    /// A detail placing `asset` with a given selection (found by searching:
    /// "bolt faces" finds "Bolt on faces").
    pub fn mesh_on(asset: &Asset, selection: SelectionParam, what: &str) -> Template {
        let name = selection_name(&selection);
        Template {
            label: format!("{} on {name}", capitalised(&asset.name)),
            description: format!("the mesh {} at each of {what}", asset.name),
            keywords: format!("detail mesh asset {} {name} {}", asset.id, name.replace('_', " ")),
            kind: TemplateKind::Detail { shape: ShapeRef::Mesh(asset.id.clone()), selection },
        }
    }

    /// The size a new node of this template gets: a mesh put on a
    /// selection is a kit part, a tenth of its parent; everything else 1.
    fn size(&self) -> f64 {
        match &self.kind {
            TemplateKind::Detail { shape: ShapeRef::Mesh(_), selection } if *selection != SelectionParam::Centre => 0.1,
            _ => 1.0,
        }
    }

    /// A detail of `shape` with a given selection (found by searching).
    pub fn detail_on(shape: Shape, selection: SelectionParam, what: &str) -> Template {
        let name = selection_name(&selection);
        Template {
            label: format!("{} on {name}", capitalised(shape.name())),
            description: format!("a {shape} at each of {what}"),
            keywords: format!("detail {shape} {name} {}", name.replace('_', " ")),
            kind: TemplateKind::Detail { shape: shape.into(), selection },
        }
    }

    pub fn values() -> Template {
        Template {
            label: "Values".into(),
            description:
                "places what follows once per value, which its expressions read by name (the paper's pure_branch)"
                    .into(),
            keywords: "values pure_branch list range variable repeat each".into(),
            kind: TemplateKind::Values,
        }
    }

    pub fn random() -> Template {
        Template {
            label: "Random pick".into(),
            description: "places one of the nodes it is wired to, picked at random per placement by weight".into(),
            keywords: "random choice choose pick weight variation".into(),
            kind: TemplateKind::Random,
        }
    }

    pub fn done() -> Template {
        Template {
            label: "Done".into(),
            description: "places nothing: ends a branch so nothing more is grafted below it".into(),
            keywords: "done end stop nothing close".into(),
            kind: TemplateKind::Done,
        }
    }

    pub fn reroute() -> Template {
        Template {
            label: "Reroute".into(),
            description: "a dot that passes wires through, to route them tidily; changes nothing placed".into(),
            keywords: "reroute dot pass through wire route tidy elbow".into(),
            kind: TemplateKind::Reroute,
        }
    }

    /// The entries shown before anything is typed: the primitives, the
    /// document's meshes, then the other kinds of node.
    pub fn menu(assets: &[Asset]) -> Vec<Template> {
        let mut all: Vec<Template> = Shape::PRIMITIVES.into_iter().map(Template::detail).collect();
        all.extend(assets.iter().map(Template::mesh));
        all.extend([Template::values(), Template::random(), Template::reroute(), Template::done()]);
        all
    }

    /// The entries a search looks through: the menu, and every shape on every selection.
    pub fn searchable(assets: &[Asset]) -> Vec<Template> {
        let mut all = Template::menu(assets);
        for shape in Shape::PRIMITIVES {
            for (selection, what) in selections() {
                all.push(Template::detail_on(shape, selection, what));
            }
        }
        for asset in assets {
            for (selection, what) in selections() {
                all.push(Template::mesh_on(asset, selection, what));
            }
        }
        all
    }

    /// Whether every word of `query` is in the label, description or keywords.
    pub fn matches(&self, query: &str) -> bool {
        let haystack = format!("{} {} {}", self.label, self.description, self.keywords).to_lowercase();
        query.to_lowercase().split_whitespace().all(|word| haystack.contains(word))
    }

    /// Whether the node it makes has no output (Done): it cannot be a parent.
    pub fn is_leaf(&self) -> bool {
        matches!(self.kind, TemplateKind::Done)
    }

    /// The stem of the new node's id (`cube`, `values`, a mesh's asset id).
    pub fn id_stem(&self) -> &str {
        match &self.kind {
            TemplateKind::Detail { shape: ShapeRef::Primitive(shape), .. } => shape.name(),
            TemplateKind::Detail { shape: ShapeRef::Mesh(id), .. } => id,
            TemplateKind::Values => "values",
            TemplateKind::Random => "random",
            TemplateKind::Reroute => "reroute",
            TemplateKind::Done => "done",
        }
    }

    /// A new node of this template with the id `id`.
    pub fn node(&self, id: String, position: [f32; 2]) -> Node {
        let kind = match &self.kind {
            TemplateKind::Detail { shape, selection } => {
                let mut d = DetailNode::new(shape.clone(), selection.clone());
                if shape.primitive().is_some() {
                    d.scale = Vec3Param::splat(0.3);
                    // The paper's "fwd", which keeps "up" up below the root.
                    d.up = Vec3Param::new(1.0, 0.0, 0.0);
                }
                // A mesh keeps its file's up (+Y, turned onto the normal it
                // stands on): a hull stands as modelled, a kit part's top
                // faces out of the face it is put on.
                d.size = Vec3Param::splat(self.size());
                NodeKind::Detail(d)
            }
            TemplateKind::Values => NodeKind::Values(ValuesNode {
                variable: "v".into(),
                values: ValueList::List(vec![0.0.into(), 0.5.into()]),
            }),
            TemplateKind::Random => NodeKind::Random(RandomNode::default()),
            TemplateKind::Reroute => NodeKind::Reroute,
            TemplateKind::Done => NodeKind::Done,
        };
        Node { id, name: None, position, kind }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_search_finds_nodes_by_what_they_do() {
        let found: Vec<String> =
            Template::searchable(&[]).into_iter().filter(|t| t.matches("scatter")).map(|t| t.label).collect();
        assert_eq!(found, ["Cube on scatter", "Cylinder on scatter", "Sphere on scatter"]);
        assert!(Template::searchable(&[]).iter().any(|t| t.matches("pure_branch") && t.kind == TemplateKind::Values));
        assert!(Template::menu(&[]).iter().all(|t| !t.description.is_empty()));
        assert!(whole_words_match("Bolt on faces", "bolt faces"));
        assert!(!whole_words_match("Bolt on cube_faces", "bolt faces"));
    }

    #[test]
    fn new_details_stand_with_the_papers_up() {
        let node = Template::detail(Shape::Cube).node("cube-1".into(), [0.0, 0.0]);
        let NodeKind::Detail(d) = node.kind else { panic!("a detail") };
        assert_eq!(d.up, Vec3Param::new(1.0, 0.0, 0.0));
    }
}

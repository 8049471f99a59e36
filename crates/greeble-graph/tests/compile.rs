//! What compiled documents place: shared continuations, values, random
//! nodes, subgraphs, and the stability of randomness across edits.

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a test: a failure is a bug to see, with its message")]

use greeble::Shape;
use greeble_graph::{Document, NodeKind, Num};
use serde_json::{Value, json};

fn doc(nodes: Value, wires: Value, subgraphs: Value) -> Document {
    let text = json!({ "format": "greeble", "version": 2, "nodes": nodes, "wires": wires, "subgraphs": subgraphs });
    Document::from_json(&text.to_string()).unwrap()
}

fn detail(id: &str, shape: &str, selection: Value, scale: Value) -> Value {
    json!({ "id": id, "kind": "detail", "shape": shape, "selection": selection, "scale": scale, "up": [1, 0, 0] })
}

fn run(d: &Document) -> greeble::Evaluation {
    d.compile().unwrap_or_else(|p| panic!("{p:#?}")).evaluate()
}

#[test]
fn a_node_below_several_parents_is_grafted_under_each() {
    let d = doc(
        json!([
            { "id": "root", "kind": "root" },
            detail("base", "cube", json!({"kind": "centre"}), json!(1)),
            detail("left", "cube", json!({"kind": "face_left"}), json!(0.5)),
            detail("right", "cube", json!({"kind": "face_right"}), json!(0.5)),
            detail("cap", "sphere", json!({"kind": "cube_faces", "axes": "y"}), json!(0.2))
        ]),
        json!([
            { "from": "root", "to": "base" }, { "from": "base", "to": "left" }, { "from": "base", "to": "right" },
            { "from": "left", "to": "cap" }, { "from": "right", "to": "cap" }
        ]),
        json!([]),
    );
    let out = run(&d);
    assert_eq!(out.instances.batch(Shape::Sphere).len(), 4);
    let compiled = d.compile().unwrap();
    // The shared node is compiled once and both parents refer to it.
    assert_eq!(compiled.program.nodes().len(), 4);
}

#[test]
fn values_bind_per_open_end_and_ranges_include_both_ends() {
    let d = doc(
        json!([
            { "id": "root", "kind": "root" },
            { "id": "trunk", "kind": "detail", "shape": "cylinder", "selection": { "kind": "centre" } },
            { "id": "rows", "kind": "values", "variable": "r", "values": { "from": -1, "to": 1, "count": 5 } },
            detail("ring", "cube", json!({"kind": "cylinder_loop", "n": "3 + r * 2 + 2", "h": "r * 0.9"}), json!("0.1 + 0.05 * (r + 1)"))
        ]),
        json!([{ "from": "root", "to": "trunk" }, { "from": "trunk", "to": "rows" }, { "from": "rows", "to": "ring" }]),
        json!([]),
    );
    let out = run(&d);
    // r = -1, -0.5, 0, 0.5, 1 gives loops of 3, 4, 5, 6, 7 cubes (Fig. 5: parameters per row).
    assert_eq!(out.instances.batch(Shape::Cube).len(), 3 + 4 + 5 + 6 + 7);
    let first_of_each_row: Vec<(f32, f32)> = out
        .instances
        .iter_canonical()
        .filter(|p| p.shape == Shape::Cube)
        .map(|p| (p.transform.w_axis.y, p.transform.x_axis.length()))
        .collect();
    assert!((first_of_each_row[0].0 + 0.9).abs() < 1e-6 && (first_of_each_row[0].1 - 0.1).abs() < 1e-6);
    assert!(
        (first_of_each_row.last().unwrap().0 - 0.9).abs() < 1e-6
            && (first_of_each_row.last().unwrap().1 - 0.2).abs() < 1e-6
    );
}

#[test]
fn random_nodes_pick_per_placement_and_done_places_nothing() {
    let d = doc(
        json!([
            { "id": "root", "kind": "root" },
            { "id": "trunk", "kind": "detail", "shape": "cylinder", "selection": { "kind": "centre" } },
            detail("studs", "cube", json!({"kind": "cylinder_loop", "n": 400, "h": 0}), json!(0.01)),
            { "id": "pick", "kind": "random", "weights": [1, 1] },
            detail("ball", "sphere", json!({"kind": "face_right"}), json!(0.5)),
            { "id": "none", "kind": "done" }
        ]),
        json!([
            { "from": "root", "to": "trunk" }, { "from": "trunk", "to": "studs" }, { "from": "studs", "to": "pick" },
            { "from": "pick", "to": "ball" }, { "from": "pick", "to": "none" }
        ]),
        json!([]),
    );
    let balls = run(&d).instances.batch(Shape::Sphere).len();
    assert!((150..250).contains(&balls), "about half of 400: {balls}");
}

/// A document with a random scatter under `left` and an editable count under `right`.
fn two_sides(right_count: u32) -> Document {
    doc(
        json!([
            { "id": "root", "kind": "root" },
            { "id": "base", "kind": "detail", "shape": "cube", "selection": { "kind": "centre" } },
            { "id": "right", "kind": "detail", "shape": "sphere", "selection": { "kind": "cylinder_loop", "n": right_count, "h": 0 }, "scale": 0.1 },
            { "id": "left", "kind": "detail", "shape": "cube", "selection": { "kind": "scatter", "n": 30 }, "scale": 0.05,
              "variation": { "keep": 0.5, "scale_jitter": 0.3 } }
        ]),
        json!([{ "from": "root", "to": "base" }, { "from": "base", "to": "right" }, { "from": "base", "to": "left" }]),
        json!([]),
    )
}

#[test]
fn editing_one_subtree_does_not_reroll_another() {
    let a = run(&two_sides(4));
    let b = run(&two_sides(9));
    assert_eq!(a.instances.batch(Shape::Cube).transforms(), b.instances.batch(Shape::Cube).transforms());
    assert_ne!(a.instances.batch(Shape::Sphere).len(), b.instances.batch(Shape::Sphere).len());
    // Another seed re-rolls.
    let mut reseeded = two_sides(4);
    reseeded.settings.seed = 99;
    assert_ne!(run(&reseeded).instances.batch(Shape::Cube).transforms(), a.instances.batch(Shape::Cube).transforms());
}

#[test]
fn subgraph_parameters_and_outputs() {
    // A "bolt" subgraph: a shaft whose length is a parameter, with an output on its head.
    let d = doc(
        json!([
            { "id": "root", "kind": "root" },
            { "id": "plate", "kind": "detail", "shape": "cube", "selection": { "kind": "centre" }, "size": [2, 0.1, 2] },
            { "id": "short", "kind": "instance", "subgraph": "bolt", "params": { "length": 0.5 } },
            { "id": "long", "kind": "instance", "subgraph": "bolt" },
            detail("nut", "sphere", json!({"kind": "centre"}), json!(0.5))
        ]),
        json!([
            { "from": "root", "to": "plate" }, { "from": "plate", "to": "short" }, { "from": "plate", "to": "long" },
            { "from": "short", "to": "nut" }
        ]),
        json!([{
            "id": "bolt", "name": "Bolt", "params": [{ "name": "length", "default": 2 }],
            "nodes": [
                { "id": "in", "kind": "input" },
                { "id": "shaft", "kind": "detail", "shape": "cylinder", "selection": { "kind": "face_up" }, "scale": 0.1, "size": [1, "length", 1] },
                { "id": "head", "kind": "detail", "shape": "cube", "selection": { "kind": "face_up" }, "scale": 1.5 },
                { "id": "out", "kind": "output" }
            ],
            "wires": [{ "from": "in", "to": "shaft" }, { "from": "shaft", "to": "head" }, { "from": "head", "to": "out" }]
        }]),
    );
    let compiled = d.compile().unwrap();
    let out = compiled.evaluate();
    let shafts: Vec<f32> =
        out.instances.batch(Shape::Cylinder).transforms().iter().map(|m| m.y_axis.length()).collect();
    assert_eq!(shafts.len(), 2);
    assert!((shafts[0] - 0.05).abs() < 1e-6 && (shafts[1] - 0.2).abs() < 1e-6, "{shafts:?}");
    // Only the short bolt continues to the nut, which stands on its head (depth 3).
    let nuts: Vec<_> = out.instances.iter_canonical().filter(|p| p.shape == Shape::Sphere).collect();
    assert_eq!(nuts.len(), 1);
    assert_eq!(nuts[0].depth, 3);
    assert_eq!(compiled.origin(nuts[0].origin).unwrap().to_string(), "nut");
    let head = out.instances.iter_canonical().find(|p| p.shape == Shape::Cube && p.depth == 2).unwrap();
    assert_eq!(compiled.origin(head.origin).unwrap().to_string(), "bolt/head");
}

#[test]
fn huge_expansions_are_refused_not_exhausting_memory() {
    // Three nested values nodes of 100 values each would expand to a million nodes.
    let values = |id: &str, var: &str| json!({ "id": id, "kind": "values", "variable": var, "values": { "from": 0, "to": 1, "count": 100 } });
    let d = doc(
        json!([
            { "id": "root", "kind": "root" }, values("a", "a"), values("b", "b"), values("c", "c"),
            { "id": "x", "kind": "detail", "shape": "cube", "selection": { "kind": "centre" }, "scale": "0.1 + a + b + c" }
        ]),
        json!([{ "from": "root", "to": "a" }, { "from": "a", "to": "b" }, { "from": "b", "to": "c" }, { "from": "c", "to": "x" }]),
        json!([]),
    );
    let errors = d.compile().unwrap_err();
    assert_eq!(errors[0].kind, greeble_graph::ProblemKind::TooLarge, "{errors:?}");
    let at = &errors[0].node.as_ref().unwrap().node;
    assert!(["a", "b", "c", "x"].contains(&at.as_str()), "names the node where it stopped: {at}");
}

#[test]
fn an_edit_through_the_api_is_seen_by_compile() {
    let mut d = two_sides(4);
    if let NodeKind::Detail(detail) = &mut d.graph.nodes[2].kind {
        detail.selection = greeble_graph::SelectionParam::CylinderLoop { n: Num::Const(12.0), h: Num::Const(0.0) };
    }
    assert_eq!(run(&d).instances.batch(Shape::Sphere).len(), 12);
}

/// The paper's Fig. 3 tree (with a subgraph below it), wired directly or
/// through `reroutes` reroute dots on every wire.
fn fig3_with(reroutes: usize) -> Document {
    let mut nodes = vec![
        json!({ "id": "root", "kind": "root" }),
        json!({ "id": "trunk", "kind": "detail", "shape": "cylinder", "selection": { "kind": "centre" } }),
        json!({ "id": "rows", "kind": "values", "variable": "h", "values": [-0.5, 0, 0.5] }),
        detail("cubes", "cube", json!({"kind": "cylinder_loop", "n": 4, "h": "h"}), json!(0.2)),
        json!({ "id": "pick", "kind": "random", "weights": [1, 3] }),
        detail("ball", "sphere", json!({"kind": "face_up"}), json!(0.5)),
        json!({ "id": "studs", "kind": "instance", "subgraph": "studs" }),
    ];
    let direct = [
        ("root", "trunk"),
        ("trunk", "rows"),
        ("rows", "cubes"),
        ("cubes", "pick"),
        ("pick", "ball"),
        ("pick", "studs"),
    ];
    let mut wires = Vec::new();
    for (k, (from, to)) in direct.into_iter().enumerate() {
        let mut at = from.to_owned();
        for r in 0..reroutes {
            let id = format!("reroute-{k}-{r}");
            nodes.push(json!({ "id": id, "kind": "reroute", "position": [0, 0] }));
            wires.push(json!({ "from": at, "to": id }));
            at = id;
        }
        wires.push(json!({ "from": at, "to": to }));
    }
    let mut inner_wires = vec![];
    let mut inner_nodes = vec![
        json!({ "id": "in", "kind": "input" }),
        detail("stud", "cylinder", json!({"kind": "grid", "face": "up", "n": 2, "m": 2}), json!(0.2)),
    ];
    let mut at = "in".to_owned();
    for r in 0..reroutes {
        let id = format!("inner-{r}");
        inner_nodes.push(json!({ "id": id, "kind": "reroute" }));
        inner_wires.push(json!({ "from": at, "to": id }));
        at = id;
    }
    inner_wires.push(json!({ "from": at, "to": "stud" }));
    let subgraphs = json!([{ "id": "studs", "name": "Studs", "nodes": inner_nodes, "wires": inner_wires }]);
    let text = json!({ "format": "greeble", "version": 5, "nodes": nodes, "wires": wires, "subgraphs": subgraphs });
    Document::from_json(&text.to_string()).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn reroutes_pass_wires_through_and_change_nothing_placed() {
    let direct = run(&fig3_with(0));
    assert!(direct.instances.len() > 12, "{}", direct.instances.len());
    for reroutes in [1, 3] {
        let rerouted = fig3_with(reroutes);
        assert!(rerouted.validate().iter().all(|p| !p.is_error()), "{:#?}", rerouted.validate());
        let out = run(&rerouted);
        for shape in [Shape::Cube, Shape::Cylinder, Shape::Sphere] {
            assert_eq!(
                out.instances.batch(shape).transforms(),
                direct.instances.batch(shape).transforms(),
                "{shape} through {reroutes} reroutes per wire: the same placements, bit for bit"
            );
        }
        // And the document saves and loads again unchanged.
        assert_eq!(Document::from_json(&rerouted.to_json()).unwrap(), rerouted);
    }
}

#[test]
fn a_reroute_carries_its_parents_shape_to_the_suitability_check() {
    // A cylinder loop off the equator of a sphere, through a reroute: still the warning.
    let text = json!({ "format": "greeble", "version": 5,
        "nodes": [
            { "id": "root", "kind": "root" },
            { "id": "ball", "kind": "detail", "shape": "sphere", "selection": { "kind": "centre" } },
            { "id": "dot", "kind": "reroute" },
            detail("ring", "cube", json!({"kind": "cylinder_loop", "n": 4, "h": 0.5}), json!(0.2))
        ],
        "wires": [{ "from": "root", "to": "ball" }, { "from": "ball", "to": "dot" }, { "from": "dot", "to": "ring" }] });
    let d = Document::from_json(&text.to_string()).unwrap();
    let warning = d.validate().into_iter().find(|p| p.kind == greeble_graph::ProblemKind::UnsuitedSelection);
    assert!(warning.is_some_and(|p| p.message.contains("`ball`, a sphere")), "{:#?}", d.validate());
}

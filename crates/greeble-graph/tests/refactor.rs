//! Grouping, ungrouping, parameters, import and fragments keep what a
//! document means: the placements before and after are compared exactly.

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a test: a failure is a bug to see, with its message")]

use greeble_graph::refactor::{self, Exposed};
use greeble_graph::{Document, NodeKind, Num, RefactorError};

fn example(name: &str) -> Document {
    let path = format!("{}/../../assets/examples/{name}.json", env!("CARGO_MANIFEST_DIR"));
    Document::from_json(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Every placement (shape and matrix) in canonical order.
fn placements(doc: &Document) -> Vec<(greeble::Shape, [f32; 16])> {
    let compiled = doc.compile().unwrap_or_else(|e| panic!("{e:?}"));
    compiled.evaluate().instances.iter_canonical().map(|p| (p.shape, p.transform.to_cols_array())).collect()
}

fn ids(list: &[&str]) -> Vec<String> {
    list.iter().map(|s| s.to_string()).collect()
}

#[test]
fn grouping_keeps_every_placement_and_passes_outer_values_in() {
    let doc = example("paper-fig3");
    // cube-segment reads `height` from the values node outside the group.
    let grouped = refactor::group(&doc, &ids(&["cube-segment"]), "Segment ring", &[]).unwrap();
    let sub = grouped.document.subgraph(&grouped.subgraph).unwrap();
    assert_eq!(sub.params.len(), 1);
    assert_eq!(sub.params[0].name, "height");
    assert!(grouped.document.graph.node("cube-segment").is_none());
    assert_eq!(placements(&grouped.document), placements(&doc));

    // Two nodes with an exposed parameter: the default is the value it had.
    let grouped = refactor::group(
        &doc,
        &ids(&["segment", "cube-segment"]),
        "Banded",
        &[Exposed { node: "cube-segment".into(), label: "scale".into(), name: "size".into() }],
    )
    .unwrap();
    let sub = grouped.document.subgraph("banded").unwrap();
    assert_eq!(sub.params, vec![greeble_graph::ParamDef { name: "size".into(), default: 0.2 }]);
    assert_eq!(placements(&grouped.document), placements(&doc));
    assert_eq!(grouped.document.graph.wires.iter().filter(|w| w.to == grouped.instance).count(), 1);

    // Ungroup restores the nodes, the placements, and drops the unused subgraph.
    let back = refactor::ungroup(&grouped.document, &grouped.instance).unwrap();
    assert!(back.subgraphs.is_empty());
    assert_eq!(placements(&back), placements(&doc));
    let NodeKind::Detail(d) = &back.graph.node("cube-segment").unwrap().kind else { panic!() };
    assert_eq!(d.scale, greeble_graph::Vec3Param::Uniform(Num::Const(0.2)), "the parameter's value is written back");
}

#[test]
fn grouping_a_middle_part_keeps_what_follows() {
    let doc = example("greebled-tower");
    // deck is wired to posts (which has caps below) and to antenna: group deck+posts, caps follow the output.
    let result = refactor::group(&doc, &ids(&["posts"]), "Posts", &[]).unwrap();
    assert!(result.document.graph.wires.iter().any(|w| w.from == result.instance && w.to == "caps"));
    assert_eq!(placements(&result.document).len(), placements(&doc).len());
    let back = refactor::ungroup(&result.document, &result.instance).unwrap();
    assert_eq!(placements(&back).len(), placements(&doc).len());
}

#[test]
fn grouping_refuses_what_a_subgraph_cannot_hold() {
    let doc = example("greebled-tower");
    let err = refactor::group(&doc, &ids(&["root"]), "x", &[]).unwrap_err();
    assert_eq!(err, RefactorError::RootInGroup("root".into()));
    // panels hangs below levels, deck below core: two inputs.
    let err = refactor::group(&doc, &ids(&["panels", "deck"]), "x", &[]).unwrap_err();
    assert!(matches!(&err, RefactorError::SeveralParents(p) if p.len() == 2), "{err}");
    assert!(err.to_string().contains("several nodes"), "{err}");
    let err = refactor::group(&doc, &ids(&["nothing"]), "x", &[]).unwrap_err();
    assert_eq!(err, RefactorError::NoSuchNode("nothing".into()));
    let err = refactor::group(
        &example("paper-fig3"),
        &ids(&["cube-segment"]),
        "x",
        &[Exposed { node: "cube-segment".into(), label: "selection.h".into(), name: "hh".into() }],
    )
    .unwrap_err();
    assert!(matches!(err, RefactorError::ExposedExpression { .. }), "{err}");
}

#[test]
fn renaming_a_parameter_keeps_instances_wired() {
    let doc = example("greebled-tower");
    let before = placements(&doc);
    let renamed = refactor::rename_param(&doc, "antenna", "taper", "narrowing").unwrap();
    let sub = renamed.subgraph("antenna").unwrap();
    assert_eq!(sub.params[0].name, "narrowing");
    assert!(renamed.validate().iter().all(|p| !p.is_error()), "{:?}", renamed.validate());
    assert_eq!(placements(&renamed), before);
    assert!(refactor::rename_param(&doc, "antenna", "taper", "2x").is_err());
    // Removing it puts the default in its place: the same placements when instances used the default.
    let removed = refactor::remove_param(&doc, "greeble-box", "amount").unwrap();
    assert!(removed.subgraph("greeble-box").unwrap().params.is_empty());
    assert!(removed.validate().iter().all(|p| !p.is_error()), "{:?}", removed.validate());
}

#[test]
fn importing_keeps_ids_unique() {
    let doc = example("greebled-tower");
    let (once, ids) = refactor::import_subgraphs(&example("paper-fig3"), &doc.subgraphs);
    assert_eq!(ids, vec!["greeble-box".to_string(), "antenna".to_string()]);
    // Importing the same library again adds nothing; a different subgraph under a taken id is renamed.
    let (twice, _) = refactor::import_subgraphs(&once, &doc.subgraphs);
    assert_eq!(twice.subgraphs.len(), 2);
    let mut changed = doc.subgraphs[1].clone();
    changed.params[0].default = 0.5;
    let (three, ids) = refactor::import_subgraphs(&twice, &[changed]);
    assert_eq!(ids, vec!["antenna-2".to_string()]);
    // The recursive antenna instances itself: the copy instances the copy.
    let copy = three.subgraph("antenna-2").unwrap();
    assert!(copy.graph.nodes.iter().any(|n| matches!(&n.kind, NodeKind::Instance(i) if i.subgraph == "antenna-2")));
}

#[test]
fn fragments_round_trip_with_fresh_ids() {
    let doc = example("greebled-tower");
    let text = refactor::copy_fragment(&doc, &doc.graph, &ids(&["panels", "greebles", "root"])).unwrap();
    let fragment = refactor::read_fragment(&text).unwrap();
    assert_eq!(fragment.graph.nodes.len(), 2, "the root is not copied");
    assert_eq!(fragment.graph.wires.len(), 1);
    assert_eq!(fragment.subgraphs.len(), 1, "the instanced subgraph travels along");
    let (pasted, new_ids) = refactor::paste_fragment(&doc, None, &fragment, [40.0, 40.0]).unwrap();
    assert_eq!(new_ids, ids(&["panels-2", "greebles-2"]));
    assert_eq!(pasted.subgraphs.len(), doc.subgraphs.len(), "an identical subgraph is not duplicated");
    assert!(pasted.graph.wires.iter().any(|w| w.from == "panels-2" && w.to == "greebles-2"));
    for bad in [
        "hello",
        "{}",
        r#"{"format": "greeble", "version": 2}"#,
        r#"{"format": "greeble-fragment", "version": 99, "nodes": []}"#,
    ] {
        assert!(refactor::read_fragment(bad).is_err(), "{bad}");
    }
}

#[test]
fn substitution_replaces_whole_names_only() {
    assert_eq!(
        greeble_graph::expr::replace_identifier("h + height * 2e1 + h2*h", "h", "(0.5)"),
        "(0.5) + height * 2e1 + h2*(0.5)"
    );
}

#[test]
fn share_links_round_trip_and_refuse_damage() {
    use greeble_graph::share::{self, ShareError};
    let doc = example("greebled-tower");
    let link = share::encode(&doc).unwrap();
    assert!(link.starts_with("g1."));
    assert!(link.len() < doc.to_json().len() / 2, "compressed: {} chars for {} bytes", link.len(), doc.to_json().len());
    assert!(link.bytes().all(|b| b.is_ascii_alphanumeric() || b"-_.".contains(&b)), "URL-safe");
    assert_eq!(share::decode(&format!("#{link}")).unwrap(), doc);
    let truncated = &link[..link.len() * 2 / 3];
    assert!(matches!(share::decode(truncated), Err(ShareError::Damaged | ShareError::NotBase64(_))));
    assert!(matches!(share::decode("g1.$$$"), Err(ShareError::NotBase64(_))));
    assert!(share::decode("g1.$$$").unwrap_err().to_string().contains("damaged"));
    assert_eq!(share::decode("hello").unwrap_err(), ShareError::NotALink);
    assert_eq!(share::decode("g7.AAAA").unwrap_err(), ShareError::NewerLink("7".into()));
    assert!(matches!(share::decode(&"A".repeat(share::MAX_LINK_CHARS + 1)), Err(ShareError::LinkTooLong { .. })));
    // A small link that would inflate past the limit.
    let bomb = miniz_oxide::deflate::compress_to_vec(&vec![b' '; share::MAX_LINK_DOCUMENT_BYTES + 10], 9);
    use base64::Engine;
    let bomb = format!("g1.{}", base64::engine::general_purpose::URL_SAFE_NO_PAD.encode(bomb));
    assert!(bomb.len() < share::MAX_LINK_CHARS);
    assert_eq!(share::decode(&bomb).unwrap_err(), ShareError::InflatesTooFar);
    // A document of a newer format version inside a well-formed link.
    let newer = miniz_oxide::deflate::compress_to_vec(br#"{"format": "greeble", "version": 99, "nodes": []}"#, 9);
    let newer = format!("g1.{}", base64::engine::general_purpose::URL_SAFE_NO_PAD.encode(newer));
    let err = share::decode(&newer).unwrap_err();
    assert!(matches!(&err, ShareError::Document(greeble_graph::LoadError::UnsupportedVersion { .. })), "{err}");
    assert!(err.to_string().contains("newer"), "{err}");
}

#[test]
fn ungrouping_a_broken_or_random_subgraph_is_refused_not_a_panic() {
    let doc = example("greebled-tower");
    // A wire inside the subgraph to a node it does not hold (a hand-edited file or a link).
    let mut broken = doc.clone();
    broken.subgraphs[0].graph.wires.push(greeble_graph::Wire::new("ghost", "boxes"));
    broken.subgraphs[0].graph.wires.push(greeble_graph::Wire::new("knobs", "in"));
    let instance = broken
        .graph
        .nodes
        .iter()
        .find(|n| matches!(&n.kind, NodeKind::Instance(i) if i.subgraph == "greeble-box"))
        .unwrap()
        .id
        .clone();
    let err = refactor::ungroup(&broken, &instance).unwrap_err();
    assert!(matches!(err, RefactorError::BrokenWire { .. }), "{err}");

    // A random pick that leaves the selection towards two nodes.
    let text = r#"{"format": "greeble", "version": 2, "nodes": [
        {"id": "root", "kind": "root"},
        {"id": "base", "kind": "detail", "shape": "cube", "selection": {"kind": "centre"}},
        {"id": "pick", "kind": "random"},
        {"id": "a", "kind": "detail", "shape": "cube", "selection": {"kind": "face_up"}},
        {"id": "b", "kind": "detail", "shape": "sphere", "selection": {"kind": "face_up"}}],
      "wires": [{"from": "root", "to": "base"}, {"from": "base", "to": "pick"}, {"from": "pick", "to": "a"}, {"from": "pick", "to": "b"}]}"#;
    let doc = Document::from_json(text).unwrap();
    let err = refactor::group(&doc, &ids(&["pick"]), "Pick", &[]).unwrap_err();
    assert_eq!(err, RefactorError::RandomPickLeaves("pick".into()));
}

#[test]
fn ungrouping_substitutes_every_parameter_at_once() {
    // size = "h" (an outer value) and h = 0.5: the body's `size` must read the outer h, not 0.5.
    let text = r#"{"format": "greeble", "version": 2, "nodes": [
        {"id": "root", "kind": "root"},
        {"id": "h", "kind": "values", "variable": "h", "values": [0.25]},
        {"id": "use", "kind": "instance", "subgraph": "s", "params": {"size": "h", "h": 0.5}}],
      "wires": [{"from": "root", "to": "h"}, {"from": "h", "to": "use"}],
      "subgraphs": [{"id": "s", "name": "S", "params": [{"name": "size", "default": 1}, {"name": "h", "default": 0}],
        "nodes": [{"id": "in", "kind": "input"}, {"id": "box", "kind": "detail", "shape": "cube", "selection": {"kind": "centre"}, "scale": "size + h"}],
        "wires": [{"from": "in", "to": "box"}]}]}"#;
    let doc = Document::from_json(text).unwrap();
    let back = refactor::ungroup(&doc, "use").unwrap();
    let NodeKind::Detail(d) = &back.graph.node("box").unwrap().kind else { panic!() };
    let greeble_graph::Vec3Param::Uniform(Num::Expr(e)) = &d.scale else { panic!("{:?}", d.scale) };
    assert_eq!(e.text(), "h + 0.5");
    assert_eq!(placements(&back), placements(&doc));
}

/// root → a → b → c, with a and b in the frame "Hull" and c in "Vents".
fn framed_chain() -> Document {
    let detail = |id: &str, shape: &str| serde_json::json!({ "id": id, "kind": "detail", "shape": shape, "selection": { "kind": "face_up" }, "size": [0.5, 0.5, 0.5] });
    let text = serde_json::json!({ "format": "greeble", "version": 5,
        "nodes": [{ "id": "root", "kind": "root" }, detail("a", "cube"), detail("b", "sphere"), detail("c", "cylinder")],
        "wires": [{ "from": "root", "to": "a" }, { "from": "a", "to": "b" }, { "from": "b", "to": "c" }],
        "frames": [
            { "id": "hull", "title": "Hull", "color": "#336699", "nodes": ["a", "b"] },
            { "id": "vents", "title": "Vents", "nodes": ["c"] }
        ] });
    Document::from_json(&text.to_string()).unwrap()
}

/// Each frame of `graph` as (title, colour, nodes), in order.
fn frames(graph: &greeble_graph::Graph) -> Vec<(String, String, Vec<String>)> {
    graph.frames.iter().map(|f| (f.title.clone(), f.color.to_string(), f.nodes.clone())).collect()
}

/// A frame's (title, colour, nodes) as [`frames`] lists it.
fn frame(title: &str, color: &str, nodes: &[&str]) -> (String, String, Vec<String>) {
    (title.to_owned(), color.to_owned(), ids(nodes))
}

/// No frame of any graph holds an id that is not one of its nodes, and the document loads again as it is.
fn assert_frames_hold_their_nodes(doc: &Document) {
    let warnings: Vec<String> = doc.validate().into_iter().map(|p| p.message).filter(|m| m.contains("frame")).collect();
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(&Document::from_json(&doc.to_json()).unwrap(), doc);
}

#[test]
fn frames_follow_their_nodes_through_duplicate_paste_group_and_ungroup() {
    let doc = framed_chain();
    let (hull, vents) = (frame("Hull", "#336699", &["a", "b"]), frame("Vents", "#4a6a8c", &["c"]));
    assert_eq!(frames(&doc.graph), [hull.clone(), vents.clone()]);
    let duplicate = |ids: &[&str]| {
        let edit =
            greeble_graph::Edit::Duplicate { ids: ids.iter().map(|s| s.to_string()).collect(), offset: [40.0, 0.0] };
        doc.apply(edit, None, &[]).unwrap().document
    };

    // A frame duplicated whole gets a copy around the copies; the one left alone stays.
    let both = duplicate(&["a", "b"]);
    assert_eq!(frames(&both.graph), [hull.clone(), vents.clone(), frame("Hull", "#336699", &["a-2", "b-2"])]);
    assert_eq!(both.graph.frames[2].id, "frame-1");
    assert_frames_hold_their_nodes(&both);
    // A copy from a frame duplicated in part joins it (here beside a frame duplicated whole).
    let one = duplicate(&["a", "c"]);
    let part = frame("Hull", "#336699", &["a", "b", "a-2"]);
    assert_eq!(frames(&one.graph), [part, vents.clone(), frame("Vents", "#4a6a8c", &["c-2"])]);
    assert_frames_hold_their_nodes(&one);

    // Copy and paste carry the frames copied whole, and only those.
    let text = refactor::copy_fragment(&doc, &doc.graph, &ids(&["a", "b", "c"])).unwrap();
    let (pasted, new_ids) =
        refactor::paste_fragment(&doc, None, &refactor::read_fragment(&text).unwrap(), [0.0, 90.0]).unwrap();
    assert_eq!(new_ids, ids(&["a-2", "b-2", "c-2"]));
    let copied_hull = frame("Hull", "#336699", &["a-2", "b-2"]);
    assert_eq!(frames(&pasted.graph), [hull.clone(), vents.clone(), copied_hull, frame("Vents", "#4a6a8c", &["c-2"])]);
    assert_frames_hold_their_nodes(&pasted);
    let text = refactor::copy_fragment(&doc, &doc.graph, &ids(&["b", "c"])).unwrap();
    let (pasted, _) =
        refactor::paste_fragment(&doc, None, &refactor::read_fragment(&text).unwrap(), [0.0, 90.0]).unwrap();
    assert_eq!(frames(&pasted.graph), [hull.clone(), vents.clone(), frame("Vents", "#4a6a8c", &["c-2"])]);

    // A frame grouped whole moves into the subgraph, and ungrouping brings it back out.
    let grouped = refactor::group(&doc, &ids(&["a", "b"]), "Hull kit", &[]).unwrap();
    assert_eq!(frames(&grouped.document.graph), std::slice::from_ref(&vents));
    let sub = grouped.document.subgraph(&grouped.subgraph).unwrap();
    assert_eq!(frames(&sub.graph), std::slice::from_ref(&hull));
    assert_frames_hold_their_nodes(&grouped.document);
    assert_eq!(placements(&grouped.document), placements(&doc));
    let ungrouped = refactor::ungroup(&grouped.document, &grouped.instance).unwrap();
    assert_eq!(frames(&ungrouped.graph), [vents.clone(), hull.clone()]);
    assert_frames_hold_their_nodes(&ungrouped);
    assert_eq!(placements(&ungrouped), placements(&doc));

    // Grouping part of a frame puts the instance in the grouped nodes' place there; ungrouping puts them back.
    let grouped = refactor::group(&doc, &ids(&["b"]), "Dome", &[]).unwrap();
    let instance = grouped.instance.as_str();
    assert_eq!(frames(&grouped.document.graph), [frame("Hull", "#336699", &["a", instance]), vents.clone()]);
    assert!(frames(&grouped.document.subgraph(&grouped.subgraph).unwrap().graph).is_empty());
    assert_frames_hold_their_nodes(&grouped.document);
    let ungrouped = refactor::ungroup(&grouped.document, instance).unwrap();
    assert_eq!(frames(&ungrouped.graph), [hull.clone(), vents.clone()]);
    assert_frames_hold_their_nodes(&ungrouped);
    // Part of one frame and the whole of another: that one moves, the instance takes the part's place.
    let grouped = refactor::group(&doc, &ids(&["b", "c"]), "Top", &[]).unwrap();
    assert_eq!(frames(&grouped.document.graph), [frame("Hull", "#336699", &["a", "top"])]);
    assert_eq!(frames(&grouped.document.subgraph(&grouped.subgraph).unwrap().graph), [vents]);
    assert_frames_hold_their_nodes(&grouped.document);
    // Part of a frame with an unframed node: the instance is in no frame.
    let unframed = doc.apply(greeble_graph::Edit::RemoveFrame("vents".into()), None, &[]).unwrap().document;
    let grouped = refactor::group(&unframed, &ids(&["b", "c"]), "Top", &[]).unwrap();
    assert_eq!(frames(&grouped.document.graph), [frame("Hull", "#336699", &["a"])]);
    assert_frames_hold_their_nodes(&grouped.document);
}

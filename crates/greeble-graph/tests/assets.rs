//! Documents that carry meshes: the `assets` list round-trips bit for bit,
//! details place assets and stand on them, validation names what is
//! missing, edits guard assets in use, and share links refuse documents too
//! big for a link.

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a test: a failure is a bug to see, with its message")]

use greeble::Shape;
use greeble_graph::{
    Asset, DetailNode, Document, Edit, EditError, FacingParam, MeshData, Node, NodeKind, Num, ProblemKind,
    SelectionParam, ShapeRef, Wire, share,
};
use serde_json::json;

/// A 4 x 2 x 1 box written as 12 triangles over 8 shared corners, off the origin.
fn box_data() -> MeshData {
    let positions: Vec<[f32; 3]> = (0..8)
        .map(|i| {
            let corner = [(i & 1) as f32 * 4.0, ((i >> 1) & 1) as f32 * 2.0, ((i >> 2) & 1) as f32];
            [corner[0] + 10.0, corner[1], corner[2] - 5.0]
        })
        .collect();
    let quads = [[0, 4, 6, 2], [1, 3, 7, 5], [0, 1, 5, 4], [2, 6, 7, 3], [0, 2, 3, 1], [4, 5, 7, 6]];
    let indices = quads.iter().flat_map(|&[a, b, c, d]| [a, b, c, a, c, d]).collect();
    MeshData {
        positions,
        indices,
        normals: None,
        polygons: None,
        base_colour: Some([0.8, 0.1, 0.1, 1.0]),
        metallic_roughness: Some([0.25, 0.5]),
    }
}

fn hull() -> Asset {
    Asset::new("hull".into(), "Hull".into(), "hull.glb".into(), box_data()).unwrap()
}

/// A document placing the hull, with a bolt on each of its up-facing faces.
fn greebled() -> Document {
    let mut doc = Document::new("greebled");
    doc.assets.push(hull());
    let mut bolt = DetailNode::new(
        Shape::Cylinder,
        SelectionParam::Faces {
            facing: Some(FacingParam { direction: [0.0, 1.0, 0.0], max_angle: Num::Const(0.2) }),
            min_area: None,
        },
    );
    bolt.size = greeble_graph::Vec3Param::splat(0.1);
    doc.graph.nodes.extend([
        Node::new("hull", NodeKind::Detail(DetailNode::new(ShapeRef::Mesh("hull".into()), SelectionParam::Centre))),
        Node::new("bolt", NodeKind::Detail(bolt)),
    ]);
    doc.graph.wires.extend([Wire::new("root", "hull"), Wire::new("hull", "bolt")]);
    doc
}

#[test]
fn a_document_with_assets_saves_and_loads_unchanged() {
    let doc = greebled();
    let text = doc.to_json();
    assert!(text.contains("\"shape\": {\n") || text.contains("\"shape\": {\"mesh\""), "{text}");
    let back = Document::from_json(&text).unwrap();
    assert_eq!(back, doc);
    assert_eq!(back.to_json(), text);
    let asset = back.asset("hull").unwrap();
    assert_eq!(asset.data(), &box_data(), "the geometry is kept as imported, bit for bit");
    assert_eq!((asset.name.as_str(), asset.source.as_str()), ("Hull", "hull.glb"));
    let value: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(value["nodes"][1]["shape"], json!({ "mesh": "hull" }));
    assert_eq!(value["assets"][0]["base_colour"], json!([0.8, 0.1, 0.1, 1.0]));
    assert_eq!(value["assets"][0]["metallic_roughness"], json!([0.25, 0.5]));
}

#[test]
fn details_place_assets_and_stand_on_their_faces() {
    let out = greebled().compile().unwrap().evaluate();
    let hull = Shape::Mesh(greeble::MeshId(0));
    assert_eq!(out.instances.batch(hull).len(), 1);
    // The box's one up-facing face: one bolt, on top of the fitted box (4 x 2 x 1 -> half-extents 1, 0.5, 0.25).
    let bolts = out.instances.batch(Shape::Cylinder);
    assert_eq!(bolts.len(), 1);
    let at = bolts.transforms()[0].w_axis.truncate();
    assert!(at.distance(glam::vec3(0.0, 0.5, 0.0)) < 1e-6, "{at}");
}

#[test]
fn a_missing_asset_and_a_bounding_box_selection_are_named() {
    let mut doc = greebled();
    doc.assets.clear();
    let problems = doc.validate();
    let missing = problems.iter().find(|p| p.kind == ProblemKind::MissingAsset).unwrap();
    assert_eq!(missing.node.as_ref().unwrap().node, "hull");
    assert!(missing.message.contains("`hull`"), "{}", missing.message);
    assert!(doc.compile().is_err());

    let mut doc = greebled();
    if let NodeKind::Detail(d) = &mut doc.graph.nodes[2].kind {
        d.selection = SelectionParam::CylinderLoop { n: Num::Const(4.0), h: Num::Const(0.0) };
    }
    let problems = doc.validate();
    let warning = problems.iter().find(|p| p.kind == ProblemKind::UnsuitedSelection).unwrap();
    assert!(warning.message.contains("bounding box"), "{}", warning.message);
    assert!(!warning.is_error());
}

#[test]
fn damaged_or_oversized_assets_are_refused_naming_the_asset() {
    let mut value: serde_json::Value = serde_json::from_str(&greebled().to_json()).unwrap();
    value["assets"][0]["indices"] = json!("AAAAAAEAAAAJAAAA"); // 0, 1, 9: past the 8 corners
    let err = Document::from_json(&value.to_string()).unwrap_err().to_string();
    assert!(err.contains("asset `hull`") && err.contains("vertex 9"), "{err}");
    value["assets"][0]["positions"] = json!(7);
    let err = Document::from_json(&value.to_string()).unwrap_err().to_string();
    assert!(err.contains("`positions` must be a string"), "{err}");
    value["assets"][0] = json!({ "id": "hull", "positions": "A".repeat(48 * 1024 * 1024), "indices": "" });
    let err = Document::from_json(&value.to_string()).unwrap_err().to_string();
    assert!(err.contains("MB of geometry"), "{err}");
}

#[test]
fn version_2_documents_load_as_the_current_version_without_assets() {
    let v2 = json!({ "format": "greeble", "version": 2, "nodes": [{ "id": "root", "kind": "root" }], "wires": [] });
    let doc = Document::from_json(&v2.to_string()).unwrap();
    assert!(doc.assets.is_empty());
    assert!(doc.to_json().contains(&format!("\"version\": {}", greeble_graph::FORMAT_VERSION)));
}

#[test]
fn an_asset_in_use_cannot_be_deleted_and_imports_are_undoable_edits() {
    let doc = greebled();
    let err = doc.apply(Edit::RemoveAsset("hull".into()), None, &[]).unwrap_err();
    assert_eq!(err, EditError::AssetInUse { id: "hull".into(), nodes: vec!["hull".into()] });
    // Importing the same geometry again adds nothing; another under a taken id gets a fresh one.
    let again = doc.apply(Edit::AddAssets(vec![hull()]), None, &[]).unwrap();
    assert_eq!(again.document.assets.len(), 1);
    let mut other = box_data();
    other.positions[0][0] -= 1.0;
    let second = Asset::new("hull".into(), "Hull 2".into(), "hull2.obj".into(), other).unwrap();
    let applied = doc.apply(Edit::AddAssets(vec![second]), None, &[]).unwrap();
    assert_eq!(applied.document.assets.iter().map(|a| a.id.as_str()).collect::<Vec<_>>(), ["hull", "hull-2"]);
    assert_eq!(applied.summary, "imported Hull 2");
    assert!(applied.changes.any());
    // The unused one can go; the original document is untouched (what undo returns to).
    let removed = applied.document.apply(Edit::RemoveAsset("hull-2".into()), None, &[]).unwrap();
    assert_eq!(removed.document, doc);
    // Replacing it deletes it and gives its details the other shape, in one step.
    let replaced =
        doc.apply(Edit::ReplaceAsset { id: "hull".into(), with: ShapeRef::Primitive(Shape::Cube) }, None, &[]).unwrap();
    assert!(replaced.document.assets.is_empty());
    assert!(
        matches!(&replaced.document.graph.nodes[1].kind, NodeKind::Detail(d) if d.shape == ShapeRef::Primitive(Shape::Cube))
    );
    assert!(replaced.document.validate().iter().all(|p| !p.is_error()));
    let renamed = doc.apply(Edit::RenameAsset { id: "hull".into(), name: "Ship hull".into() }, None, &[]).unwrap();
    assert_eq!(renamed.document.asset("hull").unwrap().name, "Ship hull");
}

#[test]
fn share_links_carry_small_assets_and_refuse_large_ones() {
    let doc = greebled();
    let link = share::encode(&doc).unwrap();
    assert_eq!(share::decode(&link).unwrap(), doc);
    // 40k triangles of noise do not deflate: too big for a link.
    let mut big = Document::new("big");
    let positions: Vec<[f32; 3]> = (0..60_000u32)
        .map(|i| {
            let h = i.wrapping_mul(2_654_435_761);
            [h as f32 / 1e9, (h >> 7) as f32 / 1e7, i as f32]
        })
        .collect();
    let indices: Vec<u32> = (0..120_000u32).map(|i| (i * 7919) % 60_000).collect();
    let data = MeshData { positions, indices, ..MeshData::default() };
    big.assets.push(Asset::new("noise".into(), "Noise".into(), String::new(), data).unwrap());
    let err = share::encode(&big).unwrap_err();
    assert!(err.to_string().contains("save it as a file"), "{err}");
}

/// A file chooses its meshes' names: an import of one named with more
/// characters than a document's texts may have is cut, not refused, and the
/// document that holds it saves and loads again unchanged.
#[test]
fn an_imported_mesh_s_long_name_is_cut_to_what_a_document_holds() {
    let long = "Ü".repeat(5000);
    let asset = Asset::new(long.clone(), long.clone(), "s".repeat(20_000), box_data()).unwrap();
    assert_eq!(asset.name.chars().count(), greeble_graph::MAX_TEXT_CHARS);
    assert_eq!(asset.id.chars().count(), greeble_graph::MAX_TEXT_CHARS);
    assert_eq!(asset.source.chars().count(), greeble_graph::MAX_NOTE_CHARS);
    let doc = Document::new("imported");
    let doc = doc.apply(Edit::AddAssets(vec![asset]), None, &[]).unwrap().document;
    assert_eq!(Document::from_json(&doc.to_json()).unwrap(), doc);
}

//! Importer round trips (glTF and OBJ), the node transforms, the faces a
//! cube of 12 glTF triangles has, and malformed or hostile files.

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a test: a failure is a bug to see, with its message")]

use base64::Engine;
use glam::Vec3;
use greeble_import::{Grouping, ImportError, read, read_assets};
use serde_json::json;

/// The corners of the box [0, 2] x [0, 2] x [0, 2] and its 12 counter-clockwise triangles.
fn cube() -> (Vec<[f32; 3]>, Vec<u16>) {
    let positions = (0..8).map(|i| [(i & 1) as f32 * 2.0, ((i >> 1) & 1) as f32 * 2.0, ((i >> 2) & 1) as f32 * 2.0]);
    let quads = [[0, 4, 6, 2], [1, 3, 7, 5], [0, 1, 5, 4], [2, 6, 7, 3], [0, 2, 3, 1], [4, 5, 7, 6]];
    let indices = quads.iter().flat_map(|&[a, b, c, d]| [a, b, c, a, c, d]).collect();
    (positions.collect(), indices)
}

/// A glTF document (JSON) of one indexed triangle mesh under `nodes`, and its binary buffer.
fn gltf_parts(
    positions: &[[f32; 3]],
    indices: &[u16],
    node: serde_json::Value,
    mode: u32,
) -> (serde_json::Value, Vec<u8>) {
    let mut bin: Vec<u8> = bytemuck_bytes(positions);
    let index_offset = bin.len();
    for i in indices {
        bin.extend(i.to_le_bytes());
    }
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let (min, max) = positions.iter().fold(([f32::MAX; 3], [f32::MIN; 3]), |(lo, hi), p| {
        ([0, 1, 2].map(|k| lo[k].min(p[k])), [0, 1, 2].map(|k| hi[k].max(p[k])))
    });
    let doc = json!({
        "asset": { "version": "2.0" },
        "scene": 0,
        "scenes": [{ "nodes": [0] }],
        "nodes": [node],
        "meshes": [{ "name": "box", "primitives": [{ "attributes": { "POSITION": 0 }, "indices": 1, "mode": mode, "material": 0 }] }],
        "materials": [{ "pbrMetallicRoughness": { "baseColorFactor": [0.25, 0.5, 0.75, 1.0], "metallicFactor": 0.25, "roughnessFactor": 0.75 } }],
        "accessors": [
            { "bufferView": 0, "componentType": 5126, "count": positions.len(), "type": "VEC3", "min": min, "max": max },
            { "bufferView": 1, "componentType": 5123, "count": indices.len(), "type": "SCALAR" }
        ],
        "bufferViews": [
            { "buffer": 0, "byteOffset": 0, "byteLength": 12 * positions.len() },
            { "buffer": 0, "byteOffset": index_offset, "byteLength": 2 * indices.len() }
        ],
        "buffers": [{ "byteLength": bin.len() }]
    });
    (doc, bin)
}

fn bytemuck_bytes(positions: &[[f32; 3]]) -> Vec<u8> {
    positions.iter().flatten().flat_map(|v| v.to_le_bytes()).collect()
}

fn glb(doc: &serde_json::Value, bin: &[u8]) -> Vec<u8> {
    let mut json = doc.to_string().into_bytes();
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut out = Vec::new();
    out.extend(b"glTF");
    out.extend(2u32.to_le_bytes());
    out.extend((total as u32).to_le_bytes());
    out.extend((json.len() as u32).to_le_bytes());
    out.extend(b"JSON");
    out.extend(&json);
    out.extend((bin.len() as u32).to_le_bytes());
    out.extend(b"BIN\0");
    out.extend(bin);
    out
}

#[test]
fn a_glb_cube_of_twelve_triangles_has_six_faces_and_its_node_transform() {
    let (positions, indices) = cube();
    // Moved by (10, 0, 0) and doubled: the box spans [10, 14] on x.
    let node = json!({ "mesh": 0, "translation": [10.0, 0.0, 0.0], "scale": [2.0, 2.0, 2.0] });
    let (doc, bin) = gltf_parts(&positions, &indices, node, 4);
    let assets = read_assets("kit/box.glb", &glb(&doc, &bin), Grouping::WholeFile).unwrap();
    assert_eq!(assets.len(), 1);
    let asset = &assets[0];
    assert_eq!((asset.id.as_str(), asset.name.as_str(), asset.source.as_str()), ("box", "box", "box.glb"));
    let data = asset.data();
    assert_eq!(data.indices.len(), 36);
    assert_eq!(data.positions[7], [14.0, 4.0, 4.0]);
    assert_eq!(data.base_colour, Some([0.25, 0.5, 0.75, 1.0]));
    // The file's factors are kept, and are the asset's own look.
    assert_eq!(data.metallic_roughness, Some([0.25, 0.75]));
    let own = asset.own_material();
    assert_eq!((own.color, own.metallic, own.roughness), (Some([0.25, 0.5, 0.75]), Some(0.25), Some(0.75)));
    let mesh = asset.mesh();
    assert_eq!(mesh.faces().len(), 6);
    assert_eq!(mesh.fit().centre, Vec3::new(12.0, 2.0, 2.0));
    assert_eq!(mesh.fit().scale, 2.0);
    for face in mesh.faces() {
        assert!((face.area - 4.0).abs() < 1e-5, "each face is 2 x 2 in the unit frame");
    }
}

#[test]
fn a_gltf_with_a_data_uri_buffer_reads_like_the_glb() {
    let (positions, indices) = cube();
    let (mut doc, bin) = gltf_parts(&positions, &indices, json!({ "mesh": 0 }), 4);
    let uri =
        format!("data:application/octet-stream;base64,{}", base64::engine::general_purpose::STANDARD.encode(&bin));
    doc["buffers"][0]["uri"] = json!(uri);
    let from_gltf = read("box.gltf", doc.to_string().as_bytes(), Grouping::WholeFile).unwrap();
    doc["buffers"][0].as_object_mut().unwrap().remove("uri");
    let from_glb = read("box.glb", &glb(&doc, &bin), Grouping::WholeFile).unwrap();
    assert_eq!(from_gltf, from_glb);
    // A buffer in another file is refused by name.
    doc["buffers"][0]["uri"] = json!("box.bin");
    let err = read("box.gltf", doc.to_string().as_bytes(), Grouping::WholeFile).unwrap_err();
    assert!(matches!(err, ImportError::ExternalBuffer { index: 0, .. }), "{err}");
    assert!(err.to_string().contains("box.bin"));
}

#[test]
fn an_exported_scene_imports_back_onto_its_placements() {
    // Export Fig. 3 one node per placement, import it whole: every vertex is
    // a cube or cylinder corner carried by a placement's matrix.
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/examples/paper-fig3.json")).unwrap();
    let out = greeble_graph::Document::from_json(&text).unwrap().compile().unwrap().evaluate();
    let names: Vec<String> = Vec::new();
    let scene = greeble_gltf::Scene::new("fig3", &out.instances, &names);
    let options = greeble_gltf::gltf::Options { layout: greeble_gltf::gltf::Layout::Nodes, ..Default::default() };
    let mut bytes = Vec::new();
    greeble_gltf::gltf::write_glb(&scene, &options, std::io::Cursor::new(&mut bytes)).unwrap();
    let whole = read("fig3.glb", &bytes, Grouping::WholeFile).unwrap();
    let per_mesh = read("fig3.glb", &bytes, Grouping::PerMesh).unwrap();
    assert_eq!(per_mesh.len(), out.instances.len(), "one mesh per placement node");
    let cube = greeble::Mesh::primitive(greeble::Shape::Cube, greeble::Tessellation::EXPORT);
    let first_cube = out.instances.iter_canonical().find(|p| p.shape == greeble::Shape::Cube).unwrap();
    let imported = per_mesh.iter().find(|m| m.data.indices.len() == cube.indices.len()).unwrap();
    for (got, unit) in imported.data.positions.iter().zip(&cube.positions) {
        let expected = first_cube.transform.transform_point3(Vec3::from(*unit));
        assert!(Vec3::from(*got).distance(expected) < 1e-5, "{got:?} != {expected}");
    }
    let total: usize = per_mesh.iter().map(|m| m.data.indices.len()).sum();
    assert_eq!(whole[0].data.indices.len(), total);
}

#[test]
fn obj_faces_are_kept_as_polygons() {
    let obj = "\
# a unit cube of six quads
o crate
v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1
f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8
o tri
v 5 0 0\nv 6 0 0\nv 5 1 0
f 9 10 11
";
    let per_object = read("kit.obj", obj.as_bytes(), Grouping::PerMesh).unwrap();
    assert_eq!(per_object.iter().map(|m| m.name.as_str()).collect::<Vec<_>>(), ["crate", "tri"]);
    let crate_mesh = &per_object[0].data;
    assert_eq!(crate_mesh.polygons.as_deref(), Some(&[2u32; 6][..]));
    assert_eq!(crate_mesh.indices.len(), 36);
    let assets = read_assets("kit.obj", obj.as_bytes(), Grouping::PerMesh).unwrap();
    assert_eq!(assets[0].mesh().faces().len(), 6);
    let whole = read_assets("kit.obj", obj.as_bytes(), Grouping::WholeFile).unwrap();
    assert_eq!(whole.len(), 1);
    assert_eq!(whole[0].id, "kit");
    assert_eq!(whole[0].mesh().faces().len(), 7);
    assert_eq!(whole[0].data().polygons.as_deref().map(<[u32]>::len), Some(7));
}

#[test]
fn malformed_and_hostile_files_give_one_clear_error() {
    let (positions, indices) = cube();
    let (doc, bin) = gltf_parts(&positions, &indices, json!({ "mesh": 0 }), 4);
    let good = glb(&doc, &bin);
    let error = |name: &str, bytes: &[u8]| read(name, bytes, Grouping::WholeFile).unwrap_err().to_string();
    // Cut short anywhere: an error, never a panic.
    for cut in [0, 11, 20, 100, good.len() - 1] {
        let message = error("box.glb", &good[..cut]);
        assert!(!message.is_empty());
    }
    assert!(error("box.stl", &good).contains("not a mesh file"));
    assert!(error("box.glb", b"garbage").contains("glTF"));
    // Lines are not triangles.
    let (lines, bin_lines) = gltf_parts(&positions, &indices, json!({ "mesh": 0 }), 1);
    assert!(error("box.glb", &glb(&lines, &bin_lines)).contains("only triangles"));
    // An accessor that claims more than its buffer holds.
    let mut lying = doc.clone();
    lying["accessors"][0]["count"] = json!(1_000_000);
    assert!(!error("box.glb", &glb(&lying, &bin)).is_empty());
    // An index past the vertices.
    let mut far = indices.clone();
    far[5] = 200;
    let (doc_far, bin_far) = gltf_parts(&positions, &far, json!({ "mesh": 0 }), 4);
    assert!(error("box.glb", &glb(&doc_far, &bin_far)).contains("index 200"));
    // OBJ: a face past the vertices, and text that is no OBJ.
    assert!(error("a.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n").contains("out of bounds"));
    assert!(error("a.obj", b"").contains("no triangles"));
    // A node that is its own child loops: refused, not followed forever.
    let mut looped = doc.clone();
    looped["nodes"][0]["children"] = json!([0]);
    assert!(!error("box.glb", &glb(&looped, &bin)).is_empty());
    // A mirrored node keeps the faces facing out.
    let (mirror, bin_mirror) = gltf_parts(&positions, &indices, json!({ "mesh": 0, "scale": [-1.0, 1.0, 1.0] }), 4);
    let data = &read("m.glb", &glb(&mirror, &bin_mirror), Grouping::WholeFile).unwrap()[0].data;
    let [a, b, c] = [0, 1, 2].map(|k| Vec3::from(data.positions[data.indices[k] as usize]));
    let centre = Vec3::new(-1.0, 1.0, 1.0);
    assert!((b - a).cross(c - a).dot((a + b + c) / 3.0 - centre) > 0.0, "the first triangle faces out");
}

#[test]
fn an_export_in_the_hulls_units_lines_up_with_the_hulls_file() {
    // The example places the hull at the root with size 4; exported in the
    // hull's own units it must land on the file's vertices, so divide the
    // size out: a document placing the hull at size 1.
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/examples/hull.json")).unwrap();
    let mut doc = greeble_graph::Document::from_json(&text).unwrap();
    if let greeble_graph::NodeKind::Detail(d) = &mut doc.graph.nodes[1].kind {
        d.size = greeble_graph::Vec3Param::splat(1.0);
    }
    let compiled = doc.compile().unwrap();
    let out = compiled.evaluate();
    let names: Vec<String> = compiled.origins.iter().map(ToString::to_string).collect();
    let mesh_names: Vec<String> = doc.assets.iter().map(|a| a.name.clone()).collect();
    let hull = doc.asset("hull").unwrap();
    let scene = greeble_gltf::Scene {
        name: "hull",
        instances: &out.instances,
        origin_ids: &names,
        origin_labels: &[],
        meshes: compiled.program.meshes(),
        mesh_names: &mesh_names,
        frame: hull.mesh().fit().to_file(),
        materials: compiled.program.materials(),
        mesh_materials: &compiled.mesh_materials,
    };
    let options = greeble_gltf::gltf::Options { layout: greeble_gltf::gltf::Layout::Nodes, ..Default::default() };
    let mut bytes = Vec::new();
    greeble_gltf::gltf::write_glb(&scene, &options, std::io::Cursor::new(&mut bytes)).unwrap();
    // Read back one mesh per placement node, with the root's frame applied.
    let placed = read("hull-export.glb", &bytes, Grouping::PerMesh).unwrap();
    let exported = &placed.iter().find(|m| m.data.indices.len() == hull.data().indices.len()).unwrap().data;
    let original = &hull.data().positions;
    let near = |p: &[f32; 3], set: &[[f32; 3]]| set.iter().any(|q| Vec3::from(*p).distance(Vec3::from(*q)) < 1e-4);
    assert!(exported.positions.iter().all(|p| near(p, original)), "every exported vertex is on a vertex of the file");
    assert!(original.iter().all(|p| near(p, &exported.positions)), "and every vertex of the file is exported");
}

/// A material colour outside [0, 1] (glTF allows only [0, 1]; the gltf crate
/// already refuses numbers beyond f32) is clamped on import, and the
/// document saves and loads again unchanged.
#[test]
fn an_out_of_range_material_colour_is_clamped_so_the_document_saves_and_loads() {
    let (positions, indices) = cube();
    let (mut doc, bin) = gltf_parts(&positions, &indices, json!({ "mesh": 0 }), 4);
    doc["materials"][0]["pbrMetallicRoughness"]["baseColorFactor"] = json!([3.5, -2.0, 0.5, 1.0]);
    let assets = read_assets("hot.glb", &glb(&doc, &bin), Grouping::WholeFile).unwrap();
    assert_eq!(assets[0].data().base_colour, Some([1.0, 0.0, 0.5, 1.0]));
    let mut document = greeble_graph::Document::new("hot");
    document.assets.extend(assets);
    let saved = document.to_json();
    assert_eq!(greeble_graph::Document::from_json(&saved).unwrap().to_json(), saved);
}

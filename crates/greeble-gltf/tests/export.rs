//! Exports read back in Rust: every placement's geometry lands exactly where
//! the core put it (sheared ones included), names and extras trace back to
//! graph nodes, and the Maya script carries the core's matrices.

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a test: a failure is a bug to see, with its message")]

use glam::{Mat4, Quat, Vec3};
use greeble::{Shape, Tessellation};
use greeble_gltf::Scene;
use greeble_gltf::gltf::{self, Layout, Materials, Options};
use serde_json::Value;

struct Example {
    name: String,
    out: greeble::Evaluation,
    origin_ids: Vec<String>,
    origin_labels: Vec<String>,
    meshes: Vec<std::sync::Arc<greeble::MeshAsset>>,
    mesh_names: Vec<String>,
    materials: Vec<greeble::Material>,
    mesh_materials: Vec<greeble::Material>,
}

fn example(file: &str) -> Example {
    let path = format!("{}/../../assets/examples/{file}", env!("CARGO_MANIFEST_DIR"));
    let doc = greeble_graph::Document::from_json(&std::fs::read_to_string(path).unwrap()).unwrap();
    let compiled = doc.compile().unwrap();
    let (ids, labels) = doc.ids_and_labels(&compiled.origins);
    Example {
        name: doc.name.clone(),
        out: compiled.evaluate(),
        origin_ids: ids,
        origin_labels: labels,
        meshes: compiled.program.meshes().to_vec(),
        mesh_names: doc.assets.iter().map(|a| a.name.clone()).collect(),
        materials: compiled.program.materials().to_vec(),
        mesh_materials: compiled.mesh_materials.clone(),
    }
}

impl Example {
    fn scene(&self) -> Scene<'_> {
        Scene {
            meshes: &self.meshes,
            mesh_names: &self.mesh_names,
            materials: &self.materials,
            mesh_materials: &self.mesh_materials,
            origin_labels: &self.origin_labels,
            ..Scene::new(&self.name, &self.out.instances, &self.origin_ids)
        }
    }
}

/// A parsed GLB: its JSON and its binary chunk.
struct Glb {
    json: Value,
    bin: Vec<u8>,
}

fn parse_glb(bytes: &[u8]) -> Glb {
    assert_eq!(&bytes[0..4], b"glTF");
    let u32_at = |at: usize| u32::from_le_bytes(bytes[at..at + 4].try_into().unwrap()) as usize;
    assert_eq!(u32_at(4), 2);
    assert_eq!(u32_at(8), bytes.len());
    let json_len = u32_at(12);
    assert_eq!(&bytes[16..20], b"JSON");
    assert_eq!(json_len % 4, 0);
    let json: Value = serde_json::from_slice(&bytes[20..20 + json_len]).unwrap();
    // The document model must also parse as typed glTF.
    let _: gltf_json::Root = serde_json::from_slice(&bytes[20..20 + json_len]).unwrap();
    let bin_at = 20 + json_len;
    let bin = if bin_at < bytes.len() {
        assert_eq!(&bytes[bin_at + 4..bin_at + 8], b"BIN\0");
        bytes[bin_at + 8..bin_at + 8 + u32_at(bin_at)].to_vec()
    } else {
        Vec::new()
    };
    Glb { json, bin }
}

impl Glb {
    fn floats(&self, accessor: usize) -> Vec<f32> {
        let a = &self.json["accessors"][accessor];
        let view = &self.json["bufferViews"][a["bufferView"].as_u64().unwrap() as usize];
        let start = view["byteOffset"].as_u64().unwrap_or(0) as usize + a["byteOffset"].as_u64().unwrap_or(0) as usize;
        let width = match a["type"].as_str().unwrap() {
            "VEC3" => 3,
            "VEC4" => 4,
            other => panic!("{other}"),
        };
        let n = a["count"].as_u64().unwrap() as usize * width;
        self.bin[start..start + 4 * n].chunks(4).map(|c| f32::from_le_bytes(c.try_into().unwrap())).collect()
    }

    fn node_local(&self, node: &Value) -> Mat4 {
        let v3 = |k: &str, d: Vec3| {
            node.get(k).map_or(d, |v| {
                Vec3::new(v[0].as_f64().unwrap() as f32, v[1].as_f64().unwrap() as f32, v[2].as_f64().unwrap() as f32)
            })
        };
        let r = node.get("rotation").map_or(Quat::IDENTITY, |v| {
            Quat::from_xyzw(
                v[0].as_f64().unwrap() as f32,
                v[1].as_f64().unwrap() as f32,
                v[2].as_f64().unwrap() as f32,
                v[3].as_f64().unwrap() as f32,
            )
        });
        assert!(node.get("matrix").is_none(), "Greeble writes TRS nodes only");
        Mat4::from_scale_rotation_translation(v3("scale", Vec3::ONE), r, v3("translation", Vec3::ZERO))
    }

    /// Every mesh placement as (world matrix, mesh index, node), walking from the scene.
    fn placements(&self) -> Vec<(Mat4, usize, Value)> {
        let mut out = Vec::new();
        let nodes = self.json["nodes"].as_array().unwrap();
        let mut stack: Vec<(usize, Mat4)> = self.json["scenes"][0]["nodes"]
            .as_array()
            .unwrap()
            .iter()
            .map(|n| (n.as_u64().unwrap() as usize, Mat4::IDENTITY))
            .collect();
        while let Some((i, parent)) = stack.pop() {
            let node = &nodes[i];
            let world = parent * self.node_local(node);
            if let Some(mesh) = node["mesh"].as_u64() {
                match node.pointer("/extensions/EXT_mesh_gpu_instancing/attributes") {
                    Some(attrs) => {
                        let t = self.floats(attrs["TRANSLATION"].as_u64().unwrap() as usize);
                        let r = self.floats(attrs["ROTATION"].as_u64().unwrap() as usize);
                        let s = self.floats(attrs["SCALE"].as_u64().unwrap() as usize);
                        for k in 0..t.len() / 3 {
                            let q = Quat::from_slice(&r[4 * k..4 * k + 4]);
                            assert!((q.length() - 1.0).abs() < 1e-5, "unit rotations");
                            let trs = Mat4::from_scale_rotation_translation(
                                Vec3::from_slice(&s[3 * k..]),
                                q,
                                Vec3::from_slice(&t[3 * k..]),
                            );
                            out.push((world * trs, mesh as usize, node.clone()));
                        }
                    }
                    None => out.push((world, mesh as usize, node.clone())),
                }
            }
            for c in node["children"].as_array().into_iter().flatten() {
                stack.push((c.as_u64().unwrap() as usize, world));
            }
        }
        out
    }

    /// The first few vertex positions of a mesh, as written.
    fn mesh_vertices(&self, mesh: usize, count: usize) -> Vec<Vec3> {
        let accessor = self.json["meshes"][mesh]["primitives"][0]["attributes"]["POSITION"].as_u64().unwrap() as usize;
        self.floats(accessor).chunks(3).take(count).map(Vec3::from_slice).collect()
    }
}

fn export(example: &Example, options: &Options) -> Glb {
    let mut bytes = Vec::new();
    let summary = gltf::write_glb(&example.scene(), options, std::io::Cursor::new(&mut bytes)).unwrap();
    assert_eq!(summary.placements, example.out.instances.len());
    assert_eq!(summary.instanced + summary.instanced_sheared + summary.as_nodes, summary.placements);
    parse_glb(&bytes)
}

/// Every placement's geometry in the file matches the core's: the same
/// world positions for the first vertices of its mesh.
fn assert_geometry_matches(example: &Example, glb: &Glb) {
    let placements = glb.placements();
    assert_eq!(placements.len(), example.out.instances.len());
    // The world positions of the first vertices of each placement's mesh.
    let expected: Vec<Vec<Vec3>> = example
        .out
        .instances
        .iter_canonical()
        .map(|p| {
            let base = example.scene().shape_mesh(p.shape, Tessellation::EXPORT);
            base.positions.iter().take(4).map(|v| p.transform.transform_point3(Vec3::from(*v))).collect()
        })
        .collect();
    let got: Vec<Vec<Vec3>> = placements
        .iter()
        .map(|(world, mesh, _)| glb.mesh_vertices(*mesh, 4).iter().map(|v| world.transform_point3(*v)).collect())
        .collect();
    // Match each placement in the file to an unused one of the core's.
    let close = |a: &[Vec3], b: &[Vec3]| a.iter().zip(b).all(|(x, y)| x.abs_diff_eq(*y, 1e-4));
    let mut used = vec![false; expected.len()];
    for g in &got {
        let found = (0..expected.len()).find(|&i| !used[i] && close(g, &expected[i]));
        let i = found.unwrap_or_else(|| panic!("no core placement has its vertices at {g:?}"));
        used[i] = true;
    }
}

#[test]
fn instanced_exports_place_every_vertex_where_the_core_does() {
    for file in
        ["paper-fig2.json", "paper-fig3.json", "scifi-panel.json", "greebled-tower.json", "railing.json", "hull.json"]
    {
        let ex = example(file);
        let glb = export(&ex, &Options::default());
        assert_geometry_matches(&ex, &glb);
        assert_eq!(glb.json["extensionsUsed"], serde_json::json!(["EXT_mesh_gpu_instancing"]));
        assert!(glb.json.get("extensionsRequired").is_none(), "readers without the extension still load it");
    }
}

#[test]
fn node_exports_place_every_vertex_where_the_core_does() {
    for file in ["paper-fig2.json", "greebled-tower.json", "hull.json"] {
        let ex = example(file);
        let glb = export(&ex, &Options { layout: Layout::Nodes, ..Options::default() });
        assert_geometry_matches(&ex, &glb);
        // Grouped by depth under the root, like the paper's Maya output.
        let names: Vec<&str> = glb.json["nodes"]
            .as_array()
            .unwrap()
            .iter()
            .filter_map(|n| n["name"].as_str())
            .filter(|n| n.starts_with("depth "))
            .collect();
        assert_eq!(names.len(), ex.out.instances.count_by_depth().len());
    }
}

#[test]
fn fig2_shear_is_instanced_on_turned_meshes() {
    let ex = example("paper-fig2.json");
    let mut bytes = Vec::new();
    let summary = gltf::write_glb(&ex.scene(), &Options::default(), std::io::Cursor::new(&mut bytes)).unwrap();
    // Non-uniform cube scale under the sphere loop's rotations shears most of Fig. 2.
    assert!(summary.instanced_sheared > 100, "{summary:?}");
    assert_eq!(summary.as_nodes, 0, "every sheared placement found a turned mesh");
    assert!(bytes.len() < 400_000, "{} bytes", bytes.len());
}

#[test]
fn names_are_the_artists_and_extras_trace_back_to_graph_nodes() {
    // The node `rivets` is named "Corner rivets" in the document.
    let ex = example("scifi-panel.json");
    let glb = export(&ex, &Options::default());
    let nodes = glb.json["nodes"].as_array().unwrap();
    let rivets =
        nodes.iter().find(|n| n["name"] == "Corner rivets").expect("an instancing node named after the graph node");
    assert_eq!(rivets["extras"]["greeble_node"], "rivets");
    assert_eq!(rivets["extras"]["instances"], 48);
    let nodes_layout = export(&ex, &Options { layout: Layout::Nodes, ..Options::default() });
    let placed: Vec<&Value> =
        nodes_layout.json["nodes"].as_array().unwrap().iter().filter(|n| n["extras"]["index"].is_u64()).collect();
    assert_eq!(placed.len(), 129);
    let of_rivets: Vec<&&Value> = placed.iter().filter(|n| n["extras"]["greeble_node"] == "rivets").collect();
    assert_eq!(of_rivets.len(), 48);
    assert!(of_rivets.iter().all(|n| n["name"].as_str().unwrap().starts_with("Corner rivets #")));
    // Inside a subgraph: `subgraph/name` and `subgraph/id`.
    let tower = export(&example("greebled-tower.json"), &Options { layout: Layout::Nodes, ..Options::default() });
    let knob =
        tower.json["nodes"].as_array().unwrap().iter().find(|n| n["extras"]["greeble_node"] == "greeble-box/knobs");
    assert!(knob.unwrap()["name"].as_str().unwrap().starts_with("greeble-box/Knobs #"), "{knob:?}");
}

#[test]
fn node_names_with_quotes_and_backslashes_are_escaped() {
    let mut ex = example("scifi-panel.json");
    let odd = r#"rivet "M3" \ \u0041 line
break"#;
    let rivets = ex.origin_ids.iter().position(|id| id == "rivets").unwrap();
    ex.origin_ids[rivets] = format!("{odd} id");
    ex.origin_labels[rivets] = format!("{odd} label");
    let glb = export(&ex, &Options { layout: Layout::Nodes, ..Options::default() });
    let placed: Vec<&Value> = glb.json["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|n| n["extras"]["greeble_node"] == format!("{odd} id"))
        .collect();
    assert_eq!(placed.len(), 48);
    assert!(placed[0]["name"].as_str().unwrap().starts_with(&format!("{odd} label #")), "{}", placed[0]["name"]);
}

#[test]
fn long_names_are_cut_where_each_placement_repeats_them() {
    // A hostile document: a megabyte-long name and id on a node that
    // places 48 rivets (and a million in a document with a larger count).
    let mut ex = example("scifi-panel.json");
    let rivets = ex.origin_ids.iter().position(|id| id == "rivets").unwrap();
    ex.origin_ids[rivets] = "i".repeat(1 << 20);
    ex.origin_labels[rivets] = format!("{}Corner rivets", "é".repeat(1 << 19));
    let glb = export(&ex, &Options { layout: Layout::Nodes, ..Options::default() });
    let text = serde_json::to_string(&glb.json).unwrap();
    assert!(text.len() < 100_000, "{} bytes of JSON for 129 placements", text.len());
    let placed: Vec<&Value> =
        glb.json["nodes"].as_array().unwrap().iter().filter(|n| n["extras"]["index"].is_u64()).collect();
    let cut_id = format!("{}…", "i".repeat(greeble_gltf::MAX_NAME_BYTES - 3));
    let of_rivets: Vec<&&Value> = placed.iter().filter(|n| n["extras"]["greeble_node"] == cut_id.as_str()).collect();
    assert_eq!(of_rivets.len(), 48);
    // Cut at a character's boundary: "é" is two bytes.
    let cut_label = format!("{}… #", "é".repeat((greeble_gltf::MAX_NAME_BYTES - 4) / 2));
    assert!(of_rivets.iter().all(|n| n["name"].as_str().unwrap().starts_with(&cut_label)), "{}", of_rivets[0]["name"]);
    // Names within the bound are written whole.
    assert!(placed.iter().any(|n| n["name"].as_str().unwrap().starts_with("Armour plates #")));
    let script = {
        let mut bytes = Vec::new();
        greeble_gltf::maya::write_script(&ex.scene(), &mut bytes).unwrap();
        String::from_utf8(bytes).unwrap()
    };
    assert!(script.len() < 200_000, "{} bytes of Maya script for 129 placements", script.len());
}

#[test]
fn materials_per_shape_or_per_depth() {
    let ex = example("paper-fig2.json");
    let per_shape = export(&ex, &Options::default());
    let names = |g: &Glb| -> Vec<String> {
        g.json["materials"].as_array().unwrap().iter().map(|m| m["name"].as_str().unwrap().to_owned()).collect()
    };
    let mut shape_names = names(&per_shape);
    shape_names.sort();
    assert_eq!(shape_names, ["greeble cube", "greeble cylinder", "greeble sphere"]);
    let per_depth = export(&ex, &Options { materials: Materials::PerDepth, ..Options::default() });
    assert_eq!(names(&per_depth).len(), 5);
    assert_geometry_matches(&ex, &per_depth);
}

#[test]
fn the_nodes_materials_are_written_and_their_instances_use_them() {
    let ex = example("railing.json");
    for layout in [Layout::Instanced, Layout::Nodes] {
        let glb = export(&ex, &Options { layout, ..Options::default() });
        let materials = glb.json["materials"].as_array().unwrap();
        let named = |name: &str| materials.iter().position(|m| m["name"] == name).unwrap_or_else(|| panic!("{name}"));
        // The rails' hazard yellow, #f2c500, in linear light; metallic and roughness as set.
        let rails = &materials[named("greeble cube material 2")]["pbrMetallicRoughness"];
        let colour: Vec<f64> =
            rails["baseColorFactor"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        let expected = [0.887_9, 0.558_3, 0.0, 1.0];
        assert!(colour.iter().zip(expected).all(|(c, e)| (c - e).abs() < 1e-3), "{colour:?}");
        assert_eq!(
            (rails["metallicFactor"].as_f64(), rails["roughnessFactor"].as_f64()),
            (Some(0.30000001192092896), Some(0.44999998807907104))
        );
        let posts = &materials[named("greeble cylinder material 1")]["pbrMetallicRoughness"];
        assert_eq!(posts["metallicFactor"].as_f64(), Some(1.0));
        // The wall sets nothing: the cube's default look.
        let wall = &materials[named("greeble cube")]["pbrMetallicRoughness"];
        assert_eq!(wall["roughnessFactor"].as_f64(), Some(0.6000000238418579));
        // Every rail is drawn with the rails' material: 11 posts, two rails each.
        let mesh_material = |m: &Value| m["primitives"][0]["material"].as_u64().unwrap() as usize;
        let rail_meshes: Vec<usize> = glb.json["meshes"]
            .as_array()
            .unwrap()
            .iter()
            .enumerate()
            .filter(|(_, m)| mesh_material(m) == named("greeble cube material 2"))
            .map(|(i, _)| i)
            .collect();
        assert!(!rail_meshes.is_empty());
        let nodes = glb.json["nodes"].as_array().unwrap();
        let rails_placed: usize = nodes
            .iter()
            .filter(|n| n["mesh"].as_u64().is_some_and(|m| rail_meshes.contains(&(m as usize))))
            .map(|n| {
                n["extensions"]["EXT_mesh_gpu_instancing"]["attributes"]["TRANSLATION"]
                    .as_u64()
                    .map_or(1, |a| glb.json["accessors"][a as usize]["count"].as_u64().unwrap() as usize)
            })
            .sum();
        assert_eq!(rails_placed, 22, "{layout:?}");
        assert_geometry_matches(&ex, &glb);
    }
}

#[test]
fn a_glb_written_after_other_bytes_has_its_lengths_in_its_own_header() {
    // The header's lengths are written over their placeholders once the JSON
    // is out: at the GLB's own start, not at the stream's.
    let ex = example("paper-fig3.json");
    let options = Options { layout: gltf::Layout::Nodes, ..Options::default() };
    let mut alone = Vec::new();
    gltf::write_glb(&ex.scene(), &options, std::io::Cursor::new(&mut alone)).unwrap();
    let mut cursor = std::io::Cursor::new(b"PREFIX".to_vec());
    cursor.set_position(6);
    gltf::write_glb(&ex.scene(), &options, &mut cursor).unwrap();
    assert_eq!(cursor.position() as usize, cursor.get_ref().len(), "left at the end of what it wrote");
    let after = cursor.into_inner();
    assert_eq!(&after[..6], b"PREFIX");
    assert_eq!(&after[6..], &alone[..]);
    assert_eq!(parse_glb(&alone).placements().len(), ex.out.instances.len());
}

#[test]
fn an_empty_scene_is_still_a_valid_file() {
    let instances = greeble::Instances::new();
    let scene = Scene::new("empty", &instances, &[]);
    let mut bytes = Vec::new();
    gltf::write_glb(&scene, &Options::default(), std::io::Cursor::new(&mut bytes)).unwrap();
    let glb = parse_glb(&bytes);
    assert_eq!(glb.json["nodes"].as_array().unwrap().len(), 1);
    assert!(glb.json.get("buffers").is_none_or(|b| b.as_array().unwrap().is_empty()));
}

#[test]
fn the_maya_script_builds_the_core_placements() {
    let ex = example("paper-fig2.json");
    let mut script = Vec::new();
    let count = greeble_gltf::maya::write_script(&ex.scene(), &mut script).unwrap();
    let script = String::from_utf8(script).unwrap();
    assert_eq!(count, 631);
    assert!(script.contains("import maya.cmds as cmds"));
    assert!(script.contains("def generate():"));
    assert!(script.contains("cmds.polyCube(name=name, width=2, height=2, depth=2)"));
    assert!(script.contains("cmds.polyCylinder(name=name, radius=1, height=2, axis=(0, 1, 0)"));
    assert!(script.contains("cmds.polySphere(name=name, radius=1"));
    assert!(script.contains("cmds.xform(node, matrix=matrix, worldSpace=True)"));
    for d in 0..5 {
        assert!(script.contains(&format!("name='depth_{d}'")));
    }
    // Parse every placement back: shape, depth group and the exact matrix.
    let placed: Vec<(String, u32, Vec<f32>)> = script
        .lines()
        .filter_map(|l| l.trim().strip_prefix("_place('"))
        .map(|rest| {
            let (shape, rest) = rest.split_once('\'').unwrap();
            let numbers = &rest[rest.find('[').unwrap() + 1..rest.find(']').unwrap()];
            let matrix = numbers.split(", ").map(|v| v.parse::<f32>().unwrap()).collect();
            let depth = rest[rest.rfind("depth[").unwrap() + 6..rest.rfind(']').unwrap()].parse().unwrap();
            (shape.to_owned(), depth, matrix)
        })
        .collect();
    let core: Vec<_> = ex.out.instances.iter_canonical().collect();
    assert_eq!(placed.len(), core.len());
    for ((shape, depth, matrix), p) in placed.iter().zip(&core) {
        assert_eq!(shape, p.shape.name());
        assert_eq!(*depth, p.depth);
        assert_eq!(matrix.as_slice(), &p.transform.to_cols_array(), "full precision, bit for bit");
    }
    let _ = Shape::PRIMITIVES;
}

#[test]
fn each_mesh_is_written_once_and_instanced() {
    let ex = example("hull.json");
    let glb = export(&ex, &Options::default());
    let meshes = glb.json["meshes"].as_array().unwrap();
    for name in &ex.mesh_names {
        let count = meshes.iter().filter(|m| m["name"].as_str() == Some(name.as_str())).count();
        assert_eq!(count, 1, "{name} is one mesh");
    }
    // The bolts: hundreds of placements, one mesh, instancing data.
    let bolts = ex.out.instances.batch(greeble::Shape::Mesh(greeble::MeshId(1))).len();
    assert!(bolts > 100);
    let instanced: u64 = glb.json["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|n| n["extras"]["shape"] == "bolt")
        .map(|n| n["extras"]["instances"].as_u64().unwrap())
        .sum();
    assert_eq!(instanced, bolts as u64);
}

/// Runs a Maya script's `generate()` against `tests/fake_maya.py` (a
/// recording stand-in for `maya.cmds` and OpenMaya) and returns what it made.
fn run_in_fake_maya(ex: &Example) -> Value {
    let dir = std::env::temp_dir().join(format!("greeble-maya-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{}.py", ex.name.replace(' ', "_")));
    let mut script = Vec::new();
    greeble_gltf::maya::write_script(&ex.scene(), &mut script).unwrap();
    std::fs::write(&path, script).unwrap();
    let fake = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fake_maya.py");
    let out =
        std::process::Command::new("python3").arg(fake).arg(&path).output().expect("python3 runs the Maya script");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn the_maya_script_makes_a_shader_per_look_and_assigns_every_placement() {
    let ex = example("railing.json");
    let made = run_in_fake_maya(&ex);
    let shaders = made["shaders"].as_object().unwrap();
    // Wall and coping (cube), posts (steel), rails (yellow paint), caps (sphere).
    let mut names: Vec<&str> = shaders.keys().map(String::as_str).collect();
    names.sort_unstable();
    assert_eq!(names, ["greeble_cube", "greeble_cube_material_2", "greeble_cylinder_material_1", "greeble_sphere"]);
    let rails = &shaders["greeble_cube_material_2"];
    assert_eq!(rails["metalness"].as_f64(), Some(0.3), "the shortest form of the f32");
    let colour: Vec<f64> = rails["baseColor"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    assert!((colour[0] - 0.8879).abs() < 1e-3 && (colour[1] - 0.5583).abs() < 1e-3 && colour[2] == 0.0, "{colour:?}");
    let assigned = made["assigned"].as_object().unwrap();
    let count = |group: &str| assigned[group].as_array().unwrap().len();
    assert_eq!(count("greeble_cube_material_2SG"), 22);
    assert_eq!(count("greeble_cylinder_material_1SG"), 11);
    let total: usize = assigned.values().map(|v| v.as_array().unwrap().len()).sum();
    assert_eq!(total, ex.out.instances.len(), "every placement has its look");
    // Meshes: each placement an instance of its mesh, each with its look.
    let hull = example("hull.json");
    let made = run_in_fake_maya(&hull);
    assert_eq!(made["instances"].as_array().unwrap().len(), hull.out.instances.len());
    let total: usize = made["assigned"].as_object().unwrap().values().map(|v| v.as_array().unwrap().len()).sum();
    assert_eq!(total, hull.out.instances.len());
}

//! Materials in documents: what a node's `"material"` compiles to, which
//! instances carry it, that it never moves a placement, and the problems
//! that name the node when a material is wrong.

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a test: a failure is a bug to see, with its message")]

use greeble::{Material, Shape};
use greeble_graph::{Document, FORMAT_VERSION, Severity};
use serde_json::{Value, json};

fn doc(nodes: Value, wires: Value, subgraphs: Value) -> Result<Document, String> {
    let text = json!({ "format": "greeble", "version": FORMAT_VERSION, "nodes": nodes, "wires": wires, "subgraphs": subgraphs });
    Document::from_json(&text.to_string()).map_err(|e| e.to_string())
}

/// A plate with a ring of rails around it; `rail_material` on the rails.
fn plate_with_rails(rail_material: Value) -> Result<Document, String> {
    doc(
        json!([
            { "id": "root", "kind": "root" },
            { "id": "plate", "kind": "detail", "shape": "cylinder", "selection": { "kind": "centre" } },
            { "id": "rails", "kind": "detail", "shape": "cube", "selection": { "kind": "cylinder_loop", "n": 6, "h": 0 },
              "scale": 0.2, "up": [1, 0, 0], "material": rail_material }
        ]),
        json!([{ "from": "root", "to": "plate" }, { "from": "plate", "to": "rails" }]),
        json!([]),
    )
}

#[test]
fn a_node_material_is_in_linear_light_and_carried_by_that_node_s_instances_only() {
    let d = plate_with_rails(json!({ "color": "#ffd700", "metallic": 0.2, "roughness": 0.5, "emissive": "#000000" }))
        .unwrap();
    let compiled = d.compile().unwrap();
    let [hazard] = compiled.program.materials() else { panic!("{:?}", compiled.program.materials()) };
    // #ffd700: sRGB 255, 215, 0, whose green is 0.6795 in linear light.
    let [r, g, b] = hazard.color.unwrap();
    assert_eq!((r, b), (1.0, 0.0));
    assert!((g - 0.679_5).abs() < 1e-4, "{g}");
    assert_eq!((hazard.metallic, hazard.roughness, hazard.emissive), (Some(0.2), Some(0.5), Some([0.0; 3])));
    let out = compiled.evaluate();
    let materials: Vec<(Shape, u32)> = out.instances.iter_canonical().map(|p| (p.shape, p.material)).collect();
    assert_eq!(materials[0], (Shape::Cylinder, 0));
    assert_eq!(materials[1..], [(Shape::Cube, 1); 6]);
}

#[test]
fn a_material_never_moves_a_placement_and_fields_left_out_stay_unset() {
    let plain = plate_with_rails(json!({})).unwrap().compile().unwrap();
    let rough = plate_with_rails(json!({ "roughness": 0.9 })).unwrap().compile().unwrap();
    assert!(plain.program.materials().is_empty());
    assert_eq!(rough.program.materials(), [Material { roughness: Some(0.9), ..Material::default() }]);
    let transforms =
        |c: &greeble_graph::Compiled| c.evaluate().instances.iter_canonical().map(|p| p.transform).collect::<Vec<_>>();
    assert_eq!(transforms(&plain), transforms(&rough));
    // A node that sets nothing writes no "material" field.
    assert!(!plate_with_rails(json!({})).unwrap().to_json().contains("material"));
}

#[test]
fn wrong_materials_are_refused_naming_the_node() {
    let problems = plate_with_rails(json!({ "roughness": 1.5 })).unwrap().validate();
    assert!(
        problems.iter().any(|p| p.severity == Severity::Error
            && p.node.as_ref().is_some_and(|n| n.to_string() == "rails")
            && p.message.contains("roughness 1.5 is not in [0, 1]")),
        "{problems:?}"
    );
    let err = plate_with_rails(json!({ "color": "yellow" })).unwrap_err();
    assert!(err.contains("\"yellow\" is not written #rrggbb"), "{err}");
    let err = plate_with_rails(json!({ "colour": "#ffffff" })).unwrap_err();
    assert!(err.contains("colour"), "{err}");
}

#[test]
fn subgraph_parameters_drive_a_material_s_numbers() {
    let d = doc(
        json!([
            { "id": "root", "kind": "root" },
            { "id": "plate", "kind": "detail", "shape": "cube", "selection": { "kind": "centre" } },
            { "id": "worn", "kind": "instance", "subgraph": "bolt", "params": { "wear": 0.9 } },
            { "id": "new", "kind": "instance", "subgraph": "bolt" },
            { "id": "bad", "kind": "instance", "subgraph": "bolt", "params": { "wear": 2 } }
        ]),
        json!([{ "from": "root", "to": "plate" }, { "from": "plate", "to": "worn" }, { "from": "plate", "to": "new" }]),
        json!([{
            "id": "bolt", "name": "Bolt", "params": [{ "name": "wear", "default": 0.1 }],
            "nodes": [
                { "id": "in", "kind": "input" },
                { "id": "head", "kind": "detail", "shape": "sphere", "selection": { "kind": "face_up" },
                  "material": { "color": "#808080", "metallic": 1, "roughness": "wear" } },
                { "id": "out", "kind": "output" }
            ],
            "wires": [{ "from": "in", "to": "head" }, { "from": "head", "to": "out" }]
        }]),
    )
    .unwrap();
    let compiled = d.compile().unwrap();
    let roughness: Vec<Option<f32>> = compiled.program.materials().iter().map(|m| m.roughness).collect();
    assert_eq!(roughness, [Some(0.9), Some(0.1)]);
    let out = compiled.evaluate();
    let heads: Vec<u32> =
        out.instances.iter_canonical().filter(|p| p.shape == Shape::Sphere).map(|p| p.material).collect();
    assert_eq!(heads, [1, 2]);
    // Driven out of range, the instance's node is named.
    let mut wired = d.clone();
    wired.graph.wires.push(greeble_graph::document::Wire { from: "plate".into(), to: "bad".into() });
    let problems = wired.compile().unwrap_err();
    assert!(problems.iter().any(|p| p.message.contains("roughness 2 is not in [0, 1]")), "{problems:?}");
}

#[test]
fn subgraph_parameters_drive_a_material_s_colours() {
    // A panel kit whose paint hue and glow strength are parameters; two
    // instances paint red (hue 0) and blue (hue 2/3), the second glowing.
    let d = doc(
        json!([
            { "id": "root", "kind": "root" },
            { "id": "plate", "kind": "detail", "shape": "cube", "selection": { "kind": "centre" } },
            { "id": "red", "kind": "instance", "subgraph": "panel", "params": { "paint": 0 } },
            { "id": "blue", "kind": "instance", "subgraph": "panel", "params": { "paint": "2 / 3", "glow": 1 } },
            { "id": "washed", "kind": "instance", "subgraph": "panel", "params": { "fade": 1.5 } }
        ]),
        json!([{ "from": "root", "to": "plate" }, { "from": "plate", "to": "red" }, { "from": "plate", "to": "blue" }]),
        json!([{
            "id": "panel", "name": "Panel",
            "params": [{ "name": "paint", "default": 0.1 }, { "name": "glow", "default": 0 }, { "name": "fade", "default": 0 }],
            "nodes": [
                { "id": "in", "kind": "input" },
                { "id": "face", "kind": "detail", "shape": "cube", "selection": { "kind": "face_up" },
                  "material": { "color": { "hsv": ["paint", "1 - fade", 1] }, "emissive": { "rgb": [0, 0, "glow * 0.5"] } } },
                { "id": "out", "kind": "output" }
            ],
            "wires": [{ "from": "in", "to": "face" }, { "from": "face", "to": "out" }]
        }]),
    )
    .unwrap();
    let compiled = d.compile().unwrap();
    let colours: Vec<([f32; 3], [f32; 3])> =
        compiled.program.materials().iter().map(|m| (m.color.unwrap(), m.emissive.unwrap())).collect();
    // sRGB 0.5 is 0.2140 in linear light.
    let half = greeble::material::srgb_to_linear(0.5);
    assert_eq!(colours.len(), 2, "{colours:?}");
    assert_eq!(colours[0], ([1.0, 0.0, 0.0], [0.0, 0.0, 0.0]));
    assert_eq!(colours[1].1, [0.0, 0.0, half]);
    let [r, g, b] = colours[1].0;
    assert!(r.max(g) < 1e-6 && (b - 1.0).abs() < 1e-6, "blue: {:?}", colours[1].0);
    // The document saves the numbers as written and loads unchanged.
    let saved = d.to_json();
    assert!(saved.contains(r#""hsv": ["#), "{saved}");
    assert_eq!(Document::from_json(&saved).unwrap(), d);
    // Driven out of range (a saturation of 1 - 1.5), the node whose material it is is named.
    let mut wired = d.clone();
    wired.graph.wires.push(greeble_graph::document::Wire { from: "plate".into(), to: "washed".into() });
    let problems = wired.compile().unwrap_err();
    assert!(
        problems.iter().any(|p| p.message.contains("color saturation -0.5 is not in [0, 1]")
            && p.node.as_ref().is_some_and(|n| n.subgraph.as_deref() == Some("panel") && n.node == "face")),
        "{problems:?}"
    );
    // A constant out of range is refused before compiling; a hue wraps.
    let problems = plate_with_rails(json!({ "color": { "hsv": [3.25, 0.5, 2] } })).unwrap().validate();
    assert!(problems.iter().any(|p| p.message.contains("color value 2 is not in [0, 1]")), "{problems:?}");
    assert!(!problems.iter().any(|p| p.message.contains("hue")), "{problems:?}");
    // Names a colour reads must be bound.
    let problems = plate_with_rails(json!({ "emissive": { "rgb": [0, "nope", 0] } })).unwrap().validate();
    assert!(problems.iter().any(|p| p.message.contains("nope")), "{problems:?}");
}

#[test]
fn colour_jitter_is_written_only_when_set_and_checked() {
    let jittered = doc(
        json!([
            { "id": "root", "kind": "root" },
            { "id": "bolts", "kind": "detail", "shape": "sphere", "selection": { "kind": "scatter", "n": 50 },
              "scale": 0.05, "material": { "color": "#c04020" }, "variation": { "hue_jitter": 0.05, "value_jitter": 0.2 } }
        ]),
        json!([{ "from": "root", "to": "bolts" }]),
        json!([]),
    )
    .unwrap();
    let compiled = jittered.compile().unwrap();
    assert_eq!(compiled.program.materials().len(), greeble::material::COLOR_VARIANTS);
    let saved = jittered.to_json();
    assert!(saved.contains("\"hue_jitter\": 0.05") && saved.contains("\"value_jitter\": 0.2"), "{saved}");
    assert!(!plate_with_rails(json!({})).unwrap().to_json().contains("jitter"));
    let text = saved.replace("\"hue_jitter\": 0.05", "\"hue_jitter\": 0.7");
    let problems = Document::from_json(&text).unwrap().validate();
    assert!(problems.iter().any(|p| p.message.contains("hue_jitter 0.7 is not in [0, 0.5]")), "{problems:?}");
}

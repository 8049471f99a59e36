//! Image tests in the style of the wgpu examples: each example document is
//! rendered offscreen at a small size and compared with a reviewed reference
//! PNG in `tests/reference/`, with a tolerance that absorbs rasteriser noise
//! (a few pixels along edges) but not a missing, moved or turned part.
//!
//! `UPDATE_REFERENCES=1 cargo test -p greeble-render --test images` rewrites
//! the references; look at them before committing.

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a test: a failure is a bug to see, with its message")]

use std::path::{Path, PathBuf};

use greeble_graph::Document;
use greeble_render::{ColorScheme, Offscreen, OrbitCamera, ViewStyle};

const WIDTH: u32 = 320;
const HEIGHT: u32 = 180;

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/examples")
}

fn load(name: &str) -> Document {
    Document::from_json(&std::fs::read_to_string(examples().join(name)).unwrap()).unwrap()
}

/// Renders a document framed from a fixed angle.
fn render(offscreen: &mut Offscreen, doc: &Document, colors: ColorScheme) -> Vec<u8> {
    let compiled = doc.compile().unwrap();
    let out = compiled.evaluate();
    offscreen.set_meshes(compiled.program.meshes());
    offscreen.update(&out.instances).unwrap();
    let mut camera = OrbitCamera::new(glam::Vec3::ZERO, 35f32.to_radians(), 25f32.to_radians(), 1.0);
    camera.frame(&out.instances.bounds().unwrap(), WIDTH as f32 / HEIGHT as f32);
    offscreen.render(&camera, WIDTH, HEIGHT, &ViewStyle { colors, ..ViewStyle::default() }).unwrap()
}

fn read_png(path: &Path) -> Vec<u8> {
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())),
    ));
    let mut reader = decoder.read_info().unwrap();
    let mut pixels = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut pixels).unwrap();
    assert_eq!((info.width, info.height), (WIDTH, HEIGHT));
    pixels.truncate(info.buffer_size());
    pixels
}

fn write_png(path: &Path, pixels: &[u8]) {
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(std::fs::File::create(path).unwrap()), WIDTH, HEIGHT);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.write_header().unwrap().write_image_data(pixels).unwrap();
}

/// The share of pixels whose largest channel difference exceeds 40 levels.
fn differing_share(a: &[u8], b: &[u8]) -> f64 {
    let differing =
        a.chunks(4).zip(b.chunks(4)).filter(|(p, q)| p.iter().zip(q.iter()).any(|(x, y)| x.abs_diff(*y) > 40)).count();
    differing as f64 / (a.len() / 4) as f64
}

/// More than this share of differing pixels fails: about 58 pixels of a
/// 320x180 image, room for rasteriser differences along edges (Vulkan and GL
/// differ in a few), but less than the smallest part the tests remove.
const TOLERANCE: f64 = 0.001;

fn compare_with_reference(name: &str, colors: ColorScheme, offscreen: &mut Offscreen) {
    let pixels = render(offscreen, &load(name), colors);
    let reference = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/reference").join(name.replace(".json", ".png"));
    if std::env::var_os("UPDATE_REFERENCES").is_some() {
        write_png(&reference, &pixels);
        return;
    }
    let expected = read_png(&reference);
    let share = differing_share(&pixels, &expected);
    if share > TOLERANCE {
        let actual = std::env::temp_dir().join(name.replace(".json", ".actual.png"));
        write_png(&actual, &pixels);
        panic!(
            "{name}: {:.2}% of pixels differ from {} (wrote {})",
            share * 100.0,
            reference.display(),
            actual.display()
        );
    }
}

#[test]
fn examples_match_their_references() {
    let mut offscreen = Offscreen::new().expect("an adapter (lavapipe in CI; `cargo xtask test` installs it)");
    for name in
        ["paper-fig2.json", "paper-fig3.json", "scifi-panel.json", "greebled-tower.json", "railing.json", "hull.json"]
    {
        compare_with_reference(name, ColorScheme::Shape, &mut offscreen);
    }
}

#[test]
fn mesh_instances_are_drawn_with_their_own_triangles() {
    let mut offscreen = Offscreen::new().expect("an adapter");
    let doc = load("hull.json");
    let with_meshes = render(&mut offscreen, &doc, ColorScheme::Shape);
    // The same instances with the hull's mesh swapped for the bolt's: the
    // hull's shape, not its box, is what was drawn.
    let compiled = doc.compile().unwrap();
    let mut meshes = compiled.program.meshes().to_vec();
    meshes.swap(0, 1);
    let out = compiled.evaluate();
    offscreen.set_meshes(&meshes);
    offscreen.update(&out.instances).unwrap();
    let mut camera = OrbitCamera::new(glam::Vec3::ZERO, 35f32.to_radians(), 25f32.to_radians(), 1.0);
    camera.frame(&out.instances.bounds().unwrap(), WIDTH as f32 / HEIGHT as f32);
    let swapped = offscreen.render(&camera, WIDTH, HEIGHT, &ViewStyle::default()).unwrap();
    assert!(differing_share(&with_meshes, &swapped) > 0.05, "the hull's own triangles make a large part of the image");
    // The hull's tone (the first mesh colour) fills the middle of the frame.
    let centre = ((HEIGHT / 2 * WIDTH + WIDTH / 2) * 4) as usize;
    let [r, g, b] = [with_meshes[centre], with_meshes[centre + 1], with_meshes[centre + 2]];
    assert!(r > 100 && g > 100 && b > 100 && r.abs_diff(b) < 40, "a grey steel hull at the centre: {r} {g} {b}");
}

#[test]
fn the_comparison_catches_missing_moved_and_turned_parts() {
    let mut offscreen = Offscreen::new().expect("an adapter");
    let original = load("paper-fig2.json");
    let reference = render(&mut offscreen, &original, ColorScheme::Shape);
    let mut missing = original.clone();
    // A missing part: the second branch's cylinders are unwired.
    missing.graph.wires.retain(|w| w.to != "second-cylinder");
    // A moved part: the cube loop moves up the trunk.
    let mut moved = original.clone();
    set_selection(&mut moved, "cubes", greeble_graph::SelectionParam::CylinderLoop { n: 6.0.into(), h: 0.3.into() });
    // A turned part: the cubes are turned (another up) on the same points.
    let mut turned = original.clone();
    if let greeble_graph::NodeKind::Detail(detail) = &mut node(&mut turned, "cubes").kind {
        detail.up = greeble_graph::Vec3Param::new(0.0, 0.0, 1.0);
    }
    for (what, doc) in [("missing", missing), ("moved", moved), ("turned", turned)] {
        let share = differing_share(&render(&mut offscreen, &doc, ColorScheme::Shape), &reference);
        assert!(share > TOLERANCE * 2.0, "a {what} part changes only {:.2}% of pixels", share * 100.0);
    }
}

fn node<'a>(doc: &'a mut Document, id: &str) -> &'a mut greeble_graph::Node {
    doc.graph.nodes.iter_mut().find(|n| n.id == id).unwrap()
}

fn set_selection(doc: &mut Document, id: &str, selection: greeble_graph::SelectionParam) {
    if let greeble_graph::NodeKind::Detail(detail) = &mut node(doc, id).kind {
        detail.selection = selection;
    }
}

#[test]
fn the_same_input_renders_the_same_bytes() {
    let mut offscreen = Offscreen::new().expect("an adapter");
    let doc = load("greebled-tower.json");
    let a = render(&mut offscreen, &doc, ColorScheme::Depth);
    let b = render(&mut offscreen, &doc, ColorScheme::Depth);
    assert_eq!(a, b);
    // Something was drawn: the centre of the frame is not the background.
    let centre = ((HEIGHT / 2 * WIDTH + WIDTH / 2) * 4) as usize;
    assert!(a[centre..centre + 3].iter().any(|&c| c > 60), "{:?}", &a[centre..centre + 4]);
}

#[test]
fn uploads_skip_the_revision_shown_and_reuse_buffers() {
    let mut offscreen = Offscreen::new().expect("an adapter");
    let fig2 = load("paper-fig2.json").compile().unwrap().evaluate();
    let first = offscreen.upload(&fig2.instances, 7).unwrap();
    assert_eq!(first.reallocations, 3);
    let again = offscreen.upload(&fig2.instances, 7).unwrap();
    assert!(again.skipped);
    assert_eq!(again.uploaded_bytes, 0);
    // A smaller scene of the same shapes reuses the buffers.
    let fig3 = load("paper-fig3.json").compile().unwrap().evaluate();
    let smaller = offscreen.upload(&fig3.instances, 8).unwrap();
    assert_eq!(smaller.reallocations, 0);
    assert!(smaller.uploaded_bytes > 0);
    assert_eq!(offscreen.renderer().instance_counts(), [12, 1, 0]);
    assert_eq!(offscreen.renderer().uploaded_revision(), Some(8));
}

#[test]
fn instances_past_the_buffer_limit_are_refused_and_the_old_ones_stay() {
    let mut offscreen = Offscreen::new().expect("an adapter");
    let fig3 = load("paper-fig3.json").compile().unwrap().evaluate();
    offscreen.upload(&fig3.instances, 1).unwrap();
    // Room for 100 matrices: Fig. 2's 121 cylinders do not fit.
    offscreen.renderer_mut().set_buffer_limit(100 * 64);
    let fig2 = load("paper-fig2.json").compile().unwrap().evaluate();
    let error = offscreen.upload(&fig2.instances, 2).unwrap_err();
    assert!(
        matches!(error, greeble_render::UploadError::TooLarge { shape: greeble::Shape::Cylinder, count: 121, .. }),
        "{error}"
    );
    assert_eq!(
        error.to_string(),
        "121 cylinder instances need a 7.6 KB buffer, more than this GPU's limit of 6.2 KB; lower the budget"
    );
    assert_eq!(offscreen.renderer().uploaded_revision(), Some(1), "Fig. 3 is still what is drawn");
    assert_eq!(offscreen.renderer().instance_counts(), [12, 1, 0]);
}

/// The largest channel difference between two RGBA pixels.
fn pixel_difference(p: &[u8], q: &[u8]) -> u8 {
    p.iter().zip(q).take(3).map(|(x, y)| x.abs_diff(*y)).max().unwrap_or(0)
}

#[test]
fn the_highlight_outlines_the_selection_and_keeps_its_colour() {
    let mut offscreen = Offscreen::new().expect("an adapter");
    let doc = load("paper-fig3.json");
    let out = doc.compile().unwrap().evaluate();
    // Fig. 3's trunk; the twelve cubes on it are another node's.
    let trunk = out.instances.iter_canonical().find(|p| p.shape == greeble::Shape::Cylinder).unwrap().origin;
    offscreen.update(&out.instances).unwrap();
    let mut camera = OrbitCamera::new(glam::Vec3::ZERO, 35f32.to_radians(), 25f32.to_radians(), 1.0);
    camera.frame(&out.instances.bounds().unwrap(), WIDTH as f32 / HEIGHT as f32);
    let style = ViewStyle::default();
    let plain = offscreen.render(&camera, WIDTH, HEIGHT, &style).unwrap();
    offscreen.highlight(&out.instances, Some(trunk));
    assert_eq!(offscreen.renderer().highlighted_counts(), [0, 1, 0]);
    let outlined = offscreen.render(&camera, WIDTH, HEIGHT, &style).unwrap();

    let pixel = |image: &[u8], i: usize| -> [u8; 3] { [image[i * 4], image[i * 4 + 1], image[i * 4 + 2]] };
    let highlight = [255, 237, 89]; // the outline colour, sRGB-encoded
    let near = |p: [u8; 3], q: [u8; 3]| p.iter().zip(&q).all(|(a, b)| a.abs_diff(*b) <= 24);
    let changed: Vec<usize> = (0..plain.len() / 4).filter(|&i| pixel(&plain, i) != pixel(&outlined, i)).collect();
    let ring = changed.iter().filter(|&&i| near(pixel(&outlined, i), highlight)).count();
    // A ring a few pixels wide around the trunk's silhouette, in the highlight colour ...
    assert!(ring > 300, "only {ring} outline pixels");
    // ... drawn only outside the silhouette: the trunk's own (blue) pixels
    // keep their colour (those along its edge blend with the ring).
    let blue = |p: [u8; 3]| u16::from(p[2]) > u16::from(p[0]) + 50;
    let inside = changed
        .iter()
        .filter(|&&i| blue(pixel(&plain, i)) && pixel_difference(&plain[i * 4..], &outlined[i * 4..]) > 80)
        .count();
    assert!(inside * 5 < ring, "{inside} pixels of the trunk changed, against {ring} of ring");
    assert!(changed.len() < plain.len() / 4 / 10, "{} pixels changed", changed.len());
    // Highlighting nothing takes the outline away.
    offscreen.highlight(&out.instances, None);
    assert_eq!(offscreen.render(&camera, WIDTH, HEIGHT, &style).unwrap(), plain);
}

/// The pixel at the centre of the image (RGBA).
fn centre_pixel(pixels: &[u8]) -> [u8; 4] {
    let i = 4 * ((HEIGHT / 2 * WIDTH) + WIDTH / 2) as usize;
    [pixels[i], pixels[i + 1], pixels[i + 2], pixels[i + 3]]
}

/// One cube filling the middle of the view, with `material` on it.
fn cube_with(material: serde_json::Value) -> Document {
    let text = serde_json::json!({
        "format": "greeble", "version": greeble_graph::FORMAT_VERSION,
        "nodes": [
            { "id": "root", "kind": "root" },
            { "id": "block", "kind": "detail", "shape": "cube", "selection": { "kind": "centre" }, "material": material }
        ],
        "wires": [{ "from": "root", "to": "block" }]
    });
    Document::from_json(&text.to_string()).unwrap()
}

/// Renders with the materials of the document set, as `greeble render` does.
fn render_with_materials(offscreen: &mut Offscreen, doc: &Document, colors: ColorScheme) -> Vec<u8> {
    let compiled = doc.compile().unwrap();
    offscreen.set_materials(compiled.program.materials(), &compiled.mesh_materials);
    render(offscreen, doc, colors)
}

#[test]
fn a_node_s_material_colours_its_pixels_and_colour_by_shape_ignores_it() {
    let mut offscreen = Offscreen::new().expect("an adapter");
    let green = render_with_materials(
        &mut offscreen,
        &cube_with(serde_json::json!({ "color": "#00ff00" })),
        ColorScheme::Material,
    );
    let [r, g, b, _] = centre_pixel(&green);
    // Green, with a little white from the specular reflection every dielectric has.
    assert!(g > 60 && r.max(b) < g / 4, "a green cube: {:?}", [r, g, b]);
    // Emission adds light of its own: the same face, brighter and redder.
    let glowing = cube_with(serde_json::json!({ "color": "#00ff00", "emissive": "#ff0000" }));
    let [r2, g2, b2, _] = centre_pixel(&render_with_materials(&mut offscreen, &glowing, ColorScheme::Material));
    assert!(r2 > 200 && g2 >= g && b2.abs_diff(b) <= 2, "an emissive red on green: {:?}", [r2, g2, b2]);
    // By shape, the cube keeps the cube's orange whatever its material.
    let [r3, g3, b3, _] = centre_pixel(&render_with_materials(&mut offscreen, &glowing, ColorScheme::Shape));
    assert!(r3 > g3 + 20 && g3 > b3 + 20, "the cube colour: {:?}", [r3, g3, b3]);
    // The finish: a green metal reflects only in its own colour (no white
    // highlight, no diffuse light), so its face is darker than the matte
    // green's and still green; smooth and rough metal differ where the key
    // light's highlight falls.
    let matte = cube_with(serde_json::json!({ "color": "#00ff00", "metallic": 0.0, "roughness": 1.0 }));
    let metal = cube_with(serde_json::json!({ "color": "#00ff00", "metallic": 1.0, "roughness": 0.3 }));
    let polished = cube_with(serde_json::json!({ "color": "#00ff00", "metallic": 1.0, "roughness": 0.1 }));
    let matte = render_with_materials(&mut offscreen, &matte, ColorScheme::Material);
    let metal = render_with_materials(&mut offscreen, &metal, ColorScheme::Material);
    let polished = render_with_materials(&mut offscreen, &polished, ColorScheme::Material);
    let ([_, matte_g, _, _], [r, g, b, _]) = (centre_pixel(&matte), centre_pixel(&metal));
    assert!(
        u16::from(g) * 4 < u16::from(matte_g) * 3 && r.max(b) < g / 8,
        "a green metal face {:?}, the matte one's green {matte_g}",
        [r, g, b]
    );
    let differing = metal.chunks(4).zip(polished.chunks(4)).filter(|(a, b)| pixel_difference(a, b) > 30).count();
    assert!(differing > 200, "smooth and rough metal differ in only {differing} pixels");
    // Without a material, colouring by material is colouring by shape.
    let plain = cube_with(serde_json::json!({}));
    assert_eq!(
        render_with_materials(&mut offscreen, &plain, ColorScheme::Material),
        render_with_materials(&mut offscreen, &plain, ColorScheme::Shape)
    );
}

/// Renders `transforms` as instances of the primitive `slot` (0 cube, 1
/// cylinder, 2 sphere), framed as the examples are.
fn render_primitives(offscreen: &mut Offscreen, slot: usize, transforms: Vec<glam::Mat4>) -> Vec<u8> {
    let count = transforms.len();
    let info = vec![greeble::InstanceInfo { origin: 0, depth: 0, material: 0 }; count];
    let mut batches = vec![greeble::ShapeBatch::default(); greeble::Shape::PRIMITIVE_COUNT];
    batches[slot] = greeble::ShapeBatch::from_parts(transforms, info, (0..count as u32).collect()).unwrap();
    let instances = greeble::Instances::from_batches(batches);
    offscreen.set_meshes(&[]);
    offscreen.update(&instances).unwrap();
    let mut camera = OrbitCamera::new(glam::Vec3::ZERO, 35f32.to_radians(), 25f32.to_radians(), 1.0);
    camera.frame(&instances.bounds().unwrap(), WIDTH as f32 / HEIGHT as f32);
    offscreen.render(&camera, WIDTH, HEIGHT, &ViewStyle { grid: false, ..ViewStyle::default() }).unwrap()
}

/// Primitives are drawn with their back faces culled; a mirrored placement
/// (negative determinant) winds the other way on screen and is drawn by its
/// own pipeline. Each primitive is symmetric under x -> -x, so mirrored it
/// must look exactly as it does upright: its outside, never its inside.
#[test]
fn mirrored_primitives_show_their_outside_as_upright_ones_do() {
    let mut offscreen = Offscreen::new().expect("an adapter");
    let turn = |x: f32, angle: f32| {
        glam::Mat4::from_translation(glam::vec3(x, 0.0, 0.0))
            * glam::Mat4::from_rotation_y(angle)
            * glam::Mat4::from_rotation_x(0.4)
    };
    let mirror = glam::Mat4::from_scale(glam::vec3(-1.0, 1.0, 1.0));
    for slot in 0..greeble::Shape::PRIMITIVE_COUNT {
        let upright = vec![turn(-1.6, 0.5), turn(1.6, -0.3)];
        let drawn = render_primitives(&mut offscreen, slot, upright.clone());
        // All mirrored (one culled draw), then one of each (both draws).
        for mirrored in [vec![upright[0] * mirror, upright[1] * mirror], vec![upright[0], upright[1] * mirror]] {
            assert!(mirrored.iter().any(|m| m.determinant() < 0.0));
            let share = differing_share(&drawn, &render_primitives(&mut offscreen, slot, mirrored));
            assert!(share <= TOLERANCE, "primitive {slot}: {:.4} of the pixels differ from upright", share);
        }
        // Something was drawn where the first one stands.
        let lit = drawn.chunks(4).filter(|p| p[..3].iter().any(|&c| c > 60)).count();
        assert!(lit > 1000, "primitive {slot}: {lit} lit pixels");
    }
}

#[test]
fn pipelines_are_made_by_the_first_upload_that_needs_them() {
    use greeble::prelude::*;
    let mut offscreen = Offscreen::new().expect("an adapter");
    assert_eq!(offscreen.renderer().pipelines_made(), ["greeble grid"], "only the grid before any upload");
    // One upright cube: its pipeline, and not the mirrored, two-sided or outline ones.
    let cube = detail(Detail::root(Shape::Cube)).to_program().unwrap().evaluate(&EvalOptions::default());
    offscreen.upload(&cube.instances, 1).unwrap();
    assert_eq!(offscreen.renderer().pipelines_made(), ["greeble grid", "greeble instances, upright"]);
    // A mirrored cube (negative scale) adds the mirrored pipeline; an outline, the outline's.
    let mirrored = detail(Detail::root(Shape::Cube).scale(glam::Vec3::new(-1.0, 1.0, 1.0)))
        .to_program()
        .unwrap()
        .evaluate(&EvalOptions::default());
    offscreen.upload(&mirrored.instances, 2).unwrap();
    offscreen.highlight(&mirrored.instances, Some(mirrored.instances.batch(Shape::Cube).info()[0].origin));
    assert_eq!(
        offscreen.renderer().pipelines_made(),
        ["greeble grid", "greeble instances, upright", "greeble instances, mirrored", "greeble outline"]
    );
    // And they draw: the mirrored cube shows in the middle of the frame.
    let mut camera = OrbitCamera::new(glam::Vec3::ZERO, 35f32.to_radians(), 25f32.to_radians(), 1.0);
    camera.frame(&mirrored.instances.bounds().unwrap(), 1.0);
    let pixels = offscreen.render(&camera, 64, 64, &ViewStyle::default()).unwrap();
    let centre = ((32 * 64 + 32) * 4) as usize;
    assert!(pixels[centre..centre + 3].iter().any(|&c| c > 60), "{:?}", &pixels[centre..centre + 4]);
}

//! Details on the artist's meshes: every mesh selection on a known mesh,
//! placements lying on the surface with their up turned onto its normal,
//! the bounding-box rule for the paper's selections, and mesh selections
//! on the primitives (`docs/semantics.md`, "Meshes").

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a test: a failure is a bug to see, with its message")]

use std::sync::Arc;

use glam::{Vec3, vec3};
use greeble::prelude::*;
use greeble::{Facing, MeshAsset, MeshId, MeshSource, Placement};

/// A frustum of a box, off the origin and not unit-sized, so that the fit
/// matters: bottom 4 x 2 at y = 0, top 2 x 1 at y = 1.5 (planar sides), 12
/// triangles over 8 shared corners.
fn frustum() -> MeshAsset {
    let offset = vec3(5.0, 1.0, -3.0);
    let corner = |x: f32, y: f32, z: f32| (vec3(x, y, z) + offset).to_array();
    let positions = [
        corner(-2.0, 0.0, -1.0),
        corner(2.0, 0.0, -1.0),
        corner(2.0, 0.0, 1.0),
        corner(-2.0, 0.0, 1.0),
        corner(-1.0, 1.5, -0.5),
        corner(1.0, 1.5, -0.5),
        corner(1.0, 1.5, 0.5),
        corner(-1.0, 1.5, 0.5),
    ];
    // Counter-clockwise seen from outside.
    let quads = [[0, 1, 2, 3], [4, 7, 6, 5], [0, 4, 5, 1], [1, 5, 6, 2], [2, 6, 7, 3], [3, 7, 4, 0]];
    let indices: Vec<u32> = quads.iter().flat_map(|&[a, b, c, d]| [a, b, c, a, c, d]).collect();
    MeshAsset::new(MeshSource { positions: &positions, indices: &indices, normals: None, polygons: None }).unwrap()
}

const HULL: Shape = Shape::Mesh(MeshId(0));

/// The placements of `child` on one placement of the hull (at the origin, size 1).
fn on_hull(hull: &Arc<MeshAsset>, child: Selection) -> Vec<Placement> {
    let program = detail(Detail::root(HULL))
        .then(detail(Detail::new(Shape::Cube, child).size(0.05).up(Vec3::Y)))
        .to_program_with_meshes(vec![hull.clone()])
        .unwrap();
    let out = program.evaluate(&EvalOptions { seed: 3, ..EvalOptions::default() });
    let all: Vec<Placement> = out.instances.iter_canonical().collect();
    assert_eq!(all[0].shape, HULL);
    all.into_iter().filter(|p| p.depth == 1).collect()
}

/// The distance from `p` to the nearest triangle of `mesh`, and that triangle's normal.
fn nearest_triangle(mesh: &MeshAsset, p: Vec3) -> (f32, Vec3) {
    (0..mesh.triangle_count())
        .map(|t| {
            let [a, b, c] = mesh.triangle(t);
            let normal = (b - a).cross(c - a).normalize();
            (distance_to_triangle(p, [a, b, c]), normal)
        })
        .min_by(|x, y| x.0.total_cmp(&y.0))
        .unwrap()
}

/// Distance from a point to a triangle, by projecting onto the plane and
/// clamping to the edges.
fn distance_to_triangle(p: Vec3, [a, b, c]: [Vec3; 3]) -> f32 {
    let normal = (b - a).cross(c - a).normalize();
    let projected = p - normal * (p - a).dot(normal);
    let inside = [(a, b), (b, c), (c, a)].iter().all(|&(u, v)| (v - u).cross(projected - u).dot(normal) >= -1e-7);
    if inside {
        return (p - projected).length();
    }
    [(a, b), (b, c), (c, a)]
        .iter()
        .map(|&(u, v)| {
            let t = ((p - u).dot(v - u) / (v - u).length_squared()).clamp(0.0, 1.0);
            p.distance(u + (v - u) * t)
        })
        .fold(f32::INFINITY, f32::min)
}

/// Each placement's position and up (its Y axis; the child's `up` is +Y).
fn position_and_up(p: &Placement) -> (Vec3, Vec3) {
    (p.transform.w_axis.truncate(), p.transform.y_axis.truncate().normalize())
}

#[test]
fn faces_scatter_and_vertices_lie_on_the_surface_with_up_onto_its_normal() {
    let hull = Arc::new(frustum());
    for selection in [Selection::Faces { facing: None, min_area: 0.0 }, Selection::scatter(400)] {
        let placed = on_hull(&hull, selection);
        assert!(!placed.is_empty());
        for p in &placed {
            let (position, up) = position_and_up(p);
            let (distance, normal) = nearest_triangle(&hull, position);
            assert!(distance < 1e-4, "{selection:?}: {position} is {distance} off the surface");
            assert!(up.dot(normal) > 1.0 - 1e-4, "{selection:?}: up {up} is not the normal {normal}");
        }
    }
    for p in on_hull(&hull, Selection::Vertices { facing: None }) {
        let (position, up) = position_and_up(&p);
        assert!(nearest_triangle(&hull, position).0 < 1e-4);
        // A corner's normal points out of the hull's centre.
        assert!(up.dot(position) > 0.0, "{position} {up}");
    }
}

#[test]
fn the_frustum_has_six_faces_eight_vertices_and_twelve_feature_edges() {
    let hull = Arc::new(frustum());
    let faces = on_hull(&hull, Selection::Faces { facing: None, min_area: 0.0 });
    assert_eq!(faces.len(), 6);
    // The fit: largest half-extent 2 becomes 1; the frustum is 1.5 tall, so
    // it spans y in [-0.375, 0.375]; the top face's centre is on top.
    let top = faces.iter().map(position_and_up).find(|(_, up)| up.y > 0.999).unwrap();
    assert!(top.0.distance(vec3(0.0, 0.375, 0.0)) < 1e-5, "{}", top.0);
    assert_eq!(on_hull(&hull, Selection::Vertices { facing: None }).len(), 8);
    let feature = on_hull(&hull, Selection::Edges { min_angle: 0.5, along_edge: false });
    assert_eq!(feature.len(), 12, "the face diagonals are flat and left out");
    // Along the edge: up is the edge's direction, perpendicular to the faces' mean normal.
    let along = on_hull(&hull, Selection::Edges { min_angle: 0.5, along_edge: true });
    for (a, b) in feature.iter().zip(&along) {
        let ((pa, na), (pb, da)) = (position_and_up(a), position_and_up(b));
        assert!(pa.distance(pb) < 1e-6);
        assert!(na.dot(da).abs() < 1e-4, "the edge's direction is across its normal");
    }
}

#[test]
fn filters_keep_the_faces_that_face_the_way_asked_and_are_large_enough() {
    let hull = Arc::new(frustum());
    let up = Some(Facing { direction: Vec3::Y, max_angle: 10f32.to_radians() });
    let faces = on_hull(&hull, Selection::Faces { facing: up, min_area: 0.0 });
    assert_eq!(faces.len(), 1, "only the top looks up");
    // The long sides face 56 degrees from up, the short ones 72: 60 degrees
    // takes the top and the long sides, 75 all but the bottom.
    let facing = |degrees: f32| Some(Facing { direction: Vec3::Y, max_angle: degrees.to_radians() });
    assert_eq!(on_hull(&hull, Selection::Faces { facing: facing(60.0), min_area: 0.0 }).len(), 3);
    assert_eq!(on_hull(&hull, Selection::Faces { facing: facing(75.0), min_area: 0.0 }).len(), 5);
    // Areas in the unit frame (the fit halves lengths): bottom 2, long sides
    // 1.19 each, short sides 0.68, top 0.5.
    assert_eq!(on_hull(&hull, Selection::Faces { facing: None, min_area: 1.0 }).len(), 3);
    assert_eq!(on_hull(&hull, Selection::Faces { facing: None, min_area: 1.5 }).len(), 1);
    // Scatter facing up: every point on the top face.
    for p in on_hull(&hull, Selection::Scatter { n: 100, spacing: 0.0, facing: up }) {
        assert!((position_and_up(&p).0.y - 0.375).abs() < 1e-5);
    }
    // Spaced scatter: no two points closer than the spacing; the surface fills up before 5000.
    let spaced = on_hull(&hull, Selection::Scatter { n: 5000, spacing: 0.1, facing: None });
    assert!(spaced.len() > 100 && spaced.len() < 5000, "{}", spaced.len());
    for (i, a) in spaced.iter().enumerate() {
        for b in &spaced[i + 1..] {
            assert!(position_and_up(a).0.distance(position_and_up(b).0) >= 0.1 - 1e-6);
        }
    }
    // Seeded: the same document places the same points.
    assert_eq!(spaced, on_hull(&hull, Selection::Scatter { n: 5000, spacing: 0.1, facing: None }));
}

#[test]
fn the_papers_selections_act_on_a_meshs_bounding_box() {
    let hull = Arc::new(frustum());
    assert!(!Selection::face(Face::Up).suits(HULL), "the warning says it acts on the bounding box");
    let placed = on_hull(&hull, Selection::face(Face::Up));
    let (position, up) = position_and_up(&placed[0]);
    assert!(position.distance(vec3(0.0, 0.375, 0.0)) < 1e-6);
    assert!(up.distance(Vec3::Y) < 1e-6);
    // Onto the box's side at x = 1.
    let placed = on_hull(&hull, Selection::face(Face::Right));
    assert!(position_and_up(&placed[0]).0.distance(Vec3::X) < 1e-6);
}

#[test]
fn mesh_selections_on_a_primitive_act_on_its_mesh() {
    let program = detail(Detail::root(Shape::Cube))
        .then(detail(Detail::new(Shape::Sphere, Selection::Faces { facing: None, min_area: 0.0 }).size(0.1)))
        .to_program()
        .unwrap();
    let out = program.evaluate(&EvalOptions::default());
    let centres: Vec<Vec3> =
        out.instances.iter_canonical().filter(|p| p.depth == 1).map(|p| p.transform.w_axis.truncate()).collect();
    assert_eq!(centres.len(), 6, "a cube has six faces");
    for face in Face::ALL {
        assert!(centres.iter().any(|c| c.distance(face.normal()) < 1e-6), "{face:?}");
    }
    // Vertices of a cube: its eight corners.
    let program = detail(Detail::root(Shape::Cube))
        .then(detail(Detail::new(Shape::Sphere, Selection::Vertices { facing: None }).size(0.1)))
        .to_program()
        .unwrap();
    assert_eq!(program.evaluate(&EvalOptions::default()).instances.len(), 1 + 8);
}

#[test]
fn a_mesh_can_be_placed_as_a_kit_part_and_is_instanced() {
    let part = Arc::new(frustum());
    let program = detail(Detail::root(Shape::Cube))
        .then(detail(Detail::new(HULL, Selection::Grid { face: Face::Up, n: 3, m: 3 }).size(0.2)))
        .to_program_with_meshes(vec![part])
        .unwrap();
    let out = program.evaluate(&EvalOptions::default());
    assert_eq!(out.instances.batch(HULL).len(), 9);
    assert_eq!(out.instances.batch(Shape::Cube).len(), 1);
    // Placing a mesh the program lacks is refused when it is built.
    let missing = detail(Detail::root(Shape::Mesh(MeshId(1)))).to_program_with_meshes(vec![Arc::new(frustum())]);
    assert!(missing.unwrap_err().message.contains("mesh 1"));
}

#[test]
fn a_scatter_on_a_mesh_drawn_at_once_is_the_scatter_drawn_point_by_point() {
    let hull = frustum();
    let surface = greeble::Surface { shape: HULL, mesh: &hull };
    let selection = Selection::scatter(500);
    let mut at_once = Vec::new();
    selection.points_into(surface, &mut greeble::random::stream(3, 9), &mut at_once);
    let mut stream = greeble::random::stream(3, 9);
    let one_by_one: Vec<_> = (0..500).filter_map(|k| selection.point(k, surface, &mut stream)).collect();
    assert_eq!(at_once, one_by_one);
}

/// The batch sampler sorts its draws by where they land in the area table;
/// the points must be the one-by-one sampler's, in the draws' order.
#[test]
fn sampling_many_draws_at_once_gives_the_points_of_one_by_one() {
    let sphere = greeble::Mesh::primitive(Shape::Sphere, greeble::Tessellation { segments: 40, rings: 30 });
    let mesh = MeshAsset::new(MeshSource {
        positions: &sphere.positions,
        indices: &sphere.indices,
        normals: None,
        polygons: None,
    })
    .unwrap();
    let mut state = 7u32;
    let mut unit = || {
        state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        (state >> 8) as f32 / (1u32 << 24) as f32
    };
    let mut draws: Vec<[f32; 3]> = (0..5_000).map(|_| [unit(), unit(), unit()]).collect();
    draws.extend([[0.0; 3], [0.999_999_9, 0.5, 0.5]]);
    let mut many = vec![];
    mesh.sample_many(mesh.areas(), &draws, &mut many);
    let one_by_one: Vec<_> = draws.iter().map(|&u| mesh.sample(mesh.areas(), u).unwrap()).collect();
    assert_eq!(many, one_by_one);
}

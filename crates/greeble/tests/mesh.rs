//! The primitive meshes: inside their unit boxes, on their surfaces, unit
//! normals, outward counter-clockwise triangles, closed surfaces.

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a test: a failure is a bug to see, with its message")]

use glam::Vec3;
use greeble::{Mesh, Shape, Tessellation};
use std::collections::HashMap;

fn meshes() -> Vec<(Shape, Tessellation, Mesh)> {
    let mut out = Vec::new();
    for shape in Shape::PRIMITIVES {
        for t in [Tessellation::EXPORT, Tessellation { segments: 3, rings: 2 }, Tessellation { segments: 7, rings: 5 }]
        {
            out.push((shape, t, Mesh::primitive(shape, t)));
        }
    }
    out
}

#[test]
fn vertices_lie_on_the_primitive_with_unit_normals() {
    for (shape, _, mesh) in meshes() {
        assert_eq!(mesh.positions.len(), mesh.normals.len());
        for (p, n) in mesh.positions.iter().zip(&mesh.normals) {
            let (p, n) = (Vec3::from(*p), Vec3::from(*n));
            assert!((n.length() - 1.0).abs() < 1e-5, "{shape}: normal {n}");
            assert!(p.abs().max_element() <= 1.0 + 1e-6, "{shape}: {p}");
            match shape {
                Shape::Sphere => assert!((p.length() - 1.0).abs() < 1e-5 && n.abs_diff_eq(p, 1e-5)),
                Shape::Cube => assert!((p.abs().max_element() - 1.0).abs() < 1e-6 && p.dot(n) > 0.99),
                Shape::Cylinder => {
                    let r = p.x.hypot(p.z);
                    assert!((r - 1.0).abs() < 1e-5 || (p.y.abs() == 1.0 && r <= 1.0 + 1e-6), "{p}");
                }
                Shape::Mesh(_) => unreachable!("only primitives here"),
            }
        }
        assert!(mesh.indices.iter().all(|&i| (i as usize) < mesh.vertex_count()));
    }
}

#[test]
fn triangles_face_outward() {
    for (shape, t, mesh) in meshes() {
        for tri in mesh.indices.chunks(3) {
            let [a, b, c] = [tri[0], tri[1], tri[2]].map(|i| Vec3::from(mesh.positions[i as usize]));
            let face = (b - a).cross(c - a);
            assert!(face.length() > 1e-7, "{shape} {t:?}: degenerate triangle {tri:?}");
            let centroid = (a + b + c) / 3.0;
            let outward = match shape {
                Shape::Sphere => centroid,
                _ => Vec3::from(mesh.normals[tri[0] as usize]),
            };
            assert!(face.dot(outward) > 0.0, "{shape} {t:?}: triangle {tri:?} faces inward");
        }
    }
}

#[test]
fn surfaces_are_closed() {
    // Welding equal positions, every edge is shared by exactly two triangles.
    for (shape, t, mesh) in meshes() {
        let mut weld: HashMap<[u32; 3], u32> = HashMap::new();
        let ids: Vec<u32> = mesh
            .positions
            .iter()
            .map(|p| {
                let key = p.map(|v| ((v * 1e4).round() + 0.0).to_bits());
                let next = weld.len() as u32;
                *weld.entry(key).or_insert(next)
            })
            .collect();
        let mut edges: HashMap<(u32, u32), i32> = HashMap::new();
        for tri in mesh.indices.chunks(3) {
            for (x, y) in [(tri[0], tri[1]), (tri[1], tri[2]), (tri[2], tri[0])] {
                let (x, y) = (ids[x as usize], ids[y as usize]);
                // Directed: each edge appears once each way in a closed, consistent surface.
                *edges.entry((x, y)).or_default() += 1;
                *edges.entry((y, x)).or_default() -= 1;
            }
        }
        assert!(edges.values().all(|&v| v == 0), "{shape} {t:?} is open or inconsistently wound");
    }
    assert_eq!(Mesh::primitive(Shape::Cube, Tessellation::EXPORT).triangle_count(), 12);
}

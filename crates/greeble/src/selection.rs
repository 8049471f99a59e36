//! Point selections: where on its parent a detail is placed.
//!
//! A selection yields an ordered list of [`SurfacePoint`]s in the parent's
//! unit frame (before the parent's `size` is applied). The paper's
//! selections follow `../shared/detail-semantics.md` to the letter; the ones
//! Greeble adds (grid, row, scatter, and the mesh selections faces,
//! vertices and edges) are specified in `docs/semantics.md`.
//!
//! What a selection stands on is a [`Surface`]: the parent's shape and its
//! mesh (a primitive's own mesh, or the artist's). The paper's selections
//! are defined on the unit primitives; on a mesh they act on its bounding
//! box. The mesh selections act on any surface's mesh.

use glam::Vec3;
use rand_core::Rng;
use serde::{Deserialize, Serialize};
use std::f32::consts::{FRAC_PI_2, TAU};

use crate::Shape;
use crate::asset::MeshAsset;
use crate::random::unit;

/// The most points one selection may yield. Larger counts are refused when a
/// program is built, so that no single node can exhaust memory.
pub const MAX_SELECTION_POINTS: u64 = 1 << 20;

/// A point on a parent primitive: where a child stands and which way is out.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    /// In the parent's unit frame (the primitive's [-1, 1] box).
    pub location: Vec3,
    /// Unit outward direction at `location`.
    pub normal: Vec3,
}

/// Which way the normals of selected points may face: at most `max_angle`
/// radians from `direction` (in the parent's unit frame), e.g. only the
/// faces that look up.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Facing {
    pub direction: Vec3,
    pub max_angle: f32,
}

impl Facing {
    /// Whether a unit normal passes (a direction of zero length means +Y).
    pub fn accepts(&self, normal: Vec3) -> bool {
        normal.dot(self.direction.normalize_or(Vec3::Y)) >= self.max_angle.cos() - 1e-6
    }
}

/// The default `min_angle` of [`Selection::Edges`]: 30 degrees.
pub const DEFAULT_EDGE_ANGLE: f32 = std::f32::consts::PI / 6.0;

fn default_edge_angle() -> f32 {
    DEFAULT_EDGE_ANGLE
}

/// What a selection stands on: the parent's shape and its mesh.
#[derive(Clone, Copy, Debug)]
pub struct Surface<'a> {
    pub shape: Shape,
    pub mesh: &'a MeshAsset,
}

impl Surface<'static> {
    /// A primitive's surface (with the primitive's own mesh for mesh selections).
    pub fn primitive(shape: Shape) -> Surface<'static> {
        Surface { shape, mesh: MeshAsset::primitive(shape) }
    }
}

/// One of the six faces of the unit box, named as in the paper.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Face {
    /// +X
    Right,
    /// -X
    Left,
    /// +Y
    Up,
    /// -Y
    Down,
    /// +Z
    Front,
    /// -Z
    Back,
}

impl Face {
    /// Every face, in the order of the paper's `cube_faces(xyz)`.
    pub const ALL: [Face; 6] = [Face::Right, Face::Left, Face::Up, Face::Down, Face::Front, Face::Back];

    /// The face's centre, which is also its outward normal.
    pub const fn normal(self) -> Vec3 {
        match self {
            Face::Right => Vec3::X,
            Face::Left => Vec3::NEG_X,
            Face::Up => Vec3::Y,
            Face::Down => Vec3::NEG_Y,
            Face::Front => Vec3::Z,
            Face::Back => Vec3::NEG_Z,
        }
    }

    /// The face's two in-plane directions (u, v) used by [`Selection::Grid`]:
    /// right/left: (z, y); up/down: (x, z); front/back: (x, y).
    pub const fn tangents(self) -> (Vec3, Vec3) {
        match self {
            Face::Right | Face::Left => (Vec3::Z, Vec3::Y),
            Face::Up | Face::Down => (Vec3::X, Vec3::Z),
            Face::Front | Face::Back => (Vec3::X, Vec3::Y),
        }
    }

    /// The name used in documents (`face_right`, ...).
    pub const fn name(self) -> &'static str {
        match self {
            Face::Right => "face_right",
            Face::Left => "face_left",
            Face::Up => "face_up",
            Face::Down => "face_down",
            Face::Front => "face_front",
            Face::Back => "face_back",
        }
    }
}

/// A coordinate axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Axis {
    X,
    Y,
    Z,
}

impl Axis {
    /// The unit vector along the axis.
    pub const fn unit(self) -> Vec3 {
        match self {
            Axis::X => Vec3::X,
            Axis::Y => Vec3::Y,
            Axis::Z => Vec3::Z,
        }
    }
}

/// A set of axes for [`Selection::CubeFaces`], written like the paper's
/// `xAxis`, or as a string such as `"xz"` in documents.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub struct Axes {
    pub x: bool,
    pub y: bool,
    pub z: bool,
}

impl Axes {
    pub const X: Axes = Axes { x: true, y: false, z: false };
    pub const Y: Axes = Axes { x: false, y: true, z: false };
    pub const Z: Axes = Axes { x: false, y: false, z: true };
    pub const ALL: Axes = Axes { x: true, y: true, z: true };

    /// Parses a string of distinct letters from `xyz` (any order, e.g. `"zx"`).
    /// The empty string and repeated or other letters are refused.
    pub fn parse(text: &str) -> Option<Axes> {
        let mut axes = Axes::default();
        for c in text.chars() {
            let slot = match c {
                'x' | 'X' => &mut axes.x,
                'y' | 'Y' => &mut axes.y,
                'z' | 'Z' => &mut axes.z,
                _ => return None,
            };
            if *slot {
                return None;
            }
            *slot = true;
        }
        (axes != Axes::default()).then_some(axes)
    }

    /// The canonical string, letters in x, y, z order.
    pub fn to_letters(self) -> String {
        [(self.x, 'x'), (self.y, 'y'), (self.z, 'z')].into_iter().filter_map(|(on, c)| on.then_some(c)).collect()
    }

    /// The faces this set selects: for x, y, z in that order, + then -.
    pub fn faces(self) -> impl Iterator<Item = Face> {
        let pairs = [
            (self.x, [Face::Right, Face::Left]),
            (self.y, [Face::Up, Face::Down]),
            (self.z, [Face::Front, Face::Back]),
        ];
        pairs.into_iter().filter(|(on, _)| *on).flat_map(|(_, faces)| faces)
    }
}

impl std::ops::BitOr for Axes {
    type Output = Axes;
    fn bitor(self, rhs: Axes) -> Axes {
        Axes { x: self.x | rhs.x, y: self.y | rhs.y, z: self.z | rhs.z }
    }
}

/// Where on the parent a detail is placed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Selection {
    /// One point at the origin with normal +Y.
    Centre,
    /// The centre of one face of the unit box; the normal equals the location.
    Face { face: Face },
    /// For each axis in `axes` (x, y, z order), the + face then the - face.
    CubeFaces { axes: Axes },
    /// `n` points around the cylinder at height `h` (-1 bottom rim, 1 top).
    CylinderLoop { n: u32, h: f32 },
    /// `n` points around the sphere's Z axis at latitude `p` radians (0 = equator).
    SphereLoop { n: u32, p: f32 },
    /// Greeble: an `n` x `m` grid of cell centres on one face of the unit box.
    Grid { face: Face, n: u32, m: u32 },
    /// Greeble: `n` evenly spaced cell centres on the line through the centre
    /// along `axis`, each with normal +Y (like `centre`).
    Row { axis: Axis, n: u32 },
    /// Greeble: `n` points uniformly distributed by area over the parent's
    /// surface, drawn from the placement's seeded random stream; with a
    /// `spacing`, points closer than it to an earlier one are drawn again
    /// (Poisson-disk, so fewer may result), and with `facing` only the
    /// parts of the surface facing that way are drawn from.
    Scatter {
        n: u32,
        #[serde(default)]
        spacing: f32,
        #[serde(default)]
        facing: Option<Facing>,
    },
    /// Greeble: one point per face of the parent's mesh (the file's polygons,
    /// or its maximal sets of coplanar triangles) at the face's area
    /// centroid, with the face's normal; faces under `min_area` (in the unit
    /// frame) or not passing `facing` are left out.
    Faces {
        #[serde(default)]
        facing: Option<Facing>,
        #[serde(default)]
        min_area: f32,
    },
    /// Greeble: every welded vertex of the parent's mesh, with the
    /// area-weighted mean normal of its triangles.
    Vertices {
        #[serde(default)]
        facing: Option<Facing>,
    },
    /// Greeble: the midpoint of every edge of the parent's mesh whose faces
    /// meet at more than `min_angle` radians (borders always), with the mean
    /// of their normals; with `along_edge`, the edge's direction stands in
    /// for the normal, so that a detail's `up` follows the edge (pipes, trims).
    Edges {
        #[serde(default = "default_edge_angle")]
        min_angle: f32,
        #[serde(default)]
        along_edge: bool,
    },
}

impl Selection {
    /// `cylinder_loop(n, h)`.
    pub const fn cylinder_loop(n: u32, h: f32) -> Selection {
        Selection::CylinderLoop { n, h }
    }
    /// `sphere_loop(n, p)`, `p` in radians.
    pub const fn sphere_loop(n: u32, p: f32) -> Selection {
        Selection::SphereLoop { n, p }
    }
    /// `cube_faces(axes)`.
    pub const fn cube_faces(axes: Axes) -> Selection {
        Selection::CubeFaces { axes }
    }
    /// One face.
    pub const fn face(face: Face) -> Selection {
        Selection::Face { face }
    }

    /// Greeble's `scatter` of `n` points, with no spacing or facing filter.
    pub const fn scatter(n: u32) -> Selection {
        Selection::Scatter { n, spacing: 0.0, facing: None }
    }

    /// How many points the selection yields whatever it stands on (scatter:
    /// the number drawn, a bound when it has a spacing or a filter); `None`
    /// when the count depends on the parent's mesh.
    pub fn point_count(&self) -> Option<u64> {
        match *self {
            Selection::Centre | Selection::Face { .. } => Some(1),
            Selection::CubeFaces { axes } => Some(2 * (axes.x as u64 + axes.y as u64 + axes.z as u64)),
            Selection::CylinderLoop { n, .. } | Selection::SphereLoop { n, .. } => Some(n as u64),
            Selection::Row { n, .. } | Selection::Scatter { n, .. } => Some(n as u64),
            Selection::Grid { n, m, .. } => Some(n as u64 * m as u64),
            Selection::Faces { .. } | Selection::Vertices { .. } | Selection::Edges { .. } => None,
        }
    }

    /// Whether the points depend on the random stream (and so differ per placement).
    pub fn is_random(&self) -> bool {
        matches!(self, Selection::Scatter { .. })
    }

    /// Whether point `k` can be computed on its own with [`Selection::point`]
    /// (then exactly [`Selection::point_count`] points result): every
    /// selection but the mesh selections and a spaced or filtered scatter,
    /// which need their whole list ([`Selection::points_into`]).
    pub fn is_pointwise(&self) -> bool {
        match *self {
            Selection::Scatter { spacing, facing, .. } => spacing <= 0.0 && facing.is_none(),
            Selection::Faces { .. } | Selection::Vertices { .. } | Selection::Edges { .. } => false,
            _ => true,
        }
    }

    /// Whether this is one of the selections defined on meshes.
    pub fn is_mesh_selection(&self) -> bool {
        matches!(self, Selection::Faces { .. } | Selection::Vertices { .. } | Selection::Edges { .. })
    }

    /// The axis of the half turn used when a detail's `up` is opposite to a
    /// point's normal: +Y for `cylinder_loop`, +Z for everything else.
    pub fn half_turn_axis(&self) -> Vec3 {
        match self {
            Selection::CylinderLoop { .. } => Vec3::Y,
            _ => Vec3::Z,
        }
    }

    /// Whether the points lie on the surface of `parent` (the check the paper
    /// lacks). `centre` and `row` are interior points and suit every shape;
    /// scatter and the mesh selections act on any shape's surface; the
    /// paper's selections on a mesh act on its bounding box, which does not
    /// suit it (the warning says so).
    pub fn suits(&self, parent: Shape) -> bool {
        match (*self, parent) {
            (Selection::Centre | Selection::Row { .. } | Selection::Scatter { .. }, _) => true,
            (Selection::Faces { .. } | Selection::Vertices { .. } | Selection::Edges { .. }, _) => true,
            (_, Shape::Mesh(_)) => false,
            // A face centre is on the surface and has the right normal on all three primitives.
            (Selection::Face { .. } | Selection::CubeFaces { .. }, _) => true,
            (Selection::CylinderLoop { .. }, Shape::Cylinder) => true,
            (Selection::CylinderLoop { h, .. }, Shape::Sphere) => h == 0.0,
            (Selection::SphereLoop { .. }, Shape::Sphere) => true,
            (Selection::SphereLoop { p, .. }, Shape::Cylinder) => p == 0.0,
            (Selection::Grid { .. }, Shape::Cube) => true,
            // On a cap, a grid suits when its outermost cell centre lies inside the disk.
            (Selection::Grid { n, m, face }, Shape::Cylinder) => {
                let corner = |k: u32| 1.0 - 1.0 / k.max(1) as f64;
                n == 1 && m == 1
                    || matches!(face, Face::Up | Face::Down) && corner(n).powi(2) + corner(m).powi(2) <= 1.0
            }
            (Selection::Grid { n, m, .. }, Shape::Sphere) => n == 1 && m == 1,
            _ => false,
        }
    }

    /// Appends the selection's points on `surface` to `out`, drawing from
    /// `rng` only for random selections.
    pub fn points_into(&self, surface: Surface<'_>, rng: &mut impl Rng, out: &mut Vec<SurfacePoint>) {
        let mesh = surface.mesh;
        match *self {
            Selection::Faces { facing, min_area } => out.extend(
                mesh.faces()
                    .iter()
                    .filter(|f| f.area >= min_area && facing.is_none_or(|d| d.accepts(f.point.normal)))
                    .map(|f| f.point),
            ),
            Selection::Vertices { facing } => {
                out.extend(mesh.vertices().iter().filter(|v| facing.is_none_or(|d| d.accepts(v.normal))).copied());
            }
            Selection::Edges { min_angle, along_edge } => {
                out.extend(mesh.edges().iter().filter(|e| e.angle > min_angle).map(|e| SurfacePoint {
                    location: e.midpoint,
                    normal: if along_edge { e.direction } else { e.normal },
                }))
            }
            // A plain scatter on a mesh draws every point's numbers first, in
            // order (the same stream as one by one), then samples them in
            // one pass over the mesh's area table.
            Selection::Scatter { n, .. } if self.is_pointwise() && !surface.shape.is_primitive() => {
                let draws: Vec<[f32; 3]> = (0..n).map(|_| [unit(rng), unit(rng), unit(rng)]).collect();
                mesh.sample_many(mesh.areas(), &draws, out);
            }
            Selection::Scatter { n, spacing, facing } if !self.is_pointwise() => {
                // The whole surface's table is the asset's, built once; a facing filter's is built here.
                let filtered = facing.map(|f| mesh.area_table(Some(&f)));
                let table = filtered.as_ref().unwrap_or_else(|| mesh.areas());
                let draw = |rng: &mut _| mesh.sample(table, [unit(rng), unit(rng), unit(rng)]);
                if spacing > 0.0 {
                    poisson_disk(n, spacing, rng, draw, out);
                } else {
                    out.extend((0..n).map_while(|_| draw(rng)));
                }
            }
            _ => {
                let count = self.point_count().unwrap_or(0);
                out.reserve(count as usize);
                out.extend((0..count).filter_map(|k| self.point(k as u32, surface, rng)));
            }
        }
    }

    /// The selection's point `k` (of [`Selection::point_count`]) on
    /// `surface`, for [`Selection::is_pointwise`] selections (`None` for the
    /// others, and for scatter on a surface of no area). Deterministic
    /// selections compute it directly; a random one draws the next point
    /// from `rng`, so its points must be asked for in order.
    pub fn point(&self, k: u32, surface: Surface<'_>, rng: &mut impl Rng) -> Option<SurfacePoint> {
        let on_unit_primitive = match *self {
            Selection::Centre => SurfacePoint { location: Vec3::ZERO, normal: Vec3::Y },
            Selection::Face { face } => face_point(face),
            Selection::CubeFaces { axes } => face_point(axes.faces().nth(k as usize).unwrap_or(Face::Right)),
            Selection::CylinderLoop { n, h } => {
                let (sin, cos) = loop_angle(k, n).sin_cos();
                SurfacePoint { location: Vec3::new(cos, h, sin), normal: Vec3::new(cos, 0.0, sin) }
            }
            Selection::SphereLoop { n, p } => {
                let (sin_t, cos_t) = (p + FRAC_PI_2).sin_cos();
                let (sin_a, cos_a) = loop_angle(k, n).sin_cos();
                let location = Vec3::new(sin_t * cos_a, sin_t * sin_a, cos_t);
                SurfacePoint { location, normal: location }
            }
            Selection::Grid { face, n, m } => {
                let (u, v) = face.tangents();
                let normal = face.normal();
                let (i, j) = (k % n.max(1), k / n.max(1));
                SurfacePoint { location: normal + u * cell_centre(i, n) + v * cell_centre(j, m), normal }
            }
            Selection::Row { axis, n } => SurfacePoint { location: axis.unit() * cell_centre(k, n), normal: Vec3::Y },
            Selection::Scatter { .. } if self.is_pointwise() => {
                return match surface.shape {
                    Shape::Mesh(_) => surface.mesh.sample(surface.mesh.areas(), [unit(rng), unit(rng), unit(rng)]),
                    primitive => Some(scatter_point(primitive, rng)),
                };
            }
            _ => return None,
        };
        Some(match surface.shape {
            Shape::Mesh(_) => on_bounding_box(on_unit_primitive, surface.mesh.half_extents()),
            _ => on_unit_primitive,
        })
    }
}

/// A point of the unit primitives carried onto a mesh's bounding box (its
/// half-extents): the box stretches the location, and the normal as normals
/// transform (by the inverse).
fn on_bounding_box(point: SurfacePoint, half_extents: Vec3) -> SurfacePoint {
    let location = point.location * half_extents;
    let normal = (point.normal / half_extents.max(Vec3::splat(1e-6))).normalize_or(point.normal);
    SurfacePoint { location, normal }
}

/// At most this many draws of a spaced scatter, whatever it asks for.
const MAX_SPACED_DRAWS: u64 = 1 << 21;

/// Poisson-disk dart throwing: up to `n` points from `draw`, each at least
/// `spacing` from the ones before; gives up after 30 draws per point asked
/// for (the surface is full), so the work is bounded.
fn poisson_disk<R>(
    n: u32,
    spacing: f32,
    rng: &mut R,
    mut draw: impl FnMut(&mut R) -> Option<SurfacePoint>,
    out: &mut Vec<SurfacePoint>,
) {
    use std::collections::HashMap;
    let cell = |p: Vec3| (p / spacing).floor().as_ivec3();
    let mut grid: HashMap<glam::IVec3, Vec<Vec3>, std::hash::BuildHasherDefault<CellHasher>> = HashMap::default();
    let spacing_squared = spacing * spacing;
    let draws = (u64::from(n) * 30).min(MAX_SPACED_DRAWS);
    let mut placed = 0;
    for _ in 0..draws {
        if placed == n {
            break;
        }
        let Some(point) = draw(rng) else { return };
        let c = cell(point.location);
        let near = (-1..=1).flat_map(|x| (-1..=1).flat_map(move |y| (-1..=1).map(move |z| glam::IVec3::new(x, y, z))));
        let crowded = near
            .filter_map(|d| grid.get(&(c + d)))
            .flatten()
            .any(|q| q.distance_squared(point.location) < spacing_squared);
        if !crowded {
            grid.entry(c).or_default().push(point.location);
            out.push(point);
            placed += 1;
        }
    }
}

/// A fast hasher for grid cells (the keys are small integers the input
/// does not choose freely: points on the parent's unit surface), as rustc's
/// FxHasher: 27 lookups per drawn point made SipHash the dart thrower's cost.
#[derive(Default)]
struct CellHasher(u64);

impl std::hash::Hasher for CellHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        bytes.iter().for_each(|&b| self.write_u64(u64::from(b)));
    }
    fn write_i32(&mut self, word: i32) {
        self.write_u64(word as u32 as u64);
    }
    fn write_u64(&mut self, word: u64) {
        self.0 = (self.0.rotate_left(5) ^ word).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
}

fn face_point(face: Face) -> SurfacePoint {
    SurfacePoint { location: face.normal(), normal: face.normal() }
}

/// `2 pi k / n`, computed in f64 so that large loops keep their symmetry.
fn loop_angle(k: u32, n: u32) -> f32 {
    (std::f64::consts::TAU * k as f64 / n as f64) as f32
}

/// The centre of cell `i` of `n` equal cells spanning [-1, 1].
fn cell_centre(i: u32, n: u32) -> f32 {
    ((2 * i + 1) as f64 / n as f64 - 1.0) as f32
}

/// A point drawn uniformly by area over the surface of `shape`.
fn scatter_point(shape: Shape, rng: &mut impl Rng) -> SurfacePoint {
    match shape {
        Shape::Sphere => {
            let z = 2.0 * unit(rng) - 1.0;
            let (sin, cos) = (TAU * unit(rng)).sin_cos();
            let r = (1.0 - z * z).max(0.0).sqrt();
            let location = Vec3::new(r * cos, r * sin, z);
            SurfacePoint { location, normal: location }
        }
        Shape::Cylinder => {
            // Side area 4 pi, each cap pi: the side takes 2/3 of the samples.
            let pick = unit(rng) * 3.0;
            if pick < 2.0 {
                let (sin, cos) = (TAU * unit(rng)).sin_cos();
                let h = 2.0 * unit(rng) - 1.0;
                SurfacePoint { location: Vec3::new(cos, h, sin), normal: Vec3::new(cos, 0.0, sin) }
            } else {
                let y = if pick < 2.5 { 1.0 } else { -1.0 };
                let r = unit(rng).sqrt();
                let (sin, cos) = (TAU * unit(rng)).sin_cos();
                SurfacePoint { location: Vec3::new(r * cos, y, r * sin), normal: Vec3::new(0.0, y, 0.0) }
            }
        }
        // Meshes sample their own surface (see `Selection::point`); here a
        // mesh shape stands for its bounding box.
        Shape::Cube | Shape::Mesh(_) => {
            let face = Face::ALL[((unit(rng) * 6.0) as usize).min(5)];
            let (u, v) = face.tangents();
            let location = face.normal() + u * (2.0 * unit(rng) - 1.0) + v * (2.0 * unit(rng) - 1.0);
            SurfacePoint { location, normal: face.normal() }
        }
    }
}

//! Point selections: where on its parent a detail is placed.
//!
//! A selection yields an ordered list of [`SurfacePoint`]s in the parent's
//! unit frame (before the parent's `size` is applied). The paper's
//! selections follow `../shared/detail-semantics.md` to the letter; the ones
//! Greeble adds (grid, row, scatter) are specified in `docs/semantics.md`.

use glam::Vec3;
use rand_core::Rng;
use serde::{Deserialize, Serialize};
use std::f32::consts::{FRAC_PI_2, TAU};

use crate::Shape;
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
    /// Greeble: `n` points uniformly distributed over the parent primitive's
    /// surface, drawn from the placement's seeded random stream.
    Scatter { n: u32 },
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

    /// How many points the selection yields (for scatter, the number drawn).
    pub fn point_count(&self) -> u64 {
        match *self {
            Selection::Centre | Selection::Face { .. } => 1,
            Selection::CubeFaces { axes } => 2 * (axes.x as u64 + axes.y as u64 + axes.z as u64),
            Selection::CylinderLoop { n, .. } | Selection::SphereLoop { n, .. } => n as u64,
            Selection::Row { n, .. } | Selection::Scatter { n } => n as u64,
            Selection::Grid { n, m, .. } => n as u64 * m as u64,
        }
    }

    /// Whether the points depend on the random stream (and so differ per placement).
    pub fn is_random(&self) -> bool {
        matches!(self, Selection::Scatter { .. })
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
    /// lacks). `centre` and `row` are interior points and suit every shape.
    pub fn suits(&self, parent: Shape) -> bool {
        match (*self, parent) {
            (Selection::Centre | Selection::Row { .. } | Selection::Scatter { .. }, _) => true,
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

    /// Appends the selection's points on `parent` to `out`, drawing from
    /// `rng` only for random selections.
    pub fn points_into(&self, parent: Shape, rng: &mut impl Rng, out: &mut Vec<SurfacePoint>) {
        let count = self.point_count();
        out.reserve(count as usize);
        out.extend((0..count).map(|k| self.point(k as u32, parent, rng)));
    }

    /// The selection's point `k` (of [`Selection::point_count`]) on `parent`.
    /// Deterministic selections compute it directly; a random one draws the
    /// next point from `rng`, so its points must be asked for in order.
    pub fn point(&self, k: u32, parent: Shape, rng: &mut impl Rng) -> SurfacePoint {
        match *self {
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
            Selection::Scatter { .. } => scatter_point(parent, rng),
        }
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
        Shape::Cube => {
            let face = Face::ALL[((unit(rng) * 6.0) as usize).min(5)];
            let (u, v) = face.tangents();
            let location = face.normal() + u * (2.0 * unit(rng) - 1.0) + v * (2.0 * unit(rng) - 1.0);
            SurfacePoint { location, normal: face.normal() }
        }
    }
}

//! Meshes the artist brings (a hull, kit parts) as core data: their
//! geometry fitted to the unit frame, and the tables the mesh selections and
//! picking need, each computed once per asset on first use and kept (a
//! [`MeshAsset`] is shared behind an `Arc` by every program, evaluation and
//! document copy that uses it).
//!
//! Nothing here reads files: importers (`greeble-import`) turn glTF and OBJ
//! into a [`MeshSource`], documents store it (`greeble-graph`), and
//! [`MeshAsset::new`] checks and fits it.
//!
//! The fit is the primitives' convention (`docs/semantics.md`): the mesh's
//! bounding box is centred on the origin and scaled uniformly so that its
//! largest half-extent is 1, so `scale` and `size` mean the same for meshes
//! and primitives. [`Fit`] maps back to the file's own units.

use std::collections::HashMap;
use std::sync::OnceLock;

use glam::{Mat4, Vec3};

use crate::mesh::{Mesh, Tessellation};
use crate::selection::{Facing, SurfacePoint};
use crate::shape::Shape;

/// The most triangles one mesh may have.
pub const MAX_MESH_TRIANGLES: usize = 500_000;

/// Where the normals of a mesh without them are smoothed across an edge:
/// faces meeting at less than this angle (radians) share a normal.
const CREASE_ANGLE: f32 = 40.0 * std::f32::consts::PI / 180.0;

/// Triangles whose normals differ by less than this (radians), and whose
/// planes are this close (unit frame), count as coplanar: one face.
const COPLANAR_ANGLE: f32 = 1e-3;
const COPLANAR_DISTANCE: f32 = 1e-5;

/// Positions closer than this grid (unit frame) are one vertex for the
/// mesh's topology (welding split vertices back together).
const WELD_GRID: f32 = 1.0 / (1 << 20) as f32;

/// Geometry as a file gave it, in the file's own units.
#[derive(Clone, Copy, Debug)]
pub struct MeshSource<'a> {
    pub positions: &'a [[f32; 3]],
    /// Three per triangle, counter-clockwise seen from outside.
    pub indices: &'a [u32],
    /// One per position, when the file has them (computed otherwise).
    pub normals: Option<&'a [[f32; 3]]>,
    /// The file's polygons as runs of consecutive triangles (how many each
    /// has), when the format keeps them (OBJ); otherwise faces are the
    /// maximal edge-connected sets of coplanar triangles.
    pub polygons: Option<&'a [u32]>,
}

/// Why geometry cannot be a mesh.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MeshError {
    #[error("the mesh has no triangles")]
    Empty,
    #[error("{0} indices do not make whole triangles (three per triangle)")]
    NotTriangles(usize),
    #[error("triangle {triangle} refers to vertex {index}, but there are {vertices}")]
    IndexOutOfRange { triangle: usize, index: u32, vertices: usize },
    #[error("vertex {0} has a coordinate that is not a finite number")]
    NotFinite(usize),
    #[error("{count} triangles are more than the {max} a mesh may have")]
    TooManyTriangles { count: usize, max: usize },
    #[error("the mesh has no extent (all its vertices are at one point)")]
    NoExtent,
    #[error("{normals} normals for {positions} positions")]
    NormalsMismatch { normals: usize, positions: usize },
    #[error("the polygons cover {covered} triangles of {triangles}")]
    PolygonsMismatch { covered: u64, triangles: usize },
}

/// How the file's units map to the unit frame: `unit = (file - centre) / scale`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fit {
    pub centre: Vec3,
    /// The largest half-extent of the bounding box, in file units.
    pub scale: f32,
}

impl Fit {
    /// The matrix from the unit frame back to the file's units and position.
    pub fn to_file(&self) -> Mat4 {
        Mat4::from_translation(self.centre) * Mat4::from_scale(Vec3::splat(self.scale))
    }
}

/// One face of a mesh: where a `faces` selection places a child.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshFace {
    /// The area centroid (moved onto the face when the face is not convex),
    /// and the face's unit normal.
    pub point: SurfacePoint,
    pub area: f32,
}

/// One edge of a mesh (welded), for `edges` selections.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshEdge {
    pub midpoint: Vec3,
    /// Unit, from the edge's lower-numbered welded vertex to the other.
    pub direction: Vec3,
    /// The mean of the unit normals of the faces that meet at it.
    pub normal: Vec3,
    /// The angle between those normals (radians): 0 on a flat surface, π
    /// for a border or an edge where more than two triangles meet.
    pub angle: f32,
}

/// Cumulative triangle areas, for drawing points uniformly by area.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AreaTable {
    /// The triangles drawn from, each with the running total of the areas
    /// up to it; its corners are copied in beside the total, so that a draw
    /// touches one place in memory, not the index and vertex lists.
    entries: Vec<AreaEntry>,
    /// For each of `len` equal steps of the total, the first triangle whose
    /// running total passes the step's start: a draw starts its search there
    /// and is found within a step or two, not a binary search's dozen cache
    /// misses (the same triangle either way).
    guide: Vec<u32>,
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct AreaEntry {
    cumulative: f64,
    corners: [Vec3; 3],
    /// The triangle's unit normal (what a draw on it stands on).
    normal: Vec3,
}

impl AreaTable {
    /// The point of [`MeshAsset::sample`], on a table that is not empty.
    #[inline]
    fn draw(&self, u: [f32; 3]) -> SurfacePoint {
        // The first triangle whose running total passes the target (the
        // inverse of the cumulative area), searched from the guide's step:
        // the step starts at or before the target, so the result is exact.
        let target = f64::from(u[0]) * self.total();
        let last = self.entries.len() - 1;
        let step = ((f64::from(u[0]) * self.guide.len() as f64) as usize).min(self.guide.len() - 1);
        let mut k = self.guide[step] as usize;
        while k < last && self.entries[k].cumulative <= target {
            k += 1;
        }
        let AreaEntry { corners: [a, b, c], normal, .. } = self.entries[k];
        let s = u[1].sqrt();
        let location = a * (1.0 - s) + b * (s * (1.0 - u[2])) + c * (s * u[2]);
        SurfacePoint { location, normal }
    }

    pub fn total(&self) -> f64 {
        self.entries.last().map_or(0.0, |e| e.cumulative)
    }
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty() || self.total() <= 0.0
    }
}

/// Welded vertices: the mesh's connectivity, whatever its vertex splits.
#[derive(Debug)]
struct Topology {
    /// For every vertex of the mesh, its welded vertex.
    welded: Vec<u32>,
    positions: Vec<Vec3>,
}

/// A bounding volume hierarchy over the triangles, for exact picking.
#[derive(Debug, Default)]
pub(crate) struct Bvh {
    pub(crate) nodes: Vec<BvhNode>,
    /// Triangle indices, grouped by leaf.
    pub(crate) triangles: Vec<u32>,
}

#[derive(Clone, Copy, Debug)]
pub(crate) struct BvhNode {
    pub(crate) min: Vec3,
    pub(crate) max: Vec3,
    /// Leaves: the first triangle and how many; inner nodes: the left
    /// child (the right one is the next node) and 0.
    pub(crate) start: u32,
    pub(crate) count: u32,
}

/// A mesh fitted to the unit frame, with its selection and picking tables.
#[derive(Debug)]
pub struct MeshAsset {
    /// The geometry in the unit frame, with a normal per vertex: what is drawn.
    mesh: Mesh,
    fit: Fit,
    /// Of the fitted bounding box (its largest is 1).
    half_extents: Vec3,
    polygons: Option<Vec<u32>>,
    topology: OnceLock<Topology>,
    faces: OnceLock<Vec<MeshFace>>,
    vertices: OnceLock<Vec<SurfacePoint>>,
    edges: OnceLock<Vec<MeshEdge>>,
    areas: OnceLock<AreaTable>,
    bvh: OnceLock<Bvh>,
}

impl MeshAsset {
    /// Checks `source` and fits it to the unit frame. Normals the file lacks
    /// are computed (smooth across edges under 40°, creased above).
    pub fn new(source: MeshSource<'_>) -> Result<MeshAsset, MeshError> {
        let MeshSource { positions, indices, normals, polygons } = source;
        if indices.len() % 3 != 0 {
            return Err(MeshError::NotTriangles(indices.len()));
        }
        let triangles = indices.len() / 3;
        if triangles == 0 {
            return Err(MeshError::Empty);
        }
        if triangles > MAX_MESH_TRIANGLES {
            return Err(MeshError::TooManyTriangles { count: triangles, max: MAX_MESH_TRIANGLES });
        }
        if let Some((i, &index)) = indices.iter().enumerate().find(|(_, i)| **i as usize >= positions.len()) {
            return Err(MeshError::IndexOutOfRange { triangle: i / 3, index, vertices: positions.len() });
        }
        if let Some(v) = positions.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
            return Err(MeshError::NotFinite(v));
        }
        if let Some(normals) = normals
            && normals.len() != positions.len()
        {
            return Err(MeshError::NormalsMismatch { normals: normals.len(), positions: positions.len() });
        }
        if let Some(polygons) = polygons {
            let covered: u64 = polygons.iter().map(|&n| u64::from(n)).sum();
            if covered != triangles as u64 || polygons.contains(&0) {
                return Err(MeshError::PolygonsMismatch { covered, triangles });
            }
        }
        // The box of the vertices the triangles use (an unused vertex does not move the fit).
        let (mut min, mut max) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
        for &i in indices {
            let p = Vec3::from(positions[i as usize]);
            min = min.min(p);
            max = max.max(p);
        }
        let centre = (min + max) * 0.5;
        let scale = ((max - min) * 0.5).max_element();
        if !(scale > 0.0 && scale.is_finite()) {
            return Err(MeshError::NoExtent);
        }
        let fit = Fit { centre, scale };
        let unit: Vec<[f32; 3]> = positions.iter().map(|p| ((Vec3::from(*p) - centre) / scale).to_array()).collect();
        let half_extents = (max - min) * 0.5 / scale;
        let mut asset = MeshAsset {
            mesh: Mesh::default(),
            fit,
            half_extents,
            polygons: polygons.map(<[u32]>::to_vec),
            topology: OnceLock::new(),
            faces: OnceLock::new(),
            vertices: OnceLock::new(),
            edges: OnceLock::new(),
            areas: OnceLock::new(),
            bvh: OnceLock::new(),
        };
        asset.mesh = match normals {
            Some(normals) => Mesh {
                positions: unit,
                normals: normals.iter().map(|n| Vec3::from(*n).normalize_or(Vec3::Y).to_array()).collect(),
                indices: indices.to_vec(),
            },
            None => {
                asset.mesh = Mesh { positions: unit, normals: Vec::new(), indices: indices.to_vec() };
                let creased = creased_normals(&asset.mesh, asset.topology());
                // The creased mesh splits vertices: its topology is welded anew on first use.
                asset.topology = OnceLock::new();
                creased
            }
        };
        Ok(asset)
    }

    /// The mesh of a primitive as a mesh asset, so that mesh selections act
    /// on primitives (`faces` on a cube gives its six faces). Only for
    /// primitives: a [`Shape::Mesh`] gets the sphere's.
    pub fn primitive(shape: Shape) -> &'static MeshAsset {
        static PRIMITIVES: OnceLock<Vec<MeshAsset>> = OnceLock::new();
        let all = PRIMITIVES.get_or_init(|| {
            Shape::PRIMITIVES
                .into_iter()
                .filter_map(|shape| {
                    let mesh = Mesh::primitive(shape, Tessellation::EXPORT);
                    MeshAsset::new(MeshSource {
                        positions: &mesh.positions,
                        indices: &mesh.indices,
                        normals: Some(&mesh.normals),
                        polygons: None,
                    })
                    .ok()
                })
                .collect()
        });
        &all[shape.slot().min(all.len() - 1)]
    }

    /// The geometry in the unit frame.
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }
    pub fn fit(&self) -> Fit {
        self.fit
    }
    /// The fitted bounding box's half-extents (the largest is 1).
    pub fn half_extents(&self) -> Vec3 {
        self.half_extents
    }
    pub fn triangle_count(&self) -> usize {
        self.mesh.triangle_count()
    }

    /// The corners of triangle `t` in the unit frame.
    pub fn triangle(&self, t: usize) -> [Vec3; 3] {
        let i = &self.mesh.indices[3 * t..3 * t + 3];
        [0, 1, 2].map(|k| Vec3::from(self.mesh.positions[i[k] as usize]))
    }

    fn topology(&self) -> &Topology {
        self.topology.get_or_init(|| {
            let mut index: HashMap<[i32; 3], u32> = HashMap::with_capacity(self.mesh.positions.len());
            let mut positions = Vec::new();
            let welded = self
                .mesh
                .positions
                .iter()
                .map(|p| {
                    let key = p.map(|c| (c / WELD_GRID).round() as i32);
                    *index.entry(key).or_insert_with(|| {
                        positions.push(Vec3::from(*p));
                        (positions.len() - 1) as u32
                    })
                })
                .collect();
            Topology { welded, positions }
        })
    }

    /// The welded corners of triangle `t`.
    fn welded_triangle(&self, t: usize) -> [u32; 3] {
        let welded = &self.topology().welded;
        let i = &self.mesh.indices[3 * t..3 * t + 3];
        [0, 1, 2].map(|k| welded[i[k] as usize])
    }

    /// The faces: the file's polygons, or the maximal edge-connected sets of
    /// coplanar triangles; in the order of their first triangle. Faces of no
    /// area are left out.
    pub fn faces(&self) -> &[MeshFace] {
        self.faces.get_or_init(|| {
            let groups = match &self.polygons {
                Some(polygons) => polygon_groups(polygons),
                None => self.coplanar_groups(),
            };
            groups.iter().filter_map(|triangles| self.face_of(triangles)).collect()
        })
    }

    /// Sets of triangles that are coplanar and share edges.
    fn coplanar_groups(&self) -> Vec<Vec<u32>> {
        let count = self.triangle_count();
        let normals: Vec<(Vec3, f32)> = (0..count).map(|t| unit_normal_and_area(&self.triangle(t))).collect();
        let mut parent: Vec<u32> = (0..count as u32).collect();
        let cos_limit = COPLANAR_ANGLE.cos();
        for (_, tris) in self.edge_map() {
            let [a, b] = match tris.as_slice() {
                [a, b] => [*a as usize, *b as usize],
                _ => continue,
            };
            let ((na, area_a), (nb, area_b)) = (normals[a], normals[b]);
            if area_a <= 0.0 || area_b <= 0.0 || na.dot(nb) < cos_limit {
                continue;
            }
            let (pa, pb) = (self.triangle(a)[0], self.triangle(b)[0]);
            if na.dot(pb - pa).abs() > COPLANAR_DISTANCE {
                continue;
            }
            union(&mut parent, a as u32, b as u32);
        }
        // Groups in the order of their first triangle.
        let mut group_of: HashMap<u32, usize> = HashMap::new();
        let mut groups: Vec<Vec<u32>> = Vec::new();
        for t in 0..count as u32 {
            let root = find(&mut parent, t);
            let g = *group_of.entry(root).or_insert_with(|| {
                groups.push(Vec::new());
                groups.len() - 1
            });
            groups[g].push(t);
        }
        groups
    }

    /// A face from its triangles: area centroid, mean normal, area.
    fn face_of(&self, triangles: &[u32]) -> Option<MeshFace> {
        let (mut weighted, mut normal_sum, mut area) = (Vec3::ZERO, Vec3::ZERO, 0.0f32);
        for &t in triangles {
            let [a, b, c] = self.triangle(t as usize);
            let cross = (b - a).cross(c - a);
            let tri_area = cross.length() * 0.5;
            weighted += (a + b + c) / 3.0 * tri_area;
            normal_sum += cross;
            area += tri_area;
        }
        if area <= 0.0 || !area.is_finite() {
            return None;
        }
        let centroid = weighted / area;
        let normal = normal_sum.normalize_or(Vec3::Y);
        // A non-convex face's centroid can lie off it: take the nearest point on it.
        let location = triangles
            .iter()
            .map(|&t| closest_point_on_triangle(centroid, &self.triangle(t as usize)))
            .min_by(|p, q| p.distance_squared(centroid).total_cmp(&q.distance_squared(centroid)))
            .unwrap_or(centroid);
        Some(MeshFace { point: SurfacePoint { location, normal }, area })
    }

    /// Every welded edge with the triangles that have it, in the order of
    /// first appearance (triangle order; within one: ab, bc, ca).
    fn edge_map(&self) -> Vec<((u32, u32), Vec<u32>)> {
        let mut index: HashMap<(u32, u32), usize> = HashMap::with_capacity(self.triangle_count() * 3 / 2);
        let mut edges: Vec<((u32, u32), Vec<u32>)> = Vec::new();
        for t in 0..self.triangle_count() {
            let [a, b, c] = self.welded_triangle(t);
            for (p, q) in [(a, b), (b, c), (c, a)] {
                if p == q {
                    continue;
                }
                let key = (p.min(q), p.max(q));
                let slot = *index.entry(key).or_insert_with(|| {
                    edges.push((key, Vec::new()));
                    edges.len() - 1
                });
                edges[slot].1.push(t as u32);
            }
        }
        edges
    }

    /// The welded vertices, each with the area-weighted mean of its
    /// triangles' normals, in order of first appearance; vertices no
    /// triangle with area uses are left out.
    pub fn vertices(&self) -> &[SurfacePoint] {
        self.vertices.get_or_init(|| {
            let topology = self.topology();
            let mut sums = vec![Vec3::ZERO; topology.positions.len()];
            for t in 0..self.triangle_count() {
                let [a, b, c] = self.triangle(t);
                let cross = (b - a).cross(c - a);
                for w in self.welded_triangle(t) {
                    sums[w as usize] += cross;
                }
            }
            topology
                .positions
                .iter()
                .zip(&sums)
                .filter(|(_, sum)| sum.length_squared() > 0.0)
                .map(|(p, sum)| SurfacePoint { location: *p, normal: sum.normalize() })
                .collect()
        })
    }

    /// Every edge with its dihedral angle (see [`MeshEdge`]).
    pub fn edges(&self) -> &[MeshEdge] {
        self.edges.get_or_init(|| {
            let positions = &self.topology().positions;
            self.edge_map()
                .into_iter()
                .filter_map(|((p, q), tris)| {
                    let (a, b) = (positions[p as usize], positions[q as usize]);
                    let direction = (b - a).try_normalize()?;
                    let normals: Vec<Vec3> = tris
                        .iter()
                        .filter_map(|&t| {
                            let [x, y, z] = self.triangle(t as usize);
                            (y - x).cross(z - x).try_normalize()
                        })
                        .collect();
                    let first = *normals.first()?;
                    let (normal, angle) = match normals.as_slice() {
                        [n1, n2] if tris.len() == 2 => {
                            ((*n1 + *n2).try_normalize().unwrap_or(*n1), n1.dot(*n2).clamp(-1.0, 1.0).acos())
                        }
                        _ => {
                            let sum: Vec3 = normals.iter().copied().sum();
                            (sum.try_normalize().unwrap_or(first), std::f32::consts::PI)
                        }
                    };
                    Some(MeshEdge { midpoint: (a + b) * 0.5, direction, normal, angle })
                })
                .collect()
        })
    }

    /// Every triangle, for drawing points by area.
    pub fn areas(&self) -> &AreaTable {
        self.areas.get_or_init(|| self.area_table(None))
    }

    /// The triangles whose normal passes `facing` (all when `None`), with
    /// their running areas.
    pub fn area_table(&self, facing: Option<&Facing>) -> AreaTable {
        let mut table = AreaTable::default();
        let mut total = 0.0f64;
        for t in 0..self.triangle_count() {
            let corners = self.triangle(t);
            let (normal, area) = unit_normal_and_area(&corners);
            if area <= 0.0 || facing.is_some_and(|f| !f.accepts(normal)) {
                continue;
            }
            total += f64::from(area);
            let [a, b, c] = corners;
            // As `sample` has always computed it (a reciprocal, not the division above), so draws keep their bits.
            let normal = (b - a).cross(c - a).normalize_or(Vec3::Y);
            table.entries.push(AreaEntry { cumulative: total, corners: [a, b, c], normal });
        }
        let steps = table.entries.len();
        let mut k = 0;
        table.guide = (0..steps)
            .map(|j| {
                let start = j as f64 / steps as f64 * total;
                while k + 1 < steps && table.entries[k].cumulative <= start {
                    k += 1;
                }
                k as u32
            })
            .collect();
        table
    }

    /// A point drawn uniformly by area from `table`'s triangles, from three
    /// uniform numbers in [0, 1); the normal is the triangle's.
    pub fn sample(&self, table: &AreaTable, u: [f32; 3]) -> Option<SurfacePoint> {
        (!table.is_empty()).then(|| table.draw(u))
    }

    /// [`MeshAsset::sample`] for many draws at once, appended to `out` in
    /// the draws' order. The draws are visited in the order of the table
    /// (a counting sort by runs of guide steps), so the table is read front
    /// to back instead of once at random per draw: on a large mesh most of a
    /// draw's time was the wait for that read. The points come out in that
    /// order too, and are then gathered into the draws' order: the random
    /// reads of the gather overlap one another, where writing each point to
    /// its place at once stalled on every store. Same points as one by one.
    pub fn sample_many(&self, table: &AreaTable, draws: &[[f32; 3]], out: &mut Vec<SurfacePoint>) {
        if table.is_empty() || draws.is_empty() {
            return;
        }
        // Buckets of about `DRAW_BUCKET` guide steps: a bucket's triangles
        // (a few kilobytes) stay in cache while its draws are sampled, and
        // the few hundred write positions of the sort stay in cache too
        // (one bucket per step wrote all over memory).
        const DRAW_BUCKET: usize = 32;
        let buckets = table.guide.len().div_ceil(DRAW_BUCKET);
        let bucket_of = |u: f32| ((f64::from(u) * buckets as f64) as usize).min(buckets - 1);
        // Counting sort of the draws by bucket.
        let mut starts = vec![0u32; buckets + 1];
        for d in draws {
            starts[bucket_of(d[0]) + 1] += 1;
        }
        for i in 0..buckets {
            starts[i + 1] += starts[i];
        }
        // The draws in bucket order, and where each draw went.
        let mut sorted = vec![[0.0f32; 3]; draws.len()];
        let mut rank = vec![0u32; draws.len()];
        for (d, r) in draws.iter().zip(&mut rank) {
            let slot = &mut starts[bucket_of(d[0])];
            sorted[*slot as usize] = *d;
            *r = *slot;
            *slot += 1;
        }
        let points: Vec<SurfacePoint> = sorted.iter().map(|d| table.draw(*d)).collect();
        out.extend(rank.iter().map(|&r| points[r as usize]));
    }

    pub(crate) fn bvh(&self) -> &Bvh {
        self.bvh.get_or_init(|| Bvh::build(self))
    }
}

/// Runs of consecutive triangles, from their lengths.
fn polygon_groups(polygons: &[u32]) -> Vec<Vec<u32>> {
    let mut start = 0u32;
    polygons
        .iter()
        .map(|&n| {
            let group = (start..start + n).collect();
            start += n;
            group
        })
        .collect()
}

fn find(parent: &mut [u32], mut x: u32) -> u32 {
    while parent[x as usize] != x {
        parent[x as usize] = parent[parent[x as usize] as usize];
        x = parent[x as usize];
    }
    x
}

fn union(parent: &mut [u32], a: u32, b: u32) {
    let (ra, rb) = (find(parent, a), find(parent, b));
    if ra != rb {
        // The smaller root wins, so that groups do not depend on edge order.
        let (low, high) = (ra.min(rb), ra.max(rb));
        parent[high as usize] = low;
    }
}

fn unit_normal_and_area(&[a, b, c]: &[Vec3; 3]) -> (Vec3, f32) {
    let cross = (b - a).cross(c - a);
    let length = cross.length();
    if length > 0.0 && length.is_finite() { (cross / length, length * 0.5) } else { (Vec3::Y, 0.0) }
}

/// The point of triangle abc nearest to p (Ericson, Real-Time Collision Detection, 5.1.5).
fn closest_point_on_triangle(p: Vec3, &[a, b, c]: &[Vec3; 3]) -> Vec3 {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denominator = va + vb + vc;
    if denominator == 0.0 {
        return a;
    }
    a + ab * (vb / denominator) + ac * (vc / denominator)
}

/// Normals for a mesh without them: per triangle corner, the area-weighted
/// mean of the normals of the triangles around its (welded) vertex that
/// meet this one's at less than [`CREASE_ANGLE`]; corners that end up with
/// the same position and normal share a vertex.
fn creased_normals(mesh: &Mesh, topology: &Topology) -> Mesh {
    let triangles = mesh.triangle_count();
    let corner = |t: usize, k: usize| topology.welded[mesh.indices[3 * t + k] as usize];
    let crosses: Vec<Vec3> = (0..triangles)
        .map(|t| {
            let [a, b, c] = [0, 1, 2].map(|k| Vec3::from(mesh.positions[mesh.indices[3 * t + k] as usize]));
            (b - a).cross(c - a)
        })
        .collect();
    // The triangles around each welded vertex (compressed rows).
    let mut starts = vec![0u32; topology.positions.len() + 1];
    for t in 0..triangles {
        for k in 0..3 {
            starts[corner(t, k) as usize + 1] += 1;
        }
    }
    for v in 0..topology.positions.len() {
        starts[v + 1] += starts[v];
    }
    let mut fill = starts.clone();
    let mut around = vec![0u32; triangles * 3];
    for t in 0..triangles {
        for k in 0..3 {
            let v = corner(t, k) as usize;
            around[fill[v] as usize] = t as u32;
            fill[v] += 1;
        }
    }
    let cos_crease = CREASE_ANGLE.cos();
    let mut out = Mesh::default();
    let mut shared: HashMap<(u32, [i32; 3]), u32> = HashMap::new();
    for t in 0..triangles {
        let own = crosses[t].normalize_or(Vec3::Y);
        for k in 0..3 {
            let v = corner(t, k) as usize;
            let sum: Vec3 = around[starts[v] as usize..starts[v + 1] as usize]
                .iter()
                .map(|&other| crosses[other as usize])
                .filter(|cross| cross.normalize_or(Vec3::ZERO).dot(own) >= cos_crease)
                .sum();
            let normal = sum.normalize_or(own);
            let source = mesh.indices[3 * t + k];
            let key = (source, normal.to_array().map(|c| (c * 1e4).round() as i32));
            let index = *shared.entry(key).or_insert_with(|| {
                out.positions.push(mesh.positions[source as usize]);
                out.normals.push(normal.to_array());
                (out.positions.len() - 1) as u32
            });
            out.indices.push(index);
        }
    }
    out
}

impl Bvh {
    /// Leaves hold at most this many triangles.
    const LEAF: usize = 4;

    fn build(asset: &MeshAsset) -> Bvh {
        let count = asset.triangle_count();
        let bounds: Vec<(Vec3, Vec3, Vec3)> = (0..count)
            .map(|t| {
                let [a, b, c] = asset.triangle(t);
                (a.min(b).min(c), a.max(b).max(c), (a + b + c) / 3.0)
            })
            .collect();
        let mut bvh =
            Bvh { nodes: Vec::with_capacity(2 * count / Self::LEAF + 1), triangles: (0..count as u32).collect() };
        // Explicit stack of (node, first, end): no recursion on the input's shape.
        bvh.nodes.push(BvhNode { min: Vec3::ZERO, max: Vec3::ZERO, start: 0, count: 0 });
        let mut stack = vec![(0usize, 0usize, count)];
        while let Some((node, first, end)) = stack.pop() {
            let slice = &mut bvh.triangles[first..end];
            let (mut min, mut max) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
            let (mut cmin, mut cmax) = (min, max);
            for &t in slice.iter() {
                let (lo, hi, centre) = bounds[t as usize];
                min = min.min(lo);
                max = max.max(hi);
                cmin = cmin.min(centre);
                cmax = cmax.max(centre);
            }
            bvh.nodes[node].min = min;
            bvh.nodes[node].max = max;
            if slice.len() <= Self::LEAF {
                bvh.nodes[node].start = first as u32;
                bvh.nodes[node].count = slice.len() as u32;
                continue;
            }
            // Split at the median along the widest spread of centres.
            let spread = cmax - cmin;
            let axis = if spread.x >= spread.y && spread.x >= spread.z {
                0
            } else if spread.y >= spread.z {
                1
            } else {
                2
            };
            let middle = slice.len() / 2;
            slice.select_nth_unstable_by(middle, |a, b| {
                bounds[*a as usize].2[axis].total_cmp(&bounds[*b as usize].2[axis])
            });
            // The two children are adjacent: left at `start`, right at `start + 1`.
            let left = bvh.nodes.len();
            let empty = BvhNode { min: Vec3::ZERO, max: Vec3::ZERO, start: 0, count: 0 };
            bvh.nodes.extend([empty, empty]);
            stack.push((left, first, first + middle));
            stack.push((left + 1, first + middle, end));
            bvh.nodes[node].start = left as u32;
            bvh.nodes[node].count = 0;
        }
        bvh
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit cube written as 12 triangles of 8 shared corners (as a glTF file might).
    fn shared_cube(scale: f32, offset: Vec3) -> (Vec<[f32; 3]>, Vec<u32>) {
        let positions: Vec<[f32; 3]> = (0..8)
            .map(|i| {
                let p = Vec3::new((i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32) * 2.0 - 1.0;
                (p * scale + offset).to_array()
            })
            .collect();
        // Two counter-clockwise triangles per face (seen from outside).
        let quads = [[0, 4, 6, 2], [1, 3, 7, 5], [0, 1, 5, 4], [2, 6, 7, 3], [0, 2, 3, 1], [4, 5, 7, 6]];
        let indices = quads.iter().flat_map(|&[a, b, c, d]| [a, b, c, a, c, d]).collect();
        (positions, indices)
    }

    fn asset(positions: &[[f32; 3]], indices: &[u32]) -> MeshAsset {
        MeshAsset::new(MeshSource { positions, indices, normals: None, polygons: None }).unwrap()
    }

    #[test]
    fn a_mesh_is_fitted_to_the_unit_frame_and_the_fit_maps_back() {
        let (positions, indices) = shared_cube(3.0, Vec3::new(10.0, -2.0, 5.0));
        let cube = asset(&positions, &indices);
        assert_eq!(cube.fit(), Fit { centre: Vec3::new(10.0, -2.0, 5.0), scale: 3.0 });
        assert_eq!(cube.half_extents(), Vec3::ONE);
        // Every drawn vertex maps back onto a corner of the file's cube.
        for p in &cube.mesh().positions {
            let back = cube.fit().to_file().transform_point3(Vec3::from(*p));
            assert!(positions.iter().any(|q| back.distance(Vec3::from(*q)) < 1e-5), "{back}");
        }
        // A flat box keeps its proportions: the largest half-extent is 1.
        let flat: Vec<[f32; 3]> = positions.iter().map(|p| [p[0] * 2.0, p[1] * 0.5, p[2]]).collect();
        assert_eq!(asset(&flat, &indices).half_extents(), Vec3::new(1.0, 0.25, 0.5));
    }

    #[test]
    fn a_cube_of_twelve_triangles_has_six_faces_eight_vertices_and_twelve_feature_edges() {
        let (positions, indices) = shared_cube(1.0, Vec3::ZERO);
        let cube = asset(&positions, &indices);
        let faces = cube.faces();
        assert_eq!(faces.len(), 6);
        for face in faces {
            assert!((face.area - 4.0).abs() < 1e-5);
            assert!(face.point.location.distance(face.point.normal) < 1e-6, "centroid at the face centre: {face:?}");
        }
        assert_eq!(cube.vertices().len(), 8);
        for v in cube.vertices() {
            // Area-weighted: a corner's normal leans towards the face with more triangles there.
            assert!((v.normal.length() - 1.0).abs() < 1e-5 && v.normal.dot(v.location.normalize()) > 0.9, "{v:?}");
        }
        let edges = cube.edges();
        // 12 cube edges at 90 degrees, and the 6 face diagonals, flat.
        assert_eq!(edges.len(), 18);
        assert_eq!(edges.iter().filter(|e| (e.angle - std::f32::consts::FRAC_PI_2).abs() < 1e-5).count(), 12);
        assert_eq!(edges.iter().filter(|e| e.angle < 1e-5).count(), 6);
        // Without normals in the file, faces at 90 degrees are creased: 24 vertices to draw.
        assert_eq!(cube.mesh().vertex_count(), 24);
    }

    #[test]
    fn bad_geometry_is_refused_with_the_reason() {
        let (positions, indices) = shared_cube(1.0, Vec3::ZERO);
        let new = |positions: &[[f32; 3]], indices: &[u32]| {
            MeshAsset::new(MeshSource { positions, indices, normals: None, polygons: None }).unwrap_err()
        };
        assert_eq!(new(&positions, &indices[..4]), MeshError::NotTriangles(4));
        assert_eq!(new(&positions, &[]), MeshError::Empty);
        assert_eq!(new(&positions, &[0, 1, 8]), MeshError::IndexOutOfRange { triangle: 0, index: 8, vertices: 8 });
        let mut nan = positions.clone();
        nan[3][1] = f32::NAN;
        assert_eq!(new(&nan, &indices), MeshError::NotFinite(3));
        assert_eq!(new(&[[1.0, 2.0, 3.0]; 3], &[0, 1, 2]), MeshError::NoExtent);
        let polygons = MeshAsset::new(MeshSource {
            positions: &positions,
            indices: &indices,
            normals: None,
            polygons: Some(&[2, 2]),
        });
        assert_eq!(polygons.unwrap_err(), MeshError::PolygonsMismatch { covered: 4, triangles: 12 });
    }

    #[test]
    fn the_guided_draw_picks_the_triangle_the_cumulative_areas_say() {
        let sphere = MeshAsset::primitive(Shape::Sphere);
        let table = sphere.areas();
        let mut state = 1u32;
        for _ in 0..20_000 {
            state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            let u = (state >> 8) as f32 / (1u32 << 24) as f32;
            let target = f64::from(u) * table.total();
            let expected = table.entries.partition_point(|e| e.cumulative <= target).min(table.entries.len() - 1);
            let point = sphere.sample(table, [u, 0.25, 0.5]).unwrap();
            let [a, b, c] = table.entries[expected].corners;
            let s = 0.5f32;
            let on_expected = a * (1.0 - s) + b * (s * 0.5) + c * (s * 0.5);
            assert_eq!(point.location, on_expected, "u = {u}");
        }
    }

    #[test]
    fn the_primitives_faces_are_their_flat_parts() {
        assert_eq!(MeshAsset::primitive(Shape::Cube).faces().len(), 6);
        // 32 side quads and two caps.
        assert_eq!(MeshAsset::primitive(Shape::Cylinder).faces().len(), 34);
    }

    #[test]
    fn a_non_convex_face_places_its_point_on_itself() {
        // An L of three unit squares in the plane z = 0, as one polygon of six triangles.
        let positions: Vec<[f32; 3]> = [[0, 0], [1, 0], [2, 0], [0, 1], [1, 1], [2, 1], [0, 2], [1, 2]]
            .iter()
            .map(|&[x, y]| [x as f32, y as f32, 0.0])
            .collect();
        let indices = [0, 1, 4, 0, 4, 3, 1, 2, 5, 1, 5, 4, 3, 4, 7, 3, 7, 6];
        let l = MeshAsset::new(MeshSource {
            positions: &positions,
            indices: &indices,
            normals: None,
            polygons: Some(&[6]),
        })
        .unwrap();
        let face = l.faces()[0];
        let on_face = (0..l.triangle_count())
            .map(|t| closest_point_on_triangle(face.point.location, &l.triangle(t)).distance(face.point.location))
            .fold(f32::INFINITY, f32::min);
        assert!(on_face < 1e-6, "{face:?}");
        assert!(face.point.normal.distance(Vec3::Z) < 1e-6);
    }
}

//! The evaluator's output, laid out for the GPU.
//!
//! Instances are grouped per shape (one batch per [`Shape::slot`]: the
//! three primitives, then the program's meshes); within a shape, three parallel arrays
//! hold the mesh world matrices (column-major `Mat4`, 64 bytes each, ready to
//! upload as an instance vertex buffer), an [`InstanceInfo`] per instance
//! (origin node, depth and material, also uploadable), and each instance's position in
//! the canonical depth-first order, so that the paper's listing order can be
//! recovered without a second copy of the matrices.

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec3};

use crate::Shape;

/// Per-instance data besides the matrix, laid out for a GPU vertex buffer.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Pod, Zeroable)]
pub struct InstanceInfo {
    /// The `origin` of the program node that made the instance.
    pub origin: u32,
    /// 0 for details on the implicit root, +1 per level below.
    pub depth: u32,
    /// The material that made the instance: 0 when its step sets none,
    /// else `k` for the program's material `k - 1`
    /// ([`crate::Program::materials`]).
    pub material: u32,
}

/// All instances of one shape, in canonical order among themselves.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ShapeBatch {
    transforms: Vec<Mat4>,
    info: Vec<InstanceInfo>,
    sequence: Vec<u32>,
}

impl ShapeBatch {
    /// The mesh world matrices (world from the primitive's [-1, 1] box).
    pub fn transforms(&self) -> &[Mat4] {
        &self.transforms
    }
    /// The matrices as bytes, for a GPU upload.
    pub fn transform_bytes(&self) -> &[u8] {
        bytemuck::cast_slice(&self.transforms)
    }
    /// Origin and depth of each instance.
    pub fn info(&self) -> &[InstanceInfo] {
        &self.info
    }
    /// Each instance's index in the canonical order of the whole evaluation.
    pub fn sequence(&self) -> &[u32] {
        &self.sequence
    }
    pub fn len(&self) -> usize {
        self.transforms.len()
    }
    pub fn is_empty(&self) -> bool {
        self.transforms.is_empty()
    }

    /// A batch from its three lists (as an evaluation made them, e.g. in
    /// another thread or a web worker); `None` when their lengths differ.
    pub fn from_parts(transforms: Vec<Mat4>, info: Vec<InstanceInfo>, sequence: Vec<u32>) -> Option<ShapeBatch> {
        (transforms.len() == info.len() && info.len() == sequence.len()).then_some(ShapeBatch {
            transforms,
            info,
            sequence,
        })
    }

    #[inline]
    pub(crate) fn push(&mut self, transform: Mat4, info: InstanceInfo, sequence: u32) {
        self.transforms.push(transform);
        self.info.push(info);
        self.sequence.push(sequence);
    }

    /// Appends placements given as three parallel lists of one length, each
    /// list written in a loop of its own (the evaluator's leaves and
    /// replayed subtrees, a run of them at a time).
    #[inline]
    pub(crate) fn extend(
        &mut self,
        transforms: impl ExactSizeIterator<Item = Mat4>,
        info: impl ExactSizeIterator<Item = InstanceInfo>,
        sequence: impl ExactSizeIterator<Item = u32>,
    ) {
        debug_assert!(transforms.len() == info.len() && info.len() == sequence.len());
        self.transforms.extend(transforms);
        self.info.extend(info);
        self.sequence.extend(sequence);
    }

    pub(crate) fn reserve(&mut self, additional: usize) {
        self.transforms.reserve(additional);
        self.info.reserve(additional);
        self.sequence.reserve(additional);
    }

    fn clear(&mut self) {
        self.transforms.clear();
        self.info.clear();
        self.sequence.clear();
    }
}

/// One placement, as listed in canonical order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement {
    pub shape: Shape,
    pub depth: u32,
    pub origin: u32,
    /// As [`InstanceInfo::material`].
    pub material: u32,
    /// The mesh's world matrix.
    pub transform: Mat4,
}

/// An axis-aligned box in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    pub min: Vec3,
    pub max: Vec3,
}

impl Aabb {
    pub fn centre(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }
    pub fn extent(&self) -> Vec3 {
        self.max - self.min
    }
    fn union(self, other: Aabb) -> Aabb {
        Aabb { min: self.min.min(other.min), max: self.max.max(other.max) }
    }
    /// The box around the [-1, 1] cube under `m` (exact for cubes, a tight
    /// enclosure for cylinders, spheres and fitted meshes).
    pub fn of_unit_box(m: &Mat4) -> Aabb {
        let centre = m.w_axis.truncate();
        let half = m.x_axis.truncate().abs() + m.y_axis.truncate().abs() + m.z_axis.truncate().abs();
        Aabb { min: centre - half, max: centre + half }
    }
}

/// Every instance of an evaluation, grouped per shape.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Instances {
    /// Indexed by [`Shape::slot`]; shapes past the end have no instances.
    batches: Vec<ShapeBatch>,
}

/// The batch of a shape that has no instances.
static EMPTY_BATCH: ShapeBatch = ShapeBatch { transforms: Vec::new(), info: Vec::new(), sequence: Vec::new() };

impl Instances {
    pub fn new() -> Self {
        Self::default()
    }

    /// Instances from one batch per shape, in [`Shape::slot`] order (the
    /// three primitives, then mesh 0, 1, ...).
    pub fn from_batches(batches: Vec<ShapeBatch>) -> Self {
        Instances { batches }
    }

    /// The instances of one shape.
    pub fn batch(&self, shape: Shape) -> &ShapeBatch {
        self.batches.get(shape.slot()).unwrap_or(&EMPTY_BATCH)
    }

    /// Every shape's batch, in [`Shape::slot`] order; always the three
    /// primitives, then the meshes up to the last one with instances.
    pub fn batches(&self) -> impl Iterator<Item = (Shape, &ShapeBatch)> + '_ {
        let slots = self.batches.len().max(Shape::PRIMITIVE_COUNT);
        (0..slots).map(|slot| {
            let shape = Shape::from_slot(slot);
            (shape, self.batch(shape))
        })
    }

    /// How many instances there are of every shape together.
    pub fn len(&self) -> usize {
        self.batches.iter().map(ShapeBatch::len).sum()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Empties every batch, keeping the allocations for the next evaluation.
    pub fn clear(&mut self) {
        self.batches.iter_mut().for_each(ShapeBatch::clear);
    }

    pub(crate) fn batch_mut(&mut self, shape: Shape) -> &mut ShapeBatch {
        let slot = shape.slot();
        if self.batches.len() <= slot {
            self.batches.resize_with(slot + 1, ShapeBatch::default);
        }
        &mut self.batches[slot]
    }

    /// Every placement in the canonical depth-first order of
    /// `docs/semantics.md` (a merge of the per-shape batches by sequence).
    pub fn iter_canonical(&self) -> impl Iterator<Item = Placement> + '_ {
        let mut cursor = vec![0usize; self.batches.len()];
        std::iter::from_fn(move || {
            let slot = (0..self.batches.len())
                .filter(|&s| cursor[s] < self.batches[s].len())
                .min_by_key(|&s| self.batches[s].sequence[cursor[s]])?;
            let batch = &self.batches[slot];
            let i = cursor[slot];
            cursor[slot] += 1;
            Some(Placement {
                shape: Shape::from_slot(slot),
                depth: batch.info[i].depth,
                origin: batch.info[i].origin,
                material: batch.info[i].material,
                transform: batch.transforms[i],
            })
        })
    }

    /// The world-space box around every instance, or `None` when empty.
    pub fn bounds(&self) -> Option<Aabb> {
        self.batches.iter().flat_map(|b| b.transforms.iter()).map(Aabb::of_unit_box).reduce(Aabb::union)
    }

    /// How many instances there are at each depth (index = depth).
    pub fn count_by_depth(&self) -> Vec<usize> {
        let mut counts = Vec::new();
        for info in self.batches.iter().flat_map(|b| b.info.iter()) {
            let depth = info.depth as usize;
            if counts.len() <= depth {
                counts.resize(depth + 1, 0);
            }
            counts[depth] += 1;
        }
        counts
    }
}

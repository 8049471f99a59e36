//! glTF 2.0 export: GLB, or `.gltf` + `.bin`.
//!
//! The document model is `gltf-json`'s. Export is planned first (which
//! meshes, materials and instance groups there are, and the exact size of
//! every binary section), then written in one pass: the GLB header and JSON
//! chunk need the JSON's length up front, so placeholders are written and
//! overwritten once the JSON (which can be large: the `nodes` layout has a
//! node per placement) has streamed out, instead of holding it in memory.
//!
//! Placements whose matrix is not TRS (shear from non-uniform scale under
//! rotation) are never approximated: see [`crate::decompose`]. In the
//! `instanced` layout they are grouped by the rotation their mesh needs
//! first and instanced on a copy of the mesh turned by it; a placement that
//! fits no such group becomes a pair of nodes (TRS, then a rotation holding
//! the mesh). In the `nodes` layout every sheared placement is such a pair.

use std::collections::HashMap;
use std::io::{self, Seek, SeekFrom, Write};

use glam::{Mat4, Quat, Vec3};
use gltf_json as json;
use greeble::{Mesh, Shape, Tessellation};
use json::validation::{Checked::Valid, USize64};
use serde_json::{Value, json};

use crate::Scene;
use crate::decompose::{Decomposed, decompose, is_trs};

/// How placements are laid out in the file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Layout {
    /// One mesh per primitive, placements as EXT_mesh_gpu_instancing data.
    #[default]
    Instanced,
    /// One node per placement, grouped under a node per depth (like the
    /// paper's Maya output); readable without the extension.
    Nodes,
}

/// Which materials the meshes get.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Materials {
    /// The document's: each node's material over the mesh's own over the
    /// shape's default colour (one glTF material per shape and material).
    #[default]
    FromDocument,
    /// One material per shape, in the viewport's shape colours.
    PerShape,
    /// One material per depth level.
    PerDepth,
}

/// Export settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    pub layout: Layout,
    pub materials: Materials,
    pub tessellation: Tessellation,
}

impl Default for Options {
    fn default() -> Self {
        Options { layout: Layout::Instanced, materials: Materials::FromDocument, tessellation: Tessellation::EXPORT }
    }
}

/// What an export wrote.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Summary {
    pub placements: usize,
    /// Placements written as instancing data (TRS, on the primitive's mesh).
    pub instanced: usize,
    /// Placements written as instancing data on a turned copy of the mesh.
    pub instanced_sheared: usize,
    /// Placements written as nodes (all of them in the `nodes` layout).
    pub as_nodes: usize,
    pub json_bytes: u64,
    pub bin_bytes: u64,
}

/// The extension that carries instancing data.
pub const INSTANCING: &str = "EXT_mesh_gpu_instancing";

/// Writes a binary glTF (GLB) at `out`'s position. The JSON is written
/// once, straight through a buffer, and the two lengths the header needs
/// are written over their placeholders afterwards (hence `Seek`): counting
/// the JSON in a first pass doubled the time of a nodes export, and holding
/// it in memory would cost hundreds of megabytes for a million placements.
pub fn write_glb<W: Write + Seek>(scene: &Scene<'_>, options: &Options, mut out: W) -> io::Result<Summary> {
    let plan = Plan::new(scene, options);
    let root = plan.root(None);
    let start = out.stream_position()?;
    // The file's and the JSON chunk's lengths are zeros until the JSON is written.
    let mut buffered = io::BufWriter::with_capacity(1 << 20, &mut out);
    buffered.write_all(b"glTF")?;
    buffered.write_all(&2u32.to_le_bytes())?;
    buffered.write_all(&[0; 4])?;
    buffered.write_all(&[0; 4])?;
    buffered.write_all(b"JSON")?;
    let mut counter = Counter(0);
    plan.write_json(&root, &mut Tee(&mut buffered, &mut counter))?;
    let json_len = counter.0;
    let json_padded = json_len.div_ceil(4) * 4;
    let bin_padded = plan.bin_len.div_ceil(4) * 4;
    let total = 12 + 8 + json_padded + if plan.bin_len > 0 { 8 + bin_padded } else { 0 };
    let too_large = || io::Error::other("the export exceeds the 4 GiB limit of a GLB file; use the .gltf format");
    let total = u32::try_from(total).map_err(|_| too_large())?;
    let json_chunk = u32::try_from(json_padded).map_err(|_| too_large())?;
    buffered.write_all(&b"    "[..(json_padded - json_len) as usize])?;
    if plan.bin_len > 0 {
        buffered.write_all(&(bin_padded as u32).to_le_bytes())?;
        buffered.write_all(b"BIN\0")?;
        plan.write_bin(&mut buffered)?;
        buffered.write_all(&[0u8; 3][..(bin_padded - plan.bin_len) as usize])?;
    }
    buffered.flush()?;
    drop(buffered);
    let end = out.stream_position()?;
    out.seek(SeekFrom::Start(start + 8))?;
    out.write_all(&total.to_le_bytes())?;
    out.write_all(&json_chunk.to_le_bytes())?;
    out.seek(SeekFrom::Start(end))?;
    out.flush()?;
    Ok(plan.summary(json_len, plan.bin_len))
}

/// Writes a `.gltf` JSON file whose buffer is the file `bin_uri` (written to `bin`).
pub fn write_gltf(
    scene: &Scene<'_>,
    options: &Options,
    mut json_out: impl Write,
    mut bin: impl Write,
    bin_uri: &str,
) -> io::Result<Summary> {
    let plan = Plan::new(scene, options);
    let root = plan.root(Some(bin_uri));
    let mut counter = Counter(0);
    plan.write_json(&root, &mut Tee(&mut json_out, &mut counter))?;
    json_out.flush()?;
    plan.write_bin(&mut bin)?;
    bin.flush()?;
    Ok(plan.summary(counter.0, plan.bin_len))
}

/// Counts the bytes written through it.
struct Counter(u64);

impl Write for Counter {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.0 += buf.len() as u64;
        Ok(buf.len())
    }
    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}

struct Tee<'a, A, B>(&'a mut A, &'a mut B);

impl<A: Write, B: Write> Write for Tee<'_, A, B> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.0.write_all(buf)?;
        self.1.write_all(buf)?;
        Ok(buf.len())
    }
    fn flush(&mut self) -> io::Result<()> {
        self.0.flush()?;
        self.1.flush()
    }
}

/// The JSON document minus its nodes, with what the node writer needs.
struct Document {
    root: json::Root,
    /// (translation, rotation, scale) accessor indices per instance group.
    group_accessors: Vec<[u32; 3]>,
}

/// A mesh's vertex data: the primitive's, or a copy turned by a rotation.
struct Geometry {
    shape: Shape,
    pre_rotation: Option<Quat>,
    mesh: Mesh,
    /// Byte offsets of positions, normals and indices in the buffer.
    offsets: [u64; 3],
    wide_indices: bool,
}

impl Geometry {
    fn sizes(&self) -> [u64; 3] {
        let v = self.mesh.vertex_count() as u64;
        let index_size = if self.wide_indices { 4 } else { 2 };
        [12 * v, 12 * v, (index_size * self.mesh.indices.len() as u64).div_ceil(4) * 4]
    }
}

#[derive(Clone, Copy, PartialEq, Eq, Hash)]
enum MaterialKey {
    Shape(Shape),
    Depth(u32),
    /// A shape with a material slot of the program ([`greeble::InstanceInfo::material`]).
    Look(Shape, u32),
}

impl MaterialKey {
    /// What tells meshes and groups of this material apart in their names.
    fn suffix(self) -> String {
        match self {
            MaterialKey::Shape(_) | MaterialKey::Look(_, 0) => String::new(),
            MaterialKey::Depth(d) => format!(" depth {d}"),
            MaterialKey::Look(_, k) => format!(" material {k}"),
        }
    }
}

/// Instances placed by one EXT_mesh_gpu_instancing node.
struct InstanceGroup {
    shape: Shape,
    origin: u32,
    /// Groups never mix materials.
    material: MaterialKey,
    /// Index into `Plan::meshes`.
    mesh: usize,
    /// The turn baked into the group's mesh (none for TRS placements).
    pre_rotation: Option<Quat>,
    /// Indices into the shape's batch.
    members: Vec<u32>,
    /// Byte offset of the translations; rotations and scales follow.
    offset: u64,
}

/// Everything decided before writing.
struct Plan<'a> {
    scene: &'a Scene<'a>,
    options: Options,
    geometries: Vec<Geometry>,
    materials: Vec<MaterialKey>,
    /// (geometry, material) per glTF mesh.
    meshes: Vec<(usize, usize)>,
    groups: Vec<InstanceGroup>,
    /// Placements written as nodes, as (shape, index in batch), in canonical order.
    node_placements: Vec<(Shape, u32)>,
    /// Whether each entry of `node_placements` needs the two-node form.
    node_sheared: Vec<bool>,
    /// The glTF mesh of each entry of `node_placements`.
    node_meshes: Vec<u32>,
    /// `meshes` by (geometry, material): a million placements look theirs up.
    mesh_index: HashMap<(usize, MaterialKey), usize>,
    bin_len: u64,
}

/// At most this many turned mesh copies per instance group; beyond them
/// (placements whose shear takes many different turns) nodes are written.
const MAX_TURNED_MESHES_PER_GROUP: usize = 64;

/// Quantisation of a turn for grouping: about 0.03 degrees.
fn turn_key(q: Quat) -> [i32; 4] {
    let q = if q.w < 0.0 { -q } else { q };
    q.to_array().map(|v| (v * 4096.0).round() as i32)
}

/// The instancing TRS of a placement on a mesh turned by `pre_rotation`:
/// `m = trs * R(pre_rotation)`; `None` when that is not exact.
fn trs_on_turned_mesh(m: &Mat4, pre_rotation: Quat) -> Option<(Vec3, Quat, Vec3)> {
    let b = *m * Mat4::from_quat(pre_rotation.conjugate());
    let (scale, rotation, translation) = b.to_scale_rotation_translation();
    let back = Mat4::from_scale_rotation_translation(scale, rotation, translation) * Mat4::from_quat(pre_rotation);
    let tolerance = 2e-5 * m.to_cols_array().iter().fold(1.0f32, |a, v| a.max(v.abs()));
    back.abs_diff_eq(*m, tolerance).then_some((translation, rotation.normalize(), scale))
}

impl<'a> Plan<'a> {
    fn new(scene: &'a Scene<'a>, options: &Options) -> Plan<'a> {
        let mut plan = Plan {
            scene,
            options: *options,
            geometries: Vec::new(),
            materials: Vec::new(),
            meshes: Vec::new(),
            groups: Vec::new(),
            node_placements: Vec::new(),
            node_sheared: Vec::new(),
            node_meshes: Vec::new(),
            mesh_index: HashMap::new(),
            bin_len: 0,
        };
        match options.layout {
            Layout::Instanced => plan.plan_instanced(),
            Layout::Nodes => plan.plan_nodes(),
        }
        plan.lay_out_buffer();
        plan
    }

    fn material_key(&self, shape: Shape, info: &greeble::InstanceInfo) -> MaterialKey {
        match self.options.materials {
            Materials::FromDocument => MaterialKey::Look(shape, info.material),
            Materials::PerShape => MaterialKey::Shape(shape),
            Materials::PerDepth => MaterialKey::Depth(info.depth),
        }
    }

    fn geometry(&mut self, shape: Shape, pre_rotation: Option<Quat>) -> usize {
        let found = self
            .geometries
            .iter()
            .position(|g| g.shape == shape && g.pre_rotation.map(turn_key) == pre_rotation.map(turn_key));
        if let Some(i) = found {
            return i;
        }
        let mut mesh = self.scene.shape_mesh(shape, self.options.tessellation);
        if let Some(q) = pre_rotation {
            for p in mesh.positions.iter_mut().chain(mesh.normals.iter_mut()) {
                *p = (q * Vec3::from(*p)).to_array();
            }
        }
        let wide_indices = mesh.vertex_count() > u16::MAX as usize;
        self.geometries.push(Geometry { shape, pre_rotation, mesh, offsets: [0; 3], wide_indices });
        self.geometries.len() - 1
    }

    fn mesh(&mut self, geometry: usize, material_key: MaterialKey) -> usize {
        if let Some(&mesh) = self.mesh_index.get(&(geometry, material_key)) {
            return mesh;
        }
        let material = match self.materials.iter().position(|m| *m == material_key) {
            Some(i) => i,
            None => {
                self.materials.push(material_key);
                self.materials.len() - 1
            }
        };
        let mesh = match self.meshes.iter().position(|m| *m == (geometry, material)) {
            Some(i) => i,
            None => {
                self.meshes.push((geometry, material));
                self.meshes.len() - 1
            }
        };
        self.mesh_index.insert((geometry, material_key), mesh);
        mesh
    }

    fn plan_instanced(&mut self) {
        // (shape, origin, material, turn) -> group index
        type GroupKey = (Shape, u32, MaterialKey, Option<[i32; 4]>);
        let mut index: HashMap<GroupKey, usize> = HashMap::new();
        let mut turned_per_group: HashMap<(Shape, u32, MaterialKey), usize> = HashMap::new();
        let mut fallbacks: Vec<(u32, Shape, u32)> = Vec::new();
        for (shape, batch) in self.scene.instances.batches() {
            for (i, (m, info)) in batch.transforms().iter().zip(batch.info()).enumerate() {
                let material = self.material_key(shape, info);
                let turn = match decompose(m) {
                    Decomposed::Trs { .. } => None,
                    Decomposed::Sheared { pre_rotation, .. } => Some(pre_rotation),
                };
                let key = (shape, info.origin, material, turn.map(turn_key));
                let group = match index.get(&key) {
                    Some(&g) => Some(g),
                    None => {
                        let turned = turned_per_group.entry((shape, info.origin, material)).or_default();
                        if turn.is_some() && *turned >= MAX_TURNED_MESHES_PER_GROUP {
                            None
                        } else {
                            *turned += turn.is_some() as usize;
                            let geometry = self.geometry(shape, turn);
                            let mesh = self.mesh(geometry, material);
                            self.groups.push(InstanceGroup {
                                shape,
                                origin: info.origin,
                                material,
                                mesh,
                                pre_rotation: turn,
                                members: Vec::new(),
                                offset: 0,
                            });
                            index.insert(key, self.groups.len() - 1);
                            Some(self.groups.len() - 1)
                        }
                    }
                };
                // A member must reproduce its matrix on the group's (representative) turn.
                let exact = group.filter(|&g| match self.groups[g].pre_rotation {
                    None => true,
                    Some(q) => trs_on_turned_mesh(m, q).is_some(),
                });
                match exact {
                    Some(g) => self.groups[g].members.push(i as u32),
                    None => fallbacks.push((batch.sequence()[i], shape, i as u32)),
                }
            }
        }
        self.groups.retain(|g| !g.members.is_empty());
        fallbacks.sort_unstable();
        for (_, shape, i) in fallbacks {
            self.add_node_placement(shape, i);
        }
    }

    fn plan_nodes(&mut self) {
        let instances = self.scene.instances;
        let mut cursor = vec![0u32; instances.batches().count()];
        for p in instances.iter_canonical() {
            let i = cursor[p.shape.slot()];
            cursor[p.shape.slot()] += 1;
            self.add_node_placement(p.shape, i);
        }
    }

    fn add_node_placement(&mut self, shape: Shape, i: u32) {
        let batch = self.scene.instances.batch(shape);
        let sheared = !is_trs(&batch.transforms()[i as usize]);
        let material = self.material_key(shape, &batch.info()[i as usize]);
        let geometry = self.geometry(shape, None);
        let mesh = self.mesh(geometry, material);
        self.node_placements.push((shape, i));
        self.node_sheared.push(sheared);
        self.node_meshes.push(mesh as u32);
    }

    fn lay_out_buffer(&mut self) {
        let mut offset = 0u64;
        for g in &mut self.geometries {
            let sizes = g.sizes();
            for (slot, size) in g.offsets.iter_mut().zip(sizes) {
                *slot = offset;
                offset += size;
            }
        }
        for group in &mut self.groups {
            group.offset = offset;
            offset += 40 * group.members.len() as u64;
        }
        self.bin_len = offset;
    }

    fn summary(&self, json_bytes: u64, bin_bytes: u64) -> Summary {
        let (mut instanced, mut instanced_sheared) = (0, 0);
        for g in &self.groups {
            if g.pre_rotation.is_some() {
                instanced_sheared += g.members.len();
            } else {
                instanced += g.members.len();
            }
        }
        Summary {
            placements: self.scene.instances.len(),
            instanced,
            instanced_sheared,
            as_nodes: self.node_placements.len(),
            json_bytes,
            bin_bytes,
        }
    }

    /// The document without its nodes (those are streamed), and the
    /// (translation, rotation, scale) accessors of each instance group.
    fn root(&self, bin_uri: Option<&str>) -> Document {
        let mut root = json::Root {
            asset: json::Asset {
                generator: Some(format!("Greeble {}", env!("CARGO_PKG_VERSION"))),
                ..Default::default()
            },
            ..Default::default()
        };
        if self.bin_len > 0 {
            root.buffers.push(json::Buffer {
                byte_length: USize64(self.bin_len),
                name: Some("greeble".into()),
                uri: bin_uri.map(str::to_owned),
                extensions: None,
                extras: None,
            });
        }
        for key in &self.materials {
            let plain = |[r, g, b, _]: [f32; 4]| greeble::ResolvedMaterial::plain([r, g, b]);
            let (name, look) = match *key {
                MaterialKey::Shape(shape) => {
                    (format!("greeble {}", self.scene.shape_name(shape)), plain(greeble::palette::shape_colour(shape)))
                }
                MaterialKey::Depth(d) => (format!("greeble depth {d}"), plain(greeble::palette::depth_colour(d))),
                MaterialKey::Look(shape, 0) => {
                    (format!("greeble {}", self.scene.shape_name(shape)), self.scene.look(shape, 0))
                }
                MaterialKey::Look(shape, k) => {
                    (format!("greeble {} material {k}", self.scene.shape_name(shape)), self.scene.look(shape, k))
                }
            };
            let mut material = json::Material { name: Some(name), ..Default::default() };
            let [r, g, b] = look.color;
            material.pbr_metallic_roughness.base_color_factor = json::material::PbrBaseColorFactor([r, g, b, 1.0]);
            material.pbr_metallic_roughness.metallic_factor = json::material::StrengthFactor(look.metallic);
            material.pbr_metallic_roughness.roughness_factor = json::material::StrengthFactor(look.roughness);
            if look.emissive != [0.0; 3] {
                material.emissive_factor = json::material::EmissiveFactor(look.emissive);
            }
            root.materials.push(material);
        }
        let mut geometry_accessors = Vec::new();
        for g in &self.geometries {
            let [positions, normals, indices] = g.offsets;
            let v = g.mesh.vertex_count() as u64;
            let (min, max) = bounds(&g.mesh.positions);
            let pos = add_accessor(
                &mut root,
                positions,
                12 * v,
                Some(json::buffer::Target::ArrayBuffer),
                v,
                json::accessor::Type::Vec3,
                json::accessor::ComponentType::F32,
                Some((min, max)),
            );
            let nrm = add_accessor(
                &mut root,
                normals,
                12 * v,
                Some(json::buffer::Target::ArrayBuffer),
                v,
                json::accessor::Type::Vec3,
                json::accessor::ComponentType::F32,
                None,
            );
            let index_count = g.mesh.indices.len() as u64;
            let (component, size) = if g.wide_indices {
                (json::accessor::ComponentType::U32, 4)
            } else {
                (json::accessor::ComponentType::U16, 2)
            };
            let idx = add_accessor(
                &mut root,
                indices,
                size * index_count,
                Some(json::buffer::Target::ElementArrayBuffer),
                index_count,
                json::accessor::Type::Scalar,
                component,
                None,
            );
            geometry_accessors.push((pos, nrm, idx));
        }
        for &(geometry, material) in &self.meshes {
            let (pos, nrm, idx) = geometry_accessors[geometry];
            let g = &self.geometries[geometry];
            let shape = self.scene.shape_name(g.shape);
            let suffix = self.materials[material].suffix();
            let name = match g.pre_rotation {
                None => format!("{shape}{suffix}"),
                Some(_) => format!("{shape}{suffix} (turned {geometry})"),
            };
            let mut attributes = std::collections::BTreeMap::new();
            attributes.insert(Valid(json::mesh::Semantic::Positions), pos);
            attributes.insert(Valid(json::mesh::Semantic::Normals), nrm);
            root.meshes.push(json::Mesh {
                extensions: None,
                extras: None,
                name: Some(name),
                primitives: vec![json::mesh::Primitive {
                    attributes,
                    extensions: None,
                    extras: None,
                    indices: Some(idx),
                    material: Some(json::Index::new(material as u32)),
                    mode: Valid(json::mesh::Mode::Triangles),
                    targets: None,
                }],
                weights: None,
            });
        }
        let mut group_accessors = Vec::with_capacity(self.groups.len());
        for group in &self.groups {
            let n = group.members.len() as u64;
            let t = add_accessor(
                &mut root,
                group.offset,
                12 * n,
                None,
                n,
                json::accessor::Type::Vec3,
                json::accessor::ComponentType::F32,
                None,
            );
            let r = add_accessor(
                &mut root,
                group.offset + 12 * n,
                16 * n,
                None,
                n,
                json::accessor::Type::Vec4,
                json::accessor::ComponentType::F32,
                None,
            );
            let s = add_accessor(
                &mut root,
                group.offset + 28 * n,
                12 * n,
                None,
                n,
                json::accessor::Type::Vec3,
                json::accessor::ComponentType::F32,
                None,
            );
            group_accessors.push([t, r, s].map(|a| a.value() as u32));
        }
        if !self.groups.is_empty() {
            root.extensions_used.push(INSTANCING.into());
        }
        root.scenes.push(json::Scene {
            extensions: None,
            extras: None,
            name: Some(self.scene.name.to_owned()),
            nodes: vec![json::Index::new(0)],
        });
        root.scene = Some(json::Index::new(0));
        Document { root, group_accessors }
    }

    /// Writes the JSON document, streaming the nodes.
    fn write_json(&self, doc: &Document, w: &mut impl Write) -> io::Result<()> {
        let Value::Object(fields) = serde_json::to_value(&doc.root).map_err(io::Error::other)? else {
            unreachable!("a glTF root serialises to an object")
        };
        w.write_all(b"{")?;
        for (key, value) in fields.iter().filter(|(k, _)| k.as_str() != "nodes") {
            serde_json::to_writer(&mut *w, key).map_err(io::Error::other)?;
            w.write_all(b":")?;
            serde_json::to_writer(&mut *w, value).map_err(io::Error::other)?;
            w.write_all(b",")?;
        }
        w.write_all(b"\"nodes\":[")?;
        NodeWriter { plan: self, group_accessors: &doc.group_accessors, w, first: true }.write_all()?;
        w.write_all(b"]}")?;
        Ok(())
    }

    /// Writes the binary buffer, in the order `lay_out_buffer` planned.
    fn write_bin(&self, w: &mut impl Write) -> io::Result<()> {
        let mut w = io::BufWriter::with_capacity(1 << 16, w);
        for g in &self.geometries {
            w.write_all(bytemuck::cast_slice(&g.mesh.positions))?;
            w.write_all(bytemuck::cast_slice(&g.mesh.normals))?;
            if g.wide_indices {
                w.write_all(bytemuck::cast_slice(&g.mesh.indices))?;
            } else {
                for &i in &g.mesh.indices {
                    w.write_all(&(i as u16).to_le_bytes())?;
                }
                if g.mesh.indices.len() % 2 == 1 {
                    w.write_all(&[0, 0])?;
                }
            }
        }
        for group in &self.groups {
            let batch = self.scene.instances.batch(group.shape);
            let trs = |i: &u32| -> (Vec3, Quat, Vec3) {
                let m = &batch.transforms()[*i as usize];
                match group.pre_rotation {
                    // Planning put only exact TRS placements in a group without a turn, and
                    // only exact ones on a turned mesh; the fall-back keeps the translation.
                    None => match decompose(m) {
                        Decomposed::Trs { translation, rotation, scale } => (translation, rotation, scale),
                        Decomposed::Sheared { translation, .. } => (translation, Quat::IDENTITY, Vec3::ONE),
                    },
                    Some(q) => {
                        trs_on_turned_mesh(m, q).unwrap_or_else(|| (m.w_axis.truncate(), Quat::IDENTITY, Vec3::ONE))
                    }
                }
            };
            for i in &group.members {
                w.write_all(bytemuck::cast_slice(&trs(i).0.to_array()))?;
            }
            for i in &group.members {
                w.write_all(bytemuck::cast_slice(&trs(i).1.to_array()))?;
            }
            for i in &group.members {
                w.write_all(bytemuck::cast_slice(&trs(i).2.to_array()))?;
            }
        }
        w.flush()
    }
}

#[allow(clippy::too_many_arguments, reason = "an accessor has this many parts; a struct would only rename them")]
fn add_accessor(
    root: &mut json::Root,
    byte_offset: u64,
    byte_length: u64,
    target: Option<json::buffer::Target>,
    count: u64,
    type_: json::accessor::Type,
    component: json::accessor::ComponentType,
    min_max: Option<([f32; 3], [f32; 3])>,
) -> json::Index<json::Accessor> {
    let view = root.push(json::buffer::View {
        buffer: json::Index::new(0),
        byte_length: USize64(byte_length),
        byte_offset: Some(USize64(byte_offset)),
        byte_stride: None,
        name: None,
        target: target.map(Valid),
        extensions: None,
        extras: None,
    });
    root.push(json::Accessor {
        buffer_view: Some(view),
        byte_offset: None,
        count: USize64(count),
        component_type: Valid(json::accessor::GenericComponentType(component)),
        extensions: None,
        extras: None,
        type_: Valid(type_),
        min: min_max.map(|(min, _)| json!(min)),
        max: min_max.map(|(_, max)| json!(max)),
        name: None,
        normalized: false,
        sparse: None,
    })
}

fn bounds(points: &[[f32; 3]]) -> ([f32; 3], [f32; 3]) {
    let mut min = [f32::MAX; 3];
    let mut max = [f32::MIN; 3];
    for p in points {
        for k in 0..3 {
            min[k] = min[k].min(p[k]);
            max[k] = max[k].max(p[k]);
        }
    }
    (min, max)
}

/// Streams the node array. Node 0 is the scene's root; in the instanced
/// layout one node per instance group follows, then the node placements; in
/// the nodes layout one node per depth follows, then the placements. A
/// sheared node placement is two nodes: its TRS, then the turn holding the mesh.
struct NodeWriter<'p, 'a, W> {
    plan: &'p Plan<'a>,
    group_accessors: &'p [[u32; 3]],
    w: &'p mut W,
    first: bool,
}

impl<W: Write> NodeWriter<'_, '_, W> {
    fn node(&mut self, node: &json::Node) -> io::Result<()> {
        if !self.first {
            self.w.write_all(b",")?;
        }
        self.first = false;
        serde_json::to_writer(&mut *self.w, node).map_err(io::Error::other)
    }

    fn write_all(mut self) -> io::Result<()> {
        let plan = self.plan;
        let scene = plan.scene;
        let depth_groups: Vec<u32> = match plan.options.layout {
            Layout::Instanced => Vec::new(),
            Layout::Nodes => {
                let mut depths: Vec<u32> = plan
                    .node_placements
                    .iter()
                    .map(|&(s, i)| scene.instances.batch(s).info()[i as usize].depth)
                    .collect();
                depths.sort_unstable();
                depths.dedup();
                depths
            }
        };
        // Indices: root, instance groups or depth groups, then placements.
        let header = 1 + plan.groups.len() + depth_groups.len();
        let placement_index: Vec<u32> = {
            let mut next = header as u32;
            plan.node_sheared
                .iter()
                .map(|&sheared| {
                    let here = next;
                    next += 1 + sheared as u32;
                    here
                })
                .collect()
        };
        let root_children: Vec<u32> = match plan.options.layout {
            // Placements that could not be instanced hang directly under the root.
            Layout::Instanced => (1..header as u32).chain(placement_index.iter().copied()).collect(),
            Layout::Nodes => (1..header as u32).collect(),
        };
        let mut root = named_node(format!("greeble: {}", scene.name));
        if scene.frame != Mat4::IDENTITY {
            // A fit is a uniform scale and a translation: always exact as TRS.
            let (scale, rotation, translation) = scene.frame.to_scale_rotation_translation();
            set_trs(&mut root, translation, rotation, scale);
        }
        root.children = Some(root_children.into_iter().map(json::Index::new).collect());
        self.node(&root)?;
        for (g, group) in plan.groups.iter().enumerate() {
            let mut name = format!("{}{}", scene.origin_label(group.origin), group.material.suffix());
            if group.pre_rotation.is_some() {
                name.push_str(&format!(" (sheared {g})"));
            }
            let mut node = named_node(name);
            node.mesh = Some(json::Index::new(group.mesh as u32));
            let [t, r, s] = self.group_accessors[g];
            let mut others = serde_json::Map::new();
            others.insert(INSTANCING.into(), json!({ "attributes": { "TRANSLATION": t, "ROTATION": r, "SCALE": s } }));
            node.extensions = Some(json::extensions::scene::Node { others });
            node.extras = extras(json!({
                "greeble_node": scene.origin_id(group.origin),
                "shape": scene.shape_name(group.shape),
                "instances": group.members.len()
            }));
            self.node(&node)?;
        }
        for &depth in &depth_groups {
            let mut node = named_node(format!("depth {depth}"));
            let children = plan
                .node_placements
                .iter()
                .zip(&placement_index)
                .filter(|((s, i), _)| scene.instances.batch(*s).info()[*i as usize].depth == depth)
                .map(|(_, &index)| json::Index::new(index))
                .collect();
            node.children = Some(children);
            self.node(&node)?;
        }
        // The placements, written by hand: there may be a million, and a
        // `json::Node` each (with its name, `json!` extras and raw value)
        // cost several allocations apiece. Each is assembled in `line` and
        // written at once: `write!` through the writer made a dozen small
        // writes per node, a quarter of the export's time.
        let mut names = PlacementNames::new(scene);
        let mut line = JsonLine::default();
        for (k, (&(shape, i), &index)) in plan.node_placements.iter().zip(&placement_index).enumerate() {
            let batch = scene.instances.batch(shape);
            let info = batch.info()[i as usize];
            let sequence = batch.sequence()[i as usize];
            let mesh = plan.node_meshes[k];
            let (label, id, shape_name) = names.of(info.origin, shape);
            line.0.clear();
            if !self.first {
                line.raw(",");
            }
            self.first = false;
            line.raw(r#"{"name":""#).raw(label).raw(" #").uint(sequence);
            line.raw(r#"","extras":{"greeble_node":""#).raw(id).raw(r#"","shape":""#).raw(shape_name);
            line.raw(r#"","depth":"#).uint(info.depth).raw(r#","index":"#).uint(sequence).raw("}");
            match decompose(&batch.transforms()[i as usize]) {
                Decomposed::Trs { translation, rotation, scale } => {
                    line.trs(translation, rotation, scale);
                }
                Decomposed::Sheared { translation, rotation, scale, pre_rotation } => {
                    debug_assert!(plan.node_sheared[k]);
                    line.trs(translation, rotation, scale);
                    line.raw(r#","children":["#).uint(index + 1).raw(r#"]},{"name":""#).raw(label).raw(" #");
                    line.uint(sequence).raw(r#" mesh""#);
                    line.trs(Vec3::ZERO, pre_rotation, Vec3::ONE);
                }
            }
            line.raw(r#","mesh":"#).uint(mesh).raw("}");
            self.w.write_all(&line.0)?;
        }
        Ok(())
    }
}

/// One placement's JSON, built by appending: the text serde_json would
/// write for the same values, without its per-value machinery.
#[derive(Default)]
struct JsonLine(Vec<u8>);

impl JsonLine {
    /// Text already valid in place (punctuation, or an escaped string's inside).
    fn raw(&mut self, text: &str) -> &mut Self {
        self.0.extend_from_slice(text.as_bytes());
        self
    }

    fn uint(&mut self, value: u32) -> &mut Self {
        self.raw(itoa::Buffer::new().format(value))
    }

    /// A number as serde_json writes an `f32` (shortest round-trip digits;
    /// `null` for what JSON cannot hold).
    fn float(&mut self, value: f32) -> &mut Self {
        if value.is_finite() { self.raw(zmij::Buffer::new().format_finite(value)) } else { self.raw("null") }
    }

    /// A node's TRS fields, each left out when it is the identity's (as [`set_trs`]).
    fn trs(&mut self, translation: Vec3, rotation: Quat, scale: Vec3) {
        let mut field = |name: &str, values: &[f32]| {
            self.raw(",\"").raw(name).raw("\":[");
            for (n, &v) in values.iter().enumerate() {
                if n > 0 {
                    self.raw(",");
                }
                self.float(v);
            }
            self.raw("]");
        };
        if translation != Vec3::ZERO {
            field("translation", &translation.to_array());
        }
        if rotation != Quat::IDENTITY {
            field("rotation", &rotation.to_array());
        }
        if scale != Vec3::ONE {
            field("scale", &scale.to_array());
        }
    }
}

/// Each origin's label and id and each shape's name as the inside of a JSON
/// string, escaped once and kept (by origin and shape slot) for the
/// placements that share it.
struct PlacementNames<'s> {
    scene: &'s Scene<'s>,
    labels: Vec<Option<String>>,
    ids: Vec<Option<String>>,
    shapes: Vec<Option<String>>,
}

impl<'s> PlacementNames<'s> {
    fn new(scene: &'s Scene<'s>) -> Self {
        PlacementNames { scene, labels: Vec::new(), ids: Vec::new(), shapes: Vec::new() }
    }

    /// The label and id of `origin`'s node, and the name of `shape`.
    fn of(&mut self, origin: u32, shape: Shape) -> (&str, &str, &str) {
        let scene = self.scene;
        let label = cached(&mut self.labels, origin as usize, || scene.origin_label(origin));
        let id = cached(&mut self.ids, origin as usize, || scene.origin_id(origin));
        let shape = cached(&mut self.shapes, shape.slot(), || scene.shape_name(shape));
        (label, id, shape)
    }
}

/// The escaped `name()` kept at `slot` of `names`, made on first use.
fn cached<'n, 'a>(
    names: &'n mut Vec<Option<String>>,
    slot: usize,
    name: impl FnOnce() -> std::borrow::Cow<'a, str>,
) -> &'n str {
    if names.len() <= slot {
        names.resize(slot + 1, None);
    }
    names[slot].get_or_insert_with(|| json_string_inside(&name()))
}

/// `text` escaped as JSON, without the quotes around it.
fn json_string_inside(text: &str) -> String {
    let quoted = serde_json::to_string(text).unwrap_or_else(|_| "\"\"".to_owned());
    quoted[1..quoted.len() - 1].to_owned()
}

fn named_node(name: String) -> json::Node {
    json::Node { name: Some(name), ..Default::default() }
}

fn set_trs(node: &mut json::Node, translation: Vec3, rotation: Quat, scale: Vec3) {
    if translation != Vec3::ZERO {
        node.translation = Some(translation.to_array());
    }
    if rotation != Quat::IDENTITY {
        node.rotation = Some(json::scene::UnitQuaternion(rotation.to_array()));
    }
    if scale != Vec3::ONE {
        node.scale = Some(scale.to_array());
    }
}

fn extras(value: Value) -> json::Extras {
    // A JSON value always writes as JSON; a failure would only lose the extras.
    serde_json::value::to_raw_value(&value).ok()
}

//! glTF 2.0: the meshes of the default scene (or the first scene), with the
//! node transforms applied, one [`ImportedMesh`] per node that has a mesh.
//!
//! Buffers are the GLB's binary chunk or data URIs; a buffer in another
//! file is refused (a dropped file cannot reach its neighbours). Every
//! accessor is read through the `gltf` crate's reader, which refuses views
//! outside their buffer; counts are checked before anything is collected.

use base64::Engine;
use base64::engine::general_purpose::STANDARD;
use glam::{Mat3, Mat4, Vec3};
use greeble_graph::MeshData;

use crate::{ImportError, ImportedMesh, MAX_NODE_DEPTH};

pub fn read(bytes: &[u8]) -> Result<Vec<ImportedMesh>, ImportError> {
    let file = parse(bytes)?;
    let buffers = buffers(&file)?;
    let scene = file.default_scene().or_else(|| file.scenes().next());
    let Some(scene) = scene else { return Ok(Vec::new()) };
    let mut meshes = Vec::new();
    let mut triangles = 0usize;
    // Depth-first over the scene's nodes, without recursion; a node met
    // deeper than MAX_NODE_DEPTH means a loop (which validation should
    // catch) or a hostile file.
    let mut stack: Vec<(gltf::Node<'_>, Mat4, usize)> = scene.nodes().map(|n| (n, Mat4::IDENTITY, 0)).collect();
    stack.reverse();
    let mut visited = 0usize;
    while let Some((node, parent, depth)) = stack.pop() {
        if depth > MAX_NODE_DEPTH {
            return Err(ImportError::TooDeep);
        }
        visited += 1;
        if visited > file.nodes().len() * 4 + 1024 {
            return Err(ImportError::TooDeep);
        }
        let world = parent * Mat4::from_cols_array_2d(&node.transform().matrix());
        if let Some(mesh) = node.mesh() {
            let name = mesh.name().or(node.name()).map_or_else(|| format!("mesh {}", mesh.index()), str::to_owned);
            let data = read_mesh(&mesh, &name, world, &buffers, &mut triangles)?;
            meshes.push(ImportedMesh { name, data });
        }
        let children: Vec<_> = node.children().collect();
        stack.extend(children.into_iter().rev().map(|child| (child, world, depth + 1)));
    }
    Ok(meshes)
}

/// Parses and validates the file. The `gltf` crate's own validation indexes
/// a primitive's POSITION accessor before checking that it exists (a
/// panic, found by fuzzing), so those indices are checked here first, as is
/// the GLB header's length.
fn parse(bytes: &[u8]) -> Result<gltf::Gltf, ImportError> {
    // The crate subtracts the header's size from the GLB's declared length
    // unchecked (an overflow panic in checked builds, found by fuzzing).
    if bytes.starts_with(b"glTF") {
        let declared = bytes.get(8..12).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]));
        if declared.is_none_or(|length| length < 12) {
            return Err(ImportError::Gltf("the GLB header is cut short or declares a length under 12 bytes".into()));
        }
    }
    let unchecked = gltf::Gltf::from_slice_without_validation(bytes).map_err(|e| ImportError::Gltf(e.to_string()))?;
    let json = unchecked.document.as_json();
    let accessors = json.accessors.len();
    for (m, mesh) in json.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            let targets = primitive.targets.iter().flatten().flat_map(|t| [&t.positions, &t.normals, &t.tangents]);
            let used = primitive.attributes.values().chain(primitive.indices.as_ref()).chain(targets.flatten());
            if let Some(index) = used.map(|i| i.value()).find(|&i| i >= accessors) {
                return Err(ImportError::Gltf(format!(
                    "mesh {m}, primitive {p} uses accessor {index}, but the file has {accessors}"
                )));
            }
        }
    }
    let gltf::Gltf { document, blob } = unchecked;
    let document = gltf::Document::from_json(document.into_json()).map_err(|e| ImportError::Gltf(e.to_string()))?;
    Ok(gltf::Gltf { document, blob })
}

/// The data of every buffer, checked against its declared length.
fn buffers(file: &gltf::Gltf) -> Result<Vec<Vec<u8>>, ImportError> {
    file.buffers()
        .map(|buffer| {
            let data = match buffer.source() {
                gltf::buffer::Source::Bin => file.blob.clone().unwrap_or_default(),
                gltf::buffer::Source::Uri(uri) => match uri.strip_prefix("data:") {
                    Some(rest) => {
                        let encoded = rest.split_once(";base64,").map(|(_, data)| data).ok_or_else(|| {
                            ImportError::Gltf(format!("buffer {}: a data URI must be base64", buffer.index()))
                        })?;
                        STANDARD
                            .decode(encoded)
                            .map_err(|e| ImportError::Gltf(format!("buffer {}: {e}", buffer.index())))?
                    }
                    None => return Err(ImportError::ExternalBuffer { index: buffer.index(), uri: uri.to_owned() }),
                },
            };
            if data.len() < buffer.length() {
                return Err(ImportError::ShortBuffer {
                    index: buffer.index(),
                    found: data.len(),
                    declared: buffer.length(),
                });
            }
            Ok(data)
        })
        .collect()
}

/// One mesh's triangle primitives, carried to the file's world by `world`.
fn read_mesh(
    mesh: &gltf::Mesh<'_>,
    name: &str,
    world: Mat4,
    buffers: &[Vec<u8>],
    triangles: &mut usize,
) -> Result<MeshData, ImportError> {
    let bad = |what: String| ImportError::BadMesh { mesh: name.to_owned(), what };
    let normal_matrix = Mat3::from_mat4(world).inverse().transpose();
    // A mirroring transform turns the winding inside out: flip it back.
    let mirrored = Mat3::from_mat4(world).determinant() < 0.0;
    let mut out = MeshData::default();
    let mut normals: Option<Vec<[f32; 3]>> = Some(Vec::new());
    for (p, primitive) in mesh.primitives().enumerate() {
        if primitive.mode() != gltf::mesh::Mode::Triangles {
            return Err(ImportError::NotTriangles {
                mesh: name.to_owned(),
                primitive: p,
                mode: format!("{:?}", primitive.mode()).to_lowercase(),
            });
        }
        let reader = primitive.reader(|buffer| buffers.get(buffer.index()).map(Vec::as_slice));
        let positions_accessor =
            primitive.get(&gltf::Semantic::Positions).ok_or_else(|| bad(format!("primitive {p} has no positions")))?;
        let vertex_count = positions_accessor.count();
        let index_count = primitive.indices().map_or(vertex_count, |a| a.count());
        *triangles += index_count / 3;
        if *triangles > greeble::MAX_MESH_TRIANGLES || vertex_count > 3 * greeble::MAX_MESH_TRIANGLES {
            return Err(ImportError::TooManyTriangles { count: *triangles, max: greeble::MAX_MESH_TRIANGLES });
        }
        // The crate's readers assume the types the specification requires
        // (an index of another type is unreachable!() there, found by fuzzing).
        use gltf::accessor::{DataType, Dimensions};
        let is_vec3 = |a: &gltf::Accessor<'_>| a.data_type() == DataType::F32 && a.dimensions() == Dimensions::Vec3;
        if !is_vec3(&positions_accessor) {
            return Err(bad(format!("primitive {p}: the positions are not three floats each")));
        }
        // Sparse accessors (morph-target style edits) are rare in meshes and
        // the crate's sparse reader unwraps what the file declares: refused.
        let sparse = [Some(positions_accessor.clone()), primitive.indices(), primitive.get(&gltf::Semantic::Normals)];
        if sparse.iter().flatten().any(|a| a.sparse().is_some()) {
            return Err(bad(format!(
                "primitive {p}: sparse accessors are not supported; export the mesh without them"
            )));
        }
        if let Some(indices) = primitive.indices()
            && (indices.dimensions() != Dimensions::Scalar
                || !matches!(indices.data_type(), DataType::U8 | DataType::U16 | DataType::U32))
        {
            return Err(bad(format!("primitive {p}: the indices are not unsigned integers")));
        }
        let normals_usable = primitive.get(&gltf::Semantic::Normals).is_some_and(|a| is_vec3(&a));
        let positions: Vec<[f32; 3]> = reader
            .read_positions()
            .ok_or_else(|| bad(format!("primitive {p}: the positions are outside their buffer")))?
            .collect();
        if positions.len() != vertex_count {
            return Err(bad(format!("primitive {p}: {} of {vertex_count} positions could be read", positions.len())));
        }
        let indices: Vec<u32> = match primitive.indices() {
            Some(_) => reader
                .read_indices()
                .ok_or_else(|| bad(format!("primitive {p}: the indices are outside their buffer")))?
                .into_u32()
                .collect(),
            None => (0..vertex_count as u32).collect(),
        };
        if indices.len() != index_count || index_count % 3 != 0 {
            return Err(bad(format!("primitive {p}: {} indices do not make whole triangles", indices.len())));
        }
        if let Some(bad_index) = indices.iter().find(|&&i| i as usize >= vertex_count) {
            return Err(bad(format!("primitive {p}: index {bad_index} is past its {vertex_count} vertices")));
        }
        let base = out.positions.len() as u32;
        out.positions.extend(positions.iter().map(|v| world.transform_point3(Vec3::from(*v)).to_array()));
        for triangle in indices.chunks_exact(3) {
            let [a, b, c] = [triangle[0] + base, triangle[1] + base, triangle[2] + base];
            out.indices.extend(if mirrored { [a, c, b] } else { [a, b, c] });
        }
        match (&mut normals, reader.read_normals().filter(|_| normals_usable)) {
            (Some(all), Some(read)) => {
                let read: Vec<[f32; 3]> = read.collect();
                if read.len() == vertex_count {
                    all.extend(read.iter().map(|n| (normal_matrix * Vec3::from(*n)).normalize_or_zero().to_array()));
                } else {
                    normals = None;
                }
            }
            _ => normals = None,
        }
        // The first primitive with a material gives the asset's own look.
        if out.base_colour.is_none() && primitive.material().index().is_some() {
            let pbr = primitive.material().pbr_metallic_roughness();
            // glTF allows [0, 1] only; a file that says otherwise is clamped, as readers draw it.
            out.base_colour = Some(pbr.base_color_factor().map(|c| if c.is_nan() { 0.0 } else { c.clamp(0.0, 1.0) }));
            let factors = [pbr.metallic_factor(), pbr.roughness_factor()];
            out.metallic_roughness = factors.iter().all(|f| (0.0..=1.0).contains(f)).then_some(factors);
        }
    }
    out.normals = normals.filter(|n| n.len() == out.positions.len());
    Ok(out)
}

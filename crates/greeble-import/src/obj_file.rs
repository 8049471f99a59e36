//! Wavefront OBJ: one [`ImportedMesh`] per object (`o`/`g`), its faces kept
//! as polygons. `tobj` reads the faces as they are written (not
//! triangulated); each polygon of n corners becomes a fan of n - 2
//! triangles, so the faces a `faces` selection finds are the file's own.
//! Materials (`mtllib`) live in other files, which a dropped file cannot
//! reach: they are not read.

use greeble_graph::MeshData;

use crate::{ImportError, ImportedMesh};

pub fn read(bytes: &[u8]) -> Result<Vec<ImportedMesh>, ImportError> {
    let options = tobj::LoadOptions { single_index: true, triangulate: false, ignore_points: true, ignore_lines: true };
    let mut reader = std::io::BufReader::new(bytes);
    let (models, _) = tobj::load_obj_buf(&mut reader, &options, |_| Err(tobj::LoadError::OpenFileFailed))
        .map_err(|e| ImportError::Obj(e.to_string()))?;
    let mut triangles = 0usize;
    models
        .into_iter()
        .map(|model| {
            let mesh = model.mesh;
            let bad = |what: String| ImportError::BadMesh { mesh: model.name.clone(), what };
            if mesh.positions.len() % 3 != 0 {
                return Err(bad("the positions are not whole (x, y, z) triples".into()));
            }
            let vertex_count = mesh.positions.len() / 3;
            // All faces are triangles when tobj lists no arities.
            let arities: Vec<u32> =
                if mesh.face_arities.is_empty() { vec![3; mesh.indices.len() / 3] } else { mesh.face_arities.clone() };
            let corners: u64 = arities.iter().map(|&a| u64::from(a)).sum();
            if corners != mesh.indices.len() as u64 {
                return Err(bad(format!("{} face corners for {} indices", corners, mesh.indices.len())));
            }
            triangles += arities.iter().map(|&a| a.saturating_sub(2) as usize).sum::<usize>();
            if triangles > greeble::MAX_MESH_TRIANGLES {
                return Err(ImportError::TooManyTriangles { count: triangles, max: greeble::MAX_MESH_TRIANGLES });
            }
            if let Some(i) = mesh.indices.iter().find(|&&i| i as usize >= vertex_count) {
                return Err(bad(format!("a face refers to vertex {} but there are {vertex_count}", i + 1)));
            }
            let mut data = MeshData {
                positions: mesh.positions.chunks_exact(3).map(|p| [p[0], p[1], p[2]]).collect(),
                ..MeshData::default()
            };
            if mesh.normals.len() == mesh.positions.len() {
                data.normals = Some(mesh.normals.chunks_exact(3).map(|n| [n[0], n[1], n[2]]).collect());
            }
            let mut polygons = Vec::with_capacity(arities.len());
            let mut at = 0usize;
            for &arity in &arities {
                let face = &mesh.indices[at..at + arity as usize];
                at += arity as usize;
                if arity < 3 {
                    continue;
                }
                for k in 1..face.len() - 1 {
                    data.indices.extend([face[0], face[k], face[k + 1]]);
                }
                polygons.push(arity - 2);
            }
            data.polygons = Some(polygons);
            Ok(ImportedMesh { name: model.name, data })
        })
        .collect()
}

//! # greeble-import: the artist's meshes, read into document assets
//!
//! Reads glTF 2.0 (`.glb`, and `.gltf` whose buffers are embedded as data
//! URIs) with the `gltf` crate and Wavefront OBJ with `tobj`, and turns
//! what they hold into [`MeshData`]: triangles in the file's own units,
//! with the default scene's node transforms applied, normals where the file
//! has them, the OBJ's polygons, and the material's base colour. The
//! document (`greeble-graph`) checks the geometry and builds the core mesh;
//! the core never sees a file.
//!
//! Files are untrusted: every size is checked before anything is allocated
//! for it (at most [`MAX_FILE_BYTES`] read, [`greeble::MAX_MESH_TRIANGLES`]
//! triangles per asset), node graphs are walked without recursion and with
//! a depth limit, and anything malformed is one [`ImportError`] naming what
//! and where. Nothing here panics on a file's contents (the fuzz targets
//! `import_gltf` and `import_obj` hold it to that).

mod gltf_file;
mod obj_file;

use greeble_graph::{Asset, MeshData};

/// The largest file read (a 500k-triangle GLB is about 20 MB).
pub const MAX_FILE_BYTES: usize = 256 * 1024 * 1024;
/// Node hierarchies deeper than this are refused (they are cycles or hostile).
pub const MAX_NODE_DEPTH: usize = 256;

/// The file formats Greeble imports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// glTF 2.0, binary (`.glb`) or JSON (`.gltf`) with embedded buffers.
    Gltf,
    /// Wavefront OBJ.
    Obj,
}

impl Format {
    /// The format a file name's extension names (`.glb`, `.gltf`, `.obj`).
    pub fn from_file_name(name: &str) -> Option<Format> {
        let extension = name.rsplit_once('.')?.1.to_ascii_lowercase();
        match extension.as_str() {
            "glb" | "gltf" => Some(Format::Gltf),
            "obj" => Some(Format::Obj),
            _ => None,
        }
    }
}

/// How a file's meshes become assets.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Grouping {
    /// All the file's meshes together, as one asset (a hull of several parts).
    #[default]
    WholeFile,
    /// One asset per mesh (per glTF node with a mesh, per OBJ object): a kit file.
    PerMesh,
}

/// Why a file cannot be imported. The document is never touched on error.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ImportError {
    #[error("`{0}` is not a mesh file Greeble reads (.glb, .gltf or .obj)")]
    UnknownFormat(String),
    #[error("the file is {} MB, more than the {} MB Greeble imports", .0 / (1024 * 1024), MAX_FILE_BYTES / (1024 * 1024))]
    TooLarge(usize),
    #[error("not a valid glTF file: {0}")]
    Gltf(String),
    #[error("not a valid OBJ file: {0}")]
    Obj(String),
    #[error(
        "buffer {index} is outside the file (`{uri}`); only .glb files and .gltf files with embedded (data URI) buffers can be imported"
    )]
    ExternalBuffer { index: usize, uri: String },
    #[error("buffer {index} holds {found} bytes but says it has {declared}")]
    ShortBuffer { index: usize, found: usize, declared: usize },
    #[error("mesh `{mesh}`: primitive {primitive} is drawn as {mode}; only triangles can be imported")]
    NotTriangles { mesh: String, primitive: usize, mode: String },
    #[error("mesh `{mesh}`: {what}")]
    BadMesh { mesh: String, what: String },
    #[error("the node hierarchy is deeper than {MAX_NODE_DEPTH} levels (or loops)")]
    TooDeep,
    #[error("{count} triangles are more than the {max} an asset may have")]
    TooManyTriangles { count: usize, max: usize },
    #[error("the file has no triangles to import")]
    Empty,
    #[error("the mesh cannot be used: {0}")]
    Asset(#[from] greeble_graph::AssetError),
}

/// One mesh read from a file, before it becomes an asset.
#[derive(Clone, Debug, PartialEq)]
pub struct ImportedMesh {
    /// The mesh's (or the file's) name.
    pub name: String,
    pub data: MeshData,
}

/// Reads the meshes of a file. `file_name` picks the format by extension.
pub fn read(file_name: &str, bytes: &[u8], grouping: Grouping) -> Result<Vec<ImportedMesh>, ImportError> {
    if bytes.len() > MAX_FILE_BYTES {
        return Err(ImportError::TooLarge(bytes.len()));
    }
    let format = Format::from_file_name(file_name).ok_or_else(|| ImportError::UnknownFormat(file_name.to_owned()))?;
    let meshes = match format {
        Format::Gltf => gltf_file::read(bytes)?,
        Format::Obj => obj_file::read(bytes)?,
    };
    let stem = file_stem(file_name);
    let meshes = match grouping {
        Grouping::WholeFile => vec![merge(stem, meshes)?],
        Grouping::PerMesh => meshes,
    };
    let meshes: Vec<ImportedMesh> = meshes.into_iter().filter(|m| !m.data.indices.is_empty()).collect();
    if meshes.is_empty() {
        return Err(ImportError::Empty);
    }
    for mesh in &meshes {
        let count = mesh.data.indices.len() / 3;
        if count > greeble::MAX_MESH_TRIANGLES {
            return Err(ImportError::TooManyTriangles { count, max: greeble::MAX_MESH_TRIANGLES });
        }
    }
    Ok(meshes)
}

/// Reads a file into assets, with ids made from their names (the document
/// makes them unique when they are added).
pub fn read_assets(file_name: &str, bytes: &[u8], grouping: Grouping) -> Result<Vec<Asset>, ImportError> {
    let source = file_name.rsplit(['/', '\\']).next().unwrap_or(file_name).to_owned();
    read(file_name, bytes, grouping)?
        .into_iter()
        .map(|mesh| {
            let id = greeble_graph::refactor::slug(&mesh.name, "mesh");
            Ok(Asset::new(id, mesh.name, source.clone(), mesh.data)?)
        })
        .collect()
}

/// All meshes as one: indices shifted, polygons kept only when every part
/// has them, normals only when every part has them, the first colour.
fn merge(name: String, meshes: Vec<ImportedMesh>) -> Result<ImportedMesh, ImportError> {
    if meshes.len() == 1 {
        let mut only = meshes;
        let mut mesh = only.remove(0);
        mesh.name = name;
        return Ok(mesh);
    }
    let triangles: usize = meshes.iter().map(|m| m.data.indices.len() / 3).sum();
    if triangles > greeble::MAX_MESH_TRIANGLES {
        return Err(ImportError::TooManyTriangles { count: triangles, max: greeble::MAX_MESH_TRIANGLES });
    }
    let all_normals = meshes.iter().all(|m| m.data.normals.is_some());
    let all_polygons = meshes.iter().all(|m| m.data.polygons.is_some());
    let mut out =
        MeshData { normals: all_normals.then(Vec::new), polygons: all_polygons.then(Vec::new), ..MeshData::default() };
    // The first mesh with a material gives the whole file's look (colour and factors together).
    if let Some(first) = meshes.iter().find(|m| m.data.base_colour.is_some()) {
        out.base_colour = first.data.base_colour;
        out.metallic_roughness = first.data.metallic_roughness;
    }
    for mesh in meshes {
        let base = u32::try_from(out.positions.len())
            .map_err(|_| ImportError::TooManyTriangles { count: triangles, max: greeble::MAX_MESH_TRIANGLES })?;
        out.indices.extend(mesh.data.indices.iter().map(|i| i + base));
        out.positions.extend(mesh.data.positions);
        if let (Some(all), Some(normals)) = (&mut out.normals, mesh.data.normals) {
            all.extend(normals);
        }
        if let (Some(all), Some(polygons)) = (&mut out.polygons, mesh.data.polygons) {
            all.extend(polygons);
        }
    }
    Ok(ImportedMesh { name, data: out })
}

/// The file's name without folders and extension.
fn file_stem(file_name: &str) -> String {
    let name = file_name.rsplit(['/', '\\']).next().unwrap_or(file_name);
    let stem = name.rsplit_once('.').map_or(name, |(stem, _)| stem);
    if stem.is_empty() { "mesh".into() } else { stem.to_owned() }
}

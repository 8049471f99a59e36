//! Exporting what the viewport shows: the current evaluation written as
//! glTF (GLB, or `.gltf` with its `.bin`) or the paper's Maya script, as the
//! CLI's `greeble export` writes them, named after the document. Exported
//! nodes carry the artist's node names.

use greeble_gltf::gltf::{Layout, Materials, Options};

use crate::editor::Editor;
use crate::files::FileBytes;

/// The file formats an export can write.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Format {
    /// One binary file: what most readers (three.js, Blender, Godot) open.
    #[default]
    Glb,
    /// A JSON `.gltf` and its `.bin`: readable and diffable.
    Gltf,
    /// The paper's own output: a Python script for Maya's Script Editor.
    Maya,
}

/// What to export and how.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct ExportOptions {
    pub format: Format,
    pub layout: Layout,
    pub materials: Materials,
    /// Export in the units and position of this asset's file (see
    /// [`greeble_gltf::Scene::frame`]); `None`: Greeble's own.
    pub units_of: Option<usize>,
}

/// One file to offer the artist.
pub struct ExportFile {
    pub name: String,
    pub mime: &'static str,
    pub bytes: FileBytes,
}

/// Why nothing was exported.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    #[error("the document changed since it was last evaluated; wait for the evaluation to finish")]
    NotEvaluated,
    #[error("the document has errors; fix them before exporting (see Problems)")]
    HasErrors,
    #[error("cannot write the export: {0}")]
    Write(#[from] std::io::Error),
}

/// A file name for the document: lower case, letters, digits and dashes.
pub fn file_stem(name: &str) -> String {
    let stem: String = name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() || c == '-' { c.to_ascii_lowercase() } else { '-' })
        .collect();
    let stem = stem.split('-').filter(|p| !p.is_empty()).collect::<Vec<_>>().join("-");
    if stem.is_empty() { "greeble".into() } else { stem }
}

/// The files of an export of the current evaluation.
pub fn export(editor: &Editor, options: &ExportOptions) -> Result<Vec<ExportFile>, ExportError> {
    let snapshot = editor.current_evaluation().ok_or(ExportError::NotEvaluated)?;
    if editor.problems().iter().any(greeble_graph::Problem::is_error) {
        return Err(ExportError::HasErrors);
    }
    let doc = editor.document();
    // The nodes by their ids (what traces a placement back) and by the
    // artist's names (what the file's nodes are called), as the CLI's export.
    let (ids, labels) = doc.ids_and_labels(&snapshot.origins);
    let mesh_names: Vec<String> = doc.assets.iter().map(|a| a.name.clone()).collect();
    let frame = options
        .units_of
        .and_then(|k| doc.assets.get(k))
        .map_or(glam::Mat4::IDENTITY, |asset| asset.mesh().fit().to_file());
    let scene = greeble_gltf::Scene {
        name: &doc.name,
        instances: &snapshot.evaluation.instances,
        origin_ids: &ids,
        origin_labels: &labels,
        meshes: &snapshot.meshes,
        mesh_names: &mesh_names,
        frame,
        materials: &snapshot.materials.table,
        mesh_materials: &snapshot.materials.of_meshes,
    };
    let gltf_options = Options { layout: options.layout, materials: options.materials, ..Options::default() };
    let stem = file_stem(&doc.name);
    let mut files = Vec::new();
    match options.format {
        Format::Glb => {
            let mut bytes = FileBytes::default();
            greeble_gltf::gltf::write_glb(&scene, &gltf_options, &mut bytes)?;
            files.push(ExportFile { name: format!("{stem}.glb"), mime: "model/gltf-binary", bytes });
        }
        Format::Gltf => {
            let (mut json, mut bin) = (FileBytes::default(), FileBytes::default());
            let bin_name = format!("{stem}.bin");
            greeble_gltf::gltf::write_gltf(&scene, &gltf_options, &mut json, &mut bin, &bin_name)?;
            files.push(ExportFile { name: format!("{stem}.gltf"), mime: "model/gltf+json", bytes: json });
            files.push(ExportFile { name: bin_name, mime: "application/octet-stream", bytes: bin });
        }
        Format::Maya => {
            let mut bytes = FileBytes::default();
            greeble_gltf::maya::write_script(&scene, &mut bytes)?;
            files.push(ExportFile { name: format!("{stem}.py"), mime: "text/x-python", bytes });
        }
    }
    Ok(files)
}

//! The `greeble` command: check, measure, list, export, render, vary and
//! share Greeble documents, and import meshes into them, for pipelines and
//! tests. Every failure is one line on stderr and a non-zero exit; nothing
//! here panics on user data.

mod variations;

use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use clap::{Parser, Subcommand};
use greeble::{Evaluation, Shape};
use greeble_graph::{Compiled, Document};
use serde_json::json;

#[derive(Parser)]
#[command(
    name = "greeble",
    version,
    about = "Procedural incidental detail: check, measure, list, export, render, vary and share Greeble documents"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Print a share link that opens the document in the web editor (the
    /// document is in the link's fragment, no server involved).
    Link {
        file: PathBuf,
        /// Where the editor is served.
        #[arg(long, default_value = "http://127.0.0.1:8080/")]
        base: String,
    },
    /// Validate a document: exit 0 (printing warnings) or 1 (printing every error).
    Check { file: PathBuf },
    /// Instance counts per shape and depth, bounds, truncation and timing.
    Stats {
        file: PathBuf,
        /// Print exactly one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Export the placements: glTF (GLB or .gltf + .bin) or the paper's Maya script.
    Export {
        file: PathBuf,
        /// Where to write; the format follows the extension (.glb, .gltf, .py) unless --format says.
        #[arg(short, long)]
        output: PathBuf,
        #[arg(long, value_enum)]
        format: Option<Format>,
        /// glTF only: instancing data (small) or one node per placement (for readers without EXT_mesh_gpu_instancing).
        #[arg(long, value_enum, default_value_t = LayoutArg::Instanced)]
        layout: LayoutArg,
        /// glTF only: the document's materials, or one default material per shape or per depth level.
        #[arg(long, value_enum, default_value_t = ColorsArg::Material)]
        colors: ColorsArg,
        /// Write in the units and position of this asset's file, so that the export lines up
        /// with the file the asset was imported from.
        #[arg(long, value_name = "ASSET_ID")]
        units_of: Option<String>,
    },
    /// Render the placements offscreen to a PNG (any adapter wgpu finds: a GPU, or lavapipe).
    Render {
        file: PathBuf,
        #[arg(short, long)]
        output: PathBuf,
        #[arg(long, default_value_t = 1280)]
        width: u32,
        #[arg(long, default_value_t = 720)]
        height: u32,
        /// yaw,pitch,distance (degrees, degrees, world units) around the scene's centre;
        /// by default the camera frames the whole scene.
        #[arg(long, value_parser = parse_camera, allow_hyphen_values = true)]
        camera: Option<[f32; 3]>,
        /// The document's materials, or colours by shape or by depth level (as the viewport's "colour by").
        #[arg(long, value_enum, default_value_t = ColorsArg::Material)]
        colors: ColorsArg,
    },
    /// Variants of a document (docs/variations.md): DIR/variant-NN.json and
    /// DIR/contact-sheet.png, a labelled grid of their renders.
    Variations {
        file: PathBuf,
        /// How many variants.
        #[arg(short = 'n', long = "count", default_value_t = 12)]
        count: usize,
        /// The generation's seed (the same seed and settings give the same variants).
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// The directory to write to (made when missing).
        #[arg(short, long)]
        output: PathBuf,
        /// The chance of a new document seed, 0 to 1.
        #[arg(long, default_value_t = 0.5)]
        reseed: f64,
        /// The chance that each number moves, and how far (up to ±50% at 1).
        #[arg(long, default_value_t = 0.3)]
        jitter: f64,
        /// The chance of structural changes (shapes, selections, branches), 0 to 1.
        #[arg(long, default_value_t = 0.3)]
        structure: f64,
        /// Vary this subgraph (by id) rather than the main graph.
        #[arg(long)]
        subgraph: Option<String>,
        /// Keep a node (ID) or one of its numbers (ID:LABEL, e.g. core:scale) as it is; repeatable.
        #[arg(long)]
        pin: Vec<String>,
        /// Cross with another document as well (branches of one grafted into another); repeatable.
        #[arg(long)]
        with: Vec<PathBuf>,
        /// Write the documents only, no contact sheet (needs no graphics adapter).
        #[arg(long)]
        no_sheet: bool,
    },
    /// Every placement in canonical (depth-first) order.
    Placements {
        file: PathBuf,
        /// Print a JSON array of {"shape", "depth", "node", "matrix"} (and "mesh", the asset id, for meshes).
        #[arg(long)]
        json: bool,
    },
    /// Add a mesh file (.glb, .gltf with embedded buffers, .obj) to a document as an asset,
    /// rewriting the document atomically (and in the current format); a missing document is created.
    Import {
        mesh: PathBuf,
        /// The document to add the asset to.
        #[arg(long)]
        into: PathBuf,
        /// The asset's id (by default made from the file's name).
        #[arg(long)]
        id: Option<String>,
        /// One asset per mesh of the file (a kit) instead of one for the whole file.
        #[arg(long)]
        per_mesh: bool,
    },
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Format {
    Glb,
    Gltf,
    Maya,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum LayoutArg {
    Instanced,
    Nodes,
}

#[derive(Clone, Copy, clap::ValueEnum)]
pub(crate) enum ColorsArg {
    Material,
    Shape,
    Depth,
}

/// `greeble check` stops evaluating after this long.
const CHECK_DEADLINE_S: u64 = 10;

/// Why a command stops early.
enum Failure {
    /// Report one line, then exit 1.
    Message(String),
    /// Standard output was closed (`| head`): end quietly, as Unix tools do.
    ClosedOutput,
}

impl Failure {
    /// What to say for it.
    fn message(self) -> String {
        match self {
            Failure::Message(message) => message,
            Failure::ClosedOutput => "the output was closed".into(),
        }
    }
}

impl From<std::io::Error> for Failure {
    fn from(e: std::io::Error) -> Failure {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            Failure::ClosedOutput
        } else {
            Failure::Message(format!("cannot write the output: {e}"))
        }
    }
}

/// `println!` that returns a write error instead of panicking (a closed pipe ends the command quietly).
macro_rules! say {
    ($($arg:tt)*) => {
        writeln!(std::io::stdout().lock(), $($arg)*)?
    };
}

fn main() -> ExitCode {
    // A bug must still end in one line, not a backtrace.
    std::panic::set_hook(Box::new(|info| {
        eprintln!("greeble: internal error: {info}");
    }));
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Link { file, base } => link(&file, &base),
        Command::Check { file } => check(&file),
        Command::Stats { file, json } => stats(&file, json),
        Command::Placements { file, json } => placements(&file, json),
        Command::Export { file, output, format, layout, colors, units_of } => {
            export(&file, &output, format, layout, colors, units_of.as_deref())
        }
        Command::Import { mesh, into, id, per_mesh } => import(&mesh, &into, id.as_deref(), per_mesh),
        Command::Render { file, output, width, height, camera, colors } => {
            render(&file, &output, [width, height], camera, colors)
        }
        Command::Variations { file, count, seed, output, reseed, jitter, structure, subgraph, pin, with, no_sheet } => {
            let settings = greeble_graph::variations::VariationSettings {
                count,
                seed,
                reseed,
                jitter,
                structure,
                scope: subgraph,
                pins: variations::pins(&pin),
            };
            vary(&file, &with, &settings, &output, !no_sheet)
        }
    };
    match result {
        Ok(code) => code,
        Err(Failure::Message(message)) => {
            eprintln!("greeble: {message}");
            ExitCode::FAILURE
        }
        Err(Failure::ClosedOutput) => ExitCode::SUCCESS,
    }
}

fn load(path: &Path) -> Result<Document, Failure> {
    let text =
        std::fs::read_to_string(path).map_err(|e| Failure::Message(format!("cannot read {}: {e}", path.display())))?;
    Document::from_json(&text).map_err(|e| Failure::Message(format!("{}: {e}", path.display())))
}

fn compile(path: &Path) -> Result<Compiled, Failure> {
    compile_document(path, &load(path)?)
}

fn compile_document(path: &Path, doc: &Document) -> Result<Compiled, Failure> {
    doc.compile().map_err(|problems| {
        let list: Vec<String> = problems.iter().map(ToString::to_string).collect();
        Failure::Message(format!("{}: invalid document: {}", path.display(), list.join("; ")))
    })
}

fn link(path: &Path, base: &str) -> Result<ExitCode, Failure> {
    let fragment =
        greeble_graph::share::encode(&load(path)?).map_err(|e| Failure::Message(format!("{}: {e}", path.display())))?;
    say!("{}#{fragment}", base.split('#').next().unwrap_or(base));
    Ok(ExitCode::SUCCESS)
}

fn check(path: &Path) -> Result<ExitCode, Failure> {
    let doc = load(path)?;
    // Compiling validates, and checks what only values show (an expression
    // giving a negative count); either way every problem comes back.
    let problems = match doc.compile() {
        Ok(compiled) => {
            let mut problems = compiled.warnings.clone();
            // Evaluating shows what only evaluation sees (parts cut by the
            // limits), within a deadline so that check always answers.
            let deadline = Instant::now() + std::time::Duration::from_secs(CHECK_DEADLINE_S);
            let mut instances = greeble::Instances::new();
            let report = compiled
                .program
                .evaluate_into_interruptible(&compiled.options, &mut instances, &mut || Instant::now() > deadline);
            problems.extend(compiled.evaluation_problems(&report));
            if report.interrupted {
                let message = format!(
                    "the evaluation took longer than {CHECK_DEADLINE_S} s and was stopped; what comes later was not checked"
                );
                problems.push(greeble_graph::Problem::warning(greeble_graph::ProblemKind::Evaluation, None, message));
            }
            problems
        }
        Err(problems) => problems,
    };
    for p in &problems {
        say!("{}: {p}", path.display());
    }
    let errors = problems.iter().filter(|p| p.is_error()).count();
    if errors > 0 {
        say!("{}: {errors} error(s)", path.display());
        Ok(ExitCode::FAILURE)
    } else {
        say!("{}: ok ({} warning(s))", path.display(), problems.len());
        Ok(ExitCode::SUCCESS)
    }
}

fn evaluate(compiled: &Compiled) -> (Evaluation, f64) {
    let start = Instant::now();
    let evaluation = compiled.evaluate();
    (evaluation, start.elapsed().as_secs_f64() * 1e3)
}

fn stats(path: &Path, as_json: bool) -> Result<ExitCode, Failure> {
    let start = Instant::now();
    let doc = load(path)?;
    let compiled = compile_document(path, &doc)?;
    let compile_ms = start.elapsed().as_secs_f64() * 1e3;
    let (out, eval_ms) = evaluate(&compiled);
    let instances = &out.instances;
    let by_shape: serde_json::Map<String, serde_json::Value> =
        Shape::PRIMITIVES.iter().map(|s| (s.name().to_owned(), instances.batch(*s).len().into())).collect();
    // The program's meshes are the document's assets, in order.
    let by_mesh: serde_json::Map<String, serde_json::Value> = doc
        .assets
        .iter()
        .enumerate()
        .map(|(k, asset)| (asset.id.clone(), instances.batch(Shape::Mesh(greeble::MeshId(k as u32))).len().into()))
        .collect();
    let by_depth = instances.count_by_depth();
    let bounds = instances.bounds();
    if as_json {
        let report = json!({
            "instances": instances.len(),
            "by_shape": by_shape,
            "by_mesh": by_mesh,
            "by_depth": by_depth,
            "truncated": out.report.truncated,
            "depth_limited": out.report.depth_limited,
            "culled_by_size": out.report.culled_by_size,
            "bounds": bounds.map(|b| json!({ "min": floats(&b.min.to_array()), "max": floats(&b.max.to_array()) })),
            "compile_ms": compile_ms,
            "eval_ms": eval_ms,
        });
        say!("{report}");
        return Ok(ExitCode::SUCCESS);
    }
    say!("instances: {}", instances.len());
    for shape in Shape::PRIMITIVES {
        say!("  {:<9} {}", shape.name(), instances.batch(shape).len());
    }
    for (id, count) in &by_mesh {
        say!("  mesh {id}: {count}");
    }
    say!("by depth:  {by_depth:?}");
    match bounds {
        Some(b) => say!("bounds:    min {:?} max {:?}", b.min.to_array(), b.max.to_array()),
        None => say!("bounds:    (empty)"),
    }
    if out.report.truncated {
        say!("truncated: yes, the budget of {} instances was reached", compiled.options.budget);
    } else {
        say!("truncated: no");
    }
    if out.report.depth_limited {
        say!("depth:     limited to {} levels", compiled.options.max_depth);
    }
    if out.report.culled_by_size > 0 {
        say!("size:      {} placements below {} dropped", out.report.culled_by_size, compiled.options.min_size);
    }
    say!("time:      compile {compile_ms:.2} ms, evaluate {eval_ms:.2} ms");
    Ok(ExitCode::SUCCESS)
}

/// f32s as JSON numbers in their shortest round-trip form (`0.2`, not the
/// f64 widening `0.20000000298023224`); parsing them as f32 gives the same bits.
fn floats(values: &[f32]) -> serde_json::Value {
    let numbers = values.iter().map(|v| {
        let shortest: f64 = v.to_string().parse().unwrap_or(f64::from(*v));
        serde_json::Number::from_f64(shortest).map_or(serde_json::Value::Null, serde_json::Value::Number)
    });
    serde_json::Value::Array(numbers.collect())
}

fn placements(path: &Path, as_json: bool) -> Result<ExitCode, Failure> {
    let doc = load(path)?;
    let compiled = compile_document(path, &doc)?;
    // The asset id of a mesh placement (the program's meshes are the document's assets, in order).
    let mesh_id = |shape: Shape| shape.mesh().and_then(|id| doc.assets.get(id.0 as usize)).map(|a| a.id.as_str());
    let (out, _) = evaluate(&compiled);
    let stdout = std::io::stdout();
    let mut w = BufWriter::new(stdout.lock());
    let write = |w: &mut BufWriter<_>| -> std::io::Result<()> {
        if as_json {
            w.write_all(b"[")?;
        }
        for (i, p) in out.instances.iter_canonical().enumerate() {
            let node = compiled.origin(p.origin).map(ToString::to_string).unwrap_or_default();
            let matrix = p.transform.to_cols_array();
            if as_json {
                let mut item =
                    json!({ "shape": p.shape.name(), "depth": p.depth, "node": node, "matrix": floats(&matrix) });
                if let Some(id) = mesh_id(p.shape) {
                    item["mesh"] = json!(id);
                }
                if i > 0 {
                    w.write_all(b",")?;
                }
                write!(w, "\n{item}")?;
            } else {
                let numbers: Vec<String> = matrix.iter().map(|v| v.to_string()).collect();
                let shape = match mesh_id(p.shape) {
                    Some(id) => format!("mesh {id}"),
                    None => p.shape.name().to_owned(),
                };
                writeln!(w, "{shape} depth {} node {} matrix [{}]", p.depth, node, numbers.join(", "))?;
            }
        }
        if as_json {
            w.write_all(b"\n]\n")?;
        }
        w.flush()
    };
    match write(&mut w) {
        Ok(()) => Ok(ExitCode::SUCCESS),
        // A closed pipe (`| head`) ends quietly.
        Err(e) => Err(e.into()),
    }
}

fn export(
    path: &Path,
    output: &Path,
    format: Option<Format>,
    layout: LayoutArg,
    colors: ColorsArg,
    units_of: Option<&str>,
) -> Result<ExitCode, Failure> {
    let format = match format {
        Some(f) => f,
        None => match output.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
            Some("glb") => Format::Glb,
            Some("gltf") => Format::Gltf,
            Some("py") => Format::Maya,
            _ => {
                return Err(Failure::Message(format!(
                    "cannot tell the format of {} from its extension; use --format glb|gltf|maya",
                    output.display()
                )));
            }
        },
    };
    let doc = load(path)?;
    let compiled = compile_document(path, &doc)?;
    let frame = match units_of {
        None => glam::Mat4::IDENTITY,
        Some(id) => match doc.asset(id) {
            Some(asset) => asset.mesh().fit().to_file(),
            None => {
                let ids: Vec<&str> = doc.assets.iter().map(|a| a.id.as_str()).collect();
                let known =
                    if ids.is_empty() { "it has none".to_owned() } else { format!("it has {}", ids.join(", ")) };
                return Err(Failure::Message(format!("{}: no asset `{id}` ({known})", path.display())));
            }
        },
    };
    let mesh_names: Vec<String> = doc.assets.iter().map(|a| a.name.clone()).collect();
    let doc_name = doc.name.clone();
    let (out, _) = evaluate(&compiled);
    // The nodes by their ids (what traces a placement back) and by the
    // artist's names (what the file's nodes are called), as the editor's export.
    let (ids, labels) = doc.ids_and_labels(&compiled.origins);
    let name = if doc_name.is_empty() {
        path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default()
    } else {
        doc_name
    };
    let scene = greeble_gltf::Scene {
        name: &name,
        instances: &out.instances,
        origin_ids: &ids,
        origin_labels: &labels,
        meshes: compiled.program.meshes(),
        mesh_names: &mesh_names,
        frame,
        materials: compiled.program.materials(),
        mesh_materials: &compiled.mesh_materials,
    };
    let options = greeble_gltf::gltf::Options {
        layout: match layout {
            LayoutArg::Instanced => greeble_gltf::gltf::Layout::Instanced,
            LayoutArg::Nodes => greeble_gltf::gltf::Layout::Nodes,
        },
        materials: match colors {
            ColorsArg::Material => greeble_gltf::gltf::Materials::FromDocument,
            ColorsArg::Shape => greeble_gltf::gltf::Materials::PerShape,
            ColorsArg::Depth => greeble_gltf::gltf::Materials::PerDepth,
        },
        ..Default::default()
    };
    let start = Instant::now();
    let written = match format {
        Format::Glb => {
            atomic_write(output, |f| greeble_gltf::gltf::write_glb(&scene, &options, f).map(|s| s.placements))
        }
        Format::Maya => atomic_write(output, |f| greeble_gltf::maya::write_script(&scene, f)),
        Format::Gltf => {
            let bin_path = output.with_extension("bin");
            let bin_uri = bin_path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
            atomic_write(&bin_path, |bin| {
                atomic_write(output, |json| {
                    greeble_gltf::gltf::write_gltf(&scene, &options, json, &mut *bin, &bin_uri).map(|s| s.placements)
                })
                .map_err(|f| match f {
                    Failure::Message(m) => std::io::Error::other(m),
                    Failure::ClosedOutput => std::io::Error::from(std::io::ErrorKind::BrokenPipe),
                })
            })
        }
    }?;
    eprintln!(
        "greeble: wrote {} placements to {} in {:.0} ms",
        written,
        output.display(),
        start.elapsed().as_secs_f64() * 1e3
    );
    Ok(ExitCode::SUCCESS)
}

/// Writes through a temporary file beside `path` and renames it into place,
/// so that a failure never leaves a half-written file at `path`.
fn atomic_write<T>(path: &Path, write: impl FnOnce(&mut std::fs::File) -> std::io::Result<T>) -> Result<T, Failure> {
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let file_name =
        path.file_name().ok_or_else(|| Failure::Message(format!("{} is not a file path", path.display())))?;
    let temp = dir.join(format!(".{}.greeble-{}.tmp", file_name.to_string_lossy(), std::process::id()));
    let result = std::fs::File::create(&temp)
        .and_then(|mut file| {
            let value = write(&mut file)?;
            file.sync_all()?;
            Ok(value)
        })
        .and_then(|value| std::fs::rename(&temp, path).map(|()| value));
    result.map_err(|e| {
        let _ = std::fs::remove_file(&temp);
        Failure::Message(format!("cannot write {}: {e}", path.display()))
    })
}

fn parse_camera(text: &str) -> Result<[f32; 3], String> {
    let parts: Vec<f32> =
        text.split(',').map(|p| p.trim().parse::<f32>()).collect::<Result<_, _>>().map_err(|e| format!("{e}"))?;
    match parts.as_slice() {
        [yaw, pitch, distance] if parts.iter().all(|v| v.is_finite()) && *distance > 0.0 => {
            Ok([*yaw, *pitch, *distance])
        }
        _ => Err("expected yaw,pitch,distance: three finite numbers, distance > 0".into()),
    }
}

fn render(
    path: &Path,
    output: &Path,
    size: [u32; 2],
    camera: Option<[f32; 3]>,
    colors: ColorsArg,
) -> Result<ExitCode, Failure> {
    let compiled = compile(path)?;
    let (out, _) = evaluate(&compiled);
    let mut offscreen = greeble_render::Offscreen::new().map_err(|e| Failure::Message(e.to_string()))?;
    let pixels = render_pixels(&mut offscreen, &compiled, &out, size, camera, colors)?;
    write_png(output, size, &pixels)?;
    eprintln!("greeble: rendered {} instances to {} on {}", out.instances.len(), output.display(), offscreen.adapter());
    Ok(ExitCode::SUCCESS)
}

/// An evaluation drawn offscreen (RGBA pixels), the camera framing the
/// whole scene unless `camera` (yaw, pitch, distance) says where it is.
fn render_pixels(
    offscreen: &mut greeble_render::Offscreen,
    compiled: &Compiled,
    out: &Evaluation,
    size: [u32; 2],
    camera: Option<[f32; 3]>,
    colors: ColorsArg,
) -> Result<Vec<u8>, Failure> {
    use greeble_render::{ColorScheme, OrbitCamera, ViewStyle};
    offscreen.set_meshes(compiled.program.meshes());
    offscreen.set_materials(compiled.program.materials(), &compiled.mesh_materials);
    offscreen.update(&out.instances).map_err(|e| Failure::Message(e.to_string()))?;
    let bounds =
        out.instances.bounds().unwrap_or(greeble::Aabb { min: glam::Vec3::splat(-1.0), max: glam::Vec3::splat(1.0) });
    let aspect = size[0] as f32 / size[1].max(1) as f32;
    let view = match camera {
        Some([yaw, pitch, distance]) => {
            OrbitCamera::new(bounds.centre(), yaw.to_radians(), pitch.to_radians(), distance)
        }
        None => {
            let mut c = OrbitCamera::default();
            c.frame(&bounds, aspect);
            c
        }
    };
    let style = ViewStyle {
        colors: match colors {
            ColorsArg::Material => ColorScheme::Material,
            ColorsArg::Shape => ColorScheme::Shape,
            ColorsArg::Depth => ColorScheme::Depth,
        },
        ..ViewStyle::default()
    };
    offscreen.render(&view, size[0], size[1], &style).map_err(|e| Failure::Message(e.to_string()))
}

/// Writes RGBA pixels as an sRGB PNG, atomically.
fn write_png(output: &Path, size: [u32; 2], pixels: &[u8]) -> Result<(), Failure> {
    atomic_write(output, |file| {
        let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), size[0], size[1]);
        encoder.set_color(png::ColorType::Rgba);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
        let mut writer = encoder.write_header().map_err(std::io::Error::other)?;
        writer.write_image_data(pixels).map_err(std::io::Error::other)?;
        writer.finish().map_err(std::io::Error::other)
    })
}

fn vary(
    path: &Path,
    with: &[PathBuf],
    settings: &greeble_graph::variations::VariationSettings,
    output: &Path,
    sheet: bool,
) -> Result<ExitCode, Failure> {
    let mut parents = vec![load(path)?];
    for other in with {
        parents.push(load(other)?);
    }
    let lines = variations::write(&parents, settings, output, sheet)
        .map_err(|e| Failure::Message(format!("{}: {e}", path.display())))?;
    for line in lines {
        say!("{line}");
    }
    Ok(ExitCode::SUCCESS)
}

fn import(mesh: &Path, into: &Path, id: Option<&str>, per_mesh: bool) -> Result<ExitCode, Failure> {
    let bytes = std::fs::read(mesh).map_err(|e| Failure::Message(format!("cannot read {}: {e}", mesh.display())))?;
    let file_name = mesh.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let grouping = if per_mesh { greeble_import::Grouping::PerMesh } else { greeble_import::Grouping::WholeFile };
    let mut assets = greeble_import::read_assets(&file_name, &bytes, grouping)
        .map_err(|e| Failure::Message(format!("{}: {e}", mesh.display())))?;
    let doc = if into.exists() {
        load(into)?
    } else {
        eprintln!("greeble: {} does not exist; creating it", into.display());
        let stem = into.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        Document::new(&stem)
    };
    if let Some(id) = id {
        let several = assets.len() > 1;
        for asset in &mut assets {
            asset.id = if several { format!("{id}-{}", asset.id) } else { id.to_owned() };
            if doc.asset(&asset.id).is_some() {
                return Err(Failure::Message(format!(
                    "{}: the document already has an asset `{}`; choose another --id",
                    into.display(),
                    asset.id
                )));
            }
        }
    }
    let before = doc.assets.len();
    let applied = doc
        .apply(greeble_graph::Edit::AddAssets(assets), None, &[])
        .map_err(|e| Failure::Message(format!("{}: {e}", into.display())))?;
    let added = &applied.document.assets[before..];
    atomic_write(into, |file| file.write_all(applied.document.to_json().as_bytes()))?;
    if added.is_empty() {
        eprintln!("greeble: {} already holds the meshes of {}", into.display(), mesh.display());
    }
    for asset in added {
        eprintln!(
            "greeble: added asset `{}` ({} triangles) from {} to {}",
            asset.id,
            asset.triangle_count(),
            mesh.display(),
            into.display()
        );
    }
    Ok(ExitCode::SUCCESS)
}

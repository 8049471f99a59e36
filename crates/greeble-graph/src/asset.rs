//! The meshes a document carries (its `assets`, `docs/format.md`): each
//! asset's geometry as its importer read it, the compact encoding written
//! to the file (base64 of little-endian numbers), and the core
//! [`MeshAsset`] built from it once, shared by every copy of the document
//! (the undo history holds many).
//!
//! An asset is kept as read, not as fitted, so that what is saved loads
//! again unchanged and an export can put it back in its own units.
//!
//! A document crosses to the evaluation worker as JSON on every edit, so
//! both ways are cached: an asset's encoding is made once, and reading an
//! encoding seen recently (the same strings, compared in full) reuses its
//! geometry and core mesh instead of decoding and fitting it again.

use std::sync::{Arc, Mutex, OnceLock};

use base64::Engine;
use base64::engine::general_purpose::STANDARD;
use greeble::{MeshAsset, MeshError, MeshSource};
use serde_json::{Map, Value, json};

/// At most this many bytes of geometry (positions, normals, indices and
/// polygons, decoded) in one document's assets together.
pub const MAX_ASSET_BYTES: usize = 32 * 1024 * 1024;

/// A mesh as an importer read it, in the file's own units and position
/// (its node transforms applied).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MeshData {
    pub positions: Vec<[f32; 3]>,
    /// Three per triangle.
    pub indices: Vec<u32>,
    /// One per position, when the file has them (computed otherwise).
    pub normals: Option<Vec<[f32; 3]>>,
    /// The file's polygons as runs of consecutive triangles (OBJ faces).
    pub polygons: Option<Vec<u32>>,
    /// The material's base colour (linear RGBA): the asset's own look.
    pub base_colour: Option<[f32; 4]>,
    /// The material's metallic and roughness factors, each in [0, 1].
    pub metallic_roughness: Option<[f32; 2]>,
}

impl MeshData {
    /// The decoded size, counted against [`MAX_ASSET_BYTES`].
    pub fn bytes(&self) -> usize {
        let positions = 12 * self.positions.len();
        let normals = 12 * self.normals.as_ref().map_or(0, Vec::len);
        let indices = 4 * self.indices.len() + 4 * self.polygons.as_ref().map_or(0, Vec::len);
        positions + normals + indices
    }
}

/// One mesh of a document.
#[derive(Clone, Debug)]
pub struct Asset {
    /// How detail nodes name it (`"shape": {"mesh": ID}`).
    pub id: String,
    /// What the artist calls it.
    pub name: String,
    /// The file it was imported from (a name, not a path).
    pub source: String,
    geometry: Arc<Geometry>,
}

#[derive(Debug)]
struct Geometry {
    data: MeshData,
    mesh: Arc<MeshAsset>,
    encoded: OnceLock<Encoded>,
}

/// The base64 fields of an asset's JSON.
#[derive(Clone, Debug, PartialEq, Eq)]
struct Encoded {
    positions: String,
    normals: Option<String>,
    indices: String,
    polygons: Option<String>,
}

impl Encoded {
    fn of(data: &MeshData) -> Encoded {
        Encoded {
            positions: encode_f32s(data.positions.as_flattened()),
            normals: data.normals.as_ref().map(|n| encode_f32s(n.as_flattened())),
            indices: encode_u32s(&data.indices),
            polygons: data.polygons.as_ref().map(|p| encode_u32s(p)),
        }
    }
    fn len(&self) -> usize {
        self.positions.len()
            + self.indices.len()
            + self.normals.as_ref().map_or(0, String::len)
            + self.polygons.as_ref().map_or(0, String::len)
    }
}

/// Geometry read recently, by its encoding; at most this many bytes of
/// encodings are kept (the oldest go first).
const READ_CACHE_BYTES: usize = 2 * MAX_ASSET_BYTES;

/// An asset's material as its file gave it: base colour, metallic and roughness.
type FileLook = (Option<[f32; 4]>, Option<[f32; 2]>);

/// An encoding, its file's material, and the geometry read from them.
type CacheEntry = (Encoded, FileLook, Arc<Geometry>);

fn read_cache() -> &'static Mutex<Vec<CacheEntry>> {
    static CACHE: OnceLock<Mutex<Vec<CacheEntry>>> = OnceLock::new();
    CACHE.get_or_init(|| Mutex::new(Vec::new()))
}

/// Why an asset cannot be made or read.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum AssetError {
    #[error("{0}")]
    Mesh(#[from] MeshError),
    #[error("`{field}` is not valid: {reason}")]
    Encoding { field: &'static str, reason: String },
    #[error("the assets hold {} MB of geometry, more than the {} MB a document may hold", .bytes / (1024 * 1024), MAX_ASSET_BYTES / (1024 * 1024))]
    TooLarge { bytes: usize },
}

impl PartialEq for Asset {
    fn eq(&self, other: &Asset) -> bool {
        self.id == other.id
            && self.name == other.name
            && self.source == other.source
            && (Arc::ptr_eq(&self.geometry, &other.geometry) || self.geometry.data == other.geometry.data)
    }
}

impl Asset {
    /// Checks the geometry (finite, indices in range, at most
    /// [`greeble::MAX_MESH_TRIANGLES`]) and builds its core mesh. An id or
    /// name longer than a document's texts may be (a file's mesh names are
    /// the file's to choose) is cut to [`crate::MAX_TEXT_CHARS`] characters,
    /// the source to [`crate::MAX_NOTE_CHARS`].
    pub fn new(id: String, name: String, source: String, data: MeshData) -> Result<Asset, AssetError> {
        let cut = |text: String, max: usize| match text.char_indices().nth(max) {
            Some((end, _)) => text[..end].to_owned(),
            None => text,
        };
        let (id, name) = (cut(id, crate::MAX_TEXT_CHARS), cut(name, crate::MAX_TEXT_CHARS));
        let source = cut(source, crate::MAX_NOTE_CHARS);
        if data.bytes() > MAX_ASSET_BYTES {
            return Err(AssetError::TooLarge { bytes: data.bytes() });
        }
        let mesh = MeshAsset::new(MeshSource {
            positions: &data.positions,
            indices: &data.indices,
            normals: data.normals.as_deref(),
            polygons: data.polygons.as_deref(),
        })?;
        let geometry = Geometry { data, mesh: Arc::new(mesh), encoded: OnceLock::new() };
        Ok(Asset { id, name, source, geometry: Arc::new(geometry) })
    }

    /// The fitted core mesh, shared.
    pub fn mesh(&self) -> &Arc<MeshAsset> {
        &self.geometry.mesh
    }

    /// Its file's material as far as Greeble keeps it (base colour, metallic, roughness):
    /// what its placements look like where their node's material is silent.
    pub fn own_material(&self) -> greeble::Material {
        let data = &self.geometry.data;
        let color = data.base_colour.map(|[r, g, b, _]| [r, g, b].map(|c| c.clamp(0.0, 1.0)));
        let [metallic, roughness] = data.metallic_roughness.map_or([None; 2], |f| f.map(|v| Some(v.clamp(0.0, 1.0))));
        greeble::Material { color, metallic, roughness, ..greeble::Material::default() }
    }

    /// The geometry as imported.
    pub fn data(&self) -> &MeshData {
        &self.geometry.data
    }

    pub fn triangle_count(&self) -> usize {
        self.geometry.data.indices.len() / 3
    }

    /// The asset as its JSON object.
    pub(crate) fn to_value(&self) -> Value {
        let data = self.data();
        let encoded = self.geometry.encoded.get_or_init(|| Encoded::of(data));
        let mut map = Map::new();
        map.insert("id".into(), json!(self.id));
        map.insert("name".into(), json!(self.name));
        map.insert("source".into(), json!(self.source));
        map.insert("positions".into(), json!(encoded.positions));
        if let Some(normals) = &encoded.normals {
            map.insert("normals".into(), json!(normals));
        }
        map.insert("indices".into(), json!(encoded.indices));
        if let Some(polygons) = &encoded.polygons {
            map.insert("polygons".into(), json!(polygons));
        }
        if let Some(colour) = data.base_colour {
            // Each component as its shortest decimal, which reads back as the same f32.
            let shortest = colour.map(|c| c.to_string().parse::<f64>().unwrap_or(0.0));
            map.insert("base_colour".into(), json!(shortest));
        }
        if let Some(factors) = data.metallic_roughness {
            let shortest = factors.map(|c| c.to_string().parse::<f64>().unwrap_or(0.0));
            map.insert("metallic_roughness".into(), json!(shortest));
        }
        Value::Object(map)
    }

    /// Reads an asset's JSON object; `budget` is the geometry bytes the
    /// document may still hold.
    pub(crate) fn from_value(value: Value, budget: usize) -> Result<Asset, (Option<String>, String)> {
        let Value::Object(mut map) = value else { return Err((None, "an asset must be an object".into())) };
        let id = match map.remove("id") {
            Some(Value::String(id)) if !id.is_empty() => id,
            _ => return Err((None, "the asset has no string `id`".into())),
        };
        let fail = |message: String| (Some(id.clone()), message);
        let text = |map: &mut Map<String, Value>, field: &str, required: bool| match map.remove(field) {
            Some(Value::String(s)) => Ok(Some(s)),
            None if !required => Ok(None),
            None => Err(format!("no `{field}`")),
            Some(_) => Err(format!("`{field}` must be a string")),
        };
        let name = text(&mut map, "name", false).map_err(fail)?.unwrap_or_else(|| id.clone());
        let source = text(&mut map, "source", false).map_err(fail)?.unwrap_or_default();
        // Every encoded field's decoded size is known from its length: refuse before decoding.
        let encoded = ["positions", "normals", "indices", "polygons"]
            .iter()
            .filter_map(|f| map.get(*f).and_then(Value::as_str).map(|s| s.len() / 4 * 3))
            .sum::<usize>();
        if encoded > budget {
            return Err(fail(format!(
                "the assets hold more than the {} MB of geometry a document may hold",
                MAX_ASSET_BYTES / (1024 * 1024)
            )));
        }
        let encoded = Encoded {
            positions: text(&mut map, "positions", true).map_err(fail)?.unwrap_or_default(),
            normals: text(&mut map, "normals", false).map_err(fail)?,
            indices: text(&mut map, "indices", true).map_err(fail)?.unwrap_or_default(),
            polygons: text(&mut map, "polygons", false).map_err(fail)?,
        };
        let base_colour = match map.remove("base_colour") {
            None => None,
            Some(v) => {
                let colour: [f32; 4] =
                    serde_json::from_value(v).map_err(|e| fail(format!("base_colour: {e} (expected [r, g, b, a])")))?;
                if !colour.iter().all(|c| c.is_finite()) {
                    return Err(fail("base_colour: the components must be finite".into()));
                }
                Some(colour)
            }
        };
        let metallic_roughness = match map.remove("metallic_roughness") {
            None => None,
            Some(v) => {
                let factors: [f32; 2] = serde_json::from_value(v)
                    .map_err(|e| fail(format!("metallic_roughness: {e} (expected [metallic, roughness])")))?;
                if !factors.iter().all(|c| (0.0..=1.0).contains(c)) {
                    return Err(fail("metallic_roughness: the factors must be in [0, 1]".into()));
                }
                Some(factors)
            }
        };
        if let Some(key) = map.keys().next() {
            return Err(fail(format!("unknown asset field `{key}`")));
        }
        let look = (base_colour, metallic_roughness);
        if let Some(geometry) = cached(&encoded, look) {
            return Ok(Asset { id, name, source, geometry });
        }
        let decode = || -> Result<MeshData, AssetError> {
            Ok(MeshData {
                positions: decode_vec3s("positions", &encoded.positions)?,
                normals: encoded.normals.as_deref().map(|s| decode_vec3s("normals", s)).transpose()?,
                indices: decode_u32s("indices", &encoded.indices)?,
                polygons: encoded.polygons.as_deref().map(|s| decode_u32s("polygons", s)).transpose()?,
                base_colour,
                metallic_roughness,
            })
        };
        let data = decode().map_err(|e| fail(e.to_string()))?;
        let asset = Asset::new(id.clone(), name, source, data).map_err(|e| fail(e.to_string()))?;
        remember(encoded, look, &asset.geometry);
        Ok(asset)
    }
}

/// The geometry of an encoding read recently, if any.
fn cached(encoded: &Encoded, look: FileLook) -> Option<Arc<Geometry>> {
    let cache = read_cache().lock().ok()?;
    cache.iter().find(|(e, c, _)| e == encoded && *c == look).map(|(_, _, g)| g.clone())
}

/// Keeps an encoding and its geometry for the next read of the same document.
fn remember(encoded: Encoded, look: FileLook, geometry: &Arc<Geometry>) {
    let Ok(mut cache) = read_cache().lock() else { return };
    let _ = geometry.encoded.set(encoded.clone());
    cache.push((encoded, look, geometry.clone()));
    while cache.iter().map(|(e, _, _)| e.len()).sum::<usize>() > READ_CACHE_BYTES && cache.len() > 1 {
        cache.remove(0);
    }
}

fn encode_f32s(values: &[f32]) -> String {
    let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
    STANDARD.encode(bytes)
}

fn encode_u32s(values: &[u32]) -> String {
    let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
    STANDARD.encode(bytes)
}

fn decode_words(field: &'static str, text: &str, per_item: usize) -> Result<Vec<[u8; 4]>, AssetError> {
    let bytes =
        STANDARD.decode(text).map_err(|e| AssetError::Encoding { field, reason: format!("not base64 ({e})") })?;
    if bytes.len() % (4 * per_item) != 0 {
        let reason = format!("{} bytes is not a whole number of {}-byte items", bytes.len(), 4 * per_item);
        return Err(AssetError::Encoding { field, reason });
    }
    Ok(bytes.chunks_exact(4).map(|c| [c[0], c[1], c[2], c[3]]).collect())
}

fn decode_vec3s(field: &'static str, text: &str) -> Result<Vec<[f32; 3]>, AssetError> {
    let words = decode_words(field, text, 3)?;
    Ok(words.chunks_exact(3).map(|c| [0, 1, 2].map(|k| f32::from_le_bytes(c[k]))).collect())
}

fn decode_u32s(field: &'static str, text: &str) -> Result<Vec<u32>, AssetError> {
    Ok(decode_words(field, text, 1)?.into_iter().map(u32::from_le_bytes).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn triangle() -> MeshData {
        MeshData {
            positions: vec![[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 1.0, 0.5]],
            indices: vec![0, 1, 2],
            normals: None,
            polygons: Some(vec![1]),
            base_colour: Some([0.5, 0.25, 1.0, 1.0]),
            metallic_roughness: Some([0.0, 0.8]),
        }
    }

    #[test]
    fn an_asset_reads_back_as_written_bit_for_bit() {
        let asset = Asset::new("tri".into(), "Triangle".into(), "tri.obj".into(), triangle()).unwrap();
        let value = asset.to_value();
        // 3 positions of 12 bytes: 36 bytes, 48 base64 characters.
        assert_eq!(value["positions"].as_str().map(str::len), Some(48));
        let back = Asset::from_value(value, MAX_ASSET_BYTES).unwrap();
        assert_eq!(back, asset);
        assert_eq!(back.data().positions[2], [0.0, 1.0, 0.5]);
    }

    #[test]
    fn damaged_assets_are_refused_with_the_field_named() {
        let asset = Asset::new("tri".into(), "Triangle".into(), String::new(), triangle()).unwrap();
        let mut value = asset.to_value();
        value["indices"] = json!(encode_u32s(&[0])); // one index: not a triangle
        let (id, message) = Asset::from_value(value.clone(), MAX_ASSET_BYTES).unwrap_err();
        assert_eq!(id.as_deref(), Some("tri"));
        assert!(message.contains("whole triangles"), "{message}");
        value["indices"] = json!("not base64!");
        assert!(Asset::from_value(value.clone(), MAX_ASSET_BYTES).unwrap_err().1.contains("`indices` is not valid"));
        value["indices"] = json!(encode_u32s(&[0, 1, 7]));
        let message = Asset::from_value(value.clone(), MAX_ASSET_BYTES).unwrap_err().1;
        assert!(message.contains("7"), "{message}");
        assert!(Asset::from_value(asset.to_value(), 10).unwrap_err().1.contains("MB of geometry"));
    }
}

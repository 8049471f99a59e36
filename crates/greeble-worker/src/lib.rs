//! # greeble-worker: evaluation off the UI thread
//!
//! The editor must not freeze while a large document evaluates, so the
//! evaluation runs elsewhere: in the browser in a web worker (`web/worker.js`
//! runs the editor's module, of which this crate's exports are part), natively
//! in a thread. Both run [`evaluate`]; the result travels back as
//! one binary message ([`encode`] / [`decode`]): a JSON header (problems,
//! origins and their instance counts, materials, report, counts) followed by each shape's matrices, infos and
//! sequence numbers as raw little-endian bytes, so that a million instances
//! cross as one transferable buffer without any per-number parsing.

use glam::Mat4;
use greeble::{EvalReport, Evaluation, InstanceInfo, Instances, Material, Shape, ShapeBatch};
use greeble_graph::{Document, NodeRef, Problem, ProblemKind};
use serde::{Deserialize, Serialize};

/// What evaluating a document gave.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// Every problem of the document (errors when it does not compile, else
    /// warnings), and what the evaluation itself found (a cut, a deadline).
    pub problems: Vec<Problem>,
    /// The instances, when the document compiled.
    pub evaluated: Option<Evaluated>,
}

impl Outcome {
    /// The evaluation was stopped (its deadline, or a cancel) before it ended.
    pub fn stopped(&self) -> bool {
        self.evaluated.is_none() && self.problems.iter().any(|p| p.kind == ProblemKind::Evaluation)
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Evaluated {
    pub evaluation: Evaluation,
    /// For each instance origin, the document node that made it.
    pub origins: Vec<NodeRef>,
    /// For each instance origin, how many instances it made (counted here,
    /// off the UI thread, which shows them on the nodes).
    pub origin_counts: Vec<usize>,
    /// The program's material table ([`InstanceInfo::material`] indexes it from 1).
    pub materials: Vec<Material>,
    /// Each mesh's own material, by mesh index.
    pub mesh_materials: Vec<Material>,
    /// Compilation and evaluation together.
    pub eval_ms: f64,
}

/// The default deadline of an evaluation.
pub const DEFAULT_DEADLINE_MS: f64 = 10_000.0;

/// How an evaluation is bounded besides the document's own settings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Limits {
    /// At most this many instances, whatever the document's budget asks
    /// (the browser's budget); the document's budget when `None`.
    pub max_instances: Option<u64>,
    /// Evaluation stops after this long (milliseconds of `now_ms`).
    pub deadline_ms: f64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits { max_instances: None, deadline_ms: DEFAULT_DEADLINE_MS }
    }
}

/// Compiles and evaluates `document` within `limits`; `now_ms` is the
/// clock, and `cancel` (when given) stops the evaluation when set.
pub fn evaluate(
    document: &Document,
    limits: &Limits,
    now_ms: impl Fn() -> f64,
    cancel: Option<&std::sync::atomic::AtomicBool>,
) -> Outcome {
    evaluate_reusing(document, limits, now_ms, cancel, Instances::new())
}

/// [`evaluate`] into `spare`, the instances of an earlier evaluation: its
/// memory is filled again, so that an evaluation no larger than the last
/// allocates nothing (the web worker keeps its last one for the next).
pub fn evaluate_reusing(
    document: &Document,
    limits: &Limits,
    now_ms: impl Fn() -> f64,
    cancel: Option<&std::sync::atomic::AtomicBool>,
    spare: Instances,
) -> Outcome {
    let start = now_ms();
    let compiled = match document.compile() {
        Ok(compiled) => compiled,
        Err(problems) => return Outcome { problems, evaluated: None },
    };
    let mut problems = compiled.warnings.clone();
    let mut options = compiled.options;
    if let Some(cap) = limits.max_instances
        && options.budget as u64 > cap
    {
        options.budget = cap as usize;
        let message = format!(
            "evaluated with at most {cap} instances here (the document asks for {}); raise the budget in the document settings to see more",
            document.settings.budget
        );
        problems.push(Problem::warning(ProblemKind::BudgetCapped, None, message));
    }
    let deadline = start + limits.deadline_ms;
    let mut interrupt = || now_ms() > deadline || cancel.is_some_and(|c| c.load(std::sync::atomic::Ordering::Relaxed));
    let mut instances = spare;
    let report = compiled.program.evaluate_into_interruptible(&options, &mut instances, &mut interrupt);
    if report.interrupted {
        // A cancel at the deadline (the editor's watchdog) is the deadline.
        let message = if now_ms() <= deadline {
            "the evaluation was stopped".to_owned()
        } else {
            format!(
                "the evaluation took longer than {:.0} s and was stopped; the viewport shows the last complete result",
                limits.deadline_ms / 1000.0
            )
        };
        problems.push(Problem::error(ProblemKind::Evaluation, None, message));
        return Outcome { problems, evaluated: None };
    }
    problems.extend(compiled.evaluation_problems(&report));
    let evaluation = Evaluation { instances, report };
    let eval_ms = now_ms() - start;
    let materials = compiled.program.materials().to_vec();
    let (origins, mesh_materials) = (compiled.origins, compiled.mesh_materials);
    let mut origin_counts = vec![0; origins.len()];
    for (_, batch) in evaluation.instances.batches() {
        for info in batch.info() {
            if let Some(count) = origin_counts.get_mut(info.origin as usize) {
                *count += 1;
            }
        }
    }
    let evaluated = Evaluated { evaluation, origins, origin_counts, materials, mesh_materials, eval_ms };
    Outcome { problems, evaluated: Some(evaluated) }
}

/// The message's JSON header.
#[derive(Serialize, Deserialize)]
struct Header {
    problems: Vec<Problem>,
    evaluated: Option<EvaluatedHeader>,
}

#[derive(Serialize, Deserialize)]
struct EvaluatedHeader {
    report: EvalReport,
    origins: Vec<NodeRef>,
    origin_counts: Vec<usize>,
    materials: Vec<Material>,
    mesh_materials: Vec<Material>,
    eval_ms: f64,
    /// Instances per shape, in [`Shape::slot`] order (primitives, then meshes).
    counts: Vec<usize>,
}

/// The outcome as one message: header length (u32 LE), header JSON, then per shape the raw lists.
pub fn encode(outcome: &Outcome) -> Vec<u8> {
    let parts = encoded_parts(outcome);
    let mut bytes = Vec::with_capacity(parts.iter().map(|p| p.len()).sum());
    parts.iter().for_each(|part| bytes.extend_from_slice(part));
    bytes
}

/// The message of [`encode`] as the pieces it is made of, in order (the
/// header, then slices of the instances' own memory), so that a caller can
/// copy them straight to where the message goes (the web worker: into the
/// buffer it transfers) without assembling them first.
pub fn encoded_parts(outcome: &Outcome) -> Vec<std::borrow::Cow<'_, [u8]>> {
    let header = Header {
        problems: outcome.problems.clone(),
        evaluated: outcome.evaluated.as_ref().map(|e| EvaluatedHeader {
            report: e.evaluation.report,
            origins: e.origins.clone(),
            origin_counts: e.origin_counts.clone(),
            materials: e.materials.clone(),
            mesh_materials: e.mesh_materials.clone(),
            eval_ms: e.eval_ms,
            counts: e.evaluation.instances.batches().map(|(_, batch)| batch.len()).collect(),
        }),
    };
    // The header is plain data with string keys: it always writes as JSON.
    let json = serde_json::to_vec(&header).unwrap_or_default();
    let mut head = Vec::with_capacity(4 + json.len());
    head.extend_from_slice(&(json.len() as u32).to_le_bytes());
    head.extend_from_slice(&json);
    let mut parts = vec![std::borrow::Cow::Owned(head)];
    if let Some(e) = &outcome.evaluated {
        for (_, batch) in e.evaluation.instances.batches() {
            parts.push(batch.transform_bytes().into());
            parts.push(bytemuck::cast_slice(batch.info()).into());
            parts.push(bytemuck::cast_slice(batch.sequence()).into());
        }
    }
    parts
}

/// Where a message is read from: bytes here, or (in the browser) the
/// buffer the worker transferred, read straight into the lists it holds.
pub trait MessageSource {
    /// How many bytes the message has.
    fn size(&self) -> usize;
    /// Copies `into.len()` bytes from `at` (both within [`MessageSource::size`]).
    fn read(&self, at: usize, into: &mut [u8]);
}

impl MessageSource for [u8] {
    fn size(&self) -> usize {
        self.len()
    }
    fn read(&self, at: usize, into: &mut [u8]) {
        into.copy_from_slice(&self[at..at + into.len()]);
    }
}

/// Reads a message made by [`encode`]; the error says what is wrong with it.
pub fn decode(bytes: &[u8]) -> Result<Outcome, String> {
    decode_from(bytes)
}

/// [`decode`] from any source, each list copied once, from the source into
/// its own typed memory.
pub fn decode_from<S: MessageSource + ?Sized>(source: &S) -> Result<Outcome, String> {
    let total = source.size();
    let mut at = 0usize;
    // Where the next `n` bytes are; every count names bytes that must
    // follow, so a lying count runs out of message before anything is made.
    let mut take = |n: usize| -> Result<usize, String> {
        let from = at;
        at = at.checked_add(n).filter(|&end| end <= total).ok_or("the evaluation message is cut short")?;
        Ok(from)
    };
    let mut four = [0u8; 4];
    source.read(take(4)?, &mut four);
    let len = u32::from_le_bytes(four) as usize;
    let json_at = take(len)?;
    let mut json = vec![0u8; len];
    source.read(json_at, &mut json);
    let header: Header =
        serde_json::from_slice(&json).map_err(|e| format!("the evaluation message's header is damaged: {e}"))?;
    let evaluated = match header.evaluated {
        None => None,
        Some(h) => {
            if h.counts.len() < Shape::PRIMITIVE_COUNT || h.counts.len() > total {
                return Err("the evaluation message has the wrong number of shapes".into());
            }
            let mut batches = vec![ShapeBatch::default(); h.counts.len()];
            for (batch, &count) in batches.iter_mut().zip(&h.counts) {
                let too_large = || "the evaluation message's counts are too large".to_owned();
                let from = take(count.checked_mul(64 + size_of::<InstanceInfo>() + 4).ok_or_else(too_large)?)?;
                let mut transforms = vec![Mat4::ZERO; count];
                let mut info = vec![<InstanceInfo as bytemuck::Zeroable>::zeroed(); count];
                let mut sequence = vec![0u32; count];
                let transform_bytes: &mut [u8] = bytemuck::cast_slice_mut(&mut transforms);
                source.read(from, transform_bytes);
                let info_at = from + count * 64;
                source.read(info_at, bytemuck::cast_slice_mut(&mut info));
                source.read(info_at + count * size_of::<InstanceInfo>(), bytemuck::cast_slice_mut(&mut sequence));
                *batch = ShapeBatch::from_parts(transforms, info, sequence)
                    .ok_or("the evaluation message's lists differ in length")?;
            }
            let evaluation = Evaluation { instances: Instances::from_batches(batches), report: h.report };
            Some(Evaluated {
                evaluation,
                origins: h.origins,
                origin_counts: h.origin_counts,
                materials: h.materials,
                mesh_materials: h.mesh_materials,
                eval_ms: h.eval_ms,
            })
        }
    };
    if at != total {
        return Err("the evaluation message has trailing bytes".into());
    }
    Ok(Outcome { problems: header.problems, evaluated })
}

/// The web worker's entry point: a document's JSON and the limits' JSON
/// in, a message from [`encode`] out, written straight into a JavaScript
/// buffer (which the worker transfers, not copies): into `spare`, the
/// buffer of an earlier message that the editor handed back once it had
/// read it, when that fits (see [`reuses_spare`]), else into a new one. The
/// instances are kept for the next evaluation to fill again.
#[cfg(target_arch = "wasm32")]
#[wasm_bindgen::prelude::wasm_bindgen]
pub fn evaluate_json(document: &str, limits: &str, spare: Option<js_sys::ArrayBuffer>) -> js_sys::Uint8Array {
    #[wasm_bindgen::prelude::wasm_bindgen]
    extern "C" {
        #[wasm_bindgen(js_namespace = performance)]
        fn now() -> f64;
    }
    thread_local! {
        /// The last evaluation's instances (their memory, to fill again).
        static SPARE: std::cell::RefCell<Instances> = std::cell::RefCell::new(Instances::new());
    }
    let limits: Limits = serde_json::from_str(limits).unwrap_or_default();
    let outcome = match Document::from_json(document) {
        Ok(doc) => evaluate_reusing(&doc, &limits, now, None, SPARE.take()),
        Err(e) => {
            let message = format!("the worker cannot read the document: {e}");
            Outcome { problems: vec![Problem::error(ProblemKind::Evaluation, None, message)], evaluated: None }
        }
    };
    let parts = encoded_parts(&outcome);
    let total: usize = parts.iter().map(|p| p.len()).sum();
    // A new buffer's memory is zeroed, and each of its pages faults in as
    // it is first written: for a million instances (80 MB) that cost as much
    // as the evaluation.
    let message = match spare {
        Some(buffer) if reuses_spare(buffer.byte_length() as usize, total) => {
            js_sys::Uint8Array::new_with_byte_offset_and_length(&buffer, 0, total as u32)
        }
        _ => {
            let buffer = js_sys::ArrayBuffer::new(message_capacity(total) as u32);
            js_sys::Uint8Array::new_with_byte_offset_and_length(&buffer, 0, total as u32)
        }
    };
    let mut at = 0u32;
    for part in &parts {
        let end = at + part.len() as u32;
        message.subarray(at, end).copy_from(part);
        at = end;
    }
    drop(parts);
    if let Some(evaluated) = outcome.evaluated {
        SPARE.set(evaluated.evaluation.instances);
    }
    message
}

/// Whether a handed-back buffer of `spare` bytes carries a message of
/// `needed`: it must hold it, and not be much bigger, so that a worker which
/// once sent a million instances does not keep their 80 MB for small
/// documents (a buffer dropped here is freed).
pub fn reuses_spare(spare: usize, needed: usize) -> bool {
    spare >= needed && spare <= needed.saturating_mul(4).max(1 << 20)
}

/// The size of a new buffer for a message of `needed` bytes: a little
/// more, so that it carries the next message too when that is a few bytes
/// longer (the header's numbers, such as `eval_ms`, change length from one
/// evaluation of the same document to the next) or holds a few more instances.
pub fn message_capacity(needed: usize) -> usize {
    (needed + needed / 64 + 4096).next_multiple_of(1 << 16)
}

/// Variants of `parents` (a JSON list of documents) made with `settings`
/// (JSON: `greeble_graph::variations::VariationSettings`), as the JSON
/// list `[{"document": ..., "changes": [...]}]`, each document as
/// [`Document::to_json`] writes it; or `{"error": "..."}`.
pub fn variations_json(parents: &str, settings: &str) -> String {
    let made = (|| -> Result<serde_json::Value, String> {
        let texts: Vec<serde_json::Value> =
            serde_json::from_str(parents).map_err(|e| format!("the parents are not a JSON list: {e}"))?;
        let parents = texts
            .iter()
            .map(|t| Document::from_json(&t.to_string()).map_err(|e| e.to_string()))
            .collect::<Result<Vec<_>, _>>()?;
        let settings: greeble_graph::variations::VariationSettings =
            serde_json::from_str(settings).map_err(|e| format!("the settings cannot be read: {e}"))?;
        let variants = greeble_graph::variations::variations(&parents, &settings).map_err(|e| e.to_string())?;
        Ok(variants
            .into_iter()
            .map(|v| serde_json::json!({ "document": v.document.to_json(), "changes": v.changes }))
            .collect())
    })();
    made.unwrap_or_else(|error| serde_json::json!({ "error": error })).to_string()
}

/// [`variations_json`] for the browser (and for the test that compares it
/// with the native command, byte for byte).
#[cfg(target_arch = "wasm32")]
#[wasm_bindgen::prelude::wasm_bindgen(js_name = variations_json)]
pub fn variations_json_for_js(parents: &str, settings: &str) -> String {
    variations_json(parents, settings)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn example(name: &str) -> Document {
        let path = format!("{}/../../assets/examples/{name}.json", env!("CARGO_MANIFEST_DIR"));
        Document::from_json(&std::fs::read_to_string(path).unwrap()).unwrap()
    }

    #[test]
    fn an_evaluation_crosses_the_message_unchanged() {
        for name in ["greebled-tower", "paper-fig2", "scifi-panel"] {
            let outcome = evaluate(&example(name), &Limits::default(), || 0.0, None);
            assert!(outcome.evaluated.as_ref().is_some_and(|e| !e.evaluation.instances.is_empty()), "{name}");
            let bytes = encode(&outcome);
            assert_eq!(decode(&bytes).unwrap(), outcome, "{name}");
            // A cut message is refused, never misread.
            assert!(decode(&bytes[..bytes.len() - 3]).is_err());
            assert!(decode(&bytes[..2]).is_err());
        }
    }

    #[test]
    fn evaluating_into_a_spare_gives_what_a_fresh_evaluation_gives() {
        let tower = example("greebled-tower");
        let fresh = evaluate(&tower, &Limits::default(), || 0.0, None);
        // The spare held a larger evaluation of another document.
        let spare = evaluate(&example("paper-fig2"), &Limits::default(), || 0.0, None).evaluated.unwrap();
        assert!(spare.evaluation.instances.len() > fresh.evaluated.as_ref().unwrap().evaluation.instances.len());
        let reused = evaluate_reusing(&tower, &Limits::default(), || 0.0, None, spare.evaluation.instances);
        assert_eq!(reused, fresh);
    }

    #[test]
    fn a_spare_buffer_is_reused_when_it_holds_the_message_and_is_not_much_bigger() {
        let million = 80_000_000;
        assert!(reuses_spare(million, million));
        assert!(reuses_spare(million, million / 2), "a smaller evaluation fits the same buffer");
        assert!(!reuses_spare(million - 1, million), "too small");
        assert!(!reuses_spare(million, 1_000), "a small message does not keep 80 MB");
        assert!(reuses_spare(1 << 20, 10), "small buffers are kept whatever the message");
        assert!(!reuses_spare(0, 1));
        // A new buffer carries the next, slightly longer message of the same document.
        for needed in [10, 5_000, million] {
            let capacity = message_capacity(needed);
            assert!(capacity >= needed + 4096, "{needed}: {capacity}");
            assert!(reuses_spare(capacity, needed) && reuses_spare(capacity, needed + 100), "{needed}: {capacity}");
        }
    }

    #[test]
    fn each_origin_counts_the_instances_it_made() {
        let evaluated = evaluate(&example("paper-fig3"), &Limits::default(), || 0.0, None).evaluated.unwrap();
        assert_eq!(evaluated.origin_counts.len(), evaluated.origins.len());
        assert_eq!(evaluated.origin_counts.iter().sum::<usize>(), evaluated.evaluation.instances.len());
        for (origin, &count) in evaluated.origin_counts.iter().enumerate() {
            let batches = evaluated.evaluation.instances.batches();
            let made: usize =
                batches.map(|(_, b)| b.info().iter().filter(|i| i.origin as usize == origin).count()).sum();
            assert_eq!(count, made, "origin {origin} ({:?})", evaluated.origins[origin]);
        }
    }

    #[test]
    fn variations_cross_as_json_documents_or_an_error() {
        let doc = example("paper-fig3");
        let parents = serde_json::json!([serde_json::from_str::<serde_json::Value>(&doc.to_json()).unwrap()]);
        let made: serde_json::Value =
            serde_json::from_str(&variations_json(&parents.to_string(), r#"{"count": 3, "seed": 5}"#)).unwrap();
        let settings = greeble_graph::variations::VariationSettings { count: 3, seed: 5, ..Default::default() };
        let native = greeble_graph::variations::variations(&[doc], &settings).unwrap();
        for (json, variant) in made.as_array().unwrap().iter().zip(&native) {
            assert_eq!(json["document"].as_str().unwrap(), variant.document.to_json());
        }
        let error: serde_json::Value = serde_json::from_str(&variations_json("[]", "{}")).unwrap();
        assert_eq!(error["error"], "there is no document to vary");
        let error: serde_json::Value = serde_json::from_str(&variations_json("[]", r#"{"counts": 3}"#)).unwrap();
        assert!(error["error"].as_str().unwrap().contains("unknown field `counts`"), "{error}");
    }

    #[test]
    fn problems_cross_when_nothing_compiles() {
        let mut doc = example("paper-fig3");
        doc.graph.wires.push(greeble_graph::Wire::new("cube-segment", "trunk"));
        let outcome = evaluate(&doc, &Limits::default(), || 0.0, None);
        assert!(outcome.evaluated.is_none());
        assert!(outcome.problems.iter().any(Problem::is_error));
        assert_eq!(decode(&encode(&outcome)).unwrap(), outcome);
    }
}

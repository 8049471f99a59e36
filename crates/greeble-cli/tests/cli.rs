//! The `greeble` command as a pipeline would run it.

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a test: a failure is a bug to see, with its message")]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use greeble_graph::Document;
use serde_json::Value;

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/examples").join(name)
}

fn greeble(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_greeble")).args(args).output().unwrap()
}

fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8(o.stderr.clone()).unwrap()
}

fn write(dir: &tempfile::TempDir, name: &str, text: &str) -> String {
    let path = dir.path().join(name);
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_owned()
}

#[test]
fn check_passes_examples_and_fails_invalid_documents_with_node_ids() {
    let ok = greeble(&["check", example("paper-fig2.json").to_str().unwrap()]);
    assert!(ok.status.success(), "{}", stderr(&ok));
    assert!(stdout(&ok).contains("ok (0 warning(s))"));

    let dir = tempfile::tempdir().unwrap();
    let bad = write(
        &dir,
        "bad.json",
        r#"{"format": "greeble", "version": 2, "nodes": [
        {"id": "root", "kind": "root"},
        {"id": "box", "kind": "detail", "shape": "cube", "selection": {"kind": "centre"}},
        {"id": "ring", "kind": "detail", "shape": "cube", "selection": {"kind": "cylinder_loop", "n": 6, "h": 0.5}},
        {"id": "broken", "kind": "detail", "shape": "cube", "selection": {"kind": "cylinder_loop", "n": -2, "h": 0}}
    ], "wires": [{"from": "root", "to": "box"}, {"from": "box", "to": "ring"}, {"from": "box", "to": "broken"}, {"from": "box", "to": "void"}]}"#,
    );
    let out = greeble(&["check", &bad]);
    assert_eq!(out.status.code(), Some(1));
    let text = stdout(&out);
    assert!(text.contains("node `broken`") && text.contains("negative"), "{text}");
    assert!(text.contains("node `box`") && text.contains("`void`"), "{text}");
    assert!(text.contains("2 error(s)"), "{text}");

    // Warnings alone pass.
    let warn = write(
        &dir,
        "warn.json",
        r#"{"format": "greeble", "version": 2, "nodes": [
        {"id": "root", "kind": "root"},
        {"id": "box", "kind": "detail", "shape": "cube", "selection": {"kind": "centre"}},
        {"id": "ring", "kind": "detail", "shape": "cube", "selection": {"kind": "cylinder_loop", "n": 6, "h": 0.5}}
    ], "wires": [{"from": "root", "to": "box"}, {"from": "box", "to": "ring"}]}"#,
    );
    let out = greeble(&["check", &warn]);
    assert!(out.status.success());
    assert!(stdout(&out).contains("warning: node `ring`"), "{}", stdout(&out));
}

#[test]
fn stats_json_is_one_object_with_the_counts() {
    let out = greeble(&["stats", example("paper-fig2.json").to_str().unwrap(), "--json"]);
    assert!(out.status.success());
    let text = stdout(&out);
    assert_eq!(text.trim().lines().count(), 1);
    let v: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["instances"], 631);
    assert_eq!(v["by_shape"]["cube"], 18);
    assert_eq!(v["by_shape"]["cylinder"], 121);
    assert_eq!(v["by_shape"]["sphere"], 492);
    assert_eq!(v["by_depth"], serde_json::json!([1, 6, 24, 120, 480]));
    assert_eq!(v["truncated"], false);
    assert!(v["eval_ms"].as_f64().unwrap() >= 0.0);
    assert_eq!(v["bounds"]["min"][1], -1.0);
    let human = stdout(&greeble(&["stats", example("paper-fig2.json").to_str().unwrap()]));
    assert!(human.contains("instances: 631") && human.contains("truncated: no"), "{human}");
}

#[test]
fn stats_reports_truncation_by_the_budget() {
    let text = std::fs::read_to_string(example("paper-fig2.json")).unwrap();
    let mut doc = Document::from_json(&text).unwrap();
    doc.settings.budget = 100;
    let dir = tempfile::tempdir().unwrap();
    let path = write(&dir, "small.json", &doc.to_json());
    let v: Value = serde_json::from_str(&stdout(&greeble(&["stats", &path, "--json"]))).unwrap();
    assert_eq!(v["instances"], 100);
    assert_eq!(v["truncated"], true);
}

#[test]
fn placements_json_lists_every_matrix_in_canonical_order() {
    let path = example("paper-fig2.json");
    let out = greeble(&["placements", path.to_str().unwrap(), "--json"]);
    assert!(out.status.success());
    let list: Vec<Value> = serde_json::from_str(&stdout(&out)).unwrap();
    let doc = Document::from_json(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let core: Vec<_> = doc.compile().unwrap().evaluate().instances.iter_canonical().collect();
    assert_eq!(list.len(), core.len());
    for (item, p) in list.iter().zip(&core) {
        assert_eq!(item["shape"], p.shape.name());
        assert_eq!(item["depth"], p.depth);
        let m: Vec<f32> = item["matrix"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap() as f32).collect();
        assert_eq!(m, p.transform.to_cols_array(), "the printed numbers round-trip exactly");
    }
    assert_eq!(list[1]["node"], "cubes");
    let human = stdout(&greeble(&["placements", path.to_str().unwrap()]));
    assert_eq!(human.lines().count(), 631);
    assert!(human.lines().next().unwrap().starts_with("cylinder depth 0 node trunk matrix [1, 0, 0, 0,"));
}

#[test]
fn bad_input_is_one_line_and_a_nonzero_exit() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (dir.path().join("missing.json").to_str().unwrap().to_owned(), "cannot read"),
        (write(&dir, "malformed.json", "{\"format\": \"greeble\", \"version\": "), "not valid JSON"),
        (
            write(&dir, "newer.json", r#"{"format": "greeble", "version": 99, "nodes": []}"#),
            "newer than this Greeble reads",
        ),
        (write(&dir, "other.json", r#"{"asset": {"version": "2.0"}}"#), "not a Greeble document"),
        (
            write(
                &dir,
                "invalid.json",
                r#"{"format": "greeble", "version": 2, "nodes": [{"id": "root", "kind": "root"}], "wires": [{"from": "root", "to": "x"}]}"#,
            ),
            "node `root`",
        ),
    ];
    for command in ["check", "stats", "placements"] {
        for (path, expected) in &cases {
            let out = greeble(&[command, path]);
            let err = stderr(&out);
            if command == "check" && expected == &"node `root`" {
                // check reports problems on stdout with exit 1.
                assert_eq!(out.status.code(), Some(1));
                assert!(stdout(&out).contains(expected));
                continue;
            }
            assert_eq!(out.status.code(), Some(1), "{command} {path}: {err}");
            assert_eq!(err.trim().lines().count(), 1, "{command} {path}: {err}");
            assert!(err.contains(expected), "{command} {path}: {err}");
            assert!(!err.contains("panicked") && !err.contains("backtrace"), "{err}");
        }
    }
}

#[test]
fn export_writes_each_format_and_never_leaves_half_a_file() {
    let dir = tempfile::tempdir().unwrap();
    let src = example("paper-fig3.json");
    let src = src.to_str().unwrap();
    for (name, magic) in [("a.glb", &b"glTF"[..]), ("b.gltf", b"{"), ("c.py", b"# Generated by Greeble")] {
        let out_path = dir.path().join(name);
        let out = greeble(&["export", src, "-o", out_path.to_str().unwrap()]);
        assert!(out.status.success(), "{}", stderr(&out));
        assert!(std::fs::read(&out_path).unwrap().starts_with(magic), "{name}");
    }
    assert!(dir.path().join("b.bin").exists(), ".gltf comes with its .bin");
    let nodes = dir.path().join("nodes.glb");
    assert!(
        greeble(&["export", src, "-o", nodes.to_str().unwrap(), "--layout", "nodes", "--colors", "depth"])
            .status
            .success()
    );
    let forced = dir.path().join("script.txt");
    assert!(greeble(&["export", src, "-o", forced.to_str().unwrap(), "--format", "maya"]).status.success());

    // Failures: an unknown extension, an invalid document, an unwritable place.
    let keep = dir.path().join("keep.glb");
    std::fs::write(&keep, b"previous export").unwrap();
    let invalid = write(
        &dir,
        "invalid.json",
        r#"{"format": "greeble", "version": 2, "nodes": [{"id": "root", "kind": "root"}], "wires": [{"from": "root", "to": "x"}]}"#,
    );
    for args in [
        vec!["export", src, "-o", dir.path().join("x.obj").to_str().unwrap()],
        vec!["export", &invalid, "-o", keep.to_str().unwrap()],
        vec!["export", src, "-o", dir.path().join("missing/dir/out.glb").to_str().unwrap()],
    ] {
        let out = greeble(&args);
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        assert_eq!(stderr(&out).trim().lines().count(), 1, "{}", stderr(&out));
    }
    assert_eq!(std::fs::read(&keep).unwrap(), b"previous export", "a failed export leaves the old file alone");
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.contains(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

#[test]
fn render_writes_a_png_or_says_there_is_no_adapter() {
    let dir = tempfile::tempdir().unwrap();
    let out_path = dir.path().join("fig2.png");
    let src = example("paper-fig2.json");
    let out = greeble(&[
        "render",
        src.to_str().unwrap(),
        "-o",
        out_path.to_str().unwrap(),
        "--width",
        "160",
        "--height",
        "90",
        "--camera",
        "30,-10,6",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let png = std::fs::read(&out_path).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    assert_eq!(u32::from_be_bytes(png[16..20].try_into().unwrap()), 160);
    assert_eq!(u32::from_be_bytes(png[20..24].try_into().unwrap()), 90);
    // A backend this machine cannot have: a clear one-line error, no file.
    let none = dir.path().join("none.png");
    let out = Command::new(env!("CARGO_BIN_EXE_greeble"))
        .args(["render", src.to_str().unwrap(), "-o", none.to_str().unwrap()])
        .env("WGPU_BACKEND", "dx12")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("no graphics adapter found"), "{}", stderr(&out));
    assert!(!none.exists());
    let bad = greeble(&["render", src.to_str().unwrap(), "-o", none.to_str().unwrap(), "--camera", "1,2"]);
    assert_eq!(bad.status.code(), Some(2), "clap reports a malformed --camera");
}

#[test]
fn link_prints_a_share_link_that_holds_the_document() {
    let out =
        greeble(&["link", example("greebled-tower.json").to_str().unwrap(), "--base", "https://greeble.example/app/"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let url = stdout(&out).trim().to_owned();
    let fragment = url.strip_prefix("https://greeble.example/app/#").expect("the base, then the fragment");
    let doc = greeble_graph::share::decode(fragment).unwrap();
    let original = Document::from_json(&std::fs::read_to_string(example("greebled-tower.json")).unwrap()).unwrap();
    assert_eq!(doc, original);
    let missing = greeble(&["link", "no-such-file.json"]);
    assert!(!missing.status.success());
    assert!(stderr(&missing).contains("no-such-file.json"));
}

#[test]
fn a_closed_output_ends_the_command_quietly() {
    // As `greeble placements FILE --json | head` does: the reader stops reading.
    for args in [vec!["placements", "--json"], vec!["check"], vec!["stats"]] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_greeble"))
            .args(&args)
            .arg(example("greebled-tower.json"))
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let out = child.wait_with_output().unwrap();
        assert!(out.status.success(), "{args:?}: {}", stderr(&out));
        assert_eq!(stderr(&out), "", "{args:?}: no message for a closed pipe");
    }
}

fn kit(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/kit").join(name).to_str().unwrap().to_owned()
}

#[test]
fn import_adds_meshes_atomically_and_migrates_the_document() {
    let dir = tempfile::tempdir().unwrap();
    // A version 2 document: importing rewrites it in the current version.
    let doc = write(
        &dir,
        "ship.json",
        r#"{"format": "greeble", "version": 2, "name": "ship", "nodes": [{"id": "root", "kind": "root"}], "wires": []}"#,
    );
    let o = greeble(&["import", &kit("hull.glb"), "--into", &doc, "--id", "hull"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("added asset `hull` (282 triangles)"), "{}", stderr(&o));
    let o = greeble(&["import", &kit("bolt.obj"), "--into", &doc]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&doc).unwrap();
    let loaded = Document::from_json(&text).unwrap();
    assert!(text.contains(&format!("\"version\": {}", greeble_graph::FORMAT_VERSION)));
    assert_eq!(loaded.assets.iter().map(|a| a.id.as_str()).collect::<Vec<_>>(), ["hull", "bolt"]);
    assert_eq!(loaded.asset("bolt").unwrap().source, "bolt.obj");
    // A taken id, a broken file and an unknown format are refused, and the document stays as it was.
    for args in [vec!["import", &kit("vent.obj"), "--into", &doc, "--id", "hull"], vec!["import", &doc, "--into", &doc]]
    {
        let o = greeble(&args);
        assert!(!o.status.success());
        assert_eq!(stderr(&o).lines().count(), 1, "{}", stderr(&o));
        assert_eq!(std::fs::read_to_string(&doc).unwrap(), text);
    }
    let broken = dir.path().join("broken.glb");
    std::fs::write(&broken, b"glTF\x02\x00\x00\x00\x10\x00\x00\x00").unwrap();
    let o = greeble(&["import", broken.to_str().unwrap(), "--into", &doc]);
    assert!(!o.status.success() && stderr(&o).contains("broken.glb"), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&doc).unwrap(), text);
    assert!(
        std::fs::read_dir(dir.path()).unwrap().all(|e| !e.unwrap().file_name().to_string_lossy().ends_with(".tmp"))
    );
}

#[test]
fn commands_work_on_documents_with_assets() {
    let hull = example("hull.json");
    let hull = hull.to_str().unwrap();
    let o = greeble(&["check", hull]);
    assert!(o.status.success(), "{}", stdout(&o));
    let stats: Value = serde_json::from_str(&stdout(&greeble(&["stats", hull, "--json"]))).unwrap();
    assert_eq!(stats["by_mesh"]["hull"], 1);
    assert!(stats["by_mesh"]["bolt"].as_u64().unwrap() > 100);
    let placements: Value = serde_json::from_str(&stdout(&greeble(&["placements", hull, "--json"]))).unwrap();
    let first = &placements[0];
    assert_eq!(
        (first["shape"].as_str(), first["mesh"].as_str(), first["node"].as_str()),
        (Some("mesh"), Some("hull"), Some("hull"))
    );
    assert_eq!(placements.as_array().unwrap().len() as u64, stats["instances"].as_u64().unwrap());
    let dir = tempfile::tempdir().unwrap();
    for out in ["hull.glb", "hull.py"] {
        let path = dir.path().join(out);
        let o = greeble(&["export", hull, "-o", path.to_str().unwrap(), "--units-of", "hull"]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let script = std::fs::read_to_string(dir.path().join("hull.py")).unwrap();
    assert!(
        script.contains("om.MFnMesh().create(") && script.contains("_place_mesh(0, 'Hull_0'"),
        "the Maya script builds and instances the meshes, named as the artist named their nodes"
    );
    let o = greeble(&["export", hull, "-o", dir.path().join("x.glb").to_str().unwrap(), "--units-of", "nothing"]);
    assert!(!o.status.success() && stderr(&o).contains("no asset `nothing`"), "{}", stderr(&o));
}

#[test]
fn variations_writes_the_variant_documents_and_a_labelled_contact_sheet() {
    let dir = tempfile::tempdir().unwrap();
    let src = example("greebled-tower.json");
    let run = |out: &std::path::Path, seed: &str| {
        greeble(&["variations", src.to_str().unwrap(), "-n", "5", "--seed", seed, "-o", out.to_str().unwrap()])
    };
    let (first, again) = (dir.path().join("a"), dir.path().join("b"));
    let out = run(&first, "7");
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(stdout(&out).lines().count(), 5, "a line per variant: {}", stdout(&out));
    assert!(stdout(&out).starts_with("variant-01.json: "), "{}", stdout(&out));
    for k in 1..=5 {
        let text = std::fs::read_to_string(first.join(format!("variant-{k:02}.json"))).unwrap();
        let doc = greeble_graph::Document::from_json(&text).unwrap();
        assert!(!doc.validate().iter().any(|p| p.is_error()), "variant {k}");
    }
    // Five tiles in a 3 x 2 grid of 256 x (192 + 22).
    let png = std::fs::read(first.join("contact-sheet.png")).unwrap();
    assert_eq!(u32::from_be_bytes(png[16..20].try_into().unwrap()), 3 * 256);
    assert_eq!(u32::from_be_bytes(png[20..24].try_into().unwrap()), 2 * (192 + 22));
    // The same seed writes the same documents.
    assert!(run(&again, "7").status.success());
    for k in 1..=5 {
        let name = format!("variant-{k:02}.json");
        assert_eq!(std::fs::read(first.join(&name)).unwrap(), std::fs::read(again.join(&name)).unwrap(), "{name}");
    }
    // Pins and bad strengths.
    let pinned = dir.path().join("pinned");
    let out = greeble(&[
        "variations",
        src.to_str().unwrap(),
        "-n",
        "3",
        "-o",
        pinned.to_str().unwrap(),
        "--no-sheet",
        "--pin",
        "core",
        "--jitter",
        "1",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(!pinned.join("contact-sheet.png").exists());
    let original = greeble_graph::Document::from_json(&std::fs::read_to_string(&src).unwrap()).unwrap();
    for k in 1..=3 {
        let text = std::fs::read_to_string(pinned.join(format!("variant-{k:02}.json"))).unwrap();
        let doc = greeble_graph::Document::from_json(&text).unwrap();
        assert_eq!(doc.graph.node("core"), original.graph.node("core"), "the pinned core stays");
    }
    let bad = greeble(&["variations", src.to_str().unwrap(), "-o", pinned.to_str().unwrap(), "--jitter", "2"]);
    assert_eq!(bad.status.code(), Some(1));
    assert!(stderr(&bad).contains("jitter strength 2 is not in [0, 1]"), "{}", stderr(&bad));
}

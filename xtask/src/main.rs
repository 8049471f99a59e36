//! Project automation, so that the README's commands work on a fresh
//! machine: each task installs what it needs (rustup targets, npm packages)
//! before using it.
//!
//! - `cargo xtask test`: every test of the workspace, the wasm32 build of
//!   the crates the web editor runs, and the checks that need Node.
//! - `cargo xtask serve`: builds the web editor and serves it on 127.0.0.1;
//!   `cargo xtask dist` only writes the static site to `dist/`.
//! - `cargo xtask bench-wasm`: the evaluation benchmark compiled to
//!   WebAssembly (wasm32-wasip1) and run under Node, beside the native run.
//! - `cargo xtask bench-web [frames | worker | export | start | floor]`: the
//!   web editor's benchmarks in headless Chromium, the first four by
//!   default: its frame and edit-to-frame times beside three.js drawing the
//!   same cubes (`BENCH_SIZES` picks the grids), the evaluation worker's
//!   calls of 1M placements, the nodes-layout export of 1M placements, and
//!   loads in a fresh browser timed to the first frame with geometry;
//!   `floor` times those loads against the same page starting a one-panel
//!   eframe app instead of the editor (the stack's own start).
//! - `cargo xtask fuzz [SECONDS]`: every fuzz target (`fuzz/`) under
//!   cargo-fuzz on the nightly toolchain for SECONDS each (default 60),
//!   starting from the seed corpus; findings are reported, never hidden.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "automation: a broken invariant fails the task with its message"
)]

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("test") => test(),
        Some("bench-wasm") => bench_wasm(),
        Some("bench-web") => bench_web(args.get(1).map(String::as_str)),
        Some("fuzz") => fuzz(args.get(1).and_then(|s| s.parse().ok()).unwrap_or(60)),
        Some("dist") => dist(&root().join("dist"), App::Editor).map(|_| ()),
        Some("serve") => dist(&root().join("dist"), App::Editor).and_then(|dir| serve(&dir)),
        _ => {
            eprintln!(
                "usage: cargo xtask <test | bench-wasm | bench-web [frames | worker | export | start | floor] | fuzz [SECONDS] | serve | dist>"
            );
            return ExitCode::from(2);
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("xtask: {message}");
            ExitCode::FAILURE
        }
    }
}

type Result = std::result::Result<(), String>;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("xtask lives in the workspace").to_path_buf()
}

/// Runs a command in the workspace root, failing with its name if it fails.
fn run(program: &str, args: &[&str]) -> Result {
    run_in(&root(), program, args)
}

fn run_in(dir: &Path, program: &str, args: &[&str]) -> Result {
    eprintln!("xtask: $ {program} {}", args.join(" "));
    let status = Command::new(program)
        .args(args)
        .current_dir(dir)
        .status()
        .map_err(|e| format!("cannot start {program}: {e}"))?;
    if status.success() { Ok(()) } else { Err(format!("`{program} {}` failed ({status})", args.join(" "))) }
}

fn cargo() -> String {
    std::env::var("CARGO").unwrap_or_else(|_| "cargo".into())
}

/// Adds a rustup target if rustup is there (a toolchain without rustup must
/// already have it).
fn ensure_target(target: &str) -> Result {
    let installed = Command::new("rustup").args(["target", "list", "--installed"]).output();
    match installed {
        Ok(out) if String::from_utf8_lossy(&out.stdout).lines().any(|l| l.trim() == target) => Ok(()),
        Ok(_) => run("rustup", &["target", "add", target]),
        Err(_) => Ok(()),
    }
}

/// Installs Debian packages that are missing (as root, as on CI).
fn ensure_apt_packages(packages: &[&str]) -> Result {
    let missing: Vec<&str> = packages
        .iter()
        .copied()
        .filter(|p| !Command::new("dpkg").args(["-s", p]).output().is_ok_and(|o| o.status.success()))
        .collect();
    if missing.is_empty() {
        return Ok(());
    }
    if Command::new("apt-get").arg("--version").output().is_err() {
        return Err(format!("missing packages {missing:?} and no apt-get to install them"));
    }
    run("apt-get", &["update", "-qq"])?;
    run("apt-get", &[&["install", "-y", "-qq", "--no-install-recommends"][..], &missing].concat())
}

fn test() -> Result {
    let cargo = cargo();
    ensure_target("wasm32-unknown-unknown")?;
    // The renderer's tests draw on Mesa's software Vulkan (lavapipe) and GL (llvmpipe).
    ensure_apt_packages(&["mesa-vulkan-drivers", "libvulkan1", "libegl1", "libgl1-mesa-dri"])?;
    house_rules()?;
    run(&cargo, &["fmt", "--all", "--check"])?;
    run(&cargo, &["clippy", "--workspace", "--all-targets", "--", "-D", "warnings"])?;
    // The browser-only code of the editor and the worker, and the editor's
    // build for `bench-web floor` (so that it stays compiled).
    let wasm_clippy = ["clippy", "--target", "wasm32-unknown-unknown", "-p", "greeble-editor"];
    run(&cargo, &[&wasm_clippy[..], &["-p", "greeble-worker", "--", "-D", "warnings"]].concat())?;
    run(&cargo, &[&wasm_clippy[..], &["--features", "start-floor", "--", "-D", "warnings"]].concat())?;
    run(&cargo, &["test", "--workspace", "--all-targets"])?;
    run(&cargo, &["test", "--workspace", "--doc"])?;
    // The web editor runs the core and the document in the browser.
    run(&cargo, &["build", "--target", "wasm32-unknown-unknown", "-p", "greeble", "-p", "greeble-graph"])?;
    node_tests()?;
    browser_tests()?;
    eprintln!("xtask: all tests passed");
    Ok(())
}

/// Checks what no compiler checks: every Rust file starts with a module doc
/// (`//!`) saying what it owns.
fn house_rules() -> Result {
    fn visit(dir: &Path, missing: &mut Vec<String>) {
        let Ok(entries) = std::fs::read_dir(dir) else { return };
        for entry in entries.flatten() {
            let path = entry.path();
            if path.is_dir() {
                if path.file_name().is_some_and(|n| n != "target" && n != "node_modules") {
                    visit(&path, missing);
                }
            } else if path.extension().is_some_and(|e| e == "rs") {
                let text = std::fs::read_to_string(&path).unwrap_or_default();
                if !text.starts_with("//!") {
                    missing.push(path.display().to_string());
                }
            }
        }
    }
    let mut missing = Vec::new();
    for dir in ["crates", "xtask", "fuzz"] {
        visit(&root().join(dir), &mut missing);
    }
    if missing.is_empty() {
        Ok(())
    } else {
        Err(format!("these files lack a module doc (`//!` saying what the file owns): {}", missing.join(", ")))
    }
}

/// The tests in `tests/js`: glTF validation and read-back by independent
/// readers, driving the `greeble` command.
fn node_tests() -> Result {
    // `cargo test --workspace` has built target/debug/greeble (for the CLI's
    // tests) with the workspace's features; building it alone would rebuild wgpu.
    let js = root().join("tests/js");
    run_in(&js, "npm", &["ci", "--no-audit", "--no-fund"])?;
    let greeble = root().join("target/debug/greeble");
    eprintln!("xtask: $ node --test (tests/js)");
    let status = Command::new("node")
        .args(["--test", "gltf.test.mjs"])
        .current_dir(&js)
        .env("GREEBLE_BIN", &greeble)
        .status()
        .map_err(|e| format!("cannot start node: {e}"))?;
    if status.success() { Ok(()) } else { Err(format!("the Node tests failed ({status})")) }
}

/// Builds the web editor into target/dist-test and serves it on a free
/// local port (in a thread, for as long as the xtask runs); returns its URL.
fn serve_for_tests() -> std::result::Result<String, String> {
    ensure_apt_packages(&["chromium"])?;
    if !root().join("tests/js/node_modules").exists() {
        run_in(&root().join("tests/js"), "npm", &["ci", "--no-audit", "--no-fund"])?;
    }
    serve_build(&root().join("target/dist-test"), App::Editor)
}

/// Builds `app` into `out` and serves it on a free local port (in a thread,
/// for as long as the xtask runs); returns its URL.
fn serve_build(out: &Path, app: App) -> std::result::Result<String, String> {
    let dir = dist(out, app)?;
    let listener = std::net::TcpListener::bind(("127.0.0.1", 0)).map_err(|e| e.to_string())?;
    let url = format!("http://127.0.0.1:{}/", listener.local_addr().map_err(|e| e.to_string())?.port());
    std::thread::spawn(move || serve_on(listener, &dir));
    Ok(url)
}

/// Runs node in tests/js with GREEBLE_URL set.
fn node_with_app(url: &str, args: &[&str]) -> Result {
    node_with_apps(url, &[], args)
}

/// Runs node in tests/js with GREEBLE_URL and `env` set.
fn node_with_apps(url: &str, env: &[(&str, &str)], args: &[&str]) -> Result {
    eprintln!("xtask: $ node {} (tests/js, {url})", args.join(" "));
    let status = Command::new("node")
        .args(args)
        .current_dir(root().join("tests/js"))
        .env("GREEBLE_URL", url)
        .envs(env.iter().copied())
        .status()
        .map_err(|e| format!("cannot start node: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("`node {}` failed ({status}); screenshots are in tests/artifacts/", args.join(" ")))
    }
}

/// The browser tests: the web editor built, served and driven in headless Chromium.
fn browser_tests() -> Result {
    let url = serve_for_tests()?;
    // One file at a time: each launches Chromium on SwiftShader, which needs both cores.
    node_with_app(
        &url,
        &[
            "--test",
            "--test-concurrency=1",
            "editor.test.mjs",
            "workflow.test.mjs",
            "everyday.test.mjs",
            "meshes.test.mjs",
            "materials.test.mjs",
            "node-editor.test.mjs",
            "variations.test.mjs",
        ],
    )
}

/// The browser benchmarks for docs/performance.md, one (`which`) or all:
/// timings at 10k and 100k instances beside three.js drawing the same cubes
/// (tests/js/bench-web.mjs), the worker's 1M calls in Node and Chromium
/// (bench-worker.mjs), the nodes-layout export of 1M (bench-export.mjs) and
/// eight fresh loads per backend to the first frame with geometry
/// (bench-start.mjs). `floor`, asked for by name only, alternates those
/// loads with the same page starting [`App::StartFloor`] instead.
fn bench_web(which: Option<&str>) -> Result {
    let benchmarks: [(&str, &[&str]); 4] = [
        ("frames", &["bench-web.mjs"]),
        ("worker", &["bench-worker.mjs", "8", "both"]),
        ("export", &["bench-export.mjs", "3"]),
        ("start", &["bench-start.mjs", "8"]),
    ];
    if which == Some("floor") {
        // The floor first: the editor's build after it leaves target/ as `dist` wants it.
        let floor = serve_build(&root().join("target/dist-floor"), App::StartFloor)?;
        let url = serve_for_tests()?;
        eprintln!("xtask: the start's floor is at {floor}");
        return node_with_apps(&url, &[("BENCH_COMPARE", &floor)], &["bench-start.mjs", "8"]);
    }
    if let Some(name) = which
        && !benchmarks.iter().any(|(known, _)| *known == name)
    {
        return Err(format!("unknown benchmark {name}: frames, worker, export, start or floor"));
    }
    let url = serve_for_tests()?;
    for (name, args) in benchmarks {
        if which.is_none_or(|w| w == name) {
            node_with_app(&url, args)?;
        }
    }
    Ok(())
}

/// The fuzz targets of `fuzz/` (see `crates/greeble-fuzz`).
const FUZZ_TARGETS: [&str; 6] = ["document", "graph", "link", "expression", "import_gltf", "import_obj"];

/// Runs every fuzz target for `seconds`, from the committed seeds, with
/// libFuzzer's limits: an input over 1 s or 2 GB is a finding. Prints each
/// target's executions; fails on any finding.
fn fuzz(seconds: u64) -> Result {
    let has_nightly = Command::new("rustup")
        .args(["toolchain", "list"])
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).lines().any(|l| l.starts_with("nightly")));
    if !has_nightly {
        run("rustup", &["toolchain", "install", "nightly", "--profile", "minimal"])?;
    }
    if Command::new("cargo").args(["fuzz", "--version"]).output().map_or(true, |o| !o.status.success()) {
        run(&cargo(), &["install", "cargo-fuzz", "--version", "0.13.2"])?;
    }
    let dir = root().join("fuzz");
    let mut findings = Vec::new();
    for target in FUZZ_TARGETS {
        let corpus = format!("corpus/{target}");
        std::fs::create_dir_all(dir.join(&corpus)).map_err(|e| e.to_string())?;
        let seeds = format!("seeds/{target}");
        let time = format!("-max_total_time={seconds}");
        // No sanitizer: the project has no unsafe code, and what fuzzing looks for here
        // (panics, hangs, memory) needs none; it runs about eight times faster.
        let args = [
            "+nightly",
            "fuzz",
            "run",
            "-s",
            "none",
            target,
            &corpus,
            &seeds,
            "--",
            &time,
            "-timeout=1",
            "-rss_limit_mb=2048",
            "-print_final_stats=1",
        ];
        eprintln!("xtask: $ cargo {} (fuzz/)", args.join(" "));
        let out = Command::new("cargo")
            .args(args)
            .current_dir(&dir)
            .output()
            .map_err(|e| format!("cannot start cargo fuzz: {e}"))?;
        let log = String::from_utf8_lossy(&out.stderr);
        let executions =
            log.lines().find_map(|l| l.strip_prefix("stat::number_of_executed_units:")).map_or("?", str::trim);
        let slowest = log.lines().find_map(|l| l.strip_prefix("stat::slowest_unit_time_sec:")).map_or("?", str::trim);
        eprintln!("xtask: fuzz {target}: {executions} executions in {seconds} s, slowest input {slowest} s");
        if !out.status.success() {
            let tail: Vec<&str> = log.lines().rev().take(30).collect::<Vec<_>>().into_iter().rev().collect();
            eprintln!("{}", tail.join("\n"));
            findings.push(target);
        }
    }
    if findings.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "fuzzing found failing inputs for {} (in fuzz/artifacts/); fix them and copy each into fuzz/seeds/<target>/ so it stays fixed",
            findings.join(", ")
        ))
    }
}

fn bench_wasm() -> Result {
    let cargo = cargo();
    ensure_target("wasm32-wasip1")?;
    let example = ["--release", "-p", "greeble", "--example", "eval_timing"];
    run(&cargo, &[&["run"][..], &example].concat())?;
    run(&cargo, &[&["build", "--target", "wasm32-wasip1"][..], &example].concat())?;
    let wasm = root().join("target/wasm32-wasip1/release/examples/eval_timing.wasm");
    let runner = root().join("xtask/wasi-run.mjs");
    run("node", &["--no-warnings", runner.to_str().unwrap(), wasm.to_str().unwrap()])
}

/// What the page's module starts.
#[derive(Clone, Copy)]
enum App {
    /// The editor.
    Editor,
    /// A one-panel app on the editor's eframe setup (greeble-editor's
    /// `start-floor` feature): the start's floor, for `bench-web floor`.
    StartFloor,
}

/// Builds the web editor (or `app`) into `out`: the release wasm, its JS bindings, and `web/`.
fn dist(out: &Path, app: App) -> std::result::Result<PathBuf, String> {
    let cargo = cargo();
    ensure_target("wasm32-unknown-unknown")?;
    // One module for the app and the evaluation worker (greeble-worker's
    // exports are part of it; `web/worker.js` runs it too).
    let mut args =
        vec!["build", "--profile", "web", "--target", "wasm32-unknown-unknown", "-p", "greeble-editor", "--lib"];
    if let App::StartFloor = app {
        args.extend(["--features", "greeble-editor/start-floor"]);
    }
    run(&cargo, &args)?;
    // Afresh, so that no file of an older build is served (or counted in the download).
    if out.exists() {
        std::fs::remove_dir_all(out).map_err(|e| format!("cannot clear {}: {e}", out.display()))?;
    }
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    eprintln!("xtask: generating JS bindings");
    wasm_bindgen_cli_support::Bindgen::new()
        .input_path(root().join("target/wasm32-unknown-unknown/web/greeble_editor.wasm"))
        .web(true)
        .map_err(|e| e.to_string())?
        .omit_default_module_path(false)
        .generate(out)
        .map_err(|e| format!("wasm-bindgen: {e}"))?;
    optimise_wasm(&out.join("greeble_editor_bg.wasm"));
    for entry in std::fs::read_dir(root().join("web")).map_err(|e| e.to_string())? {
        let entry = entry.map_err(|e| e.to_string())?;
        std::fs::copy(entry.path(), out.join(entry.file_name())).map_err(|e| e.to_string())?;
    }
    let size = std::fs::metadata(out.join("greeble_editor_bg.wasm")).map(|m| m.len()).unwrap_or(0);
    eprintln!("xtask: wrote {} ({:.1} MB of wasm)", out.display(), size as f64 / 1e6);
    precompress(out)?;
    Ok(out.to_path_buf())
}

/// The files the browser downloads, which are sent compressed.
const COMPRESSED_KINDS: [&str; 5] = ["wasm", "js", "html", "json", "svg"];

/// Writes `NAME.br` (Brotli, quality 11) and `NAME.gz` (gzip by Zopfli)
/// beside each file of `dir` the browser downloads, so that a static host
/// (and `serve`) sends them compressed without compressing on each request;
/// prints the sizes a browser downloads.
///
/// Zopfli writes ordinary gzip that any browser reads, 4 to 5 % smaller than
/// gzip's level 9 on the editor's module (#16's download target is counted
/// gzipped). Its slowness is paid once per build, beside Brotli's on the
/// other core.
fn precompress(dir: &Path) -> Result {
    let (mut plain, mut gzipped, mut brotli_bytes) = (0, 0, 0);
    for entry in std::fs::read_dir(dir).map_err(|e| e.to_string())? {
        let path = entry.map_err(|e| e.to_string())?.path();
        let kind = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        if !COMPRESSED_KINDS.contains(&kind) {
            continue;
        }
        let bytes = std::fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        let (gz, br) = std::thread::scope(|scope| {
            let gz = scope.spawn(|| zopfli_gzip(&bytes));
            let br = brotli_best(&bytes);
            (gz.join().expect("the gzip thread does not panic"), br)
        });
        let (gz, br) = (gz?, br?);
        for (suffix, data) in [("gz", &gz), ("br", &br)] {
            let name = format!("{}.{suffix}", path.display());
            std::fs::write(&name, data).map_err(|e| format!("{name}: {e}"))?;
        }
        (plain, gzipped, brotli_bytes) = (plain + bytes.len(), gzipped + gz.len(), brotli_bytes + br.len());
    }
    let mb = |n: usize| n as f64 / 1e6;
    eprintln!(
        "xtask: the browser downloads {:.2} MB with Brotli, {:.2} MB with gzip ({:.1} MB uncompressed)",
        mb(brotli_bytes),
        mb(gzipped),
        mb(plain)
    );
    Ok(())
}

/// `bytes` gzipped by Zopfli. Five iterations: on the 7.5 MB module fifteen
/// saved 11 bytes more in twice the time, and one left it 0.2 % larger.
fn zopfli_gzip(bytes: &[u8]) -> std::result::Result<Vec<u8>, String> {
    let options =
        zopfli::Options { iteration_count: std::num::NonZeroU64::new(5).expect("5 is not 0"), ..Default::default() };
    let mut gz = Vec::new();
    zopfli::compress(options, zopfli::Format::Gzip, bytes, &mut gz).map_err(|e| format!("gzip: {e}"))?;
    Ok(gz)
}

/// `bytes` at Brotli's best (quality 11, the largest window).
fn brotli_best(bytes: &[u8]) -> std::result::Result<Vec<u8>, String> {
    let params = brotli::enc::BrotliEncoderParams { quality: 11, lgwin: 24, ..Default::default() };
    let mut br = Vec::new();
    brotli::BrotliCompress(&mut &bytes[..], &mut br, &params).map_err(|e| format!("brotli: {e}"))?;
    Ok(br)
}

/// Shrinks the module with Binaryen's wasm-opt (npm `binaryen`, pinned in
/// xtask/wasm-opt; Debian's older binaryen breaks this module). Skipped with
/// a note when npm is missing or `GREEBLE_WASM_OPT=0`: the module works
/// without it. `-O1` gives the same gzipped size as `-Oz` in a quarter of the
/// time (docs/performance.md).
fn optimise_wasm(wasm: &Path) {
    if std::env::var("GREEBLE_WASM_OPT").is_ok_and(|v| v == "0") {
        eprintln!("xtask: wasm-opt skipped (GREEBLE_WASM_OPT=0)");
        return;
    }
    let dir = root().join("xtask/wasm-opt");
    let tool = dir.join("node_modules/.bin/wasm-opt");
    if !tool.exists()
        && let Err(e) = run_in(&dir, "npm", &["ci", "--no-audit", "--no-fund"])
    {
        eprintln!("xtask: wasm-opt unavailable ({e}); the module stays unoptimised");
        return;
    }
    let optimised = wasm.with_extension("opt.wasm");
    let (input, output) = (wasm.to_str().expect("UTF-8 path"), optimised.to_str().expect("UTF-8 path"));
    match run(
        tool.to_str().expect("UTF-8 path"),
        &[
            "-O1",
            "--enable-simd",
            "--enable-bulk-memory",
            "--enable-nontrapping-float-to-int",
            "--enable-sign-ext",
            "--enable-mutable-globals",
            "--enable-reference-types",
            "--enable-multivalue",
            input,
            "-o",
            output,
        ],
    ) {
        Ok(()) => {
            if let Err(e) = std::fs::rename(&optimised, wasm) {
                eprintln!("xtask: cannot replace the module with the optimised one: {e}");
            }
        }
        Err(e) => eprintln!("xtask: wasm-opt failed ({e}); the module stays unoptimised"),
    }
}

/// Serves `dir` on 127.0.0.1 (port from GREEBLE_PORT, default 8080) until stopped.
fn serve(dir: &Path) -> Result {
    let port: u16 = std::env::var("GREEBLE_PORT").ok().and_then(|p| p.parse().ok()).unwrap_or(8080);
    let listener = std::net::TcpListener::bind(("127.0.0.1", port))
        .map_err(|e| format!("cannot listen on 127.0.0.1:{port}: {e}"))?;
    println!("Greeble is at http://127.0.0.1:{port}/ (Ctrl+C to stop)");
    serve_on(listener, dir);
    Ok(())
}

/// Answers GET requests for the files of `dir`, one connection at a time
/// (see [`response`]).
fn serve_on(listener: std::net::TcpListener, dir: &Path) {
    use std::io::{BufRead, BufReader, Write};
    for stream in listener.incoming() {
        let Ok(mut stream) = stream else { continue };
        let mut reader = BufReader::new(&stream);
        let mut request = String::new();
        if reader.read_line(&mut request).is_err() {
            continue;
        }
        let (mut accepted, mut if_none_match) = (String::new(), None);
        loop {
            let mut header = String::new();
            if reader.read_line(&mut header).is_err() || header.trim().is_empty() {
                break;
            }
            if let Some((key, value)) = header.split_once(':') {
                if key.trim().eq_ignore_ascii_case("accept-encoding") {
                    accepted = value.trim().to_owned();
                } else if key.trim().eq_ignore_ascii_case("if-none-match") {
                    if_none_match = Some(value.trim().to_owned());
                }
            }
        }
        let path = request.split_whitespace().nth(1).unwrap_or("/").split('?').next().unwrap_or("/");
        let _ = stream.write_all(&response(dir, path, &accepted, if_none_match.as_deref()));
    }
}

/// The whole HTTP response to a GET of `path` from `dir`: the file's
/// precompressed copy (`precompress`) when `accepted` (the request's
/// `Accept-Encoding`) takes its encoding, with an `ETag` of the bytes sent;
/// `304 Not Modified` when `if_none_match` names that tag. `no-cache` with
/// a tag makes the browser ask each time (a rebuilt `dist/` shows at once)
/// while an unchanged module comes from its cache, and with it the code
/// the browser compiled from it last time: a reload starts sooner.
fn response(dir: &Path, path: &str, accepted: &str, if_none_match: Option<&str>) -> Vec<u8> {
    use std::hash::{Hash, Hasher};
    let name = if path == "/" { "index.html" } else { path.trim_start_matches('/') };
    // Only plain file names from dist/: no directories, no "..".
    let file = (!name.contains("..") && !name.contains('/')).then(|| dir.join(name)).and_then(|plain| {
        let compressed = ["br", "gzip"].into_iter().filter(|e| accepts(accepted, e)).find_map(|encoding| {
            let suffix = if encoding == "gzip" { "gz" } else { encoding };
            std::fs::read(format!("{}.{suffix}", plain.display())).ok().map(|body| (body, Some(encoding)))
        });
        compressed.or_else(|| std::fs::read(&plain).ok().map(|body| (body, None)))
    });
    let Some((body, encoding)) = file else {
        return b"HTTP/1.1 404 Not Found\r\nContent-Length: 9\r\nConnection: close\r\n\r\nnot found".to_vec();
    };
    let mut hasher = std::collections::hash_map::DefaultHasher::new();
    body.hash(&mut hasher);
    let tag = format!("\"{:016x}-{}\"", hasher.finish(), encoding.unwrap_or("identity"));
    let cache = format!("ETag: {tag}\r\nCache-Control: no-cache\r\nVary: Accept-Encoding\r\n");
    if if_none_match.is_some_and(|tags| tags.split(',').any(|t| t.trim() == tag || t.trim() == "*")) {
        return format!("HTTP/1.1 304 Not Modified\r\n{cache}Connection: close\r\n\r\n").into_bytes();
    }
    let mime = match name.rsplit('.').next() {
        Some("html") => "text/html; charset=utf-8",
        Some("js") => "text/javascript",
        Some("wasm") => "application/wasm",
        Some("svg") => "image/svg+xml",
        Some("json") => "application/json",
        _ => "application/octet-stream",
    };
    let encoding = encoding.map(|e| format!("Content-Encoding: {e}\r\n")).unwrap_or_default();
    let mut r = format!(
        "HTTP/1.1 200 OK\r\nContent-Type: {mime}\r\n{encoding}{cache}Content-Length: {}\r\nConnection: close\r\n\r\n",
        body.len()
    )
    .into_bytes();
    r.extend(body);
    r
}

/// Whether an `Accept-Encoding` value accepts `encoding` (named, or `*`,
/// with a quality above 0).
fn accepts(accept_encoding: &str, encoding: &str) -> bool {
    accept_encoding.split(',').any(|item| {
        let mut parts = item.split(';').map(str::trim);
        let name = parts.next().unwrap_or("");
        let quality = parts.find_map(|p| p.strip_prefix("q=")).map_or(1.0, |q| q.parse::<f32>().unwrap_or(0.0));
        (name.eq_ignore_ascii_case(encoding) || name == "*") && quality > 0.0
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accept_encoding_is_read_with_its_qualities() {
        let chromium = "gzip, deflate, br, zstd";
        assert!(accepts(chromium, "br") && accepts(chromium, "gzip"));
        assert!(!accepts("gzip, deflate", "br"));
        assert!(!accepts("br;q=0, gzip", "br") && accepts("br;q=0.5", "br"));
        assert!(accepts("*", "gzip") && !accepts("", "gzip"));
    }

    /// Serves a directory with one precompressed file and fetches it three
    /// ways: Brotli, gzip, and neither.
    #[test]
    fn the_server_sends_a_precompressed_copy_when_it_is_accepted() {
        use std::io::{Read, Write};
        let dir = std::env::temp_dir().join(format!("greeble-serve-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let text = "greeble ".repeat(1000);
        std::fs::write(dir.join("app.js"), &text).unwrap();
        precompress(&dir).unwrap();
        let listener = std::net::TcpListener::bind(("127.0.0.1", 0)).unwrap();
        let port = listener.local_addr().unwrap().port();
        let served = dir.clone();
        std::thread::spawn(move || serve_on(listener, &served));
        let get = |accept: &str| -> (String, Vec<u8>) {
            let mut stream = std::net::TcpStream::connect(("127.0.0.1", port)).unwrap();
            write!(stream, "GET /app.js HTTP/1.1\r\nHost: x\r\nAccept-Encoding: {accept}\r\n\r\n").unwrap();
            let mut response = Vec::new();
            stream.read_to_end(&mut response).unwrap();
            let split = response.windows(4).position(|w| w == b"\r\n\r\n").unwrap();
            (String::from_utf8(response[..split].to_vec()).unwrap(), response[split + 4..].to_vec())
        };
        let (head, body) = get("gzip, deflate, br");
        assert!(head.contains("Content-Encoding: br") && head.contains("Content-Type: text/javascript"), "{head}");
        let mut decoded = Vec::new();
        brotli::BrotliDecompress(&mut &body[..], &mut decoded).unwrap();
        assert_eq!(decoded, text.as_bytes());
        let (head, body) = get("gzip");
        assert!(head.contains("Content-Encoding: gzip"), "{head}");
        let mut decoded = String::new();
        flate2::read::GzDecoder::new(&body[..]).read_to_string(&mut decoded).unwrap();
        assert_eq!(decoded, text);
        let (head, body) = get("identity");
        assert!(!head.contains("Content-Encoding"), "{head}");
        assert_eq!(body, text.as_bytes());
        std::fs::remove_dir_all(&dir).ok();
    }

    /// The tag of what a request is sent, and a second request naming it.
    #[test]
    fn an_unchanged_file_is_not_sent_again_to_a_browser_that_has_it() {
        let dir = std::env::temp_dir().join(format!("greeble-etag-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("app.js"), "first").unwrap();
        precompress(&dir).unwrap();
        let head = |response: Vec<u8>| String::from_utf8_lossy(&response).into_owned();
        let tag_of = |head: &str| head.lines().find_map(|l| l.strip_prefix("ETag: ")).unwrap().to_owned();
        let first = head(response(&dir, "/app.js", "br", None));
        assert!(first.starts_with("HTTP/1.1 200 OK") && first.contains("Cache-Control: no-cache"), "{first}");
        let tag = tag_of(&first);
        let again = head(response(&dir, "/app.js", "br", Some(&tag)));
        assert!(again.starts_with("HTTP/1.1 304 Not Modified") && again.ends_with("\r\n\r\n"), "no body: {again}");
        // Each encoding is its own representation, with its own tag.
        let gzip = head(response(&dir, "/app.js", "gzip", Some(&tag)));
        assert!(gzip.starts_with("HTTP/1.1 200 OK") && tag_of(&gzip) != tag, "{gzip}");
        // A rebuilt file is sent again.
        std::fs::write(dir.join("app.js"), "second").unwrap();
        precompress(&dir).unwrap();
        let rebuilt = head(response(&dir, "/app.js", "br", Some(&tag)));
        assert!(rebuilt.starts_with("HTTP/1.1 200 OK") && tag_of(&rebuilt) != tag, "{rebuilt}");
        assert!(head(response(&dir, "/missing.js", "br", Some(&tag))).starts_with("HTTP/1.1 404"));
        std::fs::remove_dir_all(&dir).ok();
    }
}

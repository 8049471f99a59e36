//! Project automation, so that the README's commands work on a fresh
//! machine: each task installs what it needs (rustup targets, npm packages)
//! before using it.
//!
//! - `cargo xtask test`: every test of the workspace, the wasm32 build of
//!   the crates the web editor runs, and the checks that need Node.
//! - `cargo xtask bench-wasm`: the evaluation benchmark compiled to
//!   WebAssembly (wasm32-wasip1) and run under Node, beside the native run.

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("test") => test(),
        Some("bench-wasm") => bench_wasm(),
        Some("serve" | "dist") => Err("the web editor is not built yet (see the README's Status section)".into()),
        _ => {
            eprintln!("usage: cargo xtask <test | bench-wasm | serve | dist>");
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
    run(&cargo, &["test", "--workspace", "--all-targets"])?;
    run(&cargo, &["test", "--workspace", "--doc"])?;
    // The web editor runs the core and the document in the browser.
    run(&cargo, &["build", "--target", "wasm32-unknown-unknown", "-p", "greeble", "-p", "greeble-graph"])?;
    node_tests()?;
    eprintln!("xtask: all tests passed");
    Ok(())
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
        .arg("--test")
        .current_dir(&js)
        .env("GREEBLE_BIN", &greeble)
        .status()
        .map_err(|e| format!("cannot start node: {e}"))?;
    if status.success() { Ok(()) } else { Err(format!("the Node tests failed ({status})")) }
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

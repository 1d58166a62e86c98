//! Building, serving and testing the browser calculator (issue 4).
//!
//! `build` compiles `cablestab-wasm` for `wasm32-unknown-unknown` with the
//! size-optimised `release-wasm` profile, runs the wasm-bindgen CLI (exactly the
//! version in Cargo.lock, installed under `target/tools` when missing) with
//! `--target web`, and lays out `target/www`: the page sources of `www/src`, the
//! bindings in `pkg/`, and the npm libraries (uPlot) copied from `www/node_modules`
//! into `vendor/` (installed by `npm ci` from the committed lock file). The result is
//! static files that any HTTP server can serve.
//!
//! `serve` serves `target/www` on http://127.0.0.1:8000; `test` runs the Node unit
//! tests of the wasm API and the end-to-end tests in headless Chromium
//! (`www/tests/*.test.mjs`), installing what is missing on a fresh machine.

use std::fs;
use std::net::SocketAddr;
use std::path::{Component, Path, PathBuf};
use std::process::Command;
use std::sync::Arc;

use crate::shell::{cargo, root, run};

const WASM_TARGET: &str = "wasm32-unknown-unknown";
const PROFILE: &str = "release-wasm";
const CORE_OPT_LEVEL: &str = "s";
const ADDRESS: &str = "127.0.0.1:8000";
const CHROMIUM: &str = "/usr/bin/chromium";

fn out_dir() -> PathBuf {
    root().join("target/www")
}

/// Builds the page into target/www.
pub fn build() -> Result<(), String> {
    ensure_wasm_target()?;
    // The profile's opt-level "z" everywhere but in the core, which gets "s": measured in
    // Chromium the study then takes ~55 ms instead of ~150 ms, for ~14 KB more.
    cargo(&[
        "build",
        "-p",
        "cablestab-wasm",
        "--target",
        WASM_TARGET,
        "--profile",
        PROFILE,
        "--config",
        &format!("profile.{PROFILE}.package.cablestab.opt-level=\"{CORE_OPT_LEVEL}\""),
    ])?;
    let bindgen = ensure_wasm_bindgen()?;
    let out = out_dir();
    if out.exists() {
        fs::remove_dir_all(&out).map_err(|e| format!("removing {}: {e}", out.display()))?;
    }
    let wasm = root().join(format!("target/{WASM_TARGET}/{PROFILE}/cablestab_wasm.wasm"));
    run(Command::new(&bindgen)
        .arg("--target")
        .arg("web")
        .arg("--no-typescript")
        .arg("--remove-name-section")
        .arg("--remove-producers-section")
        .arg("--out-dir")
        .arg(out.join("pkg"))
        .arg(&wasm))?;
    ensure_npm_packages()?;
    copy_tree(&root().join("www/src"), &out)?;
    let modules = root().join("www/node_modules");
    let vendor = out.join("vendor");
    fs::create_dir_all(&vendor).map_err(|e| e.to_string())?;
    for (from, to) in [
        ("uplot/dist/uPlot.esm.js", "uPlot.esm.js"),
        ("uplot/dist/uPlot.min.css", "uPlot.min.css"),
        ("uplot/LICENSE", "uPlot.LICENSE"),
    ] {
        copy_file(&modules.join(from), &vendor.join(to))?;
    }
    let size = fs::metadata(out.join("pkg/cablestab_wasm_bg.wasm"))
        .map(|m| m.len())
        .unwrap_or(0);
    eprintln!(
        "xtask: page built in {} (wasm module {} bytes = {:.1} KiB before gzip)",
        out.display(),
        size,
        size as f64 / 1024.0
    );
    Ok(())
}

/// Builds the page and serves target/www on http://127.0.0.1:8000 until interrupted.
pub fn serve() -> Result<(), String> {
    build()?;
    let server = tiny_http::Server::http(ADDRESS).map_err(|e| format!("cannot listen on {ADDRESS}: {e}"))?;
    eprintln!("xtask: serving the browser calculator on http://{ADDRESS}/ (Ctrl-C to stop)");
    serve_forever(&server, &out_dir());
    Ok(())
}

/// Node unit tests of the wasm API, then end-to-end tests in headless Chromium.
pub fn test() -> Result<(), String> {
    build()?;
    cargo(&["build", "--release", "-p", "cablestab-cli"])?;
    let cli = root().join("target/release/cablestab");
    run(Command::new("node")
        .arg("--test")
        .arg("--test-reporter=spec")
        .arg(root().join("www/tests/api.test.mjs")))?;
    ensure_chromium()?;
    let server =
        Arc::new(tiny_http::Server::http("127.0.0.1:0").map_err(|e| format!("cannot start the test server: {e}"))?);
    let port = match server.server_addr().to_ip() {
        Some(SocketAddr::V4(a)) => a.port(),
        Some(SocketAddr::V6(a)) => a.port(),
        None => return Err("the test server has no IP address".into()),
    };
    let handle = {
        let server = Arc::clone(&server);
        let dir = out_dir();
        std::thread::spawn(move || serve_forever(&server, &dir))
    };
    let screenshots = root().join("target/screenshots");
    fs::create_dir_all(&screenshots).map_err(|e| e.to_string())?;
    let result = run(Command::new("node")
        .arg("--test")
        .arg("--test-reporter=spec")
        .arg("--test-concurrency=1")
        .arg(root().join("www/tests/e2e.test.mjs"))
        .env("CABLESTAB_URL", format!("http://127.0.0.1:{port}/"))
        .env("CABLESTAB_CLI", &cli)
        .env("CABLESTAB_SCREENSHOTS", &screenshots)
        .env("CABLESTAB_CHROMIUM", CHROMIUM));
    server.unblock();
    let _ = handle.join();
    result
}

fn ensure_wasm_target() -> Result<(), String> {
    let installed = Command::new("rustup")
        .args(["target", "list", "--installed"])
        .output()
        .map(|o| {
            String::from_utf8_lossy(&o.stdout)
                .lines()
                .any(|l| l.trim() == WASM_TARGET)
        })
        .unwrap_or(false);
    if installed {
        return Ok(());
    }
    run(Command::new("rustup").args(["target", "add", WASM_TARGET]))
}

/// The wasm-bindgen version pinned by Cargo.lock (the CLI must match it exactly).
fn locked_wasm_bindgen_version() -> Result<String, String> {
    let lock = fs::read_to_string(root().join("Cargo.lock")).map_err(|e| format!("Cargo.lock: {e}"))?;
    let mut lines = lock.lines();
    while let Some(line) = lines.next() {
        if line.trim() == "name = \"wasm-bindgen\"" {
            if let Some(version) = lines.next().and_then(|l| l.trim().strip_prefix("version = ")) {
                return Ok(version.trim_matches('"').to_string());
            }
        }
    }
    Err("Cargo.lock has no wasm-bindgen package".into())
}

/// A wasm-bindgen CLI of the locked version: on PATH, in `~/.cargo/bin`, or in the
/// versioned cache `$CARGO_HOME/cablestab-tools/wasm-bindgen-<version>` (kept across
/// clones and `cargo clean`), else `cargo install`ed into that cache.
fn ensure_wasm_bindgen() -> Result<PathBuf, String> {
    let version = locked_wasm_bindgen_version()?;
    let wanted = format!("wasm-bindgen {version}");
    let cargo_home = std::env::var_os("CARGO_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cargo")))
        .unwrap_or_else(|| root().join("target"));
    let cache = cargo_home.join(format!("cablestab-tools/wasm-bindgen-{version}"));
    let candidates = [
        cache.join("bin/wasm-bindgen"),
        root().join("target/tools/bin/wasm-bindgen"),
        cargo_home.join("bin/wasm-bindgen"),
        PathBuf::from("wasm-bindgen"),
    ];
    for candidate in &candidates {
        if let Ok(output) = Command::new(candidate).arg("--version").output() {
            if String::from_utf8_lossy(&output.stdout).trim() == wanted {
                return Ok(candidate.clone());
            }
        }
    }
    eprintln!(
        "xtask: installing wasm-bindgen-cli {version} into {} (a few minutes, once)",
        cache.display()
    );
    cargo(&[
        "install",
        "wasm-bindgen-cli",
        "--version",
        &version,
        "--root",
        &cache.to_string_lossy(),
    ])?;
    Ok(cache.join("bin/wasm-bindgen"))
}

/// `npm ci` in www/ when node_modules is missing or older than the lock file.
fn ensure_npm_packages() -> Result<(), String> {
    let www = root().join("www");
    let marker = www.join("node_modules/.package-lock.json");
    let stale = match (fs::metadata(&marker), fs::metadata(www.join("package-lock.json"))) {
        (Ok(installed), Ok(lock)) => match (installed.modified(), lock.modified()) {
            (Ok(a), Ok(b)) => a < b,
            _ => true,
        },
        _ => true,
    };
    if stale || !www.join("node_modules/uplot").exists() || !www.join("node_modules/playwright-core").exists() {
        run(Command::new("npm")
            .args(["ci", "--no-audit", "--no-fund", "--prefix"])
            .arg(&www))?;
    }
    Ok(())
}

/// Debian's chromium for the end-to-end tests (Playwright cannot download a browser here).
fn ensure_chromium() -> Result<(), String> {
    if Path::new(CHROMIUM).exists() {
        return Ok(());
    }
    eprintln!("xtask: {CHROMIUM} is missing; installing Debian's chromium");
    run(Command::new("apt-get").arg("update"))?;
    run(Command::new("apt-get")
        .args(["install", "-y", "chromium", "fonts-dejavu-core"])
        .env("DEBIAN_FRONTEND", "noninteractive"))
}

fn copy_file(from: &Path, to: &Path) -> Result<(), String> {
    fs::copy(from, to)
        .map(|_| ())
        .map_err(|e| format!("copying {} to {}: {e}", from.display(), to.display()))
}

fn copy_tree(from: &Path, to: &Path) -> Result<(), String> {
    fs::create_dir_all(to).map_err(|e| format!("{}: {e}", to.display()))?;
    for entry in fs::read_dir(from).map_err(|e| format!("{}: {e}", from.display()))? {
        let entry = entry.map_err(|e| e.to_string())?;
        let path = entry.path();
        let target = to.join(entry.file_name());
        if path.is_dir() {
            copy_tree(&path, &target)?;
        } else {
            copy_file(&path, &target)?;
        }
    }
    Ok(())
}

fn content_type(path: &Path) -> &'static str {
    match path.extension().and_then(|e| e.to_str()).unwrap_or("") {
        "html" => "text/html; charset=utf-8",
        "js" | "mjs" => "text/javascript; charset=utf-8",
        "css" => "text/css; charset=utf-8",
        "wasm" => "application/wasm",
        "json" => "application/json",
        "svg" => "image/svg+xml",
        "png" => "image/png",
        "ico" => "image/x-icon",
        _ => "application/octet-stream",
    }
}

/// The file under `dir` that a request path names (`/` is index.html); `None` for
/// anything that would leave `dir`.
fn resolve(dir: &Path, url: &str) -> Option<PathBuf> {
    let path = url.split(['?', '#']).next().unwrap_or("/");
    let mut file = dir.to_path_buf();
    for component in Path::new(path.trim_start_matches('/')).components() {
        match component {
            Component::Normal(part) => file.push(part),
            Component::CurDir => {}
            _ => return None,
        }
    }
    if file.is_dir() {
        file.push("index.html");
    }
    Some(file)
}

/// Answers every request in its own thread (a slow client never holds up the others)
/// until the server is unblocked.
fn serve_forever(server: &tiny_http::Server, dir: &Path) {
    for request in server.incoming_requests() {
        let dir = dir.to_path_buf();
        std::thread::spawn(move || respond(request, &dir));
    }
}

fn respond(request: tiny_http::Request, dir: &Path) {
    let response = match resolve(dir, request.url()).and_then(|f| fs::read(&f).ok().map(|b| (f, b))) {
        Some((file, bytes)) => {
            let kind = tiny_http::Header::from_bytes("Content-Type", content_type(&file)).expect("valid header");
            let cache = tiny_http::Header::from_bytes("Cache-Control", "no-cache").expect("valid header");
            tiny_http::Response::from_data(bytes)
                .with_header(kind)
                .with_header(cache)
        }
        None => tiny_http::Response::from_string("not found").with_status_code(404),
    };
    let _ = request.respond(response);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The whole browser suite on its own: `cargo test -p xtask -- --ignored browser`.
    #[test]
    #[ignore = "builds the page and runs Chromium; part of `cargo xtask test`"]
    fn browser_suite() {
        super::test().unwrap();
    }

    #[test]
    fn request_paths_stay_inside_the_directory() {
        let dir = Path::new("/srv/www");
        assert_eq!(
            resolve(dir, "/js/app.js?v=1"),
            Some(PathBuf::from("/srv/www/js/app.js"))
        );
        assert_eq!(resolve(dir, "/../etc/passwd"), None);
        assert_eq!(content_type(Path::new("a/b.wasm")), "application/wasm");
    }
}

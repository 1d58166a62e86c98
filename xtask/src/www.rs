//! Building, serving and testing the browser calculator.
//!
//! `build` compiles `cablestab-wasm` for `wasm32-unknown-unknown` with the
//! size-optimised `release-wasm` profile, generates the `--target web` bindings with
//! `xtask/bindgen` on `wasm-bindgen-cli-support` (pinned by Cargo.lock to the version
//! of `wasm-bindgen`, so no CLI to install), and lays out `target/www`: the page sources of `www/src`, the
//! bindings in `pkg/`, and the npm libraries (uPlot) copied from `www/node_modules`
//! into `vendor/` (installed by `npm ci` from the committed lock file). The result is
//! static files that any HTTP server can serve.
//!
//! `serve` serves `target/www` on http://127.0.0.1:8000; `test` runs the Node unit
//! tests of the wasm API and the end-to-end tests in headless Chromium
//! (`www/tests/*.test.mjs`), installing what is missing on a fresh machine.

use std::fs;
use std::io::{BufRead, BufReader, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Component, Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::Duration;

use crate::machine;
use crate::shell::{self, cargo, root, run};

const WASM_TARGET: &str = "wasm32-unknown-unknown";
const PROFILE: &str = "release-wasm";
/// The core's opt-level as a TOML value: "s", smaller than 3 and faster than the
/// profile's "z" (docs/browser.md, the module's size).
const CORE_OPT_LEVEL: &str = "\"s\"";
const ADDRESS: &str = "127.0.0.1:8000";
const CHROMIUM: &str = "/usr/bin/chromium";

fn out_dir() -> PathBuf {
    root().join("target/www")
}

/// Installs what the build and the tests need and no compiler makes: the wasm32
/// target and the npm packages, with Chromium beside them and the page's build
/// (`cargo xtask test` runs this beside the Rust checks); returns the Chromium install.
pub fn prepare() -> Result<JoinHandle<Result<(), String>>, String> {
    let chromium = std::thread::spawn(ensure_chromium);
    ensure_wasm_target()?;
    ensure_npm_packages()?;
    Ok(chromium)
}

/// Builds the page into target/www.
pub fn build() -> Result<(), String> {
    ensure_wasm_target()?;
    // The profile's opt-level "z" everywhere but in the core, which gets CORE_OPT_LEVEL:
    // "s" made the study ~55 ms instead of ~150 ms at "z", for ~14 KB more.
    cargo(&[
        "build",
        "-p",
        "cablestab-wasm",
        "--target",
        WASM_TARGET,
        "--profile",
        PROFILE,
        "--config",
        &format!("profile.{PROFILE}.package.cablestab.opt-level={CORE_OPT_LEVEL}"),
    ])?;
    let out = out_dir();
    let wasm = root().join(format!("target/{WASM_TARGET}/{PROFILE}/cablestab_wasm.wasm"));
    ensure_npm_packages()?;
    let pkg = bindings(&wasm)?;
    if out.exists() {
        fs::remove_dir_all(&out).map_err(|e| format!("removing {}: {e}", out.display()))?;
    }
    copy_tree(&pkg, &out.join("pkg"))?;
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
    let listener = TcpListener::bind(ADDRESS).map_err(|e| format!("cannot listen on {ADDRESS}: {e}"))?;
    eprintln!("xtask: serving the browser calculator on http://{ADDRESS}/ (Ctrl-C to stop)");
    serve_forever(&listener, &out_dir(), &AtomicBool::new(false));
    Ok(())
}

/// Node unit tests of the wasm API, then end-to-end tests in headless Chromium.
pub fn test() -> Result<(), String> {
    run_tests(&build_for_tests()?)
}

/// Everything the page's tests need: the tools ([`prepare`], Chromium installing
/// meanwhile), the page, and the CLI the tests compare it with, whose path it returns
/// ([`shell::test_programs`]).
pub fn build_for_tests() -> Result<PathBuf, String> {
    let chromium = prepare()?;
    let built = build().and_then(|()| shell::test_programs());
    shell::joined(chromium, "the Chromium install")?;
    Ok(built?.cli)
}

/// The tests of a page built by [`build_for_tests`]. Some of them time the page and
/// print the times without asserting them (benchmark figures, not timed tests), so
/// `cargo xtask test` runs them beside its other builds.
pub fn run_tests(cli: &Path) -> Result<(), String> {
    run(Command::new("node")
        .arg("--test")
        .arg("--test-reporter=spec")
        .arg(root().join("www/tests/api.test.mjs"))
        .env("CABLESTAB_CLI", cli))?;
    let listener = TcpListener::bind("127.0.0.1:0").map_err(|e| format!("cannot start the test server: {e}"))?;
    let address = listener.local_addr().map_err(|e| e.to_string())?;
    let port = address.port();
    let stop = Arc::new(AtomicBool::new(false));
    let handle = {
        let stop = Arc::clone(&stop);
        let dir = out_dir();
        std::thread::spawn(move || serve_forever(&listener, &dir, &stop))
    };
    let screenshots = root().join("target/screenshots");
    fs::create_dir_all(&screenshots).map_err(|e| e.to_string())?;
    let result = run(Command::new("node")
        .arg("--test")
        .arg("--test-reporter=spec")
        .arg("--test-concurrency=1")
        .arg(root().join("www/tests/e2e.test.mjs"))
        .env("CABLESTAB_URL", format!("http://127.0.0.1:{port}/"))
        .env("CABLESTAB_CLI", cli)
        .env("CABLESTAB_SCREENSHOTS", &screenshots)
        .env("CABLESTAB_CHROMIUM", CHROMIUM));
    stop.store(true, Ordering::SeqCst);
    let _ = TcpStream::connect(address); // wakes the accept loop
    let _ = handle.join();
    result
}

fn ensure_wasm_target() -> Result<(), String> {
    machine::rustup_add(&[WASM_TARGET])
}

/// The bindings of `wasm`, optimised (`target/www-pkg/pkg`): made again only when the
/// module cargo built differs from the one they were made from (kept beside them), so
/// that a run with nothing changed skips wasm-opt (about a minute).
fn bindings(wasm: &Path) -> Result<PathBuf, String> {
    let cache = root().join("target/www-pkg");
    let pkg = cache.join("pkg");
    let source = cache.join("source.wasm");
    let module = fs::read(wasm).map_err(|e| format!("{}: {e}", wasm.display()))?;
    let optimised = pkg.join("cablestab_wasm_bg.wasm");
    if optimised.exists() && fs::read(&source).ok().as_deref() == Some(module.as_slice()) {
        eprintln!(
            "xtask: {} is unchanged: its bindings in {} are kept",
            wasm.display(),
            pkg.display()
        );
        return Ok(pkg);
    }
    // The copy of the source goes last: an interrupted run leaves no stale match.
    let _ = fs::remove_file(&source);
    if pkg.exists() {
        fs::remove_dir_all(&pkg).map_err(|e| format!("removing {}: {e}", pkg.display()))?;
    }
    generate_bindings(wasm, &pkg)?;
    optimise_wasm(&optimised)?;
    fs::write(&source, &module).map_err(|e| format!("{}: {e}", source.display()))?;
    Ok(pkg)
}

/// The JavaScript bindings of `wasm` into `out`, made by the `xtask-bindgen` program
/// (`xtask/bindgen`), built in xtask's profile only for the tasks that need it.
fn generate_bindings(wasm: &Path, out: &Path) -> Result<(), String> {
    eprintln!(
        "xtask: generating the JavaScript bindings of {} into {}",
        wasm.display(),
        out.display()
    );
    let (wasm, out) = (wasm.display().to_string(), out.display().to_string());
    cargo(&[
        "run",
        "--quiet",
        "--profile",
        "xtask",
        "-p",
        "xtask-bindgen",
        "--",
        &wasm,
        &out,
    ])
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

/// `wasm-opt -Oz` of npm `binaryen` (pinned by www/package-lock.json; version
/// 132 keeps wasm-bindgen's externref table, Debian's 108 breaks it), in place: about
/// 10 % off the module (docs/browser.md).
/// `--low-memory-unused`: Rust's stack-first layout leaves the first KiB unused unless
/// the 1 MiB stack is exhausted; `--zero-filled-memory`: the module's own memory starts
/// zeroed. Together about 2 KB smaller.
fn optimise_wasm(wasm: &Path) -> Result<(), String> {
    let tool = root().join("www/node_modules/binaryen/bin/wasm-opt");
    run(Command::new("node")
        .arg(tool)
        .args(["-Oz", "--low-memory-unused", "--zero-filled-memory"])
        .args(WASM_FEATURES)
        .arg(wasm)
        .arg("-o")
        .arg(wasm))
}

/// The WebAssembly features rustc's wasm32 target emits (wasm-opt must not assume others).
const WASM_FEATURES: [&str; 6] = [
    "--enable-reference-types",
    "--enable-bulk-memory",
    "--enable-mutable-globals",
    "--enable-sign-ext",
    "--enable-nontrapping-float-to-int",
    "--enable-multivalue",
];

/// Debian's chromium for the end-to-end tests (Playwright cannot download a browser here).
fn ensure_chromium() -> Result<(), String> {
    machine::apt_install(&[(CHROMIUM, "chromium"), (CHROMIUM, "fonts-dejavu-core")])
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

/// A minimal static file server: one thread per connection, one GET (or HEAD) per
/// connection (`Connection: close`), until `stop` is set and a connection wakes it.
fn serve_forever(listener: &TcpListener, dir: &Path, stop: &AtomicBool) {
    for stream in listener.incoming() {
        if stop.load(Ordering::SeqCst) {
            break;
        }
        if let Ok(stream) = stream {
            let dir = dir.to_path_buf();
            std::thread::spawn(move || {
                let _ = respond(stream, &dir);
            });
        }
    }
}

fn respond(mut stream: TcpStream, dir: &Path) -> std::io::Result<()> {
    stream.set_read_timeout(Some(Duration::from_secs(30)))?;
    let mut reader = BufReader::new(stream.try_clone()?);
    let mut request_line = String::new();
    reader.read_line(&mut request_line)?;
    // Skip the headers up to the blank line.
    let mut header = String::new();
    while reader.read_line(&mut header)? > 0 && header.trim_end() != "" {
        header.clear();
    }
    let mut parts = request_line.split_whitespace();
    let method = parts.next().unwrap_or("");
    let target = parts.next().unwrap_or("/");
    let found = resolve(dir, target).and_then(|f| fs::read(&f).ok().map(|b| (f, b)));
    let (status, kind, body) = match (method, found) {
        ("GET" | "HEAD", Some((file, bytes))) => ("200 OK", content_type(&file), bytes),
        ("GET" | "HEAD", None) => ("404 Not Found", "text/plain; charset=utf-8", b"not found".to_vec()),
        _ => (
            "405 Method Not Allowed",
            "text/plain; charset=utf-8",
            b"only GET".to_vec(),
        ),
    };
    let head = format!(
        "HTTP/1.1 {status}\r\nContent-Type: {kind}\r\nContent-Length: {}\r\nCache-Control: no-cache\r\nConnection: close\r\n\r\n",
        body.len()
    );
    stream.write_all(head.as_bytes())?;
    if method != "HEAD" {
        stream.write_all(&body)?;
    }
    stream.flush()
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
    fn the_server_serves_files_with_their_type() {
        let dir = std::env::temp_dir().join(format!("cablestab-www-test-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        fs::write(dir.join("index.html"), "<p>hi</p>").unwrap();
        let listener = TcpListener::bind("127.0.0.1:0").unwrap();
        let address = listener.local_addr().unwrap();
        let stop = Arc::new(AtomicBool::new(false));
        let handle = {
            let (stop, dir) = (Arc::clone(&stop), dir.clone());
            std::thread::spawn(move || serve_forever(&listener, &dir, &stop))
        };
        let get = |path: &str| {
            let mut stream = TcpStream::connect(address).unwrap();
            write!(stream, "GET {path} HTTP/1.1\r\nHost: x\r\n\r\n").unwrap();
            let mut answer = String::new();
            std::io::Read::read_to_string(&mut stream, &mut answer).unwrap();
            answer
        };
        let page = get("/");
        assert!(page.starts_with("HTTP/1.1 200 OK"), "{page}");
        assert!(page.contains("Content-Type: text/html"), "{page}");
        assert!(page.ends_with("<p>hi</p>"), "{page}");
        assert!(get("/missing.js").starts_with("HTTP/1.1 404"));
        assert!(get("/../etc/passwd").starts_with("HTTP/1.1 404"));
        stop.store(true, Ordering::SeqCst);
        let _ = TcpStream::connect(address);
        handle.join().unwrap();
        fs::remove_dir_all(&dir).unwrap();
    }

    /// The in-process generator must be the version of the macro that made the module.
    #[test]
    fn the_bindings_generator_is_the_version_of_wasm_bindgen() {
        let lock = fs::read_to_string(root().join("Cargo.lock")).unwrap();
        let version_of = |name: &str| {
            let entry = format!("name = \"{name}\"\nversion = ");
            let at = lock.find(&entry).unwrap_or_else(|| panic!("{name} not in Cargo.lock")) + entry.len();
            lock[at..].lines().next().unwrap().trim_matches('"').to_string()
        };
        assert_eq!(version_of("wasm-bindgen-cli-support"), version_of("wasm-bindgen"));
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

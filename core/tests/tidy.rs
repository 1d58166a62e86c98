//! The architecture invariants of ARCHITECTURE.md, checked on the source tree (after
//! rust-analyzer's tidy tests): the core's modules form a graph without cycles, the FMI
//! layer knows nothing of robots, every public module has a `//!` doc, every
//! citation of docs/SPEC.md names a section that exists, the one its topic is in, and
//! no text speaks of a tracker's issues.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

fn repo() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("the repository holds core/")
}

/// Every file under `dir` whose name ends with one of `extensions`, build output,
/// dependencies and git's files left out, sorted.
fn files(dir: &Path, extensions: &[&str]) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(dir) = todo.pop() {
        for entry in fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
            let path = entry.expect("a directory entry").path();
            let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default();
            if path.is_dir() {
                if !matches!(name, "target" | "node_modules" | ".git" | ".venv" | "__pycache__") {
                    todo.push(path);
                }
            } else if extensions.iter().any(|e| name.ends_with(e)) {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}

fn read(path: &Path) -> String {
    fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn relative(path: &Path) -> String {
    path.strip_prefix(repo()).unwrap_or(path).display().to_string()
}

// ---- the core's modules form a DAG ----

/// The core's top-level module of each file (`tension/catenary.rs` is `tension`) and
/// the top-level modules its `use crate::` lines and its paths `crate::name::` in code
/// name, comments and test modules left out (a test may use any module).
fn core_graph() -> BTreeMap<String, BTreeSet<String>> {
    let src = repo().join("core/src");
    let modules: BTreeSet<String> = files(&src, &[".rs"])
        .iter()
        .map(|p| top_module(&src, p))
        .filter(|m| m != "lib")
        .collect();
    let mut graph: BTreeMap<String, BTreeSet<String>> = modules.iter().map(|m| (m.clone(), BTreeSet::new())).collect();
    for path in files(&src, &[".rs"]) {
        let from = top_module(&src, &path);
        if from == "lib" {
            continue;
        }
        let text = read(&path);
        let code = text.split("#[cfg(test)]\nmod tests").next().unwrap_or_default();
        let mut lines = code.lines();
        while let Some(line) = lines.next() {
            let line = line.trim_start();
            let line = line.strip_prefix("pub ").unwrap_or(line);
            let line = line.strip_prefix("pub(crate) ").unwrap_or(line);
            let mut add = |name: String| {
                if name != from && modules.contains(&name) {
                    graph.get_mut(&from).expect("a module").insert(name);
                }
            };
            let Some(used) = line.strip_prefix("use crate::") else {
                if !line.starts_with("//") {
                    inline_paths(line).into_iter().for_each(&mut add);
                }
                continue;
            };
            let mut statement = used.to_string();
            while !statement.contains(';') {
                statement.push_str(lines.next().unwrap_or(";"));
            }
            used_modules(statement.split(';').next().unwrap_or_default())
                .into_iter()
                .for_each(add);
        }
    }
    graph
}

fn top_module(src: &Path, path: &Path) -> String {
    let rel = path.strip_prefix(src).expect("under src");
    let first = rel.components().next().expect("a file").as_os_str().to_string_lossy();
    first.trim_end_matches(".rs").to_string()
}

/// The module of each path `crate::name::` written in a line of code (`name`).
fn inline_paths(line: &str) -> Vec<String> {
    line.split("crate::")
        .skip(1)
        .filter_map(|rest| {
            let name: String = rest.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
            rest[name.len()..].starts_with("::").then_some(name)
        })
        .collect()
}

/// The first path segment of each tree of `use crate::{a::X, b}` (`a`, `b`).
fn used_modules(tree: &str) -> Vec<String> {
    let tree = tree.trim();
    let Some(inner) = tree.strip_prefix('{') else {
        return vec![tree.split("::").next().unwrap_or_default().trim().to_string()];
    };
    let mut names = Vec::new();
    let (mut depth, mut start) = (0, true);
    let mut name = String::new();
    for c in inner.chars() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                names.push(std::mem::take(&mut name));
                start = true;
                continue;
            }
            _ => {}
        }
        if depth == 0 && start {
            if c.is_alphanumeric() || c == '_' {
                name.push(c);
            } else if !name.is_empty() {
                start = false;
            }
        }
    }
    names.push(name);
    names.into_iter().filter(|n| !n.is_empty()).collect()
}

/// The strongly connected components with more than one module (Tarjan's algorithm).
fn cycles(graph: &BTreeMap<String, BTreeSet<String>>) -> Vec<BTreeSet<String>> {
    struct Walk<'a> {
        graph: &'a BTreeMap<String, BTreeSet<String>>,
        index: BTreeMap<&'a str, usize>,
        low: BTreeMap<&'a str, usize>,
        stack: Vec<&'a str>,
        out: Vec<BTreeSet<String>>,
    }
    impl<'a> Walk<'a> {
        fn visit(&mut self, v: &'a str) {
            let i = self.index.len();
            self.index.insert(v, i);
            self.low.insert(v, i);
            self.stack.push(v);
            for w in &self.graph[v] {
                let w = w.as_str();
                if !self.index.contains_key(w) {
                    self.visit(w);
                    let low = self.low[v].min(self.low[w]);
                    self.low.insert(v, low);
                } else if self.stack.contains(&w) {
                    let low = self.low[v].min(self.index[w]);
                    self.low.insert(v, low);
                }
            }
            if self.low[v] == self.index[v] {
                let mut component = BTreeSet::new();
                while let Some(w) = self.stack.pop() {
                    component.insert(w.to_string());
                    if w == v {
                        break;
                    }
                }
                if component.len() > 1 {
                    self.out.push(component);
                }
            }
        }
    }
    let mut walk = Walk {
        graph,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        out: Vec::new(),
    };
    for v in graph.keys() {
        if !walk.index.contains_key(v.as_str()) {
            walk.visit(v);
        }
    }
    walk.out
}

#[test]
fn the_core_modules_form_a_dag() {
    let graph = core_graph();
    assert!(
        graph["tension"].contains("cable"),
        "the parser sees `use crate::` lines: {graph:?}"
    );
    assert!(
        graph["symmetric3"].contains("vec3"),
        "and `use crate::{{..}}` trees: {graph:?}"
    );
    assert!(
        graph["robot"].contains("elastic"),
        "and paths `crate::name::` in code: {graph:?}"
    );
    let found = cycles(&graph);
    let edges = |cycle: &BTreeSet<String>| cycle.iter().map(|m| (m.clone(), graph[m].clone())).collect::<Vec<_>>();
    assert!(
        found.is_empty(),
        "cycles among the core's modules: {:?}",
        found.iter().map(edges).collect::<Vec<_>>()
    );
}

#[test]
fn the_cycle_finder_finds_cycles_and_only_them() {
    let graph = |edges: &[(&str, &str)]| {
        let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
        for (a, b) in edges {
            g.entry(a.to_string()).or_default().insert(b.to_string());
            g.entry(b.to_string()).or_default();
        }
        g
    };
    assert!(cycles(&graph(&[("a", "b"), ("b", "c"), ("a", "c")])).is_empty());
    let found = cycles(&graph(&[("a", "b"), ("b", "c"), ("c", "a"), ("c", "d")]));
    assert_eq!(found, vec![["a", "b", "c"].iter().map(|s| s.to_string()).collect()]);
    assert_eq!(used_modules("{a::X, b, c::{d, e}}"), ["a", "b", "c"]);
    assert_eq!(used_modules("tension::{Constraint, SolveError}"), ["tension"]);
    assert_eq!(
        inline_paths("let m = crate::winch::cable_states(crate::x, crate::y::Z);"),
        ["winch", "y"]
    );
}

// ---- fmi knows nothing of robots ----

/// Words of the robot's world: none may appear in the generic FMI layer.
const ROBOT_WORDS: [&str; 12] = [
    "robot", "robots", "cable", "cables", "pose", "poses", "tension", "tensions", "winch", "winches", "pulley",
    "pulleys",
];

#[test]
fn fmi_knows_nothing_of_robots() {
    let fmi = repo().join("fmi");
    let mut offences = Vec::new();
    for path in files(&fmi, &[".rs", ".toml", ".md"]) {
        for (n, line) in read(&path).lines().enumerate() {
            let words = line.split(|c: char| !c.is_alphanumeric()).map(str::to_lowercase);
            if let Some(word) = words.into_iter().find(|w| ROBOT_WORDS.contains(&w.as_str())) {
                offences.push(format!("{}:{}: {word}", relative(&path), n + 1));
            }
        }
    }
    assert!(offences.is_empty(), "robot words in fmi/: {offences:#?}");
    let manifest = read(&fmi.join("Cargo.toml"));
    let dependencies = manifest.split("[dependencies]").nth(1).unwrap_or_default();
    assert!(
        !dependencies.lines().any(|l| l.trim_start().starts_with("cablestab")),
        "fmi/ depends on no crate of the project"
    );
}

// ---- every public module has a `//!` doc ----

/// The file of module `name` declared in `parent` (`a.rs` or `a/mod.rs` beside a
/// `lib.rs`, `main.rs` or `mod.rs`; under `parent/` otherwise).
fn module_file(parent: &Path, name: &str) -> Option<PathBuf> {
    let stem = parent.file_stem()?.to_str()?;
    let dir = parent.parent()?;
    let dir = if matches!(stem, "lib" | "main" | "mod") {
        dir.to_path_buf()
    } else {
        dir.join(stem)
    };
    [dir.join(format!("{name}.rs")), dir.join(name).join("mod.rs")]
        .into_iter()
        .find(|p| p.is_file())
}

fn has_module_doc(path: &Path) -> bool {
    read(path)
        .lines()
        .find(|l| !l.trim().is_empty())
        .is_some_and(|l| l.starts_with("//!"))
}

#[test]
fn every_public_module_has_a_module_doc() {
    let mut checked = 0;
    let mut missing = Vec::new();
    for krate in ["core", "cli", "fmi", "fmu", "plant", "wasm", "python", "xtask"] {
        let src = repo().join(krate).join("src");
        let roots = ["lib.rs", "main.rs"].map(|r| src.join(r));
        for root in roots.iter().filter(|r| r.is_file()) {
            checked += 1;
            if !has_module_doc(root) {
                missing.push(relative(root));
            }
        }
        for path in files(&src, &[".rs"]) {
            for line in read(&path).lines() {
                let line = line.trim_start();
                let Some(rest) = line.strip_prefix("pub mod ") else {
                    continue;
                };
                let Some(name) = rest.strip_suffix(';') else { continue }; // inline: outer docs
                let file = module_file(&path, name.trim())
                    .unwrap_or_else(|| panic!("{}: no file for `pub mod {name}`", relative(&path)));
                checked += 1;
                if !has_module_doc(&file) {
                    missing.push(relative(&file));
                }
            }
        }
    }
    assert!(checked > 50, "only {checked} modules found: the walk is broken");
    assert!(missing.is_empty(), "public modules without a `//!` doc: {missing:#?}");
}

// ---- every docs/SPEC.md citation names the section its topic is in ----

/// The numbers and titles of docs/SPEC.md's sections (`"10.5"`, `"Samples and
/// trajectories"`), and the items of the numbered lists of a section without
/// subsections (`"8.7"`, the text of item 7 of section 8).
fn spec_sections() -> BTreeMap<String, String> {
    let mut sections = BTreeMap::new();
    let mut items = BTreeMap::new();
    let mut current = String::new();
    for line in read(&repo().join("docs/SPEC.md")).lines() {
        if let Some(heading) = line.strip_prefix("## ").or_else(|| line.strip_prefix("### ")) {
            let (number, title) = heading.split_once(' ').unwrap_or((heading, ""));
            let number = number.trim_end_matches('.');
            if number.chars().all(|c| c.is_ascii_digit() || c == '.') {
                current = number.to_string();
                sections.insert(current.clone(), title.to_string());
            }
        } else if let Some((k, text)) = line.split_once(". ") {
            // item k of a numbered list in section N, cited as N.k
            if !k.is_empty() && k.chars().all(|c| c.is_ascii_digit()) && !current.contains('.') {
                items.insert(format!("{current}.{k}"), text.to_string());
            }
        }
    }
    let with_subsections: BTreeSet<String> = sections
        .keys()
        .filter_map(|n| n.split_once('.').map(|(s, _)| s.to_string()))
        .collect();
    for (number, text) in items {
        let section = number.split_once('.').map(|(s, _)| s.to_string()).unwrap_or_default();
        if !with_subsections.contains(&section) {
            sections.insert(number, text);
        }
    }
    sections
}

/// Topics whose citations must cite their own section: a phrase of a heading. A
/// citation whose last 40 characters before it hold the phrase cites that section
/// (or one of its subsections).
const TOPICS: [&str; 7] = [
    "pose record",
    "natural frequencies",
    "grey relational",
    "winch lengths",
    "forward statics",
    "limits of magnitude",
    "samples and trajectories",
];

/// Every "docs/SPEC.md section N" and "docs/SPEC.md N" in the tree: the file and
/// line, the cited number, and the text before it (comment markers and line breaks
/// made single spaces).
fn spec_citations() -> Vec<(String, String, String)> {
    let mut out = Vec::new();
    let extensions = [".rs", ".md", ".py", ".js", ".mjs", ".h", ".html", ".toml"];
    for path in files(repo(), &extensions) {
        let text = read(&path);
        let mut flat = String::new();
        let mut line_of = Vec::new();
        for (n, line) in text.lines().enumerate() {
            let line = line.trim_start().trim_start_matches(['/', '!', '#', '*', '"']).trim();
            flat.push_str(line);
            flat.push(' ');
            line_of.resize(flat.len(), n + 1);
        }
        let mut from = 0;
        while let Some(at) = flat[from..].find("docs/SPEC.md") {
            let at = from + at;
            from = at + "docs/SPEC.md".len();
            let rest = &flat[from..];
            let rest = rest
                .strip_prefix(" section ")
                .or_else(|| rest.strip_prefix(" sections "))
                .unwrap_or(rest);
            let number: String = rest
                .trim_start()
                .chars()
                .take_while(|c| c.is_ascii_digit() || *c == '.')
                .collect();
            let number = number.trim_end_matches('.');
            if number.is_empty() {
                continue;
            }
            let before = flat[..at].chars().rev().take(40).collect::<Vec<_>>();
            let before: String = before.into_iter().rev().collect();
            let place = format!("{}:{}", relative(&path), line_of[at]);
            out.push((place, number.to_string(), before.to_lowercase()));
        }
    }
    out
}

#[test]
fn spec_citations_name_the_section_of_their_topic() {
    let sections = spec_sections();
    assert_eq!(
        sections
            .get("11")
            .map(String::as_str)
            .map(|t| t.starts_with("The pose record")),
        Some(true)
    );
    let section_of = |phrase: &str| {
        let holders: Vec<_> = sections
            .iter()
            .filter(|(_, title)| title.to_lowercase().contains(phrase))
            .map(|(n, _)| n.clone())
            .collect();
        // the outermost heading holding the phrase: its subsections are within it
        let outermost = holders.iter().min_by_key(|n| n.len());
        outermost
            .unwrap_or_else(|| panic!("{phrase:?} is in no heading of docs/SPEC.md"))
            .clone()
    };
    let topics: Vec<(&str, String)> = TOPICS.iter().map(|t| (*t, section_of(t))).collect();
    let citations = spec_citations();
    assert!(citations.len() > 100, "only {} citations found", citations.len());
    let mut wrong = Vec::new();
    for (place, number, before) in &citations {
        if !sections.contains_key(number) {
            wrong.push(format!("{place}: section {number} does not exist"));
            continue;
        }
        for (phrase, section) in &topics {
            let within = number == section || number.starts_with(&format!("{section}."));
            if before.contains(phrase) && !within {
                wrong.push(format!("{place}: {phrase} is section {section}, not {number}"));
            }
        }
    }
    assert!(wrong.is_empty(), "citations of docs/SPEC.md: {wrong:#?}");
}

// ---- no text speaks of a tracker's issues ----

/// Where a text says "issue 7", "issues 3 and 8", "issue #4" or "the issue's": the
/// tracker is not in the repository, so the text must say what is meant.
fn tracker_mention(line: &str) -> bool {
    let line = line.to_lowercase();
    let words: Vec<&str> = line.split_whitespace().collect();
    words.windows(2).any(|pair| {
        let word = pair[0].trim_start_matches(|c: char| !c.is_alphanumeric());
        matches!(word, "issue" | "issues")
            && pair[1]
                .trim_start_matches('#')
                .starts_with(|c: char| c.is_ascii_digit())
    }) || line.contains("issue's")
        || line.contains("the issue ")
}

#[test]
fn no_text_speaks_of_a_tracker() {
    assert!(tracker_mention("The FMUs (issues 3 and 8)."));
    assert!(tracker_mention("(Issue #4) and so on"));
    assert!(tracker_mention("the issue's bound"));
    assert!(!tracker_mention("a known issue with 3 cables"));
    let extensions = [".rs", ".md", ".py", ".js", ".mjs", ".h", ".html", ".toml", ".css"];
    let mut found = Vec::new();
    for path in files(repo(), &extensions) {
        let place = relative(&path);
        // This file holds the examples above.
        if place == "core/tests/tidy.rs" {
            continue;
        }
        for (n, line) in read(&path).lines().enumerate() {
            if tracker_mention(line) {
                found.push(format!("{place}:{}: {}", n + 1, line.trim()));
            }
        }
    }
    assert!(found.is_empty(), "tracker numbers in the tree: {found:#?}");
}

// ---- no door evaluates a formula ----

/// The functions a formula of the science is made of: roots, powers, exponentials and
/// hyperbolic functions, as Rust methods (`.sqrt(`) and JavaScript's `Math.` (and `**`).
const FORMULA_CALLS: [&str; 12] = [
    "sqrt", "cbrt", "hypot", "powi", "powf", "pow", "exp", "exp_m1", "cosh", "sinh", "tanh", "asinh",
];

/// The doors: every crate but the core, and the page's scripts.
const DOORS: [&str; 6] = ["wasm/src", "www/src", "fmu/src", "plant/src", "cli/src", "python/src"];

/// Lines that may: drawing, not science (a round tick step `10 ** k` of a scale, the
/// zoom of the 3D view), and the paper's default pose of the page, the spiral's
/// velocity and acceleration at t = 0 (docs/SPEC.md section 5), until the page reads its
/// defaults from the core. As `path: trimmed line`.
const FORMULA_ALLOWED: [&str; 4] = [
    "www/src/heatmap.js: const p = 10 ** Math.floor(Math.log10(raw));",
    "www/src/view3d.js: const p = 10 ** Math.floor(Math.log10(raw));",
    "www/src/view3d.js: this.zoom = Math.min(4, Math.max(0.4, this.zoom * Math.exp(-e.deltaY * 0.001)));",
    "www/src/state.js: pose: { position: [28.5, 20, 10], velocity: [0, 2 * Math.PI, 0], acceleration: [-0.4 * Math.PI ** 2, 0, -0.2], external_force: [0, 0, 0] },",
];

/// `line` without its `//` comment and its string literals (a description may name
/// a formula; only code evaluates one).
fn code_of(line: &str) -> String {
    let mut code = String::new();
    let mut quote: Option<char> = None;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match quote {
            Some(q) => {
                if c == '\\' {
                    chars.next();
                } else if c == q {
                    quote = None;
                }
            }
            None if c == '/' && chars.peek() == Some(&'/') => break,
            None if c == '"' || c == '`' || (c == '\'' && !code.ends_with(|p: char| p.is_alphanumeric())) => {
                quote = Some(c)
            }
            None => code.push(c),
        }
    }
    code
}

/// Whether a line of code calls one of [`FORMULA_CALLS`] or (JavaScript's `**`) raises to
/// a power.
fn evaluates_a_formula(line: &str) -> bool {
    let code = code_of(line);
    let trimmed = code.trim_start();
    if trimmed.starts_with("///") || trimmed.starts_with("//!") || trimmed.starts_with('*') || trimmed.starts_with("/*")
    {
        return false;
    }
    let javascript_power = code.contains("**") && !code.contains("(**") && !code.contains(", **");
    javascript_power
        || FORMULA_CALLS
            .iter()
            .any(|f| code.contains(&format!(".{f}(")) || code.contains(&format!("::{f}(")))
}

#[test]
fn no_door_evaluates_a_formula() {
    assert!(evaluates_a_formula("let t = h * (1.0 + s * s).sqrt();"));
    assert!(evaluates_a_formula("const t = cable.H * Math.sqrt(1 + slope * slope);"));
    assert!(evaluates_a_formula("const p = 2 ** k;"));
    assert!(evaluates_a_formula("let y = f64::cosh(x);"));
    assert!(!evaluates_a_formula("\"dashpot 2 zeta sqrt(k m_p) along each chord\";"));
    assert!(!evaluates_a_formula("// T = H sqrt(1 + slope^2): Math.sqrt(..)"));
    assert!(!evaluates_a_formula("/** A cell: `Math.hypot(dx, dy)` in words. */"));
    assert!(!evaluates_a_formula("let within = ratio <= 1.0; // it's fine"));
    assert!(!evaluates_a_formula("#[pyo3(signature = (spec=None, **fields))]"));
    let mut found = Vec::new();
    for door in DOORS {
        for path in files(&repo().join(door), &[".rs", ".js"]) {
            let place = relative(&path);
            for (n, line) in read(&path).lines().enumerate() {
                let at = format!("{place}: {}", line.trim());
                if evaluates_a_formula(line) && !FORMULA_ALLOWED.contains(&at.as_str()) {
                    found.push(format!("{place}:{}: {}", n + 1, line.trim()));
                }
            }
        }
    }
    assert!(
        found.is_empty(),
        "a door evaluates a formula (call the core instead): {found:#?}"
    );
}

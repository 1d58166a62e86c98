//! Cross builds of the FMU library for every platform the FMUs carry, with
//! cargo-zigbuild and the zig toolchain from a pinned virtual environment under
//! `target/zig-venv`.
//!
//! Each platform is built when the machine can (the Rust target installs with
//! `rustup target add`, zig links it); otherwise it is skipped with the reason, and
//! the FMUs hold only what was built.

use std::path::PathBuf;
use std::process::Command;

use crate::machine;
use crate::shell::{self, root, run};

/// The pinned releases of the cross-linking tools (Python packages on PyPI).
const CARGO_ZIGBUILD: &str = "cargo-zigbuild==0.24.1";
const ZIGLANG: &str = "ziglang==0.17.1";

/// Set (to anything) in the environment, `cargo xtask fmu` builds only this machine's
/// platform, natively and without zig: a quick FMU for development, never one to ship.
pub const NATIVE_ONLY: &str = "CABLESTAB_FMU_NATIVE_ONLY";

/// One platform of the FMUs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Platform {
    /// Name in messages.
    pub name: &'static str,
    /// The Rust target triple.
    pub rust_target: &'static str,
    /// The cargo-zigbuild target (a glibc version suffix for Linux).
    pub zig_target: &'static str,
    /// The FMI 2.0 `binaries/` folder, if FMI 2.0 names this platform (it has one
    /// folder for macOS, `darwin64`, which gets a universal binary of both).
    pub fmi2: Option<&'static str>,
    /// The FMI 3.0 platform tuple.
    pub fmi3: &'static str,
    /// What cargo puts before the library's name ("lib" but on Windows).
    pub prefix: &'static str,
    /// The extension of the binary inside the FMU.
    pub extension: &'static str,
}

/// Linux x86-64 against glibc 2.17.
pub const LINUX_X86_64: Platform = Platform {
    name: "Linux x86-64 (glibc 2.17)",
    rust_target: "x86_64-unknown-linux-gnu",
    zig_target: "x86_64-unknown-linux-gnu.2.17",
    fmi2: Some("linux64"),
    fmi3: "x86_64-linux",
    prefix: "lib",
    extension: "so",
};

/// Windows x86-64 (MinGW ABI; the DLL imports only system DLLs).
pub const WINDOWS_X86_64: Platform = Platform {
    name: "Windows x86-64",
    rust_target: "x86_64-pc-windows-gnu",
    zig_target: "x86_64-pc-windows-gnu",
    fmi2: Some("win64"),
    fmi3: "x86_64-windows",
    prefix: "",
    extension: "dll",
};

/// Linux aarch64 against glibc 2.17 (FMI 2.0 has no name for it).
pub const LINUX_AARCH64: Platform = Platform {
    name: "Linux aarch64 (glibc 2.17)",
    rust_target: "aarch64-unknown-linux-gnu",
    zig_target: "aarch64-unknown-linux-gnu.2.17",
    fmi2: None,
    fmi3: "aarch64-linux",
    prefix: "lib",
    extension: "so",
};

/// macOS x86-64.
pub const MACOS_X86_64: Platform = Platform {
    name: "macOS x86-64",
    rust_target: "x86_64-apple-darwin",
    zig_target: "x86_64-apple-darwin",
    fmi2: Some("darwin64"),
    fmi3: "x86_64-darwin",
    prefix: "lib",
    extension: "dylib",
};

/// macOS aarch64 (Apple silicon).
pub const MACOS_AARCH64: Platform = Platform {
    name: "macOS aarch64",
    rust_target: "aarch64-apple-darwin",
    zig_target: "aarch64-apple-darwin",
    fmi2: Some("darwin64"),
    fmi3: "aarch64-darwin",
    prefix: "lib",
    extension: "dylib",
};

impl Platform {
    /// The file cargo writes for `package`.
    pub fn library(&self, package: Package) -> String {
        format!("{}{}.{}", self.prefix, package.library, self.extension)
    }
}

/// One FMU crate: its package and the name of the library it builds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Package {
    /// The cargo package.
    pub name: &'static str,
    /// The library's name (the crate name with underscores).
    pub library: &'static str,
}

/// The calculator FMU `CableRobot` (and the C ABI).
pub const CALCULATOR: Package = Package {
    name: "cablestab-fmu",
    library: "cablestab_fmu",
};

/// The plant FMU `CableRobotPlant`.
pub const PLANT: Package = Package {
    name: "cablestab-plant-fmu",
    library: "cablestab_plant_fmu",
};

/// The FMU crates, built together for each platform.
pub const PACKAGES: [Package; 2] = [CALCULATOR, PLANT];

/// Every platform, in build order (the one the tests run natively first).
pub const PLATFORMS: [Platform; 5] = [LINUX_X86_64, WINDOWS_X86_64, LINUX_AARCH64, MACOS_X86_64, MACOS_AARCH64];

/// A built binary.
#[derive(Debug, Clone)]
pub struct Built {
    /// Its platform.
    pub platform: Platform,
    /// Its crate.
    pub package: Package,
    /// The library file.
    pub path: PathBuf,
}

/// The outcome of building every platform: what was built, and what was skipped
/// with the reason.
#[derive(Debug, Default)]
pub struct Builds {
    /// The built binaries.
    pub built: Vec<Built>,
    /// `(platform, reason)` for each one skipped.
    pub skipped: Vec<(Platform, String)>,
    /// The `bin` folder of the zig virtual environment, when there is one.
    pub zig_bin: Option<PathBuf>,
}

impl Builds {
    /// The binary of `package` for `platform`, if built.
    pub fn get(&self, platform: Platform, package: Package) -> Option<&Built> {
        self.built
            .iter()
            .find(|b| b.platform == platform && b.package == package)
    }
}

/// The virtual environment `target/zig-venv` with cargo-zigbuild and zig; its `bin`
/// goes first on the PATH of the builds (cargo-zigbuild finds zig through
/// `python -m ziglang`).
fn zig_venv() -> Result<PathBuf, String> {
    let python = shell::venv("zig-venv", &[CARGO_ZIGBUILD, ZIGLANG])?;
    Ok(python.parent().expect("bin/python").to_path_buf())
}

/// The platforms whose Rust standard library is installed, after installing the
/// missing ones in one `rustup target add` (each a download); the others with why.
fn installed_platforms() -> (Vec<Platform>, Vec<(Platform, String)>) {
    let targets: Vec<&str> = PLATFORMS.iter().map(|p| p.rust_target).collect();
    let why = machine::rustup_add(&targets).err().unwrap_or_default();
    let missing = machine::rustup_missing(&targets);
    let has = |p: &Platform| !missing.contains(&p.rust_target);
    let (buildable, unavailable): (Vec<Platform>, Vec<Platform>) = PLATFORMS.iter().partition(|p| has(p));
    (buildable, unavailable.into_iter().map(|p| (p, why.clone())).collect())
}

/// The `--config` of `platform`'s own rustflags (rustc takes the last `-C opt-level`,
/// so every platform builds in one invocation):
/// - always `-fno-sanitize=undefined` for zig's linker: zig otherwise compiles its
///   UBSan runtime for every target, which no Rust object calls (the libraries come
///   out without it either way): 14 CPU-s of every Linux and macOS link on a new
///   machine, a third of their cross build (BENCHMARKS.md, the test suite);
/// - for the tests' libraries of a platform this machine does not run natively,
///   opt-level 0: Windows runs under wine and aarch64 under qemu for the harness's
///   1000 spiral steps only, macOS is only linked (no runner here), and the tests read
///   the export tables, which the opt-level does not change. The numbers do not change
///   either (no fast-math at any level: the harness compares them with Linux x86-64).
///   About half the CPU of opt-level 1.
fn target_rustflags(platform: &Platform, tests: bool) -> String {
    let mut flags = vec!["-Clink-arg=-fno-sanitize=undefined"];
    if tests && *platform != LINUX_X86_64 {
        flags.push("-Copt-level=0");
    }
    let quoted: Vec<String> = flags.iter().map(|f| format!("\"{f}\"")).collect();
    format!("target.{}.rustflags=[{}]", platform.rust_target, quoted.join(", "))
}

/// Builds the libraries in cargo profile `profile` for every platform the machine can
/// build: in one cargo invocation, so that the single-threaded LTO of one platform
/// overlaps the compiling of the others (five invocations one after the other left a
/// core idle); in the tests' profile, the platforms the tests do not run natively at
/// opt-level 0 ([`target_rustflags`]). When the invocation fails, each platform is built on its own
/// to find the ones that cannot be built here.
pub fn build_all(profile: &str) -> Builds {
    let mut builds = Builds::default();
    if std::env::var_os(NATIVE_ONLY).is_some() {
        builds.skipped = PLATFORMS
            .iter()
            .map(|&p| (p, format!("{NATIVE_ONLY} is set: this machine's platform only")))
            .collect();
        return builds;
    }
    // The Rust targets download while pip installs zig: the build needs both.
    let platforms = std::thread::spawn(installed_platforms);
    let zig = zig_venv();
    let (buildable, unavailable) = platforms.join().unwrap_or_else(|_| {
        let why = "installing the Rust targets panicked".to_string();
        (Vec::new(), PLATFORMS.iter().map(|&p| (p, why.clone())).collect())
    });
    let bin = match zig {
        Ok(bin) => bin,
        Err(e) => {
            builds.skipped = PLATFORMS
                .iter()
                .map(|&p| (p, format!("no zig toolchain: {e}")))
                .collect();
            return builds;
        }
    };
    let path = format!("{}:{}", bin.display(), std::env::var("PATH").unwrap_or_default());
    builds.zig_bin = Some(bin.clone());
    builds.skipped.extend(unavailable);
    let zigbuild = |platforms: &[Platform], config: &[&str]| {
        let mut command = Command::new(bin.join("cargo-zigbuild"));
        command.args(["zigbuild", "--profile", profile, "--lib"]).args(config);
        for package in PACKAGES {
            command.args(["-p", package.name]);
        }
        for platform in platforms {
            command.args(["--target", platform.zig_target]);
        }
        run(command.env("PATH", &path))
    };
    let build_group = |platforms: &[Platform], config: &[&str]| -> Vec<(Platform, String)> {
        if platforms.is_empty() {
            return Vec::new();
        }
        match zigbuild(platforms, config) {
            Ok(()) => Vec::new(),
            Err(all) => {
                eprintln!("xtask: the cross build of these platforms at once failed ({all}); building each on its own");
                platforms
                    .iter()
                    .filter_map(|&p| zigbuild(&[p], config).err().map(|e| (p, e)))
                    .collect()
            }
        }
    };
    let tests = profile == crate::fmu::TESTED;
    let rustflags: Vec<String> = buildable.iter().map(|p| target_rustflags(p, tests)).collect();
    let config: Vec<&str> = rustflags.iter().flat_map(|c| ["--config", c.as_str()]).collect();
    let failed = build_group(&buildable, &config);
    for platform in buildable {
        if let Some((_, e)) = failed.iter().find(|(p, _)| *p == platform) {
            builds.skipped.push((platform, e.clone()));
            continue;
        }
        let libraries = PACKAGES.map(|package| {
            let path = root()
                .join("target")
                .join(platform.rust_target)
                .join(profile)
                .join(platform.library(package));
            Built {
                platform,
                package,
                path,
            }
        });
        match libraries.iter().find(|b| !b.path.exists()) {
            None => builds.built.extend(libraries),
            Some(missing) => builds
                .skipped
                .push((platform, format!("{} was not written", missing.path.display()))),
        }
    }
    for built in &builds.built {
        eprintln!("xtask: built {}: {}", built.platform.name, built.path.display());
    }
    for (platform, why) in &builds.skipped {
        eprintln!("xtask: skipped {}: {why}", platform.name);
    }
    builds
}

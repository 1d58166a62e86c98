//! The platform tests of the FMUs: every binary in each FMU exports every
//! FMI function of the standard headers, the Linux binaries need no glibc newer than
//! 2.17, the Windows DLL imports only system DLLs; the Windows DLL steps the built-in
//! spiral under wine (and the Linux aarch64 one under qemu-user) in the C harness of
//! `tests/harness` and matches the Linux x86-64 outputs to 1e-12.

use std::collections::BTreeSet;
use std::io::Read as _;
use std::path::{Path, PathBuf};
use std::process::Command;

use cablestab_fmu::description::{token, FmiVersion, MODEL_IDENTIFIER};
use cablestab_fmu::variables::by_name;

use super::binaries;
use crate::machine;
use crate::shell::{output, root, run};

/// Relative agreement of another platform's outputs with Linux x86-64's.
const AGREEMENT: f64 = 1e-12;
/// The outputs the harness prints at each step.
const OUTPUTS: [&str; 6] = ["T1", "T2", "T3", "T4", "omega_s", "omega_d"];
/// Steps of the harness: the default experiment, 0..10 s by 0.01 s.
const STEPS: usize = 1000;
const STEP_SIZE: f64 = 0.01;

/// The functions `fmiXFunctions.h` declares (`FMIX_Export fmiXFooTYPE fmiXFoo;`),
/// from the headers fmpy ships: the standard's list, not ours.
fn declared_functions(fmpy_c_code: &Path) -> Result<BTreeSet<String>, String> {
    let mut names = BTreeSet::new();
    for header in ["fmi2Functions.h", "fmi3Functions.h"] {
        let path = fmpy_c_code.join(header);
        let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        for line in text.lines() {
            let mut words = line.split_whitespace();
            if matches!(words.next(), Some("FMI2_Export" | "FMI3_Export")) {
                if let Some(name) = words.nth(1).and_then(|w| w.strip_suffix(';')) {
                    names.insert(name.to_string());
                }
            }
        }
    }
    Ok(names)
}

/// The `binaries/...` entries of an FMU, with their bytes.
fn binaries_of(fmu: &Path) -> Result<Vec<(String, Vec<u8>)>, String> {
    let shown = fmu.display();
    let file = std::fs::File::open(fmu).map_err(|e| format!("{shown}: {e}"))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| format!("{shown}: {e}"))?;
    let mut out = Vec::new();
    for i in 0..zip.len() {
        let mut entry = zip.by_index(i).map_err(|e| format!("{shown}: {e}"))?;
        if entry.name().starts_with("binaries/") && !entry.is_dir() {
            let mut data = Vec::new();
            entry.read_to_end(&mut data).map_err(|e| format!("{shown}: {e}"))?;
            out.push((entry.name().to_string(), data));
        }
    }
    Ok(out)
}

/// Checks the export and import tables of every binary in `fmus` against the FMI
/// headers in `fmpy_c_code`; prints one line per binary.
pub fn check_binaries(fmus: &[PathBuf], fmpy_c_code: &Path) -> Result<(), String> {
    let declared = declared_functions(fmpy_c_code)?;
    if declared.len() < 100 {
        return Err(format!("read only {} FMI functions from the headers", declared.len()));
    }
    for fmu in fmus {
        let entries = binaries_of(fmu)?;
        if entries.is_empty() {
            return Err(format!("{} holds no binary", fmu.display()));
        }
        for (name, data) in entries {
            let at = format!("{}:{name}", fmu.display());
            let mut facts = vec![format!("{} KB", data.len() / 1024)];
            for slice in binaries::macho_slices(&data)? {
                let exported = binaries::fmi_exports(slice).map_err(|e| format!("{at}: {e}"))?;
                let missing: Vec<&String> = declared.difference(&exported).collect();
                let extra: Vec<&String> = exported.difference(&declared).collect();
                if !missing.is_empty() || !extra.is_empty() {
                    return Err(format!("{at}: missing exports {missing:?}, unexpected {extra:?}"));
                }
                facts.push(format!("{} FMI exports", exported.len()));
            }
            if name.ends_with(".so") {
                let newest = binaries::check_glibc(&data).map_err(|e| format!("{at}: {e}"))?;
                facts.push(format!("newest glibc symbol {newest}"));
            }
            if name.ends_with(".dll") {
                let dlls = binaries::pe_imported_dlls(&data).map_err(|e| format!("{at}: {e}"))?;
                let foreign: Vec<&String> = dlls.iter().filter(|d| !binaries::is_windows_system_dll(d)).collect();
                if !foreign.is_empty() {
                    return Err(format!("{at}: imports non-system DLLs {foreign:?}"));
                }
                facts.push(format!("imports {}", dlls.into_iter().collect::<Vec<_>>().join(" ")));
            }
            eprintln!("xtask: {at}: {}", facts.join(", "));
        }
    }
    Ok(())
}

/// What the harnesses run with (a file each package installs, the package).
const TOOLS: [(&str, &str); 4] = [
    ("/usr/bin/x86_64-w64-mingw32-gcc", "gcc-mingw-w64-x86-64"),
    ("/usr/lib/wine/wine64", "wine64"),
    ("/usr/bin/qemu-aarch64", "qemu-user"),
    ("/usr/aarch64-linux-gnu/lib/libc.so.6", "libc6-arm64-cross"),
];

/// Installs the Debian packages of [`TOOLS`] that are missing, in one apt-get run.
pub fn install_tools() -> Result<(), String> {
    machine::apt_install(&TOOLS)
}

/// The harness arguments after the program: library, GUID, steps, step size, vrs.
fn harness_arguments(library: &Path) -> Vec<String> {
    let mut args = vec![
        library.display().to_string(),
        token(FmiVersion::Fmi2),
        STEPS.to_string(),
        STEP_SIZE.to_string(),
    ];
    args.extend(
        OUTPUTS
            .iter()
            .map(|n| by_name(n).expect("an output of the table").vr.to_string()),
    );
    args
}

/// Parses the harness output: one row of numbers per step.
fn rows(text: &str) -> Result<Vec<Vec<f64>>, String> {
    let rows: Vec<Vec<f64>> = text
        .lines()
        .map(|l| {
            l.split_whitespace()
                .map(|w| w.parse::<f64>().map_err(|e| format!("{w}: {e}")))
                .collect()
        })
        .collect::<Result<_, _>>()?;
    if rows.len() != STEPS || rows.iter().any(|r| r.len() != OUTPUTS.len() + 1) {
        return Err(format!("the harness printed {} rows, expected {STEPS}", rows.len()));
    }
    Ok(rows)
}

/// The largest relative difference between two harness outputs (time included).
fn largest_difference(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    a.iter()
        .flatten()
        .zip(b.iter().flatten())
        .map(|(x, y)| (x - y).abs() / x.abs().max(y.abs()).max(1e-300))
        .filter(|d| d.is_finite())
        .fold(0.0, f64::max)
}

/// Writes the binary of `entry` in `fmu` to `path`.
fn extract(fmu: &Path, entry: &str, path: &Path) -> Result<(), String> {
    let data = binaries_of(fmu)?
        .into_iter()
        .find(|(name, _)| name == entry)
        .map(|(_, data)| data)
        .ok_or_else(|| format!("{} has no {entry}", fmu.display()))?;
    std::fs::write(path, data).map_err(|e| format!("{}: {e}", path.display()))
}

/// Steps the spiral with each platform's binary from the FMI 2.0 FMU that this
/// machine can run: natively on Linux x86-64, under wine on Windows, under
/// qemu-user on Linux aarch64 (when built); compares with Linux x86-64.
pub fn run_harnesses(fmu2: &Path, fmu3: &Path, zig_bin: Option<&Path>) -> Result<(), String> {
    let dir = root().join("target/harness");
    for sub in ["linux64", "win64", "aarch64-linux"] {
        std::fs::create_dir_all(dir.join(sub)).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let source = root().join("tests/harness/step_spiral.c");
    let id = MODEL_IDENTIFIER;

    // Linux x86-64, the reference.
    let linux = dir.join("linux64");
    extract(
        fmu2,
        &format!("binaries/linux64/{id}.so"),
        &linux.join(format!("{id}.so")),
    )?;
    run(Command::new("gcc")
        .args(["-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-o"])
        .arg(linux.join("step_spiral"))
        .arg(&source)
        .arg("-ldl"))?;
    let reference = rows(&output(
        Command::new(linux.join("step_spiral")).args(harness_arguments(&linux.join(format!("{id}.so")))),
    )?)?;

    // Windows x86-64 under wine, with the test-only bcryptprimitives stand-in (wine
    // and mingw-w64 from [`install_tools`]).
    let win = dir.join("win64");
    extract(
        fmu2,
        &format!("binaries/win64/{id}.dll"),
        &win.join(format!("{id}.dll")),
    )?;
    let mingw = "x86_64-w64-mingw32-gcc";
    run(Command::new(mingw)
        .args(["-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-o"])
        .arg(win.join("step_spiral.exe"))
        .arg(&source))?;
    run(Command::new(mingw)
        .args(["-shared", "-O2", "-Wall", "-Werror", "-o"])
        .arg(win.join("bcryptprimitives.dll"))
        .arg(root().join("tests/harness/bcryptprimitives.c"))
        .arg("-ladvapi32"))?;
    let windows = rows(&output(
        Command::new("/usr/lib/wine/wine64")
            .arg(win.join("step_spiral.exe"))
            .args(harness_arguments(Path::new(&format!("{id}.dll"))))
            .current_dir(&win)
            .env("WINEPREFIX", dir.join("wine-prefix"))
            .env("WINEDEBUG", "-all")
            .env("WINEDLLOVERRIDES", "mscoree,mshtml="),
    )?)?;
    compare("Windows x86-64 (wine)", &reference, &windows)?;

    // Linux aarch64 under qemu-user, when built and when qemu works here.
    let aarch64_entry = format!("binaries/aarch64-linux/{id}.so");
    let has_aarch64 = binaries_of(fmu3)?.iter().any(|(n, _)| *n == aarch64_entry);
    match (has_aarch64, zig_bin) {
        (true, Some(zig_bin)) => {
            let arm = dir.join("aarch64-linux");
            extract(fmu3, &aarch64_entry, &arm.join(format!("{id}.so")))?;
            run(Command::new(zig_bin.join("python"))
                .args([
                    "-m",
                    "ziglang",
                    "cc",
                    "-target",
                    "aarch64-linux-gnu.2.17",
                    "-std=c99",
                    "-O2",
                    "-o",
                ])
                .arg(arm.join("step_spiral"))
                .arg(&source))?;
            let aarch64 = rows(&output(
                Command::new("/usr/bin/qemu-aarch64")
                    .args(["-L", "/usr/aarch64-linux-gnu"])
                    .arg(arm.join("step_spiral"))
                    .args(harness_arguments(&arm.join(format!("{id}.so")))),
            )?)?;
            compare("Linux aarch64 (qemu-user)", &reference, &aarch64)?;
        }
        _ => eprintln!("xtask: no Linux aarch64 binary: not run under qemu-user"),
    }
    Ok(())
}

fn compare(name: &str, reference: &[Vec<f64>], other: &[Vec<f64>]) -> Result<(), String> {
    let difference = largest_difference(reference, other);
    eprintln!("xtask: {name}: {STEPS} spiral steps, largest relative difference from Linux x86-64 {difference:.1e}");
    if difference > AGREEMENT {
        return Err(format!(
            "{name} differs from Linux x86-64 by {difference:e} (> {AGREEMENT:e})"
        ));
    }
    Ok(())
}

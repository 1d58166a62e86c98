//! What the FMU binaries export and need, read from their ELF, PE and Mach-O headers
//! with the `object` crate: every FMI function is exported by every binary,
//! a Linux binary needs no glibc symbol version newer than 2.17, a Windows DLL
//! imports only system DLLs. Also the universal (fat) Mach-O of FMI 2's `darwin64`.

use std::collections::BTreeSet;

use object::read::elf::ElfFile64;
use object::{Object, ObjectSymbol};

/// The oldest glibc the Linux binaries must load on (RHEL 7, Ubuntu 16.04 ship newer).
pub const GLIBC_MAX: (u32, u32) = (2, 17);

/// The FMI functions a binary exports (`fmi2*` and `fmi3*`; Mach-O's leading
/// underscore removed).
pub fn fmi_exports(data: &[u8]) -> Result<BTreeSet<String>, String> {
    let file = object::File::parse(data).map_err(|e| format!("not an object file: {e}"))?;
    let mut names = BTreeSet::new();
    for export in file.exports().map_err(|e| format!("export table: {e}"))? {
        let export = export.map_err(|e| format!("export table: {e}"))?;
        let Some(name) = export.name().into_name() else {
            continue;
        };
        let name = String::from_utf8_lossy(name);
        let name = name
            .strip_prefix('_')
            .filter(|_| file.format() == object::BinaryFormat::MachO)
            .unwrap_or(&name);
        if name.starts_with("fmi2") || name.starts_with("fmi3") {
            names.insert(name.to_string());
        }
    }
    if file.format() == object::BinaryFormat::Elf {
        // ELF `exports()` lists every global dynamic symbol; keep the defined ones.
        let defined: BTreeSet<String> = file
            .dynamic_symbols()
            .filter(|s| !s.is_undefined() && s.is_global())
            .filter_map(|s| s.name().ok().map(str::to_string))
            .collect();
        names.retain(|n| defined.contains(n));
    }
    Ok(names)
}

/// The glibc symbol versions (`GLIBC_2.x`) a 64-bit ELF binary needs, from its
/// `.gnu.version_r` section: what the dynamic loader checks before it loads it.
pub fn glibc_versions(data: &[u8]) -> Result<BTreeSet<(u32, u32, u32)>, String> {
    let elf = ElfFile64::<object::Endianness>::parse(data).map_err(|e| format!("not a 64-bit ELF file: {e}"))?;
    let endian = elf.endian();
    let sections = elf.elf_section_table();
    let mut versions = BTreeSet::new();
    let Some((mut needs, link)) = sections.gnu_verneed(endian, data).map_err(|e| e.to_string())? else {
        return Ok(versions);
    };
    let strings = sections.strings(endian, data, link).map_err(|e| e.to_string())?;
    while let Some((_, mut aux)) = needs.next().map_err(|e| e.to_string())? {
        while let Some(entry) = aux.next().map_err(|e| e.to_string())? {
            let name = entry.name(endian, strings).map_err(|e| e.to_string())?;
            if let Some(version) = String::from_utf8_lossy(name).strip_prefix("GLIBC_") {
                let mut parts = version.split('.').map(|p| p.parse::<u32>().unwrap_or(0));
                let major = parts.next().unwrap_or(0);
                versions.insert((major, parts.next().unwrap_or(0), parts.next().unwrap_or(0)));
            }
        }
    }
    Ok(versions)
}

/// Checks that a Linux binary needs no glibc newer than [`GLIBC_MAX`]; returns the
/// newest it needs, as text.
pub fn check_glibc(data: &[u8]) -> Result<String, String> {
    let versions = glibc_versions(data)?;
    let newest = versions.iter().next_back().copied().unwrap_or((0, 0, 0));
    let show = |(a, b, c): (u32, u32, u32)| {
        if c == 0 {
            format!("GLIBC_{a}.{b}")
        } else {
            format!("GLIBC_{a}.{b}.{c}")
        }
    };
    if (newest.0, newest.1) > GLIBC_MAX {
        let too_new: Vec<String> = versions
            .iter()
            .filter(|v| (v.0, v.1) > GLIBC_MAX)
            .map(|&v| show(v))
            .collect();
        return Err(format!(
            "needs {} (newer than glibc {}.{})",
            too_new.join(", "),
            GLIBC_MAX.0,
            GLIBC_MAX.1
        ));
    }
    Ok(show(newest))
}

/// The DLLs a Windows binary imports from, lower case.
pub fn pe_imported_dlls(data: &[u8]) -> Result<BTreeSet<String>, String> {
    let file = object::File::parse(data).map_err(|e| format!("not an object file: {e}"))?;
    file.imports()
        .map_err(|e| format!("import table: {e}"))?
        .map(|i| {
            i.map(|i| String::from_utf8_lossy(i.library()).to_ascii_lowercase())
                .map_err(|e| format!("import table: {e}"))
        })
        .collect()
}

/// Whether every Windows 10+ installation has `dll`: the system DLLs Rust's std
/// imports, and the API sets (`api-ms-win-*`, the Universal C Runtime zig links
/// against). A DLL importing anything else (say libgcc_s_seh-1.dll) would not load.
pub fn is_windows_system_dll(dll: &str) -> bool {
    dll.starts_with("api-ms-win-") || WINDOWS_SYSTEM_DLLS.contains(&dll)
}

const WINDOWS_SYSTEM_DLLS: &[&str] = &[
    "kernel32.dll",
    "ntdll.dll",
    "bcryptprimitives.dll",
    "advapi32.dll",
    "ws2_32.dll",
    "userenv.dll",
    "msvcrt.dll",
    "ucrtbase.dll",
];

/// A universal ("fat") Mach-O holding the thin Mach-O `slices` (FMI 2 has one macOS
/// platform, `darwin64`, for both architectures). Layout of `<mach-o/fat.h>`: the
/// big-endian header (magic 0xcafebabe, count), one `fat_arch` per slice (cputype,
/// cpusubtype, offset, size, log2 alignment), each slice at a 16 KiB boundary.
pub fn fat_macho(slices: &[&[u8]]) -> Result<Vec<u8>, String> {
    const ALIGN_LOG2: u32 = 14;
    const ALIGN: usize = 1 << ALIGN_LOG2;
    let mut header = Vec::new();
    header.extend_from_slice(&0xcafe_babe_u32.to_be_bytes());
    header.extend_from_slice(&(slices.len() as u32).to_be_bytes());
    let mut offset = ALIGN;
    let mut placed = Vec::new();
    for slice in slices {
        // A thin 64-bit Mach-O: little-endian magic 0xfeedfacf, then cputype and
        // cpusubtype.
        if slice.len() < 12 || slice[..4] != 0xfeed_facf_u32.to_le_bytes() {
            return Err("a slice is not a thin 64-bit Mach-O".into());
        }
        let cputype = u32::from_le_bytes(slice[4..8].try_into().expect("4 bytes"));
        let cpusubtype = u32::from_le_bytes(slice[8..12].try_into().expect("4 bytes"));
        for field in [cputype, cpusubtype, offset as u32, slice.len() as u32, ALIGN_LOG2] {
            header.extend_from_slice(&field.to_be_bytes());
        }
        placed.push(offset);
        offset = (offset + slice.len()).div_ceil(ALIGN) * ALIGN;
    }
    let mut out = header;
    for (slice, at) in slices.iter().zip(placed) {
        out.resize(at, 0);
        out.extend_from_slice(slice);
    }
    Ok(out)
}

/// The thin slices of a universal Mach-O (or the file itself when thin), for the
/// export check.
pub fn macho_slices(data: &[u8]) -> Result<Vec<&[u8]>, String> {
    if data.len() < 8 || data[..4] != 0xcafe_babe_u32.to_be_bytes() {
        return Ok(vec![data]);
    }
    let word = |at: usize| -> Result<usize, String> {
        data.get(at..at + 4)
            .map(|b| u32::from_be_bytes(b.try_into().expect("4 bytes")) as usize)
            .ok_or_else(|| "truncated universal Mach-O".to_string())
    };
    let count = word(4)?;
    (0..count)
        .map(|i| {
            let entry = 8 + 20 * i;
            let (offset, size) = (word(entry + 8)?, word(entry + 12)?);
            data.get(offset..offset + size)
                .ok_or_else(|| "a slice lies outside the universal Mach-O".to_string())
        })
        .collect()
}

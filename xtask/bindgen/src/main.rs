//! `xtask-bindgen <module.wasm> <out-dir>`: the JavaScript bindings of the page's
//! module (`--target web`), generated in-process by `wasm-bindgen-cli-support`, pinned
//! to the exact version of `wasm-bindgen` (the generator and the macro must agree).
//! The options are those the wasm-bindgen CLI was run with: `--target web
//! --no-typescript --remove-name-section --remove-producers-section`, with the CLI's
//! default module path kept.

use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<PathBuf> = std::env::args_os().skip(1).map(PathBuf::from).collect();
    let [wasm, out] = args.as_slice() else {
        eprintln!("usage: xtask-bindgen <module.wasm> <out-dir>");
        return ExitCode::from(2);
    };
    let generated = wasm_bindgen_cli_support::Bindgen::new()
        .input_path(wasm)
        .web(true)
        .and_then(|b| {
            b.typescript(false)
                .omit_default_module_path(false)
                .remove_name_section(true)
                .remove_producers_section(true)
                .generate(out)
        });
    match generated {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("wasm-bindgen on {}: {e:#}", wasm.display());
            ExitCode::FAILURE
        }
    }
}

//! WebAssembly bindings (issue 4).

//! The documentation cannot go stale: every `$ cablestab ...` (and `$ cat ...`) line in
//! the `console` blocks of README.md and docs/*.md runs from the workspace root, and
//! its output must be the text shown (trycmd; `...` on a line of its own elides lines).
//!
//! After an intended change of the output, rewrite the shown text from the program:
//! `TRYCMD=overwrite cargo test -p cablestab-cli --test docs`, then review the diff.

use std::path::Path;

#[test]
fn documented_commands_print_what_the_documentation_shows() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("cli/ is in the workspace");
    // The examples name files relative to the root (examples/..., target/...).
    std::env::set_current_dir(root).unwrap();
    std::fs::create_dir_all("target").unwrap();
    // trycmd silently skips other blocks: make sure the examples are still console blocks.
    let readme = std::fs::read_to_string("README.md").unwrap();
    let examples = readme.matches("\n$ cablestab ").count();
    assert!(
        readme.contains("```console\n$ cablestab ") && examples >= 8,
        "{examples} examples"
    );
    trycmd::TestCases::new()
        .register_bin("cablestab", Path::new(env!("CARGO_BIN_EXE_cablestab")))
        .register_bin("cat", Path::new("/bin/cat"))
        .case("README.md")
        .case("docs/*.md");
}

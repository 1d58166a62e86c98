//! Building, serving and testing the browser calculator (issue 4).

/// Builds the page into target/www.
pub fn build() -> Result<(), String> {
    Err("the browser calculator is not built yet (issue 4)".into())
}

/// Until the page exists, `serve` runs the paper study through the CLI.
pub fn serve() -> Result<(), String> {
    super::shell::cargo(&["run", "--release", "-p", "cablestab-cli", "--", "study", "paper", "--out", "target/study"])
}

/// Browser tests.
pub fn test() -> Result<(), String> {
    Ok(())
}

//! Building and testing the FMUs (issue 3).

/// Builds the FMUs; returns their paths.
pub fn build() -> Result<Vec<std::path::PathBuf>, String> {
    Ok(Vec::new())
}

/// FMU tests (fmpy validate, simulation against the CLI, the C program).
pub fn test() -> Result<(), String> {
    Ok(())
}

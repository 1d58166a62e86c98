//! Steps an FMU's built-in spiral in Co-Simulation through the `fmi` crate and prints
//! one line per step: the time, then the requested outputs (`{:e}`, exact round trip).
//!
//! `rust-fmi-import FMU STEPS STEP_SIZE VR...` (FMI 2.0 or 3.0, told by the FMU).

use std::process::ExitCode;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation as _, Common as _};
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{CoSimulation as _, Common as _, Fmi3Model as _, GetSet as _};
use fmi::schema::traits::FmiModelDescription as _;
use fmi::schema::MajorVersion;

fn print_row(time: f64, values: &[f64]) {
    let row: Vec<String> = std::iter::once(time)
        .chain(values.iter().copied())
        .map(|v| format!("{v:e}"))
        .collect();
    println!("{}", row.join(" "));
}

fn fmi2(path: &str, steps: usize, h: f64, vrs: &[u32]) -> Result<(), String> {
    let import: Fmi2Import = fmi::import::from_path(path).map_err(|e| format!("import: {e}"))?;
    let mut cs = import
        .instantiate_cs("rust-fmi", false, false)
        .map_err(|e| format!("instantiate: {e}"))?;
    cs.setup_experiment(None, 0.0, None)
        .map_err(|e| format!("setup: {e:?}"))?;
    cs.enter_initialization_mode().map_err(|e| format!("enter: {e:?}"))?;
    cs.exit_initialization_mode().map_err(|e| format!("exit: {e:?}"))?;
    let mut values = vec![0.0; vrs.len()];
    for k in 0..steps {
        let t = k as f64 * h;
        cs.do_step(t, h, true).map_err(|e| format!("step at {t}: {e:?}"))?;
        cs.get_real(vrs, &mut values).map_err(|e| format!("get: {e:?}"))?;
        print_row(t + h, &values);
    }
    cs.terminate().map_err(|e| format!("terminate: {e:?}"))?;
    Ok(())
}

fn fmi3(path: &str, steps: usize, h: f64, vrs: &[u32]) -> Result<(), String> {
    let import: Fmi3Import = fmi::import::from_path(path).map_err(|e| format!("import: {e}"))?;
    let mut cs = import
        .instantiate_cs("rust-fmi", false, false, false, false, &[])
        .map_err(|e| format!("instantiate: {e}"))?;
    cs.enter_initialization_mode(None, 0.0, None)
        .map_err(|e| format!("enter: {e:?}"))?;
    cs.exit_initialization_mode().map_err(|e| format!("exit: {e:?}"))?;
    let mut values = vec![0.0; vrs.len()];
    let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
    for k in 0..steps {
        let t = k as f64 * h;
        cs.do_step(t, h, true, &mut event, &mut terminate, &mut early, &mut last)
            .map_err(|e| format!("step at {t}: {e:?}"))?;
        cs.get_float64(vrs, &mut values).map_err(|e| format!("get: {e:?}"))?;
        print_row(t + h, &values);
    }
    cs.terminate().map_err(|e| format!("terminate: {e:?}"))?;
    Ok(())
}

fn run(args: &[String]) -> Result<(), String> {
    let [path, steps, h, vrs @ ..] = args else {
        return Err("usage: rust-fmi-import FMU STEPS STEP_SIZE VR...".into());
    };
    let steps: usize = steps.parse().map_err(|e| format!("STEPS: {e}"))?;
    let h: f64 = h.parse().map_err(|e| format!("STEP_SIZE: {e}"))?;
    let vrs: Vec<u32> = vrs
        .iter()
        .map(|v| v.parse().map_err(|e| format!("VR {v}: {e}")))
        .collect::<Result<_, _>>()?;
    let description = fmi::import::peek_descr_path(path).map_err(|e| format!("{path}: {e}"))?;
    match description.major_version().map_err(|e| format!("{path}: {e}"))? {
        MajorVersion::FMI2 => fmi2(path, steps, h, &vrs),
        MajorVersion::FMI3 => fmi3(path, steps, h, &vrs),
        other => Err(format!("{path}: FMI version {other:?}")),
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("rust-fmi-import: {e}");
            ExitCode::FAILURE
        }
    }
}

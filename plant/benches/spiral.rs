//! The plant FMU along the paper's spiral, natively through the exported FMI 2.0
//! functions (`cargo bench -p cablestab-plant-fmu --bench spiral`): a benchmark
//! harness printing medians, not a test.
//!
//! - Co-Simulation: 10 s of the spiral's feed-forward lengths at 1 ms communication
//!   steps (`fmi2SetReal` of L0_1..L0_4, `fmi2DoStep`, `fmi2GetReal` of x, y, z or of
//!   every output), median wall time of 5 runs (target: <= 0.5 s), with the
//!   largest tracking error;
//! - Model Exchange: one `fmi2SetContinuousStates` + `fmi2GetDerivatives` at a state
//!   near the last (warm), median over 10 000 calls (target <= 10 us).

use std::ffi::{c_void, CString};
use std::time::Instant;

use cablestab_fmi::description::{token, FmiVersion};
use cablestab_fmi::Model;
use cablestab_plant_fmu::feedforward::{spiral_lengths, Sample};
use cablestab_plant_fmu::fmi2::{self, CallbackFunctions};
use cablestab_plant_fmu::model::PlantModel;
use cablestab_plant_fmu::variables::{vr, STATES};

const STEP: f64 = 1e-3;
const RUNS: usize = 5;

struct Instance {
    c: *mut c_void,
    _callbacks: Box<CallbackFunctions>,
}

impl Instance {
    /// An initialised instance (`fmu_type` 0 Model Exchange, 1 Co-Simulation) at the
    /// spiral's start state.
    fn new(fmu_type: i32, start: &Sample) -> Instance {
        let callbacks = Box::new(CallbackFunctions {
            logger: None,
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: std::ptr::null_mut(),
        });
        let name = CString::new("bench").unwrap();
        let guid = CString::new(token(&PlantModel::INFO, FmiVersion::Fmi2)).unwrap();
        let c = unsafe {
            fmi2::fmi2Instantiate(
                name.as_ptr(),
                fmu_type,
                guid.as_ptr(),
                std::ptr::null(),
                &*callbacks,
                0,
                0,
            )
        };
        assert!(!c.is_null());
        let instance = Instance {
            c,
            _callbacks: callbacks,
        };
        unsafe {
            assert_eq!(fmi2::fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), 0);
            assert_eq!(fmi2::fmi2EnterInitializationMode(c), 0);
            assert_eq!(
                fmi2::fmi2SetBoolean(c, [vr::START_AT_REST].as_ptr(), 1, [0].as_ptr()),
                0
            );
            let refs = [vr::X0, vr::Y0, vr::Z0, vr::VX0, vr::VY0, vr::VZ0];
            let values: Vec<f64> = start.position.iter().chain(&start.velocity).copied().collect();
            assert_eq!(fmi2::fmi2SetReal(c, refs.as_ptr(), 6, values.as_ptr()), 0);
            instance.set_lengths(&start.lengths);
            assert_eq!(fmi2::fmi2ExitInitializationMode(c), 0);
        }
        instance
    }

    fn set_lengths(&self, lengths: &[f64; 4]) {
        let refs = [vr::L0_1, vr::L0_2, vr::L0_3, vr::L0_4];
        assert_eq!(
            unsafe { fmi2::fmi2SetReal(self.c, refs.as_ptr(), 4, lengths.as_ptr()) },
            0
        );
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        unsafe { fmi2::fmi2FreeInstance(self.c) };
    }
}

/// One Co-Simulation run over the samples, reading the position (the states) or
/// every output at each step; the wall time and the largest distance from the spiral.
fn co_simulation(samples: &[Sample], every_output: bool) -> (f64, f64) {
    let instance = Instance::new(1, &samples[0]);
    let refs: Vec<u32> = if every_output {
        (vr::X..=vr::INDICATOR4).collect()
    } else {
        vec![vr::X, vr::Y, vr::Z]
    };
    let mut position = vec![0.0; refs.len()];
    let mut error: f64 = 0.0;
    let start = Instant::now();
    for (k, pair) in samples.windows(2).enumerate() {
        instance.set_lengths(&pair[0].lengths);
        assert_eq!(unsafe { fmi2::fmi2DoStep(instance.c, k as f64 * STEP, STEP, 1) }, 0);
        assert_eq!(
            unsafe { fmi2::fmi2GetReal(instance.c, refs.as_ptr(), 3, position.as_mut_ptr()) },
            0
        );
        let gap = (0..3)
            .map(|i| (position[i] - pair[1].position[i]).powi(2))
            .sum::<f64>()
            .sqrt();
        error = error.max(gap);
    }
    (start.elapsed().as_secs_f64(), error)
}

/// Median of `fmi2SetContinuousStates` + `fmi2GetDerivatives` at states along the
/// spiral's start (each a little away from the last), in seconds.
fn derivative_evaluation(samples: &[Sample]) -> f64 {
    let instance = Instance::new(0, &samples[0]);
    unsafe {
        assert_eq!(fmi2::fmi2EnterContinuousTimeMode(instance.c), 0);
    }
    let mut times = Vec::with_capacity(10_000);
    let mut dx = [0.0; STATES.len()];
    for sample in samples.iter().take(10_000) {
        let x: Vec<f64> = sample.position.iter().chain(&sample.velocity).copied().collect();
        let start = Instant::now();
        unsafe {
            assert_eq!(fmi2::fmi2SetContinuousStates(instance.c, x.as_ptr(), x.len()), 0);
            assert_eq!(fmi2::fmi2GetDerivatives(instance.c, dx.as_mut_ptr(), dx.len()), 0);
        }
        times.push(start.elapsed().as_secs_f64());
    }
    median(&mut times)
}

fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

fn main() {
    let samples = spiral_lengths(STEP, 10.0).expect("the spiral's feed-forward");
    for (every_output, read) in [(false, "x, y, z"), (true, "every output")] {
        let mut walls = Vec::new();
        let mut error = 0.0;
        for _ in 0..RUNS {
            let (wall, e) = co_simulation(&samples, every_output);
            walls.push(wall);
            error = e;
        }
        println!(
            "CableRobotPlant CS, 10 s of the spiral at 1 ms steps, reading {read}: median {:.3} s of {RUNS} runs \
             (largest tracking error {:.4} m)",
            median(&mut walls),
            error
        );
    }
    println!(
        "CableRobotPlant ME, fmi2SetContinuousStates + fmi2GetDerivatives: median {:.2} us",
        derivative_evaluation(&samples) * 1e6
    );
}

//! One Co-Simulation step with catenary cables through the exported FMI functions,
//! called as a native importer would (`cargo bench -p cablestab-bench --bench step`).
//!
//! - `fmi2DoStep/built-in spiral`: `fmi2DoStep` alone, the pose from the spiral;
//! - `fmi2 step/inputs`: `fmi2SetReal` of the 12 inputs, `fmi2DoStep`, `fmi2GetReal`
//!   of the 37 outputs, the pose from the inputs (the paper's spiral sampled in Rust);
//! - `fmi3 step/inputs`: the same through FMI 3.0;
//! - `core evaluate_along/spiral (baseline)`: the core alone on the same poses.
//!
//! Time runs along the paper's spiral with 1 ms steps and restarts (untimed) at 10 s.

use std::ffi::{c_void, CString};
use std::hint::black_box;
use std::time::{Duration, Instant};

use cablestab::trajectory::Spiral;
use cablestab::trajectory::TrajectoryWarmStart;
use cablestab::{CableModel, PoseEvaluator, Robot};
use cablestab_fmu::description::{token, FmiVersion};
use cablestab_fmu::fmi2::{self, CallbackFunctions};
use cablestab_fmu::fmi3;
use cablestab_fmu::variables::{vr, Causality, VARIABLES};
use criterion::{criterion_group, criterion_main, Criterion};

const STEP: f64 = 1e-3;

fn inputs(t: f64) -> [f64; 12] {
    let p = Spiral::default().pose(t);
    let mut v = [0.0; 12];
    v[0..3].copy_from_slice(&p.position);
    v[3..6].copy_from_slice(&p.velocity);
    v[6..9].copy_from_slice(&p.acceleration);
    v
}

fn input_vrs() -> [u32; 12] {
    std::array::from_fn(|i| vr::X + i as u32)
}

fn output_vrs() -> Vec<u32> {
    VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| v.vr)
        .collect()
}

struct Fmi2 {
    c: *mut c_void,
    t: f64,
    _callbacks: Box<CallbackFunctions>,
}

impl Fmi2 {
    fn new(source: i32) -> Self {
        let callbacks = Box::new(CallbackFunctions {
            logger: None,
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: std::ptr::null_mut(),
        });
        let name = CString::new("bench").unwrap();
        let guid = CString::new(token(FmiVersion::Fmi2)).unwrap();
        unsafe {
            let c = fmi2::fmi2Instantiate(name.as_ptr(), 1, guid.as_ptr(), std::ptr::null(), &*callbacks, 0, 0);
            assert!(!c.is_null());
            let mut fmu = Fmi2 {
                c,
                t: 0.0,
                _callbacks: callbacks,
            };
            fmu.init(source);
            fmu
        }
    }

    unsafe fn init(&mut self, source: i32) {
        unsafe {
            assert_eq!(fmi2::fmi2SetupExperiment(self.c, 0, 0.0, 0.0, 0, 0.0), 0);
            assert_eq!(fmi2::fmi2EnterInitializationMode(self.c), 0);
            let refs = [vr::TRAJECTORY_SOURCE, vr::CABLE_MODEL];
            assert_eq!(fmi2::fmi2SetInteger(self.c, refs.as_ptr(), 2, [source, 2].as_ptr()), 0);
            assert_eq!(fmi2::fmi2ExitInitializationMode(self.c), 0);
        }
        self.t = 0.0;
    }

    fn restart_if_done(&mut self, source: i32) {
        if self.t >= 10.0 - STEP {
            unsafe {
                assert_eq!(fmi2::fmi2Reset(self.c), 0);
                self.init(source);
            }
        }
    }
}

impl Drop for Fmi2 {
    fn drop(&mut self) {
        unsafe { fmi2::fmi2FreeInstance(self.c) };
    }
}

fn bench(c: &mut Criterion) {
    let outputs = output_vrs();
    let input_refs = input_vrs();

    // The core alone on the same samples: what the FMU layers add is the difference.
    c.bench_function("core evaluate_along/spiral (baseline)", |b| {
        let context = PoseEvaluator::new(Robot::default(), CableModel::Catenary).unwrap();
        let spiral = Spiral::default();
        let mut warm = TrajectoryWarmStart::default();
        let mut t = 0.0;
        b.iter(|| {
            if t >= 10.0 - STEP {
                t = 0.0;
                warm = TrajectoryWarmStart::default();
            }
            t += STEP;
            black_box(context.evaluate_along(&spiral.pose(t), &mut warm).unwrap())
        })
    });

    c.bench_function("fmi2DoStep/built-in spiral", |b| {
        let mut fmu = Fmi2::new(1);
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                fmu.restart_if_done(1);
                let start = Instant::now();
                let status = unsafe { fmi2::fmi2DoStep(fmu.c, fmu.t, STEP, 1) };
                total += start.elapsed();
                assert_eq!(status, 0);
                fmu.t += STEP;
            }
            total
        })
    });

    c.bench_function("fmi2 step/inputs", |b| {
        let mut fmu = Fmi2::new(0);
        let mut values = vec![0.0; outputs.len()];
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                fmu.restart_if_done(0);
                let u = inputs(fmu.t);
                let start = Instant::now();
                unsafe {
                    assert_eq!(fmi2::fmi2SetReal(fmu.c, input_refs.as_ptr(), 12, u.as_ptr()), 0);
                    assert_eq!(fmi2::fmi2DoStep(fmu.c, fmu.t, STEP, 1), 0);
                    assert_eq!(
                        fmi2::fmi2GetReal(fmu.c, outputs.as_ptr(), outputs.len(), values.as_mut_ptr()),
                        0
                    );
                }
                total += start.elapsed();
                black_box(&values);
                fmu.t += STEP;
            }
            total
        })
    });

    c.bench_function("fmi3 step/inputs", |b| {
        let name = CString::new("bench").unwrap();
        let instantiation_token = CString::new(token(FmiVersion::Fmi3)).unwrap();
        let instance = unsafe {
            fmi3::fmi3InstantiateCoSimulation(
                name.as_ptr(),
                instantiation_token.as_ptr(),
                std::ptr::null(),
                false,
                false,
                false,
                false,
                std::ptr::null(),
                0,
                std::ptr::null_mut(),
                None,
                None,
            )
        };
        assert!(!instance.is_null());
        let init = || unsafe {
            assert_eq!(
                fmi3::fmi3EnterInitializationMode(instance, false, 0.0, 0.0, false, 0.0),
                0
            );
            let refs = [vr::TRAJECTORY_SOURCE];
            assert_eq!(fmi3::fmi3SetInt32(instance, refs.as_ptr(), 1, [0].as_ptr(), 1), 0);
            assert_eq!(fmi3::fmi3ExitInitializationMode(instance), 0);
        };
        init();
        let mut t = 0.0;
        let mut values = vec![0.0; outputs.len()];
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                if t >= 10.0 - STEP {
                    unsafe { assert_eq!(fmi3::fmi3Reset(instance), 0) };
                    init();
                    t = 0.0;
                }
                let u = inputs(t);
                let start = Instant::now();
                unsafe {
                    assert_eq!(
                        fmi3::fmi3SetFloat64(instance, input_refs.as_ptr(), 12, u.as_ptr(), 12),
                        0
                    );
                    let status = fmi3::fmi3DoStep(
                        instance,
                        t,
                        STEP,
                        true,
                        &mut event,
                        &mut terminate,
                        &mut early,
                        &mut last,
                    );
                    assert_eq!(status, 0);
                    let n = outputs.len();
                    assert_eq!(
                        fmi3::fmi3GetFloat64(instance, outputs.as_ptr(), n, values.as_mut_ptr(), n),
                        0
                    );
                }
                total += start.elapsed();
                black_box(&values);
                t += STEP;
            }
            total
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! The call-sequence contract through the exported functions, as an importer calls
//! them (FMI 3.0, whose log callback is not variadic and so can be written in Rust;
//! FMI 2.0 without a logger).

use std::ffi::{c_char, c_int, c_void, CStr, CString};

use cablestab_fmu::description::{token, FmiVersion};
use cablestab_fmu::fmi2::{self, CallbackFunctions};
use cablestab_fmu::fmi3;
use cablestab_fmu::variables::vr;

const OK: c_int = 0;
const WARNING: c_int = 1;
const DISCARD: c_int = 2;
const ERROR: c_int = 3;

/// Collects messages; the environment pointer is a `*mut Vec<(i32, String)>`.
unsafe extern "C" fn collect(env: *mut c_void, status: c_int, category: *const c_char, message: *const c_char) {
    let log = unsafe { &mut *(env as *mut Vec<(c_int, String, String)>) };
    let text = |p: *const c_char| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
    log.push((status, text(category), text(message)));
}

struct Unit {
    instance: *mut c_void,
    // Boxed: the Vec's own address is the log environment and must not move.
    #[allow(clippy::box_collection)]
    log: Box<Vec<(c_int, String, String)>>,
}

impl Unit {
    fn co_simulation(token_text: &str) -> Option<Unit> {
        Unit::co_simulation_logging(token_text, false)
    }

    fn co_simulation_logging(token_text: &str, logging_on: bool) -> Option<Unit> {
        let mut log: Box<Vec<(c_int, String, String)>> = Box::default();
        let name = CString::new("test").unwrap();
        let instantiation_token = CString::new(token_text).unwrap();
        let env = &mut *log as *mut Vec<(c_int, String, String)> as *mut c_void;
        let instance = unsafe {
            fmi3::fmi3InstantiateCoSimulation(
                name.as_ptr(),
                instantiation_token.as_ptr(),
                std::ptr::null(),
                false,
                logging_on,
                false,
                false,
                std::ptr::null(),
                0,
                env,
                Some(collect),
                None,
            )
        };
        if instance.is_null() {
            assert!(
                log.iter().any(|(s, _, m)| *s == ERROR && m.contains("does not match")),
                "{log:?}"
            );
            return None;
        }
        Some(Unit { instance, log })
    }

    fn initialize(&self) -> c_int {
        unsafe {
            let s = fmi3::fmi3EnterInitializationMode(self.instance, false, 0.0, 0.0, false, 0.0);
            if s != OK {
                return s;
            }
            fmi3::fmi3ExitInitializationMode(self.instance)
        }
    }

    fn step(&self, t: f64, h: f64) -> c_int {
        let (mut a, mut b, mut c, mut last) = (false, false, false, 0.0);
        unsafe { fmi3::fmi3DoStep(self.instance, t, h, true, &mut a, &mut b, &mut c, &mut last) }
    }

    fn get(&self, refs: &[u32]) -> Vec<f64> {
        let mut values = vec![0.0; refs.len()];
        let s = unsafe {
            fmi3::fmi3GetFloat64(
                self.instance,
                refs.as_ptr(),
                refs.len(),
                values.as_mut_ptr(),
                refs.len(),
            )
        };
        assert_eq!(s, OK);
        values
    }

    fn errors(&self) -> Vec<&str> {
        self.log
            .iter()
            .filter(|(s, _, _)| *s == ERROR)
            .map(|(_, _, m)| m.as_str())
            .collect()
    }
}

impl Drop for Unit {
    fn drop(&mut self) {
        unsafe { fmi3::fmi3FreeInstance(self.instance) };
    }
}

#[test]
fn wrong_token_is_refused_and_logged() {
    assert!(Unit::co_simulation("{00000000-0000-0000-0000-000000000000}").is_none());
}

#[test]
fn illegal_calls_give_error_and_reset_recovers() {
    let unit = Unit::co_simulation(&token(FmiVersion::Fmi3)).unwrap();
    assert_eq!(unit.step(0.0, 0.1), ERROR);
    assert!(unit.errors()[0].contains("fmi3DoStep: illegal call sequence"));
    // In the error state only reset, free, getters and FMU state calls are allowed.
    assert_eq!(
        unsafe { fmi3::fmi3EnterInitializationMode(unit.instance, false, 0.0, 0.0, false, 0.0) },
        ERROR
    );
    assert_eq!(unsafe { fmi3::fmi3Reset(unit.instance) }, OK);
    assert_eq!(unit.initialize(), OK);
    assert_eq!(unit.step(0.0, 0.1), OK);
    assert_eq!(unit.get(&[vr::FEASIBLE]), vec![1.0]);
    // A step from the wrong time is refused.
    assert_eq!(unit.step(5.0, 0.1), ERROR);
}

#[test]
fn setters_refuse_outputs_fixed_parameters_and_nan() {
    let unit = Unit::co_simulation(&token(FmiVersion::Fmi3)).unwrap();
    assert_eq!(unit.initialize(), OK);
    let set = |r: u32, v: f64| unsafe { fmi3::fmi3SetFloat64(unit.instance, [r].as_ptr(), 1, [v].as_ptr(), 1) };
    assert_eq!(set(vr::X, 30.0), OK);
    assert_eq!(set(vr::T1, 1.0), ERROR);
    assert!(unit.errors().last().unwrap().contains("T1 is an output"));
    unsafe { fmi3::fmi3Reset(unit.instance) };
    assert_eq!(unit.initialize(), OK);
    assert_eq!(set(vr::MASS, 60.0), ERROR);
    assert!(unit
        .errors()
        .last()
        .unwrap()
        .contains("m_p is fixed after initialisation"));
    unsafe { fmi3::fmi3Reset(unit.instance) };
    assert_eq!(unit.initialize(), OK);
    assert_eq!(set(vr::VX, f64::NAN), ERROR);
    assert!(unit.errors().last().unwrap().contains("vx = NaN"));
    // Type and count mismatches.
    unsafe { fmi3::fmi3Reset(unit.instance) };
    assert_eq!(unit.initialize(), OK);
    let mut n = [0i32];
    assert_eq!(
        unsafe { fmi3::fmi3GetInt32(unit.instance, [vr::X].as_ptr(), 1, n.as_mut_ptr(), 1) },
        ERROR
    );
}

#[test]
fn state_round_trip_through_bytes() {
    let unit = Unit::co_simulation(&token(FmiVersion::Fmi3)).unwrap();
    assert_eq!(unit.initialize(), OK);
    for k in 0..50 {
        assert_eq!(unit.step(k as f64 * 0.02, 0.02), OK);
    }
    let mut state = std::ptr::null_mut();
    let mut size = 0usize;
    let mut restored = std::ptr::null_mut();
    unsafe {
        assert_eq!(fmi3::fmi3GetFMUState(unit.instance, &mut state), OK);
        assert_eq!(fmi3::fmi3SerializedFMUStateSize(unit.instance, state, &mut size), OK);
        let mut bytes = vec![0u8; size];
        assert_eq!(
            fmi3::fmi3SerializeFMUState(unit.instance, state, bytes.as_mut_ptr(), size),
            OK
        );
        assert_eq!(fmi3::fmi3FreeFMUState(unit.instance, &mut state), OK);
        assert!(state.is_null());
        let before = unit.get(&[vr::T1, vr::OMEGA_D, vr::POSE_Z]);
        assert_eq!(unit.step(1.0, 0.5), OK);
        assert_ne!(unit.get(&[vr::T1]), before[..1]);
        // A corrupted version number is refused.
        let mut bad = bytes.clone();
        bad[8] = 99;
        assert_eq!(
            fmi3::fmi3DeserializeFMUState(unit.instance, bad.as_ptr(), size, &mut restored),
            ERROR
        );
        assert_eq!(fmi3::fmi3Reset(unit.instance), OK);
        assert_eq!(unit.initialize(), OK);
        assert_eq!(
            fmi3::fmi3DeserializeFMUState(unit.instance, bytes.as_ptr(), size, &mut restored),
            OK
        );
        assert_eq!(fmi3::fmi3SetFMUState(unit.instance, restored), OK);
        assert_eq!(fmi3::fmi3FreeFMUState(unit.instance, &mut restored), OK);
        assert_eq!(unit.get(&[vr::T1, vr::OMEGA_D, vr::POSE_Z]), before);
    }
    assert_eq!(unit.step(1.0, 0.5), OK);
}

#[test]
fn debug_logging_categories() {
    let unit = Unit::co_simulation(&token(FmiVersion::Fmi3)).unwrap();
    let names = [
        CString::new("logEvents").unwrap(),
        CString::new("noSuchCategory").unwrap(),
    ];
    let pointers: Vec<*const c_char> = names.iter().map(|n| n.as_ptr()).collect();
    unsafe {
        assert_eq!(fmi3::fmi3SetDebugLogging(unit.instance, true, 1, pointers.as_ptr()), OK);
        assert_eq!(unit.initialize(), OK);
        assert!(unit
            .log
            .iter()
            .any(|(s, c, m)| *s == OK && c == "logEvents" && m.contains("robot ready")));
        assert_eq!(
            fmi3::fmi3SetDebugLogging(unit.instance, true, 2, pointers.as_ptr()),
            ERROR
        );
    }
}

#[test]
fn fmi2_sequence_without_logger() {
    let callbacks = CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    };
    let name = CString::new("fmi2").unwrap();
    let guid = CString::new(token(FmiVersion::Fmi2)).unwrap();
    unsafe {
        let c = fmi2::fmi2Instantiate(name.as_ptr(), 0, guid.as_ptr(), std::ptr::null(), &callbacks, 0, 0);
        assert!(!c.is_null());
        assert_eq!(fmi2::fmi2SetTime(c, 1.0), ERROR); // not in Instantiated
        assert_eq!(fmi2::fmi2Reset(c), OK);
        assert_eq!(fmi2::fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2::fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmi2::fmi2ExitInitializationMode(c), OK);
        assert_eq!(fmi2::fmi2EnterContinuousTimeMode(c), OK);
        assert_eq!(fmi2::fmi2SetTime(c, 5.0), OK);
        let mut z = [0.0];
        assert_eq!(fmi2::fmi2GetReal(c, [vr::POSE_Z].as_ptr(), 1, z.as_mut_ptr()), OK);
        assert!((z[0] - 7.5).abs() < 1e-12);
        assert_eq!(fmi2::fmi2DoStep(c, 5.0, 0.1, 1), ERROR); // a Model Exchange instance
        fmi2::fmi2FreeInstance(c);
        // Wrong GUID: null.
        let wrong = CString::new("{x}").unwrap();
        assert!(fmi2::fmi2Instantiate(name.as_ptr(), 1, wrong.as_ptr(), std::ptr::null(), &callbacks, 0, 0).is_null());
    }
}

#[test]
fn pose_under_a_pulley_discards_the_step_and_a_retry_works() {
    let unit = Unit::co_simulation_logging(&token(FmiVersion::Fmi3), true).unwrap();
    unsafe {
        assert_eq!(
            fmi3::fmi3EnterInitializationMode(unit.instance, false, 0.0, 0.0, false, 0.0),
            OK
        );
        assert_eq!(
            fmi3::fmi3SetInt32(unit.instance, [vr::TRAJECTORY_SOURCE].as_ptr(), 1, [0].as_ptr(), 1),
            OK
        );
        assert_eq!(fmi3::fmi3ExitInitializationMode(unit.instance), OK);
        let position = [vr::X, vr::Y];
        // Directly under pulley 1 at (0, 0): the cable has no horizontal direction.
        assert_eq!(
            fmi3::fmi3SetFloat64(unit.instance, position.as_ptr(), 2, [0.0, 0.0].as_ptr(), 2),
            OK
        );
    }
    let (mut event, mut terminate, mut early, mut last) = (true, false, true, f64::NAN);
    let status = unsafe {
        fmi3::fmi3DoStep(
            unit.instance,
            0.0,
            0.1,
            true,
            &mut event,
            &mut terminate,
            &mut early,
            &mut last,
        )
    };
    assert_eq!(status, DISCARD);
    // The same step would be discarded again: terminate, at the step's start.
    assert_eq!((event, terminate, early, last), (false, true, false, 0.0));
    let (status, _, message) = unit.log.last().unwrap();
    assert_eq!(*status, DISCARD);
    assert!(message.contains("x, y") && message.contains("pulley 1"), "{message}");
    assert_eq!(unit.get(&[vr::FEASIBLE, vr::T1]), vec![0.0, 0.0]);
    // The time did not advance: the master retries the same step with other inputs.
    unsafe {
        let position = [vr::X, vr::Y];
        assert_eq!(
            fmi3::fmi3SetFloat64(unit.instance, position.as_ptr(), 2, [30.0, 20.0].as_ptr(), 2),
            OK
        );
    }
    assert_eq!(unit.step(0.0, 0.1), OK);
    assert_eq!(unit.get(&[vr::FEASIBLE]), vec![1.0]);
}

impl Unit {
    fn set(&self, refs: &[u32], values: &[f64]) -> c_int {
        unsafe { fmi3::fmi3SetFloat64(self.instance, refs.as_ptr(), refs.len(), values.as_ptr(), values.len()) }
    }

    fn get_state(&self) -> *mut c_void {
        let mut state = std::ptr::null_mut();
        assert_eq!(unsafe { fmi3::fmi3GetFMUState(self.instance, &mut state) }, OK);
        state
    }

    fn restore(&self, mut state: *mut c_void) -> c_int {
        let s = unsafe { fmi3::fmi3SetFMUState(self.instance, state) };
        assert_eq!(unsafe { fmi3::fmi3FreeFMUState(self.instance, &mut state) }, OK);
        s
    }

    /// Initialises with the pose taken from the inputs.
    fn initialize_with_inputs(&self, inputs: &[(u32, f64)]) -> c_int {
        unsafe {
            assert_eq!(
                fmi3::fmi3EnterInitializationMode(self.instance, false, 0.0, 0.0, false, 0.0),
                OK
            );
            let source = [vr::TRAJECTORY_SOURCE];
            assert_eq!(
                fmi3::fmi3SetInt32(self.instance, source.as_ptr(), 1, [0].as_ptr(), 1),
                OK
            );
            for &(r, v) in inputs {
                assert_eq!(self.set(&[r], &[v]), OK);
            }
            fmi3::fmi3ExitInitializationMode(self.instance)
        }
    }
}

#[test]
fn discard_and_warning_follow_logging_on_and_the_status_matches_the_log() {
    for logging_on in [false, true] {
        let unit = Unit::co_simulation_logging(&token(FmiVersion::Fmi3), logging_on).unwrap();
        // An infeasible start pose (the cables cannot push the end-effector up).
        assert_eq!(unit.initialize_with_inputs(&[(vr::FZ, 1e6)]), WARNING);
        let warnings = unit
            .log
            .iter()
            .filter(|(s, c, _)| *s == WARNING && c == "logStatusWarning")
            .count();
        assert_eq!(warnings, logging_on as usize, "{:?}", unit.log);
        // Still infeasible: no new warning, status OK.
        assert_eq!(unit.step(0.0, 0.1), OK);
        assert_eq!(unit.set(&[vr::FZ, vr::X, vr::Y], &[0.0, 0.0, 0.0]), OK);
        assert_eq!(unit.step(0.1, 0.1), DISCARD);
        let discards = unit
            .log
            .iter()
            .filter(|(s, c, _)| *s == DISCARD && c == "logStatusDiscard")
            .count();
        assert_eq!(discards, logging_on as usize, "{:?}", unit.log);
    }
}

#[test]
fn restoring_a_state_after_an_error_restores_the_state_machine() {
    let unit = Unit::co_simulation(&token(FmiVersion::Fmi3)).unwrap();
    assert_eq!(unit.initialize(), OK);
    assert_eq!(unit.step(0.0, 0.5), OK);
    let saved = unit.get_state();
    let expected = unit.get(&[vr::T1, vr::OMEGA_D]);
    assert_eq!(unit.step(7.0, 0.5), ERROR); // wrong time: the instance is in Error
    assert_eq!(unit.step(0.5, 0.5), ERROR);
    assert_eq!(unit.restore(saved), OK);
    assert_eq!(unit.get(&[vr::T1, vr::OMEGA_D]), expected);
    assert_eq!(unit.step(0.5, 0.5), OK);
    // Restored in Step Mode, so the parameters are fixed again.
    assert_eq!(unit.set(&[vr::MASS], &[70.0]), ERROR);
}

#[test]
fn a_state_saved_before_initialisation_brings_the_instance_back_before_it() {
    let unit = Unit::co_simulation(&token(FmiVersion::Fmi3)).unwrap();
    let before = unit.get_state(); // Instantiated, m_p = 50
    assert_eq!(unit.set(&[vr::MASS], &[60.0]), OK);
    assert_eq!(unit.initialize(), OK);
    assert_eq!(unit.step(0.0, 0.5), OK);
    let initialised = unit.get_state(); // Step Mode, m_p = 60
    assert_eq!(unit.restore(before), OK);
    // Back in Instantiated: no step, but the parameters may be set, and they are the
    // saved ones.
    assert_eq!(unit.set(&[vr::MASS], &[70.0]), OK);
    assert_eq!(unit.initialize(), OK);
    assert_eq!(unit.get(&[vr::MASS]), vec![70.0]);
    // An initialised state keeps its fixed parameter, whatever the instance held.
    assert_eq!(unit.restore(initialised), OK);
    assert_eq!(unit.get(&[vr::MASS]), vec![60.0]);
    assert_eq!(unit.set(&[vr::MASS], &[80.0]), ERROR);
}

/// An FMI 2.0 instance without a logger (its callback is variadic).
unsafe fn fmi2_instance(fmu_type: c_int) -> *mut c_void {
    let callbacks = Box::leak(Box::new(CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    }));
    let name = CString::new("fmi2").unwrap();
    let guid = CString::new(token(FmiVersion::Fmi2)).unwrap();
    let c = unsafe {
        fmi2::fmi2Instantiate(
            name.as_ptr(),
            fmu_type,
            guid.as_ptr(),
            std::ptr::null(),
            callbacks,
            0,
            0,
        )
    };
    assert!(!c.is_null());
    c
}

#[test]
fn fmi2_discarded_step_is_retried_with_new_inputs_and_errors_are_left_by_restoring() {
    unsafe {
        let c = fmi2_instance(1);
        assert_eq!(fmi2::fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2::fmi2EnterInitializationMode(c), OK);
        assert_eq!(
            fmi2::fmi2SetInteger(c, [vr::TRAJECTORY_SOURCE].as_ptr(), 1, [0].as_ptr()),
            OK
        );
        assert_eq!(fmi2::fmi2ExitInitializationMode(c), OK);
        let mut saved = std::ptr::null_mut();
        assert_eq!(fmi2::fmi2GetFMUstate(c, &mut saved), OK);
        let position = [vr::X, vr::Y];
        assert_eq!(fmi2::fmi2SetReal(c, position.as_ptr(), 2, [0.0, 0.0].as_ptr()), OK);
        assert_eq!(fmi2::fmi2DoStep(c, 0.0, 0.1, 1), DISCARD);
        let mut last = f64::NAN;
        assert_eq!(fmi2::fmi2GetRealStatus(c, 2, &mut last), OK);
        assert_eq!(last, 0.0);
        // The same step would be discarded again: the unit says so.
        let mut terminated = 0;
        assert_eq!(fmi2::fmi2GetBooleanStatus(c, 3, &mut terminated), OK);
        assert_eq!(terminated, 1);
        // stepFailed: new inputs and the same step again.
        assert_eq!(fmi2::fmi2SetReal(c, position.as_ptr(), 2, [30.0, 20.0].as_ptr()), OK);
        assert_eq!(fmi2::fmi2DoStep(c, 0.0, 0.1, 1), OK);
        assert_eq!(fmi2::fmi2GetBooleanStatus(c, 3, &mut terminated), OK);
        assert_eq!(terminated, 0);
        let mut feasible = [0.0];
        assert_eq!(
            fmi2::fmi2GetReal(c, [vr::FEASIBLE].as_ptr(), 1, feasible.as_mut_ptr()),
            OK
        );
        assert_eq!(feasible, [1.0]);
        // An Error, then back to the stored state: the instance works again.
        assert_eq!(fmi2::fmi2DoStep(c, 9.0, 0.1, 1), ERROR);
        assert_eq!(fmi2::fmi2DoStep(c, 0.1, 0.1, 1), ERROR);
        assert_eq!(fmi2::fmi2SetFMUstate(c, saved), OK);
        assert_eq!(fmi2::fmi2DoStep(c, 0.0, 0.1, 1), OK);
        assert_eq!(fmi2::fmi2FreeFMUstate(c, &mut saved), OK);
        fmi2::fmi2FreeInstance(c);
    }
}

#[test]
fn a_co_simulation_state_is_refused_by_a_model_exchange_instance() {
    unsafe {
        let cs = fmi2_instance(1);
        let me = fmi2_instance(0);
        for c in [cs, me] {
            assert_eq!(fmi2::fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(fmi2::fmi2EnterInitializationMode(c), OK);
            assert_eq!(fmi2::fmi2ExitInitializationMode(c), OK);
        }
        let mut state = std::ptr::null_mut();
        assert_eq!(fmi2::fmi2GetFMUstate(cs, &mut state), OK);
        assert_eq!(fmi2::fmi2SetFMUstate(me, state), ERROR);
        assert_eq!(fmi2::fmi2FreeFMUstate(cs, &mut state), OK);
        fmi2::fmi2FreeInstance(cs);
        fmi2::fmi2FreeInstance(me);
    }
}

/// The Float64 outputs of the unit (every one of the record, `iterations` among them).
fn real_outputs() -> Vec<u32> {
    use cablestab_fmi::variables::{Causality, Kind};
    cablestab_fmu::variables::VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output && v.kind == Kind::Real)
        .map(|v| v.vr)
        .collect()
}

#[test]
fn a_serialized_state_continues_bit_for_bit_in_a_fresh_instance() {
    // The state carries the forces of the last samples, from which each start is
    // predicted (docs/SPEC.md 10.5): the restored unit makes the same predictions.
    let outputs = real_outputs();
    let run = |unit: &Unit, from: usize| -> Vec<Vec<f64>> {
        (from..from + 40)
            .map(|k| {
                assert_eq!(unit.step(k as f64 * 0.01, 0.01), OK);
                unit.get(&outputs)
            })
            .collect()
    };
    let original = Unit::co_simulation(&token(FmiVersion::Fmi3)).unwrap();
    assert_eq!(original.initialize(), OK);
    run(&original, 0);
    let (mut state, mut size) = (std::ptr::null_mut(), 0usize);
    let bytes = unsafe {
        assert_eq!(fmi3::fmi3GetFMUState(original.instance, &mut state), OK);
        assert_eq!(
            fmi3::fmi3SerializedFMUStateSize(original.instance, state, &mut size),
            OK
        );
        let mut bytes = vec![0u8; size];
        assert_eq!(
            fmi3::fmi3SerializeFMUState(original.instance, state, bytes.as_mut_ptr(), size),
            OK
        );
        assert_eq!(fmi3::fmi3FreeFMUState(original.instance, &mut state), OK);
        bytes
    };
    let expected = run(&original, 40);
    let fresh = Unit::co_simulation(&token(FmiVersion::Fmi3)).unwrap();
    assert_eq!(fresh.initialize(), OK);
    let mut restored = std::ptr::null_mut();
    unsafe {
        assert_eq!(
            fmi3::fmi3DeserializeFMUState(fresh.instance, bytes.as_ptr(), size, &mut restored),
            OK
        );
        assert_eq!(fmi3::fmi3SetFMUState(fresh.instance, restored), OK);
        assert_eq!(fmi3::fmi3FreeFMUState(fresh.instance, &mut restored), OK);
    }
    let continued = run(&fresh, 40);
    let bits =
        |rows: &[Vec<f64>]| -> Vec<Vec<u64>> { rows.iter().map(|r| r.iter().map(|v| v.to_bits()).collect()).collect() };
    assert_eq!(bits(&continued), bits(&expected));
}

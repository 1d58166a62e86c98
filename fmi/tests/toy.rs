//! The FMI layer on its own, with a toy model: `y = k u` and one state `x` with
//! `dx/dt = -k x`, exported by [`export_fmi!`] as a unit would be, and called through
//! the exported functions as an importer calls them.
//!
//! The toy starts at `x = 1`, its step is exact (`x(t + h) = x(t) exp(-k h)`), it refuses `u < 0` with
//! Discard and panics at `u = 13`, so every path of the instance shows in a number.

// `export_fmi!` asks for the unit's feature `rlib-only`, which this test crate has not.
#![allow(unexpected_cfgs)]

use std::ffi::{c_char, c_int, c_void, CStr, CString};

use cablestab_fmi::description::{token, FmiVersion};
use cablestab_fmi::instance::{Logger, Status};
use cablestab_fmi::variables::{Causality, Depends, Kind, Variability, Variable};
use cablestab_fmi::{read_f64s, write_f64s, Model, ModelInfo};

const fn variable(name: &'static str, vr: u32, causality: Causality, start: Option<f64>) -> Variable {
    Variable {
        name,
        vr,
        causality,
        variability: match causality {
            Causality::Parameter => Variability::Fixed,
            _ => Variability::Continuous,
        },
        kind: Kind::Real,
        unit: None,
        start,
        description: "",
        depends: match causality {
            Causality::Output => Depends(1),
            _ => Depends::NONE,
        },
        group: match causality {
            Causality::Input => 1,
            _ => 0,
        },
        derivative_of: None,
    }
}

const TIME: u32 = 0;
const K: u32 = 1;
const U: u32 = 2;
const Y: u32 = 3;
const X: u32 = 4;
const DX: u32 = 5;
const CALLS: u32 = 6;

static VARIABLES: [Variable; 7] = [
    variable("time", TIME, Causality::Independent, None),
    variable("k", K, Causality::Parameter, Some(2.0)),
    variable("u", U, Causality::Input, Some(1.0)),
    variable("y", Y, Causality::Output, None),
    variable("x", X, Causality::Output, None),
    Variable {
        derivative_of: Some(X),
        ..variable("der(x)", DX, Causality::Output, None)
    },
    variable("evaluations", CALLS, Causality::Output, None),
];

/// The toy model: its parameter, and the count of evaluations it keeps between them
/// (what an FMU state saves).
#[derive(Debug)]
struct Toy {
    k: f64,
    evaluations: f64,
}

impl Toy {
    fn outputs(&mut self, values: &mut [f64], function: &str, logger: &Logger) -> Status {
        let u = values[U as usize];
        assert!(u != 13.0, "the toy panics at u = 13");
        if u < 0.0 {
            logger.log(Status::Discard, "logStatusDiscard", &format!("{function}: u < 0"));
            return Status::Discard;
        }
        if self.evaluations == 0.0 {
            // the initial state
            values[X as usize] = 1.0;
        }
        self.evaluations += 1.0;
        values[Y as usize] = self.k * u;
        values[DX as usize] = -self.k * values[X as usize];
        values[CALLS as usize] = self.evaluations;
        Status::Ok
    }
}

impl Model for Toy {
    type Saved = f64;
    const INFO: ModelInfo = ModelInfo {
        identifier: "Toy",
        description: "y = k u, dx/dt = -k x",
        documentation: "<p>A toy.</p>",
        log_descriptions: ["events", "warnings", "discards", "errors", "fatal", "calls"],
        variables: &VARIABLES,
        states: &[X],
        derivatives: &[DX],
        event_indicators: &[],
        outputs_depend_on_time: false,
        default_experiment: [0.0, 1.0, 0.1],
        provides_derivatives: false,
        state_magic: b"TOYSTATE",
        state_version: 1,
        generation_tool: "toy",
    };
    const SAVED_SIZE: usize = 8;

    fn build(values: &[f64]) -> Result<Self, String> {
        let k = values[K as usize];
        if k <= 0.0 {
            return Err(format!("k = {k}: must be positive"));
        }
        Ok(Toy { k, evaluations: 0.0 })
    }
    fn built_from(&self, values: &[f64]) -> bool {
        self.k.to_bits() == values[K as usize].to_bits()
    }
    fn built_message(&self) -> String {
        format!("built with k = {}", self.k)
    }
    fn evaluate(&mut self, values: &mut [f64], _time: f64, function: &str, logger: &Logger) -> Status {
        self.outputs(values, function, logger)
    }
    fn step(&mut self, values: &mut [f64], _time: f64, step: f64, function: &str, logger: &Logger) -> Status {
        let x = values[X as usize];
        values[X as usize] = x * (-self.k * step).exp();
        let status = self.outputs(values, function, logger);
        if status == Status::Discard {
            values[X as usize] = x;
        }
        status
    }
    fn save(&self) -> f64 {
        self.evaluations
    }
    fn load(&mut self, saved: &f64) {
        self.evaluations = *saved;
    }
    fn write_saved(saved: &f64, out: &mut Vec<u8>) -> u8 {
        write_f64s(&[*saved], out);
        0
    }
    fn read_saved(_flags: u8, bytes: &[u8]) -> Result<f64, String> {
        Ok(read_f64s::<1>(bytes)[0])
    }
}

cablestab_fmi::export_fmi!(crate::Toy);

const OK: c_int = 0;
const DISCARD: c_int = 2;
const ERROR: c_int = 3;
const FATAL: c_int = 4;

type Log = Vec<(c_int, String, String)>;

unsafe extern "C" fn collect(env: *mut c_void, status: c_int, category: *const c_char, message: *const c_char) {
    let log = unsafe { &mut *(env as *mut Log) };
    let text = |p: *const c_char| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
    log.push((status, text(category), text(message)));
}

/// One FMI 3 instance of the toy and what it logged.
struct Unit {
    instance: *mut c_void,
    #[allow(clippy::box_collection)]
    log: Box<Log>,
}

impl Unit {
    fn new(co_simulation: bool) -> Unit {
        let mut log: Box<Log> = Box::default();
        let env = &mut *log as *mut Log as *mut c_void;
        let name = CString::new("toy").unwrap();
        let token = CString::new(token(&Toy::INFO, FmiVersion::Fmi3)).unwrap();
        let instance = unsafe {
            if co_simulation {
                fmi3::fmi3InstantiateCoSimulation(
                    name.as_ptr(),
                    token.as_ptr(),
                    std::ptr::null(),
                    false,
                    true,
                    false,
                    false,
                    std::ptr::null(),
                    0,
                    env,
                    Some(collect),
                    None,
                )
            } else {
                fmi3::fmi3InstantiateModelExchange(
                    name.as_ptr(),
                    token.as_ptr(),
                    std::ptr::null(),
                    false,
                    true,
                    env,
                    Some(collect),
                )
            }
        };
        assert!(!instance.is_null(), "{log:?}");
        Unit { instance, log }
    }

    fn initialize(&self) -> c_int {
        unsafe {
            let s = fmi3::fmi3EnterInitializationMode(self.instance, false, 0.0, 0.0, false, 0.0);
            assert_eq!(s, OK);
            fmi3::fmi3ExitInitializationMode(self.instance)
        }
    }

    fn set(&self, vr: u32, value: f64) -> c_int {
        unsafe { fmi3::fmi3SetFloat64(self.instance, &vr, 1, &value, 1) }
    }

    fn get(&self, vr: u32) -> (c_int, f64) {
        let mut value = f64::NAN;
        let s = unsafe { fmi3::fmi3GetFloat64(self.instance, &vr, 1, &mut value, 1) };
        (s, value)
    }

    fn step(&self, t: f64, h: f64) -> c_int {
        let (mut a, mut b, mut c, mut last) = (false, false, false, 0.0);
        unsafe { fmi3::fmi3DoStep(self.instance, t, h, true, &mut a, &mut b, &mut c, &mut last) }
    }

    fn logged(&self, status: c_int, text: &str) -> bool {
        self.log.iter().any(|(s, _, m)| *s == status && m.contains(text))
    }
}

impl Drop for Unit {
    fn drop(&mut self) {
        unsafe { fmi3::fmi3FreeInstance(self.instance) };
    }
}

#[test]
fn outputs_follow_inputs_and_are_evaluated_once_per_change() {
    let unit = Unit::new(true);
    assert_eq!(unit.set(U, 3.0), OK);
    assert_eq!(unit.initialize(), OK);
    assert_eq!(unit.get(Y), (OK, 6.0));
    assert_eq!(unit.get(Y), (OK, 6.0));
    assert_eq!(unit.get(CALLS), (OK, 1.0), "a second read evaluates nothing");
    assert_eq!(unit.set(U, 0.5), OK);
    assert_eq!(unit.get(Y), (OK, 1.0));
    assert_eq!(unit.get(CALLS), (OK, 2.0));
    assert!(unit.logged(OK, "built with k = 2"), "{:?}", unit.log);
}

#[test]
fn a_step_advances_the_state_exactly_and_a_discard_leaves_it() {
    let unit = Unit::new(true);
    let x0 = 1.5;
    assert_eq!(unsafe { fmi3::fmi3SetContinuousStates(unit.instance, &x0, 1) }, ERROR);
    assert!(unit.logged(ERROR, "illegal call sequence"), "{:?}", unit.log);
    let unit = Unit::new(true);
    assert_eq!(unit.initialize(), OK);
    assert_eq!(unit.step(0.0, 0.25), OK);
    assert_eq!(unit.get(X), (OK, (-2.0f64 * 0.25).exp()));
    assert_eq!(unit.set(U, -1.0), OK);
    assert_eq!(unit.step(0.25, 0.25), DISCARD);
    assert!(unit.logged(DISCARD, "u < 0"), "{:?}", unit.log);
    assert_eq!(
        unit.step(0.5, 0.25),
        ERROR,
        "the time stays at the start of the discarded step"
    );
}

#[test]
fn model_exchange_states_and_derivatives() {
    let unit = Unit::new(false);
    assert_eq!(unit.initialize(), OK);
    unsafe {
        assert_eq!(fmi3::fmi3EnterContinuousTimeMode(unit.instance), OK);
        let x = 0.75;
        assert_eq!(fmi3::fmi3SetContinuousStates(unit.instance, &x, 1), OK);
        let mut dx = f64::NAN;
        assert_eq!(fmi3::fmi3GetContinuousStateDerivatives(unit.instance, &mut dx, 1), OK);
        assert_eq!(dx, -1.5);
        assert_eq!(
            fmi3::fmi3GetContinuousStateDerivatives(unit.instance, &mut dx, 2),
            ERROR
        );
    }
    assert!(
        unit.logged(ERROR, "the unit has 1 continuous states (n must be 1, got 2)"),
        "{:?}",
        unit.log
    );
}

#[test]
fn bad_values_are_refused_naming_the_variable_and_change_nothing() {
    let unit = Unit::new(true);
    assert_eq!(unit.set(U, f64::NAN), ERROR);
    assert!(unit.logged(ERROR, "u = NaN: must be a finite number"), "{:?}", unit.log);
    let unit = Unit::new(true);
    assert_eq!(unit.set(Y, 1.0), ERROR);
    assert!(unit.logged(ERROR, "y is an output and cannot be set"), "{:?}", unit.log);
    let unit = Unit::new(true);
    assert_eq!(unit.initialize(), OK);
    assert_eq!(unit.set(K, 5.0), ERROR);
    assert!(
        unit.logged(ERROR, "parameter k is fixed after initialisation"),
        "{:?}",
        unit.log
    );
    let unit = Unit::new(true);
    assert_eq!(unit.set(K, -1.0), OK);
    assert_eq!(unit.initialize(), ERROR);
    assert!(
        unit.logged(ERROR, "bad parameter k = -1: must be positive"),
        "{:?}",
        unit.log
    );
    assert_eq!(unit.get(Y).0, OK, "getters stay allowed in the error state");
    let unknown = 99u32;
    let mut value = 0.0;
    assert_eq!(
        unsafe { fmi3::fmi3GetFloat64(unit.instance, &unknown, 1, &mut value, 1) },
        ERROR
    );
    assert!(unit.logged(ERROR, "unknown value reference 99"), "{:?}", unit.log);
}

#[test]
fn a_panic_in_the_model_is_fatal_and_stays_inside() {
    let unit = Unit::new(true);
    assert_eq!(unit.set(U, 13.0), OK);
    assert_eq!(unit.initialize(), FATAL);
    assert!(
        unit.logged(FATAL, "internal error: the toy panics at u = 13"),
        "{:?}",
        unit.log
    );
    assert_eq!(
        unsafe { fmi3::fmi3Reset(unit.instance) },
        ERROR,
        "only free after Fatal"
    );
}

#[test]
fn an_fmu_state_restores_values_time_and_what_the_model_saved() {
    let unit = Unit::new(true);
    assert_eq!(unit.initialize(), OK);
    let mut state: *mut c_void = std::ptr::null_mut();
    unsafe {
        assert_eq!(fmi3::fmi3GetFMUState(unit.instance, &mut state), OK);
        let mut size = 0;
        assert_eq!(fmi3::fmi3SerializedFMUStateSize(unit.instance, state, &mut size), OK);
        // magic, version, count, call state, 7 values, time, flags, the toy's f64
        assert_eq!(size, 8 + 4 + 4 + 4 + 7 * 8 + 8 + 1 + 8);
        let mut bytes = vec![0u8; size];
        assert_eq!(
            fmi3::fmi3SerializeFMUState(unit.instance, state, bytes.as_mut_ptr(), size),
            OK
        );
        assert_eq!(&bytes[..8], b"TOYSTATE");

        assert_eq!(unit.set(U, 4.0), OK);
        assert_eq!(unit.step(0.0, 0.5), OK);
        assert_eq!(unit.get(CALLS), (OK, 2.0));

        let mut copy: *mut c_void = std::ptr::null_mut();
        assert_eq!(
            fmi3::fmi3DeserializeFMUState(unit.instance, bytes.as_ptr(), size, &mut copy),
            OK
        );
        assert_eq!(fmi3::fmi3SetFMUState(unit.instance, copy), OK);
        assert_eq!(unit.get(U), (OK, 1.0));
        assert_eq!(unit.get(CALLS), (OK, 1.0));
        assert_eq!(unit.step(0.0, 0.5), OK, "the time is the saved one again");
        assert_eq!(unit.get(CALLS), (OK, 2.0), "the count carried over from the state");

        bytes[0] = b'X';
        let mut bad: *mut c_void = std::ptr::null_mut();
        assert_eq!(
            fmi3::fmi3DeserializeFMUState(unit.instance, bytes.as_ptr(), size, &mut bad),
            ERROR
        );
        assert!(bad.is_null());
        assert!(unit.logged(ERROR, "not a serialized Toy state"), "{:?}", unit.log);

        assert_eq!(fmi3::fmi3FreeFMUState(unit.instance, &mut state), OK);
        assert_eq!(fmi3::fmi3FreeFMUState(unit.instance, &mut copy), OK);
        assert!(state.is_null() && copy.is_null());
    }
}

#[test]
fn fmi2_and_fmi3_share_the_instance_and_its_masks() {
    let name = CString::new("toy2").unwrap();
    let guid = CString::new(token(&Toy::INFO, FmiVersion::Fmi2)).unwrap();
    let callbacks = fmi2::CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    };
    unsafe {
        let c = fmi2::fmi2Instantiate(name.as_ptr(), 1, guid.as_ptr(), std::ptr::null(), &callbacks, 0, 0);
        assert!(!c.is_null());
        assert_eq!(fmi2::fmi2DoStep(c, 0.0, 0.1, 1), ERROR, "no step before initialisation");
        assert_eq!(fmi2::fmi2Reset(c), OK);
        assert_eq!(fmi2::fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmi2::fmi2ExitInitializationMode(c), OK);
        let (vr, mut y) = (Y, f64::NAN);
        assert_eq!(fmi2::fmi2GetReal(c, &vr, 1, &mut y), OK);
        assert_eq!(y, 2.0);
        assert_eq!(fmi2::fmi2DoStep(c, 0.0, 0.1, 1), OK);
        assert_eq!(fmi2::fmi2Terminate(c), OK);
        assert_eq!(fmi2::fmi2DoStep(c, 0.1, 0.1, 1), ERROR, "no step after terminate");
        fmi2::fmi2FreeInstance(c);

        let wrong = CString::new("{not-the-token}").unwrap();
        let c = fmi2::fmi2Instantiate(name.as_ptr(), 1, wrong.as_ptr(), std::ptr::null(), &callbacks, 0, 0);
        assert!(c.is_null());
    }
}

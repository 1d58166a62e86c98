//! The instance's parts on their own, with a model of one parameter and one output
//! (`y = 2 p`); the whole layer through the exported functions is `tests/toy.rs`.

use std::cell::RefCell;
use std::rc::Rc;

use super::*;
use crate::variables::{Depends, Variability};
use crate::ModelInfo;

const fn variable(name: &'static str, vr: u32, causality: Causality, start: Option<f64>) -> Variable {
    Variable {
        name,
        vr,
        causality,
        variability: Variability::Continuous,
        kind: Kind::Real,
        unit: None,
        start,
        description: "",
        depends: Depends::NONE,
        group: 0,
        derivative_of: None,
    }
}

static VARIABLES: [Variable; 2] = [
    variable("p", 0, Causality::Parameter, Some(3.0)),
    variable("y", 1, Causality::Output, None),
];

/// Doubles its parameter; saves the number of evaluations, with the flag bits `0b101`.
#[derive(Debug)]
struct Double {
    p: f64,
    evaluations: u64,
}

impl Model for Double {
    type Saved = u64;
    const INFO: ModelInfo = ModelInfo {
        identifier: "Double",
        description: "",
        documentation: "",
        log_descriptions: [""; LOG_CATEGORIES.len()],
        variables: &VARIABLES,
        states: &[],
        derivatives: &[],
        event_indicators: &[],
        outputs_depend_on_time: false,
        default_experiment: [0.0, 1.0, 0.1],
        provides_derivatives: false,
        state_magic: b"DOUBLE00",
        state_version: 7,
        generation_tool: "",
    };
    const SAVED_SIZE: usize = 8;

    fn build(values: &[f64]) -> Result<Self, String> {
        Ok(Double {
            p: values[0],
            evaluations: 0,
        })
    }
    fn built_from(&self, values: &[f64]) -> bool {
        self.p.to_bits() == values[0].to_bits()
    }
    fn built_message(&self) -> String {
        String::new()
    }
    fn evaluate(&mut self, values: &mut [f64], _time: f64, _function: &str, _logger: &Logger) -> Status {
        self.evaluations += 1;
        values[1] = 2.0 * self.p;
        Status::Ok
    }
    fn save(&self) -> u64 {
        self.evaluations
    }
    fn load(&mut self, saved: &u64) {
        self.evaluations = *saved;
    }
    fn write_saved(saved: &u64, out: &mut Vec<u8>) -> u8 {
        out.extend_from_slice(&saved.to_le_bytes());
        0b101
    }
    fn read_saved(flags: u8, bytes: &[u8]) -> Result<u64, String> {
        if flags != 0b101 {
            return Err(format!("flags {flags:#b}"));
        }
        Ok(u64::from_le_bytes(bytes.try_into().expect("8 bytes")))
    }
}

type Lines = Rc<RefCell<Vec<(Status, String, String)>>>;

fn logger(on: bool) -> (Logger, Lines) {
    let lines = Lines::default();
    let sink = lines.clone();
    let logger = Logger::new(
        Some(Box::new(move |s, c: &str, m: &str| {
            sink.borrow_mut().push((s, c.into(), m.into()))
        })),
        on,
    );
    (logger, lines)
}

#[test]
fn every_state_has_its_own_bit() {
    let union = State::ALL.iter().fold(0, |bits, s| {
        assert_eq!(bits & s.bit(), 0, "{s:?} shares a bit");
        assert_eq!(State::from_bit(s.bit()), Some(*s));
        bits | s.bit()
    });
    assert_eq!(union, (1 << State::ALL.len()) - 1);
    assert_eq!(State::from_bit(3), None);
    assert_eq!(State::from_bit(0), None);
}

#[test]
fn errors_always_reach_the_callback_the_rest_only_when_enabled() {
    let (mut logger, lines) = logger(false);
    logger.log(Status::Warning, "logStatusWarning", "w");
    logger.log(Status::Error, "logStatusError", "e");
    assert_eq!(lines.borrow().len(), 1);
    assert_eq!(lines.borrow()[0].2, "e");
    assert!(!logger.calls_enabled());

    assert_eq!(logger.set_debug_logging(true, &["logCalls".into()]), Ok(()));
    assert!(logger.calls_enabled());
    logger.log(Status::Warning, "logStatusWarning", "w");
    assert_eq!(lines.borrow().len(), 1, "only logCalls is enabled");
    assert_eq!(
        logger.set_debug_logging(true, &["logSomething".into()]),
        Err("unknown log category \"logSomething\"".into())
    );
    assert!(logger.calls_enabled(), "a refused request changes nothing");
    assert_eq!(logger.set_debug_logging(true, &[]), Ok(()));
    logger.log(Status::Warning, "logStatusWarning", "w");
    assert_eq!(lines.borrow().len(), 2);
}

#[test]
fn a_logger_without_callback_is_silent() {
    let logger = Logger::new(None, true);
    logger.log(Status::Fatal, "logStatusFatal", "nobody hears");
    assert!(!logger.calls_enabled());
}

fn initialized() -> Instance<Double> {
    let mut inst = Instance::<Double>::new("i".into(), Interface::CoSimulation, Logger::new(None, false));
    inst.state = State::InitializationMode;
    assert_eq!(inst.exit_initialization("exit"), Status::Ok);
    inst
}

#[test]
fn a_snapshot_reads_back_bit_for_bit() {
    let mut inst = initialized();
    inst.time = -0.0;
    inst.values[1] = f64::from_bits(1); // a subnormal
    let snapshot = inst.snapshot();
    let bytes = snapshot.serialize();
    assert_eq!(bytes.len(), Snapshot::<Double>::serialized_size());
    assert_eq!(bytes.len(), 8 + 4 + 4 + 4 + 2 * 8 + 8 + 1 + 8);
    assert_eq!(&bytes[..8], b"DOUBLE00");
    assert_eq!(bytes[8..12], 7u32.to_le_bytes());
    let flags = bytes[8 + 4 + 4 + 4 + 16 + 8];
    assert_eq!(flags, 0b101 << 1, "not dirty, the model's bits above bit 0");
    let back = Snapshot::<Double>::deserialize(&bytes).unwrap();
    assert_eq!(back.serialize(), bytes);
    assert_eq!(back.state, State::StepMode);
    assert_eq!(back.saved, 1);
    assert_eq!(back.time.to_bits(), (-0.0f64).to_bits());
}

#[test]
fn a_damaged_snapshot_is_refused_saying_what_is_wrong() {
    let bytes = initialized().snapshot().serialize();
    let refused = |change: &dyn Fn(&mut Vec<u8>)| {
        let mut b = bytes.clone();
        change(&mut b);
        Snapshot::<Double>::deserialize(&b).unwrap_err()
    };
    assert_eq!(
        refused(&|b| b.truncate(52)),
        "serialized state has 52 bytes, expected 53"
    );
    assert_eq!(refused(&|b| b[0] = b'X'), "not a serialized Double state");
    assert_eq!(
        refused(&|b| b[8] = 8),
        "serialized state version 8 is not supported (expected 7)"
    );
    assert_eq!(refused(&|b| b[12] = 3), "serialized state has 3 variables, expected 2");
    assert_eq!(refused(&|b| b[16] = 3), "serialized state has an unknown call state 3");
    assert_eq!(refused(&|b| b[44] = 0), "flags 0b0");
}

#[test]
fn a_restored_snapshot_of_the_other_interface_is_refused() {
    let mut co_simulation = initialized();
    let mut model_exchange = Instance::<Double>::new("m".into(), Interface::ModelExchange, Logger::new(None, false));
    model_exchange.state = State::InitializationMode;
    assert_eq!(model_exchange.exit_initialization("exit"), Status::Ok);
    assert_eq!(model_exchange.state, State::EventMode);
    assert_eq!(co_simulation.restore("set", &model_exchange.snapshot()), Status::Error);
    assert_eq!(co_simulation.state, State::StepMode, "nothing changed");
    let before = Instance::<Double>::new("b".into(), Interface::CoSimulation, Logger::new(None, false)).snapshot();
    assert_eq!(co_simulation.restore("set", &before), Status::Ok);
    assert_eq!(
        co_simulation.state,
        State::Instantiated,
        "the call state comes back with the values"
    );
}

#[test]
fn reading_an_output_evaluates_once_and_a_parameter_change_rebuilds() {
    let mut inst = Instance::<Double>::new("i".into(), Interface::CoSimulation, Logger::new(None, false));
    let mut y = f64::NAN;
    assert_eq!(inst.get("get", Kind::Real, &[1], &mut |_, v| y = v), Status::Ok);
    assert_eq!(y, 6.0);
    assert_eq!(inst.set("set", Kind::Real, &[0], &|_| 0.5), Status::Ok);
    assert_eq!(inst.get("get", Kind::Real, &[1], &mut |_, v| y = v), Status::Ok);
    assert_eq!(y, 1.0);
    assert_eq!(inst.snapshot().saved, 1, "a new model counts from zero");
    assert_eq!(inst.set("set", Kind::Integer, &[0], &|_| 1.0), Status::Error);
}

#[test]
fn null_c_arrays_are_none_unless_empty() {
    let none: *const f64 = std::ptr::null();
    unsafe {
        assert_eq!(slice(none, 0), Some(&[][..]));
        assert_eq!(slice(none, 1), None);
        assert!(slice_mut(std::ptr::null_mut::<f64>(), 2).is_none());
        assert_eq!(string(std::ptr::null()), None);
        assert_eq!(string(c"a\u{e9}".as_ptr()).as_deref(), Some("a\u{e9}"));
    }
}

#[test]
fn a_null_instance_is_an_error_without_a_call() {
    let called = std::cell::Cell::new(false);
    let status = unsafe {
        call::<Double>(std::ptr::null_mut(), "f", u32::MAX, |_| {
            called.set(true);
            Status::Ok
        })
    };
    assert_eq!(status, Status::Error);
    assert!(!called.get());
    assert_eq!(guarded(7, || panic!("caught")), 7);
}

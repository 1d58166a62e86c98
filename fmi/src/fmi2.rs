//! FMI 2.0 for Model Exchange and Co-Simulation: every function of
//! `fmi2Functions.h`, exported without prefix.
//!
//! Each function checks its allowed states (the masks below, after the standard's
//! state machine), then hands over to [`Instance`]. Declarations follow the types of
//! `fmi2TypesPlatform.h`: `fmi2Boolean` is `int`, `fmi2Real` is `double`,
//! `fmi2ValueReference` is `unsigned int`.
#![allow(non_snake_case)]
#![allow(clippy::missing_safety_doc)] // the safety contract is the FMI standard's
#![allow(clippy::too_many_arguments)] // the signatures are the standard's

use std::ffi::{c_char, c_int, c_uint, c_void, CString};

use crate::description::{token, FmiVersion};
use crate::instance::{call, guarded, slice, slice_mut, string, Instance, Interface, LogSink, Logger, State, Status};
use crate::variables::Kind;
use crate::Model;

pub type Component = *mut c_void;
pub type Fmi2Status = c_int;
pub type Fmi2Boolean = c_int;
pub type ValueReference = c_uint;

/// `fmi2CallbackLogger` (variadic: the message is a printf format).
pub type CallbackLogger = Option<
    unsafe extern "C" fn(
        env: *mut c_void,
        instance: *const c_char,
        status: c_int,
        category: *const c_char,
        message: *const c_char,
        ...
    ),
>;

/// `fmi2CallbackFunctions`.
#[repr(C)]
pub struct CallbackFunctions {
    /// Log callback.
    pub logger: CallbackLogger,
    /// Memory allocation (unused: the unit uses Rust's allocator).
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    /// Memory release (unused).
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    /// Asynchronous step callback (unused: steps are synchronous).
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, c_int)>,
    /// The importer's environment pointer, passed back to the logger.
    pub component_environment: *mut c_void,
}

/// `fmi2EventInfo`.
#[repr(C)]
pub struct EventInfo {
    /// Another event iteration is needed.
    pub new_discrete_states_needed: Fmi2Boolean,
    /// The model asks to stop.
    pub terminate_simulation: Fmi2Boolean,
    /// Nominal values of the states changed.
    pub nominals_of_continuous_states_changed: Fmi2Boolean,
    /// Values of the states changed.
    pub values_of_continuous_states_changed: Fmi2Boolean,
    /// `next_event_time` is defined.
    pub next_event_time_defined: Fmi2Boolean,
    /// Next time event.
    pub next_event_time: f64,
}

/// The allowed states of every function that takes an instance: one named mask per
/// function, from the state machines of FMI 2.0 (sections 3.2.3 and 4.2.4; the union
/// of Model Exchange and Co-Simulation, since a state belongs to one interface only).
/// `StepMode` is the standard's stepComplete. One departure, on purpose: after a
/// Discarded step (stepFailed) the master may set new inputs and retry the step, as
/// FMI 3.0 allows; the step did not happen, so the time is still its start.
#[allow(non_upper_case_globals)]
pub mod mask {
    use crate::instance::State;

    const I: u32 = State::Instantiated as u32;
    const IM: u32 = State::InitializationMode as u32;
    const EM: u32 = State::EventMode as u32;
    const CT: u32 = State::ContinuousTimeMode as u32;
    const SC: u32 = State::StepMode as u32;
    const SF: u32 = State::StepFailed as u32;
    const T: u32 = State::Terminated as u32;
    const E: u32 = State::Error as u32;
    const ANY_BUT_FATAL: u32 = I | IM | EM | CT | SC | SF | T | E;
    const GET: u32 = IM | EM | CT | SC | SF | T | E;

    pub const fmi2SetDebugLogging: u32 = ANY_BUT_FATAL;
    pub const fmi2SetupExperiment: u32 = I;
    pub const fmi2EnterInitializationMode: u32 = I;
    pub const fmi2ExitInitializationMode: u32 = IM;
    pub const fmi2Terminate: u32 = EM | CT | SC | SF;
    pub const fmi2Reset: u32 = ANY_BUT_FATAL;
    pub const fmi2GetReal: u32 = GET;
    pub const fmi2GetInteger: u32 = GET;
    pub const fmi2GetBoolean: u32 = GET;
    pub const fmi2GetString: u32 = GET;
    pub const fmi2SetReal: u32 = I | IM | EM | CT | SC | SF;
    pub const fmi2SetInteger: u32 = I | IM | EM | SC | SF;
    pub const fmi2SetBoolean: u32 = I | IM | EM | SC | SF;
    pub const fmi2SetString: u32 = I | IM | EM | SC | SF;
    pub const fmi2GetFMUstate: u32 = ANY_BUT_FATAL;
    pub const fmi2SetFMUstate: u32 = ANY_BUT_FATAL;
    pub const fmi2FreeFMUstate: u32 = ANY_BUT_FATAL;
    pub const fmi2SerializedFMUstateSize: u32 = ANY_BUT_FATAL;
    pub const fmi2SerializeFMUstate: u32 = ANY_BUT_FATAL;
    pub const fmi2DeSerializeFMUstate: u32 = ANY_BUT_FATAL;
    pub const fmi2GetDirectionalDerivative: u32 = GET;
    pub const fmi2EnterEventMode: u32 = EM | CT;
    pub const fmi2NewDiscreteStates: u32 = EM;
    pub const fmi2EnterContinuousTimeMode: u32 = EM;
    pub const fmi2CompletedIntegratorStep: u32 = CT;
    pub const fmi2SetTime: u32 = EM | CT;
    pub const fmi2SetContinuousStates: u32 = CT;
    pub const fmi2GetDerivatives: u32 = EM | CT | T | E;
    pub const fmi2GetEventIndicators: u32 = IM | EM | CT | T | E;
    pub const fmi2GetContinuousStates: u32 = IM | EM | CT | T | E;
    pub const fmi2GetNominalsOfContinuousStates: u32 = I | EM | CT | T | E;
    pub const fmi2SetRealInputDerivatives: u32 = I | IM | SC;
    pub const fmi2GetRealOutputDerivatives: u32 = SC | SF | T | E;
    pub const fmi2DoStep: u32 = SC | SF;
    /// Only while an asynchronous step is pending, which never happens.
    pub const fmi2CancelStep: u32 = 0;
    pub const fmi2GetStatus: u32 = SC | SF | T;
    pub const fmi2GetRealStatus: u32 = SC | SF | T;
    pub const fmi2GetIntegerStatus: u32 = SC | SF | T;
    pub const fmi2GetBooleanStatus: u32 = SC | SF | T;
    pub const fmi2GetStringStatus: u32 = SC | SF | T;
}

fn status(s: Status) -> Fmi2Status {
    s as Fmi2Status
}

fn log_sink(callbacks: &CallbackFunctions, name: &str) -> Option<LogSink> {
    let logger = callbacks.logger?;
    let env = callbacks.component_environment;
    let name = CString::new(name.replace('\0', " ")).unwrap_or_default();
    Some(Box::new(move |s: Status, category: &str, message: &str| {
        let category = CString::new(category).unwrap_or_default();
        let message = CString::new(message.replace('\0', " ")).unwrap_or_default();
        // The message goes as an argument of "%s": a '%' in it must not be read as a
        // format directive.
        // SAFETY: the importer's logger, called with valid strings.
        unsafe {
            logger(
                env,
                name.as_ptr(),
                s as c_int,
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            )
        };
    }))
}

/// The FMI 2 spelling of "FMU state" in messages.
const FMU_STATE: &str = "FMUstate";
/// What [`fmi2GetString`] and [`fmi2SetString`] say the unit has none of.
const NO_STRINGS: &str = "String variables";

/// The function `name(c, ..)`, allowed in the states `mask::name`, for a capability the
/// description declares absent: Error, naming the attribute that says so.
macro_rules! unsupported {
    ($($(#[$doc:meta])* $name:ident($($arg:ident: $t:ty),*), $why:literal;)*) => {$(
        $(#[$doc])*
                pub unsafe fn $name<M: Model>(c: Component, $($arg: $t),*) -> Fmi2Status {
            function!($name(c), |inst, function| inst.unsupported(function, $why))
        }
    )*};
}

/// The answer of a status getter that knows only the status `known`: `answer` into
/// `*value` when that one is asked for, Discard for any other (or a null `value`).
///
/// # Safety
/// `value` must be null or valid.
unsafe fn known_status<T>(kind: c_int, known: c_int, value: *mut T, answer: T) -> Status {
    match (kind, unsafe { value.as_mut() }) {
        (k, Some(value)) if k == known => {
            *value = answer;
            Status::Ok
        }
        _ => Status::Discard,
    }
}

/// `fmi2GetTypesPlatform`.
pub fn fmi2GetTypesPlatform<M: Model>() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`.
pub fn fmi2GetVersion<M: Model>() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2Instantiate`: checks the GUID against this binary's description and the
/// instance name; returns null (after logging) when either is wrong.
pub unsafe fn fmi2Instantiate<M: Model>(
    instance_name: *const c_char,
    fmu_type: c_int,
    fmu_guid: *const c_char,
    _fmu_resource_location: *const c_char,
    functions: *const CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Component {
    guarded(std::ptr::null_mut(), || {
        // SAFETY: the importer passes valid pointers or null.
        let Some(callbacks) = (unsafe { functions.as_ref() }) else {
            return std::ptr::null_mut();
        };
        let name = unsafe { string(instance_name) }.unwrap_or_default();
        let logger = Logger::new(log_sink(callbacks, &name), logging_on != 0);
        let refuse = |message: String| {
            logger.log(Status::Error, "logStatusError", &message);
            std::ptr::null_mut()
        };
        if name.is_empty() {
            return refuse("fmi2Instantiate: the instance name must not be empty".into());
        }
        let expected = token(&M::INFO, FmiVersion::Fmi2);
        let guid = unsafe { string(fmu_guid) }.unwrap_or_default();
        if guid != expected {
            return refuse(format!(
                "fmi2Instantiate: GUID {guid:?} does not match this binary's {expected:?} (modelDescription.xml and binary differ)"
            ));
        }
        let interface = match fmu_type {
            0 => Interface::ModelExchange,
            1 => Interface::CoSimulation,
            other => return refuse(format!("fmi2Instantiate: unknown fmuType {other}")),
        };
        Box::into_raw(Box::new(Instance::<M>::new(name, interface, logger))) as Component
    })
}

/// `fmi2FreeInstance`.
pub unsafe fn fmi2FreeInstance<M: Model>(c: Component) {
    if !c.is_null() {
        // SAFETY: c came from fmi2Instantiate and is freed once.
        guarded((), || drop(unsafe { Box::from_raw(c as *mut Instance<M>) }));
    }
}

/// `fmi2SetDebugLogging`.
pub unsafe fn fmi2SetDebugLogging<M: Model>(
    c: Component,
    logging_on: Fmi2Boolean,
    n: usize,
    categories: *const *const c_char,
) -> Fmi2Status {
    function!(fmi2SetDebugLogging(c), |inst, function| inst.set_debug_logging(
        function,
        logging_on != 0,
        categories,
        n
    ))
}

/// `fmi2SetupExperiment`: the start time.
pub unsafe fn fmi2SetupExperiment<M: Model>(
    c: Component,
    _tolerance_defined: Fmi2Boolean,
    _tolerance: f64,
    start_time: f64,
    _stop_time_defined: Fmi2Boolean,
    _stop_time: f64,
) -> Fmi2Status {
    function!(fmi2SetupExperiment(c), |inst| inst.set_time(start_time))
}

/// `fmi2EnterInitializationMode`.
pub unsafe fn fmi2EnterInitializationMode<M: Model>(c: Component) -> Fmi2Status {
    function!(fmi2EnterInitializationMode(c), |inst| inst
        .enter(State::InitializationMode))
}

/// `fmi2ExitInitializationMode`: builds the model and computes the first outputs.
pub unsafe fn fmi2ExitInitializationMode<M: Model>(c: Component) -> Fmi2Status {
    function!(fmi2ExitInitializationMode(c), |inst, function| inst
        .exit_initialization(function))
}

/// `fmi2Terminate`.
pub unsafe fn fmi2Terminate<M: Model>(c: Component) -> Fmi2Status {
    function!(fmi2Terminate(c), |inst| inst.enter(State::Terminated))
}

/// `fmi2Reset`: start values, state Instantiated (also the way out of the error state).
pub unsafe fn fmi2Reset<M: Model>(c: Component) -> Fmi2Status {
    function!(fmi2Reset(c), |inst| {
        inst.reset();
        Status::Ok
    })
}

/// A typed getter: the `nvr` values of type `kind` into `value`, each read with
/// `convert`. A null `value` is refused before the instance is looked at, so with
/// Error but without a message or a change of state.
unsafe fn get<M: Model, T>(
    c: Component,
    (function, mask): (&str, u32),
    kind: Kind,
    vr: *const ValueReference,
    nvr: usize,
    value: *mut T,
    convert: fn(f64) -> T,
) -> Fmi2Status {
    let Some(out) = (unsafe { slice_mut(value, nvr) }) else {
        return status(Status::Error);
    };
    status(unsafe {
        call::<M>(c, function, mask, |inst| {
            let Some(vrs) = slice(vr, nvr) else {
                inst.error(&format!("{function}: vr is null"));
                return Status::Error;
            };
            inst.get(function, kind, vrs, &mut |i, v| out[i] = convert(v))
        })
    })
}

/// A typed setter in the states `mask`: the `nvr` values at `value`, each made a
/// real with `convert`, into the variables of type `kind`.
unsafe fn set<M: Model, T: Copy>(
    c: Component,
    (function, mask): (&str, u32),
    kind: Kind,
    vr: *const ValueReference,
    nvr: usize,
    value: *const T,
    convert: fn(T) -> f64,
) -> Fmi2Status {
    let values = unsafe { slice(value, nvr) };
    status(unsafe {
        call::<M>(c, function, mask, |inst| {
            let (Some(vrs), Some(values)) = (slice(vr, nvr), values) else {
                inst.error(&format!("{function}: vr or value is null"));
                return Status::Error;
            };
            inst.set(function, kind, vrs, &|i| convert(values[i]))
        })
    })
}

/// `fmi2GetReal`.
pub unsafe fn fmi2GetReal<M: Model>(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *mut f64,
) -> Fmi2Status {
    unsafe { get::<M, _>(c, named!(fmi2GetReal), Kind::Real, vr, nvr, value, |v| v) }
}

/// `fmi2GetInteger`.
pub unsafe fn fmi2GetInteger<M: Model>(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *mut c_int,
) -> Fmi2Status {
    unsafe { get::<M, _>(c, named!(fmi2GetInteger), Kind::Integer, vr, nvr, value, |v| v as c_int) }
}

/// `fmi2GetBoolean`.
pub unsafe fn fmi2GetBoolean<M: Model>(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    unsafe {
        get::<M, _>(c, named!(fmi2GetBoolean), Kind::Boolean, vr, nvr, value, |v| {
            (v != 0.0) as Fmi2Boolean
        })
    }
}

/// `fmi2GetString`: the unit has no String variables.
pub unsafe fn fmi2GetString<M: Model>(
    c: Component,
    _vr: *const ValueReference,
    nvr: usize,
    _value: *mut *const c_char,
) -> Fmi2Status {
    function!(fmi2GetString(c), |inst, function| inst
        .no_variables(function, nvr, NO_STRINGS))
}

/// `fmi2SetReal`: NaN and infinities are refused with Error, naming the variable.
pub unsafe fn fmi2SetReal<M: Model>(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *const f64,
) -> Fmi2Status {
    unsafe { set::<M, _>(c, named!(fmi2SetReal), Kind::Real, vr, nvr, value, |x| x) }
}

/// `fmi2SetInteger`.
pub unsafe fn fmi2SetInteger<M: Model>(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *const c_int,
) -> Fmi2Status {
    unsafe { set::<M, _>(c, named!(fmi2SetInteger), Kind::Integer, vr, nvr, value, |x| x as f64) }
}

/// `fmi2SetBoolean`.
pub unsafe fn fmi2SetBoolean<M: Model>(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *const Fmi2Boolean,
) -> Fmi2Status {
    unsafe {
        set::<M, _>(c, named!(fmi2SetBoolean), Kind::Boolean, vr, nvr, value, |x| {
            (x != 0) as u8 as f64
        })
    }
}

/// `fmi2SetString`: the unit has no String variables.
pub unsafe fn fmi2SetString<M: Model>(
    c: Component,
    _vr: *const ValueReference,
    nvr: usize,
    _value: *const *const c_char,
) -> Fmi2Status {
    function!(fmi2SetString(c), |inst, function| inst
        .no_variables(function, nvr, NO_STRINGS))
}

/// `fmi2GetFMUstate`: a copy of the state (reusing `*state` when it is one already).
pub unsafe fn fmi2GetFMUstate<M: Model>(c: Component, state: *mut *mut c_void) -> Fmi2Status {
    function!(fmi2GetFMUstate(c), |inst, function| inst
        .get_fmu_state(function, FMU_STATE, state))
}

/// `fmi2SetFMUstate`.
pub unsafe fn fmi2SetFMUstate<M: Model>(c: Component, state: *mut c_void) -> Fmi2Status {
    function!(fmi2SetFMUstate(c), |inst, function| inst
        .set_fmu_state(function, FMU_STATE, state))
}

/// `fmi2FreeFMUstate`.
pub unsafe fn fmi2FreeFMUstate<M: Model>(c: Component, state: *mut *mut c_void) -> Fmi2Status {
    function!(fmi2FreeFMUstate(c), |_| Instance::<M>::free_fmu_state(state))
}

/// `fmi2SerializedFMUstateSize`.
pub unsafe fn fmi2SerializedFMUstateSize<M: Model>(c: Component, _state: *mut c_void, size: *mut usize) -> Fmi2Status {
    function!(fmi2SerializedFMUstateSize(c), |inst, function| inst
        .serialized_fmu_state_size(function, size))
}

/// `fmi2SerializeFMUstate`: the versioned byte form of [`Snapshot`](crate::instance::Snapshot).
pub unsafe fn fmi2SerializeFMUstate<M: Model>(
    c: Component,
    state: *mut c_void,
    bytes: *mut c_char,
    size: usize,
) -> Fmi2Status {
    function!(fmi2SerializeFMUstate(c), |inst, function| inst.serialize_fmu_state(
        function,
        FMU_STATE,
        state,
        bytes as *mut u8,
        size
    ))
}

/// `fmi2DeSerializeFMUstate`.
pub unsafe fn fmi2DeSerializeFMUstate<M: Model>(
    c: Component,
    bytes: *const c_char,
    size: usize,
    state: *mut *mut c_void,
) -> Fmi2Status {
    function!(fmi2DeSerializeFMUstate(c), |inst, function| inst.deserialize_fmu_state(
        function,
        FMU_STATE,
        bytes as *const u8,
        size,
        state
    ))
}

/// `fmi2GetDirectionalDerivative`: `dvUnknown = J dvKnown`, `J` the derivatives of
/// the outputs `vUnknown_ref` by the inputs `vKnown_ref` ([`Model::jacobian`]).
pub unsafe fn fmi2GetDirectionalDerivative<M: Model>(
    c: Component,
    unknowns: *const ValueReference,
    n_unknowns: usize,
    knowns: *const ValueReference,
    n_knowns: usize,
    dv_known: *const f64,
    dv_unknown: *mut f64,
) -> Fmi2Status {
    function!(fmi2GetDirectionalDerivative(c), |inst, function| {
        let arrays = (
            slice(unknowns, n_unknowns),
            slice(knowns, n_knowns),
            slice(dv_known, n_knowns),
            slice_mut(dv_unknown, n_unknowns),
        );
        let (Some(unknowns), Some(knowns), Some(seed), Some(out)) = arrays else {
            inst.error(&format!("{function}: null argument"));
            return Status::Error;
        };
        inst.derivative(function, unknowns, knowns, seed, out, false)
    })
}

// ---- Model Exchange ----

/// `fmi2EnterEventMode`.
pub unsafe fn fmi2EnterEventMode<M: Model>(c: Component) -> Fmi2Status {
    function!(fmi2EnterEventMode(c), |inst| inst.enter(State::EventMode))
}

/// `fmi2NewDiscreteStates`: no discrete states, no time events.
pub unsafe fn fmi2NewDiscreteStates<M: Model>(c: Component, info: *mut EventInfo) -> Fmi2Status {
    function!(fmi2NewDiscreteStates(c), |inst| {
        let Some(info) = info.as_mut() else {
            inst.error("fmi2NewDiscreteStates: eventInfo is null");
            return Status::Error;
        };
        *info = EventInfo {
            new_discrete_states_needed: 0,
            terminate_simulation: 0,
            nominals_of_continuous_states_changed: 0,
            values_of_continuous_states_changed: 0,
            next_event_time_defined: 0,
            next_event_time: 0.0,
        };
        Status::Ok
    })
}

/// `fmi2EnterContinuousTimeMode`.
pub unsafe fn fmi2EnterContinuousTimeMode<M: Model>(c: Component) -> Fmi2Status {
    function!(fmi2EnterContinuousTimeMode(c), |inst| inst
        .enter(State::ContinuousTimeMode))
}

/// `fmi2CompletedIntegratorStep`: never asks for an event.
pub unsafe fn fmi2CompletedIntegratorStep<M: Model>(
    c: Component,
    _no_set_prior: Fmi2Boolean,
    enter_event_mode: *mut Fmi2Boolean,
    terminate_simulation: *mut Fmi2Boolean,
) -> Fmi2Status {
    function!(fmi2CompletedIntegratorStep(c), |inst| {
        let (Some(enter), Some(terminate)) = (enter_event_mode.as_mut(), terminate_simulation.as_mut()) else {
            inst.error("fmi2CompletedIntegratorStep: null argument");
            return Status::Error;
        };
        *enter = 0;
        *terminate = 0;
        Status::Ok
    })
}

/// `fmi2SetTime`.
pub unsafe fn fmi2SetTime<M: Model>(c: Component, time: f64) -> Fmi2Status {
    function!(fmi2SetTime(c), |inst| inst.set_time(time))
}

/// `fmi2SetContinuousStates`: finite values only.
pub unsafe fn fmi2SetContinuousStates<M: Model>(c: Component, x: *const f64, nx: usize) -> Fmi2Status {
    function!(fmi2SetContinuousStates(c), |inst, function| inst
        .set_states(function, slice(x, nx)))
}

/// `fmi2GetDerivatives`: the state derivatives, evaluating first when stale.
pub unsafe fn fmi2GetDerivatives<M: Model>(c: Component, dx: *mut f64, nx: usize) -> Fmi2Status {
    function!(fmi2GetDerivatives(c), |inst, function| inst.get_states(
        function,
        slice_mut(dx, nx),
        true
    ))
}

/// `fmi2GetEventIndicators`: the model's event indicators.
pub unsafe fn fmi2GetEventIndicators<M: Model>(c: Component, z: *mut f64, ni: usize) -> Fmi2Status {
    function!(fmi2GetEventIndicators(c), |inst, function| inst
        .get_event_indicators(function, slice_mut(z, ni)))
}

/// `fmi2GetContinuousStates`.
pub unsafe fn fmi2GetContinuousStates<M: Model>(c: Component, x: *mut f64, nx: usize) -> Fmi2Status {
    function!(fmi2GetContinuousStates(c), |inst, function| inst.get_states(
        function,
        slice_mut(x, nx),
        false
    ))
}

/// `fmi2GetNominalsOfContinuousStates`: 1 for every state.
pub unsafe fn fmi2GetNominalsOfContinuousStates<M: Model>(c: Component, x: *mut f64, nx: usize) -> Fmi2Status {
    function!(fmi2GetNominalsOfContinuousStates(c), |inst, function| inst
        .get_nominals(function, slice_mut(x, nx)))
}

// ---- Co-Simulation ----

unsupported! {
    /// `fmi2SetRealInputDerivatives`: not supported (`canInterpolateInputs` is false).
    fmi2SetRealInputDerivatives(
        _vr: *const ValueReference,
        _nvr: usize,
        _order: *const c_int,
        _value: *const f64
    ), "canInterpolateInputs=false";
    /// `fmi2GetRealOutputDerivatives`: not supported (`maxOutputDerivativeOrder` is 0).
    fmi2GetRealOutputDerivatives(
        _vr: *const ValueReference,
        _nvr: usize,
        _order: *const c_int,
        _value: *mut f64
    ), "maxOutputDerivativeOrder=0";
}

/// `fmi2DoStep`: outputs at `t + h` with the inputs set before the step. A step the
/// model cannot take gives Discard (state stepFailed, the time stays at `t`): the
/// master may set new inputs and retry, or restore an FMU state.
pub unsafe fn fmi2DoStep<M: Model>(c: Component, current: f64, step: f64, _no_set_prior: Fmi2Boolean) -> Fmi2Status {
    function!(fmi2DoStep(c), |inst, function| {
        let s = inst.do_step(function, current, step);
        match s {
            Status::Discard => inst.state = State::StepFailed,
            // A retry after a Discard that succeeds is a completed step.
            Status::Ok | Status::Warning => inst.state = State::StepMode,
            _ => {}
        }
        s
    })
}

/// `fmi2CancelStep`: steps are synchronous, there is never one to cancel.
pub unsafe fn fmi2CancelStep<M: Model>(c: Component) -> Fmi2Status {
    function!(fmi2CancelStep(c), |_| Status::Error)
}

/// `fmi2GetStatus`: only meaningful for asynchronous steps, which the unit does not do.
pub unsafe fn fmi2GetStatus<M: Model>(c: Component, _kind: c_int, _value: *mut c_int) -> Fmi2Status {
    function!(fmi2GetStatus(c), |_| Status::Discard)
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime` (kind 2) is the unit's time.
pub unsafe fn fmi2GetRealStatus<M: Model>(c: Component, kind: c_int, value: *mut f64) -> Fmi2Status {
    function!(fmi2GetRealStatus(c), |inst| known_status(kind, 2, value, inst.time))
}

/// `fmi2GetIntegerStatus`: no integer status is defined.
pub unsafe fn fmi2GetIntegerStatus<M: Model>(c: Component, _kind: c_int, _value: *mut c_int) -> Fmi2Status {
    function!(fmi2GetIntegerStatus(c), |_| Status::Discard)
}

/// `fmi2GetBooleanStatus`: `fmi2Terminated` (kind 3) is always false.
pub unsafe fn fmi2GetBooleanStatus<M: Model>(c: Component, kind: c_int, value: *mut Fmi2Boolean) -> Fmi2Status {
    function!(fmi2GetBooleanStatus(c), |_| known_status(kind, 3, value, 0))
}

/// `fmi2GetStringStatus`: `fmi2PendingStatus` never applies.
pub unsafe fn fmi2GetStringStatus<M: Model>(c: Component, _kind: c_int, _value: *mut *const c_char) -> Fmi2Status {
    function!(fmi2GetStringStatus(c), |_| Status::Discard)
}

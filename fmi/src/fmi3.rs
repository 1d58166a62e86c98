//! FMI 3.0 for Model Exchange and Co-Simulation: every function of
//! `fmi3Functions.h`, exported without prefix.
//!
//! Declarations follow `fmi3PlatformTypes.h`: `fmi3Boolean` is C `bool` (read as a
//! byte, so that a value other than 0 or 1 from C is not undefined behaviour),
//! `fmi3ValueReference` is `uint32_t`. The unit has Float64, Int32 and Boolean
//! variables only; the getters and setters of the other types accept empty calls and
//! refuse any value reference.
#![allow(non_snake_case)]
#![allow(clippy::missing_safety_doc)] // the safety contract is the FMI standard's
#![allow(clippy::too_many_arguments)] // the signatures are the standard's

use std::ffi::{c_char, c_int, c_void, CString};

use crate::description::dependencies;
use crate::description::{token, FmiVersion};
use crate::instance::{call, guarded, slice, slice_mut, string, Instance, Interface, LogSink, Logger, State, Status};
use crate::variables::{Causality, Kind};
use crate::Model;

pub type Instance3 = *mut c_void;
pub type Fmi3Status = c_int;
pub type Fmi3Boolean = u8;
pub type ValueReference = u32;

/// `fmi3LogMessageCallback`.
pub type LogMessageCallback =
    Option<unsafe extern "C" fn(env: *mut c_void, status: c_int, category: *const c_char, message: *const c_char)>;

/// `fmi3IntermediateUpdateCallback` (accepted, never called: no intermediate updates).
pub type IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        env: *mut c_void,
        time: f64,
        set_requested: bool,
        get_allowed: bool,
        step_finished: bool,
        can_return_early: bool,
        early_return_requested: *mut bool,
        early_return_time: *mut f64,
    ),
>;

/// `fmi3ClockUpdateCallback`.
pub type ClockUpdateCallback = Option<unsafe extern "C" fn(env: *mut c_void)>;
/// `fmi3LockPreemptionCallback` / `fmi3UnlockPreemptionCallback`.
pub type PreemptionCallback = Option<unsafe extern "C" fn()>;

/// The allowed states of every function that takes an instance: one named mask per
/// function, from the state machine of FMI 3.0 (section 4.2.1 and 2.3.1 of the
/// standard; Model Exchange and Co-Simulation, which share no state but
/// Instantiated, InitializationMode, Terminated and the error states). A
/// Co-Simulation step that is Discarded stays in Step Mode, so the master may set new
/// inputs and retry it; `StepFailed` is FMI 2 only and never reached here.
#[allow(non_upper_case_globals)]
pub mod mask {
    use crate::instance::State;

    const I: u32 = State::Instantiated as u32;
    const IM: u32 = State::InitializationMode as u32;
    const EM: u32 = State::EventMode as u32;
    const CT: u32 = State::ContinuousTimeMode as u32;
    const SM: u32 = State::StepMode as u32;
    const T: u32 = State::Terminated as u32;
    const E: u32 = State::Error as u32;
    const SF: u32 = State::StepFailed as u32;
    const ANY_BUT_FATAL: u32 = I | IM | EM | CT | SM | T | E | SF;
    const GET: u32 = IM | EM | CT | SM | T | E;
    const SET_OTHER: u32 = I | IM | EM | SM;
    const ME_EVALUATION: u32 = IM | EM | CT | T | E;
    const CLOCKS: u32 = ANY_BUT_FATAL;

    pub const fmi3SetDebugLogging: u32 = ANY_BUT_FATAL;
    pub const fmi3EnterInitializationMode: u32 = I;
    pub const fmi3ExitInitializationMode: u32 = IM;
    pub const fmi3EnterEventMode: u32 = CT;
    pub const fmi3Terminate: u32 = EM | CT | SM | SF;
    pub const fmi3Reset: u32 = ANY_BUT_FATAL;
    pub const fmi3GetFloat64: u32 = GET;
    pub const fmi3GetInt32: u32 = GET;
    pub const fmi3GetBoolean: u32 = GET;
    pub const fmi3SetFloat64: u32 = I | IM | EM | CT | SM;
    pub const fmi3SetInt32: u32 = SET_OTHER;
    pub const fmi3SetBoolean: u32 = SET_OTHER;
    pub const fmi3GetFloat32: u32 = GET;
    pub const fmi3SetFloat32: u32 = SET_OTHER | CT;
    pub const fmi3GetInt8: u32 = GET;
    pub const fmi3SetInt8: u32 = SET_OTHER | CT;
    pub const fmi3GetUInt8: u32 = GET;
    pub const fmi3SetUInt8: u32 = SET_OTHER | CT;
    pub const fmi3GetInt16: u32 = GET;
    pub const fmi3SetInt16: u32 = SET_OTHER | CT;
    pub const fmi3GetUInt16: u32 = GET;
    pub const fmi3SetUInt16: u32 = SET_OTHER | CT;
    pub const fmi3GetUInt32: u32 = GET;
    pub const fmi3SetUInt32: u32 = SET_OTHER | CT;
    pub const fmi3GetInt64: u32 = GET;
    pub const fmi3SetInt64: u32 = SET_OTHER | CT;
    pub const fmi3GetUInt64: u32 = GET;
    pub const fmi3SetUInt64: u32 = SET_OTHER | CT;
    pub const fmi3GetString: u32 = GET;
    pub const fmi3SetString: u32 = SET_OTHER | CT;
    pub const fmi3GetBinary: u32 = GET;
    pub const fmi3SetBinary: u32 = SET_OTHER;
    pub const fmi3GetClock: u32 = CLOCKS;
    pub const fmi3SetClock: u32 = CLOCKS;
    pub const fmi3GetIntervalDecimal: u32 = CLOCKS;
    pub const fmi3GetIntervalFraction: u32 = CLOCKS;
    pub const fmi3GetShiftDecimal: u32 = CLOCKS;
    pub const fmi3GetShiftFraction: u32 = CLOCKS;
    pub const fmi3SetIntervalDecimal: u32 = CLOCKS;
    pub const fmi3SetIntervalFraction: u32 = CLOCKS;
    pub const fmi3SetShiftDecimal: u32 = CLOCKS;
    pub const fmi3SetShiftFraction: u32 = CLOCKS;
    pub const fmi3GetNumberOfVariableDependencies: u32 = ANY_BUT_FATAL;
    pub const fmi3GetVariableDependencies: u32 = ANY_BUT_FATAL;
    pub const fmi3GetFMUState: u32 = ANY_BUT_FATAL;
    pub const fmi3SetFMUState: u32 = ANY_BUT_FATAL;
    pub const fmi3FreeFMUState: u32 = ANY_BUT_FATAL;
    pub const fmi3SerializedFMUStateSize: u32 = ANY_BUT_FATAL;
    pub const fmi3SerializeFMUState: u32 = ANY_BUT_FATAL;
    pub const fmi3DeserializeFMUState: u32 = ANY_BUT_FATAL;
    pub const fmi3GetDirectionalDerivative: u32 = ME_EVALUATION | SM;
    pub const fmi3GetAdjointDerivative: u32 = ME_EVALUATION | SM;
    pub const fmi3EnterConfigurationMode: u32 = I | SM | EM;
    /// Never in configuration mode (no structural parameters).
    pub const fmi3ExitConfigurationMode: u32 = 0;
    pub const fmi3EvaluateDiscreteStates: u32 = EM;
    pub const fmi3UpdateDiscreteStates: u32 = EM;
    pub const fmi3EnterContinuousTimeMode: u32 = EM;
    pub const fmi3CompletedIntegratorStep: u32 = CT;
    pub const fmi3SetTime: u32 = EM | CT;
    pub const fmi3SetContinuousStates: u32 = CT;
    pub const fmi3GetContinuousStateDerivatives: u32 = ME_EVALUATION;
    pub const fmi3GetEventIndicators: u32 = ME_EVALUATION;
    pub const fmi3GetContinuousStates: u32 = ME_EVALUATION;
    pub const fmi3GetNominalsOfContinuousStates: u32 = ME_EVALUATION;
    pub const fmi3GetNumberOfEventIndicators: u32 = ANY_BUT_FATAL;
    pub const fmi3GetNumberOfContinuousStates: u32 = ANY_BUT_FATAL;
    pub const fmi3EnterStepMode: u32 = EM;
    pub const fmi3GetOutputDerivatives: u32 = SM | T | E;
    pub const fmi3DoStep: u32 = SM;
    /// Scheduled Execution is not provided.
    pub const fmi3ActivateModelPartition: u32 = 0;
}

fn status(s: Status) -> Fmi3Status {
    s as Fmi3Status
}

/// The FMI 3 spelling of "FMU state" in messages.
const FMU_STATE: &str = "FMUState";

/// The export of `name(instance, ..)`, allowed in the states `mask`, for a
/// capability the description declares absent: Error, naming the attribute or the
/// reason.
macro_rules! unsupported {
    ($($(#[$doc:meta])* $name:ident($($arg:ident: $t:ty),*), $why:literal;)*) => {$(
        $(#[$doc])*
                pub unsafe fn $name<M: Model>(instance: Instance3, $($arg: $t),*) -> Fmi3Status {
            function!($name(instance), |inst, function| inst.unsupported(function, $why))
        }
    )*};
}

/// Sets the flags that are not null to false: the unit never asks for events, early
/// return or termination.
///
/// # Safety
/// Each flag must be null or valid.
unsafe fn clear(flags: &[*mut bool]) {
    for &flag in flags {
        if let Some(flag) = unsafe { flag.as_mut() } {
            *flag = false;
        }
    }
}

fn log_sink(callback: LogMessageCallback, env: *mut c_void) -> Option<LogSink> {
    let callback = callback?;
    Some(Box::new(move |s: Status, category: &str, message: &str| {
        let category = CString::new(category).unwrap_or_default();
        let message = CString::new(message.replace('\0', " ")).unwrap_or_default();
        // SAFETY: the importer's callback, called with valid strings.
        unsafe { callback(env, s as c_int, category.as_ptr(), message.as_ptr()) };
    }))
}

unsafe fn instantiate<M: Model>(
    function: &str,
    interface: Interface,
    name: *const c_char,
    instantiation_token: *const c_char,
    logging_on: bool,
    env: *mut c_void,
    log: LogMessageCallback,
) -> Instance3 {
    guarded(std::ptr::null_mut(), || {
        let name = unsafe { string(name) }.unwrap_or_default();
        let logger = Logger::new(log_sink(log, env), logging_on);
        let refuse = |message: String| {
            logger.log(Status::Error, "logStatusError", &message);
            std::ptr::null_mut()
        };
        if name.is_empty() {
            return refuse(format!("{function}: the instance name must not be empty"));
        }
        let expected = token(&M::INFO, FmiVersion::Fmi3);
        let given = unsafe { string(instantiation_token) }.unwrap_or_default();
        if given != expected {
            return refuse(format!(
                "{function}: instantiationToken {given:?} does not match this binary's {expected:?} \
                 (modelDescription.xml and binary differ)"
            ));
        }
        Box::into_raw(Box::new(Instance::<M>::new(name, interface, logger))) as Instance3
    })
}

/// `fmi3GetVersion`.
pub fn fmi3GetVersion<M: Model>() -> *const c_char {
    c"3.0".as_ptr()
}

/// `fmi3SetDebugLogging`.
pub unsafe fn fmi3SetDebugLogging<M: Model>(
    instance: Instance3,
    logging_on: bool,
    n: usize,
    categories: *const *const c_char,
) -> Fmi3Status {
    function!(fmi3SetDebugLogging(instance), |inst, function| inst
        .set_debug_logging(function, logging_on, categories, n))
}

/// `fmi3InstantiateModelExchange`.
pub unsafe fn fmi3InstantiateModelExchange<M: Model>(
    instance_name: *const c_char,
    instantiation_token: *const c_char,
    _resource_path: *const c_char,
    _visible: bool,
    logging_on: bool,
    instance_environment: *mut c_void,
    log_message: LogMessageCallback,
) -> Instance3 {
    unsafe {
        instantiate::<M>(
            "fmi3InstantiateModelExchange",
            Interface::ModelExchange,
            instance_name,
            instantiation_token,
            logging_on,
            instance_environment,
            log_message,
        )
    }
}

/// `fmi3InstantiateCoSimulation`: no event mode, no early return, no intermediate
/// updates (the description says so; requests for them are refused).
pub unsafe fn fmi3InstantiateCoSimulation<M: Model>(
    instance_name: *const c_char,
    instantiation_token: *const c_char,
    _resource_path: *const c_char,
    _visible: bool,
    logging_on: bool,
    event_mode_used: bool,
    _early_return_allowed: bool,
    _required_intermediate_variables: *const ValueReference,
    n_required_intermediate_variables: usize,
    instance_environment: *mut c_void,
    log_message: LogMessageCallback,
    _intermediate_update: IntermediateUpdateCallback,
) -> Instance3 {
    let instance = unsafe {
        instantiate::<M>(
            "fmi3InstantiateCoSimulation",
            Interface::CoSimulation,
            instance_name,
            instantiation_token,
            logging_on,
            instance_environment,
            log_message,
        )
    };
    if !instance.is_null() && (event_mode_used || n_required_intermediate_variables > 0) {
        // SAFETY: just created.
        let inst = unsafe { Box::from_raw(instance as *mut Instance<M>) };
        inst.error(
            "fmi3InstantiateCoSimulation: event mode and intermediate variables are not supported (hasEventMode=false)",
        );
        return std::ptr::null_mut();
    }
    instance
}

/// `fmi3InstantiateScheduledExecution`: not supported (no ScheduledExecution interface).
pub unsafe fn fmi3InstantiateScheduledExecution<M: Model>(
    _instance_name: *const c_char,
    _instantiation_token: *const c_char,
    _resource_path: *const c_char,
    _visible: bool,
    logging_on: bool,
    instance_environment: *mut c_void,
    log_message: LogMessageCallback,
    _clock_update: ClockUpdateCallback,
    _lock_preemption: PreemptionCallback,
    _unlock_preemption: PreemptionCallback,
) -> Instance3 {
    guarded(std::ptr::null_mut(), || {
        Logger::new(log_sink(log_message, instance_environment), logging_on).log(
            Status::Error,
            "logStatusError",
            "fmi3InstantiateScheduledExecution: the unit provides Model Exchange and Co-Simulation only",
        );
        std::ptr::null_mut()
    })
}

/// `fmi3FreeInstance`.
pub unsafe fn fmi3FreeInstance<M: Model>(instance: Instance3) {
    if !instance.is_null() {
        // SAFETY: from an instantiate function, freed once.
        guarded((), || drop(unsafe { Box::from_raw(instance as *mut Instance<M>) }));
    }
}

/// `fmi3EnterInitializationMode`: the start time.
pub unsafe fn fmi3EnterInitializationMode<M: Model>(
    instance: Instance3,
    _tolerance_defined: bool,
    _tolerance: f64,
    start_time: f64,
    _stop_time_defined: bool,
    _stop_time: f64,
) -> Fmi3Status {
    function!(fmi3EnterInitializationMode(instance), |inst| {
        let s = inst.set_time(start_time);
        if s == Status::Ok {
            inst.state = State::InitializationMode;
        }
        s
    })
}

/// `fmi3ExitInitializationMode`: builds the model and computes the first outputs.
pub unsafe fn fmi3ExitInitializationMode<M: Model>(instance: Instance3) -> Fmi3Status {
    function!(fmi3ExitInitializationMode(instance), |inst, function| inst
        .exit_initialization(function))
}

/// `fmi3EnterEventMode` (Model Exchange).
pub unsafe fn fmi3EnterEventMode<M: Model>(instance: Instance3) -> Fmi3Status {
    function!(fmi3EnterEventMode(instance), |inst| inst.enter(State::EventMode))
}

/// `fmi3Terminate`.
pub unsafe fn fmi3Terminate<M: Model>(instance: Instance3) -> Fmi3Status {
    function!(fmi3Terminate(instance), |inst| inst.enter(State::Terminated))
}

/// `fmi3Reset`.
pub unsafe fn fmi3Reset<M: Model>(instance: Instance3) -> Fmi3Status {
    function!(fmi3Reset(instance), |inst| {
        inst.reset();
        Status::Ok
    })
}

fn check_counts<M: Model>(inst: &Instance<M>, function: &str, nvr: usize, n_values: usize) -> Result<(), Status> {
    if nvr == n_values {
        Ok(())
    } else {
        inst.error(&format!(
            "{function}: nValues = {n_values} must equal nValueReferences = {nvr} (all variables are scalars)"
        ));
        Err(Status::Error)
    }
}

/// A typed getter: the `nvr` values of type `kind` into the `n_values` at `values`,
/// each read with `convert`. A null `values` is refused before the instance is
/// looked at, so with Error but without a message or a change of state.
unsafe fn get<M: Model, T>(
    instance: Instance3,
    (function, mask): (&str, u32),
    kind: Kind,
    vr: *const ValueReference,
    nvr: usize,
    values: *mut T,
    n_values: usize,
    convert: fn(f64) -> T,
) -> Fmi3Status {
    let Some(out) = (unsafe { slice_mut(values, n_values) }) else {
        return status(Status::Error);
    };
    status(unsafe {
        call::<M>(instance, function, mask, |inst| {
            if let Err(s) = check_counts(inst, function, nvr, n_values) {
                return s;
            }
            let Some(vrs) = slice(vr, nvr) else {
                inst.error(&format!("{function}: valueReferences is null"));
                return Status::Error;
            };
            inst.get(function, kind, vrs, &mut |i, v| out[i] = convert(v))
        })
    })
}

/// A typed setter in the states `mask`: the `n_values` at `values`, each made a
/// real with `convert`, into the `nvr` variables of type `kind`.
unsafe fn set<M: Model, T: Copy>(
    instance: Instance3,
    (function, mask): (&str, u32),
    kind: Kind,
    vr: *const ValueReference,
    nvr: usize,
    values: *const T,
    n_values: usize,
    convert: fn(T) -> f64,
) -> Fmi3Status {
    let values = unsafe { slice(values, n_values) };
    status(unsafe {
        call::<M>(instance, function, mask, |inst| {
            if let Err(s) = check_counts(inst, function, nvr, n_values) {
                return s;
            }
            let (Some(vrs), Some(values)) = (slice(vr, nvr), values) else {
                inst.error(&format!("{function}: valueReferences or values is null"));
                return Status::Error;
            };
            inst.set(function, kind, vrs, &|i| convert(values[i]))
        })
    })
}

/// `fmi3GetFloat64`.
pub unsafe fn fmi3GetFloat64<M: Model>(
    instance: Instance3,
    vr: *const ValueReference,
    nvr: usize,
    values: *mut f64,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        get::<M, _>(
            instance,
            named!(fmi3GetFloat64),
            Kind::Real,
            vr,
            nvr,
            values,
            n_values,
            |v| v,
        )
    }
}

/// `fmi3GetInt32`.
pub unsafe fn fmi3GetInt32<M: Model>(
    instance: Instance3,
    vr: *const ValueReference,
    nvr: usize,
    values: *mut i32,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        get::<M, _>(
            instance,
            named!(fmi3GetInt32),
            Kind::Integer,
            vr,
            nvr,
            values,
            n_values,
            |v| v as i32,
        )
    }
}

/// `fmi3GetBoolean`.
pub unsafe fn fmi3GetBoolean<M: Model>(
    instance: Instance3,
    vr: *const ValueReference,
    nvr: usize,
    values: *mut Fmi3Boolean,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        get::<M, _>(
            instance,
            named!(fmi3GetBoolean),
            Kind::Boolean,
            vr,
            nvr,
            values,
            n_values,
            |v| (v != 0.0) as u8,
        )
    }
}

/// `fmi3SetFloat64`: NaN and infinities are refused with Error, naming the variable.
pub unsafe fn fmi3SetFloat64<M: Model>(
    instance: Instance3,
    vr: *const ValueReference,
    nvr: usize,
    values: *const f64,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        set::<M, _>(
            instance,
            named!(fmi3SetFloat64),
            Kind::Real,
            vr,
            nvr,
            values,
            n_values,
            |x| x,
        )
    }
}

/// `fmi3SetInt32`.
pub unsafe fn fmi3SetInt32<M: Model>(
    instance: Instance3,
    vr: *const ValueReference,
    nvr: usize,
    values: *const i32,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        set::<M, _>(
            instance,
            named!(fmi3SetInt32),
            Kind::Integer,
            vr,
            nvr,
            values,
            n_values,
            |x| x as f64,
        )
    }
}

/// `fmi3SetBoolean`.
pub unsafe fn fmi3SetBoolean<M: Model>(
    instance: Instance3,
    vr: *const ValueReference,
    nvr: usize,
    values: *const Fmi3Boolean,
    n_values: usize,
) -> Fmi3Status {
    let convert = |x: Fmi3Boolean| (x != 0) as u8 as f64;
    unsafe {
        set::<M, _>(
            instance,
            named!(fmi3SetBoolean),
            Kind::Boolean,
            vr,
            nvr,
            values,
            n_values,
            convert,
        )
    }
}

/// What the getters and setters of the absent types say the unit has none of.
const NO_VARIABLES: &str = "variables of this type";

/// The export of a getter or setter `name(instance, vr, nvr, rest..)` of a type the
/// unit has no variables of, allowed in the states `mask`: only `nvr = 0` is
/// accepted, whatever the rest.
macro_rules! no_variables {
    ($($name:ident($($arg:ident: $t:ty),*), $doc:literal;)*) => {$(
        #[doc = concat!("`", stringify!($name), "`: ", $doc)]
                pub unsafe fn $name<M: Model>(
            instance: Instance3,
            _vr: *const ValueReference,
            nvr: usize,
            $($arg: $t),*
        ) -> Fmi3Status {
            function!($name(instance), |inst, function| inst.no_variables(function, nvr, NO_VARIABLES))
        }
    )*};
}

/// `no_variables!` for each absent type's getter and setter, with the standard's
/// masks (a setter of a non-float type is also allowed in continuous-time mode).
macro_rules! no_such_type {
    ($($get:ident, $set:ident, $t:ty;)*) => {
        no_variables! {$(
            $get(_values: *mut $t, _n: usize), "the unit has no variables of this type.";
            $set(_values: *const $t, _n: usize), "the unit has no variables of this type.";
        )*}
    };
}

no_such_type! {
    fmi3GetFloat32, fmi3SetFloat32, f32;
    fmi3GetInt8, fmi3SetInt8, i8;
    fmi3GetUInt8, fmi3SetUInt8, u8;
    fmi3GetInt16, fmi3SetInt16, i16;
    fmi3GetUInt16, fmi3SetUInt16, u16;
    fmi3GetUInt32, fmi3SetUInt32, u32;
    fmi3GetInt64, fmi3SetInt64, i64;
    fmi3GetUInt64, fmi3SetUInt64, u64;
    fmi3GetString, fmi3SetString, *const c_char;
}

no_variables! {
    fmi3GetBinary(_sizes: *mut usize, _values: *mut *const u8, _n: usize), "no Binary variables.";
    fmi3SetBinary(_sizes: *const usize, _values: *const *const u8, _n: usize), "no Binary variables.";
    fmi3GetClock(_values: *mut Fmi3Boolean), "no clocks.";
    fmi3SetClock(_values: *const Fmi3Boolean), "no clocks.";
    fmi3GetIntervalDecimal(_intervals: *mut f64, _qualifiers: *mut c_int), "the unit has no clocks.";
    fmi3GetIntervalFraction(_counters: *mut u64, _resolutions: *mut u64, _qualifiers: *mut c_int), "the unit has no clocks.";
    fmi3GetShiftDecimal(_shifts: *mut f64), "the unit has no clocks.";
    fmi3GetShiftFraction(_counters: *mut u64, _resolutions: *mut u64), "the unit has no clocks.";
    fmi3SetIntervalDecimal(_intervals: *const f64), "the unit has no clocks.";
    fmi3SetIntervalFraction(_counters: *const u64, _resolutions: *const u64), "the unit has no clocks.";
    fmi3SetShiftDecimal(_shifts: *const f64), "the unit has no clocks.";
    fmi3SetShiftFraction(_counters: *const u64, _resolutions: *const u64), "the unit has no clocks.";
}

/// The variables output `vr` depends on, as in the ModelStructure.
fn dependencies_of<M: Model>(vr: ValueReference) -> Option<Vec<ValueReference>> {
    let output = M::INFO
        .variables
        .get(vr as usize)
        .filter(|v| v.causality == Causality::Output)?;
    Some(dependencies(&M::INFO, output))
}

/// `fmi3GetNumberOfVariableDependencies`: from the variable table.
pub unsafe fn fmi3GetNumberOfVariableDependencies<M: Model>(
    instance: Instance3,
    vr: ValueReference,
    n: *mut usize,
) -> Fmi3Status {
    function!(
        fmi3GetNumberOfVariableDependencies(instance),
        |inst| match (dependencies_of::<M>(vr), n.as_mut()) {
            (Some(deps), Some(n)) => {
                *n = deps.len();
                Status::Ok
            }
            _ => {
                inst.error(&format!(
                    "fmi3GetNumberOfVariableDependencies: vr {vr} is not an output (or n is null)"
                ));
                Status::Error
            }
        }
    )
}

/// `fmi3GetVariableDependencies`: from the variable table (all kinds `fmi3Dependent`).
pub unsafe fn fmi3GetVariableDependencies<M: Model>(
    instance: Instance3,
    dependent: ValueReference,
    element_indices_of_dependent: *mut usize,
    independents: *mut ValueReference,
    element_indices_of_independents: *mut usize,
    dependency_kinds: *mut c_int,
    n: usize,
) -> Fmi3Status {
    function!(fmi3GetVariableDependencies(instance), |inst| {
        let Some(deps) = dependencies_of::<M>(dependent) else {
            inst.error(&format!("fmi3GetVariableDependencies: vr {dependent} is not an output"));
            return Status::Error;
        };
        let outs = (
            slice_mut(element_indices_of_dependent, n),
            slice_mut(independents, n),
            slice_mut(element_indices_of_independents, n),
            slice_mut(dependency_kinds, n),
        );
        let (Some(a), Some(b), Some(c), Some(d)) = outs else {
            inst.error("fmi3GetVariableDependencies: null argument");
            return Status::Error;
        };
        if n != deps.len() {
            inst.error(&format!(
                "fmi3GetVariableDependencies: nDependencies must be {}",
                deps.len()
            ));
            return Status::Error;
        }
        for (i, vr) in deps.into_iter().enumerate() {
            a[i] = 0;
            b[i] = vr;
            c[i] = 0;
            d[i] = 5; // fmi3Dependent
        }
        Status::Ok
    })
}

/// `fmi3GetFMUState`.
pub unsafe fn fmi3GetFMUState<M: Model>(instance: Instance3, state: *mut *mut c_void) -> Fmi3Status {
    function!(fmi3GetFMUState(instance), |inst, function| inst
        .get_fmu_state(function, FMU_STATE, state))
}

/// `fmi3SetFMUState`.
pub unsafe fn fmi3SetFMUState<M: Model>(instance: Instance3, state: *mut c_void) -> Fmi3Status {
    function!(fmi3SetFMUState(instance), |inst, function| inst
        .set_fmu_state(function, FMU_STATE, state))
}

/// `fmi3FreeFMUState`.
pub unsafe fn fmi3FreeFMUState<M: Model>(instance: Instance3, state: *mut *mut c_void) -> Fmi3Status {
    function!(fmi3FreeFMUState(instance), |_| Instance::<M>::free_fmu_state(state))
}

/// `fmi3SerializedFMUStateSize`.
pub unsafe fn fmi3SerializedFMUStateSize<M: Model>(
    instance: Instance3,
    _state: *mut c_void,
    size: *mut usize,
) -> Fmi3Status {
    function!(fmi3SerializedFMUStateSize(instance), |inst, function| inst
        .serialized_fmu_state_size(function, size))
}

/// `fmi3SerializeFMUState`.
pub unsafe fn fmi3SerializeFMUState<M: Model>(
    instance: Instance3,
    state: *mut c_void,
    bytes: *mut u8,
    size: usize,
) -> Fmi3Status {
    function!(fmi3SerializeFMUState(instance), |inst, function| inst
        .serialize_fmu_state(function, FMU_STATE, state, bytes, size))
}

/// `fmi3DeserializeFMUState`.
pub unsafe fn fmi3DeserializeFMUState<M: Model>(
    instance: Instance3,
    bytes: *const u8,
    size: usize,
    state: *mut *mut c_void,
) -> Fmi3Status {
    function!(fmi3DeserializeFMUState(instance), |inst, function| inst
        .deserialize_fmu_state(function, FMU_STATE, bytes, size, state))
}

/// The FMI 3 derivative functions: `sensitivity = J seed` (directional) or
/// `J^T seed` (adjoint), `J` the derivatives of the outputs `unknowns` by the inputs
/// `knowns` ([`Model::jacobian`]).
unsafe fn derivative<M: Model>(
    instance: Instance3,
    (function, mask): (&str, u32),
    (unknowns, n_unknowns): (*const ValueReference, usize),
    (knowns, n_knowns): (*const ValueReference, usize),
    (seed, n_seed): (*const f64, usize),
    (sensitivity, n_sensitivity): (*mut f64, usize),
    adjoint: bool,
) -> Fmi3Status {
    status(unsafe {
        call::<M>(instance, function, mask, |inst| {
            let arrays = (
                slice(unknowns, n_unknowns),
                slice(knowns, n_knowns),
                slice(seed, n_seed),
                slice_mut(sensitivity, n_sensitivity),
            );
            let (Some(unknowns), Some(knowns), Some(seed), Some(out)) = arrays else {
                inst.error(&format!("{function}: null argument"));
                return Status::Error;
            };
            inst.derivative(function, unknowns, knowns, seed, out, adjoint)
        })
    })
}

/// `fmi3GetDirectionalDerivative`: `sensitivity = J seed`.
pub unsafe fn fmi3GetDirectionalDerivative<M: Model>(
    instance: Instance3,
    unknowns: *const ValueReference,
    n_unknowns: usize,
    knowns: *const ValueReference,
    n_knowns: usize,
    seed: *const f64,
    n_seed: usize,
    sensitivity: *mut f64,
    n_sensitivity: usize,
) -> Fmi3Status {
    unsafe {
        derivative::<M>(
            instance,
            named!(fmi3GetDirectionalDerivative),
            (unknowns, n_unknowns),
            (knowns, n_knowns),
            (seed, n_seed),
            (sensitivity, n_sensitivity),
            false,
        )
    }
}

/// `fmi3GetAdjointDerivative`: `sensitivity = J^T seed`.
pub unsafe fn fmi3GetAdjointDerivative<M: Model>(
    instance: Instance3,
    unknowns: *const ValueReference,
    n_unknowns: usize,
    knowns: *const ValueReference,
    n_knowns: usize,
    seed: *const f64,
    n_seed: usize,
    sensitivity: *mut f64,
    n_sensitivity: usize,
) -> Fmi3Status {
    unsafe {
        derivative::<M>(
            instance,
            named!(fmi3GetAdjointDerivative),
            (unknowns, n_unknowns),
            (knowns, n_knowns),
            (seed, n_seed),
            (sensitivity, n_sensitivity),
            true,
        )
    }
}

unsupported! {
    /// `fmi3EnterConfigurationMode`: no structural parameters.
    fmi3EnterConfigurationMode(), "the unit has no structural parameters";
}

/// `fmi3ExitConfigurationMode`: never in configuration mode.
pub unsafe fn fmi3ExitConfigurationMode<M: Model>(instance: Instance3) -> Fmi3Status {
    function!(fmi3ExitConfigurationMode(instance), |_| Status::Error)
}

/// `fmi3EvaluateDiscreteStates`: nothing discrete to evaluate.
pub unsafe fn fmi3EvaluateDiscreteStates<M: Model>(instance: Instance3) -> Fmi3Status {
    function!(fmi3EvaluateDiscreteStates(instance), |_| Status::Ok)
}

/// `fmi3UpdateDiscreteStates`: no discrete states, no time events.
pub unsafe fn fmi3UpdateDiscreteStates<M: Model>(
    instance: Instance3,
    discrete_states_need_update: *mut bool,
    terminate_simulation: *mut bool,
    nominals_changed: *mut bool,
    values_changed: *mut bool,
    next_event_time_defined: *mut bool,
    next_event_time: *mut f64,
) -> Fmi3Status {
    function!(fmi3UpdateDiscreteStates(instance), |_| {
        clear(&[
            discrete_states_need_update,
            terminate_simulation,
            nominals_changed,
            values_changed,
            next_event_time_defined,
        ]);
        if let Some(t) = next_event_time.as_mut() {
            *t = 0.0;
        }
        Status::Ok
    })
}

/// `fmi3EnterContinuousTimeMode`.
pub unsafe fn fmi3EnterContinuousTimeMode<M: Model>(instance: Instance3) -> Fmi3Status {
    function!(fmi3EnterContinuousTimeMode(instance), |inst| inst
        .enter(State::ContinuousTimeMode))
}

/// `fmi3CompletedIntegratorStep`: never asks for an event.
pub unsafe fn fmi3CompletedIntegratorStep<M: Model>(
    instance: Instance3,
    _no_set_prior: bool,
    enter_event_mode: *mut bool,
    terminate_simulation: *mut bool,
) -> Fmi3Status {
    function!(fmi3CompletedIntegratorStep(instance), |_| {
        clear(&[enter_event_mode, terminate_simulation]);
        Status::Ok
    })
}

/// `fmi3SetTime`.
pub unsafe fn fmi3SetTime<M: Model>(instance: Instance3, time: f64) -> Fmi3Status {
    function!(fmi3SetTime(instance), |inst| inst.set_time(time))
}

/// `fmi3SetContinuousStates`: finite values only.
pub unsafe fn fmi3SetContinuousStates<M: Model>(instance: Instance3, x: *const f64, n: usize) -> Fmi3Status {
    function!(fmi3SetContinuousStates(instance), |inst, function| inst
        .set_states(function, slice(x, n)))
}

/// `fmi3GetContinuousStateDerivatives`: evaluating first when stale.
pub unsafe fn fmi3GetContinuousStateDerivatives<M: Model>(instance: Instance3, dx: *mut f64, n: usize) -> Fmi3Status {
    function!(fmi3GetContinuousStateDerivatives(instance), |inst, function| inst
        .get_states(function, slice_mut(dx, n), true))
}

/// `fmi3GetEventIndicators`: the model's event indicators.
pub unsafe fn fmi3GetEventIndicators<M: Model>(instance: Instance3, z: *mut f64, n: usize) -> Fmi3Status {
    function!(fmi3GetEventIndicators(instance), |inst, function| inst
        .get_event_indicators(function, slice_mut(z, n)))
}

/// `fmi3GetContinuousStates`.
pub unsafe fn fmi3GetContinuousStates<M: Model>(instance: Instance3, x: *mut f64, n: usize) -> Fmi3Status {
    function!(fmi3GetContinuousStates(instance), |inst, function| inst.get_states(
        function,
        slice_mut(x, n),
        false
    ))
}

/// `fmi3GetNominalsOfContinuousStates`: 1 for every state.
pub unsafe fn fmi3GetNominalsOfContinuousStates<M: Model>(instance: Instance3, x: *mut f64, n: usize) -> Fmi3Status {
    function!(fmi3GetNominalsOfContinuousStates(instance), |inst, function| inst
        .get_nominals(function, slice_mut(x, n)))
}

/// `fmi3GetNumberOfEventIndicators`.
pub unsafe fn fmi3GetNumberOfEventIndicators<M: Model>(instance: Instance3, n: *mut usize) -> Fmi3Status {
    function!(fmi3GetNumberOfEventIndicators(instance), |inst| write_count(
        inst,
        n,
        M::INFO.event_indicators.len()
    ))
}

/// `fmi3GetNumberOfContinuousStates`.
pub unsafe fn fmi3GetNumberOfContinuousStates<M: Model>(instance: Instance3, n: *mut usize) -> Fmi3Status {
    function!(fmi3GetNumberOfContinuousStates(instance), |inst| write_count(
        inst,
        n,
        M::INFO.states.len()
    ))
}

unsafe fn write_count<M: Model>(inst: &Instance<M>, n: *mut usize, count: usize) -> Status {
    match unsafe { n.as_mut() } {
        Some(n) => {
            *n = count;
            Status::Ok
        }
        None => {
            inst.error("null argument");
            Status::Error
        }
    }
}

/// `fmi3EnterStepMode`: only after event mode, which the Co-Simulation interface does
/// not use (`hasEventMode` is false).
pub unsafe fn fmi3EnterStepMode<M: Model>(instance: Instance3) -> Fmi3Status {
    function!(fmi3EnterStepMode(instance), |inst, function| {
        if inst.interface == Interface::CoSimulation {
            inst.state = State::StepMode;
            Status::Ok
        } else {
            inst.unsupported(function, "Model Exchange instance")
        }
    })
}

unsupported! {
    /// `fmi3GetOutputDerivatives`: not provided (`maxOutputDerivativeOrder` is 0).
    fmi3GetOutputDerivatives(
        _vr: *const ValueReference,
        _nvr: usize,
        _orders: *const i32,
        _values: *mut f64,
        _n: usize
    ), "maxOutputDerivativeOrder=0";
}

/// `fmi3DoStep`: outputs at `t + h` with the inputs set before the step. A step the
/// model cannot take gives Discard.
pub unsafe fn fmi3DoStep<M: Model>(
    instance: Instance3,
    current: f64,
    step: f64,
    _no_set_prior: bool,
    event_handling_needed: *mut bool,
    terminate_simulation: *mut bool,
    early_return: *mut bool,
    last_successful_time: *mut f64,
) -> Fmi3Status {
    function!(fmi3DoStep(instance), |inst, function| {
        let s = inst.do_step(function, current, step);
        clear(&[event_handling_needed, terminate_simulation, early_return]);
        if let Some(t) = last_successful_time.as_mut() {
            *t = if s <= Status::Warning { inst.time } else { current };
        }
        s
    })
}

/// `fmi3ActivateModelPartition`: Scheduled Execution is not provided.
pub unsafe fn fmi3ActivateModelPartition<M: Model>(
    instance: Instance3,
    _clock: ValueReference,
    _time: f64,
) -> Fmi3Status {
    function!(fmi3ActivateModelPartition(instance), |_| Status::Error)
}

//! [`export_fmi!`]: the `#[no_mangle] extern "C"` wrappers of one model, from one list.
//!
//! The list below holds every function of the FMI 2.0 and FMI 3.0 headers once: its
//! name, arguments and result. [`__fmi_wrappers!`](crate::__fmi_wrappers) expands each
//! entry into an unmangled wrapper that calls the generic function of the same name in
//! [`crate::fmi2`] or [`crate::fmi3`] with the same arguments, so an entry whose
//! arguments differ from the generic function's does not compile, and a function
//! missing from the list is missing from the binary (the export check of the FMU tests
//! compares every binary with the standard headers).

/// Writes, in the calling crate, the modules `fmi2` and `fmi3` with every function of
/// the FMI 2.0 and FMI 3.0 headers as an unmangled `extern "C"` function calling the
/// generic one of this crate for the model type given.
///
/// ```ignore
/// // an absolute path to the model type
/// cablestab_fmi::export_fmi!(crate::calculator::Calculator);
/// ```
#[macro_export]
macro_rules! export_fmi {
    ($model:ty) => {
        /// The FMI 2.0 functions of this unit, exported unprefixed
        /// (see `cablestab_fmi::fmi2`).
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        pub mod fmi2 {
            use std::ffi::{c_char, c_int, c_void};
            pub use $crate::fmi2::{CallbackFunctions, CallbackLogger, EventInfo};
            use $crate::fmi2::{Component, Fmi2Boolean, Fmi2Status, ValueReference};

            $crate::__fmi_wrappers! { $model, fmi2;
            fn fmi2GetTypesPlatform() -> *const c_char;
            fn fmi2GetVersion() -> *const c_char;
            fn fmi2Instantiate(instance_name: *const c_char, fmu_type: c_int, fmu_guid: *const c_char,
                fmu_resource_location: *const c_char, functions: *const CallbackFunctions, visible: Fmi2Boolean,
                logging_on: Fmi2Boolean) -> Component;
            fn fmi2FreeInstance(c: Component);
            fn fmi2SetDebugLogging(c: Component, logging_on: Fmi2Boolean, n: usize,
                categories: *const *const c_char) -> Fmi2Status;
            fn fmi2SetupExperiment(c: Component, tolerance_defined: Fmi2Boolean, tolerance: f64, start_time: f64,
                stop_time_defined: Fmi2Boolean, stop_time: f64) -> Fmi2Status;
            fn fmi2EnterInitializationMode(c: Component) -> Fmi2Status;
            fn fmi2ExitInitializationMode(c: Component) -> Fmi2Status;
            fn fmi2Terminate(c: Component) -> Fmi2Status;
            fn fmi2Reset(c: Component) -> Fmi2Status;
            fn fmi2GetReal(c: Component, vr: *const ValueReference, nvr: usize, value: *mut f64) -> Fmi2Status;
            fn fmi2GetInteger(c: Component, vr: *const ValueReference, nvr: usize, value: *mut c_int) -> Fmi2Status;
            fn fmi2GetBoolean(c: Component, vr: *const ValueReference, nvr: usize,
                value: *mut Fmi2Boolean) -> Fmi2Status;
            fn fmi2GetString(c: Component, vr: *const ValueReference, nvr: usize,
                value: *mut *const c_char) -> Fmi2Status;
            fn fmi2SetReal(c: Component, vr: *const ValueReference, nvr: usize, value: *const f64) -> Fmi2Status;
            fn fmi2SetInteger(c: Component, vr: *const ValueReference, nvr: usize, value: *const c_int) -> Fmi2Status;
            fn fmi2SetBoolean(c: Component, vr: *const ValueReference, nvr: usize,
                value: *const Fmi2Boolean) -> Fmi2Status;
            fn fmi2SetString(c: Component, vr: *const ValueReference, nvr: usize,
                value: *const *const c_char) -> Fmi2Status;
            fn fmi2GetFMUstate(c: Component, state: *mut *mut c_void) -> Fmi2Status;
            fn fmi2SetFMUstate(c: Component, state: *mut c_void) -> Fmi2Status;
            fn fmi2FreeFMUstate(c: Component, state: *mut *mut c_void) -> Fmi2Status;
            fn fmi2SerializedFMUstateSize(c: Component, state: *mut c_void, size: *mut usize) -> Fmi2Status;
            fn fmi2SerializeFMUstate(c: Component, state: *mut c_void, bytes: *mut c_char, size: usize) -> Fmi2Status;
            fn fmi2DeSerializeFMUstate(c: Component, bytes: *const c_char, size: usize,
                state: *mut *mut c_void) -> Fmi2Status;
            fn fmi2GetDirectionalDerivative(c: Component, unknowns: *const ValueReference, n_unknowns: usize,
                knowns: *const ValueReference, n_knowns: usize, dv_known: *const f64,
                dv_unknown: *mut f64) -> Fmi2Status;
            fn fmi2EnterEventMode(c: Component) -> Fmi2Status;
            fn fmi2NewDiscreteStates(c: Component, info: *mut EventInfo) -> Fmi2Status;
            fn fmi2EnterContinuousTimeMode(c: Component) -> Fmi2Status;
            fn fmi2CompletedIntegratorStep(c: Component, no_set_prior: Fmi2Boolean, enter_event_mode: *mut Fmi2Boolean,
                terminate_simulation: *mut Fmi2Boolean) -> Fmi2Status;
            fn fmi2SetTime(c: Component, time: f64) -> Fmi2Status;
            fn fmi2SetContinuousStates(c: Component, x: *const f64, nx: usize) -> Fmi2Status;
            fn fmi2GetDerivatives(c: Component, dx: *mut f64, nx: usize) -> Fmi2Status;
            fn fmi2GetEventIndicators(c: Component, z: *mut f64, ni: usize) -> Fmi2Status;
            fn fmi2GetContinuousStates(c: Component, x: *mut f64, nx: usize) -> Fmi2Status;
            fn fmi2GetNominalsOfContinuousStates(c: Component, x: *mut f64, nx: usize) -> Fmi2Status;
            fn fmi2DoStep(c: Component, current: f64, step: f64, no_set_prior: Fmi2Boolean) -> Fmi2Status;
            fn fmi2CancelStep(c: Component) -> Fmi2Status;
            fn fmi2GetStatus(c: Component, kind: c_int, value: *mut c_int) -> Fmi2Status;
            fn fmi2GetRealStatus(c: Component, kind: c_int, value: *mut f64) -> Fmi2Status;
            fn fmi2GetIntegerStatus(c: Component, kind: c_int, value: *mut c_int) -> Fmi2Status;
            fn fmi2GetBooleanStatus(c: Component, kind: c_int, value: *mut Fmi2Boolean) -> Fmi2Status;
            fn fmi2GetStringStatus(c: Component, kind: c_int, value: *mut *const c_char) -> Fmi2Status;
            fn fmi2SetRealInputDerivatives(c: Component, vr: *const ValueReference, nvr: usize, order: *const c_int,
                value: *const f64) -> Fmi2Status;
            fn fmi2GetRealOutputDerivatives(c: Component, vr: *const ValueReference, nvr: usize, order: *const c_int,
                value: *mut f64) -> Fmi2Status;
            }
        }

        /// The FMI 3.0 functions of this unit, exported unprefixed
        /// (see `cablestab_fmi::fmi3`).
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        pub mod fmi3 {
            use std::ffi::{c_char, c_int, c_void};
            pub use $crate::fmi3::{
                ClockUpdateCallback, IntermediateUpdateCallback, LogMessageCallback, PreemptionCallback,
            };
            use $crate::fmi3::{Fmi3Boolean, Fmi3Status, Instance3, ValueReference};

            $crate::__fmi_wrappers! { $model, fmi3;
            fn fmi3GetVersion() -> *const c_char;
            fn fmi3SetDebugLogging(instance: Instance3, logging_on: bool, n: usize,
                categories: *const *const c_char) -> Fmi3Status;
            fn fmi3InstantiateModelExchange(instance_name: *const c_char, instantiation_token: *const c_char,
                resource_path: *const c_char, visible: bool, logging_on: bool, instance_environment: *mut c_void,
                log_message: LogMessageCallback) -> Instance3;
            fn fmi3InstantiateCoSimulation(instance_name: *const c_char, instantiation_token: *const c_char,
                resource_path: *const c_char, visible: bool, logging_on: bool, event_mode_used: bool,
                early_return_allowed: bool, required_intermediate_variables: *const ValueReference,
                n_required_intermediate_variables: usize, instance_environment: *mut c_void,
                log_message: LogMessageCallback, intermediate_update: IntermediateUpdateCallback) -> Instance3;
            fn fmi3InstantiateScheduledExecution(instance_name: *const c_char, instantiation_token: *const c_char,
                resource_path: *const c_char, visible: bool, logging_on: bool, instance_environment: *mut c_void,
                log_message: LogMessageCallback, clock_update: ClockUpdateCallback, lock_preemption: PreemptionCallback,
                unlock_preemption: PreemptionCallback) -> Instance3;
            fn fmi3FreeInstance(instance: Instance3);
            fn fmi3EnterInitializationMode(instance: Instance3, tolerance_defined: bool, tolerance: f64,
                start_time: f64, stop_time_defined: bool, stop_time: f64) -> Fmi3Status;
            fn fmi3ExitInitializationMode(instance: Instance3) -> Fmi3Status;
            fn fmi3EnterEventMode(instance: Instance3) -> Fmi3Status;
            fn fmi3Terminate(instance: Instance3) -> Fmi3Status;
            fn fmi3Reset(instance: Instance3) -> Fmi3Status;
            fn fmi3GetFloat64(instance: Instance3, vr: *const ValueReference, nvr: usize, values: *mut f64,
                n_values: usize) -> Fmi3Status;
            fn fmi3GetInt32(instance: Instance3, vr: *const ValueReference, nvr: usize, values: *mut i32,
                n_values: usize) -> Fmi3Status;
            fn fmi3GetBoolean(instance: Instance3, vr: *const ValueReference, nvr: usize, values: *mut Fmi3Boolean,
                n_values: usize) -> Fmi3Status;
            fn fmi3SetFloat64(instance: Instance3, vr: *const ValueReference, nvr: usize, values: *const f64,
                n_values: usize) -> Fmi3Status;
            fn fmi3SetInt32(instance: Instance3, vr: *const ValueReference, nvr: usize, values: *const i32,
                n_values: usize) -> Fmi3Status;
            fn fmi3SetBoolean(instance: Instance3, vr: *const ValueReference, nvr: usize, values: *const Fmi3Boolean,
                n_values: usize) -> Fmi3Status;
            fn fmi3GetNumberOfVariableDependencies(instance: Instance3, vr: ValueReference,
                n: *mut usize) -> Fmi3Status;
            fn fmi3GetVariableDependencies(instance: Instance3, dependent: ValueReference,
                element_indices_of_dependent: *mut usize, independents: *mut ValueReference,
                element_indices_of_independents: *mut usize, dependency_kinds: *mut c_int, n: usize) -> Fmi3Status;
            fn fmi3GetFMUState(instance: Instance3, state: *mut *mut c_void) -> Fmi3Status;
            fn fmi3SetFMUState(instance: Instance3, state: *mut c_void) -> Fmi3Status;
            fn fmi3FreeFMUState(instance: Instance3, state: *mut *mut c_void) -> Fmi3Status;
            fn fmi3SerializedFMUStateSize(instance: Instance3, state: *mut c_void, size: *mut usize) -> Fmi3Status;
            fn fmi3SerializeFMUState(instance: Instance3, state: *mut c_void, bytes: *mut u8,
                size: usize) -> Fmi3Status;
            fn fmi3DeserializeFMUState(instance: Instance3, bytes: *const u8, size: usize,
                state: *mut *mut c_void) -> Fmi3Status;
            fn fmi3GetDirectionalDerivative(instance: Instance3, unknowns: *const ValueReference, n_unknowns: usize,
                knowns: *const ValueReference, n_knowns: usize, seed: *const f64, n_seed: usize, sensitivity: *mut f64,
                n_sensitivity: usize) -> Fmi3Status;
            fn fmi3GetAdjointDerivative(instance: Instance3, unknowns: *const ValueReference, n_unknowns: usize,
                knowns: *const ValueReference, n_knowns: usize, seed: *const f64, n_seed: usize, sensitivity: *mut f64,
                n_sensitivity: usize) -> Fmi3Status;
            fn fmi3ExitConfigurationMode(instance: Instance3) -> Fmi3Status;
            fn fmi3EvaluateDiscreteStates(instance: Instance3) -> Fmi3Status;
            fn fmi3UpdateDiscreteStates(instance: Instance3, discrete_states_need_update: *mut bool,
                terminate_simulation: *mut bool, nominals_changed: *mut bool, values_changed: *mut bool,
                next_event_time_defined: *mut bool, next_event_time: *mut f64) -> Fmi3Status;
            fn fmi3EnterContinuousTimeMode(instance: Instance3) -> Fmi3Status;
            fn fmi3CompletedIntegratorStep(instance: Instance3, no_set_prior: bool, enter_event_mode: *mut bool,
                terminate_simulation: *mut bool) -> Fmi3Status;
            fn fmi3SetTime(instance: Instance3, time: f64) -> Fmi3Status;
            fn fmi3SetContinuousStates(instance: Instance3, x: *const f64, n: usize) -> Fmi3Status;
            fn fmi3GetContinuousStateDerivatives(instance: Instance3, dx: *mut f64, n: usize) -> Fmi3Status;
            fn fmi3GetEventIndicators(instance: Instance3, z: *mut f64, n: usize) -> Fmi3Status;
            fn fmi3GetContinuousStates(instance: Instance3, x: *mut f64, n: usize) -> Fmi3Status;
            fn fmi3GetNominalsOfContinuousStates(instance: Instance3, x: *mut f64, n: usize) -> Fmi3Status;
            fn fmi3GetNumberOfEventIndicators(instance: Instance3, n: *mut usize) -> Fmi3Status;
            fn fmi3GetNumberOfContinuousStates(instance: Instance3, n: *mut usize) -> Fmi3Status;
            fn fmi3EnterStepMode(instance: Instance3) -> Fmi3Status;
            fn fmi3DoStep(instance: Instance3, current: f64, step: f64, no_set_prior: bool,
                event_handling_needed: *mut bool, terminate_simulation: *mut bool, early_return: *mut bool,
                last_successful_time: *mut f64) -> Fmi3Status;
            fn fmi3ActivateModelPartition(instance: Instance3, clock: ValueReference, time: f64) -> Fmi3Status;
            fn fmi3EnterConfigurationMode(instance: Instance3) -> Fmi3Status;
            fn fmi3GetOutputDerivatives(instance: Instance3, vr: *const ValueReference, nvr: usize, orders: *const i32,
                values: *mut f64, n: usize) -> Fmi3Status;
            fn fmi3GetBinary(instance: Instance3, vr: *const ValueReference, nvr: usize, sizes: *mut usize,
                values: *mut *const u8, n: usize) -> Fmi3Status;
            fn fmi3SetBinary(instance: Instance3, vr: *const ValueReference, nvr: usize, sizes: *const usize,
                values: *const *const u8, n: usize) -> Fmi3Status;
            fn fmi3GetClock(instance: Instance3, vr: *const ValueReference, nvr: usize,
                values: *mut Fmi3Boolean) -> Fmi3Status;
            fn fmi3SetClock(instance: Instance3, vr: *const ValueReference, nvr: usize,
                values: *const Fmi3Boolean) -> Fmi3Status;
            fn fmi3GetIntervalDecimal(instance: Instance3, vr: *const ValueReference, nvr: usize, intervals: *mut f64,
                qualifiers: *mut c_int) -> Fmi3Status;
            fn fmi3GetIntervalFraction(instance: Instance3, vr: *const ValueReference, nvr: usize, counters: *mut u64,
                resolutions: *mut u64, qualifiers: *mut c_int) -> Fmi3Status;
            fn fmi3GetShiftDecimal(instance: Instance3, vr: *const ValueReference, nvr: usize,
                shifts: *mut f64) -> Fmi3Status;
            fn fmi3GetShiftFraction(instance: Instance3, vr: *const ValueReference, nvr: usize, counters: *mut u64,
                resolutions: *mut u64) -> Fmi3Status;
            fn fmi3SetIntervalDecimal(instance: Instance3, vr: *const ValueReference, nvr: usize,
                intervals: *const f64) -> Fmi3Status;
            fn fmi3SetIntervalFraction(instance: Instance3, vr: *const ValueReference, nvr: usize, counters: *const u64,
                resolutions: *const u64) -> Fmi3Status;
            fn fmi3SetShiftDecimal(instance: Instance3, vr: *const ValueReference, nvr: usize,
                shifts: *const f64) -> Fmi3Status;
            fn fmi3SetShiftFraction(instance: Instance3, vr: *const ValueReference, nvr: usize, counters: *const u64,
                resolutions: *const u64) -> Fmi3Status;
            fn fmi3GetFloat32(instance: Instance3, vr: *const ValueReference, nvr: usize, values: *mut f32,
                n: usize) -> Fmi3Status;
            fn fmi3SetFloat32(instance: Instance3, vr: *const ValueReference, nvr: usize, values: *const f32,
                n: usize) -> Fmi3Status;
            fn fmi3GetInt8(instance: Instance3, vr: *const ValueReference, nvr: usize, values: *mut i8,
                n: usize) -> Fmi3Status;
            fn fmi3SetInt8(instance: Instance3, vr: *const ValueReference, nvr: usize, values: *const i8,
                n: usize) -> Fmi3Status;
            fn fmi3GetUInt8(instance: Instance3, vr: *const ValueReference, nvr: usize, values: *mut u8,
                n: usize) -> Fmi3Status;
            fn fmi3SetUInt8(instance: Instance3, vr: *const ValueReference, nvr: usize, values: *const u8,
                n: usize) -> Fmi3Status;
            fn fmi3GetInt16(instance: Instance3, vr: *const ValueReference, nvr: usize, values: *mut i16,
                n: usize) -> Fmi3Status;
            fn fmi3SetInt16(instance: Instance3, vr: *const ValueReference, nvr: usize, values: *const i16,
                n: usize) -> Fmi3Status;
            fn fmi3GetUInt16(instance: Instance3, vr: *const ValueReference, nvr: usize, values: *mut u16,
                n: usize) -> Fmi3Status;
            fn fmi3SetUInt16(instance: Instance3, vr: *const ValueReference, nvr: usize, values: *const u16,
                n: usize) -> Fmi3Status;
            fn fmi3GetUInt32(instance: Instance3, vr: *const ValueReference, nvr: usize, values: *mut u32,
                n: usize) -> Fmi3Status;
            fn fmi3SetUInt32(instance: Instance3, vr: *const ValueReference, nvr: usize, values: *const u32,
                n: usize) -> Fmi3Status;
            fn fmi3GetInt64(instance: Instance3, vr: *const ValueReference, nvr: usize, values: *mut i64,
                n: usize) -> Fmi3Status;
            fn fmi3SetInt64(instance: Instance3, vr: *const ValueReference, nvr: usize, values: *const i64,
                n: usize) -> Fmi3Status;
            fn fmi3GetUInt64(instance: Instance3, vr: *const ValueReference, nvr: usize, values: *mut u64,
                n: usize) -> Fmi3Status;
            fn fmi3SetUInt64(instance: Instance3, vr: *const ValueReference, nvr: usize, values: *const u64,
                n: usize) -> Fmi3Status;
            fn fmi3GetString(instance: Instance3, vr: *const ValueReference, nvr: usize, values: *mut *const c_char,
                n: usize) -> Fmi3Status;
            fn fmi3SetString(instance: Instance3, vr: *const ValueReference, nvr: usize, values: *const *const c_char,
                n: usize) -> Fmi3Status;
            }
        }
    };
}

/// One wrapper per entry `fn name(arguments) -> result;` of [`export_fmi!`]'s list:
/// `#[no_mangle] pub unsafe extern "C" fn name(arguments) -> result`, calling
/// `$crate::<standard>::name::<model>(arguments)`. Unmangled unless the calling crate
/// has the feature `rlib-only` (a unit linked as a Rust library beside another one).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi_wrappers {
    ($model:ty, $standard:ident; $(fn $name:ident($($arg:ident: $t:ty),* $(,)?) $(-> $result:ty)?;)*) => {$(
        #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
        pub unsafe extern "C" fn $name($($arg: $t),*) $(-> $result)? {
            unsafe { $crate::$standard::$name::<$model>($($arg),*) }
        }
    )*};
}

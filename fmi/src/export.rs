//! [`export_fmi!`]: the `#[no_mangle] extern "C"` wrappers of one model.
//!
//! The signature list follows the generic functions of [`crate::fmi2`] and
//! [`crate::fmi3`] one for one (an FMU that missed one would fail the export check of
//! `cargo xtask test`, which compares every binary with the standard headers).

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

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                unsafe { $crate::fmi2::fmi2GetTypesPlatform::<$model>() }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2GetVersion() -> *const c_char {
                unsafe { $crate::fmi2::fmi2GetVersion::<$model>() }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2Instantiate(
                instance_name: *const c_char,
                fmu_type: c_int,
                fmu_guid: *const c_char,
                _fmu_resource_location: *const c_char,
                functions: *const CallbackFunctions,
                _visible: Fmi2Boolean,
                logging_on: Fmi2Boolean,
            ) -> Component {
                unsafe {
                    $crate::fmi2::fmi2Instantiate::<$model>(
                        instance_name,
                        fmu_type,
                        fmu_guid,
                        _fmu_resource_location,
                        functions,
                        _visible,
                        logging_on,
                    )
                }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2FreeInstance(c: Component) {
                unsafe { $crate::fmi2::fmi2FreeInstance::<$model>(c) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: Component,
                logging_on: Fmi2Boolean,
                n: usize,
                categories: *const *const c_char,
            ) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2SetDebugLogging::<$model>(c, logging_on, n, categories) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: Component,
                _tolerance_defined: Fmi2Boolean,
                _tolerance: f64,
                start_time: f64,
                _stop_time_defined: Fmi2Boolean,
                _stop_time: f64,
            ) -> Fmi2Status {
                unsafe {
                    $crate::fmi2::fmi2SetupExperiment::<$model>(
                        c,
                        _tolerance_defined,
                        _tolerance,
                        start_time,
                        _stop_time_defined,
                        _stop_time,
                    )
                }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Component) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2EnterInitializationMode::<$model>(c) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Component) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2ExitInitializationMode::<$model>(c) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2Terminate(c: Component) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2Terminate::<$model>(c) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2Reset(c: Component) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2Reset::<$model>(c) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2GetReal(
                c: Component,
                vr: *const ValueReference,
                nvr: usize,
                value: *mut f64,
            ) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2GetReal::<$model>(c, vr, nvr, value) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: Component,
                vr: *const ValueReference,
                nvr: usize,
                value: *mut c_int,
            ) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2GetInteger::<$model>(c, vr, nvr, value) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: Component,
                vr: *const ValueReference,
                nvr: usize,
                value: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2GetBoolean::<$model>(c, vr, nvr, value) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2GetString(
                c: Component,
                _vr: *const ValueReference,
                nvr: usize,
                _value: *mut *const c_char,
            ) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2GetString::<$model>(c, _vr, nvr, _value) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2SetReal(
                c: Component,
                vr: *const ValueReference,
                nvr: usize,
                value: *const f64,
            ) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2SetReal::<$model>(c, vr, nvr, value) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: Component,
                vr: *const ValueReference,
                nvr: usize,
                value: *const c_int,
            ) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2SetInteger::<$model>(c, vr, nvr, value) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: Component,
                vr: *const ValueReference,
                nvr: usize,
                value: *const Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2SetBoolean::<$model>(c, vr, nvr, value) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2SetString(
                c: Component,
                _vr: *const ValueReference,
                nvr: usize,
                _value: *const *const c_char,
            ) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2SetString::<$model>(c, _vr, nvr, _value) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2GetFMUstate(c: Component, state: *mut *mut c_void) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2GetFMUstate::<$model>(c, state) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: Component, state: *mut c_void) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2SetFMUstate::<$model>(c, state) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2FreeFMUstate(c: Component, state: *mut *mut c_void) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2FreeFMUstate::<$model>(c, state) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: Component,
                _state: *mut c_void,
                size: *mut usize,
            ) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2SerializedFMUstateSize::<$model>(c, _state, size) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: Component,
                state: *mut c_void,
                bytes: *mut c_char,
                size: usize,
            ) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2SerializeFMUstate::<$model>(c, state, bytes, size) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: Component,
                bytes: *const c_char,
                size: usize,
                state: *mut *mut c_void,
            ) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2DeSerializeFMUstate::<$model>(c, bytes, size, state) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: Component,
                unknowns: *const ValueReference,
                n_unknowns: usize,
                knowns: *const ValueReference,
                n_knowns: usize,
                dv_known: *const f64,
                dv_unknown: *mut f64,
            ) -> Fmi2Status {
                unsafe {
                    $crate::fmi2::fmi2GetDirectionalDerivative::<$model>(
                        c, unknowns, n_unknowns, knowns, n_knowns, dv_known, dv_unknown,
                    )
                }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2EnterEventMode(c: Component) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2EnterEventMode::<$model>(c) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2NewDiscreteStates(c: Component, info: *mut EventInfo) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2NewDiscreteStates::<$model>(c, info) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: Component) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2EnterContinuousTimeMode::<$model>(c) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
                c: Component,
                _no_set_prior: Fmi2Boolean,
                enter_event_mode: *mut Fmi2Boolean,
                terminate_simulation: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe {
                    $crate::fmi2::fmi2CompletedIntegratorStep::<$model>(
                        c,
                        _no_set_prior,
                        enter_event_mode,
                        terminate_simulation,
                    )
                }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2SetTime(c: Component, time: f64) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2SetTime::<$model>(c, time) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2SetContinuousStates(c: Component, x: *const f64, nx: usize) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2SetContinuousStates::<$model>(c, x, nx) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2GetDerivatives(c: Component, dx: *mut f64, nx: usize) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2GetDerivatives::<$model>(c, dx, nx) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2GetEventIndicators(c: Component, z: *mut f64, ni: usize) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2GetEventIndicators::<$model>(c, z, ni) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2GetContinuousStates(c: Component, x: *mut f64, nx: usize) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2GetContinuousStates::<$model>(c, x, nx) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
                c: Component,
                x: *mut f64,
                nx: usize,
            ) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2GetNominalsOfContinuousStates::<$model>(c, x, nx) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2DoStep(
                c: Component,
                current: f64,
                step: f64,
                _no_set_prior: Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2DoStep::<$model>(c, current, step, _no_set_prior) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2CancelStep(c: Component) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2CancelStep::<$model>(c) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2GetStatus(c: Component, _kind: c_int, _value: *mut c_int) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2GetStatus::<$model>(c, _kind, _value) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealStatus(c: Component, kind: c_int, value: *mut f64) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2GetRealStatus::<$model>(c, kind, value) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: Component,
                _kind: c_int,
                _value: *mut c_int,
            ) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2GetIntegerStatus::<$model>(c, _kind, _value) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: Component,
                kind: c_int,
                value: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2GetBooleanStatus::<$model>(c, kind, value) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: Component,
                _kind: c_int,
                _value: *mut *const c_char,
            ) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2GetStringStatus::<$model>(c, _kind, _value) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: Component,
                _vr: *const ValueReference,
                _nvr: usize,
                _order: *const c_int,
                _value: *const f64,
            ) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2SetRealInputDerivatives::<$model>(c, _vr, _nvr, _order, _value) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: Component,
                _vr: *const ValueReference,
                _nvr: usize,
                _order: *const c_int,
                _value: *mut f64,
            ) -> Fmi2Status {
                unsafe { $crate::fmi2::fmi2GetRealOutputDerivatives::<$model>(c, _vr, _nvr, _order, _value) }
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

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3GetVersion() -> *const c_char {
                unsafe { $crate::fmi3::fmi3GetVersion::<$model>() }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3SetDebugLogging(
                instance: Instance3,
                logging_on: bool,
                n: usize,
                categories: *const *const c_char,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3SetDebugLogging::<$model>(instance, logging_on, n, categories) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(
                instance_name: *const c_char,
                instantiation_token: *const c_char,
                _resource_path: *const c_char,
                _visible: bool,
                logging_on: bool,
                instance_environment: *mut c_void,
                log_message: LogMessageCallback,
            ) -> Instance3 {
                unsafe {
                    $crate::fmi3::fmi3InstantiateModelExchange::<$model>(
                        instance_name,
                        instantiation_token,
                        _resource_path,
                        _visible,
                        logging_on,
                        instance_environment,
                        log_message,
                    )
                }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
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
                unsafe {
                    $crate::fmi3::fmi3InstantiateCoSimulation::<$model>(
                        instance_name,
                        instantiation_token,
                        _resource_path,
                        _visible,
                        logging_on,
                        event_mode_used,
                        _early_return_allowed,
                        _required_intermediate_variables,
                        n_required_intermediate_variables,
                        instance_environment,
                        log_message,
                        _intermediate_update,
                    )
                }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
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
                unsafe {
                    $crate::fmi3::fmi3InstantiateScheduledExecution::<$model>(
                        _instance_name,
                        _instantiation_token,
                        _resource_path,
                        _visible,
                        logging_on,
                        instance_environment,
                        log_message,
                        _clock_update,
                        _lock_preemption,
                        _unlock_preemption,
                    )
                }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3FreeInstance(instance: Instance3) {
                unsafe { $crate::fmi3::fmi3FreeInstance::<$model>(instance) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(
                instance: Instance3,
                _tolerance_defined: bool,
                _tolerance: f64,
                start_time: f64,
                _stop_time_defined: bool,
                _stop_time: f64,
            ) -> Fmi3Status {
                unsafe {
                    $crate::fmi3::fmi3EnterInitializationMode::<$model>(
                        instance,
                        _tolerance_defined,
                        _tolerance,
                        start_time,
                        _stop_time_defined,
                        _stop_time,
                    )
                }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: Instance3) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3ExitInitializationMode::<$model>(instance) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3EnterEventMode(instance: Instance3) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3EnterEventMode::<$model>(instance) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3Terminate(instance: Instance3) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3Terminate::<$model>(instance) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3Reset(instance: Instance3) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3Reset::<$model>(instance) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3GetFloat64(
                instance: Instance3,
                vr: *const ValueReference,
                nvr: usize,
                values: *mut f64,
                n_values: usize,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3GetFloat64::<$model>(instance, vr, nvr, values, n_values) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3GetInt32(
                instance: Instance3,
                vr: *const ValueReference,
                nvr: usize,
                values: *mut i32,
                n_values: usize,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3GetInt32::<$model>(instance, vr, nvr, values, n_values) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3GetBoolean(
                instance: Instance3,
                vr: *const ValueReference,
                nvr: usize,
                values: *mut Fmi3Boolean,
                n_values: usize,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3GetBoolean::<$model>(instance, vr, nvr, values, n_values) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3SetFloat64(
                instance: Instance3,
                vr: *const ValueReference,
                nvr: usize,
                values: *const f64,
                n_values: usize,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3SetFloat64::<$model>(instance, vr, nvr, values, n_values) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3SetInt32(
                instance: Instance3,
                vr: *const ValueReference,
                nvr: usize,
                values: *const i32,
                n_values: usize,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3SetInt32::<$model>(instance, vr, nvr, values, n_values) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3SetBoolean(
                instance: Instance3,
                vr: *const ValueReference,
                nvr: usize,
                values: *const Fmi3Boolean,
                n_values: usize,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3SetBoolean::<$model>(instance, vr, nvr, values, n_values) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
                instance: Instance3,
                vr: ValueReference,
                n: *mut usize,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3GetNumberOfVariableDependencies::<$model>(instance, vr, n) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3GetVariableDependencies(
                instance: Instance3,
                dependent: ValueReference,
                element_indices_of_dependent: *mut usize,
                independents: *mut ValueReference,
                element_indices_of_independents: *mut usize,
                dependency_kinds: *mut c_int,
                n: usize,
            ) -> Fmi3Status {
                unsafe {
                    $crate::fmi3::fmi3GetVariableDependencies::<$model>(
                        instance,
                        dependent,
                        element_indices_of_dependent,
                        independents,
                        element_indices_of_independents,
                        dependency_kinds,
                        n,
                    )
                }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3GetFMUState(instance: Instance3, state: *mut *mut c_void) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3GetFMUState::<$model>(instance, state) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3SetFMUState(instance: Instance3, state: *mut c_void) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3SetFMUState::<$model>(instance, state) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3FreeFMUState(instance: Instance3, state: *mut *mut c_void) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3FreeFMUState::<$model>(instance, state) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
                instance: Instance3,
                _state: *mut c_void,
                size: *mut usize,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3SerializedFMUStateSize::<$model>(instance, _state, size) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3SerializeFMUState(
                instance: Instance3,
                state: *mut c_void,
                bytes: *mut u8,
                size: usize,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3SerializeFMUState::<$model>(instance, state, bytes, size) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(
                instance: Instance3,
                bytes: *const u8,
                size: usize,
                state: *mut *mut c_void,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3DeserializeFMUState::<$model>(instance, bytes, size, state) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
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
                    $crate::fmi3::fmi3GetDirectionalDerivative::<$model>(
                        instance,
                        unknowns,
                        n_unknowns,
                        knowns,
                        n_knowns,
                        seed,
                        n_seed,
                        sensitivity,
                        n_sensitivity,
                    )
                }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3GetAdjointDerivative(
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
                    $crate::fmi3::fmi3GetAdjointDerivative::<$model>(
                        instance,
                        unknowns,
                        n_unknowns,
                        knowns,
                        n_knowns,
                        seed,
                        n_seed,
                        sensitivity,
                        n_sensitivity,
                    )
                }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3ExitConfigurationMode(instance: Instance3) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3ExitConfigurationMode::<$model>(instance) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(instance: Instance3) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3EvaluateDiscreteStates::<$model>(instance) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
                instance: Instance3,
                discrete_states_need_update: *mut bool,
                terminate_simulation: *mut bool,
                nominals_changed: *mut bool,
                values_changed: *mut bool,
                next_event_time_defined: *mut bool,
                next_event_time: *mut f64,
            ) -> Fmi3Status {
                unsafe {
                    $crate::fmi3::fmi3UpdateDiscreteStates::<$model>(
                        instance,
                        discrete_states_need_update,
                        terminate_simulation,
                        nominals_changed,
                        values_changed,
                        next_event_time_defined,
                        next_event_time,
                    )
                }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(instance: Instance3) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3EnterContinuousTimeMode::<$model>(instance) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
                instance: Instance3,
                _no_set_prior: bool,
                enter_event_mode: *mut bool,
                terminate_simulation: *mut bool,
            ) -> Fmi3Status {
                unsafe {
                    $crate::fmi3::fmi3CompletedIntegratorStep::<$model>(
                        instance,
                        _no_set_prior,
                        enter_event_mode,
                        terminate_simulation,
                    )
                }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3SetTime(instance: Instance3, time: f64) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3SetTime::<$model>(instance, time) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3SetContinuousStates(
                instance: Instance3,
                x: *const f64,
                n: usize,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3SetContinuousStates::<$model>(instance, x, n) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
                instance: Instance3,
                dx: *mut f64,
                n: usize,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3GetContinuousStateDerivatives::<$model>(instance, dx, n) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3GetEventIndicators(instance: Instance3, z: *mut f64, n: usize) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3GetEventIndicators::<$model>(instance, z, n) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3GetContinuousStates(instance: Instance3, x: *mut f64, n: usize) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3GetContinuousStates::<$model>(instance, x, n) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
                instance: Instance3,
                x: *mut f64,
                n: usize,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3GetNominalsOfContinuousStates::<$model>(instance, x, n) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(instance: Instance3, n: *mut usize) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3GetNumberOfEventIndicators::<$model>(instance, n) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(instance: Instance3, n: *mut usize) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3GetNumberOfContinuousStates::<$model>(instance, n) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3EnterStepMode(instance: Instance3) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3EnterStepMode::<$model>(instance) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3DoStep(
                instance: Instance3,
                current: f64,
                step: f64,
                _no_set_prior: bool,
                event_handling_needed: *mut bool,
                terminate_simulation: *mut bool,
                early_return: *mut bool,
                last_successful_time: *mut f64,
            ) -> Fmi3Status {
                unsafe {
                    $crate::fmi3::fmi3DoStep::<$model>(
                        instance,
                        current,
                        step,
                        _no_set_prior,
                        event_handling_needed,
                        terminate_simulation,
                        early_return,
                        last_successful_time,
                    )
                }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3ActivateModelPartition(
                instance: Instance3,
                _clock: ValueReference,
                _time: f64,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3ActivateModelPartition::<$model>(instance, _clock, _time) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3EnterConfigurationMode(instance: Instance3) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3EnterConfigurationMode::<$model>(instance) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3GetOutputDerivatives(
                instance: Instance3,
                _vr: *const ValueReference,
                _nvr: usize,
                _orders: *const i32,
                _values: *mut f64,
                _n: usize,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3GetOutputDerivatives::<$model>(instance, _vr, _nvr, _orders, _values, _n) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3GetBinary(
                instance: Instance3,
                _vr: *const ValueReference,
                nvr: usize,
                _sizes: *mut usize,
                _values: *mut *const u8,
                _n: usize,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3GetBinary::<$model>(instance, _vr, nvr, _sizes, _values, _n) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3SetBinary(
                instance: Instance3,
                _vr: *const ValueReference,
                nvr: usize,
                _sizes: *const usize,
                _values: *const *const u8,
                _n: usize,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3SetBinary::<$model>(instance, _vr, nvr, _sizes, _values, _n) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3GetClock(
                instance: Instance3,
                _vr: *const ValueReference,
                nvr: usize,
                _values: *mut Fmi3Boolean,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3GetClock::<$model>(instance, _vr, nvr, _values) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3SetClock(
                instance: Instance3,
                _vr: *const ValueReference,
                nvr: usize,
                _values: *const Fmi3Boolean,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3SetClock::<$model>(instance, _vr, nvr, _values) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3GetIntervalDecimal(
                instance: Instance3,
                _vr: *const ValueReference,
                nvr: usize,
                _intervals: *mut f64,
                _qualifiers: *mut c_int,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3GetIntervalDecimal::<$model>(instance, _vr, nvr, _intervals, _qualifiers) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3GetIntervalFraction(
                instance: Instance3,
                _vr: *const ValueReference,
                nvr: usize,
                _counters: *mut u64,
                _resolutions: *mut u64,
                _qualifiers: *mut c_int,
            ) -> Fmi3Status {
                unsafe {
                    $crate::fmi3::fmi3GetIntervalFraction::<$model>(
                        instance,
                        _vr,
                        nvr,
                        _counters,
                        _resolutions,
                        _qualifiers,
                    )
                }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3GetShiftDecimal(
                instance: Instance3,
                _vr: *const ValueReference,
                nvr: usize,
                _shifts: *mut f64,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3GetShiftDecimal::<$model>(instance, _vr, nvr, _shifts) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3GetShiftFraction(
                instance: Instance3,
                _vr: *const ValueReference,
                nvr: usize,
                _counters: *mut u64,
                _resolutions: *mut u64,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3GetShiftFraction::<$model>(instance, _vr, nvr, _counters, _resolutions) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3SetIntervalDecimal(
                instance: Instance3,
                _vr: *const ValueReference,
                nvr: usize,
                _intervals: *const f64,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3SetIntervalDecimal::<$model>(instance, _vr, nvr, _intervals) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3SetIntervalFraction(
                instance: Instance3,
                _vr: *const ValueReference,
                nvr: usize,
                _counters: *const u64,
                _resolutions: *const u64,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3SetIntervalFraction::<$model>(instance, _vr, nvr, _counters, _resolutions) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3SetShiftDecimal(
                instance: Instance3,
                _vr: *const ValueReference,
                nvr: usize,
                _shifts: *const f64,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3SetShiftDecimal::<$model>(instance, _vr, nvr, _shifts) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3SetShiftFraction(
                instance: Instance3,
                _vr: *const ValueReference,
                nvr: usize,
                _counters: *const u64,
                _resolutions: *const u64,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3SetShiftFraction::<$model>(instance, _vr, nvr, _counters, _resolutions) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3GetFloat32(
                instance: Instance3,
                _vr: *const ValueReference,
                nvr: usize,
                _values: *mut f32,
                _n: usize,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3GetFloat32::<$model>(instance, _vr, nvr, _values, _n) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3SetFloat32(
                instance: Instance3,
                _vr: *const ValueReference,
                nvr: usize,
                _values: *const f32,
                _n: usize,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3SetFloat32::<$model>(instance, _vr, nvr, _values, _n) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3GetInt8(
                instance: Instance3,
                _vr: *const ValueReference,
                nvr: usize,
                _values: *mut i8,
                _n: usize,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3GetInt8::<$model>(instance, _vr, nvr, _values, _n) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3SetInt8(
                instance: Instance3,
                _vr: *const ValueReference,
                nvr: usize,
                _values: *const i8,
                _n: usize,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3SetInt8::<$model>(instance, _vr, nvr, _values, _n) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3GetUInt8(
                instance: Instance3,
                _vr: *const ValueReference,
                nvr: usize,
                _values: *mut u8,
                _n: usize,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3GetUInt8::<$model>(instance, _vr, nvr, _values, _n) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3SetUInt8(
                instance: Instance3,
                _vr: *const ValueReference,
                nvr: usize,
                _values: *const u8,
                _n: usize,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3SetUInt8::<$model>(instance, _vr, nvr, _values, _n) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3GetInt16(
                instance: Instance3,
                _vr: *const ValueReference,
                nvr: usize,
                _values: *mut i16,
                _n: usize,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3GetInt16::<$model>(instance, _vr, nvr, _values, _n) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3SetInt16(
                instance: Instance3,
                _vr: *const ValueReference,
                nvr: usize,
                _values: *const i16,
                _n: usize,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3SetInt16::<$model>(instance, _vr, nvr, _values, _n) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3GetUInt16(
                instance: Instance3,
                _vr: *const ValueReference,
                nvr: usize,
                _values: *mut u16,
                _n: usize,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3GetUInt16::<$model>(instance, _vr, nvr, _values, _n) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3SetUInt16(
                instance: Instance3,
                _vr: *const ValueReference,
                nvr: usize,
                _values: *const u16,
                _n: usize,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3SetUInt16::<$model>(instance, _vr, nvr, _values, _n) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3GetUInt32(
                instance: Instance3,
                _vr: *const ValueReference,
                nvr: usize,
                _values: *mut u32,
                _n: usize,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3GetUInt32::<$model>(instance, _vr, nvr, _values, _n) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3SetUInt32(
                instance: Instance3,
                _vr: *const ValueReference,
                nvr: usize,
                _values: *const u32,
                _n: usize,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3SetUInt32::<$model>(instance, _vr, nvr, _values, _n) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3GetInt64(
                instance: Instance3,
                _vr: *const ValueReference,
                nvr: usize,
                _values: *mut i64,
                _n: usize,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3GetInt64::<$model>(instance, _vr, nvr, _values, _n) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3SetInt64(
                instance: Instance3,
                _vr: *const ValueReference,
                nvr: usize,
                _values: *const i64,
                _n: usize,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3SetInt64::<$model>(instance, _vr, nvr, _values, _n) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3GetUInt64(
                instance: Instance3,
                _vr: *const ValueReference,
                nvr: usize,
                _values: *mut u64,
                _n: usize,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3GetUInt64::<$model>(instance, _vr, nvr, _values, _n) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3SetUInt64(
                instance: Instance3,
                _vr: *const ValueReference,
                nvr: usize,
                _values: *const u64,
                _n: usize,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3SetUInt64::<$model>(instance, _vr, nvr, _values, _n) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3GetString(
                instance: Instance3,
                _vr: *const ValueReference,
                nvr: usize,
                _values: *mut *const c_char,
                _n: usize,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3GetString::<$model>(instance, _vr, nvr, _values, _n) }
            }

            #[cfg_attr(not(feature = "rlib-only"), no_mangle)]
            pub unsafe extern "C" fn fmi3SetString(
                instance: Instance3,
                _vr: *const ValueReference,
                nvr: usize,
                _values: *const *const c_char,
                _n: usize,
            ) -> Fmi3Status {
                unsafe { $crate::fmi3::fmi3SetString::<$model>(instance, _vr, nvr, _values, _n) }
            }
        }
    };
}

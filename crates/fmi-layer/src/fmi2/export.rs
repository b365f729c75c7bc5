//! The [`export_fmi2!`](crate::export_fmi2) macro and the list of exported functions.

/// The names of the FMI 2.0 functions an FMU built with [`export_fmi2!`](crate::export_fmi2)
/// exports: every common function, every Co-Simulation and every Model Exchange function.
pub const EXPORTED_FUNCTIONS: [&str; 44] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
];

/// Expands to the `#[no_mangle] extern "C"` functions of FMI 2.0 (Co-Simulation and Model
/// Exchange) for a model
/// type, each a one-line delegation to [`crate::fmi2::abi`], and checks every signature at compile
/// time against the function typedefs of the standard's headers (`fmi2DoStepTYPE`, ...).
///
/// ```ignore
/// pub struct MyModel { /* ... */ }
/// impl fmi_layer::Model for MyModel { /* ... */ }
/// fmi_layer::export_fmi2!(MyModel);
/// ```
#[macro_export]
macro_rules! export_fmi2 {
    (@fn $ty:ident, $name:ident($($arg:ident : $argty:ty),* $(,)?) -> $ret:ty $body:block) => {
        /// The FMI 2.0 function of the same name.
        ///
        /// # Safety
        /// Called by an FMI importer with arguments as the FMI 2.0 standard prescribes.
        #[no_mangle]
        pub unsafe extern "C" fn $name($($arg: $argty),*) -> $ret {
            // SAFETY: the importer passes arguments as the standard prescribes, which is the
            // contract of the delegate.
            #[allow(unused_unsafe)]
            unsafe { $body }
        }
        const _: fmi2::$ty = Some($name);
    };
    ($model:ty) => {
        const _: () = {
            use $crate::fmi2::abi::sys as fmi2;
            type M = $model;

            $crate::export_fmi2!(@fn fmi2GetTypesPlatformTYPE,
                fmi2GetTypesPlatform() -> *const ::std::ffi::c_char { $crate::fmi2::abi::get_types_platform() });
            $crate::export_fmi2!(@fn fmi2GetVersionTYPE,
                fmi2GetVersion() -> *const ::std::ffi::c_char { $crate::fmi2::abi::get_version() });
            $crate::export_fmi2!(@fn fmi2SetDebugLoggingTYPE,
                fmi2SetDebugLogging(c: fmi2::fmi2Component, on: fmi2::fmi2Boolean, n: usize, cat: *const fmi2::fmi2String) -> fmi2::fmi2Status
                { $crate::fmi2::abi::set_debug_logging::<M>(c, on, n, cat) });
            $crate::export_fmi2!(@fn fmi2InstantiateTYPE,
                fmi2Instantiate(name: fmi2::fmi2String, ty: fmi2::fmi2Type, guid: fmi2::fmi2String, res: fmi2::fmi2String,
                    f: *const fmi2::fmi2CallbackFunctions, visible: fmi2::fmi2Boolean, on: fmi2::fmi2Boolean) -> fmi2::fmi2Component
                { $crate::fmi2::abi::instantiate::<M>(name, ty, guid, res, f, visible, on) });
            $crate::export_fmi2!(@fn fmi2FreeInstanceTYPE,
                fmi2FreeInstance(c: fmi2::fmi2Component) -> () { $crate::fmi2::abi::free_instance::<M>(c) });
            $crate::export_fmi2!(@fn fmi2SetupExperimentTYPE,
                fmi2SetupExperiment(c: fmi2::fmi2Component, td: fmi2::fmi2Boolean, tol: fmi2::fmi2Real, t0: fmi2::fmi2Real,
                    sd: fmi2::fmi2Boolean, t1: fmi2::fmi2Real) -> fmi2::fmi2Status
                { $crate::fmi2::abi::setup_experiment::<M>(c, td, tol, t0, sd, t1) });
            $crate::export_fmi2!(@fn fmi2EnterInitializationModeTYPE,
                fmi2EnterInitializationMode(c: fmi2::fmi2Component) -> fmi2::fmi2Status
                { $crate::fmi2::abi::enter_initialization_mode::<M>(c) });
            $crate::export_fmi2!(@fn fmi2ExitInitializationModeTYPE,
                fmi2ExitInitializationMode(c: fmi2::fmi2Component) -> fmi2::fmi2Status
                { $crate::fmi2::abi::exit_initialization_mode::<M>(c) });
            $crate::export_fmi2!(@fn fmi2TerminateTYPE,
                fmi2Terminate(c: fmi2::fmi2Component) -> fmi2::fmi2Status { $crate::fmi2::abi::terminate::<M>(c) });
            $crate::export_fmi2!(@fn fmi2ResetTYPE,
                fmi2Reset(c: fmi2::fmi2Component) -> fmi2::fmi2Status { $crate::fmi2::abi::reset::<M>(c) });
            $crate::export_fmi2!(@fn fmi2GetRealTYPE,
                fmi2GetReal(c: fmi2::fmi2Component, vr: *const fmi2::fmi2ValueReference, n: usize, v: *mut fmi2::fmi2Real) -> fmi2::fmi2Status
                { $crate::fmi2::abi::get_real::<M>(c, vr, n, v) });
            $crate::export_fmi2!(@fn fmi2GetIntegerTYPE,
                fmi2GetInteger(c: fmi2::fmi2Component, vr: *const fmi2::fmi2ValueReference, n: usize, v: *mut fmi2::fmi2Integer) -> fmi2::fmi2Status
                { $crate::fmi2::abi::get_integer::<M>(c, vr, n, v) });
            $crate::export_fmi2!(@fn fmi2GetBooleanTYPE,
                fmi2GetBoolean(c: fmi2::fmi2Component, vr: *const fmi2::fmi2ValueReference, n: usize, v: *mut fmi2::fmi2Boolean) -> fmi2::fmi2Status
                { $crate::fmi2::abi::get_boolean::<M>(c, vr, n, v) });
            $crate::export_fmi2!(@fn fmi2GetStringTYPE,
                fmi2GetString(c: fmi2::fmi2Component, vr: *const fmi2::fmi2ValueReference, n: usize, v: *mut fmi2::fmi2String) -> fmi2::fmi2Status
                { $crate::fmi2::abi::get_string::<M>(c, vr, n, v) });
            $crate::export_fmi2!(@fn fmi2SetRealTYPE,
                fmi2SetReal(c: fmi2::fmi2Component, vr: *const fmi2::fmi2ValueReference, n: usize, v: *const fmi2::fmi2Real) -> fmi2::fmi2Status
                { $crate::fmi2::abi::set_real::<M>(c, vr, n, v) });
            $crate::export_fmi2!(@fn fmi2SetIntegerTYPE,
                fmi2SetInteger(c: fmi2::fmi2Component, vr: *const fmi2::fmi2ValueReference, n: usize, v: *const fmi2::fmi2Integer) -> fmi2::fmi2Status
                { $crate::fmi2::abi::set_integer::<M>(c, vr, n, v) });
            $crate::export_fmi2!(@fn fmi2SetBooleanTYPE,
                fmi2SetBoolean(c: fmi2::fmi2Component, vr: *const fmi2::fmi2ValueReference, n: usize, v: *const fmi2::fmi2Boolean) -> fmi2::fmi2Status
                { $crate::fmi2::abi::set_boolean::<M>(c, vr, n, v) });
            $crate::export_fmi2!(@fn fmi2SetStringTYPE,
                fmi2SetString(c: fmi2::fmi2Component, vr: *const fmi2::fmi2ValueReference, n: usize, v: *const fmi2::fmi2String) -> fmi2::fmi2Status
                { $crate::fmi2::abi::set_string::<M>(c, vr, n, v) });
            $crate::export_fmi2!(@fn fmi2GetFMUstateTYPE,
                fmi2GetFMUstate(c: fmi2::fmi2Component, s: *mut fmi2::fmi2FMUstate) -> fmi2::fmi2Status
                { $crate::fmi2::abi::get_fmu_state::<M>(c, s) });
            $crate::export_fmi2!(@fn fmi2SetFMUstateTYPE,
                fmi2SetFMUstate(c: fmi2::fmi2Component, s: fmi2::fmi2FMUstate) -> fmi2::fmi2Status
                { $crate::fmi2::abi::set_fmu_state::<M>(c, s) });
            $crate::export_fmi2!(@fn fmi2FreeFMUstateTYPE,
                fmi2FreeFMUstate(c: fmi2::fmi2Component, s: *mut fmi2::fmi2FMUstate) -> fmi2::fmi2Status
                { $crate::fmi2::abi::free_fmu_state::<M>(c, s) });
            $crate::export_fmi2!(@fn fmi2SerializedFMUstateSizeTYPE,
                fmi2SerializedFMUstateSize(c: fmi2::fmi2Component, s: fmi2::fmi2FMUstate, size: *mut usize) -> fmi2::fmi2Status
                { $crate::fmi2::abi::serialized_fmu_state_size::<M>(c, s, size) });
            $crate::export_fmi2!(@fn fmi2SerializeFMUstateTYPE,
                fmi2SerializeFMUstate(c: fmi2::fmi2Component, s: fmi2::fmi2FMUstate, b: *mut fmi2::fmi2Byte, size: usize) -> fmi2::fmi2Status
                { $crate::fmi2::abi::serialize_fmu_state::<M>(c, s, b, size) });
            $crate::export_fmi2!(@fn fmi2DeSerializeFMUstateTYPE,
                fmi2DeSerializeFMUstate(c: fmi2::fmi2Component, b: *const fmi2::fmi2Byte, size: usize, s: *mut fmi2::fmi2FMUstate) -> fmi2::fmi2Status
                { $crate::fmi2::abi::deserialize_fmu_state::<M>(c, b, size, s) });
            $crate::export_fmi2!(@fn fmi2GetDirectionalDerivativeTYPE,
                fmi2GetDirectionalDerivative(c: fmi2::fmi2Component, u: *const fmi2::fmi2ValueReference, nu: usize,
                    k: *const fmi2::fmi2ValueReference, nk: usize, dk: *const fmi2::fmi2Real, du: *mut fmi2::fmi2Real) -> fmi2::fmi2Status
                { $crate::fmi2::abi::get_directional_derivative::<M>(c, u, nu, k, nk, dk, du) });
            $crate::export_fmi2!(@fn fmi2SetRealInputDerivativesTYPE,
                fmi2SetRealInputDerivatives(c: fmi2::fmi2Component, vr: *const fmi2::fmi2ValueReference, n: usize,
                    o: *const fmi2::fmi2Integer, v: *const fmi2::fmi2Real) -> fmi2::fmi2Status
                { $crate::fmi2::abi::set_real_input_derivatives::<M>(c, vr, n, o, v) });
            $crate::export_fmi2!(@fn fmi2GetRealOutputDerivativesTYPE,
                fmi2GetRealOutputDerivatives(c: fmi2::fmi2Component, vr: *const fmi2::fmi2ValueReference, n: usize,
                    o: *const fmi2::fmi2Integer, v: *mut fmi2::fmi2Real) -> fmi2::fmi2Status
                { $crate::fmi2::abi::get_real_output_derivatives::<M>(c, vr, n, o, v) });
            $crate::export_fmi2!(@fn fmi2DoStepTYPE,
                fmi2DoStep(c: fmi2::fmi2Component, t: fmi2::fmi2Real, h: fmi2::fmi2Real, no_prior: fmi2::fmi2Boolean) -> fmi2::fmi2Status
                { $crate::fmi2::abi::do_step::<M>(c, t, h, no_prior) });
            $crate::export_fmi2!(@fn fmi2CancelStepTYPE,
                fmi2CancelStep(c: fmi2::fmi2Component) -> fmi2::fmi2Status { $crate::fmi2::abi::cancel_step::<M>(c) });
            $crate::export_fmi2!(@fn fmi2GetStatusTYPE,
                fmi2GetStatus(c: fmi2::fmi2Component, s: fmi2::fmi2StatusKind, v: *mut fmi2::fmi2Status) -> fmi2::fmi2Status
                { $crate::fmi2::abi::get_status::<M>(c, s, v) });
            $crate::export_fmi2!(@fn fmi2GetRealStatusTYPE,
                fmi2GetRealStatus(c: fmi2::fmi2Component, s: fmi2::fmi2StatusKind, v: *mut fmi2::fmi2Real) -> fmi2::fmi2Status
                { $crate::fmi2::abi::get_real_status::<M>(c, s, v) });
            $crate::export_fmi2!(@fn fmi2GetIntegerStatusTYPE,
                fmi2GetIntegerStatus(c: fmi2::fmi2Component, s: fmi2::fmi2StatusKind, v: *mut fmi2::fmi2Integer) -> fmi2::fmi2Status
                { $crate::fmi2::abi::get_integer_status::<M>(c, s, v) });
            $crate::export_fmi2!(@fn fmi2GetBooleanStatusTYPE,
                fmi2GetBooleanStatus(c: fmi2::fmi2Component, s: fmi2::fmi2StatusKind, v: *mut fmi2::fmi2Boolean) -> fmi2::fmi2Status
                { $crate::fmi2::abi::get_boolean_status::<M>(c, s, v) });
            $crate::export_fmi2!(@fn fmi2GetStringStatusTYPE,
                fmi2GetStringStatus(c: fmi2::fmi2Component, s: fmi2::fmi2StatusKind, v: *mut fmi2::fmi2String) -> fmi2::fmi2Status
                { $crate::fmi2::abi::get_string_status::<M>(c, s, v) });
            $crate::export_fmi2!(@fn fmi2EnterEventModeTYPE,
                fmi2EnterEventMode(c: fmi2::fmi2Component) -> fmi2::fmi2Status { $crate::fmi2::abi::enter_event_mode::<M>(c) });
            $crate::export_fmi2!(@fn fmi2NewDiscreteStatesTYPE,
                fmi2NewDiscreteStates(c: fmi2::fmi2Component, e: *mut fmi2::fmi2EventInfo) -> fmi2::fmi2Status
                { $crate::fmi2::abi::new_discrete_states::<M>(c, e) });
            $crate::export_fmi2!(@fn fmi2EnterContinuousTimeModeTYPE,
                fmi2EnterContinuousTimeMode(c: fmi2::fmi2Component) -> fmi2::fmi2Status
                { $crate::fmi2::abi::enter_continuous_time_mode::<M>(c) });
            $crate::export_fmi2!(@fn fmi2CompletedIntegratorStepTYPE,
                fmi2CompletedIntegratorStep(c: fmi2::fmi2Component, p: fmi2::fmi2Boolean, e: *mut fmi2::fmi2Boolean,
                    t: *mut fmi2::fmi2Boolean) -> fmi2::fmi2Status
                { $crate::fmi2::abi::completed_integrator_step::<M>(c, p, e, t) });
            $crate::export_fmi2!(@fn fmi2SetTimeTYPE,
                fmi2SetTime(c: fmi2::fmi2Component, t: fmi2::fmi2Real) -> fmi2::fmi2Status { $crate::fmi2::abi::set_time::<M>(c, t) });
            $crate::export_fmi2!(@fn fmi2SetContinuousStatesTYPE,
                fmi2SetContinuousStates(c: fmi2::fmi2Component, x: *const fmi2::fmi2Real, n: usize) -> fmi2::fmi2Status
                { $crate::fmi2::abi::set_continuous_states::<M>(c, x, n) });
            $crate::export_fmi2!(@fn fmi2GetDerivativesTYPE,
                fmi2GetDerivatives(c: fmi2::fmi2Component, x: *mut fmi2::fmi2Real, n: usize) -> fmi2::fmi2Status
                { $crate::fmi2::abi::get_derivatives::<M>(c, x, n) });
            $crate::export_fmi2!(@fn fmi2GetEventIndicatorsTYPE,
                fmi2GetEventIndicators(c: fmi2::fmi2Component, x: *mut fmi2::fmi2Real, n: usize) -> fmi2::fmi2Status
                { $crate::fmi2::abi::get_event_indicators::<M>(c, x, n) });
            $crate::export_fmi2!(@fn fmi2GetContinuousStatesTYPE,
                fmi2GetContinuousStates(c: fmi2::fmi2Component, x: *mut fmi2::fmi2Real, n: usize) -> fmi2::fmi2Status
                { $crate::fmi2::abi::get_continuous_states::<M>(c, x, n) });
            $crate::export_fmi2!(@fn fmi2GetNominalsOfContinuousStatesTYPE,
                fmi2GetNominalsOfContinuousStates(c: fmi2::fmi2Component, x: *mut fmi2::fmi2Real, n: usize) -> fmi2::fmi2Status
                { $crate::fmi2::abi::get_nominals_of_continuous_states::<M>(c, x, n) });
        };
    };
}

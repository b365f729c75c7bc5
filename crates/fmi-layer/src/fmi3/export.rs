//! The [`export_fmi3!`](crate::export_fmi3) macro and the list of exported functions.

/// The names of the FMI 3.0 functions an FMU built with [`export_fmi3!`](crate::export_fmi3)
/// exports: every function of the standard's headers (Model Exchange and Co-Simulation work;
/// Scheduled Execution, clocks and types without variables answer with an error or, for an
/// empty call, OK).
pub const EXPORTED_FUNCTIONS: [&str; 75] = [
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3SetFloat32",
    "fmi3GetFloat64",
    "fmi3SetFloat64",
    "fmi3GetInt8",
    "fmi3SetInt8",
    "fmi3GetUInt8",
    "fmi3SetUInt8",
    "fmi3GetInt16",
    "fmi3SetInt16",
    "fmi3GetUInt16",
    "fmi3SetUInt16",
    "fmi3GetInt32",
    "fmi3SetInt32",
    "fmi3GetUInt32",
    "fmi3SetUInt32",
    "fmi3GetInt64",
    "fmi3SetInt64",
    "fmi3GetUInt64",
    "fmi3SetUInt64",
    "fmi3GetBoolean",
    "fmi3SetBoolean",
    "fmi3GetString",
    "fmi3SetString",
    "fmi3GetBinary",
    "fmi3SetBinary",
    "fmi3GetClock",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3ActivateModelPartition",
];

/// Expands to the `#[no_mangle] extern "C"` functions of FMI 3.0 (Model Exchange and
/// Co-Simulation) for a model type, each a one-line delegation to [`crate::fmi3::abi`] (or, where
/// the C signature is the same as FMI 2.0's, to [`crate::fmi2::abi`]), and checks every signature
/// at compile time against the function typedefs of the standard's headers (`fmi3DoStepTYPE`, ...).
///
/// ```ignore
/// fmi_layer::export_fmi3!(MyModel);
/// ```
#[macro_export]
macro_rules! export_fmi3 {
    (@fn $ty:ident, $name:ident($($arg:ident : $argty:ty),* $(,)?) -> $ret:ty $body:block) => {
        /// The FMI 3.0 function of the same name.
        ///
        /// # Safety
        /// Called by an FMI importer with arguments as the FMI 3.0 standard prescribes.
        #[no_mangle]
        pub unsafe extern "C" fn $name($($arg: $argty),*) -> $ret {
            // SAFETY: the importer passes arguments as the standard prescribes, which is the
            // contract of the delegate.
            #[allow(unused_unsafe)]
            unsafe { $body }
        }
        const _: fmi3::$ty = Some($name);
    };
    ($model:ty) => {
        const _: () = {
            use $crate::fmi3::abi::sys as fmi3;
            type M = $model;

            $crate::export_fmi3!(@fn fmi3GetVersionTYPE,
                fmi3GetVersion() -> *const ::std::ffi::c_char
                { $crate::fmi3::abi::get_version() });
            $crate::export_fmi3!(@fn fmi3SetDebugLoggingTYPE,
                fmi3SetDebugLogging(c: fmi3::fmi3Instance, on: fmi3::fmi3Boolean, n: usize, cat: *const fmi3::fmi3String) -> fmi3::fmi3Status
                { $crate::fmi3::abi::set_debug_logging::<M>(c, on, n, cat) });
            $crate::export_fmi3!(@fn fmi3InstantiateModelExchangeTYPE,
                fmi3InstantiateModelExchange(name: fmi3::fmi3String, token: fmi3::fmi3String, res: fmi3::fmi3String, visible: fmi3::fmi3Boolean, on: fmi3::fmi3Boolean, env: fmi3::fmi3InstanceEnvironment, log: fmi3::fmi3LogMessageCallback) -> fmi3::fmi3Instance
                { let _ = visible; $crate::fmi3::abi::instantiate::<M>($crate::state::Interface::Fmi3Me, name, token, res, on, false, env, log) });
            $crate::export_fmi3!(@fn fmi3InstantiateCoSimulationTYPE,
                fmi3InstantiateCoSimulation(name: fmi3::fmi3String, token: fmi3::fmi3String, res: fmi3::fmi3String, visible: fmi3::fmi3Boolean, on: fmi3::fmi3Boolean, event: fmi3::fmi3Boolean, early: fmi3::fmi3Boolean, req: *const fmi3::fmi3ValueReference, nreq: usize, env: fmi3::fmi3InstanceEnvironment, log: fmi3::fmi3LogMessageCallback, update: fmi3::fmi3IntermediateUpdateCallback) -> fmi3::fmi3Instance
                { let _ = (visible, early, req, nreq, update); $crate::fmi3::abi::instantiate::<M>($crate::state::Interface::Fmi3Cs, name, token, res, on, event, env, log) });
            $crate::export_fmi3!(@fn fmi3InstantiateScheduledExecutionTYPE,
                fmi3InstantiateScheduledExecution(name: fmi3::fmi3String, token: fmi3::fmi3String, res: fmi3::fmi3String, visible: fmi3::fmi3Boolean, on: fmi3::fmi3Boolean, env: fmi3::fmi3InstanceEnvironment, log: fmi3::fmi3LogMessageCallback, clock: fmi3::fmi3ClockUpdateCallback, lock: fmi3::fmi3LockPreemptionCallback, unlock: fmi3::fmi3UnlockPreemptionCallback) -> fmi3::fmi3Instance
                { let _ = (name, token, res, visible, on, clock, lock, unlock); $crate::fmi3::abi::instantiate_scheduled_execution(env, log) });
            $crate::export_fmi3!(@fn fmi3FreeInstanceTYPE,
                fmi3FreeInstance(c: fmi3::fmi3Instance) -> ()
                { $crate::fmi2::abi::free_instance::<M>(c) });
            $crate::export_fmi3!(@fn fmi3EnterInitializationModeTYPE,
                fmi3EnterInitializationMode(c: fmi3::fmi3Instance, td: fmi3::fmi3Boolean, tol: fmi3::fmi3Float64, t0: fmi3::fmi3Float64, sd: fmi3::fmi3Boolean, t1: fmi3::fmi3Float64) -> fmi3::fmi3Status
                { $crate::fmi3::abi::enter_initialization_mode::<M>(c, td, tol, t0, sd, t1) });
            $crate::export_fmi3!(@fn fmi3ExitInitializationModeTYPE,
                fmi3ExitInitializationMode(c: fmi3::fmi3Instance) -> fmi3::fmi3Status
                { $crate::fmi3::abi::simple::<M>(c, $crate::state::Func::ExitInitializationMode, $crate::instance::Instance::<M>::exit_initialization_mode) });
            $crate::export_fmi3!(@fn fmi3EnterEventModeTYPE,
                fmi3EnterEventMode(c: fmi3::fmi3Instance) -> fmi3::fmi3Status
                { $crate::fmi3::abi::simple::<M>(c, $crate::state::Func::EnterEventMode, $crate::instance::Instance::<M>::enter_event_mode) });
            $crate::export_fmi3!(@fn fmi3TerminateTYPE,
                fmi3Terminate(c: fmi3::fmi3Instance) -> fmi3::fmi3Status
                { $crate::fmi3::abi::simple::<M>(c, $crate::state::Func::Terminate, $crate::instance::Instance::<M>::terminate) });
            $crate::export_fmi3!(@fn fmi3ResetTYPE,
                fmi3Reset(c: fmi3::fmi3Instance) -> fmi3::fmi3Status
                { $crate::fmi3::abi::simple::<M>(c, $crate::state::Func::Reset, $crate::instance::Instance::<M>::reset) });
            $crate::export_fmi3!(@fn fmi3GetFloat32TYPE,
                fmi3GetFloat32(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, v: *mut fmi3::fmi3Float32, nv: usize) -> fmi3::fmi3Status
                { let _ = (v, nv); $crate::fmi3::abi::absent::<M>(c, vr, nvr, "Float32") });
            $crate::export_fmi3!(@fn fmi3SetFloat32TYPE,
                fmi3SetFloat32(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, v: *const fmi3::fmi3Float32, nv: usize) -> fmi3::fmi3Status
                { let _ = (v, nv); $crate::fmi3::abi::absent::<M>(c, vr, nvr, "Float32") });
            $crate::export_fmi3!(@fn fmi3GetFloat64TYPE,
                fmi3GetFloat64(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, v: *mut fmi3::fmi3Float64, nv: usize) -> fmi3::fmi3Status
                { $crate::fmi3::abi::get_float64::<M>(c, vr, nvr, v, nv) });
            $crate::export_fmi3!(@fn fmi3SetFloat64TYPE,
                fmi3SetFloat64(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, v: *const fmi3::fmi3Float64, nv: usize) -> fmi3::fmi3Status
                { $crate::fmi3::abi::set_float64::<M>(c, vr, nvr, v, nv) });
            $crate::export_fmi3!(@fn fmi3GetInt8TYPE,
                fmi3GetInt8(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, v: *mut fmi3::fmi3Int8, nv: usize) -> fmi3::fmi3Status
                { let _ = (v, nv); $crate::fmi3::abi::absent::<M>(c, vr, nvr, "Int8") });
            $crate::export_fmi3!(@fn fmi3SetInt8TYPE,
                fmi3SetInt8(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, v: *const fmi3::fmi3Int8, nv: usize) -> fmi3::fmi3Status
                { let _ = (v, nv); $crate::fmi3::abi::absent::<M>(c, vr, nvr, "Int8") });
            $crate::export_fmi3!(@fn fmi3GetUInt8TYPE,
                fmi3GetUInt8(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, v: *mut fmi3::fmi3UInt8, nv: usize) -> fmi3::fmi3Status
                { let _ = (v, nv); $crate::fmi3::abi::absent::<M>(c, vr, nvr, "UInt8") });
            $crate::export_fmi3!(@fn fmi3SetUInt8TYPE,
                fmi3SetUInt8(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, v: *const fmi3::fmi3UInt8, nv: usize) -> fmi3::fmi3Status
                { let _ = (v, nv); $crate::fmi3::abi::absent::<M>(c, vr, nvr, "UInt8") });
            $crate::export_fmi3!(@fn fmi3GetInt16TYPE,
                fmi3GetInt16(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, v: *mut fmi3::fmi3Int16, nv: usize) -> fmi3::fmi3Status
                { let _ = (v, nv); $crate::fmi3::abi::absent::<M>(c, vr, nvr, "Int16") });
            $crate::export_fmi3!(@fn fmi3SetInt16TYPE,
                fmi3SetInt16(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, v: *const fmi3::fmi3Int16, nv: usize) -> fmi3::fmi3Status
                { let _ = (v, nv); $crate::fmi3::abi::absent::<M>(c, vr, nvr, "Int16") });
            $crate::export_fmi3!(@fn fmi3GetUInt16TYPE,
                fmi3GetUInt16(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, v: *mut fmi3::fmi3UInt16, nv: usize) -> fmi3::fmi3Status
                { let _ = (v, nv); $crate::fmi3::abi::absent::<M>(c, vr, nvr, "UInt16") });
            $crate::export_fmi3!(@fn fmi3SetUInt16TYPE,
                fmi3SetUInt16(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, v: *const fmi3::fmi3UInt16, nv: usize) -> fmi3::fmi3Status
                { let _ = (v, nv); $crate::fmi3::abi::absent::<M>(c, vr, nvr, "UInt16") });
            $crate::export_fmi3!(@fn fmi3GetInt32TYPE,
                fmi3GetInt32(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, v: *mut fmi3::fmi3Int32, nv: usize) -> fmi3::fmi3Status
                { $crate::fmi3::abi::get_int32::<M>(c, vr, nvr, v, nv) });
            $crate::export_fmi3!(@fn fmi3SetInt32TYPE,
                fmi3SetInt32(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, v: *const fmi3::fmi3Int32, nv: usize) -> fmi3::fmi3Status
                { $crate::fmi3::abi::set_int32::<M>(c, vr, nvr, v, nv) });
            $crate::export_fmi3!(@fn fmi3GetUInt32TYPE,
                fmi3GetUInt32(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, v: *mut fmi3::fmi3UInt32, nv: usize) -> fmi3::fmi3Status
                { let _ = (v, nv); $crate::fmi3::abi::absent::<M>(c, vr, nvr, "UInt32") });
            $crate::export_fmi3!(@fn fmi3SetUInt32TYPE,
                fmi3SetUInt32(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, v: *const fmi3::fmi3UInt32, nv: usize) -> fmi3::fmi3Status
                { let _ = (v, nv); $crate::fmi3::abi::absent::<M>(c, vr, nvr, "UInt32") });
            $crate::export_fmi3!(@fn fmi3GetInt64TYPE,
                fmi3GetInt64(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, v: *mut fmi3::fmi3Int64, nv: usize) -> fmi3::fmi3Status
                { let _ = (v, nv); $crate::fmi3::abi::absent::<M>(c, vr, nvr, "Int64") });
            $crate::export_fmi3!(@fn fmi3SetInt64TYPE,
                fmi3SetInt64(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, v: *const fmi3::fmi3Int64, nv: usize) -> fmi3::fmi3Status
                { let _ = (v, nv); $crate::fmi3::abi::absent::<M>(c, vr, nvr, "Int64") });
            $crate::export_fmi3!(@fn fmi3GetUInt64TYPE,
                fmi3GetUInt64(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, v: *mut fmi3::fmi3UInt64, nv: usize) -> fmi3::fmi3Status
                { let _ = (v, nv); $crate::fmi3::abi::absent::<M>(c, vr, nvr, "UInt64") });
            $crate::export_fmi3!(@fn fmi3SetUInt64TYPE,
                fmi3SetUInt64(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, v: *const fmi3::fmi3UInt64, nv: usize) -> fmi3::fmi3Status
                { let _ = (v, nv); $crate::fmi3::abi::absent::<M>(c, vr, nvr, "UInt64") });
            $crate::export_fmi3!(@fn fmi3GetBooleanTYPE,
                fmi3GetBoolean(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, v: *mut fmi3::fmi3Boolean, nv: usize) -> fmi3::fmi3Status
                { $crate::fmi3::abi::get_boolean::<M>(c, vr, nvr, v, nv) });
            $crate::export_fmi3!(@fn fmi3SetBooleanTYPE,
                fmi3SetBoolean(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, v: *const fmi3::fmi3Boolean, nv: usize) -> fmi3::fmi3Status
                { $crate::fmi3::abi::set_boolean::<M>(c, vr, nvr, v, nv) });
            $crate::export_fmi3!(@fn fmi3GetStringTYPE,
                fmi3GetString(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, v: *mut fmi3::fmi3String, nv: usize) -> fmi3::fmi3Status
                { $crate::fmi3::abi::get_string::<M>(c, vr, nvr, v, nv) });
            $crate::export_fmi3!(@fn fmi3SetStringTYPE,
                fmi3SetString(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, v: *const fmi3::fmi3String, nv: usize) -> fmi3::fmi3Status
                { $crate::fmi3::abi::set_string::<M>(c, vr, nvr, v, nv) });
            $crate::export_fmi3!(@fn fmi3GetBinaryTYPE,
                fmi3GetBinary(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, sizes: *mut usize, v: *mut fmi3::fmi3Binary, nv: usize) -> fmi3::fmi3Status
                { let _ = (sizes, v, nv); $crate::fmi3::abi::absent::<M>(c, vr, nvr, "Binary") });
            $crate::export_fmi3!(@fn fmi3SetBinaryTYPE,
                fmi3SetBinary(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, sizes: *const usize, v: *const fmi3::fmi3Binary, nv: usize) -> fmi3::fmi3Status
                { let _ = (sizes, v, nv); $crate::fmi3::abi::absent::<M>(c, vr, nvr, "Binary") });
            $crate::export_fmi3!(@fn fmi3GetClockTYPE,
                fmi3GetClock(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, v: *mut fmi3::fmi3Clock) -> fmi3::fmi3Status
                { let _ = v; $crate::fmi3::abi::absent::<M>(c, vr, nvr, "Clock") });
            $crate::export_fmi3!(@fn fmi3SetClockTYPE,
                fmi3SetClock(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, v: *const fmi3::fmi3Clock) -> fmi3::fmi3Status
                { let _ = v; $crate::fmi3::abi::absent::<M>(c, vr, nvr, "Clock") });
            $crate::export_fmi3!(@fn fmi3GetNumberOfVariableDependenciesTYPE,
                fmi3GetNumberOfVariableDependencies(c: fmi3::fmi3Instance, vr: fmi3::fmi3ValueReference, n: *mut usize) -> fmi3::fmi3Status
                { $crate::fmi3::abi::get_number_of_variable_dependencies::<M>(c, vr, n) });
            $crate::export_fmi3!(@fn fmi3GetVariableDependenciesTYPE,
                fmi3GetVariableDependencies(c: fmi3::fmi3Instance, vr: fmi3::fmi3ValueReference, ed: *mut usize, ind: *mut fmi3::fmi3ValueReference, ei: *mut usize, k: *mut fmi3::fmi3DependencyKind, n: usize) -> fmi3::fmi3Status
                { $crate::fmi3::abi::get_variable_dependencies::<M>(c, vr, ed, ind, ei, k, n) });
            $crate::export_fmi3!(@fn fmi3GetFMUStateTYPE,
                fmi3GetFMUState(c: fmi3::fmi3Instance, s: *mut fmi3::fmi3FMUState) -> fmi3::fmi3Status
                { $crate::fmi2::abi::get_fmu_state::<M>(c, s) });
            $crate::export_fmi3!(@fn fmi3SetFMUStateTYPE,
                fmi3SetFMUState(c: fmi3::fmi3Instance, s: fmi3::fmi3FMUState) -> fmi3::fmi3Status
                { $crate::fmi2::abi::set_fmu_state::<M>(c, s) });
            $crate::export_fmi3!(@fn fmi3FreeFMUStateTYPE,
                fmi3FreeFMUState(c: fmi3::fmi3Instance, s: *mut fmi3::fmi3FMUState) -> fmi3::fmi3Status
                { $crate::fmi2::abi::free_fmu_state::<M>(c, s) });
            $crate::export_fmi3!(@fn fmi3SerializedFMUStateSizeTYPE,
                fmi3SerializedFMUStateSize(c: fmi3::fmi3Instance, s: fmi3::fmi3FMUState, size: *mut usize) -> fmi3::fmi3Status
                { $crate::fmi2::abi::serialized_fmu_state_size::<M>(c, s, size) });
            $crate::export_fmi3!(@fn fmi3SerializeFMUStateTYPE,
                fmi3SerializeFMUState(c: fmi3::fmi3Instance, s: fmi3::fmi3FMUState, b: *mut fmi3::fmi3Byte, size: usize) -> fmi3::fmi3Status
                { $crate::fmi3::abi::serialize_fmu_state::<M>(c, s, b, size) });
            $crate::export_fmi3!(@fn fmi3DeserializeFMUStateTYPE,
                fmi3DeserializeFMUState(c: fmi3::fmi3Instance, b: *const fmi3::fmi3Byte, size: usize, s: *mut fmi3::fmi3FMUState) -> fmi3::fmi3Status
                { $crate::fmi3::abi::deserialize_fmu_state::<M>(c, b, size, s) });
            $crate::export_fmi3!(@fn fmi3GetDirectionalDerivativeTYPE,
                fmi3GetDirectionalDerivative(c: fmi3::fmi3Instance, u: *const fmi3::fmi3ValueReference, nu: usize, k: *const fmi3::fmi3ValueReference, nk: usize, seed: *const fmi3::fmi3Float64, ns: usize, sens: *mut fmi3::fmi3Float64, nsens: usize) -> fmi3::fmi3Status
                { $crate::fmi3::abi::partial_derivatives::<M>(c, false, u, nu, k, nk, seed, ns, sens, nsens) });
            $crate::export_fmi3!(@fn fmi3GetAdjointDerivativeTYPE,
                fmi3GetAdjointDerivative(c: fmi3::fmi3Instance, u: *const fmi3::fmi3ValueReference, nu: usize, k: *const fmi3::fmi3ValueReference, nk: usize, seed: *const fmi3::fmi3Float64, ns: usize, sens: *mut fmi3::fmi3Float64, nsens: usize) -> fmi3::fmi3Status
                { $crate::fmi3::abi::partial_derivatives::<M>(c, true, u, nu, k, nk, seed, ns, sens, nsens) });
            $crate::export_fmi3!(@fn fmi3EnterConfigurationModeTYPE,
                fmi3EnterConfigurationMode(c: fmi3::fmi3Instance) -> fmi3::fmi3Status
                { $crate::fmi3::abi::enter_configuration_mode::<M>(c) });
            $crate::export_fmi3!(@fn fmi3ExitConfigurationModeTYPE,
                fmi3ExitConfigurationMode(c: fmi3::fmi3Instance) -> fmi3::fmi3Status
                { $crate::fmi3::abi::simple::<M>(c, $crate::state::Func::ExitConfigurationMode, |_| Ok(())) });
            $crate::export_fmi3!(@fn fmi3GetIntervalDecimalTYPE,
                fmi3GetIntervalDecimal(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, i: *mut fmi3::fmi3Float64, q: *mut fmi3::fmi3IntervalQualifier) -> fmi3::fmi3Status
                { let _ = (i, q); $crate::fmi3::abi::absent::<M>(c, vr, nvr, "Clock") });
            $crate::export_fmi3!(@fn fmi3GetIntervalFractionTYPE,
                fmi3GetIntervalFraction(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, ct: *mut fmi3::fmi3UInt64, r: *mut fmi3::fmi3UInt64, q: *mut fmi3::fmi3IntervalQualifier) -> fmi3::fmi3Status
                { let _ = (ct, r, q); $crate::fmi3::abi::absent::<M>(c, vr, nvr, "Clock") });
            $crate::export_fmi3!(@fn fmi3GetShiftDecimalTYPE,
                fmi3GetShiftDecimal(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, s: *mut fmi3::fmi3Float64) -> fmi3::fmi3Status
                { let _ = s; $crate::fmi3::abi::absent::<M>(c, vr, nvr, "Clock") });
            $crate::export_fmi3!(@fn fmi3GetShiftFractionTYPE,
                fmi3GetShiftFraction(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, ct: *mut fmi3::fmi3UInt64, r: *mut fmi3::fmi3UInt64) -> fmi3::fmi3Status
                { let _ = (ct, r); $crate::fmi3::abi::absent::<M>(c, vr, nvr, "Clock") });
            $crate::export_fmi3!(@fn fmi3SetIntervalDecimalTYPE,
                fmi3SetIntervalDecimal(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, i: *const fmi3::fmi3Float64) -> fmi3::fmi3Status
                { let _ = i; $crate::fmi3::abi::absent::<M>(c, vr, nvr, "Clock") });
            $crate::export_fmi3!(@fn fmi3SetIntervalFractionTYPE,
                fmi3SetIntervalFraction(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, ct: *const fmi3::fmi3UInt64, r: *const fmi3::fmi3UInt64) -> fmi3::fmi3Status
                { let _ = (ct, r); $crate::fmi3::abi::absent::<M>(c, vr, nvr, "Clock") });
            $crate::export_fmi3!(@fn fmi3SetShiftDecimalTYPE,
                fmi3SetShiftDecimal(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, s: *const fmi3::fmi3Float64) -> fmi3::fmi3Status
                { let _ = s; $crate::fmi3::abi::absent::<M>(c, vr, nvr, "Clock") });
            $crate::export_fmi3!(@fn fmi3SetShiftFractionTYPE,
                fmi3SetShiftFraction(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, ct: *const fmi3::fmi3UInt64, r: *const fmi3::fmi3UInt64) -> fmi3::fmi3Status
                { let _ = (ct, r); $crate::fmi3::abi::absent::<M>(c, vr, nvr, "Clock") });
            $crate::export_fmi3!(@fn fmi3EvaluateDiscreteStatesTYPE,
                fmi3EvaluateDiscreteStates(c: fmi3::fmi3Instance) -> fmi3::fmi3Status
                { $crate::fmi3::abi::simple::<M>(c, $crate::state::Func::EvaluateDiscreteStates, |_| Ok(())) });
            $crate::export_fmi3!(@fn fmi3UpdateDiscreteStatesTYPE,
                fmi3UpdateDiscreteStates(c: fmi3::fmi3Instance, a: *mut fmi3::fmi3Boolean, b: *mut fmi3::fmi3Boolean, d: *mut fmi3::fmi3Boolean, e: *mut fmi3::fmi3Boolean, g: *mut fmi3::fmi3Boolean, t: *mut fmi3::fmi3Float64) -> fmi3::fmi3Status
                { $crate::fmi3::abi::update_discrete_states::<M>(c, a, b, d, e, g, t) });
            $crate::export_fmi3!(@fn fmi3EnterContinuousTimeModeTYPE,
                fmi3EnterContinuousTimeMode(c: fmi3::fmi3Instance) -> fmi3::fmi3Status
                { $crate::fmi3::abi::simple::<M>(c, $crate::state::Func::EnterContinuousTimeMode, $crate::instance::Instance::<M>::enter_continuous_time_mode) });
            $crate::export_fmi3!(@fn fmi3CompletedIntegratorStepTYPE,
                fmi3CompletedIntegratorStep(c: fmi3::fmi3Instance, p: fmi3::fmi3Boolean, e: *mut fmi3::fmi3Boolean, t: *mut fmi3::fmi3Boolean) -> fmi3::fmi3Status
                { $crate::fmi3::abi::completed_integrator_step::<M>(c, p, e, t) });
            $crate::export_fmi3!(@fn fmi3SetTimeTYPE,
                fmi3SetTime(c: fmi3::fmi3Instance, t: fmi3::fmi3Float64) -> fmi3::fmi3Status
                { $crate::fmi2::abi::set_time::<M>(c, t) });
            $crate::export_fmi3!(@fn fmi3SetContinuousStatesTYPE,
                fmi3SetContinuousStates(c: fmi3::fmi3Instance, x: *const fmi3::fmi3Float64, n: usize) -> fmi3::fmi3Status
                { $crate::fmi2::abi::set_continuous_states::<M>(c, x, n) });
            $crate::export_fmi3!(@fn fmi3GetContinuousStateDerivativesTYPE,
                fmi3GetContinuousStateDerivatives(c: fmi3::fmi3Instance, x: *mut fmi3::fmi3Float64, n: usize) -> fmi3::fmi3Status
                { $crate::fmi2::abi::get_derivatives::<M>(c, x, n) });
            $crate::export_fmi3!(@fn fmi3GetEventIndicatorsTYPE,
                fmi3GetEventIndicators(c: fmi3::fmi3Instance, x: *mut fmi3::fmi3Float64, n: usize) -> fmi3::fmi3Status
                { $crate::fmi2::abi::get_event_indicators::<M>(c, x, n) });
            $crate::export_fmi3!(@fn fmi3GetContinuousStatesTYPE,
                fmi3GetContinuousStates(c: fmi3::fmi3Instance, x: *mut fmi3::fmi3Float64, n: usize) -> fmi3::fmi3Status
                { $crate::fmi2::abi::get_continuous_states::<M>(c, x, n) });
            $crate::export_fmi3!(@fn fmi3GetNominalsOfContinuousStatesTYPE,
                fmi3GetNominalsOfContinuousStates(c: fmi3::fmi3Instance, x: *mut fmi3::fmi3Float64, n: usize) -> fmi3::fmi3Status
                { $crate::fmi2::abi::get_nominals_of_continuous_states::<M>(c, x, n) });
            $crate::export_fmi3!(@fn fmi3GetNumberOfEventIndicatorsTYPE,
                fmi3GetNumberOfEventIndicators(c: fmi3::fmi3Instance, n: *mut usize) -> fmi3::fmi3Status
                { $crate::fmi3::abi::get_number::<M>(c, $crate::state::Func::GetNumberOfEventIndicators, n) });
            $crate::export_fmi3!(@fn fmi3GetNumberOfContinuousStatesTYPE,
                fmi3GetNumberOfContinuousStates(c: fmi3::fmi3Instance, n: *mut usize) -> fmi3::fmi3Status
                { $crate::fmi3::abi::get_number::<M>(c, $crate::state::Func::GetNumberOfContinuousStates, n) });
            $crate::export_fmi3!(@fn fmi3EnterStepModeTYPE,
                fmi3EnterStepMode(c: fmi3::fmi3Instance) -> fmi3::fmi3Status
                { $crate::fmi3::abi::simple::<M>(c, $crate::state::Func::EnterStepMode, $crate::instance::Instance::<M>::enter_step_mode) });
            $crate::export_fmi3!(@fn fmi3GetOutputDerivativesTYPE,
                fmi3GetOutputDerivatives(c: fmi3::fmi3Instance, vr: *const fmi3::fmi3ValueReference, nvr: usize, o: *const fmi3::fmi3Int32, v: *mut fmi3::fmi3Float64, nv: usize) -> fmi3::fmi3Status
                { $crate::fmi3::abi::get_output_derivatives::<M>(c, vr, nvr, o, v, nv) });
            $crate::export_fmi3!(@fn fmi3DoStepTYPE,
                fmi3DoStep(c: fmi3::fmi3Instance, t: fmi3::fmi3Float64, h: fmi3::fmi3Float64, p: fmi3::fmi3Boolean, e: *mut fmi3::fmi3Boolean, term: *mut fmi3::fmi3Boolean, early: *mut fmi3::fmi3Boolean, last: *mut fmi3::fmi3Float64) -> fmi3::fmi3Status
                { $crate::fmi3::abi::do_step::<M>(c, t, h, p, e, term, early, last) });
            $crate::export_fmi3!(@fn fmi3ActivateModelPartitionTYPE,
                fmi3ActivateModelPartition(c: fmi3::fmi3Instance, clock: fmi3::fmi3ValueReference, t: fmi3::fmi3Float64) -> fmi3::fmi3Status
                { let _ = (clock, t); $crate::fmi3::abi::unsupported::<M>(c, "fmi3ActivateModelPartition") });
        };
    };
}

//! The C ABI: generic functions behind the `extern "C"` exports of [`crate::export_fmi2!`].
//!
//! Every function here takes the raw arguments of its FMI 2.0 namesake, checks them and calls
//! the safe [`Instance`] method. The boundary concerns are each written once:
//! - [`guard`]: `catch_unwind`; a panic becomes `fmi2Error` (the instance goes to state
//!   `Error`) with a log message, or NULL from `fmi2Instantiate`;
//! - [`with_instance`]: NULL component check, state mask check, status and log of the error;
//! - [`slice()`], [`slice_mut`], [`out_ref`], [`c_str`]: pointer checks, where a NULL array is
//!   accepted only for length 0.
//!
//! This module is the only place with `unsafe` code.

use std::ffi::{c_char, c_void, CString};

pub use fmi_sys::fmi2 as sys;
use sys::{
    fmi2Boolean, fmi2Byte, fmi2CallbackFunctions, fmi2CallbackLogger, fmi2Component, fmi2FMUstate,
    fmi2Integer, fmi2Real, fmi2Status, fmi2StatusKind, fmi2String, fmi2Type, fmi2ValueReference,
};

use crate::boundary::{self, c_str, guard, out_ref, slice, slice_mut, Environment};
use crate::guid::guid;
use crate::instance::{Instance, LogSink, Snapshot};
use crate::logging::{escape, Category};
use crate::state::{Func, Interface};
use crate::status::{FmiError, FmiResult, Status, StatusKind};
use crate::Model;

/// The `fmi2Status` value of a [`Status`].
pub fn c_status(s: Status) -> fmi2Status {
    match s {
        Status::Ok => sys::fmi2Status_fmi2OK,
        Status::Warning => sys::fmi2Status_fmi2Warning,
        Status::Discard => sys::fmi2Status_fmi2Discard,
        Status::Error => sys::fmi2Status_fmi2Error,
        Status::Fatal => sys::fmi2Status_fmi2Fatal,
    }
}

/// The boundary of every function that acts on an instance ([`boundary::with_instance`]),
/// returning the `fmi2Status`.
///
/// # Safety
/// As for [`boundary::with_instance`].
pub unsafe fn with_instance<M: Model>(
    c: fmi2Component,
    func: Func,
    body: impl FnOnce(&mut Instance<M>) -> FmiResult,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    c_status(unsafe { boundary::with_instance(c, func, body) })
}

/// A [`LogSink`] that calls the importer's logger with its `componentEnvironment`, the instance
/// name and a non-NULL category; a NULL logger makes every message a no-op.
fn importer_sink(logger: fmi2CallbackLogger, env: *mut c_void, instance_name: CString) -> LogSink {
    let env = Environment(env);
    Box::new(move |status: Status, category: Category, message: &str| {
        let Some(log) = logger else { return };
        let msg = CString::new(escape(message)).unwrap_or_default();
        let cat = CString::new(category.name()).unwrap_or_default();
        // SAFETY: `log` is the importer's non-NULL logger; all strings are NUL-terminated and
        // outlive the call; the message has no printf conversions left (`%` is escaped), so the
        // variadic part is empty.
        unsafe {
            log(
                env.get(),
                instance_name.as_ptr(),
                c_status(status),
                cat.as_ptr(),
                msg.as_ptr(),
            )
        }
    })
}

/// `fmi2GetTypesPlatform`: `"default"`.
pub fn get_types_platform() -> *const c_char {
    sys::fmi2TypesPlatform.as_ptr().cast()
}

/// `fmi2GetVersion`: `"2.0"`.
pub fn get_version() -> *const c_char {
    sys::fmi2Version.as_ptr().cast()
}

/// `fmi2Instantiate`: NULL (with a log message when a logger is given) unless `fmu_type` is
/// `fmi2CoSimulation`, `guid` equals [`guid::<M>()`] and `instance_name` is a string.
/// `allocateMemory` and `freeMemory` are never used and may be NULL.
///
/// # Safety
/// `functions` is NULL or points to a valid `fmi2CallbackFunctions`; the string arguments are
/// NULL or NUL-terminated.
pub unsafe fn instantiate<M: Model>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    // SAFETY: `functions` is NULL or valid (contract).
    let Some(functions) = (unsafe { functions.as_ref() }) else {
        return std::ptr::null_mut();
    };
    let (logger, env) = (functions.logger, functions.componentEnvironment);
    // SAFETY: NULL or NUL-terminated (contract).
    let name = unsafe { c_str(instance_name, "instanceName") };
    let display_name = *name.as_ref().unwrap_or(&"");
    let sink = || importer_sink(logger, env, CString::new(display_name).unwrap_or_default());
    let fail = |msg: &str| -> fmi2Component {
        let log = sink();
        let _ = guard(|| {
            log(
                Status::Error,
                Category::Error,
                &format!("fmi2Instantiate: {msg}"),
            )
        });
        std::ptr::null_mut()
    };
    if let Err(e) = &name {
        return fail(&e.message);
    }
    let iface = match fmu_type {
        sys::fmi2Type_fmi2CoSimulation => Interface::Fmi2Cs,
        sys::fmi2Type_fmi2ModelExchange if !M::info().model_exchange => {
            return fail(
                "fmuType = fmi2ModelExchange: this FMU implements Co-Simulation only (it has a sampled part that needs time events)",
            )
        }
        sys::fmi2Type_fmi2ModelExchange => Interface::Fmi2Me,
        other => {
            return fail(&format!(
                "fmuType = {other} is neither fmi2ModelExchange ({}) nor fmi2CoSimulation ({})",
                sys::fmi2Type_fmi2ModelExchange,
                sys::fmi2Type_fmi2CoSimulation
            ))
        }
    };
    // SAFETY: NULL or NUL-terminated (contract).
    let their_guid = match unsafe { c_str(fmu_guid, "fmuGUID") } {
        Ok(g) => g,
        Err(e) => return fail(&e.message),
    };
    // SAFETY: NULL or NUL-terminated (contract). A location that is no string names no
    // resources; it does not fail the instantiation.
    let resources = unsafe { c_str(resource_location, "fmuResourceLocation") }
        .ok()
        .map(str::to_owned);
    let built = guard(|| {
        let ours = guid::<M>();
        if their_guid != ours {
            return Err(format!(
                "GUID mismatch: the importer passed {their_guid}, this binary has {ours} (modelDescription.xml and binary do not belong together)"
            ));
        }
        let mut inst = Instance::<M>::for_interface(iface, sink(), logging_on != 0);
        inst.set_resources(
            resources
                .as_deref()
                .and_then(crate::resources::fmi2_resource_dir),
        );
        inst.log_call(|| {
            format!(
                "fmi2Instantiate: instance created, resources {}",
                inst.resources()
                    .map(|d| d.display().to_string())
                    .unwrap_or_else(|| "not named (no local fmuResourceLocation)".into())
            )
        });
        Ok(Box::new(inst))
    });
    match built {
        Ok(Ok(b)) => Box::into_raw(b).cast(),
        Ok(Err(msg)) => fail(&msg),
        Err(panic) => fail(&format!("internal error (panic): {panic}")),
    }
}

/// `fmi2FreeInstance`: drops the instance and its FMU states; NULL is ignored.
///
/// # Safety
/// As for [`with_instance`]; `c` is not used afterwards.
pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    // SAFETY: `c` is the pointer leaked by `instantiate::<M>` (contract), freed exactly once here.
    let b = unsafe { Box::from_raw(c.cast::<Instance<M>>()) };
    b.log_call(|| "fmi2FreeInstance".to_string());
    let _ = guard(move || drop(b));
}

/// `fmi2SetDebugLogging`.
///
/// # Safety
/// As for [`with_instance`]; `categories` points to `n` C strings when `n > 0`.
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::SetDebugLogging, |inst| {
            let ptrs = slice(categories, n, "categories")?;
            let names = ptrs
                .iter()
                .map(|&p| c_str(p, "category"))
                .collect::<FmiResult<Vec<_>>>()?;
            inst.set_debug_logging(logging_on != 0, &names)
        })
    }
}

/// `fmi2SetupExperiment`.
///
/// # Safety
/// As for [`with_instance`].
pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::SetupExperiment, |inst| {
            inst.setup_experiment(
                (tolerance_defined != 0).then_some(tolerance),
                start_time,
                (stop_time_defined != 0).then_some(stop_time),
            )
        })
    }
}

/// A function of the form `fn(c) -> fmi2Status` delegating to one instance method.
macro_rules! simple {
    ($(#[$doc:meta])* $name:ident, $func:ident, $method:ident) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// As for [`with_instance`].
        pub unsafe fn $name<M: Model>(c: fmi2Component) -> fmi2Status {
            // SAFETY: contract of this function.
            unsafe { with_instance::<M>(c, Func::$func, |inst| inst.$method()) }
        }
    };
}

simple!(
    /// `fmi2EnterInitializationMode`.
    enter_initialization_mode, EnterInitializationMode, enter_initialization_mode
);
simple!(
    /// `fmi2ExitInitializationMode`.
    exit_initialization_mode, ExitInitializationMode, exit_initialization_mode
);
simple!(
    /// `fmi2Terminate`.
    terminate, Terminate, terminate
);
simple!(
    /// `fmi2Reset`.
    reset, Reset, reset
);

/// `fmi2CancelStep`: steps are synchronous, so there is never a step to cancel (`fmi2Error`).
///
/// # Safety
/// As for [`with_instance`].
pub unsafe fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: contract of this function.
    unsafe { with_instance::<M>(c, Func::CancelStep, |_| Ok(())) }
}

/// A getter `fn(c, vr, nvr, value)` delegating to one instance method.
macro_rules! getter {
    ($(#[$doc:meta])* $name:ident, $func:ident, $method:ident, $t:ty) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// As for [`with_instance`]; `vr` and `value` point to `nvr` elements when `nvr > 0`.
        pub unsafe fn $name<M: Model>(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *mut $t,
        ) -> fmi2Status {
            // SAFETY: contract of this function.
            unsafe {
                with_instance::<M>(c, Func::$func, |inst| {
                    let vrs = slice(vr, nvr, "vr")?;
                    let out = slice_mut(value, nvr, "value")?;
                    inst.$method(vrs, out)
                })
            }
        }
    };
}

/// A setter `fn(c, vr, nvr, value)` delegating to one instance method.
macro_rules! setter {
    ($(#[$doc:meta])* $name:ident, $func:ident, $method:ident, $t:ty) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// As for [`with_instance`]; `vr` and `value` point to `nvr` elements when `nvr > 0`.
        pub unsafe fn $name<M: Model>(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *const $t,
        ) -> fmi2Status {
            // SAFETY: contract of this function.
            unsafe {
                with_instance::<M>(c, Func::$func, |inst| {
                    let vrs = slice(vr, nvr, "vr")?;
                    let vals = slice(value, nvr, "value")?;
                    inst.$method(vrs, vals)
                })
            }
        }
    };
}

getter!(
    /// `fmi2GetReal`.
    get_real, GetReal, get_real, fmi2Real
);
getter!(
    /// `fmi2GetInteger`.
    get_integer, GetInteger, get_integer, fmi2Integer
);
getter!(
    /// `fmi2GetBoolean`.
    get_boolean, GetBoolean, get_boolean, fmi2Boolean
);
setter!(
    /// `fmi2SetReal`.
    set_real, SetReal, set_real, fmi2Real
);
setter!(
    /// `fmi2SetInteger`.
    set_integer, SetInteger, set_integer, fmi2Integer
);
setter!(
    /// `fmi2SetBoolean`: nonzero is true.
    set_boolean, SetBoolean, set_boolean, fmi2Boolean
);

/// `fmi2GetString`: pointers to NUL-terminated UTF-8 strings the instance owns (valid at
/// least until the next call of the instance, see [`Instance::get_string`]).
///
/// # Safety
/// As for [`with_instance`]; `vr` and `value` point to `nvr` elements when `nvr > 0`.
pub unsafe fn get_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::GetString, |inst| {
            let vrs = slice(vr, nvr, "vr")?;
            let out = slice_mut(value, nvr, "value")?;
            inst.get_string(vrs, out)
        })
    }
}

/// The bytes of each C string of `ptrs` (without the NUL), `None` for a NULL pointer. Each is
/// read up to its NUL or, when none comes within `STRING_MAX_BYTES + 1` bytes, that far: a
/// value too long is refused by [`Instance::set_string`] by its length, and an unterminated
/// buffer is not read past the limit.
///
/// # Safety
/// Every non-NULL pointer points to a NUL-terminated string, or to at least
/// `STRING_MAX_BYTES + 1` readable bytes.
pub(crate) unsafe fn c_strings<'a>(ptrs: &[*const c_char]) -> Vec<Option<&'a [u8]>> {
    const LIMIT: usize = crate::table::STRING_MAX_BYTES + 1;
    ptrs.iter()
        .map(|&p| {
            if p.is_null() {
                return None;
            }
            let mut n = 0;
            // SAFETY: the string is NUL-terminated or has LIMIT readable bytes (contract);
            // reading stops at the first NUL or at LIMIT.
            while n < LIMIT && unsafe { *p.add(n) } != 0 {
                n += 1;
            }
            // SAFETY: the `n` bytes just read are initialized and live for the call.
            Some(unsafe { std::slice::from_raw_parts(p.cast::<u8>(), n) })
        })
        .collect()
}

/// `fmi2SetString`: each value is copied; NULL elements, invalid UTF-8 and values longer than
/// [`crate::table::STRING_MAX_BYTES`] bytes are refused, and then nothing is set.
///
/// # Safety
/// As for [`with_instance`]; `vr` and `value` point to `nvr` elements when `nvr > 0`; each
/// `value[i]` is NULL or a NUL-terminated string.
pub unsafe fn set_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::SetString, |inst| {
            let vrs = slice(vr, nvr, "vr")?;
            let ptrs = slice(value, nvr, "value")?;
            inst.set_string(vrs, &c_strings(ptrs))
        })
    }
}

/// `fmi2GetFMUstate`: a NULL `*state` gets a new snapshot; a `*state` of this instance is
/// overwritten with the current state; any other pointer is rejected.
///
/// # Safety
/// As for [`with_instance`]; `state` points to a writable `fmi2FMUstate`.
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::GetFMUstate, |inst| {
            let out = out_ref(state, "FMUstate")?;
            let snapshot = inst.snapshot();
            if out.is_null() {
                *out = inst.register(snapshot).cast();
                Ok(())
            } else {
                inst.overwrite(*out as usize, snapshot)
            }
        })
    }
}

/// `fmi2SetFMUstate`: only pointers from this instance's registry are accepted; they are
/// compared by address, never dereferenced otherwise.
///
/// # Safety
/// As for [`with_instance`].
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::SetFMUstate, |inst| {
            if state.is_null() {
                return Err(FmiError::error("FMUstate is NULL"));
            }
            inst.restore(state as usize)
        })
    }
}

/// `fmi2FreeFMUstate`: frees a state of this instance and sets `*state` to NULL; a NULL
/// `*state` is a no-op.
///
/// # Safety
/// As for [`with_instance`]; `state` points to a writable `fmi2FMUstate`.
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::FreeFMUstate, |inst| {
            let s = out_ref(state, "FMUstate")?;
            if s.is_null() {
                return Ok(());
            }
            inst.free_snapshot(*s as usize)?;
            *s = std::ptr::null_mut();
            Ok(())
        })
    }
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// As for [`with_instance`]; `size` points to a writable `size_t`.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::SerializedFMUstateSize, |inst| {
            let out = out_ref(size, "size")?;
            *out = inst.serialize_snapshot(state as usize)?.len();
            Ok(())
        })
    }
}

/// `fmi2SerializeFMUstate`: `size` must be the value of `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// As for [`with_instance`]; `bytes` points to `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::SerializeFMUstate, |inst| {
            let data = inst.serialize_snapshot(state as usize)?;
            if size != data.len() {
                return Err(FmiError::error(format!(
                    "size = {size} but the serialized FMU state has {} bytes (fmi2SerializedFMUstateSize)",
                    data.len()
                )));
            }
            slice_mut(bytes.cast::<u8>(), size, "serializedState")?.copy_from_slice(&data);
            Ok(())
        })
    }
}

/// `fmi2DeSerializeFMUstate`: a NULL `*state` gets a new snapshot, a state of this instance is
/// overwritten; malformed bytes are rejected with a message.
///
/// # Safety
/// As for [`with_instance`]; `bytes` points to `size` bytes; `state` to a writable
/// `fmi2FMUstate`.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::DeSerializeFMUstate, |inst| {
            let data = slice(bytes.cast::<u8>(), size, "serializedState")?;
            let out = out_ref(state, "FMUstate")?;
            let snapshot: Snapshot<M> = inst.deserialize_snapshot(data)?;
            if out.is_null() {
                *out = inst.register(snapshot).cast();
                Ok(())
            } else {
                inst.overwrite(*out as usize, snapshot)
            }
        })
    }
}

/// `fmi2GetDirectionalDerivative`: exact partial derivatives where the model provides them
/// (`providesDirectionalDerivative`), of outputs (and, in Model Exchange, state derivatives)
/// with respect to inputs (and, in Model Exchange, states).
///
/// # Safety
/// As for [`with_instance`]; `unknown`/`dv_unknown` point to `n_unknown` and `known`/`dv_known`
/// to `n_known` elements when those are > 0.
pub unsafe fn get_directional_derivative<M: Model>(
    c: fmi2Component,
    unknown: *const fmi2ValueReference,
    n_unknown: usize,
    known: *const fmi2ValueReference,
    n_known: usize,
    dv_known: *const fmi2Real,
    dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::GetDirectionalDerivative, |inst| {
            let unknowns = slice(unknown, n_unknown, "vUnknown_ref")?;
            let knowns = slice(known, n_known, "vKnown_ref")?;
            let seed = slice(dv_known, n_known, "dvKnown")?;
            let out = slice_mut(dv_unknown, n_unknown, "dvUnknown")?;
            inst.directional_derivative(unknowns, knowns, seed, out)
        })
    }
}

// ---- Model Exchange ------------------------------------------------------------------

simple!(
    /// `fmi2EnterEventMode`.
    enter_event_mode, EnterEventMode, enter_event_mode
);
simple!(
    /// `fmi2EnterContinuousTimeMode`.
    enter_continuous_time_mode, EnterContinuousTimeMode, enter_continuous_time_mode
);

/// `fmi2NewDiscreteStates`: no discrete states, no time events; every flag of `eventInfo` is
/// false.
///
/// # Safety
/// As for [`with_instance`]; `event_info` points to a writable `fmi2EventInfo`.
pub unsafe fn new_discrete_states<M: Model>(
    c: fmi2Component,
    event_info: *mut sys::fmi2EventInfo,
) -> fmi2Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::NewDiscreteStates, |inst| {
            let info = out_ref(event_info, "fmi2eventInfo")?;
            inst.new_discrete_states()?;
            info.newDiscreteStatesNeeded = 0;
            info.terminateSimulation = 0;
            info.nominalsOfContinuousStatesChanged = 0;
            info.valuesOfContinuousStatesChanged = 0;
            info.nextEventTimeDefined = 0;
            info.nextEventTime = 0.0;
            Ok(())
        })
    }
}

/// `fmi2CompletedIntegratorStep`: never asks for an event or for the simulation to end.
///
/// # Safety
/// As for [`with_instance`]; both output pointers are writable.
pub unsafe fn completed_integrator_step<M: Model>(
    c: fmi2Component,
    _no_set_prior: fmi2Boolean,
    enter_event_mode: *mut fmi2Boolean,
    terminate_simulation: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::CompletedIntegratorStep, |inst| {
            let enter = out_ref(enter_event_mode, "enterEventMode")?;
            let terminate = out_ref(terminate_simulation, "terminateSimulation")?;
            *enter = 0;
            *terminate = 0;
            inst.completed_integrator_step()
        })
    }
}

/// `fmi2SetTime`.
///
/// # Safety
/// As for [`with_instance`].
pub unsafe fn set_time<M: Model>(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    // SAFETY: contract of this function.
    unsafe { with_instance::<M>(c, Func::SetTime, |inst| inst.set_time(time)) }
}

/// `fmi2SetContinuousStates`.
///
/// # Safety
/// As for [`with_instance`]; `x` points to `nx` elements when `nx > 0`.
pub unsafe fn set_continuous_states<M: Model>(
    c: fmi2Component,
    x: *const fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::SetContinuousStates, |inst| {
            inst.set_continuous_states(slice(x, nx, "x")?)
        })
    }
}

/// A function `fn(c, array, n)` filling an array of Reals from one instance method.
macro_rules! real_array {
    ($(#[$doc:meta])* $name:ident, $func:ident, $method:ident, $what:literal) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// As for [`with_instance`]; the array has `n` writable elements when `n > 0`.
        pub unsafe fn $name<M: Model>(c: fmi2Component, values: *mut fmi2Real, n: usize) -> fmi2Status {
            // SAFETY: contract of this function.
            unsafe {
                with_instance::<M>(c, Func::$func, |inst| inst.$method(slice_mut(values, n, $what)?))
            }
        }
    };
}

real_array!(
    /// `fmi2GetDerivatives`: dx/dt = f(x, u, t), exact.
    get_derivatives, GetDerivatives, get_derivatives, "derivatives"
);
real_array!(
    /// `fmi2GetContinuousStates`.
    get_continuous_states, GetContinuousStates, get_continuous_states, "x"
);
real_array!(
    /// `fmi2GetNominalsOfContinuousStates`.
    get_nominals_of_continuous_states, GetNominalsOfContinuousStates, get_nominals, "x_nominal"
);

/// `fmi2GetEventIndicators`: the FMU has no event indicators (`ni` must be 0).
///
/// # Safety
/// As for [`with_instance`].
pub unsafe fn get_event_indicators<M: Model>(
    c: fmi2Component,
    _indicators: *mut fmi2Real,
    ni: usize,
) -> fmi2Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::GetEventIndicators, |inst| {
            inst.get_event_indicators(ni)
        })
    }
}

/// `fmi2SetRealInputDerivatives`.
///
/// # Safety
/// As for [`with_instance`]; `vr`, `order` and `value` point to `nvr` elements when `nvr > 0`.
pub unsafe fn set_real_input_derivatives<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::SetRealInputDerivatives, |inst| {
            inst.set_real_input_derivatives(
                slice(vr, nvr, "vr")?,
                slice(order, nvr, "order")?,
                slice(value, nvr, "value")?,
            )
        })
    }
}

/// `fmi2GetRealOutputDerivatives`.
///
/// # Safety
/// As for [`with_instance`]; `vr`, `order` and `value` point to `nvr` elements when `nvr > 0`.
pub unsafe fn get_real_output_derivatives<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::GetRealOutputDerivatives, |inst| {
            inst.get_real_output_derivatives(
                slice(vr, nvr, "vr")?,
                slice(order, nvr, "order")?,
                slice_mut(value, nvr, "value")?,
            )
        })
    }
}

/// `fmi2DoStep` (synchronous; `noSetFMUStatePriorToCurrentPoint` is not used).
///
/// # Safety
/// As for [`with_instance`].
pub unsafe fn do_step<M: Model>(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    _no_set_fmu_state_prior_to_current_point: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::DoStep, |inst| {
            inst.log_call(|| {
                format!(
                    "fmi2DoStep(currentCommunicationPoint={current_communication_point:e}, communicationStepSize={communication_step_size:e})"
                )
            });
            inst.do_step(current_communication_point, communication_step_size)
        })
    }
}

/// A status getter `fn(c, kind, value)`: the answer is written only with `fmi2OK`.
macro_rules! status_getter {
    ($(#[$doc:meta])* $name:ident, $func:ident, $t:ty, |$inst:ident, $kind:ident| $get:expr) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// As for [`with_instance`]; `value` points to a writable value.
        pub unsafe fn $name<M: Model>(c: fmi2Component, s: fmi2StatusKind, value: *mut $t) -> fmi2Status {
            // SAFETY: contract of this function.
            unsafe {
                with_instance::<M>(c, Func::$func, |$inst| {
                    let out = out_ref(value, "value")?;
                    let $kind = StatusKind::from_code(s)?;
                    *out = $get?;
                    Ok(())
                })
            }
        }
    };
}

status_getter!(
    /// `fmi2GetStatus`: `fmi2DoStepStatus` gives the status of the last step; other kinds
    /// return `fmi2Discard`.
    get_status, GetStatus, fmi2Status, |inst, kind| inst.get_status(kind).map(c_status)
);
status_getter!(
    /// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime` gives the current time.
    get_real_status, GetRealStatus, fmi2Real, |inst, kind| inst.get_real_status(kind)
);
status_getter!(
    /// `fmi2GetIntegerStatus`: always `fmi2Discard`.
    get_integer_status, GetIntegerStatus, fmi2Integer, |inst, kind| inst.get_integer_status(kind)
);
status_getter!(
    /// `fmi2GetBooleanStatus`: `fmi2Terminated` is false.
    get_boolean_status, GetBooleanStatus, fmi2Boolean, |inst, kind| inst.get_boolean_status(kind).map(fmi2Boolean::from)
);

/// `fmi2GetStringStatus`: always `fmi2Discard` (nothing is pending).
///
/// # Safety
/// As for [`with_instance`]; `value` points to a writable `fmi2String`.
pub unsafe fn get_string_status<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::GetStringStatus, |inst| {
            out_ref(value, "value")?;
            inst.get_string_status(StatusKind::from_code(s)?)
        })
    }
}

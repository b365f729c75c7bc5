//! The FMI 3.0 C ABI: generic functions behind the `extern "C"` exports of
//! [`crate::export_fmi3!`], each a check of its raw arguments and a call of the same
//! version-independent [`Instance`] method the FMI 2.0 front calls.
//!
//! Where FMI 3.0 and FMI 2.0 have the same C signature (`void*` instance and FMU state handles,
//! `size_t` counts, `double` values, status enums with the same values), this front passes the
//! call to the shared generic function of [`crate::fmi2::abi`]: the behaviour is written once,
//! and log messages carry the FMI 3.0 names because the instance knows its [`Interface`].

use std::ffi::{c_char, c_void, CString};

pub use fmi_sys::fmi3 as sys;
use sys::{
    fmi3Boolean, fmi3Byte, fmi3DependencyKind, fmi3FMUState, fmi3Float64, fmi3Instance,
    fmi3InstanceEnvironment, fmi3Int32, fmi3LogMessageCallback, fmi3Status, fmi3String,
    fmi3ValueReference,
};

use crate::boundary::{self, c_str, guard, out_ref, slice, slice_mut, Environment};
use crate::fmi2::abi as two;
use crate::guid::guid;
use crate::instance::{Instance, LogSink};
use crate::logging::{escape, Category};
use crate::state::{Func, Interface};
use crate::status::{FmiError, FmiResult, Status};
use crate::Model;

/// The `fmi3Status` value of a [`Status`].
pub fn c_status(s: Status) -> fmi3Status {
    match s {
        Status::Ok => sys::fmi3Status_fmi3OK,
        Status::Warning => sys::fmi3Status_fmi3Warning,
        Status::Discard => sys::fmi3Status_fmi3Discard,
        Status::Error => sys::fmi3Status_fmi3Error,
        Status::Fatal => sys::fmi3Status_fmi3Fatal,
    }
}

/// [`boundary::with_instance`] returning the `fmi3Status`.
///
/// # Safety
/// As for [`boundary::with_instance`].
pub unsafe fn with_instance<M: Model>(
    c: fmi3Instance,
    func: Func,
    body: impl FnOnce(&mut Instance<M>) -> FmiResult,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    c_status(unsafe { boundary::with_instance(c, func, body) })
}

/// A [`LogSink`] that calls the importer's `logMessage` with its `instanceEnvironment`; a NULL
/// callback makes every message a no-op.
fn importer_sink(log: fmi3LogMessageCallback, env: *mut c_void) -> LogSink {
    let env = Environment(env);
    Box::new(move |status: Status, category: Category, message: &str| {
        let Some(log) = log else { return };
        let msg = CString::new(escape(message)).unwrap_or_default();
        let cat = CString::new(category.name()).unwrap_or_default();
        // SAFETY: `log` is the importer's non-NULL callback; both strings are NUL-terminated
        // and outlive the call.
        unsafe { log(env.get(), c_status(status), cat.as_ptr(), msg.as_ptr()) }
    })
}

/// `fmi3GetVersion`: `"3.0"`.
pub fn get_version() -> *const c_char {
    sys::fmi3Version.as_ptr().cast()
}

/// `fmi3InstantiateModelExchange` and `fmi3InstantiateCoSimulation`: NULL (with a message to
/// `logMessage` when given) unless `token` equals [`guid::<M>()`] and `instance_name` is a
/// string.
///
/// # Safety
/// String arguments are NULL or NUL-terminated; `log` is NULL or a valid callback.
// The arguments of the two C functions it serves, one for one.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate<M: Model>(
    iface: Interface,
    instance_name: fmi3String,
    token: fmi3String,
    resource_path: fmi3String,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    env: fmi3InstanceEnvironment,
    log: fmi3LogMessageCallback,
) -> fmi3Instance {
    let func = match iface {
        Interface::Fmi3Me => "fmi3InstantiateModelExchange",
        _ => "fmi3InstantiateCoSimulation",
    };
    let fail = |msg: &str| -> fmi3Instance {
        let sink = importer_sink(log, env);
        let _ = guard(|| sink(Status::Error, Category::Error, &format!("{func}: {msg}")));
        std::ptr::null_mut()
    };
    // SAFETY: NULL or NUL-terminated (contract).
    if let Err(e) = unsafe { c_str(instance_name, "instanceName") } {
        return fail(&e.message);
    }
    if iface.is_me() && !M::info().model_exchange {
        return fail(
            "this FMU implements Co-Simulation only (it has a sampled part that needs time events)",
        );
    }
    // SAFETY: NULL or NUL-terminated (contract).
    let theirs = match unsafe { c_str(token, "instantiationToken") } {
        Ok(t) => t,
        Err(e) => return fail(&e.message),
    };
    // SAFETY: NULL or NUL-terminated (contract). A path that is no string names no
    // resources; it does not fail the instantiation.
    let resources = unsafe { c_str(resource_path, "resourcePath") }
        .ok()
        .map(str::to_owned);
    let built = guard(|| {
        let ours = guid::<M>();
        if theirs != ours {
            return Err(format!(
                "instantiationToken mismatch: the importer passed {theirs}, this binary has {ours} (modelDescription.xml and binary do not belong together)"
            ));
        }
        let mut inst = Instance::<M>::for_interface(iface, importer_sink(log, env), logging_on);
        inst.set_event_mode_used(event_mode_used);
        inst.set_resources(
            resources
                .as_deref()
                .and_then(crate::resources::fmi3_resource_dir),
        );
        inst.log_call(|| {
            format!(
                "{func}: instance created, resources {}",
                inst.resources()
                    .map(|d| d.display().to_string())
                    .unwrap_or_else(|| "not named (resourcePath NULL or empty)".into())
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

/// `fmi3InstantiateScheduledExecution`: not implemented; NULL with a message.
///
/// # Safety
/// `log` is NULL or a valid callback.
pub unsafe fn instantiate_scheduled_execution(
    env: fmi3InstanceEnvironment,
    log: fmi3LogMessageCallback,
) -> fmi3Instance {
    let sink = importer_sink(log, env);
    let _ = guard(|| {
        sink(
            Status::Error,
            Category::Error,
            "fmi3InstantiateScheduledExecution: the FMU implements Model Exchange and Co-Simulation, not Scheduled Execution",
        )
    });
    std::ptr::null_mut()
}

/// `fmi3SetDebugLogging`.
///
/// # Safety
/// As for [`with_instance`]; `categories` points to `n` C strings when `n > 0`.
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi3Instance,
    on: fmi3Boolean,
    n: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    // SAFETY: identical C types; contract of this function.
    unsafe { two::set_debug_logging::<M>(c, i32::from(on), n, categories) }
}

/// `fmi3EnterInitializationMode`: the experiment (tolerance, start and stop time) and the
/// switch to Initialization Mode, in one call.
///
/// # Safety
/// As for [`with_instance`].
pub unsafe fn enter_initialization_mode<M: Model>(
    c: fmi3Instance,
    tolerance_defined: fmi3Boolean,
    tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: fmi3Boolean,
    stop_time: fmi3Float64,
) -> fmi3Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::EnterInitializationMode, |inst| {
            inst.setup_experiment(
                tolerance_defined.then_some(tolerance),
                start_time,
                stop_time_defined.then_some(stop_time),
            )?;
            inst.enter_initialization_mode()
        })
    }
}

/// A call `fn(c) -> status` on an instance method, with its function's state mask.
///
/// # Safety
/// As for [`with_instance`].
pub unsafe fn simple<M: Model>(
    c: fmi3Instance,
    func: Func,
    method: fn(&mut Instance<M>) -> FmiResult,
) -> fmi3Status {
    // SAFETY: contract of this function.
    unsafe { with_instance::<M>(c, func, method) }
}

fn check_counts(nvr: usize, n_values: usize) -> FmiResult {
    if nvr != n_values {
        return Err(FmiError::error(format!(
            "{nvr} value references but nValues = {n_values} (every variable is a scalar)"
        )));
    }
    Ok(())
}

/// `fmi3GetFloat64`.
///
/// # Safety
/// As for [`with_instance`]; `vr` has `nvr` and `values` `n_values` elements.
pub unsafe fn get_float64<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::GetReal, |inst| {
            check_counts(nvr, n_values)?;
            inst.get_real(
                slice(vr, nvr, "valueReferences")?,
                slice_mut(values, n_values, "values")?,
            )
        })
    }
}

/// `fmi3SetFloat64`.
///
/// # Safety
/// As for [`with_instance`]; `vr` has `nvr` and `values` `n_values` elements.
pub unsafe fn set_float64<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::SetReal, |inst| {
            check_counts(nvr, n_values)?;
            inst.set_real(
                slice(vr, nvr, "valueReferences")?,
                slice(values, n_values, "values")?,
            )
        })
    }
}

/// `fmi3GetInt32`.
///
/// # Safety
/// As for [`with_instance`]; `vr` has `nvr` and `values` `n_values` elements.
pub unsafe fn get_int32<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Int32,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::GetInteger, |inst| {
            check_counts(nvr, n_values)?;
            inst.get_integer(
                slice(vr, nvr, "valueReferences")?,
                slice_mut(values, n_values, "values")?,
            )
        })
    }
}

/// `fmi3SetInt32`.
///
/// # Safety
/// As for [`with_instance`]; `vr` has `nvr` and `values` `n_values` elements.
pub unsafe fn set_int32<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Int32,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::SetInteger, |inst| {
            check_counts(nvr, n_values)?;
            inst.set_integer(
                slice(vr, nvr, "valueReferences")?,
                slice(values, n_values, "values")?,
            )
        })
    }
}

/// `fmi3GetBoolean` (`bool` values).
///
/// # Safety
/// As for [`with_instance`]; `vr` has `nvr` and `values` `n_values` elements.
pub unsafe fn get_boolean<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Boolean,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::GetBoolean, |inst| {
            check_counts(nvr, n_values)?;
            let vrs = slice(vr, nvr, "valueReferences")?;
            let out = slice_mut(values, n_values, "values")?;
            let mut ints = vec![0; nvr];
            inst.get_boolean(vrs, &mut ints)?;
            for (o, i) in out.iter_mut().zip(ints) {
                *o = i != 0;
            }
            Ok(())
        })
    }
}

/// `fmi3SetBoolean` (`bool` values).
///
/// # Safety
/// As for [`with_instance`]; `vr` has `nvr` and `values` `n_values` elements.
pub unsafe fn set_boolean<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Boolean,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::SetBoolean, |inst| {
            check_counts(nvr, n_values)?;
            let vrs = slice(vr, nvr, "valueReferences")?;
            let ints: Vec<i32> = slice(values, n_values, "values")?
                .iter()
                .map(|&b| i32::from(b))
                .collect();
            inst.set_boolean(vrs, &ints)
        })
    }
}

/// `fmi3GetString`: as `fmi2GetString`, with `nValues` equal to `nValueReferences` (every
/// variable is a scalar).
///
/// # Safety
/// As for [`with_instance`]; `vr` has `nvr` and `values` `n_values` elements.
pub unsafe fn get_string<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3String,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::GetString, |inst| {
            check_counts(nvr, n_values)?;
            inst.get_string(
                slice(vr, nvr, "valueReferences")?,
                slice_mut(values, n_values, "values")?,
            )
        })
    }
}

/// `fmi3SetString`: as `fmi2SetString`, with `nValues` equal to `nValueReferences`.
///
/// # Safety
/// As for [`with_instance`]; `vr` has `nvr` and `values` `n_values` elements, each NULL or a
/// NUL-terminated string.
pub unsafe fn set_string<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3String,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::SetString, |inst| {
            check_counts(nvr, n_values)?;
            let vrs = slice(vr, nvr, "valueReferences")?;
            let ptrs = slice(values, n_values, "values")?;
            inst.set_string(vrs, &two::c_strings(ptrs))
        })
    }
}

/// A getter or setter of a type the table has no variable of (`type_name`): only the empty call
/// succeeds.
///
/// # Safety
/// As for [`with_instance`]; `vr` has `nvr` elements.
pub unsafe fn absent<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    type_name: &'static str,
) -> fmi3Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::OtherType, |inst| {
            inst.check_absent(slice(vr, nvr, "valueReferences")?, type_name)
        })
    }
}

/// A function of Scheduled Execution or of clocks that the FMU does not implement.
///
/// # Safety
/// As for [`with_instance`].
pub unsafe fn unsupported<M: Model>(c: fmi3Instance, what: &'static str) -> fmi3Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::Unsupported, |_| {
            Err(FmiError::error(format!(
                "{what} is not supported: the FMU has no clocks and implements Model Exchange and Co-Simulation only"
            )))
        })
    }
}

/// `fmi3EnterConfigurationMode`: the FMU has no structural parameters.
///
/// # Safety
/// As for [`with_instance`].
pub unsafe fn enter_configuration_mode<M: Model>(c: fmi3Instance) -> fmi3Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::EnterConfigurationMode, |_| {
            Err(FmiError::error(
                "the FMU has no structural parameters, so there is no Configuration Mode",
            ))
        })
    }
}

/// `fmi3GetOutputDerivatives`.
///
/// # Safety
/// As for [`with_instance`]; `vr` and `orders` have `nvr` elements, `values` `n_values`.
pub unsafe fn get_output_derivatives<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    orders: *const fmi3Int32,
    values: *mut fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::GetRealOutputDerivatives, |inst| {
            check_counts(nvr, n_values)?;
            inst.get_real_output_derivatives(
                slice(vr, nvr, "valueReferences")?,
                slice(orders, nvr, "orders")?,
                slice_mut(values, n_values, "values")?,
            )
        })
    }
}

/// `fmi3DoStep`: a synchronous step; no events, never an early return or a request to stop.
///
/// # Safety
/// As for [`with_instance`]; the four output pointers are writable.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: Model>(
    c: fmi3Instance,
    t: fmi3Float64,
    h: fmi3Float64,
    _no_set_prior: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::DoStep, |inst| {
            let event = out_ref(event_handling_needed, "eventHandlingNeeded")?;
            let terminate = out_ref(terminate_simulation, "terminateSimulation")?;
            let early = out_ref(early_return, "earlyReturn")?;
            let last = out_ref(last_successful_time, "lastSuccessfulTime")?;
            *event = false;
            *terminate = false;
            *early = false;
            let result = inst.do_step(t, h);
            *last = inst.time();
            result
        })
    }
}

/// `fmi3UpdateDiscreteStates`: nothing changes; every flag is false.
///
/// # Safety
/// As for [`with_instance`]; every output pointer is writable.
pub unsafe fn update_discrete_states<M: Model>(
    c: fmi3Instance,
    need_update: *mut fmi3Boolean,
    terminate: *mut fmi3Boolean,
    nominals_changed: *mut fmi3Boolean,
    values_changed: *mut fmi3Boolean,
    next_time_defined: *mut fmi3Boolean,
    next_time: *mut fmi3Float64,
) -> fmi3Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::NewDiscreteStates, |inst| {
            let flags = [
                out_ref(need_update, "discreteStatesNeedUpdate")?,
                out_ref(terminate, "terminateSimulation")?,
                out_ref(nominals_changed, "nominalsOfContinuousStatesChanged")?,
                out_ref(values_changed, "valuesOfContinuousStatesChanged")?,
                out_ref(next_time_defined, "nextEventTimeDefined")?,
            ];
            let next = out_ref(next_time, "nextEventTime")?;
            inst.new_discrete_states()?;
            for f in flags {
                *f = false;
            }
            *next = 0.0;
            Ok(())
        })
    }
}

/// `fmi3CompletedIntegratorStep`: never asks for an event or for the simulation to end.
///
/// # Safety
/// As for [`with_instance`]; both output pointers are writable.
pub unsafe fn completed_integrator_step<M: Model>(
    c: fmi3Instance,
    _no_set_prior: fmi3Boolean,
    enter_event_mode: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
) -> fmi3Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::CompletedIntegratorStep, |inst| {
            *out_ref(enter_event_mode, "enterEventMode")? = false;
            *out_ref(terminate_simulation, "terminateSimulation")? = false;
            inst.completed_integrator_step()
        })
    }
}

/// `fmi3GetNumberOfContinuousStates` / `fmi3GetNumberOfEventIndicators`.
///
/// # Safety
/// As for [`with_instance`]; `n` is writable.
pub unsafe fn get_number<M: Model>(c: fmi3Instance, func: Func, n: *mut usize) -> fmi3Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, func, |_| {
            *out_ref(n, "count")? = match func {
                Func::GetNumberOfContinuousStates => M::info().continuous_states.len(),
                _ => 0,
            };
            Ok(())
        })
    }
}

fn dependency_kind(kind: &str) -> fmi3DependencyKind {
    match kind {
        "fixed" => sys::fmi3DependencyKind_fmi3Fixed,
        _ => sys::fmi3DependencyKind_fmi3Dependent,
    }
}

/// `fmi3GetNumberOfVariableDependencies`: the number of knowns an output or state derivative
/// depends on, as `<ModelStructure>` declares.
///
/// # Safety
/// As for [`with_instance`]; `n` is writable.
pub unsafe fn get_number_of_variable_dependencies<M: Model>(
    c: fmi3Instance,
    vr: fmi3ValueReference,
    n: *mut usize,
) -> fmi3Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::GetVariableDependencies, |inst| {
            let out = out_ref(n, "nDependencies")?;
            *out = inst.dependencies(vr)?.dependencies.len();
            Ok(())
        })
    }
}

/// `fmi3GetVariableDependencies`: the knowns, element indices (0: every variable is a scalar)
/// and dependency kinds of an output or state derivative.
///
/// # Safety
/// As for [`with_instance`]; the four arrays have `n` writable elements.
pub unsafe fn get_variable_dependencies<M: Model>(
    c: fmi3Instance,
    vr: fmi3ValueReference,
    element_of_dependent: *mut usize,
    independents: *mut fmi3ValueReference,
    element_of_independents: *mut usize,
    kinds: *mut fmi3DependencyKind,
    n: usize,
) -> fmi3Status {
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, Func::GetVariableDependencies, |inst| {
            let u = inst.dependencies(vr)?;
            if n != u.dependencies.len() {
                return Err(FmiError::error(format!(
                    "nDependencies = {n}, the variable has {}",
                    u.dependencies.len()
                )));
            }
            let e_dep = slice_mut(element_of_dependent, n, "elementIndicesOfDependent")?;
            let ind = slice_mut(independents, n, "independents")?;
            let e_ind = slice_mut(element_of_independents, n, "elementIndicesOfIndependents")?;
            let k = slice_mut(kinds, n, "dependencyKinds")?;
            for i in 0..n {
                e_dep[i] = 0;
                ind[i] = u.dependencies[i];
                e_ind[i] = 0;
                k[i] = dependency_kind(u.kind);
            }
            Ok(())
        })
    }
}

/// `fmi3SerializeFMUState` (`fmi3Byte` is `uint8_t`, FMI 2.0's `fmi2Byte` is `char`).
///
/// # Safety
/// As for [`crate::fmi2::abi::serialize_fmu_state`].
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi3Instance,
    state: fmi3FMUState,
    bytes: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    // SAFETY: same contract; a byte buffer is a byte buffer whatever the sign of its type.
    unsafe { two::serialize_fmu_state::<M>(c, state, bytes.cast(), size) }
}

/// `fmi3DeserializeFMUState`.
///
/// # Safety
/// As for [`crate::fmi2::abi::deserialize_fmu_state`].
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi3Instance,
    bytes: *const fmi3Byte,
    size: usize,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: same contract; a byte buffer is a byte buffer whatever the sign of its type.
    unsafe { two::deserialize_fmu_state::<M>(c, bytes.cast(), size, state) }
}

/// `fmi3GetDirectionalDerivative` and `fmi3GetAdjointDerivative` (`adjoint`).
///
/// # Safety
/// As for [`with_instance`]; each array has the length passed with it.
#[allow(clippy::too_many_arguments)]
pub unsafe fn partial_derivatives<M: Model>(
    c: fmi3Instance,
    adjoint: bool,
    unknowns: *const fmi3ValueReference,
    n_unknowns: usize,
    knowns: *const fmi3ValueReference,
    n_knowns: usize,
    seed: *const fmi3Float64,
    n_seed: usize,
    sensitivity: *mut fmi3Float64,
    n_sensitivity: usize,
) -> fmi3Status {
    let func = if adjoint {
        Func::GetAdjointDerivative
    } else {
        Func::GetDirectionalDerivative
    };
    // SAFETY: contract of this function.
    unsafe {
        with_instance::<M>(c, func, |inst| {
            let u = slice(unknowns, n_unknowns, "unknowns")?;
            let k = slice(knowns, n_knowns, "knowns")?;
            let s = slice(seed, n_seed, "seed")?;
            let out = slice_mut(sensitivity, n_sensitivity, "sensitivity")?;
            if adjoint {
                inst.adjoint_derivative(u, k, s, out)
            } else {
                inst.directional_derivative(u, k, s, out)
            }
        })
    }
}

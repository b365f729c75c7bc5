//! The C boundary both ABI fronts share, each concern written once: [`guard`] (`catch_unwind`:
//! a panic becomes an error status), [`with_instance`] (NULL instance, state mask, body, one
//! log message per rejected call, the error state after an error) and the pointer checks
//! ([`slice()`], [`slice_mut`], [`out_ref`], [`c_str`]; a NULL array is accepted only for length 0).
//! FMI 2.0's `fmi2Component` and FMI 3.0's `fmi3Instance` are both `void*`, and both versions'
//! status enums have the same values, so nothing here depends on the version.

use std::ffi::{c_char, c_void, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

use crate::instance::Instance;
use crate::state::Func;
use crate::status::{FmiError, FmiResult, Status};
use crate::Model;

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".to_string()
    }
}

/// Run `f`, turning a panic into `Err(message)`.
pub fn guard<R>(f: impl FnOnce() -> R) -> Result<R, String> {
    catch_unwind(AssertUnwindSafe(f)).map_err(|p| panic_message(&*p))
}

/// The instance behind a component pointer, `None` for NULL.
///
/// # Safety
/// `c` is NULL or a pointer returned by [`instantiate::<M>`] and not yet freed, and no other
/// call on the same instance runs concurrently (the standard forbids it).
unsafe fn instance_mut<'a, M: Model>(c: *mut c_void) -> Option<&'a mut Instance<M>> {
    // SAFETY: by the contract above, a non-NULL `c` is the `Box<Instance<M>>` leaked by
    // `instantiate`, alive and not aliased for the duration of this call.
    unsafe { c.cast::<Instance<M>>().as_mut() }
}

/// The boundary of every function that acts on an instance: NULL component → `fmi2Error`
/// (there is no logger to tell); state mask; `body`; any error is logged once with the
/// function's name; an error status (a refused call, a failed one, a caught panic) puts the
/// instance in the error state of its interface ([`crate::state::Interface::error_state`]).
///
/// # Safety
/// `c` is NULL or a pointer returned by an instantiate function of the same model and not
/// yet freed, and no other call on the same instance runs concurrently.
pub unsafe fn with_instance<M: Model>(
    c: *mut c_void,
    func: Func,
    body: impl FnOnce(&mut Instance<M>) -> FmiResult,
) -> Status {
    // SAFETY: forwarded contract of this function.
    let Some(inst) = (unsafe { instance_mut::<M>(c) }) else {
        return Status::Error;
    };
    let result = guard(|| {
        inst.log_call(|| {
            format!(
                "{} called in state {:?}",
                func.name_in(inst.interface()),
                inst.state()
            )
        });
        inst.check_state(func)?;
        body(inst)
    });
    let result = match result {
        Ok(r) => r,
        Err(panic) => Err(FmiError::error(format!("internal error (panic): {panic}"))),
    };
    match result {
        Ok(()) => Status::Ok,
        Err(e) => {
            // Both standards end the run on an error (crate::state, "The error state"); a
            // discard leaves the instance as it was.
            if matches!(e.status, Status::Error | Status::Fatal) {
                inst.enter_error_state();
            }
            // A logger that panics cannot unwind out of here; the status is returned anyway.
            let _ = guard(|| inst.log_error(func, &e));
            e.status
        }
    }
}

/// A read-only slice from a C array of `n` elements; NULL is accepted only when `n == 0`.
///
/// # Safety
/// A non-NULL `p` points to `n` initialized elements valid for the returned lifetime.
#[inline]
pub unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> FmiResult<&'a [T]> {
    if n == 0 {
        return Ok(&[]);
    }
    check_array(p, n, what)?;
    // SAFETY: non-NULL, aligned, size fits isize (checked above); the caller guarantees `n`
    // initialized elements.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// A writable slice from a C array of `n` elements; NULL is accepted only when `n == 0`.
///
/// # Safety
/// A non-NULL `p` points to `n` writable elements, not aliased elsewhere during the call.
#[inline]
pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> FmiResult<&'a mut [T]> {
    if n == 0 {
        return Ok(&mut []);
    }
    check_array(p, n, what)?;
    // SAFETY: non-NULL, aligned, size fits isize (checked above); the caller guarantees `n`
    // writable, unaliased elements (FMI output arrays are initialized memory of the importer).
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// A C array of `n` elements at `p` is usable: not NULL, aligned, and of a size that fits
/// `isize`. The test is inline (it runs for every array of every call); the message is not.
#[inline]
fn check_array<T>(p: *const T, n: usize, what: &str) -> FmiResult {
    let misaligned = (p as usize) % std::mem::align_of::<T>() != 0;
    let too_large = n
        .checked_mul(std::mem::size_of::<T>())
        .is_none_or(|b| b > isize::MAX as usize);
    if p.is_null() || misaligned || too_large {
        return Err(array_error(p, n, what));
    }
    Ok(())
}

#[cold]
#[inline(never)]
fn array_error<T>(p: *const T, n: usize, what: &str) -> FmiError {
    if p.is_null() {
        FmiError::error(format!("{what} is NULL but its length is {n}"))
    } else if (p as usize) % std::mem::align_of::<T>() != 0 {
        FmiError::error(format!("{what} = {p:p} is not aligned"))
    } else {
        FmiError::error(format!("{what}: length {n} is too large"))
    }
}

/// A reference to a single output value; NULL is an error.
///
/// # Safety
/// A non-NULL `p` points to a writable, aligned `T`.
pub unsafe fn out_ref<'a, T>(p: *mut T, what: &str) -> FmiResult<&'a mut T> {
    check_array(p, 1, what)?;
    // SAFETY: non-NULL and aligned (checked); the caller guarantees it is writable.
    Ok(unsafe { &mut *p })
}

/// A UTF-8 string from a NUL-terminated C string; NULL or invalid UTF-8 is an error.
///
/// # Safety
/// A non-NULL `p` points to a NUL-terminated string valid for the returned lifetime.
pub unsafe fn c_str<'a>(p: *const c_char, what: &str) -> FmiResult<&'a str> {
    if p.is_null() {
        return Err(FmiError::error(format!("{what} is NULL")));
    }
    // SAFETY: non-NULL; the caller guarantees NUL termination and lifetime.
    let s = unsafe { CStr::from_ptr(p) };
    s.to_str()
        .map_err(|_| FmiError::error(format!("{what} is not valid UTF-8")))
}

/// The importer's `componentEnvironment` / `instanceEnvironment`, only ever passed back to the
/// importer's logger.
#[derive(Clone, Copy)]
pub struct Environment(pub *mut c_void);

// SAFETY: the pointer is never dereferenced here, only handed back to the importer's logger,
// which the standard lets the importer call from whichever thread it calls the FMU on.
unsafe impl Send for Environment {}

impl Environment {
    /// The pointer, to hand back to the importer.
    pub fn get(self) -> *mut c_void {
        self.0
    }
}

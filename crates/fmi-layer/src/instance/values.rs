//! The getters and setters of every type (all or nothing, each value checked against the
//! table), String values, input and output derivatives.

use std::ffi::{c_char, CString};

use super::verdict::Verdict;
use super::Instance;
use crate::state::{FmiState, CONT, EVENT, INIT, INSTANTIATED, STEP_COMPLETE};
use crate::status::{FmiError, FmiResult};
use crate::table::{
    causality_name, variability_name, Causality, Kind, VarType, Variability, Variable,
    STRING_MAX_BYTES,
};
use crate::{Model, ModelError};

impl<M: Model> Instance<M> {
    pub(super) fn lookup(&self, vr: u32) -> FmiResult<&'static Variable> {
        self.index
            .row(vr)
            .map(|i| &M::variables()[i])
            .ok_or_else(|| FmiError::error(format!("unknown value reference {vr}")))
    }

    pub(super) fn lookup_typed(&self, vr: u32, ty: VarType) -> FmiResult<&'static Variable> {
        let v = self.lookup(vr)?;
        if v.kind.var_type() != ty {
            return Err(FmiError::error(format!(
                "variable {} (value reference {vr}) is of type {:?}, not {ty:?}",
                v.name,
                v.kind.var_type()
            )));
        }
        Ok(v)
    }

    fn check_readable(&self, v: &Variable) -> FmiResult {
        if self.layer.state == FmiState::Instantiated
            && !matches!(v.causality, Causality::Parameter | Causality::Input)
            && v.variability != Variability::Constant
        {
            return Err(FmiError::error(format!(
                "variable {} ({}) cannot be read before fmi2EnterInitializationMode",
                v.name,
                causality_name(v.causality)
            )));
        }
        Ok(())
    }

    fn check_settable(&self, v: &Variable) -> FmiResult {
        let state = self.layer.state;
        let allowed = match (v.causality, v.variability) {
            (_, Variability::Constant) => 0,
            (Causality::Parameter, Variability::Tunable) => {
                INSTANTIATED | INIT | STEP_COMPLETE | EVENT
            }
            (Causality::Parameter, _) => INSTANTIATED | INIT,
            (Causality::Input, _) => INSTANTIATED | INIT | STEP_COMPLETE | EVENT | CONT,
            _ => 0,
        };
        if allowed == 0 {
            return Err(FmiError::error(format!(
                "variable {} has causality {} and variability {} and cannot be set",
                v.name,
                causality_name(v.causality),
                variability_name(v.variability)
            )));
        }
        if allowed & state.bit() == 0 {
            let when = if allowed & CONT != 0 {
                "Instantiated, InitializationMode, StepComplete, EventMode or ContinuousTimeMode"
            } else if allowed & STEP_COMPLETE != 0 {
                "Instantiated, InitializationMode, StepComplete or EventMode"
            } else {
                "Instantiated or InitializationMode"
            };
            return Err(FmiError::error(format!(
                "variable {} ({}, {}) can only be set in {when}, not in {state:?}",
                v.name,
                causality_name(v.causality),
                variability_name(v.variability)
            )));
        }
        Ok(())
    }

    #[inline]
    pub(super) fn check_pairs<T>(vrs: &[u32], values: &[T]) -> FmiResult {
        if vrs.len() != values.len() {
            return Err(pair_mismatch(vrs.len(), values.len()));
        }
        Ok(())
    }

    /// Apply `set` to every value on the model, all or nothing: with more than one value, some
    /// of them parameters, the changes are made on a copy that replaces the model only when all
    /// succeed.
    fn apply_all<T: Copy>(
        &mut self,
        vrs: &[u32],
        values: &[T],
        set: impl Fn(&mut M, u32, T) -> crate::ModelResult<()>,
    ) -> FmiResult {
        // One value, or only inputs (which `Model` may not refuse once the table's checks
        // passed): set in place, no copy — the path of every communication step.
        let only_inputs = vrs.iter().all(|&vr| {
            self.lookup(vr)
                .is_ok_and(|v| v.causality == Causality::Input)
        });
        self.apply_checked(vrs, values, only_inputs, set)
    }

    /// [`Instance::apply_all`] with `only_inputs` known.
    fn apply_checked<T: Copy>(
        &mut self,
        vrs: &[u32],
        values: &[T],
        only_inputs: bool,
        set: impl Fn(&mut M, u32, T) -> crate::ModelResult<()>,
    ) -> FmiResult {
        if vrs.len() == 1 || only_inputs {
            for (&vr, &x) in vrs.iter().zip(values) {
                set(&mut self.model, vr, x)?;
            }
            return Ok(());
        }
        let mut model = self.model.clone();
        for (&vr, &x) in vrs.iter().zip(values) {
            set(&mut model, vr, x)?;
        }
        self.model = model;
        Ok(())
    }

    /// `fmi2GetReal`: fills `out` only when every value reference is valid.
    #[inline]
    pub fn get_real(&self, vrs: &[u32], out: &mut [f64]) -> FmiResult {
        Self::check_pairs(vrs, out)?;
        let state = self.layer.state;
        {
            let verdict = self.get_verdict.borrow();
            if let Some(v) = verdict.as_ref().filter(|v| v.holds_for(state, vrs)) {
                // The list was accepted before in this state.
                let served = if v.slotted {
                    self.model.get_slots(vrs, &v.slots[..v.len], out)
                } else {
                    self.model.get_reals(vrs, out)
                };
                return match served {
                    Ok(()) => Ok(()),
                    Err(_) => self.get_each(vrs, out),
                };
            }
        }
        if self.iface.is_fmi3() && vrs.len() == 1 {
            // FMI 3.0's independent variable `time`, which the table does not hold.
            if vrs[0] == crate::structure::time_value_reference::<M>() {
                out[0] = self.layer.time;
                return Ok(());
            }
        }
        for &vr in vrs {
            self.check_readable(self.lookup_typed(vr, VarType::Real)?)?;
        }
        let verdict = Verdict::new::<M>(state, vrs, &self.index);
        let served = match &verdict {
            Some(v) if v.slotted => self.model.get_slots(vrs, &v.slots[..v.len], out),
            _ => self.model.get_reals(vrs, out),
        };
        *self.get_verdict.borrow_mut() = verdict;
        match served {
            Ok(()) => Ok(()),
            Err(_) => self.get_each(vrs, out),
        }
    }

    /// Every value of `vrs` on its own, naming the variable that fails.
    #[cold]
    fn get_each(&self, vrs: &[u32], out: &mut [f64]) -> FmiResult {
        for (o, &vr) in out.iter_mut().zip(vrs) {
            let v = self.lookup(vr)?;
            *o = self.model.get_real(vr).map_err(|e| with_name(v, e))?;
        }
        Ok(())
    }

    /// `fmi2GetInteger`.
    pub fn get_integer(&self, vrs: &[u32], out: &mut [i32]) -> FmiResult {
        Self::check_pairs(vrs, out)?;
        for &vr in vrs {
            self.check_readable(self.lookup_typed(vr, VarType::Integer)?)?;
        }
        for (o, &vr) in out.iter_mut().zip(vrs) {
            let v = self.lookup(vr)?;
            *o = self.model.get_integer(vr).map_err(|e| with_name(v, e))?;
        }
        Ok(())
    }

    /// `fmi2GetBoolean`: `true` is written as 1, `false` as 0.
    pub fn get_boolean(&self, vrs: &[u32], out: &mut [i32]) -> FmiResult {
        Self::check_pairs(vrs, out)?;
        for &vr in vrs {
            self.check_readable(self.lookup_typed(vr, VarType::Boolean)?)?;
        }
        for (o, &vr) in out.iter_mut().zip(vrs) {
            let v = self.lookup(vr)?;
            *o = i32::from(self.model.get_boolean(vr).map_err(|e| with_name(v, e))?);
        }
        Ok(())
    }

    /// A getter or setter of a type no variable of the table has (`type_name`, e.g. `Float32`):
    /// the empty call succeeds, any value reference is an error naming what it is.
    pub fn check_absent(&self, vrs: &[u32], type_name: &str) -> FmiResult {
        match vrs.first() {
            None => Ok(()),
            Some(&vr) => match self.lookup(vr) {
                Ok(v) => Err(FmiError::error(format!(
                    "variable {} (value reference {vr}) is of type {:?}, not {type_name}",
                    v.name,
                    v.kind.var_type()
                ))),
                Err(e) => Err(e),
            },
        }
    }

    /// The knowns unknown `vr` depends on and the kind of the dependency (`"fixed"` or
    /// `"dependent"`), as `<ModelStructure>` declares them.
    pub fn dependencies(&self, vr: u32) -> FmiResult<crate::structure::Unknown> {
        let v = self.lookup(vr)?;
        crate::structure::unknown_of::<M>(vr).ok_or_else(|| {
            FmiError::error(format!(
                "{} is not an output or a state derivative, so it has no declared dependencies",
                v.name
            ))
        })
    }

    /// `fmi2GetString` / `fmi3GetString`: `out[i]` points to the value of `vrs[i]`, a
    /// NUL-terminated UTF-8 string the instance owns; nothing is written unless every value
    /// reference is a readable String.
    ///
    /// # Lifetime of the returned strings
    /// FMI 2.0 (section 2.1.7) and FMI 3.0 (`fmi3GetString`) let the FMU free or overwrite the
    /// returned strings at the next call on the instance, so importers copy them at once. The
    /// instance keeps one C string per String variable and replaces it only when a later get
    /// of that same variable finds its value changed: a pointer stays valid across any number
    /// of other calls until then, or until `fmi2FreeInstance` / `fmi3FreeInstance`.
    pub fn get_string(&mut self, vrs: &[u32], out: &mut [*const c_char]) -> FmiResult {
        Self::check_pairs(vrs, out)?;
        let mut values = Vec::with_capacity(vrs.len());
        for &vr in vrs {
            let v = self.lookup_typed(vr, VarType::String)?;
            self.check_readable(v)?;
            let s = self.model.get_string(vr).map_err(|e| with_name(v, e))?;
            if s.len() > STRING_MAX_BYTES {
                return Err(FmiError::error(format!(
                    "{}: the model's value of {} bytes is longer than {STRING_MAX_BYTES} bytes",
                    v.name,
                    s.len()
                )));
            }
            let row = self
                .index
                .row(vr)
                .ok_or_else(|| FmiError::error(format!("unknown value reference {vr}")))?;
            let c = CString::new(s).map_err(|_| {
                FmiError::error(format!(
                    "{}: the model's value contains a NUL byte and is not a C string",
                    v.name
                ))
            })?;
            values.push((row, c));
        }
        if self.strings.len() < M::variables().len() {
            self.strings.resize(M::variables().len(), None);
        }
        for (o, (row, c)) in out.iter_mut().zip(values) {
            let slot = &mut self.strings[row];
            if slot.as_ref() != Some(&c) {
                *slot = Some(c);
            }
            *o = slot.as_ref().map_or(std::ptr::null(), |c| c.as_ptr());
        }
        Ok(())
    }

    /// `fmi2SetString` / `fmi3SetString`: `values[i]` is the C string the importer passed for
    /// `vrs[i]` (`None` for NULL), without its NUL. Every value reference must be a settable
    /// String and every value non-NULL, valid UTF-8 and at most [`STRING_MAX_BYTES`] long;
    /// when one is refused none is applied. The model copies what it keeps: the importer's
    /// memory is not used after the call.
    pub fn set_string(&mut self, vrs: &[u32], values: &[Option<&[u8]>]) -> FmiResult {
        Self::check_pairs(vrs, values)?;
        let mut texts: Vec<&str> = Vec::with_capacity(vrs.len());
        for (i, (&vr, &x)) in vrs.iter().zip(values).enumerate() {
            let v = self.lookup_typed(vr, VarType::String)?;
            self.check_settable(v)?;
            let bytes = x.ok_or_else(|| {
                FmiError::error(format!("{}: value[{i}] is a NULL string", v.name))
            })?;
            if bytes.len() > STRING_MAX_BYTES {
                return Err(FmiError::error(format!(
                    "{}: value of {} bytes is longer than {STRING_MAX_BYTES} bytes",
                    v.name,
                    bytes.len()
                )));
            }
            let text = std::str::from_utf8(bytes).map_err(|e| {
                FmiError::error(format!(
                    "{}: value is not valid UTF-8 (invalid byte at offset {})",
                    v.name,
                    e.valid_up_to()
                ))
            })?;
            texts.push(text);
        }
        self.apply_all(vrs, &texts, |m, vr, x| {
            m.set_string(vr, x).map_err(|mut e| {
                let name = M::variables()
                    .iter()
                    .find(|v| v.value_reference == vr)
                    .map_or("?", |v| v.name);
                if !e.message.contains(name) {
                    e.message = format!("{name}: {}", e.message);
                }
                e
            })
        })
    }

    /// `fmi2SetReal`: every value is checked (settable, finite, within min/max) before any is
    /// applied.
    #[inline]
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> FmiResult {
        Self::check_pairs(vrs, values)?;
        let state = self.layer.state;
        if let Some(v) = self
            .set_verdict
            .as_ref()
            .filter(|v| v.holds_for(state, vrs))
        {
            // The list was accepted before in this state: only the values are new.
            if !v.values_in_bounds(values) {
                self.check_real_values(&v.rows[..v.len], values)?;
            }
            if v.slotted && v.only_inputs {
                return Ok(self.model.set_input_slots(vrs, &v.slots[..v.len], values)?);
            }
            if v.only_inputs {
                return Ok(self.model.set_inputs(vrs, values)?);
            }
            return self.apply_checked(vrs, values, false, |m, vr, x| m.set_real(vr, x));
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            let v = self.lookup_typed(vr, VarType::Real)?;
            self.check_settable(v)?;
            check_finite(v, x)?;
        }
        // Bounds after every other check: an illegal argument anywhere in the call is an
        // error, even when an earlier value is only out of its bounds (a discard in FMI 3.0).
        for (&vr, &x) in vrs.iter().zip(values) {
            self.check_real_bounds(self.lookup(vr)?, x)?;
        }
        let verdict = Verdict::new::<M>(state, vrs, &self.index);
        self.set_verdict = verdict;
        let only_inputs = match &verdict {
            Some(v) => v.only_inputs,
            None => vrs.iter().all(|&vr| {
                self.lookup(vr)
                    .is_ok_and(|v| v.causality == Causality::Input)
            }),
        };
        match verdict {
            Some(v) if v.slotted && v.only_inputs => {
                Ok(self.model.set_input_slots(vrs, &v.slots[..v.len], values)?)
            }
            _ if only_inputs => Ok(self.model.set_inputs(vrs, values)?),
            _ => self.apply_checked(vrs, values, false, |m, vr, x| m.set_real(vr, x)),
        }
    }

    /// The checks of [`check_finite`] and [`Instance::check_real_bounds`] on every value, the
    /// variables given by their table rows: the first value refused, with its message (a value
    /// that is not finite before one out of bounds).
    #[cold]
    fn check_real_values(&self, rows: &[u32], values: &[f64]) -> FmiResult {
        let vars = M::variables();
        for (&row, &x) in rows.iter().zip(values) {
            check_finite(&vars[row as usize], x)?;
        }
        for (&row, &x) in rows.iter().zip(values) {
            self.check_real_bounds(&vars[row as usize], x)?;
        }
        Ok(())
    }

    /// A Real value for variable `v` within the table's min/max (see
    /// [`Instance::out_of_bounds`]).
    fn check_real_bounds(&self, v: &Variable, x: f64) -> FmiResult {
        if let Kind::Real { min, max, unit, .. } = v.kind {
            // Formatted only for the message: this check runs on every communication step.
            let unit = || unit.map(|u| format!(" {u}")).unwrap_or_default();
            if let Some(min) = min {
                if x < min {
                    let unit = unit();
                    return Err(self.out_of_bounds(format!(
                        "{} = {x}{unit} is below its minimum {min}{unit}",
                        v.name
                    )));
                }
            }
            if let Some(max) = max {
                if x > max {
                    let unit = unit();
                    return Err(self.out_of_bounds(format!(
                        "{} = {x}{unit} is above its maximum {max}{unit}",
                        v.name
                    )));
                }
            }
        }
        Ok(())
    }

    /// A value outside its variable's min/max, refused with nothing changed. FMI 3.0 gives this
    /// case to `fmi3Discard` (section 2.2.3: "examples for usage of fmi3Discard are handling of
    /// min/max violation"), so the run may go on; FMI 2.0 gives `fmi2Discard` no role in setting
    /// values (section 2.1.3), so there it is `fmi2Error` and the instance enters state Error.
    #[cold]
    fn out_of_bounds(&self, message: String) -> FmiError {
        if self.iface.is_fmi3() {
            FmiError::discard(message)
        } else {
            FmiError::error(message)
        }
    }

    /// `fmi2SetInteger`.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> FmiResult {
        Self::check_pairs(vrs, values)?;
        for &vr in vrs {
            self.check_settable(self.lookup_typed(vr, VarType::Integer)?)?;
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            let v = self.lookup(vr)?;
            if let Kind::Integer { min, max, .. } = v.kind {
                if let Some(min) = min {
                    if x < min {
                        return Err(self.out_of_bounds(format!(
                            "{} = {x} is below its minimum {min}",
                            v.name
                        )));
                    }
                }
                if let Some(max) = max {
                    if x > max {
                        return Err(self.out_of_bounds(format!(
                            "{} = {x} is above its maximum {max}",
                            v.name
                        )));
                    }
                }
            }
        }
        self.apply_all(vrs, values, |m, vr, x| m.set_integer(vr, x))
    }

    /// `fmi2SetBoolean`: any nonzero value is `true` (C convention; `fmi2True` is 1).
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> FmiResult {
        Self::check_pairs(vrs, values)?;
        for &vr in vrs {
            let v = self.lookup_typed(vr, VarType::Boolean)?;
            self.check_settable(v)?;
        }
        let bools: Vec<bool> = values.iter().map(|&x| x != 0).collect();
        self.apply_all(vrs, &bools, |m, vr, x| m.set_boolean(vr, x))
    }

    /// `fmi2SetRealInputDerivatives`: only Real inputs, `order` 1, finite values, and only
    /// when the model can interpolate inputs.
    pub fn set_real_input_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> FmiResult {
        Self::check_pairs(vrs, values)?;
        Self::check_pairs(vrs, orders)?;
        let info = M::info();
        for ((&vr, &order), &x) in vrs.iter().zip(orders).zip(values) {
            let v = self.lookup_typed(vr, VarType::Real)?;
            if v.causality != Causality::Input {
                return Err(FmiError::error(format!(
                    "variable {} has causality {}; input derivatives can only be set for inputs",
                    v.name,
                    causality_name(v.causality)
                )));
            }
            if !info.can_interpolate_inputs {
                return Err(FmiError::error(format!(
                    "cannot set the derivative of {}: the FMU does not interpolate inputs (canInterpolateInputs=false)",
                    v.name
                )));
            }
            if order != 1 {
                return Err(FmiError::error(format!(
                    "order {order} of the derivative of {} is not supported (only 1)",
                    v.name
                )));
            }
            if !x.is_finite() {
                return Err(FmiError::error(format!(
                    "derivative of {} = {x} is not finite",
                    v.name
                )));
            }
        }
        let triples: Vec<(i32, f64)> = orders.iter().copied().zip(values.iter().copied()).collect();
        // Not the in-place path of input values: a model may bound input derivatives beyond
        // what the table states (the Gearbox refuses |du/dt| > 1e12 N·m/s), so several are set
        // on a copy that replaces the model only when every one was accepted.
        self.apply_checked(vrs, &triples, false, |m, vr, (order, x)| {
            m.set_input_derivative(vr, order, x)
        })
    }

    /// `fmi2GetRealOutputDerivatives`: only Real outputs, `1 <= order <= max`.
    pub fn get_real_output_derivatives(
        &self,
        vrs: &[u32],
        orders: &[i32],
        out: &mut [f64],
    ) -> FmiResult {
        Self::check_pairs(vrs, out)?;
        Self::check_pairs(vrs, orders)?;
        let max = M::info().max_output_derivative_order;
        let mut vals = Vec::with_capacity(vrs.len());
        for (&vr, &order) in vrs.iter().zip(orders) {
            let v = self.lookup_typed(vr, VarType::Real)?;
            if v.causality != Causality::Output {
                return Err(FmiError::error(format!(
                    "variable {} has causality {}; output derivatives exist only for outputs",
                    v.name,
                    causality_name(v.causality)
                )));
            }
            if order < 1 || i64::from(order) > i64::from(max) {
                return Err(FmiError::error(format!(
                    "order {order} of the derivative of {} is outside 1..={max} (maxOutputDerivativeOrder)",
                    v.name
                )));
            }
            vals.push(
                self.model
                    .output_derivative(vr, order)
                    .map_err(|e| with_name(v, e))?,
            );
        }
        out.copy_from_slice(&vals);
        Ok(())
    }
}

#[cold]
fn pair_mismatch(vrs: usize, values: usize) -> FmiError {
    FmiError::error(format!("{vrs} value references but {values} values"))
}

pub(super) fn with_name(v: &Variable, e: ModelError) -> FmiError {
    let mut e = FmiError::from(e);
    if !e.message.contains(v.name) {
        e.message = format!("{}: {}", v.name, e.message);
    }
    e
}

/// A Real value for variable `v` is finite (NaN and infinities are illegal arguments).
fn check_finite(v: &Variable, x: f64) -> FmiResult {
    if !x.is_finite() {
        return Err(FmiError::error(format!("{} = {x} is not finite", v.name)));
    }
    Ok(())
}

//! Consistency checks of a model's variable table and info, and the FMI 2.0 rules for the
//! `initial` attribute.

use std::collections::HashSet;

use crate::table::{causality_name, variability_name};
use crate::table::{Causality, Initial, Kind, VarType, Variability, Variable, STRING_MAX_BYTES};
use crate::Model;

/// The `initial` the standard assumes when the table gives none (`None`: the attribute is not
/// allowed, as for inputs).
pub fn default_initial(causality: Causality, variability: Variability) -> Option<Initial> {
    use Causality as C;
    use Variability as V;
    match (causality, variability) {
        (C::Input, _) => None,
        (C::Parameter, _) => Some(Initial::Exact),
        (C::Output | C::Local, V::Constant) => Some(Initial::Exact),
        (C::CalculatedParameter | C::Output | C::Local, _) => Some(Initial::Calculated),
    }
}

/// The `initial` of a variable: the table's or the default.
pub fn effective_initial(v: &Variable) -> Option<Initial> {
    v.initial
        .or_else(|| default_initial(v.causality, v.variability))
}

fn allowed_initials(causality: Causality, variability: Variability) -> &'static [Initial] {
    use Causality as C;
    use Initial as I;
    use Variability as V;
    match (causality, variability) {
        (C::Input, _) => &[],
        (C::Parameter, _) => &[I::Exact],
        (C::Output | C::Local, V::Constant) => &[I::Exact],
        (C::CalculatedParameter, _) | (C::Local, V::Fixed | V::Tunable) => {
            &[I::Calculated, I::Approx]
        }
        (C::Output | C::Local, _) => &[I::Calculated, I::Exact, I::Approx],
    }
}

fn combination_valid(causality: Causality, variability: Variability) -> bool {
    use Causality as C;
    use Variability as V;
    !matches!(
        (causality, variability),
        (
            C::Parameter | C::CalculatedParameter,
            V::Constant | V::Discrete | V::Continuous
        ) | (C::Input, V::Constant | V::Fixed | V::Tunable)
            | (C::Output, V::Fixed | V::Tunable)
    )
}

fn is_c_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// Check the table and info of `M`: unique value references and names, non-empty descriptions,
/// every Real unit declared, causality/variability/initial combinations allowed by FMI 2.0,
/// start values present exactly when required and within min/max, `depends_on` naming inputs,
/// finite numbers, a valid model identifier and default experiment. Returns every problem.
pub fn check_table<M: Model>() -> Result<(), Vec<String>> {
    let info = M::info();
    let vars = M::variables();
    let mut problems = Vec::new();
    let mut p = |s: String| problems.push(s);

    if !is_c_identifier(info.model_identifier) {
        p(format!(
            "modelIdentifier \"{}\" is not a C identifier",
            info.model_identifier
        ));
    }
    if info.model_name.is_empty() {
        p("modelName is empty".into());
    }
    let de = info.default_experiment;
    if !(de.start_time.is_finite() && de.stop_time.is_finite() && de.start_time < de.stop_time) {
        p(format!(
            "default experiment: startTime {} must be < stopTime {}",
            de.start_time, de.stop_time
        ));
    }
    if !(de.step_size.is_finite() && de.step_size > 0.0) {
        p(format!(
            "default experiment: stepSize {} must be > 0",
            de.step_size
        ));
    }
    let mut unit_names = HashSet::new();
    for u in info.units {
        if u.name.is_empty() || !unit_names.insert(u.name) {
            p(format!("unit \"{}\" is empty or declared twice", u.name));
        }
        if !(u.factor.is_finite() && u.factor != 0.0) {
            p(format!(
                "unit {}: factor {} must be finite and nonzero",
                u.name, u.factor
            ));
        }
    }
    if vars.is_empty() {
        p("the variable table is empty".into());
    }
    let mut vrs = HashSet::new();
    let mut names = HashSet::new();
    for v in vars {
        let n = v.name;
        if n.is_empty() || n.trim() != n {
            p(format!(
                "variable name \"{n}\" is empty or has surrounding blanks"
            ));
        }
        if !names.insert(n) {
            p(format!("variable name {n} is used twice"));
        }
        if !vrs.insert(v.value_reference) {
            p(format!(
                "value reference {} of {n} is used twice",
                v.value_reference
            ));
        }
        if v.description.trim().is_empty() {
            p(format!("{n} has no description"));
        }
        if !combination_valid(v.causality, v.variability) {
            p(format!(
                "{n}: causality {} with variability {} is not allowed by FMI 2.0",
                causality_name(v.causality),
                variability_name(v.variability)
            ));
        }
        if v.variability == Variability::Continuous && !matches!(v.kind, Kind::Real { .. }) {
            p(format!("{n}: only Real variables can be continuous"));
        }
        if let Some(i) = v.initial {
            if !allowed_initials(v.causality, v.variability).contains(&i) {
                p(format!(
                    "{n}: initial {i:?} is not allowed for causality {} and variability {}",
                    causality_name(v.causality),
                    variability_name(v.variability)
                ));
            }
        }
        let has_start = match v.kind {
            Kind::Real { start, .. } => start.is_some(),
            Kind::Integer { start, .. } => start.is_some(),
            Kind::Boolean { start } => start.is_some(),
            Kind::String { start } => start.is_some(),
        };
        let needs_start = v.causality == Causality::Input
            || matches!(effective_initial(v), Some(Initial::Exact | Initial::Approx));
        if needs_start && !has_start {
            p(format!(
                "{n} needs a start value (causality {}, initial {:?})",
                causality_name(v.causality),
                effective_initial(v)
            ));
        }
        if !needs_start && has_start {
            p(format!(
                "{n} has initial calculated and must not have a start value"
            ));
        }
        match v.kind {
            Kind::Real {
                start,
                unit,
                min,
                max,
            } => {
                for (what, x) in [("start", start), ("min", min), ("max", max)] {
                    if let Some(x) = x {
                        if !x.is_finite() {
                            p(format!("{n}: {what} = {x} is not finite"));
                        }
                    }
                }
                if let (Some(lo), Some(hi)) = (min, max) {
                    if lo > hi {
                        p(format!("{n}: min {lo} > max {hi}"));
                    }
                }
                if let Some(s) = start {
                    if min.is_some_and(|lo| s < lo) || max.is_some_and(|hi| s > hi) {
                        p(format!("{n}: start {s} is outside [{min:?}, {max:?}]"));
                    }
                }
                if let Some(u) = unit {
                    if !unit_names.contains(u) {
                        p(format!(
                            "{n}: unit \"{u}\" is not declared in the model's units"
                        ));
                    }
                }
            }
            Kind::Integer { start, min, max } => {
                if let (Some(lo), Some(hi)) = (min, max) {
                    if lo > hi {
                        p(format!("{n}: min {lo} > max {hi}"));
                    }
                }
                if let Some(s) = start {
                    if min.is_some_and(|lo| s < lo) || max.is_some_and(|hi| s > hi) {
                        p(format!("{n}: start {s} is outside [{min:?}, {max:?}]"));
                    }
                }
            }
            Kind::Boolean { .. } => {}
            Kind::String { start } => {
                if let Some(s) = start {
                    if s.contains('\0') {
                        p(format!("{n}: start value contains a NUL byte"));
                    }
                    if s.len() > STRING_MAX_BYTES {
                        p(format!(
                            "{n}: start value of {} bytes is longer than {STRING_MAX_BYTES} bytes",
                            s.len()
                        ));
                    }
                }
            }
        }
        if !v.depends_on.is_empty()
            && !matches!(
                v.causality,
                Causality::Output | Causality::CalculatedParameter | Causality::Local
            )
        {
            p(format!(
                "{n}: only outputs, calculated parameters and locals have depends_on"
            ));
        }
        let mut seen = HashSet::new();
        for &d in v.depends_on {
            let is_state = info.continuous_states.iter().any(|s| s.state == d);
            match vars.iter().find(|w| w.value_reference == d) {
                Some(w) if w.causality == Causality::Input || is_state => {}
                Some(w) => p(format!(
                    "{n} depends on {} (value reference {d}), which is neither an input nor a continuous state",
                    w.name
                )),
                None => p(format!("{n} depends on unknown value reference {d}")),
            }
            if !seen.insert(d) {
                p(format!("{n} lists dependency {d} twice"));
            }
        }
    }
    let mut seen_states = HashSet::new();
    for (k, s) in info.continuous_states.iter().enumerate() {
        for (role, vr) in [("state", s.state), ("derivative", s.derivative)] {
            match vars.iter().find(|w| w.value_reference == vr) {
                Some(w)
                    if w.kind.var_type() == VarType::Real
                        && w.variability == Variability::Continuous => {}
                Some(w) => p(format!(
                    "continuous state {k}: {role} {} is not a continuous Real",
                    w.name
                )),
                None => p(format!(
                    "continuous state {k}: {role} value reference {vr} is not in the table"
                )),
            }
            if !seen_states.insert(vr) {
                p(format!(
                    "continuous state {k}: value reference {vr} is used twice"
                ));
            }
        }
        if !(s.nominal.is_finite() && s.nominal > 0.0) {
            p(format!(
                "continuous state {k}: nominal {} must be finite and > 0",
                s.nominal
            ));
        }
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(problems)
    }
}

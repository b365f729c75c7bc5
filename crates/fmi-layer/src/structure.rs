//! The model structure both versions' `modelDescription.xml` declare, from the table and
//! [`ModelInfo`](crate::table::ModelInfo), by value reference: which unknowns depend on which
//! knowns (inputs and continuous states), and which variables are initial unknowns. The FMI 2.0
//! writer turns the value references into indices, the FMI 3.0 writer keeps them.

use crate::check::effective_initial;
use crate::table::{Causality, Initial};
use crate::Model;

/// One unknown of `<ModelStructure>` with its dependencies.
#[derive(Debug, Clone, PartialEq)]
pub struct Unknown {
    /// Value reference of the unknown.
    pub vr: u32,
    /// Value references of the knowns it depends on directly, ascending by table row.
    pub dependencies: Vec<u32>,
    /// `"fixed"` for a linear model (the partial derivatives are constant after
    /// initialization), `"dependent"` otherwise.
    pub kind: &'static str,
}

fn row_of<M: Model>(vr: u32) -> Option<usize> {
    M::variables().iter().position(|v| v.value_reference == vr)
}

fn unknown<M: Model>(vr: u32, depends_on: &[u32]) -> Unknown {
    let mut deps: Vec<u32> = depends_on
        .iter()
        .copied()
        .filter(|&d| row_of::<M>(d).is_some())
        .collect();
    deps.sort_by_key(|&d| row_of::<M>(d));
    Unknown {
        vr,
        dependencies: deps,
        kind: if M::info().linear {
            "fixed"
        } else {
            "dependent"
        },
    }
}

/// The outputs, in table order, each with the inputs and states it depends on.
pub fn outputs<M: Model>() -> Vec<Unknown> {
    M::variables()
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| unknown::<M>(v.value_reference, v.depends_on))
        .collect()
}

/// The dependencies of unknown `vr` (an output or a state derivative), `None` for any other
/// value reference. The unknowns of `M` are built once per model type and thread, then looked
/// up: an importer asks for each unknown's dependencies in turn (FMI 3.0
/// `fmi3GetNumberOfVariableDependencies` and `fmi3GetVariableDependencies`, twice per unknown).
/// The cache is thread-local rather than static: its heap is freed with the thread, while heap
/// that only a static points to is lost when an importer `dlclose`s the FMU binary.
pub fn unknown_of<M: Model>(vr: u32) -> Option<Unknown> {
    use std::any::TypeId;
    use std::cell::RefCell;
    use std::rc::Rc;
    type Known = Vec<(TypeId, Rc<[Unknown]>)>;
    thread_local! {
        static KNOWN: RefCell<Known> = const { RefCell::new(Vec::new()) };
    }
    let id = TypeId::of::<M>();
    let all = KNOWN
        .try_with(|known| {
            let mut list = known.borrow_mut();
            match list.iter().find(|(t, _)| *t == id) {
                Some((_, all)) => Rc::clone(all),
                None => {
                    let all: Rc<[Unknown]> = outputs::<M>()
                        .into_iter()
                        .chain(derivatives::<M>())
                        .collect();
                    list.push((id, Rc::clone(&all)));
                    all
                }
            }
        })
        // During the thread's own teardown the cache is gone: build the list for this call.
        .unwrap_or_else(|_| {
            outputs::<M>()
                .into_iter()
                .chain(derivatives::<M>())
                .collect()
        });
    all.iter().find(|u| u.vr == vr).cloned()
}

/// The state derivatives, in the order of the continuous states, each with its dependencies.
pub fn derivatives<M: Model>() -> Vec<Unknown> {
    M::info()
        .continuous_states
        .iter()
        .filter_map(|s| {
            let v = M::variables()
                .iter()
                .find(|v| v.value_reference == s.derivative)?;
            Some(unknown::<M>(s.derivative, v.depends_on))
        })
        .collect()
}

/// The value reference of the state whose derivative `vr` is.
pub fn derivative_of<M: Model>(vr: u32) -> Option<u32> {
    M::info()
        .continuous_states
        .iter()
        .find(|s| s.derivative == vr)
        .map(|s| s.state)
}

/// The nominal of continuous state `vr`.
pub fn nominal_of<M: Model>(vr: u32) -> Option<f64> {
    M::info()
        .continuous_states
        .iter()
        .find(|s| s.state == vr)
        .map(|s| s.nominal)
}

/// The initial unknowns, in table order: outputs with `initial` approx or calculated, the
/// calculated parameters, and the continuous states and state derivatives whose `initial` is
/// approx or calculated.
pub fn initial_unknowns<M: Model>() -> Vec<u32> {
    let states = M::info().continuous_states;
    M::variables()
        .iter()
        .filter(|v| {
            let computed = matches!(
                effective_initial(v),
                Some(Initial::Approx | Initial::Calculated)
            );
            let is_state = states
                .iter()
                .any(|s| s.state == v.value_reference || s.derivative == v.value_reference);
            match v.causality {
                Causality::CalculatedParameter => true,
                Causality::Output => computed,
                _ => is_state && computed,
            }
        })
        .map(|v| v.value_reference)
        .collect()
}

/// The value reference of FMI 3.0's independent variable `time`: the smallest one the table does
/// not use (FMI 2.0 has no such variable).
pub fn time_value_reference<M: Model>() -> u32 {
    (0..)
        .find(|vr| M::variables().iter().all(|v| v.value_reference != *vr))
        .unwrap_or(u32::MAX)
}

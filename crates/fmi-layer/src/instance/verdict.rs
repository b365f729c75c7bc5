//! The value-reference index of the table ([`VrIndex`]) and the verdict cache of the Real
//! getters and setters ([`Verdict`]): an importer passes the same list on every step, and the
//! per-variable checks of a list are made once while the list and the state stay the same.

use crate::state::FmiState;
use crate::table::{Causality, Kind, Variable};
use crate::Model;

/// Value reference → row of the variable table: a direct array when the value references are
/// small (the usual case), a sorted list otherwise.
#[derive(Debug, Clone)]
pub(super) enum VrIndex {
    /// `rows[vr]` is the row, or `u32::MAX` when `vr` is unknown.
    Dense(Vec<u32>),
    /// (value reference, row), sorted by value reference.
    Sorted(Vec<(u32, usize)>),
}

impl VrIndex {
    /// Largest value reference for which the direct array is used.
    const DENSE_LIMIT: u32 = 1 << 16;

    pub(super) fn new(vars: &[Variable]) -> Self {
        let max = vars.iter().map(|v| v.value_reference).max().unwrap_or(0);
        if max < Self::DENSE_LIMIT {
            let mut rows = vec![u32::MAX; max as usize + 1];
            for (i, v) in vars.iter().enumerate() {
                rows[v.value_reference as usize] = i as u32;
            }
            VrIndex::Dense(rows)
        } else {
            let mut pairs: Vec<(u32, usize)> = vars
                .iter()
                .enumerate()
                .map(|(i, v)| (v.value_reference, i))
                .collect();
            pairs.sort_unstable();
            VrIndex::Sorted(pairs)
        }
    }

    pub(super) fn row(&self, vr: u32) -> Option<usize> {
        match self {
            VrIndex::Dense(rows) => rows
                .get(vr as usize)
                .filter(|&&r| r != u32::MAX)
                .map(|&r| r as usize),
            VrIndex::Sorted(pairs) => pairs
                .binary_search_by_key(&vr, |&(r, _)| r)
                .ok()
                .map(|k| pairs[k].1),
        }
    }
}

/// Longest value-reference list whose verdict [`Verdict`] remembers.
const VERDICT_MAX: usize = 16;

/// A value-reference list that passed the per-variable checks of a get or set of Reals (known,
/// of type Real, readable or settable in `state`), with what those checks found: the table row
/// of each variable, the model's slot of each ([`Model::real_slot`]) and, for a set, the bounds
/// each value must lie within. An importer passes the same list on every communication step;
/// while the list and the state are the same, the verdict stands: the per-variable checks are
/// not repeated, only the checks on the values themselves (finite, within min/max, against the
/// bounds kept here, which are the table's), and the model gets slots, not value references.
#[derive(Debug, Clone, Copy)]
pub(super) struct Verdict {
    pub(super) state: FmiState,
    pub(super) len: usize,
    pub(super) vrs: [u32; VERDICT_MAX],
    pub(super) rows: [u32; VERDICT_MAX],
    /// `Model::real_slot` of each variable; meaningful when `slotted`.
    pub(super) slots: [u16; VERDICT_MAX],
    /// Every variable has a slot.
    pub(super) slotted: bool,
    /// Every variable is an input (a set may then go in place, without a copy of the model).
    pub(super) only_inputs: bool,
    /// A set's bounds: the table's min (−∞ where it has none) and max (+∞).
    pub(super) min: [f64; VERDICT_MAX],
    pub(super) max: [f64; VERDICT_MAX],
}

impl Verdict {
    /// The verdict on `vrs` (every one a Real of the table, already checked) in `state`;
    /// `None` for a list longer than [`VERDICT_MAX`].
    pub(super) fn new<M: Model>(state: FmiState, vrs: &[u32], index: &VrIndex) -> Option<Verdict> {
        if vrs.len() > VERDICT_MAX {
            return None;
        }
        let mut v = Verdict {
            state,
            len: vrs.len(),
            vrs: [0; VERDICT_MAX],
            rows: [0; VERDICT_MAX],
            slots: [0; VERDICT_MAX],
            slotted: true,
            only_inputs: true,
            min: [f64::NEG_INFINITY; VERDICT_MAX],
            max: [f64::INFINITY; VERDICT_MAX],
        };
        v.vrs[..vrs.len()].copy_from_slice(vrs);
        for (i, &vr) in vrs.iter().enumerate() {
            let row = index.row(vr)?;
            let var = &M::variables()[row];
            v.rows[i] = row as u32;
            match M::real_slot(vr) {
                Some(slot) => v.slots[i] = slot,
                None => v.slotted = false,
            }
            v.only_inputs &= var.causality == Causality::Input;
            if let Kind::Real { min, max, .. } = var.kind {
                v.min[i] = min.unwrap_or(f64::NEG_INFINITY);
                v.max[i] = max.unwrap_or(f64::INFINITY);
            }
        }
        Some(v)
    }

    /// Whether the verdict is on this list in this state. Compared without a branch per
    /// element: the lists are short and the answer is almost always yes.
    #[inline]
    pub(super) fn holds_for(&self, state: FmiState, vrs: &[u32]) -> bool {
        if self.state != state || self.len != vrs.len() {
            return false;
        }
        // Four at a time (one SSE2 compare), then the rest.
        let ours = &self.vrs[..self.len];
        let (ours4, ours_rest) = ours.split_at(ours.len() / 4 * 4);
        let (theirs4, theirs_rest) = vrs.split_at(ours4.len());
        let mut diff = [0u32; 4];
        for (a, b) in ours4.chunks_exact(4).zip(theirs4.chunks_exact(4)) {
            for ((d, x), y) in diff.iter_mut().zip(a).zip(b) {
                *d |= x ^ y;
            }
        }
        for (x, y) in ours_rest.iter().zip(theirs_rest) {
            diff[0] |= x ^ y;
        }
        diff == [0; 4]
    }

    /// Whether every value is finite and within its bounds (what
    /// the setter's value checks accept), without a branch per value.
    #[inline]
    pub(super) fn values_in_bounds(&self, values: &[f64]) -> bool {
        values
            .iter()
            .zip(&self.min[..self.len])
            .zip(&self.max[..self.len])
            .fold(true, |ok, ((&x, &lo), &hi)| {
                ok & x.is_finite() & (x >= lo) & (x <= hi)
            })
    }
}

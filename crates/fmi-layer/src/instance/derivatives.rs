//! Partial derivatives: `fmi2GetDirectionalDerivative` / `fmi3GetDirectionalDerivative` and
//! `fmi3GetAdjointDerivative`, every unknown and known checked first.

use super::values::with_name;
use super::Instance;
use crate::status::{FmiError, FmiResult};
use crate::table::{Causality, VarType, Variable};
use crate::Model;

impl<M: Model> Instance<M> {
    // ---- Partial derivatives ----------------------------------------------------------

    /// Whether `v` may be an unknown of a directional derivative on this interface: an
    /// output, or (Model Exchange) a state derivative.
    fn check_unknown(&self, vr: u32) -> FmiResult<&'static Variable> {
        let v = self.lookup_typed(vr, VarType::Real)?;
        let is_derivative = M::info()
            .continuous_states
            .iter()
            .any(|s| s.derivative == vr);
        if v.causality == Causality::Output || (self.iface.is_me() && is_derivative) {
            return Ok(v);
        }
        Err(FmiError::error(format!(
            "{} cannot be an unknown of a partial derivative on {}: only outputs{}",
            v.name,
            self.iface.name(),
            if self.iface.is_me() {
                " and state derivatives"
            } else {
                ""
            }
        )))
    }

    /// Whether `v` may be a known: an input, or (Model Exchange) a continuous state.
    fn check_known(&self, vr: u32) -> FmiResult<&'static Variable> {
        let v = self.lookup_typed(vr, VarType::Real)?;
        let is_state = M::info().continuous_states.iter().any(|s| s.state == vr);
        if v.causality == Causality::Input || (self.iface.is_me() && is_state) {
            return Ok(v);
        }
        Err(FmiError::error(format!(
            "{} cannot be a known of a partial derivative on {}: only inputs{}",
            v.name,
            self.iface.name(),
            if self.iface.is_me() {
                " and continuous states"
            } else {
                ""
            }
        )))
    }

    /// The partial derivatives J[i][j] = ∂unknowns[i]/∂knowns[j], every pair checked first.
    fn jacobian(&self, unknowns: &[u32], knowns: &[u32]) -> FmiResult<Vec<f64>> {
        if !M::info().provides_directional_derivative {
            return Err(FmiError::error(
                "the FMU does not provide partial derivatives (providesDirectionalDerivative=false)",
            ));
        }
        for &u in unknowns {
            self.check_unknown(u)?;
        }
        for &k in knowns {
            self.check_known(k)?;
        }
        let mut jac = Vec::with_capacity(unknowns.len() * knowns.len());
        for &u in unknowns {
            for &k in knowns {
                let v = self.lookup(u)?;
                jac.push(
                    self.model
                        .partial_derivative(u, k)
                        .map_err(|e| with_name(v, e))?,
                );
            }
        }
        Ok(jac)
    }

    /// `fmi2GetDirectionalDerivative` / `fmi3GetDirectionalDerivative`:
    /// `sensitivity[i] = Σ_j ∂unknowns[i]/∂knowns[j] · seed[j]`, exact for a linear model.
    pub fn directional_derivative(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        sensitivity: &mut [f64],
    ) -> FmiResult {
        Self::check_pairs(knowns, seed)?;
        Self::check_pairs(unknowns, sensitivity)?;
        Self::check_seed(seed)?;
        let jac = self.jacobian(unknowns, knowns)?;
        for (i, out) in sensitivity.iter_mut().enumerate() {
            let row = &jac[i * knowns.len()..(i + 1) * knowns.len()];
            *out = row.iter().zip(seed).map(|(j, s)| j * s).sum();
        }
        Ok(())
    }

    /// `fmi3GetAdjointDerivative`: `sensitivity[j] = Σ_i seed[i] · ∂unknowns[i]/∂knowns[j]`,
    /// the transposed product.
    pub fn adjoint_derivative(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        sensitivity: &mut [f64],
    ) -> FmiResult {
        Self::check_pairs(unknowns, seed)?;
        Self::check_pairs(knowns, sensitivity)?;
        Self::check_seed(seed)?;
        let jac = self.jacobian(unknowns, knowns)?;
        for (j, out) in sensitivity.iter_mut().enumerate() {
            *out = seed
                .iter()
                .enumerate()
                .map(|(i, s)| s * jac[i * knowns.len() + j])
                .sum();
        }
        Ok(())
    }

    fn check_seed(seed: &[f64]) -> FmiResult {
        match seed.iter().position(|s| !s.is_finite()) {
            Some(i) => Err(FmiError::error(format!(
                "seed[{i}] = {} is not finite",
                seed[i]
            ))),
            None => Ok(()),
        }
    }
}

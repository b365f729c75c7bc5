//! Natural frequencies of the chain (paper eq. 25).

use nalgebra::DMatrix;

/// Eq. 25: natural frequencies (−ω² J + K) φ = 0 in Hz, ascending, the rigid-body 0 first.
///
/// Works in rigid-relative coordinates (`mass`, `stiffness` from
/// [`super::system::StateSpace`], stiffness with a zero first row and column). The rigid mode is
/// exactly 0; the elastic modes satisfy (M φ)_0 = 0, which eliminates q_0 and leaves the symmetric
/// definite problem K_rr φ_r = ω² S φ_r with the Schur complement S = M_rr − M_r0 M_0r / M_00,
/// solved as the symmetric eigenproblem of L⁻¹ K_rr L⁻ᵀ with S = L Lᵀ.
pub fn natural_frequencies_hz(mass: &DMatrix<f64>, stiffness: &DMatrix<f64>) -> Vec<f64> {
    let n = mass.nrows();
    let mut out = vec![0.0];
    if n < 2 {
        return out;
    }
    let m = n - 1;
    let m_rr = mass.view((1, 1), (m, m));
    let m_r0 = mass.view((1, 0), (m, 1));
    let schur = m_rr - m_r0 * m_r0.transpose() / mass[(0, 0)];
    let k_rr = stiffness.view((1, 1), (m, m)).clone_owned();
    let Some(chol) = schur.cholesky() else {
        return vec![f64::NAN; n];
    };
    let l = chol.l();
    let Some(l_inv) = l.clone().try_inverse() else {
        return vec![f64::NAN; n];
    };
    let sym = &l_inv * k_rr * l_inv.transpose();
    let sym = (&sym + sym.transpose()) * 0.5;
    let eig = sym.symmetric_eigenvalues();
    let mut freqs: Vec<f64> = eig
        .iter()
        .map(|&lam| lam.max(0.0).sqrt() / (2.0 * std::f64::consts::PI))
        .collect();
    freqs.sort_by(|a, b| a.total_cmp(b));
    out.extend(freqs);
    out
}

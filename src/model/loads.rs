//! External loads of the chain.

/// Eq. 8 (corrected constant): generator torque T = 60000/(2π) · P/n [N·m] for power `p_kw` [kW]
/// at speed `n_rpm` [rpm]. The paper prints 9500; the exact constant is 60000/2π ≈ 9549.3.
pub fn generator_torque_eq8(p_kw: f64, n_rpm: f64) -> f64 {
    60000.0 / (2.0 * std::f64::consts::PI) * p_kw / n_rpm
}

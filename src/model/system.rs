//! The chain as a first-order state-space system in rigid-relative coordinates.
//!
//! Absolute angles grow without bound while the deflections stay ~1e-4 rad, so the state is
//! q = [θ_rotor, d_1, …, d_{n−1}] with θ = s θ_rotor + d (d_0 = 0): θ = T q, T = [s | e_1 … e_{n−1}].
//! In these coordinates the stiffness matrix Tᵀ K T has an exactly zero first row and column
//! (K s = 0 is used exactly, not through rounding), so the rotor angle never feeds the dynamics
//! and every output is computed from the deflections d.

use nalgebra::{DMatrix, DVector};

use super::chain::Chain;
use super::modal;
use super::params::ParameterError;
use crate::solver::kernel::Kernel;

/// Largest natural angular frequency the model accepts [rad/s] (1.6e8 Hz): beyond it the
/// inertias are too small or the stiffnesses too large for double precision to resolve.
pub const OMEGA_LIMIT: f64 = 1e9;

/// Index of each output in [`Outputs::as_array`] order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Output {
    /// δ = θ_gen − N θ_rotor [rad].
    Delta = 0,
    /// Quasi-static part of δ [rad].
    DeltaSync = 1,
    /// Free-vibration part δ − δ_sync [rad].
    DeltaVib = 2,
    /// Sun-shaft torque M [N·m].
    M = 3,
    /// Sun-gear angular acceleration [rad/s²].
    AlphaSun = 4,
    /// Rotor speed [rad/s].
    OmegaRotor = 5,
    /// Generator speed [rad/s].
    OmegaGen = 6,
}

/// Number of outputs.
pub const N_OUTPUTS: usize = 7;

/// Rows of the padded output map: [`N_OUTPUTS`] rounded up to whole 4-wide vectors, so that
/// each column of C is two AVX2 vectors (four SSE2 ones); the padding row is zero.
const OUTPUT_LANES: usize = 8;

impl Output {
    /// All outputs in order.
    pub const ALL: [Output; N_OUTPUTS] = [
        Output::Delta,
        Output::DeltaSync,
        Output::DeltaVib,
        Output::M,
        Output::AlphaSun,
        Output::OmegaRotor,
        Output::OmegaGen,
    ];
}

/// The state part C x of every output at one state ([`StateSpace::state_part`]), in
/// [`Output`] order (and a padding lane): what the outputs of that state share whatever the
/// inputs are.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StatePart([f64; OUTPUT_LANES]);

/// The outputs of the model at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Outputs {
    /// δ = θ_gen − N θ_rotor [rad] (eq. 19, at the generator shaft).
    pub delta: f64,
    /// δ_sync: δ of the quasi-static solution under the present inputs [rad] (eq. 23, corrected).
    pub delta_sync: f64,
    /// δ_vib = δ − δ_sync [rad] (eq. 23, corrected).
    pub delta_vib: f64,
    /// Sun-shaft torque M = k_s (θ_sun − θ_4) [N·m] (eq. 24).
    pub m: f64,
    /// Sun-gear angular acceleration [rad/s²].
    pub alpha_sun: f64,
    /// Rotor speed [rad/s].
    pub omega_rotor: f64,
    /// Generator speed [rad/s].
    pub omega_gen: f64,
}

impl Outputs {
    /// The outputs from an array in [`Output`] order.
    pub fn from_array(y: [f64; N_OUTPUTS]) -> Self {
        Self {
            delta: y[0],
            delta_sync: y[1],
            delta_vib: y[2],
            m: y[3],
            alpha_sun: y[4],
            omega_rotor: y[5],
            omega_gen: y[6],
        }
    }

    /// Outputs in [`Output`] order.
    pub fn as_array(&self) -> [f64; N_OUTPUTS] {
        [
            self.delta,
            self.delta_sync,
            self.delta_vib,
            self.m,
            self.alpha_sun,
            self.omega_rotor,
            self.omega_gen,
        ]
    }
}

/// The chain as x' = A x + B u, y = C x + D u, with x = [q, q'] and u = (Q1, Q2).
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    /// Degrees of freedom n (the state has 2n entries).
    pub dof: usize,
    /// Mass matrix Tᵀ J T in rigid-relative coordinates.
    pub mass: DMatrix<f64>,
    /// Stiffness matrix Tᵀ K T, first row and column exactly zero.
    pub stiffness: DMatrix<f64>,
    /// Input map Tᵀ B.
    pub input_map: DMatrix<f64>,
    /// System matrix A (2n × 2n); its first column is exactly zero.
    pub a: DMatrix<f64>,
    /// Input matrix B (2n × 2).
    pub b: DMatrix<f64>,
    /// Output matrix C (outputs × 2n), rows in [`Output`] order.
    pub c: DMatrix<f64>,
    /// Feed-through D (outputs × 2), rows in [`Output`] order.
    pub d: DMatrix<f64>,
    /// Cᵀ (2n × outputs): column r is output r's row of C, contiguous in memory.
    c_rows: DMatrix<f64>,
    /// C column by column, each padded to [`OUTPUT_LANES`] rows: the layout
    /// [`StateSpace::outputs_on`] runs the seven sums side by side in.
    c_lanes: Vec<[f64; OUTPUT_LANES]>,
    /// D column by column (one per input), padded like `c_lanes`.
    d_lanes: [[f64; OUTPUT_LANES]; 2],
    /// Quasi-static deflection per unit input: q_static = S u (with q_static\[0\] = 0), n × 2.
    pub quasi_static: DMatrix<f64>,
    /// Natural frequencies (eq. 25) [Hz], ascending, the rigid-body 0 first.
    pub natural_frequencies_hz: Vec<f64>,
    /// Rigid shape s.
    pub shape: DVector<f64>,
}

/// The state part of the output equation, C x, over the padded columns of C (`c[k]` is column
/// k): every output's sum in index order from the first product (c_0 x_0 + c_1 x_1 + …), all
/// lanes side by side. `#[inline(always)]` so that [`Kernel::run`] compiles it for each kernel.
#[inline(always)]
fn state_map(c: &[[f64; OUTPUT_LANES]], x: &[f64]) -> [f64; OUTPUT_LANES] {
    let mut y = [0.0; OUTPUT_LANES];
    let mut columns = c.iter().zip(x);
    if let Some((col, &xk)) = columns.next() {
        for (yr, c) in y.iter_mut().zip(col) {
            *yr = c * xk;
        }
    }
    for (col, &xk) in columns {
        for (yr, c) in y.iter_mut().zip(col) {
            *yr += c * xk;
        }
    }
    y
}

/// Row vector Tᵀ f of a functional f over θ, given that f·s = `along_shape` exactly.
fn to_relative(f: &DVector<f64>, along_shape: f64) -> DVector<f64> {
    let mut out = f.clone();
    out[0] = along_shape;
    out
}

impl StateSpace {
    /// Assemble the state-space form of `chain` with damping C = β K. Parameters that are
    /// valid one by one can still combine into a chain double precision cannot resolve (a mass
    /// matrix that is not numerically positive definite, frequencies beyond [`OMEGA_LIMIT`]);
    /// that is an error naming what is out of range.
    pub fn new(chain: &Chain, beta: f64) -> Result<Self, ParameterError> {
        let n = chain.dof();
        let s = &chain.shape;
        let mut t = DMatrix::identity(n, n);
        t.set_column(0, s);
        let j = chain.inertia_matrix();
        let mass = t.transpose() * &j * &t;
        let k_abs = chain.stiffness_matrix();
        let mut stiffness = k_abs.clone();
        stiffness.row_mut(0).fill(0.0);
        stiffness.column_mut(0).fill(0.0);
        let input_map = t.transpose() * &chain.input_map;

        let mass_inv = mass
            .clone()
            .cholesky()
            .map(|c| c.inverse())
            .unwrap_or_else(|| {
                mass.clone()
                    .try_inverse()
                    .unwrap_or_else(|| DMatrix::zeros(n, n))
            });
        let mk = &mass_inv * &stiffness;
        let mb = &mass_inv * &input_map;
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        a.view_mut((0, n), (n, n))
            .copy_from(&DMatrix::identity(n, n));
        a.view_mut((n, 0), (n, n)).copy_from(&(-&mk));
        a.view_mut((n, n), (n, n)).copy_from(&(-beta * &mk));
        a.column_mut(0).fill(0.0);
        let mut b = DMatrix::zeros(2 * n, 2);
        b.view_mut((n, 0), (n, 2)).copy_from(&mb);

        // Quasi-static solution: rigid acceleration a = (Tᵀ B u)_0 / M_00 carried by the
        // deflections d_r = K_rr⁻¹ ((Tᵀ B u)_r − M_r0 a).
        let mut quasi_static = DMatrix::zeros(n, 2);
        if n > 1 {
            let k_rr = stiffness.view((1, 1), (n - 1, n - 1)).clone_owned();
            let accel = input_map.row(0) / mass[(0, 0)];
            let rhs = input_map.view((1, 0), (n - 1, 2)) - mass.view((1, 0), (n - 1, 1)) * &accel;
            if let Some(chol) = k_rr.cholesky() {
                quasi_static
                    .view_mut((1, 0), (n - 1, 2))
                    .copy_from(&chol.solve(&rhs));
            }
        }

        let delta = to_relative(&chain.delta_functional, 0.0);
        let torque =
            to_relative(&chain.springs[chain.sun_shaft].v, 0.0) * chain.sun_shaft_stiffness();
        let sun = to_relative(&chain.sun_functional, chain.sun_functional.dot(s));
        let gen = to_relative(&chain.gen_functional, chain.gen_functional.dot(s));

        let mut c = DMatrix::zeros(N_OUTPUTS, 2 * n);
        let mut d = DMatrix::zeros(N_OUTPUTS, 2);
        c.view_mut((Output::Delta as usize, 0), (1, n))
            .copy_from(&delta.transpose());
        d.row_mut(Output::DeltaSync as usize)
            .copy_from(&(delta.transpose() * &quasi_static));
        c.view_mut((Output::DeltaVib as usize, 0), (1, n))
            .copy_from(&delta.transpose());
        d.row_mut(Output::DeltaVib as usize)
            .copy_from(&(-(delta.transpose() * &quasi_static)));
        c.view_mut((Output::M as usize, 0), (1, n))
            .copy_from(&torque.transpose());
        // α_sun = sunᵀ q'' with q'' = M⁻¹ (Tᵀ B u − K q − β K q').
        let sun_row = sun.transpose() * &mass_inv;
        let sun_k = &sun_row * &stiffness;
        c.view_mut((Output::AlphaSun as usize, 0), (1, n))
            .copy_from(&(-&sun_k));
        c.view_mut((Output::AlphaSun as usize, n), (1, n))
            .copy_from(&(-beta * &sun_k));
        d.row_mut(Output::AlphaSun as usize)
            .copy_from(&(&sun_row * &input_map));
        c[(Output::OmegaRotor as usize, n)] = 1.0;
        c.view_mut((Output::OmegaGen as usize, n), (1, n))
            .copy_from(&gen.transpose());

        let natural_frequencies_hz = modal::natural_frequencies_hz(&mass, &stiffness);
        let c_rows = c.transpose();
        let lanes = |col: nalgebra::DVectorView<'_, f64>| {
            let mut lane = [0.0; OUTPUT_LANES];
            lane[..N_OUTPUTS].copy_from_slice(col.as_slice());
            lane
        };
        let c_lanes = (0..2 * n).map(|k| lanes(c.column(k))).collect();
        let d_lanes = [lanes(d.column(0)), lanes(d.column(1))];
        let f_max = natural_frequencies_hz.last().copied().unwrap_or(0.0);
        let finite = [&a, &b, &c, &d, &quasi_static]
            .iter()
            .all(|m| m.iter().all(|x| x.is_finite()));
        if !finite || !f_max.is_finite() || 2.0 * std::f64::consts::PI * f_max > OMEGA_LIMIT {
            return Err(ParameterError::new(
                "f[max]",
                format!("{f_max} Hz"),
                format!(
                    "is out of range (the fastest mode must stay below {:.3e} Hz): the inertias are too small or the stiffnesses too large",
                    OMEGA_LIMIT / (2.0 * std::f64::consts::PI)
                ),
            ));
        }
        Ok(Self {
            dof: n,
            mass,
            stiffness,
            input_map,
            a,
            b,
            c,
            d,
            c_rows,
            c_lanes,
            d_lanes,
            quasi_static,
            natural_frequencies_hz,
            shape: s.clone(),
        })
    }

    /// Number of states 2n.
    pub fn states(&self) -> usize {
        2 * self.dof
    }

    /// Largest natural angular frequency ω_max [rad/s].
    pub fn omega_max(&self) -> f64 {
        self.natural_frequencies_hz.last().copied().unwrap_or(0.0) * 2.0 * std::f64::consts::PI
    }

    /// All outputs for state `x` (2n entries) and inputs `u`, in one pass over the columns of
    /// C, on the portable kernel; each equals [`StateSpace::output`] bit for bit (the same sums
    /// in the same order).
    pub fn outputs(&self, x: &[f64], u: &[f64; 2]) -> Outputs {
        Outputs::from_array(self.outputs_on(Kernel::PORTABLE, x, u))
    }

    /// y = C x + D u, every output at once, in [`Output`] order, with C x computed on `kernel`
    /// ([`StateSpace::state_part`], then [`StateSpace::outputs_from`]). Each output equals
    /// [`StateSpace::output`] bit for bit on every kernel (`tests/kernels.rs`).
    pub fn outputs_on(&self, kernel: Kernel, x: &[f64], u: &[f64; 2]) -> [f64; N_OUTPUTS] {
        self.outputs_from(&self.state_part(kernel, x), u)
    }

    /// The state part C x of every output for state `x` (2n entries), computed on `kernel`: the
    /// seven sums run side by side (one SIMD lane each, column by column of C) and each adds its
    /// terms in index order from the first product, without fused multiply-add, so the result
    /// is the same on every kernel.
    pub fn state_part(&self, kernel: Kernel, x: &[f64]) -> StatePart {
        StatePart(kernel.run(|| state_map(&self.c_lanes, x)))
    }

    /// The outputs y = C x + D u from the state part C x of `state_part` and the inputs `u`:
    /// each output's C x, then its two terms of D u added in order, as [`StateSpace::output`]
    /// sums; δ_vib is δ − δ_sync, so that the parts add up exactly.
    #[inline]
    pub fn outputs_from(&self, state_part: &StatePart, u: &[f64; 2]) -> [f64; N_OUTPUTS] {
        let (cx, d) = (&state_part.0, &self.d_lanes);
        let mut y = [0.0; N_OUTPUTS];
        for (r, yr) in y.iter_mut().enumerate() {
            *yr = cx[r] + d[0][r] * u[0] + d[1][r] * u[1];
        }
        y[Output::DeltaVib as usize] = y[Output::Delta as usize] - y[Output::DeltaSync as usize];
        y
    }

    /// One output for state `x` (2n entries) and inputs `u`: y = C x + D u, summed in index
    /// order, the one evaluation every output path goes through.
    pub fn output(&self, which: Output, x: &[f64], u: &[f64; 2]) -> f64 {
        if which == Output::DeltaVib {
            // δ_vib is defined as δ − δ_sync: computed so, the parts add up exactly.
            return self.output(Output::Delta, x, u) - self.output(Output::DeltaSync, x, u);
        }
        let r = which as usize;
        let nx = self.states();
        self.affine(r, &self.c_rows.as_slice()[r * nx..(r + 1) * nx], x, u)
    }

    /// Output `r`'s row of C times x, plus its row of D times u, summed in index order from the
    /// first product (as [`StateSpace::outputs`] sums).
    #[inline(always)]
    fn affine(&self, r: usize, row: &[f64], x: &[f64], u: &[f64; 2]) -> f64 {
        let mut terms = row.iter().zip(x).map(|(c, x)| c * x);
        let first = terms.next().unwrap_or(0.0);
        let cx = terms.fold(first, |acc, t| acc + t);
        cx + self.d[(r, 0)] * u[0] + self.d[(r, 1)] * u[1]
    }

    /// First time derivative of an output, for inputs u ramping with slopes u̇:
    /// ẏ = C (A x + B u) + D u̇.
    pub fn output_rate(&self, which: Output, x: &DVector<f64>, u: &[f64; 2], du: &[f64; 2]) -> f64 {
        let xdot = self.derivative(x, u);
        // ẏ = C ẋ + D u̇: the output map applied to (ẋ, u̇).
        self.output(which, xdot.as_slice(), du)
    }

    /// State derivative A x + B u.
    pub fn derivative(&self, x: &DVector<f64>, u: &[f64; 2]) -> DVector<f64> {
        let mut xdot = &self.a * x;
        xdot += self.b.column(0) * u[0];
        xdot += self.b.column(1) * u[1];
        xdot
    }

    /// Kinetic plus elastic energy ½ q'ᵀ M q' + ½ qᵀ K q [J].
    pub fn energy(&self, x: &DVector<f64>) -> f64 {
        let n = self.dof;
        let q = x.rows(0, n);
        let v = x.rows(n, n);
        0.5 * (v.transpose() * &self.mass * v)[(0, 0)]
            + 0.5 * (q.transpose() * &self.stiffness * q)[(0, 0)]
    }

    /// The state of the quasi-static solution under `u`, with rotor angle `theta_rotor` and every
    /// shaft at its rigid speed for rotor speed `omega_rotor`.
    pub fn quasi_static_state(
        &self,
        u: &[f64; 2],
        theta_rotor: f64,
        omega_rotor: f64,
    ) -> DVector<f64> {
        let n = self.dof;
        let mut x = DVector::zeros(2 * n);
        let qs = &self.quasi_static * nalgebra::Vector2::new(u[0], u[1]);
        x.rows_mut(0, n).copy_from(&qs);
        x[0] = theta_rotor;
        x[n] = omega_rotor;
        x
    }
}

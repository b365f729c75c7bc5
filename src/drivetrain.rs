//! A running drive-train simulation: parameters, assembled model, state and inputs.

use std::cell::{Cell, RefCell};
use std::fmt;
use std::sync::Arc;

use nalgebra::DVector;

use crate::model::cache::Recent;
use crate::model::chain::Chain;
use crate::model::geometry::Ratios;
use crate::model::params::{ParameterError, Parameters, SolverKind};
use crate::model::system::{Output, Outputs, StatePart, StateSpace, N_OUTPUTS};
use crate::solver::exact::{self, DiscretisationCache};
use crate::solver::kernel::Kernel;
use crate::solver::modal::{ModalBasis, ModalCache};
use crate::solver::rk4;

/// How the exact solver (`solver = 1`) discretises a step; both are exact for held and ramping
/// inputs and agree to rounding (≤ 1e-12 of each output's scale, tested).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExactMethod {
    /// Closed-form steps of the modes of the classically damped chain (the default): a new step
    /// size costs n modes' scalar functions (see [`crate::solver::modal`]).
    Modal,
    /// The matrix exponential of the augmented system (see [`crate::solver::exact`]): the
    /// reference, and the method for a chain whose modal basis fails its check.
    MatrixExponential,
}

/// Why a simulation call was refused. The simulation is unchanged after any error.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// A parameter failed validation.
    Parameter(ParameterError),
    /// An input (or its slope) is not finite.
    Input {
        /// Interface name, e.g. `"Q1"` or `"der(Q1)"`.
        name: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// A step size that is not finite and positive.
    StepSize(f64),
    /// A step longer than the solver can take for this chain.
    StepTooLong {
        /// The rejected step [s].
        h: f64,
        /// The longest step the solver takes [s].
        limit: f64,
    },
    /// A step whose result leaves the range of the model (|state| ≤ [`STATE_LIMIT`], |Q| ≤
    /// [`INPUT_LIMIT`]); the state is left as it was.
    OutOfRange {
        /// The step [s].
        h: f64,
    },
    /// A state vector of the wrong length or with non-finite entries.
    State(String),
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Parameter(e) => e.fmt(f),
            Error::Input { name, value } => write!(
                f,
                "{name} = {value} must be finite and within ±{INPUT_LIMIT:e} (N.m, or N.m/s for a slope)"
            ),
            Error::StepSize(h) => write!(f, "step size h = {h} s must be finite and > 0"),
            Error::StepTooLong { h, limit } => write!(
                f,
                "step size h = {h} s is longer than the {limit:e} s this solver takes for the chain's fastest mode"
            ),
            Error::OutOfRange { h } => write!(
                f,
                "the step of h = {h} s would leave the model's range (|state| <= {STATE_LIMIT:e}, |Q| <= {INPUT_LIMIT:e} N.m); the state is unchanged"
            ),
            Error::State(why) => write!(f, "invalid state: {why}"),
        }
    }
}

impl std::error::Error for Error {}

impl From<ParameterError> for Error {
    fn from(e: ParameterError) -> Self {
        Error::Parameter(e)
    }
}

/// A drive-train simulation in rigid-relative coordinates.
///
/// The state is x = [θ_rotor, d_1 … d_{n−1}, ω_rotor, ḋ_1 … ḋ_{n−1}] with θ = s θ_rotor + d; see
/// [`crate::model::system`]. Inputs u = (Q1, Q2) [N·m] hold over a step, or ramp with the
/// slopes set by [`Drivetrain::set_input_slopes`].
#[derive(Debug, Clone)]
pub struct Drivetrain {
    params: Parameters,
    /// Everything computed from the parameters alone, shared by clones and by simulations of
    /// the same parameters on one thread (see [`assemble`]).
    model: Arc<Assembled>,
    method: ExactMethod,
    /// z = [x, u, u̇]: the state followed by the inputs, the vector the exact step multiplies.
    z: DVector<f64>,
    scratch: DVector<f64>,
    time: f64,
    modal_cache: ModalCache,
    cache: DiscretisationCache,
    /// The kernel the output equation runs on (the modal steps run on their basis's kernel;
    /// [`Drivetrain::set_kernel`] sets both).
    kernel: Kernel,
    /// The state part C x of the outputs of the present state once computed, `None` after any
    /// change of the state: the outputs between two steps take one evaluation of C x, however
    /// many values are read and inputs set.
    state_part: Cell<Option<StatePart>>,
}

/// The model of one parameter set: chain, state space, step limits and modal basis (the cache
/// of [`assemble`] keys it by its parameters).
#[derive(Debug, Clone)]
struct Assembled {
    chain: Chain,
    system: StateSpace,
    rho: f64,
    /// Longest step of the exact method [s] (see [`exact::max_step`]).
    exact_limit: f64,
    /// The modal basis, `None` where it fails its check (the matrix exponential is used then).
    modal: Option<ModalBasis>,
}

impl Assembled {
    fn new(params: &Parameters) -> Result<Self, Error> {
        let chain = Chain::from_parameters(params);
        let system = StateSpace::new(&chain, params.beta)?;
        check_output_bounds(&system)?;
        Ok(Self {
            rho: rk4::spectral_radius(&system, params.beta),
            exact_limit: exact::max_step(&system),
            modal: ModalBasis::new(&system, params.beta, Kernel::detect()),
            chain,
            system,
        })
    }
}

/// Interface names of the outputs, in [`Output::ALL`] order.
const OUTPUT_NAMES: [&str; 7] = [
    "delta",
    "delta_sync",
    "delta_vib",
    "M",
    "alpha_sun",
    "omega_rotor",
    "omega_gen",
];

/// Every output and its first derivative stays finite for all states within [`STATE_LIMIT`]
/// and inputs and slopes within [`INPUT_LIMIT`]: the bound Σ|C_rj| STATE_LIMIT +
/// Σ|D_rk| INPUT_LIMIT (and the same of C A, C B + D for the derivative) must be finite. Parameters
/// valid one by one can break it (a stiffness of 1e-300 N.m/rad makes the quasi-static
/// deflection per N.m 1e300 rad, so δ_sync overflows under any sizable torque: a fuzz finding);
/// that is a parameter error naming the output. The same bound on every state derivative
/// (Σ|A_ij| STATE_LIMIT + Σ|B_ik| INPUT_LIMIT) keeps Model Exchange's derivatives finite.
fn check_output_bounds(system: &StateSpace) -> Result<(), Error> {
    let (c, d, a, b) = (&system.c, &system.d, &system.a, &system.b);
    let ca = c * a;
    let cb = c * b;
    let row_sum =
        |m: &nalgebra::DMatrix<f64>, r: usize| m.row(r).iter().map(|v| v.abs()).sum::<f64>();
    let mut bounds = [0.0f64; 7];
    for (r, bound) in bounds.iter_mut().enumerate() {
        let value = row_sum(c, r) * STATE_LIMIT + row_sum(d, r) * INPUT_LIMIT;
        let rate = row_sum(&ca, r) * STATE_LIMIT + (row_sum(&cb, r) + row_sum(d, r)) * INPUT_LIMIT;
        *bound = value.max(rate);
    }
    // δ_vib = δ − δ_sync
    bounds[Output::DeltaVib as usize] =
        bounds[Output::Delta as usize] + bounds[Output::DeltaSync as usize];
    // The state derivatives A x + B u too (Model Exchange hands them to the importer).
    let derivative_bound = (0..a.nrows())
        .map(|i| row_sum(a, i) * STATE_LIMIT + row_sum(b, i) * INPUT_LIMIT)
        .fold(0.0f64, f64::max);
    if !(derivative_bound.is_finite() && derivative_bound < 1e300) {
        return Err(Error::Parameter(ParameterError::new(
            "der(x)",
            format!("{derivative_bound:e}"),
            format!(
                "could overflow: for states within {STATE_LIMIT:e} and inputs within {INPUT_LIMIT:e} N.m a state derivative reaches {derivative_bound:e}; some stiffness or inertia is too extreme"
            ),
        )));
    }
    for (r, bound) in bounds.iter().enumerate() {
        if !(bound.is_finite() && *bound < 1e300) {
            return Err(Error::Parameter(ParameterError::new(
                OUTPUT_NAMES[r],
                format!("{bound:e}"),
                format!(
                    "could overflow: for states within {STATE_LIMIT:e} and inputs within {INPUT_LIMIT:e} N.m the output or its derivative reaches {bound:e}; some stiffness or inertia is too extreme"
                ),
            )));
        }
    }
    Ok(())
}

thread_local! {
    /// The models of the last few parameter sets assembled on this thread (see
    /// [`crate::model::cache`]). Thread-local rather than a process-wide `static`: a thread-local
    /// with a destructor is freed when its thread ends and keeps the library mapped until then,
    /// whereas the heap a `static` points to is lost when an importer `dlclose`s the FMU
    /// (valgrind's life cycle in `scripts/robustness.sh` unloads it and counts that as a leak).
    static ASSEMBLED: RefCell<Recent<Parameters, Assembled, 8>> = const { RefCell::new(Recent::new()) };
}

/// The model of `params` (validated), shared with earlier simulations of equal parameters on
/// this thread (compared with `==`, so NaN never matches). Assembly is deterministic, so sharing
/// changes no result; it spares an importer (or a fuzzer) that instantiates, resets, restores or
/// initializes a few parameter sets over and over the eigenproblem and the matrices.
fn assemble(params: &Parameters) -> Result<Arc<Assembled>, Error> {
    if let Some(model) = ASSEMBLED.with(|cache| cache.borrow_mut().get(params)) {
        return Ok(model);
    }
    let model = Arc::new(Assembled::new(params)?);
    ASSEMBLED.with(|cache| cache.borrow_mut().insert(*params, Arc::clone(&model)));
    Ok(model)
}

impl Drivetrain {
    /// A simulation at t = 0 with zero inputs: validates `params`, assembles the model and starts
    /// every shaft at its rigid speed for `omega_rotor_start` (and, with `preload`, at the static
    /// deflection under zero load, i.e. none).
    pub fn new(params: Parameters) -> Result<Self, Error> {
        Self::with_inputs(params, [0.0, 0.0])
    }

    /// A simulation at t = 0 with inputs `u` = (Q1, Q2) [N·m]. With `params.preload` the chain
    /// starts at the quasi-static deflection under `u`, so it runs without a start-up transient.
    pub fn with_inputs(params: Parameters, u: [f64; 2]) -> Result<Self, Error> {
        params.validate()?;
        check_input("Q1", u[0])?;
        check_input("Q2", u[1])?;
        let model = assemble(&params)?;
        let method = if model.modal.is_some() {
            ExactMethod::Modal
        } else {
            ExactMethod::MatrixExponential
        };
        let nx = model.system.states();
        let mut sim = Self {
            params,
            model,
            method,
            z: DVector::zeros(nx + 4),
            scratch: DVector::zeros(nx),
            time: 0.0,
            modal_cache: ModalCache::new(),
            cache: DiscretisationCache::new(),
            kernel: Kernel::detect(),
            state_part: Cell::new(None),
        };
        sim.z[nx] = u[0];
        sim.z[nx + 1] = u[1];
        sim.reset_state(0.0);
        Ok(sim)
    }

    /// Put the chain back to its initial condition at rotor angle `theta_rotor` [rad]: rigid
    /// speed `omega_rotor_start`, and the quasi-static deflection under the present inputs when
    /// `preload` is set (zero deflection otherwise).
    pub fn reset_state(&mut self, theta_rotor: f64) {
        let u = self.inputs();
        let load = if self.params.preload { u } else { [0.0, 0.0] };
        let x =
            self.model
                .system
                .quasi_static_state(&load, theta_rotor, self.params.omega_rotor_start);
        let nx = self.model.system.states();
        self.z.rows_mut(0, nx).copy_from(&x);
        self.state_part.set(None);
    }

    /// The parameters in use.
    pub fn parameters(&self) -> &Parameters {
        &self.params
    }

    /// The chain (inertias, springs, loads) in use.
    pub fn chain(&self) -> &Chain {
        &self.model.chain
    }

    /// The state-space form in use.
    pub fn system(&self) -> &StateSpace {
        &self.model.system
    }

    /// Stage ratios.
    pub fn ratios(&self) -> &Ratios {
        &self.model.chain.ratios
    }

    /// Natural frequencies (eq. 25) [Hz], ascending, rigid-body 0 first.
    pub fn natural_frequencies_hz(&self) -> &[f64] {
        &self.model.system.natural_frequencies_hz
    }

    /// Simulated time [s].
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Set the simulated time [s] (it does not enter the dynamics).
    pub fn set_time(&mut self, t: f64) {
        self.time = t;
    }

    /// The state x = [q, q'] in rigid-relative coordinates.
    pub fn state(&self) -> DVector<f64> {
        self.z.rows(0, self.model.system.states()).clone_owned()
    }

    /// Replace the state; it must have 2n finite entries.
    pub fn set_state(&mut self, x: &[f64]) -> Result<(), Error> {
        let nx = self.model.system.states();
        if x.len() != nx {
            return Err(Error::State(format!("{} entries, expected {nx}", x.len())));
        }
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(Error::State(format!("entry {i} = {} is not finite", x[i])));
        }
        // Within the range every output, output rate and state derivative is bounded for (see
        // check_output_bounds): an importer integrating the states (Model Exchange) or a decoded
        // FMU state cannot make them overflow.
        if let Some(i) = x.iter().position(|v| v.abs() > STATE_LIMIT) {
            return Err(Error::State(format!(
                "entry {i} = {:e} is outside the model's range |x| <= {STATE_LIMIT:e}",
                x[i]
            )));
        }
        self.z.rows_mut(0, nx).copy_from_slice(x);
        self.state_part.set(None);
        Ok(())
    }

    /// Present inputs (Q1, Q2) [N·m].
    #[inline]
    pub fn inputs(&self) -> [f64; 2] {
        // z = [x, u, u̇]: the inputs are the four entries after the state.
        let z = self.z.as_slice();
        let nx = z.len() - 4;
        [z[nx], z[nx + 1]]
    }

    /// Present input slopes (dQ1/dt, dQ2/dt) [N·m/s].
    #[inline]
    pub fn input_slopes(&self) -> [f64; 2] {
        let z = self.z.as_slice();
        let nx = z.len() - 4;
        [z[nx + 2], z[nx + 3]]
    }

    /// Set the inputs Q1 (aerodynamic, driving) and Q2 (generator, braking) [N·m].
    pub fn set_inputs(&mut self, q1: f64, q2: f64) -> Result<(), Error> {
        check_input("Q1", q1)?;
        check_input("Q2", q2)?;
        let nx = self.model.system.states();
        self.z[nx] = q1;
        self.z[nx + 1] = q2;
        Ok(())
    }

    /// Set the inputs `u` = (Q1, Q2) [N·m] and their slopes `du` [N·m/s] at once (what an
    /// importer's set of both inputs becomes: each input set anew holds, slope 0, until a slope
    /// is set again). All four are checked before any is applied.
    #[inline]
    pub fn set_inputs_and_slopes(&mut self, u: [f64; 2], du: [f64; 2]) -> Result<(), Error> {
        let in_range = |v: f64| v.abs() <= INPUT_LIMIT;
        if !(in_range(u[0]) & in_range(u[1]) & in_range(du[0]) & in_range(du[1])) {
            return Err(first_bad_input(u, du));
        }
        // z = [x, u, u̇]: the inputs and slopes are the four entries after the state.
        let z = self.z.as_mut_slice();
        let nx = z.len() - 4;
        z[nx..].copy_from_slice(&[u[0], u[1], du[0], du[1]]);
        Ok(())
    }

    /// Set the input slopes [N·m/s] for a first-order hold: over the next steps the inputs ramp
    /// as u(t + τ) = u(t) + u̇ τ. Zero slopes are the zero-order hold.
    pub fn set_input_slopes(&mut self, dq1: f64, dq2: f64) -> Result<(), Error> {
        check_input("der(Q1)", dq1)?;
        check_input("der(Q2)", dq2)?;
        let nx = self.model.system.states();
        self.z[nx + 2] = dq1;
        self.z[nx + 3] = dq2;
        Ok(())
    }

    /// Advance by `h` [s] with the solver of the parameters. Ramped inputs end the step at
    /// u + u̇ h, and the slopes stay in force.
    pub fn step(&mut self, h: f64) -> Result<(), Error> {
        if !(h.is_finite() && h > 0.0) {
            return Err(Error::StepSize(h));
        }
        let nx = self.model.system.states();
        match self.params.solver {
            SolverKind::Exact => {
                let limit = self.model.exact_limit;
                if h > limit {
                    return Err(Error::StepTooLong { h, limit });
                }
                match (&self.model.modal, self.method) {
                    (Some(basis), ExactMethod::Modal) => {
                        let d = self.modal_cache.get(basis, h);
                        basis.apply(d, self.z.as_slice(), self.scratch.as_mut_slice());
                    }
                    _ => {
                        let d = self.cache.get(&self.model.system, h);
                        d.apply(&self.z, &mut self.scratch);
                    }
                }
            }
            SolverKind::Rk4 => {
                let limit = rk4::max_step(self.model.rho);
                if h > limit {
                    return Err(Error::StepTooLong { h, limit });
                }
                let u = self.inputs();
                let du = self.input_slopes();
                self.scratch.copy_from(&self.z.rows(0, nx));
                rk4::step(
                    &self.model.system,
                    &mut self.scratch,
                    &u,
                    &du,
                    h,
                    rk4::substeps(self.model.rho, h),
                );
            }
        }
        let (u, du) = (self.inputs(), self.input_slopes());
        let u_end = [u[0] + du[0] * h, u[1] + du[1] * h];
        // Within these ranges every output is finite (NaN fails the comparisons too).
        // A branch-free reduction (NaN compares false), so the check vectorises.
        let in_range = |v: &[f64], limit: f64| v.iter().fold(true, |ok, x| ok & (x.abs() <= limit));
        if !(in_range(self.scratch.as_slice(), STATE_LIMIT) && in_range(&u_end, INPUT_LIMIT)) {
            return Err(Error::OutOfRange { h });
        }
        self.z.as_mut_slice()[..nx].copy_from_slice(self.scratch.as_slice());
        self.z[nx] = u_end[0];
        self.z[nx + 1] = u_end[1];
        self.state_part.set(None);
        self.time += h;
        Ok(())
    }

    /// The exact solver's discretisation in use.
    pub fn exact_method(&self) -> ExactMethod {
        self.method
    }

    /// Choose the exact solver's discretisation; [`ExactMethod::Modal`] is refused (an
    /// [`Error::State`] naming the reason) for a chain whose modal basis failed its check.
    pub fn set_exact_method(&mut self, method: ExactMethod) -> Result<(), Error> {
        if method == ExactMethod::Modal && self.model.modal.is_none() {
            return Err(Error::State(
                "exact method Modal: the modal basis of this chain failed its check (V^T M V = I, V^T K V diagonal)".into(),
            ));
        }
        self.method = method;
        Ok(())
    }

    /// The modal basis, `None` for a chain whose basis failed its check.
    pub fn modal_basis(&self) -> Option<&ModalBasis> {
        self.model.modal.as_ref()
    }

    /// The kernel the modal steps and the output equation run on.
    pub fn kernel(&self) -> Kernel {
        self.kernel
    }

    /// Run the modal steps and the output equation on `kernel` (results are bit-identical on
    /// every kernel; this is for tests and benchmarks).
    pub fn set_kernel(&mut self, kernel: Kernel) {
        let basis_kernel = self.model.modal.as_ref().map(|b| b.kernel());
        if basis_kernel.is_some_and(|k| k != kernel) {
            if let Some(basis) = Arc::make_mut(&mut self.model).modal.as_mut() {
                basis.set_kernel(kernel);
            }
        }
        self.kernel = kernel;
    }

    /// Number of RK4 sub-steps a step of `h` takes.
    pub fn rk4_substeps(&self, h: f64) -> usize {
        rk4::substeps(self.model.rho, h)
    }

    /// `h`, or the shorter step that takes RK4 (`solver = 2`) `budget` sub-steps where `h`
    /// would take more and still be accepted (at most [`rk4::MAX_SUBSTEPS`]); `h` itself for
    /// the exact solver and for a step beyond the limit (which the step refuses). For drivers
    /// that bound the work per step, such as the fuzz harnesses.
    pub fn step_within_rk4_budget(&self, h: f64, budget: usize) -> f64 {
        if self.params.solver != SolverKind::Rk4 {
            return h;
        }
        let n = self.rk4_substeps(h);
        if n > budget && n <= rk4::MAX_SUBSTEPS {
            h * (budget as f64 / n as f64)
        } else {
            h
        }
    }

    /// All outputs now.
    pub fn outputs(&self) -> Outputs {
        Outputs::from_array(self.output_values())
    }

    /// All outputs now, in [`Output`] order: y = C x + D u, with C x evaluated on the kernel
    /// of [`Drivetrain::kernel`] once per state ([`Drivetrain::state_part`]) and D u added for
    /// the present inputs. Each equals [`Drivetrain::output`] bit for bit.
    #[inline]
    pub fn output_values(&self) -> [f64; N_OUTPUTS] {
        self.model
            .system
            .outputs_from(&self.state_part(), &self.inputs())
    }

    /// The state part C x of the outputs of the present state: evaluated at the first call after
    /// the state changed, then kept until it changes again.
    #[inline]
    pub fn state_part(&self) -> StatePart {
        if let Some(cx) = self.state_part.get() {
            return cx;
        }
        let nx = self.model.system.states();
        let cx = self
            .model
            .system
            .state_part(self.kernel, &self.z.as_slice()[..nx]);
        self.state_part.set(Some(cx));
        cx
    }

    /// One output now, evaluated on its own (its row of C and D, summed in index order): the
    /// reference the output array of [`Drivetrain::output_values`] equals bit for bit.
    pub fn output(&self, which: Output) -> f64 {
        let nx = self.model.system.states();
        self.model
            .system
            .output(which, &self.z.as_slice()[..nx], &self.inputs())
    }

    /// Exact first time derivative of an output now, given the input slopes.
    pub fn output_rate(&self, which: Output) -> f64 {
        self.model
            .system
            .output_rate(which, &self.state(), &self.inputs(), &self.input_slopes())
    }

    /// Rotor angle θ_rotor [rad].
    pub fn theta_rotor(&self) -> f64 {
        self.z[0]
    }

    /// Kinetic plus elastic energy [J].
    pub fn energy(&self) -> f64 {
        self.model.system.energy(&self.state())
    }
}

/// Largest input torque magnitude [N·m] (and slope magnitude [N·m/s]) the model accepts, far
/// beyond any drive train; it keeps every output finite.
pub const INPUT_LIMIT: f64 = 1e12;

/// Largest magnitude of a state entry (angles, speeds) a step may produce.
pub const STATE_LIMIT: f64 = 1e100;

#[inline]
fn check_input(name: &'static str, value: f64) -> Result<(), Error> {
    if value.abs() <= INPUT_LIMIT {
        Ok(())
    } else {
        Err(Error::Input { name, value })
    }
}

/// The error of the first of `u` (Q1, Q2) and `du` outside ±[`INPUT_LIMIT`].
#[cold]
fn first_bad_input(u: [f64; 2], du: [f64; 2]) -> Error {
    let named = [
        ("Q1", u[0]),
        ("Q2", u[1]),
        ("der(Q1)", du[0]),
        ("der(Q2)", du[1]),
    ];
    let (name, value) = named
        .into_iter()
        .find(|&(_, v)| v.is_nan() || v.abs() > INPUT_LIMIT)
        .unwrap_or(("Q1", u[0]));
    Error::Input { name, value }
}

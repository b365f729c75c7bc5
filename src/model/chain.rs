//! The torsional chain as inertias, springs and loads (paper eqs. 3–7 and 16–17).
//!
//! Both models are built the same way: a diagonal inertia matrix J, springs given by their
//! deflection vectors v (so that the spring's deflection is v·θ) and stiffness k, with
//! K = Σ k v vᵀ — symmetric and positive semi-definite by construction, unlike the paper's
//! printed eq. 6 — an input map B for (Q1, Q2), and the rigid kinematic shape s with K s = 0.

use nalgebra::{DMatrix, DVector};

use super::geometry::{base_radius, pitch_radius, Ratios};
use super::params::{ModelKind, Parameters};

/// A linear spring of the chain.
#[derive(Debug, Clone, PartialEq)]
pub struct Spring {
    /// Name, for documentation and diagnostics.
    pub name: &'static str,
    /// Deflection vector over the degrees of freedom: deflection = v·θ [m or rad].
    pub v: DVector<f64>,
    /// Stiffness [N/m for meshes, N·m/rad for shafts].
    pub k: f64,
}

/// A linear torsional chain: J θ'' + C θ' + K θ = B u with u = (Q1, Q2).
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    /// Which model this is.
    pub kind: ModelKind,
    /// Names of the degrees of freedom, in order; the first is the rotor (the reference).
    pub dof_names: Vec<&'static str>,
    /// Diagonal of the inertia matrix J [kg·m²].
    pub inertia: DVector<f64>,
    /// The springs; K = Σ k v vᵀ.
    pub springs: Vec<Spring>,
    /// Index of the sun-shaft spring in `springs`.
    pub sun_shaft: usize,
    /// Input map B (n × 2): generalized forces of Q1 and Q2.
    pub input_map: DMatrix<f64>,
    /// Rigid kinematic shape s per unit rotor angle (s\[0\] = 1); K s = 0.
    pub shape: DVector<f64>,
    /// Functional g with δ = g·θ = θ_gen − N θ_rotor (eq. 19).
    pub delta_functional: DVector<f64>,
    /// Functional with θ_sun = a·θ.
    pub sun_functional: DVector<f64>,
    /// Functional with θ_gen = c·θ.
    pub gen_functional: DVector<f64>,
    /// Stage ratios.
    pub ratios: Ratios,
}

fn unit(n: usize, i: usize, scale: f64) -> DVector<f64> {
    let mut v = DVector::zeros(n);
    v[i] = scale;
    v
}

fn sparse(n: usize, entries: &[(usize, f64)]) -> DVector<f64> {
    let mut v = DVector::zeros(n);
    for &(i, x) in entries {
        v[i] += x;
    }
    v
}

impl Chain {
    /// Build the chain the parameters select. Parameters must be valid.
    pub fn from_parameters(p: &Parameters) -> Self {
        match p.model {
            ModelKind::Full => Self::full(p),
            ModelKind::TwoMass => Self::two_mass(p),
        }
    }

    /// Number of degrees of freedom.
    pub fn dof(&self) -> usize {
        self.inertia.len()
    }

    /// Stiffness matrix K = Σ k v vᵀ (eq. 6, assembled consistently).
    pub fn stiffness_matrix(&self) -> DMatrix<f64> {
        let n = self.dof();
        let mut k = DMatrix::zeros(n, n);
        for s in &self.springs {
            k += s.k * &s.v * s.v.transpose();
        }
        k
    }

    /// Inertia matrix J = diag(...) (eq. 5, with the carrier's orbiting planet masses).
    pub fn inertia_matrix(&self) -> DMatrix<f64> {
        DMatrix::from_diagonal(&self.inertia)
    }

    /// Sun-shaft stiffness k_s in use [N·m/rad].
    pub fn sun_shaft_stiffness(&self) -> f64 {
        self.springs[self.sun_shaft].k
    }

    /// The full 8-DOF chain of paper §3 (eqs. 3–7), θ = [rotor, carrier, planet spin, sun,
    /// wheel 4, intermediate, pinion 5', generator].
    pub fn full(p: &Parameters) -> Self {
        const N: usize = 8;
        let r = Ratios::from_parameters(p);
        let n = f64::from(p.n_planets);
        let arm = pitch_radius(p.m_planetary, p.z_sun) + pitch_radius(p.m_planetary, p.z_planet);
        let rbs = base_radius(p.m_planetary, p.z_sun);
        let rbp = base_radius(p.m_planetary, p.z_planet);
        let rbr = base_radius(p.m_planetary, p.z_ring);
        let rb4 = base_radius(p.m_4, p.z_4);
        let rb4p = base_radius(p.m_4, p.z_4p);
        let rb5 = base_radius(p.m_5, p.z_5);
        let rb5p = base_radius(p.m_5, p.z_5p);
        let inertia = DVector::from_vec(vec![
            p.j_rotor,
            p.j_carrier + n * p.m_planet * arm * arm,
            n * p.j_planet,
            p.j_sun,
            p.j_4,
            p.j_int,
            p.j_5p,
            p.j_gen,
        ]);
        let springs = vec![
            Spring {
                name: "low-speed shaft",
                v: sparse(N, &[(0, 1.0), (1, -1.0)]),
                k: p.k_lss,
            },
            Spring {
                name: "sun-planet meshes",
                v: sparse(N, &[(1, -(rbs + rbp)), (2, rbp), (3, rbs)]),
                k: n * p.k_sp,
            },
            Spring {
                name: "ring-planet meshes",
                v: sparse(N, &[(1, rbr - rbp), (2, rbp)]),
                k: n * p.k_rp,
            },
            Spring {
                name: "sun shaft",
                v: sparse(N, &[(3, 1.0), (4, -1.0)]),
                k: p.sun_shaft_stiffness(),
            },
            Spring {
                name: "stage-2 mesh",
                v: sparse(N, &[(4, rb4), (5, -rb4p)]),
                k: p.k_4,
            },
            Spring {
                name: "stage-3 mesh",
                v: sparse(N, &[(5, rb5), (6, -rb5p)]),
                k: p.k_5,
            },
            Spring {
                name: "high-speed shaft",
                v: sparse(N, &[(6, 1.0), (7, -1.0)]),
                k: p.k_hss,
            },
        ];
        let mut input_map = DMatrix::zeros(N, 2);
        input_map[(0, 0)] = 1.0;
        input_map[(7, 1)] = -1.0;
        let shape = DVector::from_vec(vec![
            1.0,
            1.0,
            r.planet_spin,
            r.i_p,
            r.i_p,
            r.i_p * r.i_2,
            r.n,
            r.n,
        ]);
        Self {
            kind: ModelKind::Full,
            dof_names: vec![
                "rotor",
                "carrier",
                "planet spin",
                "sun",
                "wheel 4",
                "intermediate",
                "pinion 5'",
                "generator",
            ],
            inertia,
            springs,
            sun_shaft: 3,
            input_map,
            shape,
            delta_functional: sparse(N, &[(7, 1.0), (0, -r.n)]),
            sun_functional: unit(N, 3, 1.0),
            gen_functional: unit(N, 7, 1.0),
            ratios: r,
        }
    }

    /// The two-mass model of paper §4 (eqs. 16–17, corrected): q1 = rotor/carrier angle,
    /// q2 = wheel-4 angle, joined by the sun shaft k_s (i_p q1 − q2).
    pub fn two_mass(p: &Parameters) -> Self {
        let r = Ratios::from_parameters(p);
        let n = f64::from(p.n_planets);
        let arm = pitch_radius(p.m_planetary, p.z_sun) + pitch_radius(p.m_planetary, p.z_planet);
        let j_a = p.j_rotor
            + p.j_carrier
            + n * p.m_planet * arm * arm
            + n * p.j_planet * r.planet_spin * r.planet_spin
            + p.j_sun * r.i_p * r.i_p;
        let i23 = r.i_2 * r.i_3;
        let j_b = p.j_4 + p.j_int * r.i_2 * r.i_2 + (p.j_5p + p.j_gen) * i23 * i23;
        let mut input_map = DMatrix::zeros(2, 2);
        input_map[(0, 0)] = 1.0;
        input_map[(1, 1)] = -i23;
        Self {
            kind: ModelKind::TwoMass,
            dof_names: vec!["rotor side q1", "wheel 4 side q2"],
            inertia: DVector::from_vec(vec![j_a, j_b]),
            springs: vec![Spring {
                name: "sun shaft",
                v: DVector::from_vec(vec![r.i_p, -1.0]),
                k: p.sun_shaft_stiffness(),
            }],
            sun_shaft: 0,
            input_map,
            shape: DVector::from_vec(vec![1.0, r.i_p]),
            delta_functional: DVector::from_vec(vec![-r.n, i23]),
            sun_functional: DVector::from_vec(vec![r.i_p, 0.0]),
            gen_functional: DVector::from_vec(vec![0.0, i23]),
            ratios: r,
        }
    }
}

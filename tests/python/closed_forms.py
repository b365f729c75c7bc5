"""Expected values written from the physics of docs/model.md (and /work/shared/design/model.md),
independently of the FMU: ratios, the two-mass inertias and frequency, the full chain's J and K,
and the closed-form responses used by the tests. Parameters come as a dict of the start values
read from modelDescription.xml (overridable)."""

import math

import numpy as np

PRESSURE_ANGLE = math.radians(20.0)


def ratios(p):
    i_p = 1.0 + p["z_ring"] / p["z_sun"]
    i_2 = p["z_4"] / p["z_4p"]
    i_3 = p["z_5"] / p["z_5p"]
    return i_p, i_2, i_3, i_p * i_2 * i_3


def pitch_radius(module, z):
    return module * z / 2.0


def base_radius(module, z):
    return module * z * math.cos(PRESSURE_ANGLE) / 2.0


def carrier_arm(p):
    return pitch_radius(p["m_planetary"], p["z_sun"]) + pitch_radius(p["m_planetary"], p["z_planet"])


class TwoMass:
    """The reduced two-mass model of model.md §'The reduced two-mass model'."""

    def __init__(self, p, k_s=None):
        self.p = p
        self.i_p, self.i_2, self.i_3, self.N = ratios(p)
        n = p["n_planets"]
        a = carrier_arm(p)
        planet_ratio = 1.0 - p["z_ring"] / p["z_planet"]
        self.J_A = (
            p["J_rotor"]
            + p["J_carrier"]
            + n * p["m_planet"] * a**2
            + n * p["J_planet"] * planet_ratio**2
            + p["J_sun"] * self.i_p**2
        )
        self.J_B = p["J_4"] + p["J_int"] * self.i_2**2 + (p["J_5p"] + p["J_gen"]) * (self.i_2 * self.i_3) ** 2
        self.k_s = p["k_s"] if k_s is None else k_s
        self.omega = math.sqrt(self.k_s * (self.i_p**2 / self.J_A + 1.0 / self.J_B))
        self.f_hz = self.omega / (2.0 * math.pi)

    def forcing(self, q1, q2):
        """F = i_p Q1/J_A + i_2 i_3 Q2/J_B: e'' + ω² e = F for e = i_p q1 − q2."""
        return self.i_p * q1 / self.J_A + self.i_2 * self.i_3 * q2 / self.J_B

    def step_response(self, q1, q2, t):
        """Outputs for a load step (Q1, Q2) at t = 0 from rest, undeflected, undamped."""
        t = np.asarray(t, dtype=float)
        w = self.omega
        F = self.forcing(q1, q2)
        e = F / w**2 * (1.0 - np.cos(w * t))
        M = self.k_s * e
        # ∫ M dt = k_s F/ω² (t − sin ωt/ω)
        M_int = self.k_s * F / w**2 * (t - np.sin(w * t) / w)
        g = self.i_2 * self.i_3
        omega_rotor = (q1 * t - self.i_p * M_int) / self.J_A
        omega_gen = g * (M_int - g * q2 * t) / self.J_B
        alpha_sun = self.i_p * (q1 - self.i_p * M) / self.J_A
        delta = -g * e
        delta_sync = -g * F / w**2 * np.ones_like(t)
        return {
            "M": M,
            "delta": delta,
            "delta_sync": delta_sync,
            "delta_vib": delta - delta_sync,
            "alpha_sun": alpha_sun,
            "omega_rotor": omega_rotor,
            "omega_gen": omega_gen,
            "M_ss": self.k_s * F / w**2,
        }

    def ramp_response(self, r, t):
        """Q1 = r t, Q2 = 0 from rest: e'' + ω² e = f1 t, f1 = i_p r/J_A →
        M = k_s (f1/ω²)(t − sin(ωt)/ω), dM/dt = k_s (f1/ω²)(1 − cos ωt)."""
        t = np.asarray(t, dtype=float)
        w = self.omega
        f1 = self.i_p * r / self.J_A
        M = self.k_s * f1 / w**2 * (t - np.sin(w * t) / w)
        dM = self.k_s * f1 / w**2 * (1.0 - np.cos(w * t))
        return M, dM


def full_chain(p, k_s=None):
    """J (diagonal) and K = Σ k v vᵀ of the 8-DOF chain, and the rigid shape s."""
    n = p["n_planets"]
    mp = p["m_planetary"]
    r_bs = base_radius(mp, p["z_sun"])
    r_bp = base_radius(mp, p["z_planet"])
    r_br = base_radius(mp, p["z_ring"])
    r_b4 = base_radius(p["m_4"], p["z_4"])
    r_b4p = base_radius(p["m_4"], p["z_4p"])
    r_b5 = base_radius(p["m_5"], p["z_5"])
    r_b5p = base_radius(p["m_5"], p["z_5p"])
    a = carrier_arm(p)
    J = np.array(
        [
            p["J_rotor"],
            p["J_carrier"] + n * p["m_planet"] * a**2,
            n * p["J_planet"],
            p["J_sun"],
            p["J_4"],
            p["J_int"],
            p["J_5p"],
            p["J_gen"],
        ]
    )
    ROT, CAR, PLA, SUN, W4, INT, P5, GEN = range(8)
    springs = [
        ({ROT: 1.0, CAR: -1.0}, p["k_lss"]),
        ({CAR: -(r_bs + r_bp), PLA: r_bp, SUN: r_bs}, n * p["k_sp"]),
        ({CAR: r_br - r_bp, PLA: r_bp}, n * p["k_rp"]),
        ({SUN: 1.0, W4: -1.0}, p["k_s"] if k_s is None else k_s),
        ({W4: r_b4, INT: -r_b4p}, p["k_4"]),
        ({INT: r_b5, P5: -r_b5p}, p["k_5"]),
        ({P5: 1.0, GEN: -1.0}, p["k_hss"]),
    ]
    K = np.zeros((8, 8))
    for entries, k in springs:
        v = np.zeros(8)
        for i, x in entries.items():
            v[i] = x
        K += k * np.outer(v, v)
    i_p, i_2, i_3, N = ratios(p)
    s = np.array([1.0, 1.0, 1.0 - p["z_ring"] / p["z_planet"], i_p, i_p, i_p * i_2, N, N])
    return J, K, s


def natural_frequencies_hz(J, K):
    """Eigenfrequencies of K x = ω² J x (J diagonal), ascending, by numpy's symmetric solver."""
    d = 1.0 / np.sqrt(J)
    lam = np.linalg.eigvalsh(K * np.outer(d, d))
    lam = np.clip(lam, 0.0, None)
    return np.sort(np.sqrt(lam) / (2.0 * math.pi))

"""Rotor.fmu's BEM against NREL's CCBlade (``wisdem.ccblade``, Ning's method in its reference code).

The comparison drives ``target/fmu/Rotor.fmu`` as shipped, through fmpy's FMU2Slave, and gives
CCBlade the same blade: the same span stations (the FMU's element midpoints), chord and twist
computed here from the formulas the FMU documents, and the FMU's analytic polar implemented here
in Python and handed to CCBlade as its airfoil (CCBlade only calls ``evaluate(alpha, Re)``), tip
loss on, the hub loss as the FMU's ``hub_loss``, no shear, tilt, yaw or precone.

Like with like: the FMU sums midpoint elements, Q1 = B sum Tp(r_i) r_i dr and
thrust = B sum Np(r_i) dr, while CCBlade's ``evaluate`` integrates Np, Tp with a trapezoid over
[R_hub, r_1 ... r_n, R_tip] that forces zero load at hub and tip. So CCBlade's own per-station
loads (``distributedAeroLoads``: its BEM solution) are summed here with the FMU's midpoint rule;
what is compared is the BEM solution, not two quadratures (at the rated point the two
quadratures of the same loads are 0.62 % of rated torque apart). Q1 must agree within 0.5 % of
rated torque (768.7 kN.m) and thrust within 0.5 % of CCBlade's thrust at the rated point.
"""

from __future__ import annotations

import math
import pathlib
import shutil
import tempfile

import numpy as np
import pytest

REPO_ROOT = pathlib.Path(__file__).resolve().parents[2]
ROTOR_FMU = REPO_ROOT / "target" / "fmu" / "Rotor.fmu"
RATED_TORQUE = 1.5e6 / 1.95  # N.m, 768.7 kN.m
RATED = (11.5, 1.95, 0.0)  # v (m/s), omega (rad/s), pitch (deg)

# The operating grid: below rated (4-10 m/s over 0.8-2.3 rad/s), rated, above rated with the
# pitch a controller would set (14-25 m/s at 1.95 rad/s, 5-25 deg), and the points where the
# former fixed-point iteration settled on a zero-flow false solution (high pitch, low wind,
# high speed).
BELOW = [(v, w, 0.0) for v in (4.0, 6.0, 8.0, 10.0) for w in (0.8, 1.2, 1.6, 1.95, 2.3)]
ABOVE = [(v, 1.95, p) for v in (14.0, 18.0, 25.0) for p in (0.0, 5.0, 10.0, 15.0, 20.0, 25.0)]
HIGH_PITCH_LOW_WIND = [(v, w, p) for v in (4.0, 5.0, 6.0) for w in (1.95, 2.3) for p in (10.0, 15.0)]
GRID = BELOW + [RATED] + ABOVE + HIGH_PITCH_LOW_WIND


class AnalyticPolar:
    """The FMU's documented polar, C_L and C_D of the angle of attack (rad): a thin airfoil
    up to alpha_stall, a flat plate beyond alpha_stall + 8 deg, linear blending between."""

    BLEND = math.radians(8.0)

    def __init__(self, cd0: float, k_drag: float, alpha_stall: float):
        self.cd0, self.k, self.stall = cd0, k_drag, alpha_stall

    def _attached(self, a):
        return 2.0 * math.pi * a, self.cd0 + self.k * a * a

    def _flat(self, a):
        return math.sin(2.0 * a), self.cd0 + 2.0 * math.sin(a) ** 2

    def evaluate(self, alpha, Re):
        alpha = float(alpha)
        x = abs(alpha)
        if x <= self.stall:
            return self._attached(alpha)
        if x >= self.stall + self.BLEND:
            return self._flat(alpha)
        w = (x - self.stall) / self.BLEND
        cl_s, cd_s = self._attached(math.copysign(self.stall, alpha))
        cl_f, cd_f = self._flat(alpha)
        return (1 - w) * cl_s + w * cl_f, (1 - w) * cd_s + w * cd_f


class RotorSlave:
    """Rotor.fmu instantiated through fmpy's FMU2Slave, read as a function of the inputs."""

    def __init__(self, booleans: dict[str, bool]):
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave

        md = read_model_description(str(ROTOR_FMU))
        self.dir = tempfile.mkdtemp(prefix="rotor_ccblade_")
        extract(str(ROTOR_FMU), self.dir)
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=self.dir,
                             modelIdentifier=md.coSimulation.modelIdentifier,
                             instanceName="rotor_ccblade")
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        for name, value in booleans.items():
            self.fmu.setBoolean([self.vr[name]], [value])
        self.fmu.exitInitializationMode()

    def real(self, name: str) -> float:
        return self.fmu.getReal([self.vr[name]])[0]

    def integer(self, name: str) -> int:
        return self.fmu.getInteger([self.vr[name]])[0]

    def at(self, v: float, omega: float, pitch_deg: float) -> dict:
        self.fmu.setReal([self.vr["v"], self.vr["omega"], self.vr["pitch"]],
                         [v, omega, math.radians(pitch_deg)])
        q1, thrust = self.fmu.getReal([self.vr["Q1"], self.vr["thrust"]])
        return {
            "Q1": q1,
            "thrust": thrust,
            "converged": bool(self.fmu.getBoolean([self.vr["bem_converged"]])[0]),
            "evaluations": self.integer("bem_evaluations"),
            "evaluations_max": self.integer("bem_iterations_max"),
        }

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def ccblade_for(fmu: RotorSlave, hub_loss: bool):
    """CCBlade on the FMU's blade (parameters read from the FMU), and the stations."""
    from wisdem.ccblade.ccblade import CCBlade

    R, r_hub = fmu.real("R"), fmu.real("hub_radius")
    n, B = fmu.integer("n_elements"), fmu.integer("B")
    dr = (R - r_hub) / n
    r = r_hub + (np.arange(n) + 0.5) * dr
    chord = fmu.real("chord_scale") * (
        fmu.real("chord_root")
        + (fmu.real("chord_tip") - fmu.real("chord_root")) * (r - r_hub) / (R - r_hub))
    twist = 2.0 / 3.0 * np.arctan(R / (fmu.real("tsr_design") * r)) - fmu.real("alpha_design")
    polar = AnalyticPolar(fmu.real("cd0"), fmu.real("k_drag"), fmu.real("alpha_stall"))
    rotor = CCBlade(r, chord, np.degrees(twist), [polar] * n, r_hub, R, B=B, rho=fmu.real("rho"),
                    shearExp=0.0, tiploss=True, hubloss=hub_loss, wakerotation=True, usecd=True)
    return rotor, r, dr, B


def ccblade_midpoint(rotor, r, dr, B, v, omega, pitch_deg):
    """CCBlade's BEM solution per station, summed with the FMU's midpoint rule."""
    with np.errstate(all="ignore"):
        loads, _ = rotor.distributedAeroLoads(v, omega * 30.0 / math.pi, pitch_deg, 0.0)
    q = B * float(np.sum(loads["Tp"] * r)) * dr
    t = B * float(np.sum(loads["Np"])) * dr
    return q, t


@pytest.fixture(scope="module", params=[False, True], ids=["tip_loss", "tip_and_hub_loss"])
def comparison(request):
    if not ROTOR_FMU.is_file():
        pytest.fail(f"{ROTOR_FMU} is missing: build it with `cargo run --release -p fmu-build`",
                    pytrace=False)
    hub_loss = request.param
    fmu = RotorSlave({"induction": True, "tip_loss": True, "hub_loss": hub_loss})
    rotor, r, dr, B = ccblade_for(fmu, hub_loss)
    rows = []
    for v, w, p in GRID:
        ours = fmu.at(v, w, p)
        q, t = ccblade_midpoint(rotor, r, dr, B, v, w, p)
        rows.append(((v, w, p), ours, q, t))
    yield hub_loss, rows, ccblade_midpoint(rotor, r, dr, B, *RATED)
    fmu.close()


def test_torque_and_thrust_agree_with_ccblade_on_the_grid(comparison):
    hub_loss, rows, (_, thrust_rated) = comparison
    assert thrust_rated > 0
    bad = []
    for point, ours, q, t in rows:
        dq = (ours["Q1"] - q) / RATED_TORQUE
        dt = (ours["thrust"] - t) / thrust_rated
        if not (abs(dq) < 5e-3 and abs(dt) < 5e-3):
            bad.append(f"{point}: Q1 {ours['Q1']:.6g} vs {q:.6g} ({100 * dq:+.3f} % of rated), "
                       f"thrust {ours['thrust']:.6g} vs {t:.6g} ({100 * dt:+.3f} % of rated)")
    assert not bad, f"hub_loss={hub_loss}:\n" + "\n".join(bad)


def test_every_grid_point_converges_in_few_residual_evaluations(comparison):
    _, rows, _ = comparison
    for point, ours, _, _ in rows:
        assert ours["converged"], f"{point}: bem_converged is false"
        # Ning's bracket (2 to 5 end values) and Brent's method: CCBlade takes 12-20 per element.
        assert ours["evaluations_max"] <= 40, f"{point}: {ours['evaluations_max']} evaluations"


def test_former_false_solutions_now_give_ccblade_torque(comparison):
    """High pitch, low wind, high speed: the fixed-point iteration reported a zero-flow state
    (a -> 1, a' -> -1) as converged with 5-92 % too little torque magnitude."""
    _, rows, _ = comparison
    for point, ours, q, _ in rows:
        if point in HIGH_PITCH_LOW_WIND:
            assert abs(ours["Q1"] - q) < 1e-3 * max(abs(q), 0.01 * RATED_TORQUE), (point, ours, q)


def test_ccblade_integral_is_its_trapezoid_of_the_same_station_loads():
    """CCBlade's own rotor torque and thrust are the trapezoid of the per-station loads read
    above, with zero load added at hub and tip: so those loads (units, rpm, degrees) are read
    right, and the two quadratures differ by more than the comparison's bound."""
    fmu = RotorSlave({"induction": True, "tip_loss": True, "hub_loss": False})
    try:
        rotor, r, dr, B = ccblade_for(fmu, False)
        r_full = np.r_[fmu.real("hub_radius"), r, fmu.real("R")]
        v, w, p = RATED
        out = rotor.evaluate([v], [w * 30.0 / math.pi], [p], coefficients=False)
        out = out[0] if isinstance(out, tuple) else out
        with np.errstate(all="ignore"):
            loads, _ = rotor.distributedAeroLoads(v, w * 30.0 / math.pi, p, 0.0)
        tp = np.r_[0.0, loads["Tp"], 0.0]
        n_p = np.r_[0.0, loads["Np"], 0.0]
        q_trapezoid = B * float(np.sum(0.5 * (tp[1:] * r_full[1:] + tp[:-1] * r_full[:-1])
                                       * np.diff(r_full)))
        t_trapezoid = B * float(np.sum(0.5 * (n_p[1:] + n_p[:-1]) * np.diff(r_full)))
        assert out["Q"][0] == pytest.approx(q_trapezoid, rel=1e-9)
        assert out["T"][0] == pytest.approx(t_trapezoid, rel=1e-9)
        q_mid, _ = ccblade_midpoint(rotor, r, dr, B, v, w, p)
        assert abs(q_mid - q_trapezoid) > 5e-3 * RATED_TORQUE
    finally:
        fmu.close()

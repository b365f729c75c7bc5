"""The turbine under its controller: Rotor ↔ Gearbox ↔ Generator ↔ Controller (ROSCO) in
libcosim, from ``target/fmu/OspSystemStructure.xml``, and the turbulent wind source.

Expectations come from outside the coupled run: rated speed and power (1800 rpm, 1.5 MW), the
optimal tip-speed ratio and its power coefficient from the Rotor's Cp surface through ROSCO's own
toolbox (``rosco.toolbox.turbine.RotorPerformance`` on ``controller/Cp_Ct_Cq.txt``), ROSCO's
steady operating schedule (``controller/rosco_operating_points.csv``, from the toolbox's tuning),
and for the wind the IEC 61400-1 normal turbulence model with its Kaimal spectrum, in closed form.

Above rated the loop is checked in IEC class B turbulence at one point (the hub) and in class A
as the rotor sees it: pyconturb's field averaged over the rotor disc (docs/controller.md, "The
wind the rotor sees").
"""

from __future__ import annotations

import math
import pathlib
import sys

import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "examples"))

import cosim_common  # noqa: E402
import wind as wind_mod  # noqa: E402
from drivetrain.wind import ROTOR_RADIUS  # noqa: E402

cc = cosim_common.for_system("closed")

OMEGA_GEN_RATED = 1800 * math.pi / 30  # rad/s
P_RATED = 1.5e6  # W
R = ROTOR_RADIUS  # m, Rotor.fmu's default tip radius
RHO = 1.225  # kg/m3
CP_FILE = REPO / "controller" / "Cp_Ct_Cq.txt"
OP_FILE = REPO / "controller" / "rosco_operating_points.csv"


@pytest.fixture(scope="module", autouse=True)
def system_files():
    try:
        cc.require_system_files()
    except FileNotFoundError as e:
        pytest.fail(f"{e} (scripts/test.sh does this)", pytrace=False)


def operating_points() -> dict:
    a = np.genfromtxt(OP_FILE, delimiter=",", names=True, skip_header=2)
    return {n: np.asarray(a[n], dtype=float) for n in a.dtype.names}


def start_on_schedule(v0: float) -> dict:
    """Start values on ROSCO's schedule at wind v0 (above rated the fine pitch would stall)."""
    op = operating_points()
    return {"gearbox.omega_rotor_start": float(np.interp(v0, op["v"], op["omega_rotor"])),
            "controller.pitch": float(np.interp(v0, op["v"], op["pitch"]))}


@pytest.fixture(scope="module")
def optimum():
    """(TSR, Cp) at fine pitch 0 from the Cp surface, through ROSCO's toolbox."""
    from rosco.toolbox.turbine import RotorPerformance
    from rosco.toolbox.utilities import load_from_txt

    pitch, tsr, cp, _, _ = load_from_txt(str(CP_FILE))
    perf = RotorPerformance(cp, pitch, tsr)
    j = int(np.argmin(np.abs(pitch)))
    i = int(np.argmax(cp[:, j]))
    return float(tsr[i]), float(cp[i, j]), perf


# ---------------------------------------------------------------------------------------------
# The system files


def test_the_controller_closes_the_loop_in_both_files():
    import zipfile

    expected = {
        ("rotor", "Q1", "gearbox", "Q1"), ("generator", "Q2", "gearbox", "Q2"),
        ("gearbox", "omega_rotor", "rotor", "omega"),
        ("gearbox", "omega_gen", "generator", "omega_gen"),
        ("gearbox", "omega_gen", "controller", "omega_gen"),
        ("gearbox", "omega_rotor", "controller", "omega_rotor"),
        ("generator", "Q2", "controller", "Q_gen"), ("generator", "P_el", "controller", "P_el"),
        ("controller", "Q_gen_demand", "generator", "Q2_demand"),
        ("controller", "pitch_demand", "rotor", "pitch"),
    }
    assert set(cc.connections()) == expected and len(cc.connections()) == len(expected)
    assert sorted(cc.wind_inputs()) == [("controller", "v_wind"), ("rotor", "v")]
    with zipfile.ZipFile(cc.ssp_path()) as z:
        assert "resources/Controller.fmu" in z.namelist()
    params = cc.system_parameters()
    assert params["generator.mode"] == 3 and params["generator.tau"] > 0


# ---------------------------------------------------------------------------------------------
# Above rated, turbulent


TURB_STOP = 240.0  # s
WARM_UP = 30.0  # s


# The rotor-effective wind of class A (examples/wind.py's rotor kind): pyconturb's IEC field
# averaged over the 13 points of a 5 x 5 grid on the rotor disc (docs/controller.md uses 7 x 7,
# 29 points; both keep sigma about 0.74 sigma_1, the coarser grid keeps 1/13 instead of 1/29 of
# the point's power above 0.5 Hz).
DISC_GRID = 5


def rotor_effective(mean: float, seed: int):
    return wind_mod.RotorEffective(mean, "A", seed, duration=TURB_STOP, grid=DISC_GRID)


TURBULENT_CASES = {
    "16 m/s class B, point wind": lambda: wind_mod.Turbulent(16.0, "B", seed=1),
    "16 m/s class A, rotor-effective": lambda: rotor_effective(16.0, 1),
    "20 m/s class A, rotor-effective": lambda: rotor_effective(20.0, 3),
}


@pytest.fixture(scope="module", params=list(TURBULENT_CASES))
def turbulent_run(request):
    w = TURBULENT_CASES[request.param]()
    r = cc.run_libcosim(w, TURB_STOP, start_on_schedule(w(0.0)))
    return w, r


def test_above_rated_in_turbulence_speed_and_power_are_held(turbulent_run):
    w, r = turbulent_run
    m = r["time"] > WARM_UP
    ratio = r["gearbox.omega_gen"][m] / OMEGA_GEN_RATED
    assert 0.90 < ratio.min() and ratio.max() < 1.10, (ratio.min(), ratio.max())
    p_mean = r["generator.P_el"][m].mean()
    assert abs(p_mean / P_RATED - 1) < 0.02, p_mean
    # the pitch does the work: it moves over degrees, with the wind
    pitch = np.degrees(r["controller.pitch_demand"][m])
    assert pitch.std() > 1.0 and np.ptp(pitch) > 5.0, (pitch.std(), np.ptp(pitch))
    v = np.array([w(t) for t in r["time"][m]])
    assert np.corrcoef(v, pitch)[0, 1] > 0.5
    # the generator follows the demand through its 20 ms lag
    assert np.max(np.abs(r["generator.Q2"][m] - r["controller.Q_gen_demand"][m])) < 0.1 * 7957.7
    # the wind really is turbulent and above rated on average
    mean = float(np.mean([w(t) for t in np.arange(0.0, TURB_STOP, 0.1)]))
    assert abs(v.mean() - mean) < 1.0 and mean > 15.0 and v.std() > 1.5


# ---------------------------------------------------------------------------------------------
# Below rated: optimal tip-speed ratio


@pytest.mark.parametrize("v", [5.0, 7.0])
def test_below_rated_the_rotor_tracks_the_optimal_tip_speed_ratio(v, optimum):
    tsr_opt, cp_opt, _ = optimum
    omega_opt = tsr_opt * v / R
    stop = 90.0
    # start 10 % fast: the torque loop must bring the rotor onto the optimum
    r = cc.run_libcosim(wind_mod.Constant(v), stop,
                        {"gearbox.omega_rotor_start": 1.10 * omega_opt, "controller.pitch": 0.0})
    last = r["time"] > stop - 10.0
    w = r["gearbox.omega_rotor"][last].mean()
    assert abs(r["gearbox.omega_rotor"][0] / omega_opt - 1.10) < 0.01
    assert w == pytest.approx(omega_opt, rel=0.01)
    assert r["rotor.tsr"][last].mean() == pytest.approx(tsr_opt, rel=0.01)
    assert np.degrees(np.abs(r["controller.pitch_demand"][last])).max() < 0.1  # fine pitch
    # and the power is Cp_opt of the available power, ROSCO's schedule says the same
    p_avail = 0.5 * RHO * math.pi * R**2 * v**3
    assert r["generator.P_el"][last].mean() == pytest.approx(cp_opt * p_avail, rel=0.02)
    op = operating_points()
    assert w == pytest.approx(np.interp(v, op["v"], op["omega_rotor"]), rel=0.01)


# ---------------------------------------------------------------------------------------------
# The gust example above rated


def test_the_gust_example_settles_at_rated_speed_and_power():
    stop = 60.0
    r = cc.run_libcosim(wind_mod.Gust(8.0, 12.0, 5.0), stop)
    t = r["time"]
    late = t > 40.0
    w = r["gearbox.omega_gen"][late]
    assert np.abs(w / OMEGA_GEN_RATED - 1).max() < 0.005
    assert np.abs(r["generator.P_el"][late] / P_RATED - 1).max() < 0.005
    assert r["gearbox.omega_gen"].max() / OMEGA_GEN_RATED < 1.12  # overshoot after the step
    assert np.degrees(r["controller.pitch_demand"][late]).mean() > 1.0  # pitched to shed power


# ---------------------------------------------------------------------------------------------
# The turbulent wind source


def kaimal_psd(f, v, sigma, length=8.1 * 42.0):
    """IEC 61400-1 Kaimal spectrum of the longitudinal component (one-sided, m²/s² per Hz)."""
    return 4 * sigma**2 * length / v / (1 + 6 * f * length / v) ** (5 / 3)


def test_turbulent_wind_follows_iec_61400_1():
    for cls, i_ref in (("A", 0.16), ("B", 0.14), ("C", 0.12)):
        w = wind_mod.Turbulent(16.0, cls, seed=7)
        sigma = i_ref * (0.75 * 16.0 + 5.6)
        assert w.v.mean() == pytest.approx(16.0, abs=1e-9)
        assert w.v.std() == pytest.approx(sigma, rel=0.01)
    # Kaimal spectrum: band averages of the periodogram of a class A series within 25 %
    w = wind_mod.Turbulent(12.0, "A", seed=3)
    sigma = 0.16 * (0.75 * 12.0 + 5.6)
    x = w.v - w.v.mean()
    n, dt = x.size, wind_mod.Turbulent.DT
    f = np.fft.rfftfreq(n, dt)[1:]
    psd = 2 * dt / n * np.abs(np.fft.rfft(x)[1:]) ** 2
    edges = np.geomspace(0.005, 4.0, 9)
    for lo, hi in zip(edges[:-1], edges[1:]):
        band = (f >= lo) & (f < hi)
        ratio = psd[band].mean() / kaimal_psd(f[band], 12.0, sigma).mean()
        assert 0.75 < ratio < 1.25, (lo, hi, ratio)


def test_turbulent_wind_is_deterministic_per_seed_and_periodic():
    a, b = wind_mod.parse("turbulent:16:B:5"), wind_mod.parse("turbulent:16:B:5")
    c = wind_mod.parse("turbulent:16:B:6")
    ts = np.linspace(0, 599, 50)
    assert [a(t) for t in ts] == [b(t) for t in ts]
    assert [a(t) for t in ts] != [c(t) for t in ts]
    assert a(12.34) == pytest.approx(a(12.34 + 600.0), abs=1e-12)
    short = wind_mod.parse("turbulent:10:C:1:60")
    assert short.period == pytest.approx(60.0)
    for bad in ("turbulent:16", "turbulent:16:D", "turbulent:-3:A", "turbulent:16:A:x",
                "turbulent:16:A:1:0.5"):
        with pytest.raises(ValueError):
            wind_mod.parse(bad)

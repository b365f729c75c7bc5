"""The co-simulation system Rotor ↔ Gearbox ↔ Generator without a controller, in both masters.

The system files (``target/fmu/OspSystemStructure_OpenLoop.xml``,
``target/fmu/DrivetrainOpenLoop.ssp``) are written by ``cargo run --release -p fmu-build`` from
``fmu-build/src/system.rs``; the runners live in ``examples/cosim_common.py`` and the wind in
``examples/wind.py``. The system under the controller is tested in ``test_controller_loop.py``.

Expected values are derived independently of the coupled run: the steady operating point by
bisection on the companion models run standalone (Rotor.fmu and Generator.fmu through fmpy's
FMU2Slave, N from Gearbox.fmu's calculated parameter), the gust response from the rigid-body
split of the inertias. See docs/cosimulation.md for the figures.
"""

from __future__ import annotations

import math
import pathlib
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest

REPO_ROOT = pathlib.Path(__file__).resolve().parents[2]
EXAMPLES = REPO_ROOT / "examples"
sys.path.insert(0, str(EXAMPLES))

import cosim_common  # noqa: E402
import wind as wind_mod  # noqa: E402

cc = cosim_common.for_system("open")

V_STEADY = 8.0  # m/s, below rated (11.5 m/s)


@pytest.fixture(scope="module", autouse=True)
def system_files():
    try:
        cc.require_system_files()
    except FileNotFoundError as e:
        pytest.fail(f"{e} (scripts/test.sh does this)", pytrace=False)


# ---------------------------------------------------------------------------------------------
# Companion models, standalone


class Standalone:
    """One FMU instantiated and initialized through fmpy's FMU2Slave, read as a function."""

    def __init__(self, fmu: str, parameters: dict):
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave

        path = str(cc.fmu_dir() / f"{fmu}.fmu")
        md = read_model_description(path)
        self.dir = tempfile.mkdtemp(prefix=f"{fmu}_standalone_")
        extract(path, self.dir)
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=self.dir,
                             modelIdentifier=md.coSimulation.modelIdentifier,
                             instanceName=f"{fmu}_standalone")
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=0.0)
        for name, value in parameters.items():
            if isinstance(value, bool):
                self.fmu.setBoolean([self.vr[name]], [value])
            elif isinstance(value, int):
                self.fmu.setInteger([self.vr[name]], [value])
            else:
                self.fmu.setReal([self.vr[name]], [float(value)])
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def set(self, **inputs):
        self.fmu.setReal([self.vr[k] for k in inputs], [float(v) for v in inputs.values()])

    def get(self, name: str) -> float:
        return self.fmu.getReal([self.vr[name]])[0]

    def close(self):
        import shutil

        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def _component_parameters(component: str) -> dict:
    prefix = component + "."
    return {k[len(prefix):]: v for k, v in cc.system_parameters().items() if k.startswith(prefix)}


@pytest.fixture(scope="module")
def companions():
    """Q1(v, omega), Q2(omega_gen) with the system's parameters, and the gearbox parameters."""
    rotor = Standalone("Rotor", _component_parameters("rotor"))
    gen = Standalone("Generator", _component_parameters("generator"))
    gb = Standalone("Gearbox", _component_parameters("gearbox"))

    def q1(v, omega):
        rotor.set(v=v, omega=omega)
        return rotor.get("Q1")

    def q2(omega_gen):
        gen.set(omega_gen=omega_gen)
        return gen.get("Q2")

    names = ["N", "i_p", "i_2", "i_3", "J_rotor", "J_carrier", "J_planet", "J_sun", "J_4", "J_int",
             "J_5p", "J_gen", "m_planet", "m_planetary"]
    g = {n: gb.get(n) for n in names}
    g.update({n: gb.fmu.getInteger([gb.vr[n]])[0]
              for n in ["z_planet", "z_ring", "z_sun", "n_planets"]})
    yield q1, q2, g
    for s in (rotor, gen, gb):
        s.close()


def bisect(f, a, b, tol=1e-13):
    fa = f(a)
    assert fa * f(b) < 0, "no sign change"
    while b - a > tol * max(1.0, abs(a)):
        m = 0.5 * (a + b)
        fm = f(m)
        if (fm > 0) == (fa > 0):
            a, fa = m, fm
        else:
            b = m
    return 0.5 * (a + b)


@pytest.fixture(scope="module")
def operating_point(companions):
    """The operating root of Q1(v, omega) - N Q2(N omega) at 8 m/s: the highest-speed stable one
    (torque excess falls through 0 with rising speed; a second stable root sits in deep stall
    near 0.31 rad/s, an unstable one between them)."""
    q1, q2, g = companions
    n = g["N"]

    def excess(w):
        return q1(V_STEADY, w) - n * q2(n * w)

    grid = np.linspace(0.3, 2.5, 221)
    values = [excess(w) for w in grid]
    # stable equilibria: excess goes from + to - with rising speed
    roots = [bisect(excess, grid[i], grid[i + 1]) for i in range(len(grid) - 1)
             if values[i] > 0 > values[i + 1]]
    assert roots and 1.0 < roots[-1] < 2.0, roots
    return roots[-1]


# ---------------------------------------------------------------------------------------------
# The system files


def test_connections_are_named_once_and_agree_in_both_files():
    expected = {
        ("rotor", "Q1", "gearbox", "Q1"),
        ("generator", "Q2", "gearbox", "Q2"),
        ("gearbox", "omega_rotor", "rotor", "omega"),
        ("gearbox", "omega_gen", "generator", "omega_gen"),
    }
    osp = cc.connections()
    assert len(osp) == len(set(osp)) == 4
    assert set(osp) == expected
    with zipfile.ZipFile(cc.ssp_path()) as z:
        names = set(z.namelist())
        assert names == {"SystemStructure.ssd", "resources/Rotor.fmu", "resources/Gearbox.fmu",
                         "resources/Generator.fmu"}
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription"}
    ssd = set()
    wind_connections = []
    for c in root.iterfind(".//ssd:Connection", ns):
        if c.get("startElement") is None:
            wind_connections.append((c.get("startConnector"), c.get("endElement"),
                                     c.get("endConnector")))
        else:
            ssd.add((c.get("startElement"), c.get("startConnector"), c.get("endElement"),
                     c.get("endConnector")))
    assert ssd == expected
    assert wind_connections == [("v_wind", "rotor", "v")]


def test_both_files_carry_the_same_default_parameters():
    ssd = cc.system_parameters()
    assert ssd["generator.mode"] == 2
    assert ssd["gearbox.preload"] is True
    root = ET.parse(cc.osp_path()).getroot()
    osp = {}
    for sim in root.iterfind(".//osp:Simulator", cc.OSP_NS):
        for iv in sim.iterfind(".//osp:InitialValue", cc.OSP_NS):
            (el,) = list(iv)
            osp[f"{sim.get('name')}.{iv.get('variable')}"] = cc._typed(
                el.tag.split("}")[1], el.get("value"))
    assert osp == ssd


# ---------------------------------------------------------------------------------------------
# Wind


def test_wind_kinds(tmp_path):
    assert wind_mod.parse("constant:8")(123.0) == 8.0
    g = wind_mod.parse("gust:8:12:5")
    assert (g(4.999), g(5.0), g(100.0)) == (8.0, 12.0, 12.0)
    g = wind_mod.parse("gust:8:12:5:2")
    assert (g(4.9), g(6.9), g(7.0)) == (8.0, 12.0, 8.0)
    csv = tmp_path / "wind.csv"
    csv.write_text("time,v\n0,6\n10,10\n20,10\n")
    s = wind_mod.parse(f"csv:{csv}")
    assert s(-1.0) == 6.0 and s(5.0) == pytest.approx(8.0, abs=1e-15) and s(30.0) == 10.0
    for bad in ("constant:-1", "gust:8:12", "breeze:3", "csv:"):
        with pytest.raises(ValueError):
            wind_mod.parse(bad)
    csv.write_text("time,v\n0,6\n0,7\n")
    with pytest.raises(ValueError):
        wind_mod.parse(f"csv:{csv}")


# ---------------------------------------------------------------------------------------------
# Steady state below rated


STEADY_STOP = 60.0  # s; the rigid-body mode relaxes with tau ≈ 5.6 s (see docs)
START_OFFSET = 1.03  # start 3 % above the root, so that the run must settle onto it


@pytest.mark.parametrize("master", ["libcosim", "fmpy"])
def test_steady_state_at_the_independent_root(master, operating_point, companions):
    q1, q2, g = companions
    w0 = operating_point
    run = cc.run_libcosim if master == "libcosim" else cc.run_fmpy
    r = run(wind_mod.Constant(V_STEADY), STEADY_STOP,
            {"gearbox.omega_rotor_start": START_OFFSET * w0})
    w = r["gearbox.omega_rotor"]
    assert abs(w[0] / w0 - START_OFFSET) < 2e-3
    # settled: within 1e-5 of the root, and the last 5 s no longer drifting
    rel = abs(w[-1] - w0) / w0
    last5 = r["time"] >= STEADY_STOP - 5.0
    assert rel < 1e-5, f"{master}: omega_rotor {w[-1]} vs root {w0} (rel {rel:.2e})"
    assert np.ptp(w[last5]) / w0 < 1e-5
    assert r["gearbox.omega_gen"][-1] == pytest.approx(g["N"] * w0, rel=1e-5)
    # torques balance through the ratio, and the sun shaft carries Q1/i_p
    assert r["rotor.Q1"][-1] == pytest.approx(q1(V_STEADY, w0), rel=1e-4)
    assert r["generator.Q2"][-1] == pytest.approx(q2(g["N"] * w0), rel=1e-4)
    assert r["gearbox.M"][-1] == pytest.approx(r["rotor.Q1"][-1] / g["i_p"], rel=1e-4)
    # aerodynamic power equals generator power at steady state within 0.5 %
    p_aero, p_el = r["rotor.P_aero"][-1], r["generator.P_el"][-1]
    assert abs(p_aero - p_el) / p_el < 5e-3, (p_aero, p_el)


# ---------------------------------------------------------------------------------------------
# Step gust


def _rigid_split(g):
    """Inertias upstream (J_A, rotor-referred) and downstream (J_B, wheel-4-referred) of the sun
    shaft, from the gearbox parameters (docs/model.md, two-mass model)."""
    r_sun = g["m_planetary"] * g["z_sun"] / 2
    r_planet = g["m_planetary"] * g["z_planet"] / 2
    a = r_sun + r_planet
    n = g["n_planets"]
    j_a = (g["J_rotor"] + g["J_carrier"] + n * g["m_planet"] * a**2
           + n * g["J_planet"] * (1 - g["z_ring"] / g["z_planet"]) ** 2 + g["J_sun"] * g["i_p"] ** 2)
    j_b = g["J_4"] + g["J_int"] * g["i_2"] ** 2 + (g["J_5p"] + g["J_gen"]) * (g["i_2"] * g["i_3"]) ** 2
    return j_a, j_b


def test_step_gust_torque_response(operating_point, companions):
    q1, _, g = companions
    w0, t0, v1 = operating_point, 5.0, 12.0
    r = cc.run_libcosim(wind_mod.Gust(V_STEADY, v1, t0), t0 + 1.0,
                        {"gearbox.omega_rotor_start": w0})
    t = r["time"]
    before = (t > t0 - 1.0) & (t <= t0)
    k = int(np.argmax(t > t0))  # first step that runs with the gust (libcosim: wind(t) in step t)
    dq1 = r["rotor.Q1"][k] - r["rotor.Q1"][before].mean()
    dq1_expected = q1(v1, w0) - q1(V_STEADY, w0)
    assert dq1 > 0
    assert dq1 == pytest.approx(dq1_expected, rel=1e-3)
    # M rises, by the order of dQ1/i_p but well below it: at first the sun shaft only
    # accelerates the downstream inertia, dM = J_B i_p dQ1 / (J_A + J_B i_p^2) (rigid split)
    after = (t > t0) & (t <= t0 + 0.5)
    m_before = r["gearbox.M"][before].mean()
    dm = r["gearbox.M"][after].mean() - m_before
    j_a, j_b = _rigid_split(g)
    j_tot = j_a + j_b * g["i_p"] ** 2
    dm_rigid = j_b * g["i_p"] * dq1_expected / j_tot
    assert r["gearbox.M"][before].std() < 1e-3 * m_before  # settled before the gust
    assert dm > 0
    assert 0.05 < dm / (dq1 / g["i_p"]) < 1.0
    assert dm == pytest.approx(dm_rigid, rel=0.3)
    # ... and, as Q2 follows the speed, M tracks the quasi-static torque of the rigid chain under
    # the present torques, M_qs = (J_B i_p Q1 + J_A i_2 i_3 Q2) / J_tot, about which it vibrates
    m_qs = (j_b * g["i_p"] * r["rotor.Q1"] + j_a * g["i_2"] * g["i_3"] * r["generator.Q2"]) / j_tot
    assert abs(r["gearbox.M"][after].mean() - m_qs[after].mean()) < 0.05 * dm


# ---------------------------------------------------------------------------------------------
# The two masters agree


AGREE_STOP = 3.0


def _compare(a, b):
    n = min(len(a["time"]), len(b["time"]))  # fmpy's float time loop may run one extra step
    assert np.allclose(a["time"][:n], b["time"][:n], rtol=0, atol=1e-9)
    worst = {}
    for comp, names in cc.RECORDED.items():
        for name in names:
            key = f"{comp}.{name}"
            x, y = a[key][:n], b[key][:n]
            scale = max(1.0, float(np.max(np.abs(x))))
            worst[key] = float(np.max(np.abs(x - y))) / scale
    return n, worst


def test_masters_agree_with_aligned_start_and_wind_timing():
    # preload off: fmpy sets nothing before initialization, so its gearbox cannot preload
    params = {"gearbox.preload": False}
    w = wind_mod.Gust(V_STEADY, 10.0, 1.0)
    a = cc.run_fmpy(w, AGREE_STOP, params)
    b = cc.run_libcosim(w, AGREE_STOP, params, emulate_fmpy=True)
    n, worst = _compare(a, b)
    assert n >= int(round(AGREE_STOP / cc.step_size()))
    bad = {k: v for k, v in worst.items() if not v <= 1e-6}
    assert not bad, bad
    # the run is not trivial: the gust and the start transient are in it
    assert np.ptp(a["gearbox.M"][:n]) > 1e4


def test_masters_differ_without_alignment():
    """libcosim's own start (initial values propagated, wind in the step it is set) is not
    fmpy's: the alignment above is what makes them agree."""
    params = {"gearbox.preload": False}
    w = wind_mod.Constant(V_STEADY)
    a = cc.run_fmpy(w, 0.5, params)
    b = cc.run_libcosim(w, 0.5, params)
    _, worst = _compare(a, b)
    assert worst["gearbox.M"] > 1e-3


# ---------------------------------------------------------------------------------------------
# The examples run


@pytest.mark.parametrize("script", ["cosim_libcosimpy.py", "cosim_fmpy_ssp.py"])
@pytest.mark.parametrize("wind_kind", ["gust", "csv"])
def test_example_runs(script, wind_kind, tmp_path):
    if wind_kind == "gust":
        spec = "gust:8:12:0.2"
    else:
        csv = tmp_path / "wind.csv"
        csv.write_text("time,v\n0,8\n0.3,9\n0.5,7\n")
        spec = f"csv:{csv}"
    png = tmp_path / "out.png"
    proc = subprocess.run(
        [sys.executable, str(EXAMPLES / script), "--wind", spec, "--stop-time", "0.5",
         "--output", str(png)],
        capture_output=True, text=True, timeout=300, cwd=tmp_path,
    )
    assert proc.returncode == 0, proc.stderr
    assert png.is_file() and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "omega_rotor" in proc.stdout
    assert math.isfinite(float(proc.stdout.split("omega_rotor = ")[1].split()[0]))


def test_example_rejects_a_bad_wind(tmp_path):
    proc = subprocess.run(
        [sys.executable, str(EXAMPLES / "cosim_libcosimpy.py"), "--wind", "breeze:3",
         "--output", str(tmp_path / "x.png")],
        capture_output=True, text=True, timeout=120,
    )
    assert proc.returncode == 2 and "bad wind spec" in proc.stderr

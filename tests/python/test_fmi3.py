"""The FMI 3.0 archives (``target/fmu/fmi3/*.fmu``) through fmpy, an independent FMI 3.0 importer.

- ``fmpy validate`` finds no problem in any of the three archives.
- Gearbox in Model Exchange (fmpy's CVODE, rtol = 1e-8) against Co-Simulation (the FMU's exact
  matrix-exponential step, exact at every communication point for inputs held over the step),
  full chain and two-mass model, under load steps.

  The bound on the states, per state x_j: ``|x_ME - x_CS| <= K * rtol * (max|x_j| + nominal_j)``
  with K = 1e4. CVODE keeps the local error of each step below ``rtol * |x_j| + atol_j`` and fmpy
  sets ``atol_j = rtol * nominal_j``; for a stable, lightly damped linear system the local errors
  add up over the run without growing exponentially, so the global error is at most about the
  number of integrator steps times that weight. With modes up to a few hundred Hz CVODE takes
  of the order of 1e3..1e4 steps over the 0.3 s run at this tolerance: K = 1e4 (the largest
  ratio measured is about 1e3). rtol is not taken tighter because below ~1e-9 the rounding of
  those steps, not the tolerance, sets CVODE's error (the needed K then grows as rtol shrinks).
  A rounding term of 64 eps max|y| covers outputs that depend on the inputs only.
  The outputs are y = C x + D u with the same u in both runs, so their bound is that state
  bound carried through |C|: ``|y_ME - y_CS| <= sum_j |C_ij| * K * rtol * (max|x_j| + nominal_j)``,
  with C from the FMU's directional derivatives (checked against central differences in
  tests/conformance_fmi3.rs). This matters for alpha_sun: a small difference of large
  stiffness terms, so its error is large relative to its own size. That the difference *is*
  solver error, not a model mismatch, is checked separately: it shrinks by more than 10x when
  rtol shrinks 1000x.
- FMI 3.0 Co-Simulation gives the FMI 2.0 Co-Simulation results bit for bit (one core behind
  both fronts).
- Rotor and Generator have no continuous states: ME and CS agree to rounding.
"""

import numpy as np
import pytest

from conftest import REPO_ROOT

FMI3 = REPO_ROOT / "target" / "fmu" / "fmi3"
FMI2 = REPO_ROOT / "target" / "fmu"
OUTPUTS = ["delta", "delta_sync", "delta_vib", "M", "alpha_sun", "omega_rotor", "omega_gen"]
Q1, Q2 = 768.7e3, 7957.7


def _fmu(directory, name):
    p = directory / f"{name}.fmu"
    if not p.is_file():
        pytest.fail(
            f"{p} is missing: build it first with `cargo run --release -p fmu-build` "
            "(scripts/test.sh does this)",
            pytrace=False,
        )
    return str(p)


def _load_steps():
    """Piecewise-constant inputs: rated load, a 20 % rotor-torque step at 0.1 s, a generator
    torque step at 0.2 s. Two rows at one time make fmpy treat it as a discontinuity (an event
    in ME); between rows the values are constant, so linear interpolation changes nothing."""
    rows = [
        (0.0, Q1, Q2),
        (0.1, Q1, Q2),
        (0.1, 1.2 * Q1, Q2),
        (0.2, 1.2 * Q1, Q2),
        (0.2, 1.2 * Q1, 1.1 * Q2),
        (1.0, 1.2 * Q1, 1.1 * Q2),
    ]
    return np.array(rows, dtype=[("time", "f8"), ("Q1", "f8"), ("Q2", "f8")])


def _simulate(path, fmi_type, model, stop=0.3, rtol=1e-10, dt=1e-3, outputs=OUTPUTS):
    from fmpy import simulate_fmu

    return simulate_fmu(
        path,
        fmi_type=fmi_type,
        stop_time=stop,
        output_interval=dt,
        step_size=dt,
        relative_tolerance=rtol,
        input=_load_steps(),
        start_values={"model": model, "preload": True},
        output=outputs,
    )


EVENT_TIMES = (0.1, 0.2)


def _common_points(cs, me):
    """The output points both results have, away from the input steps: fmpy's ME result has two
    rows at an event (before and after), and the outputs with direct feed-through jump there."""

    def keep(r):
        t = r["time"]
        unique = np.r_[np.diff(t) > 0, True] & np.r_[True, np.diff(t) > 0]
        away = np.all([np.abs(t - te) > 1e-9 for te in EVENT_TIMES], axis=0)
        return r[unique & away]

    cs, me = keep(cs), keep(me)
    assert len(cs) == len(me) > 250
    assert np.allclose(cs["time"], me["time"], rtol=0, atol=1e-12)
    return cs, me


@pytest.mark.parametrize("name", ["Gearbox", "Rotor", "Generator"])
def test_fmpy_validate_is_clean_for_fmi3(name):
    from fmpy.validation import validate_fmu

    problems = validate_fmu(_fmu(FMI3, name))
    assert problems == [], "\n".join(problems)


@pytest.mark.parametrize("name", ["Gearbox", "Rotor", "Generator"])
def test_fmi3_archives_declare_both_interfaces(name):
    from fmpy import read_model_description

    md = read_model_description(_fmu(FMI3, name))
    assert md.fmiVersion == "3.0"
    assert md.modelExchange is not None and md.coSimulation is not None
    assert md.coSimulation.canHandleVariableCommunicationStepSize


STATES = [f"x[{k}]" for k in range(1, 17)]


def _output_map(path, model):
    """C = d outputs / d states of the ME FMU (fmi3GetDirectionalDerivative), the nominals of
    the states, as numpy arrays."""
    from fmpy import extract, read_model_description
    from fmpy.fmi3 import FMU3Model

    md = read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    nominal = np.array([float(v.nominal or 1.0) for v in md.modelVariables if v.name in STATES])
    d = extract(path)
    fmu = FMU3Model(
        guid=md.guid,
        unzipDirectory=d,
        modelIdentifier=md.modelExchange.modelIdentifier,
        instanceName="jacobian",
    )
    fmu.instantiate()
    fmu.setInt32([vr["model"]], [model])
    fmu.enterInitializationMode()
    fmu.setFloat64([vr["Q1"], vr["Q2"]], [Q1, Q2])
    fmu.exitInitializationMode()
    c = np.array(
        [
            [fmu.getDirectionalDerivative([vr[y]], [vr[x]], [1.0])[0] for x in STATES]
            for y in OUTPUTS
        ]
    )
    fmu.terminate()
    fmu.freeInstance()
    return c, nominal


@pytest.mark.parametrize("model", [2, 1], ids=["full", "two-mass"])
def test_gearbox_me_cvode_agrees_with_exact_cs_within_the_tolerance_bound(model):
    path = _fmu(FMI3, "Gearbox")
    rtol, k = 1e-8, 1e4
    cs = _simulate(path, "CoSimulation", model, outputs=OUTPUTS + STATES)
    me = _simulate(path, "ModelExchange", model, rtol=rtol, outputs=OUTPUTS + STATES)
    cs, me = _common_points(cs, me)
    c, nominal = _output_map(path, model)
    x_bound = np.array(
        [k * rtol * (np.max(np.abs(cs[x])) + nominal[j]) for j, x in enumerate(STATES)]
    )
    for j, x in enumerate(STATES):
        err = np.max(np.abs(me[x] - cs[x]))
        assert err <= x_bound[j], f"{x}: max |ME - CS| = {err:.3e} > {x_bound[j]:.3e}"
    for i, name in enumerate(OUTPUTS):
        bound = np.abs(c[i]) @ x_bound + 64 * np.finfo(float).eps * np.max(np.abs(cs[name]))
        err = np.max(np.abs(me[name] - cs[name]))
        assert err <= bound, f"{name}: max |ME - CS| = {err:.3e} > {bound:.3e}"
    # preloaded: M is the steady Q1/i_p until the first load step, which then excites the chain
    # (the test is not of a flat line)
    m, t = cs["M"], cs["time"]
    assert np.ptp(m[t < 0.1]) < 1e-6 * abs(m[0])
    assert np.ptp(m[t > 0.1]) > 1e-2 * abs(m[0])


def test_gearbox_me_difference_is_solver_error_it_shrinks_with_the_tolerance():
    path = _fmu(FMI3, "Gearbox")
    cs = _simulate(path, "CoSimulation", 2)
    loose = _simulate(path, "ModelExchange", 2, rtol=1e-6)
    tight = _simulate(path, "ModelExchange", 2, rtol=1e-9)
    _, loose = _common_points(cs, loose)
    cs, tight = _common_points(cs, tight)
    for name in ["M", "delta", "omega_gen"]:
        e_loose = np.max(np.abs(loose[name] - cs[name]))
        e_tight = np.max(np.abs(tight[name] - cs[name]))
        assert e_tight < e_loose / 10, f"{name}: {e_tight:.3e} vs {e_loose:.3e}"


@pytest.mark.parametrize("model", [2, 1], ids=["full", "two-mass"])
def test_gearbox_fmi3_cs_equals_fmi2_cs_bit_for_bit(model):
    r3 = _simulate(_fmu(FMI3, "Gearbox"), "CoSimulation", model)
    r2 = _simulate(_fmu(FMI2, "Gearbox"), "CoSimulation", model)
    for name in ["time"] + OUTPUTS:
        a, b = np.ascontiguousarray(r3[name]), np.ascontiguousarray(r2[name])
        assert np.array_equal(a.view(np.uint64), b.view(np.uint64)), name


@pytest.mark.parametrize(
    "name,outputs,inputs",
    [
        ("Rotor", ["Q1", "P_aero", "thrust", "tsr"], {"v": 11.5, "omega": 1.95, "pitch": 0.0}),
        ("Generator", ["Q2", "P_el"], {"omega_gen": 190.0}),
    ],
)
def test_stateless_fmus_me_equals_cs(name, outputs, inputs):
    from fmpy import simulate_fmu

    path = _fmu(FMI3, name)
    res = {}
    for kind in ["ModelExchange", "CoSimulation"]:
        res[kind] = simulate_fmu(
            path,
            fmi_type=kind,
            stop_time=0.05,
            output_interval=1e-2,
            start_values=inputs,
            output=outputs,
        )
    for o in outputs:
        me, cs = res["ModelExchange"][o], res["CoSimulation"][o]
        assert np.all(np.isfinite(cs)), o
        assert np.allclose(me, cs, rtol=1e-12, atol=0.0), f"{name}.{o}: {me} vs {cs}"

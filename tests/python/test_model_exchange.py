"""FMI 2.0 Model Exchange of Gearbox.fmu (and Rotor, Generator) against its exact Co-Simulation.

fmpy integrates the ME interface with its CVODE solver (BDF, relative tolerance 1e-10, absolute
tolerance 1e-10 times each state's ``nominal`` from modelDescription.xml, which fmpy reads through
``fmi2GetNominalsOfContinuousStates``). The CS interface advances the same linear model with the
exact matrix exponential (zero-order hold between input changes, which is exact for the
piecewise-constant inputs used here), so the CS result is the reference up to round-off.

Bound tested, at every output point, for every output y:

    |y_ME - y_CS| <= 1e-6 * scale(y),   scale(y) = max over the run of |y_CS|

CVODE controls the local error per step to ~rtol relative to each state's size; over the few
thousand steps of these runs the global error grows roughly linearly with the number of steps,
so 1e4 * rtol relative to the output's scale is a fair bound with margin, and still six orders
of magnitude below the outputs themselves (a wrong derivative, a missed load step or a wrong
nominal shows up at the percent level). A signed output that passes through zero is measured
against its scale over the run, not its momentary value, which would make any bound meaningless
at the zero crossings.

The one exception is alpha_sun, an acceleration, tested to 3e-4 of its scale (see
BOUND_ACCELERATION). Measured (fmpy 0.3.32): ME and CS agree to 1e-7 of scale or better for every
other output, and alpha_sun of the undamped full chain to 7e-5.
"""

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

RTOL = 1e-10
BOUND = 1e-6  # relative to each output's scale over the run, see the module docstring
# alpha_sun is an acceleration: it weighs each mode with omega^2, so the undamped (beta = 0)
# 5.2 kHz mode of the full chain, whose tiny amplitude CVODE tracks within its tolerance in the
# positions, enters it omega_max/omega_1 ~ 600 times more strongly than it enters the speeds.
BOUND_ACCELERATION = 3e-4

# Rated load and load steps: Q1 and Q2 change mid-run (a gust, a generator torque step).
Q1_RATED = 768.7e3  # N·m, 1.5 MW at 18.7 rpm
Q2_RATED = 7957.7  # N·m, 1.5 MW at 1800 rpm
STOP = 0.2  # s
INTERVAL = 1e-3  # s


def load_steps():
    """Q1 and Q2 piecewise constant with steps at 0.05 s and 0.12 s (fmpy makes both interfaces
    stop at the step times: a time event in ME, a shortened communication step in CS)."""
    t = [0.0, 0.05, 0.05, 0.12, 0.12, STOP]
    q1 = [Q1_RATED, Q1_RATED, 1.2 * Q1_RATED, 1.2 * Q1_RATED, 0.7 * Q1_RATED, 0.7 * Q1_RATED]
    q2 = [Q2_RATED, Q2_RATED, Q2_RATED, Q2_RATED, 1.1 * Q2_RATED, 1.1 * Q2_RATED]
    return np.array(list(zip(t, q1, q2)), dtype=[("time", np.float64), ("Q1", np.float64), ("Q2", np.float64)])


def outputs_of(md):
    return [v.name for v in md.modelVariables if v.causality == "output"]


def both(path, start_values, signals, outputs):
    common = dict(
        stop_time=STOP,
        output_interval=INTERVAL,
        start_values=start_values,
        input=signals,
        output=outputs,
        validate=False,
    )
    me = simulate_fmu(str(path), fmi_type="ModelExchange", solver="CVode", relative_tolerance=RTOL, **common)
    cs = simulate_fmu(str(path), fmi_type="CoSimulation", **common)
    return me, cs


def on_grid(result):
    """The rows at the regular output points. At a load step fmpy's ME loop records the point
    before and after the event, its CS loop only the one before (the outputs of the step that
    ends there, computed with the old inputs): the first row at each point is compared."""
    grid = np.arange(round(STOP / INTERVAL) + 1) * INTERVAL
    t = result["time"]
    rows = []
    for tk in grid:
        hits = np.flatnonzero(np.isclose(t, tk, rtol=0.0, atol=1e-12))
        assert hits.size, f"no output at t = {tk}"
        rows.append(hits[0])
    return result[rows]


def assert_agree(me, cs, outputs, ctx):
    me, cs = on_grid(me), on_grid(cs)
    for name in outputs:
        scale = np.max(np.abs(cs[name]))
        assert np.all(np.isfinite(me[name])), f"{ctx}: {name} not finite"
        err = np.max(np.abs(me[name] - cs[name]))
        bound = BOUND_ACCELERATION if name == "alpha_sun" else BOUND
        assert err <= bound * scale, f"{ctx}: {name}: max |ME - CS| = {err:.3e} > {bound:g} * {scale:.3e}"
        print(f"{ctx}: {name}: max |ME - CS| / scale = {err / scale:.2e}")


def test_me_has_states_with_nominals(model_description):
    """The ME interface declares 16 states whose nominals suit a variable-step solver:
    deflections ~1e-4 rad, speeds of order 1-200 rad/s, not the default 1."""
    md = model_description
    assert md.modelExchange is not None and md.coSimulation is not None
    assert md.numberOfContinuousStates == 16
    assert md.numberOfEventIndicators == 0
    nominals = {d.variable.name: d.variable.nominal for d in md.derivatives}
    assert len(nominals) == 16
    states = [d.variable.derivative for d in md.derivatives]
    assert [s.name for s in states] == [f"x[{k}]" for k in range(1, 17)]
    deflections = [s.nominal for s in states[1:8]]
    assert all(n is not None and 1e-7 <= float(n) <= 1e-2 for n in deflections), deflections


@pytest.mark.parametrize("model", [1, 2], ids=["two-mass", "full"])
@pytest.mark.parametrize("beta", [0.0, 1e-4], ids=["beta0", "beta1e-4"])
def test_gearbox_me_agrees_with_exact_cs_under_load_steps(fmu_path, model_description, model, beta):
    outputs = outputs_of(model_description)
    assert {"M", "delta", "omega_rotor", "omega_gen", "alpha_sun"} <= set(outputs)
    me, cs = both(fmu_path, {"model": model, "beta": beta}, load_steps(), outputs)
    assert_agree(me, cs, outputs, f"model={model} beta={beta}")
    # the load steps really act: the sun-shaft torque changes by several percent
    i_step = round(0.05 / INTERVAL)
    assert abs(cs["M"][-1] - cs["M"][i_step]) > 0.05 * abs(cs["M"][i_step])


def test_gearbox_me_reads_the_states_back(fmu_path, model_description):
    """The states fmpy integrates are the FMU's own: x[9] is the output omega_rotor at every
    point, and x[1] (rotor angle) is its integral (trapezoidal rule over the 1 ms intervals,
    whose error for this smooth speed is far below 1e-3 of the angle's range)."""
    me = simulate_fmu(
        str(fmu_path),
        fmi_type="ModelExchange",
        solver="CVode",
        relative_tolerance=RTOL,
        stop_time=STOP,
        output_interval=INTERVAL,
        input=load_steps(),
        output=["x[1]", "x[9]", "omega_rotor"],
        validate=False,
    )
    me = on_grid(me)
    assert np.allclose(me["x[9]"], me["omega_rotor"], rtol=1e-12, atol=0.0)
    angle = np.concatenate([[0.0], np.cumsum(0.5 * (me["x[9]"][1:] + me["x[9]"][:-1]) * INTERVAL)])
    assert np.ptp(me["x[1]"]) > 0.0
    assert np.max(np.abs(me["x[1]"] - me["x[1]"][0] - angle)) <= 1e-3 * np.ptp(me["x[1]"])


def static_inputs(names_values):
    """Inputs piecewise constant with a step at 0.05 s and 0.12 s (value, after, later)."""
    t = [0.0, 0.05, 0.05, 0.12, 0.12, STOP]
    dtype = [("time", np.float64)] + [(n, np.float64) for n in names_values]
    rows = []
    for i, ti in enumerate(t):
        k = 0 if i < 2 else (1 if i < 4 else 2)
        rows.append((ti, *[vals[k] for vals in names_values.values()]))
    return np.array(rows, dtype=dtype)


@pytest.mark.parametrize(
    "name, start, inputs",
    [
        ("Rotor", {}, {"v": (8.0, 11.0, 12.0), "omega": (1.6, 1.9, 2.0), "pitch": (0.0, 0.0, 0.05)}),
        # the variable-speed law below rated speed, so that Q2 follows omega_gen
        ("Generator", {"mode": 2}, {"omega_gen": (100.0, 120.0, 140.0)}),
    ],
)
def test_stateless_fmus_me_agree_with_cs(repo_root, name, start, inputs):
    """Rotor and Generator have no continuous states in ME: their outputs are the same static
    maps of the inputs as in CS, so both interfaces must agree to round-off at every point."""
    path = repo_root / "target" / "fmu" / f"{name}.fmu"
    md = read_model_description(str(path))
    assert md.modelExchange is not None and md.coSimulation is not None
    assert md.numberOfContinuousStates == 0
    outputs = [v.name for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
    me, cs = both(path, start, static_inputs(inputs), outputs)
    me, cs = on_grid(me), on_grid(cs)
    for o in outputs:
        scale = max(np.max(np.abs(cs[o])), 1e-300)
        err = np.max(np.abs(me[o] - cs[o]))
        assert err <= 1e-12 * scale, f"{name}.{o}: max |ME - CS| = {err:.3e}, scale {scale:.3e}"
        assert np.ptp(cs[o]) > 0.0, f"{name}.{o} never changes: the inputs do not exercise it"

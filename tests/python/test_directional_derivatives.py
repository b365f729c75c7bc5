"""fmi2GetDirectionalDerivative of Gearbox.fmu, through fmpy, against independent references.

(a) central finite differences of the FMU's own fmi2GetDerivatives and outputs (the model is
    linear, so a central difference is exact up to round-off of the differenced values);
(b) the state-space matrices A, B, C, D built here in numpy from the parameters in
    modelDescription.xml, following docs/model.md (rigid-relative coordinates
    theta = s*theta_rotor + d, M q'' + beta*K_q q' + K_q q = T^T B_u u with M = T^T J T and
    K_q = T^T K T) with J, K and s from closed_forms.py (full chain) and the two-mass model
    of model.md / paper section 4;
(c) CS: outputs w.r.t. inputs equal D;
(d) bad calls give fmi2Error with a message;
(e) every nonzero partial is a declared ModelStructure dependency.
"""

import math
import shutil
import tempfile
from ctypes import byref

import numpy as np
import pytest
from closed_forms import TwoMass, full_chain, ratios
from fmpy import extract
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Model,
    FMU2Slave,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)

FMI2_ERROR = 3
OUTPUTS = ["delta", "delta_sync", "delta_vib", "M", "alpha_sun", "omega_rotor", "omega_gen"]
INPUTS = ["Q1", "Q2"]
STATES = [f"x[{k}]" for k in range(1, 17)]
DERS = [f"der(x[{k}])" for k in range(1, 17)]
Q_RATED = (768.7e3, 7957.7)


class Instance:
    """An FMU2Model or FMU2Slave instance initialized at rated load, with a capturing logger."""

    def __init__(self, md, unzipped, me, model, beta):
        self.md = md
        self.ended_by_error = False  # set by a test that leaves the instance in state Error
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.messages = []
        cls, ident = (FMU2Model, md.modelExchange) if me else (FMU2Slave, md.coSimulation)
        self.fmu = cls(
            guid=md.guid,
            unzipDirectory=unzipped,
            modelIdentifier=ident.modelIdentifier,
            instanceName="dd",
        )
        self._cb = fmi2CallbackFunctions()
        self._logger = fmi2CallbackLoggerTYPE(self._log)
        self._cb.logger = self._logger
        from fmpy.logging import addLoggerProxy

        addLoggerProxy(byref(self._cb))
        self.fmu.instantiate(callbacks=self._cb, loggingOn=False)
        self.fmu.setInteger([self.vr["model"]], [model])
        self.fmu.setReal([self.vr["beta"]], [beta])
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        self.fmu.setReal([self.vr["Q1"], self.vr["Q2"]], list(Q_RATED))
        self.fmu.exitInitializationMode()
        self.me = me
        if me:
            self.fmu.newDiscreteStates()
            self.fmu.enterContinuousTimeMode()
            # a state away from the initial one, so every partial is probed at a generic point
            x = self.x()
            nom = self.nominals()
            rng = np.random.default_rng(7)
            x = x + nom * rng.uniform(-1.0, 1.0, x.size)
            self._set_x(x)

    def _set_x(self, x):
        from ctypes import POINTER, c_double, cast

        arr = np.ascontiguousarray(x, dtype=np.float64)
        self.fmu.setContinuousStates(cast(arr.ctypes.data, POINTER(c_double)), arr.size)

    def _log(self, env, name, status, category, message):
        self.messages.append((int(status), (message or b"").decode("utf-8", "replace")))

    def x(self):
        from ctypes import POINTER, c_double, cast

        arr = np.zeros(16)
        self.fmu.getContinuousStates(cast(arr.ctypes.data, POINTER(c_double)), 16)
        return arr

    def nominals(self):
        from ctypes import POINTER, c_double, cast

        arr = np.zeros(16)
        self.fmu.getNominalsOfContinuousStates(cast(arr.ctypes.data, POINTER(c_double)), 16)
        return arr

    def dx(self):
        from ctypes import POINTER, c_double, cast

        arr = np.zeros(16)
        self.fmu.getDerivatives(cast(arr.ctypes.data, POINTER(c_double)), 16)
        return arr

    def refs(self, names):
        return [self.vr[n] for n in names]

    def dd(self, unknowns, knowns, seed):
        return np.array(self.fmu.getDirectionalDerivative(self.refs(unknowns), self.refs(knowns), list(seed)))

    def jacobian(self, unknowns, knowns):
        """Column by column, one unit seed per known."""
        cols = []
        for j in range(len(knowns)):
            seed = np.zeros(len(knowns))
            seed[j] = 1.0
            cols.append(self.dd(unknowns, knowns, seed))
        return np.array(cols).T

    def free(self):
        # An instance that returned fmi2Error is in state Error (FMI 2.0 section 2.1.3), where
        # fmi2Terminate is not allowed: it is freed at once.
        if not self.ended_by_error:
            self.fmu.terminate()
        self.fmu.freeInstance()


@pytest.fixture(scope="module")
def unzipped_dd(fmu_path):
    d = tempfile.mkdtemp(prefix="gearbox_dd_")
    extract(str(fmu_path), d)
    yield d
    shutil.rmtree(d, ignore_errors=True)


@pytest.fixture
def make(model_description, unzipped_dd):
    made = []

    def f(me=True, model=2, beta=0.0):
        inst = Instance(model_description, unzipped_dd, me, model, beta)
        made.append(inst)
        return inst

    yield f
    for inst in made:
        inst.free()


# ---- independent state-space matrices ---------------------------------------------------------


def state_space_full(p, beta):
    """A (16x16), B (16x2), C (7x16), D (7x2) of the full chain in x = [q, q'], q = [theta_rotor,
    d_1..d_7], from J, K, s of closed_forms.full_chain (docs/model.md, 'Coordinates')."""
    J, K, s = full_chain(p)
    n = 8
    T = np.eye(n)
    T[:, 0] = s
    Jm = np.diag(J)
    M = T.T @ Jm @ T
    Kq = T.T @ K @ T
    # K s = 0: the first row and column of K_q vanish (exactly in the model, to round-off here)
    Kq[0, :] = 0.0
    Kq[:, 0] = 0.0
    Bu = np.zeros((n, 2))
    Bu[0, 0] = 1.0  # Q1 drives the rotor
    Bu[n - 1, 1] = -1.0  # Q2 brakes the generator
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ Kq, -beta * Minv @ Kq]])
    B = np.vstack([np.zeros((n, 2)), Minv @ T.T @ Bu])
    _, _, _, N = ratios(p)
    SUN, W4, GEN = 3, 4, 7
    C = np.zeros((7, 2 * n))
    D = np.zeros((7, 2))
    # delta = theta_gen - N theta_rotor = d_7 (s_gen = N)
    C[0, GEN] = 1.0
    # delta_sync: delta of the quasi-static solution K th = B_u u - J s a, a = s^T B_u u / s^T J s
    for j in range(2):
        u = np.zeros(2)
        u[j] = 1.0
        a = s @ Bu @ u / (s @ Jm @ s)
        th = np.linalg.lstsq(K, Bu @ u - Jm @ s * a, rcond=None)[0]
        D[1, j] = th[GEN] - N * th[0]
    C[2] = C[0]
    D[2] = -D[1]
    # M = k_s (theta_sun - theta_4) = k_s (d_3 - d_4) (s_sun = s_4 = i_p)
    C[3, SUN] = p["k_s"]
    C[3, W4] = -p["k_s"]
    # alpha_sun = s_sun q_0'' + d_3''
    row = np.zeros(n)
    row[0] = s[SUN]
    row[SUN] = 1.0
    C[4] = row @ A[n:, :]
    D[4] = row @ B[n:, :]
    C[5, n] = 1.0  # omega_rotor = theta_rotor'
    C[6, n] = N  # omega_gen = N theta_rotor' + d_7'
    C[6, n + GEN] = 1.0
    return A, B, C, D


def state_space_two_mass(p, beta):
    """The two-mass model (model.md, paper section 4) in x[1], x[2], x[9], x[10] =
    [q1, d, q1', d'] with q2 = i_p q1 + d: J_A q1'' = Q1 - i_p M, J_B q2'' = M - i_2 i_3 Q2,
    M = k_s (i_p q1 - q2) (+ beta k_s times its rate). Returned embedded in the 16 states."""
    tm = TwoMass(p)
    g = tm.i_2 * tm.i_3
    ip = tm.i_p
    J = np.diag([tm.J_A, tm.J_B])
    v = np.array([ip, -1.0])
    K = tm.k_s * np.outer(v, v)
    T = np.array([[1.0, 0.0], [ip, 1.0]])
    M = T.T @ J @ T
    Kq = T.T @ K @ T
    Kq[0, :] = 0.0
    Kq[:, 0] = 0.0
    Bu = np.array([[1.0, 0.0], [0.0, -g]])
    Minv = np.linalg.inv(M)
    A2 = np.block([[np.zeros((2, 2)), np.eye(2)], [-Minv @ Kq, -beta * Minv @ Kq]])
    B2 = np.vstack([np.zeros((2, 2)), Minv @ T.T @ Bu])
    C2 = np.zeros((7, 4))
    D2 = np.zeros((7, 2))
    C2[0, 1] = g  # delta = g q2 - N q1 = g d
    D2[1] = [-g * ip / tm.J_A / tm.omega**2, -g * g / tm.J_B / tm.omega**2]  # -g F / w^2
    C2[2] = C2[0]
    D2[2] = -D2[1]
    C2[3, 1] = -tm.k_s  # M = k_s e, e = i_p q1 - q2 = -d
    C2[4] = ip * A2[2]  # alpha_sun = i_p q1''
    D2[4] = ip * B2[2]
    C2[5, 2] = 1.0
    C2[6, 2] = g * ip  # omega_gen = g q2' = g (i_p q1' + d')
    C2[6, 3] = g
    idx = [0, 1, 8, 9]
    A = np.zeros((16, 16))
    B = np.zeros((16, 2))
    C = np.zeros((7, 16))
    A[np.ix_(idx, idx)] = A2
    B[idx] = B2
    C[:, idx] = C2
    return A, B, C, D2


def reference(p, model, beta):
    return state_space_two_mass(p, beta) if model == 1 else state_space_full(p, beta)


def close(actual, expected, rtol, what):
    """Entrywise agreement relative to the largest expected entry in the same row or column: an
    entry that is zero in exact arithmetic comes out of either computation as round-off of the
    terms of its row or column (1e-20 beside 1e-6), which this scale absorbs."""
    mag = np.abs(expected)
    scale = np.maximum(mag.max(axis=1, keepdims=True), mag.max(axis=0, keepdims=True))
    scale[scale == 0.0] = 1.0
    err = np.abs(actual - expected) / scale
    i, j = np.unravel_index(np.argmax(err), err.shape)
    assert err.max() <= rtol, f"{what}: worst entry ({i}, {j}): {actual[i, j]!r} vs {expected[i, j]!r}"


MODELS = [(1, 0.0), (1, 2e-4), (2, 0.0), (2, 2e-4)]
IDS = ["two-mass-beta0", "two-mass-beta", "full-beta0", "full-beta"]


@pytest.mark.parametrize("model, beta", MODELS, ids=IDS)
def test_me_jacobians_equal_numpy_state_space(make, start_values, model, beta):
    p = dict(start_values, beta=beta)
    A, B, C, D = reference(p, model, beta)
    f = make(me=True, model=model, beta=beta)
    # 1e-9: the numpy and the Rust matrices are computed along different paths (inverse of M,
    # products in other orders) from stiffnesses ~1e9 N·m/rad; agreement to ~1e-12 is expected
    close(f.jacobian(DERS, STATES), A, 1e-9, "A = d der(x)/dx")
    close(f.jacobian(DERS, INPUTS), B, 1e-9, "B = d der(x)/du")
    close(f.jacobian(OUTPUTS, STATES), C, 1e-9, "C = dy/dx")
    close(f.jacobian(OUTPUTS, INPUTS), D, 1e-9, "D = dy/du")


@pytest.mark.parametrize("model, beta", MODELS, ids=IDS)
def test_me_jacobians_equal_central_differences(make, model, beta):
    f = make(me=True, model=model, beta=beta)
    x0 = f.x()
    nom = f.nominals()
    u0 = np.array(f.fmu.getReal(f.refs(INPUTS)))

    def evaluate():
        return np.concatenate([f.dx(), f.fmu.getReal(f.refs(OUTPUTS))])

    cols = []
    for j in range(16):
        h = nom[j]
        xp, xm = x0.copy(), x0.copy()
        xp[j] += h
        xm[j] -= h
        f._set_x(xp)
        ep = evaluate()
        f._set_x(xm)
        em = evaluate()
        cols.append((ep - em) / (2 * h))
    f._set_x(x0)
    for j in range(2):
        h = 1e3
        up, um = u0.copy(), u0.copy()
        up[j] += h
        um[j] -= h
        f.fmu.setReal(f.refs(INPUTS), list(up))
        ep = evaluate()
        f.fmu.setReal(f.refs(INPUTS), list(um))
        em = evaluate()
        cols.append((ep - em) / (2 * h))
    f.fmu.setReal(f.refs(INPUTS), list(u0))
    fd = np.array(cols).T  # rows: 16 derivatives then 7 outputs; columns: 16 states then 2 inputs
    jac = np.vstack(
        [
            np.hstack([f.jacobian(DERS, STATES), f.jacobian(DERS, INPUTS)]),
            np.hstack([f.jacobian(OUTPUTS, STATES), f.jacobian(OUTPUTS, INPUTS)]),
        ]
    )
    # the differenced values carry round-off ~1e-16 of terms like K*theta that cancel to the
    # result; relative to each row's largest partial, 1e-6 leaves a wide margin
    close(jac, fd, 1e-6, "directional derivatives vs central differences")


def test_me_seed_combination_is_the_jacobian_product(make):
    """Any seed over mixed knowns (states and inputs together) gives J @ seed."""
    f = make(me=True, model=2, beta=1e-4)
    knowns = STATES + INPUTS
    unknowns = DERS + OUTPUTS
    jac = f.jacobian(unknowns, knowns)
    seed = np.random.default_rng(3).normal(size=len(knowns))
    close(f.dd(unknowns, knowns, seed)[:, None], (jac @ seed)[:, None], 1e-12, "J @ seed")


@pytest.mark.parametrize("model, beta", [(1, 0.0), (2, 2e-4)], ids=["two-mass", "full"])
def test_cs_outputs_wrt_inputs_equal_d(make, start_values, model, beta):
    p = dict(start_values, beta=beta)
    _, _, _, D = reference(p, model, beta)
    f = make(me=False, model=model, beta=beta)
    f.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)
    close(f.jacobian(OUTPUTS, INPUTS), D, 1e-9, "CS D = dy/du")


@pytest.mark.parametrize("me", [True, False], ids=["ME", "CS"])
def test_bad_calls_are_errors_with_a_message(make, me):
    f = make(me=me)
    cases = [
        ("unknown value reference", [9999], [f.vr["Q1"]], [1.0], "9999"),
        ("unknown known", [f.vr["M"]], [9999], [1.0], "9999"),
        ("parameter as known", [f.vr["M"]], [f.vr["J_rotor"]], [1.0], "J_rotor"),
        ("NaN seed", [f.vr["M"]], [f.vr["Q1"]], [math.nan], "NaN"),
    ]
    if not me:
        # CS: only outputs w.r.t. inputs; a state as known is not available
        cases.append(("state as known in CS", [f.vr["M"]], [f.vr["x[2]"]], [1.0], "x[2]"))
    for why, unknowns, knowns, seed, needle in cases:
        f.messages.clear()
        with pytest.raises(FMICallException) as e:
            f.fmu.getDirectionalDerivative(unknowns, knowns, seed)
        assert e.value.status == FMI2_ERROR, why
        errors = [m for s, m in f.messages if s == FMI2_ERROR]
        assert any("fmi2GetDirectionalDerivative" in m for m in errors), f"{why}: {f.messages}"
        assert any(needle.lower() in m.lower() for m in errors), f"{why}: no '{needle}' in {errors}"
    # the partial derivatives stay allowed in state Error (FMI 2.0 sections 3.2.3, 4.2.4), so each
    # case above met the argument checks; the run itself has ended
    f.ended_by_error = True


@pytest.mark.parametrize("model", [1, 2], ids=["two-mass", "full"])
def test_every_nonzero_partial_is_a_declared_dependency(make, model_description, model):
    """ModelStructure: for each output and derivative, every known with a nonzero partial
    (checked numerically) is in its `dependencies`."""
    md = model_description
    f = make(me=True, model=model, beta=1e-4)
    knowns = STATES + INPUTS
    declared = {}
    for u in list(md.outputs) + list(md.derivatives):
        declared[u.variable.name] = {d.name for d in (u.dependencies or [])}
    unknowns = OUTPUTS + DERS
    jac = f.jacobian(unknowns, knowns)
    for i, un in enumerate(unknowns):
        assert un in declared, f"{un} is not in ModelStructure"
        for j, kn in enumerate(knowns):
            if jac[i, j] != 0.0:
                assert kn in declared[un], f"d{un}/d{kn} = {jac[i, j]!r} but {kn} is not a declared dependency of {un}"

"""Natural frequencies f[1..8] as the physics predicts: the two-mass closed form, an independent
numpy eigen-solver of the full chain assembled from model.md's spring table, the paper's peaks."""

import math

import numpy as np
import pytest

from closed_forms import TwoMass, full_chain, natural_frequencies_hz, ratios

F_NAMES = [f"f[{k}]" for k in range(1, 9)]


def frequencies(slave_factory, **params):
    """f[1..8] read in initialization mode (calculated parameters are not readable before)."""
    s = slave_factory()
    s.fmu.setupExperiment(startTime=0.0)
    s.set(**params)
    s.fmu.enterInitializationMode()
    f_init = np.array(s.real(*F_NAMES))
    s.fmu.exitInitializationMode()
    f_run = np.array(s.real(*F_NAMES))
    np.testing.assert_array_equal(f_init, f_run)
    return f_run


def test_two_mass_default_frequency(slave_factory, start_values):
    f = frequencies(slave_factory, model=1)
    tm = TwoMass(start_values)
    assert f[0] == 0.0, f"f[1] = {f[0]} Hz, the rigid-body mode must be 0"
    assert f[1] == pytest.approx(tm.f_hz, rel=1e-12)
    assert np.all(f[2:] == 0.0)
    assert tm.f_hz == pytest.approx(45.4, abs=0.05)  # model.md's figure


@pytest.mark.parametrize("k_s", [1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11])
def test_two_mass_k_s_sweep(slave_factory, start_values, k_s):
    f = frequencies(slave_factory, model=1, k_s=k_s)
    tm = TwoMass(start_values, k_s=k_s)
    assert f[0] == 0.0
    assert f[1] == pytest.approx(tm.f_hz, rel=1e-12)
    assert np.all(f[2:] == 0.0)


def test_two_mass_frequency_scales_with_sqrt_k_s(slave_factory):
    f1 = frequencies(slave_factory, model=1, k_s=1e8)[1]
    f2 = frequencies(slave_factory, model=1, k_s=4e8)[1]
    assert f2 / f1 == pytest.approx(2.0, rel=1e-12)


def test_full_model_defaults_hit_the_papers_peaks(slave_factory):
    f = frequencies(slave_factory)  # model = 2 is the default
    assert f[0] == pytest.approx(0.0, abs=1e-6)
    assert np.all(np.diff(f) > 0), f"not ascending: {f}"
    for k, peak in [(1, 8.20), (4, 630.0), (6, 1320.0)]:
        assert f[k] == pytest.approx(peak, rel=1e-3), f"f[{k + 1}] = {f[k]} Hz, paper {peak} Hz"


def test_full_model_matches_independent_eigen_solver(slave_factory, start_values):
    J, K, s = full_chain(start_values)
    assert np.max(np.abs(K @ s)) < 1e-12 * np.max(np.abs(K)) * np.max(s)  # my K is consistent
    expected = natural_frequencies_hz(J, K)
    f = frequencies(slave_factory, model=2)
    np.testing.assert_allclose(f[1:], expected[1:], rtol=1e-8)
    assert f[0] == pytest.approx(0.0, abs=1e-6)


@pytest.mark.parametrize("k_s", [1e5, 1e7, 1e9, 1e11])
def test_full_model_k_s_sweep_matches_eigen_solver(slave_factory, start_values, k_s):
    J, K, _ = full_chain(start_values, k_s=k_s)
    expected = natural_frequencies_hz(J, K)
    f = frequencies(slave_factory, model=2, k_s=k_s)
    np.testing.assert_allclose(f[1:], expected[1:], rtol=1e-7)
    assert np.all(np.diff(f) > 0)


def test_full_model_approaches_two_mass_when_the_rest_is_stiff(slave_factory, start_values):
    """With k_lss, the meshes and k_hss 1e6 times stiffer, the lowest elastic mode of the full
    model is the two-mass sun-shaft mode (the convergence is slow: at 1e4 it is still 0.15 % off,
    at 1e6 within 2e-5)."""
    stiff = {n: start_values[n] * 1e6 for n in ["k_lss", "k_sp", "k_rp", "k_4", "k_5", "k_hss"]}
    f = frequencies(slave_factory, model=2, **stiff)
    tm = TwoMass(start_values)
    assert f[1] == pytest.approx(tm.f_hz, rel=1e-4)
    assert f[2] > 100 * f[1]


def test_ratios_are_calculated_parameters(slave_factory, start_values):
    s = slave_factory()
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    got = s.real("i_p", "i_2", "i_3", "N")
    np.testing.assert_allclose(got, ratios(start_values), rtol=1e-15)
    assert got[3] == pytest.approx(96.595, abs=5e-4)


def test_k_s_from_geometry(slave_factory, start_values):
    """eq. 2: two hollow segments in series, k = G π (D_o⁴ − D⁴)/(32 l)."""
    p = start_values
    k1 = p["G"] * math.pi * (p["D1"] ** 4 - p["D"] ** 4) / (32 * p["l1"])
    k2 = p["G"] * math.pi * (p["D2"] ** 4 - p["D"] ** 4) / (32 * p["l2"])
    k = 1.0 / (1.0 / k1 + 1.0 / k2)
    s = slave_factory()
    s.fmu.setupExperiment(startTime=0.0)
    s.set(model=1, k_s_from_geometry=True)
    s.fmu.enterInitializationMode()
    assert s.real("k_s_effective") == pytest.approx(k, rel=1e-12)
    assert s.real("f[2]") == pytest.approx(TwoMass(p, k_s=k).f_hz, rel=1e-12)

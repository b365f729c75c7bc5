"""DEL, LDD and lifetime weighting against closed forms and against fatpack's counting."""

from __future__ import annotations

import math

import fatpack
import numpy as np
import pytest

from drivetrain import fatigue

SLOPES = [3, 4, 6, 8, 10]
N_REF = 1e7


@pytest.mark.parametrize("n_cycles", [1, 7, 50])
def test_constant_amplitude_sinusoid_del_is_range_times_cycle_ratio(n_cycles):
    # -A cos: starts and ends in a trough, n full cycles of range 2A, peaks on samples.
    a = 1234.5
    k = np.arange(40 * n_cycles + 1)
    y = -a * np.cos(2 * np.pi * k / 40) + 5e3  # a mean does not change ranges
    got = fatigue.dels(y, SLOPES, N_REF)
    for m in SLOPES:
        expected = 2 * a * (n_cycles / N_REF) ** (1 / m)
        assert got[m] == pytest.approx(expected, rel=1e-12)


def test_two_level_block_load_gives_the_miner_sum_by_hand():
    # n1 cycles of range 2*a1 about 0, then n2 small cycles of range s2 hanging from the trough.
    a1, n1, s2, n2 = 100.0, 3, 30.0, 5
    rev = [-a1] + [a1, -a1] * n1 + [-a1 + s2, -a1] * n2
    y = np.interp(np.arange(10 * (len(rev) - 1) + 1) / 10, np.arange(len(rev)), rev)
    ranges, counts = fatigue.rainflow_cycles(y)
    for m in SLOPES:
        by_hand = n1 * (2 * a1) ** m + n2 * s2**m
        assert fatigue.damage_sum(ranges, counts, m) == pytest.approx(by_hand, rel=1e-12)
        assert fatigue.damage_equivalent_load(ranges, counts, m, N_REF) == pytest.approx(
            (by_hand / N_REF) ** (1 / m), rel=1e-12
        )


def test_del_matches_fatpack_counting_of_a_random_load():
    rng = np.random.default_rng(11)
    y = np.cumsum(rng.normal(size=5000)) + 3 * rng.normal(size=5000)
    # fatpack: reversals on 2^20 load classes, closed cycles + the residue as half cycles.
    rev, _ = fatpack.find_reversals(y, k=2**20)
    cycles, residue = fatpack.find_rainflow_cycles(rev)
    full = np.abs(cycles[:, 1] - cycles[:, 0])
    half = np.abs(np.diff(residue))
    quantum = (y.max() - y.min()) / 2**20
    for m in SLOPES:
        ref = ((np.sum(full**m) + 0.5 * np.sum(half**m)) / N_REF) ** (1 / m)
        ours = fatigue.dels(y, [m], N_REF)[m]
        assert ours == pytest.approx(ref, rel=1e-4, abs=4 * quantum)


def test_load_duration_of_a_ramp_sums_to_the_duration():
    dt, n = 0.01, 100_000
    t = np.arange(n) * dt
    load = -50.0 + 300.0 * t / (n * dt)  # uniform over [-50, 250)
    edges = fatigue.ldd_edges(0.0, 200.0, 10.0)
    omega = 2.0  # rad/s
    time_s, revs = fatigue.load_duration(load, omega, dt, edges)
    assert len(time_s) == len(edges) + 1
    assert time_s.sum() == pytest.approx(n * dt, rel=1e-12)
    # 10 N.m of a 300 N.m ramp over 1000 s: 33.33 s per bin; 50/300 of the time below, above
    np.testing.assert_allclose(time_s[1:-1], 1000.0 / 30.0, atol=dt)
    assert time_s[0] == pytest.approx(1000.0 * 50 / 300, abs=dt)
    assert time_s[-1] == pytest.approx(1000.0 * 50 / 300, abs=dt)
    np.testing.assert_allclose(revs, time_s * omega / (2 * math.pi), rtol=1e-12)
    assert revs.sum() == pytest.approx(n * dt * omega / (2 * math.pi), rel=1e-12)


def test_rayleigh_bins_cover_the_distribution_and_its_mean_is_v_ave():
    v_ave = 8.5
    width = 0.01
    centres = np.arange(width / 2, 80, width)
    p = fatigue.rayleigh_bin_probabilities(centres, width, v_ave)
    assert p.sum() == pytest.approx(1.0, abs=1e-12)
    assert np.sum(centres * p) == pytest.approx(v_ave, rel=1e-5)
    # one bin by the closed form
    expect = math.exp(-math.pi / 4 * (7 / v_ave) ** 2) - math.exp(-math.pi / 4 * (9 / v_ave) ** 2)
    assert fatigue.rayleigh_bin_probabilities([8.0], 2.0, v_ave)[0] == pytest.approx(expect)


def test_lifetime_del_scales_with_the_cycle_count():
    # One bin of probability 1, identical seeds: DEL_life = DEL_case (T_life / T_case)^(1/m).
    for m in SLOPES:
        got = fatigue.lifetime_del([1.0], [[5.0, 5.0, 5.0]], 600.0, 6e8, m, N_REF)
        assert got == pytest.approx(5.0 * (6e8 / 600.0) ** (1 / m), rel=1e-12)
    # Two bins: damage sums add with their weights.
    got = fatigue.lifetime_del([0.25, 0.5], [[2.0], [4.0]], 1.0, 1.0, 3, N_REF)
    assert got == pytest.approx((0.25 * 8 + 0.5 * 64) ** (1 / 3), rel=1e-12)


def test_lifetime_ldd_weights_the_seed_mean():
    a = np.array([1.0, 2.0, 3.0])
    b = np.array([3.0, 2.0, 1.0])
    got = fatigue.lifetime_ldd([0.5, 0.1], [[a, b], [a]], 10.0, 100.0)
    np.testing.assert_allclose(got, 0.5 * 10 * (a + b) / 2 + 0.1 * 10 * a)

"""The hub wind against the IEC 61400-1 normal turbulence model and Kaimal spectrum; the
rotor-effective wind of a case (its physics: tests/python/test_rotor_wind.py)."""

from __future__ import annotations

import numpy as np
import pytest

from drivetrain import simulate, wind


def test_same_seed_same_wind_other_seed_other_wind():
    a = wind.hub_wind(8.0, "A", 42, 60.0, 0.1, 84.0)[1]
    b = wind.hub_wind(8.0, "A", 42, 60.0, 0.1, 84.0)[1]
    c = wind.hub_wind(8.0, "A", 43, 60.0, 0.1, 84.0)[1]
    assert a.tobytes() == b.tobytes()
    assert not np.array_equal(a, c)


@pytest.mark.parametrize(
    ("v", "cls", "i_ref"), [(6.0, "A", 0.16), (11.0, "C", 0.12), (8.0, "A+", 0.18)]
)
def test_mean_and_sigma_follow_the_normal_turbulence_model(v, cls, i_ref):
    t, u = wind.hub_wind(v, cls, 1, 600.0, 0.1, 84.0)
    assert len(t) == 6000 and t[1] - t[0] == pytest.approx(0.1)
    assert u.mean() == pytest.approx(v, rel=1e-9)
    assert u.std() == pytest.approx(i_ref * (0.75 * v + 5.6), rel=1e-3)


def test_spectrum_is_the_iec_kaimal_spectrum():
    # IEC 61400-1 ed. 3 annex B: S_u(f) = 4 sigma^2 L/V / (1 + 6 f L/V)^(5/3), L = 8.1 Lambda_1,
    # Lambda_1 = 0.7 min(z, 60 m). pyconturb scales the discrete spectrum so that the variance
    # over the simulated band (1/T to the Nyquist frequency) is sigma^2 exactly, so the reference
    # is Kaimal's shape with that variance. Averaged periodogram of 40 seeds, in octave bands.
    v, z, dt, T = 10.0, 84.0, 0.1, 600.0
    sigma = 0.14 * (0.75 * v + 5.6)
    L = 8.1 * 0.7 * min(z, 60.0)
    nt = int(T / dt)
    f = np.fft.rfftfreq(nt, dt)
    psd = np.zeros_like(f)
    for seed in range(40):
        u = wind.hub_wind(v, "B", seed, T, dt, z)[1]
        x = np.fft.rfft(u - u.mean())
        psd += 2 * dt / nt * np.abs(x) ** 2 / 40
    kaimal = 4 * sigma**2 * L / v / (1 + 6 * f * L / v) ** (5 / 3)
    kaimal[0] = 0.0
    kaimal *= sigma**2 / (kaimal.sum() * (f[1] - f[0]))
    assert psd.sum() * (f[1] - f[0]) == pytest.approx(sigma**2, rel=1e-3)
    for lo in (0.01, 0.03, 0.1, 0.3, 1.0):
        band = (f >= lo) & (f < 2 * lo)
        assert psd[band].mean() == pytest.approx(kaimal[band].mean(), rel=0.08)


def test_sample_wraps_the_periodic_series():
    t = np.arange(10) * 0.5
    u = np.arange(10.0)
    assert wind.sample(t, u, [0.25])[0] == pytest.approx(0.5)
    assert wind.sample(t, u, [4.75])[0] == pytest.approx(4.5)  # between u[9] = 9 and u[0] = 0
    assert wind.sample(t, u, [5.0])[0] == pytest.approx(0.0)


def test_a_rotor_case_averages_over_the_systems_disc(tmp_path, fmu_dir):
    import pyarrow.parquet as pq
    from conftest import small_study

    from drivetrain.engine import run_study
    from drivetrain.study import parse_study

    text = (
        small_study(name="rotor", k_s="1.1e9")
        .replace("dt = 0.1", 'dt = 0.1\nmodel = "rotor"\nrotor_grid = 5')
        .replace("speeds = [6.0, 8.0]", "speeds = [8.0]")
        .replace("seeds = 2", "seeds = 1")
        .replace('name = "drivetrain"', 'name = "drivetrain"\nrotor_radius = 30.0')
    )
    study = parse_study(text)
    (case,) = study.cases()
    t, u = simulate.case_wind(case, 40.0)
    # the disc of the table's rotor radius (30 m), 13 points, at the table's hub height
    expected = wind.rotor_wind(8.0, "B", case.seed, 40.0, 0.1, 84.0, 30.0, 5)[1]
    assert u.tobytes() == expected.tobytes()
    assert u.mean() == pytest.approx(8.0, abs=1e-9)
    assert 0 < u.std() < wind.iec_sigma(8.0, "B")
    summary = run_study(study, tmp_path, fmu_dir=fmu_dir, engine="serial", progress=False)
    assert (summary.ran, summary.failed) == (1, 0)
    row = pq.read_table(tmp_path / "results.parquet").to_pandas().iloc[0]
    assert row["status"] == "ok", row["error"]
    assert (row["wind_model"], row["wind_points"]) == ("rotor", 13)

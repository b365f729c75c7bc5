"""The rotor-effective wind (``rotor:MEAN:CLASS[:SEED[:DURATION[:GRID]]]``): pyconturb's IEC
61400-1 field averaged over the points of a grid on the rotor disc.

The references are independent of pyconturb: the IEC 61400-1 normal turbulence model
sigma_1 = I_ref (0.75 V + 5.6), its Kaimal spectrum S(f) = 4 sigma² (L/V) / (1 + 6 f L/V)^(5/3)
(L = 8.1 Λ₁, Λ₁ = 0.7 min(z, 60 m)) and its exponential coherence
Coh(r, f) = exp(-12 sqrt((f r / V)² + (0.12 r / L_c)²)), L_c = 340.2 m. The average of N
points whose cross-spectra are Coh_ij sqrt(S_i S_j) has the spectrum
S_avg(f) = (1/N²) Σ_i Σ_j Coh_ij(f) sqrt(S_i(f) S_j(f)), evaluated here with numpy: its
integral is the variance, it tends to the point spectrum / N where the points decorrelate
(high frequency) and stays near the point spectrum where they do not (low frequency).

pyconturb draws random phases with fixed amplitudes, so one point's spectrum is exact but an
average's depends on the seed; the statistical checks average eight seeds (a 5 × 5 grid, 600 s:
about 0.1 s of pyconturb each) and allow about three standard deviations of such an eight-seed
mean, measured over 64 seeds: 7 % in variance for the project's disc (5.5–7.6 % over the three
discs), 7 % in the power below 0.02 Hz, 1 % above 0.5 Hz. The 64-seed means are within 1–5 % of
the closed form.
"""

from __future__ import annotations

import pathlib
import sys
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest

# pyconturb 2.7.4 still calls DataFrame.drop/rename with inplace=True (deprecated by pandas 3)
pytestmark = pytest.mark.filterwarnings("ignore:The inplace keyword")

REPO = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "examples"))

import cosim_common  # noqa: E402
import wind as wind_mod  # noqa: E402
from drivetrain import wind as dw  # noqa: E402

V, CLS, I_REF = 16.0, "A", 0.16
SIGMA_1 = I_REF * (0.75 * V + 5.6)  # m/s, IEC 61400-1 normal turbulence model at the hub
T, DT, HUB = 600.0, 0.1, 80.0
GRID = 5  # 13 points on the disc
SEEDS = range(1, 9)
NT = int(round(T / DT))
F = np.fft.rfftfreq(NT, DT)
DF = F[1]


def kaimal(z) -> np.ndarray:
    """IEC Kaimal spectra (frequencies × points), scaled so that each integrates to sigma_1²
    over the simulated band 1/T … Nyquist (pyconturb scales its discrete spectrum so)."""
    L = 8.1 * 0.7 * np.minimum(z, 60.0)
    s = 4 * SIGMA_1**2 * (L / V)[None, :] / (1 + 6 * F[:, None] * L[None, :] / V) ** (5 / 3)
    s[0] = 0.0
    return s * SIGMA_1**2 / (s.sum(axis=0) * DF)


def average_spectrum(radius: float, hub: float = HUB, grid: int = GRID) -> np.ndarray:
    """Power per frequency bin (m²/s²) of the average over the disc points, IEC closed form."""
    y, z = dw.disc_points(radius, grid)
    a = np.sqrt(kaimal(hub + z))
    r = np.hypot(y[:, None] - y[None, :], z[:, None] - z[None, :])
    coh = np.exp(-12 * np.sqrt((F[:, None, None] * r / V) ** 2 + (0.12 * r / 340.2) ** 2))
    return np.einsum("fi,fj,fij->f", a, a, coh) / len(y) ** 2 * DF


def point_spectrum() -> np.ndarray:
    """Power per frequency bin of the hub point (m²/s²), IEC closed form."""
    return kaimal(np.array([HUB]))[:, 0] * DF


def periodogram(v: np.ndarray) -> np.ndarray:
    """Power per one-sided frequency bin of a series (m²/s²); sums to its variance."""
    return 2 * np.abs(np.fft.rfft(v - v.mean())) ** 2 / len(v) ** 2


def rotor(seed: int, radius: float = dw.ROTOR_RADIUS, hub: float = HUB) -> np.ndarray:
    return dw.rotor_wind(V, CLS, seed, T, DT, hub, radius, GRID)[1]


@pytest.fixture(scope="module")
def fields():
    """Eight seeds of the disc average of the project's rotor at hub height 80 m."""
    return [rotor(s) for s in SEEDS]


# Discs of three radii at a hub height of 130 m, where every point is above 60 m and so has
# the same Kaimal spectrum (pyconturb shortens the length scale below 60 m, point by point).
FAMILY_HUB = 130.0


@pytest.fixture(scope="module")
def family():
    """Eight seeds of the disc average for three disc radii (m), same grid."""
    return {r: [rotor(s, r, FAMILY_HUB) for s in SEEDS] for r in (10.0, dw.ROTOR_RADIUS, 60.0)}


def test_the_rotor_radius_is_the_rotor_fmus():
    fmu = cosim_common.fmu_dir() / "Rotor.fmu"
    if not fmu.is_file():
        pytest.fail(f"{fmu} missing: run cargo run --release -p fmu-build", pytrace=False)
    with zipfile.ZipFile(fmu) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    var = root.find(".//ScalarVariable[@name='R']")
    assert float(var.find("Real").get("start")) == dw.ROTOR_RADIUS


def test_disc_points_lie_on_the_disc_and_cover_its_area():
    for grid, expected in ((3, 5), (5, 13), (7, 29)):
        y, z = dw.disc_points(dw.ROTOR_RADIUS, grid)
        assert len(y) == expected
        assert np.all(np.hypot(y, z) <= dw.ROTOR_RADIUS * (1 + 1e-9))
        assert y.mean() == pytest.approx(0.0, abs=1e-9) and z.mean() == pytest.approx(0, abs=1e-9)
    # each point stands for one grid cell: the cells of 31 x 31 cover pi R² within 1 %
    y, _ = dw.disc_points(dw.ROTOR_RADIUS, 31)
    cell = (2 * dw.ROTOR_RADIUS / 30) ** 2
    assert len(y) * cell == pytest.approx(np.pi * dw.ROTOR_RADIUS**2, rel=0.01)


def test_mean_is_the_hub_mean_and_sigma_is_below_the_point_sigma(fields):
    for v in fields:
        assert len(v) == NT
        assert v.mean() == pytest.approx(V, abs=1e-9)
        assert 0.4 * SIGMA_1 < v.std() < SIGMA_1
    # the variance over seeds is the closed form's integral, S_avg summed over the band
    var = np.mean([v.var() for v in fields])
    assert var == pytest.approx(average_spectrum(dw.ROTOR_RADIUS).sum(), rel=0.2)


def test_a_larger_disc_averages_out_more(family):
    # same seed, same grid, so the same random phases: only the points' spread differs
    radii = sorted(family)
    for k in range(len(SEEDS)):
        sig = [family[r][k].std() for r in radii]
        assert SIGMA_1 > sig[0] > sig[1] > sig[2], sig
    expected = [np.sqrt(average_spectrum(r, FAMILY_HUB).sum()) for r in radii]
    assert expected[0] > expected[1] > expected[2]
    for r, e in zip(radii, expected, strict=True):
        assert np.sqrt(np.mean([v.var() for v in family[r]])) == pytest.approx(e, rel=0.1)


def test_spectrum_falls_below_the_point_spectrum_at_high_frequency_only(fields):
    p = np.mean([periodogram(v) for v in fields], axis=0)
    hub = periodogram(dw.hub_wind(V, CLS, 1, T, DT, HUB)[1])
    # the hub point's own periodogram is the IEC Kaimal closed form (fixed amplitudes)
    assert hub[1:].sum() == pytest.approx(point_spectrum()[1:].sum(), rel=1e-3)
    n = len(dw.disc_points(dw.ROTOR_RADIUS, GRID)[0])
    expected = average_spectrum(dw.ROTOR_RADIUS)
    high = F > 0.5
    # above 0.5 Hz the points are incoherent: the average keeps about 1/N of the power
    ratio_high = p[high].sum() / hub[high].sum()
    assert ratio_high < 1.5 / n
    assert ratio_high == pytest.approx(
        expected[high].sum() / point_spectrum()[high].sum(), rel=0.05
    )
    # below 0.02 Hz the gusts are larger than the disc: most of the point's power stays; the
    # IEC coherence's frequency-independent term exp(-12 * 0.12 r / L_c) alone sets it
    low = (F > 0) & (F < 0.02)
    ratio_low = p[low].sum() / hub[low].sum()
    expected_low = expected[low].sum() / point_spectrum()[low].sum()
    assert 0.7 < expected_low < 1.0
    assert ratio_low == pytest.approx(expected_low, rel=0.25)
    assert ratio_low > 8 * ratio_high


def test_same_seed_same_series_other_seed_other_periodic():
    a = wind_mod.parse("rotor:14:B:5:60:3")
    b = wind_mod.parse("rotor:14:B:5:60:3")
    c = wind_mod.parse("rotor:14:B:6:60:3")
    ts = np.linspace(0, 59, 40)
    assert [a(t) for t in ts] == [b(t) for t in ts]
    assert [a(t) for t in ts] != [c(t) for t in ts]
    assert a.period == pytest.approx(60.0) and a.points == 5
    assert a(12.34) == pytest.approx(a(12.34 + 60.0), abs=1e-12)
    assert a(59.95) == pytest.approx(0.5 * (a.v[-1] + a.v[0]), abs=1e-12)  # wraps, not held
    assert np.mean(a.v) == pytest.approx(14.0, abs=1e-9)
    assert 0 < a.v.std() < 0.14 * (0.75 * 14 + 5.6)


def test_parse_defaults_and_the_cache(tmp_path):
    w = wind_mod.RotorEffective(16.0, "a", 2, 30.0, cache_dir=tmp_path)
    assert w.grid == dw.DEFAULT_GRID == 7 and w.points == 29 and w.turb_class == "A"
    files = list(tmp_path.glob("rotor-*.npy"))
    assert len(files) == 1
    again = wind_mod.RotorEffective(16.0, "A", 2, 30.0, cache_dir=tmp_path)
    assert again.v.tobytes() == w.v.tobytes()
    # a file of the wrong length is not trusted: generated again, and the same numbers come out
    np.save(files[0], np.zeros(3))
    third = wind_mod.RotorEffective(16.0, "A", 2, 30.0, cache_dir=tmp_path)
    assert third.v.tobytes() == w.v.tobytes()
    uncached = wind_mod.RotorEffective(16.0, "A", 2, 30.0, cache_dir=None)
    assert uncached.v.tobytes() == w.v.tobytes()


def test_one_chunk_equals_pyconturbs_frequency_by_frequency(monkeypatch):
    fast = dw.rotor_wind(12.0, "C", 4, 40.0, DT, HUB, dw.ROTOR_RADIUS, 5)[1]
    monkeypatch.setattr(dw, "COHERENCE_BUDGET_BYTES", 0)
    slow = dw.rotor_wind(12.0, "C", 4, 40.0, DT, HUB, dw.ROTOR_RADIUS, 5)[1]
    assert fast.tobytes() == slow.tobytes()


@pytest.mark.parametrize(
    ("spec", "names"),
    [
        ("rotor:16", "MEAN:CLASS"),
        ("rotor:0:A", "MEAN must be > 0"),
        ("rotor:-3:A", "MEAN must be > 0"),
        ("rotor:x:A", "MEAN must be a number"),
        ("rotor:16:D", "CLASS must be A, B or C"),
        ("rotor:16:A:x", "SEED must be an integer"),
        ("rotor:16:A:1:abc", "DURATION must be a number"),
        ("rotor:16:A:1:0.5", "duration must be >= 1 s"),
        ("rotor:16:A:1:60:2", "GRID must be >= 3"),
        ("rotor:16:A:1:60:7.5", "GRID must be an integer"),
        ("rotor:16:A:1:60:5:1", "MEAN:CLASS[:SEED[:DURATION[:GRID]]]"),
        ("breeze:8", "rotor:MEAN:CLASS[:SEED[:DURATION[:GRID]]]"),
    ],
)
def test_parse_errors_name_what_is_wrong(spec, names):
    with pytest.raises(ValueError, match="bad wind spec") as e:
        wind_mod.parse(spec)
    assert names in str(e.value)


def test_rotor_wind_refuses_bad_arguments():
    for kwargs, names in (
        ({"grid": 2}, "rotor grid must be >= 3"),
        ({"grid": 5.0}, "rotor grid must be an integer"),
        ({"rotor_radius": -1.0}, "rotor radius must be > 0"),
        ({"hub_height": 30.0}, "hub height must exceed the rotor radius"),
        ({"wind_speed": 0.0}, "mean wind speed must be > 0"),
        ({"turbulence_class": "D"}, "turbulence class must be one of"),
        ({"duration": 0.5}, "duration must be >= 1 s"),
    ):
        args = {
            "wind_speed": 10.0,
            "turbulence_class": "B",
            "seed": 1,
            "duration": 30.0,
            "dt": DT,
            "hub_height": HUB,
            "rotor_radius": dw.ROTOR_RADIUS,
            "grid": 5,
        }
        args.update(kwargs)
        with pytest.raises(ValueError, match=names):
            dw.rotor_wind(**args)

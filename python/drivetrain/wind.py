"""Turbulent wind of a case: pyconturb, IEC 61400-1 normal turbulence, Kaimal spectrum.

Two models of the wind a uniform-inflow rotor is given, both of the longitudinal component only
(the rotor model takes one wind speed):

- :func:`hub_wind`, the **hub point**: ``pyconturb.gen_turb`` at one point at hub height with
  the IEC Kaimal spectrum (``kaimal_spectrum``, length scale from the height), the IEC normal
  turbulence model standard deviation ``sigma_1 = I_ref (0.75 V_hub + 5.6)`` (``iec_sig``)
  and a constant mean ``V_hub`` (``constant_profile``). Its spectrum is the full point spectrum,
  gusts of a few metres included.
- :func:`rotor_wind`, the **rotor-effective wind**: the same field at the points of an
  ``grid`` × ``grid`` square grid over the rotor disc that lie on the disc (IEC 61400-1
  exponential coherence between them, ``coh_model="iec"``), averaged with equal weights at
  every instant: the area average over the disc. Gusts smaller than the disc average out, so
  its variance is below sigma_1² and its spectrum falls below the point's at high frequency,
  while slow variations (coherent over the disc) pass unchanged.

Both series are periodic over their length (an inverse FFT), so they are sampled with
wrap-around (:func:`sample`). Deterministic per seed: pyconturb draws its phases from numpy's
global generator after ``np.random.seed(seed)``; a process-wide lock makes that safe when a
worker runs several threads.
"""

from __future__ import annotations

import os
import pathlib
import tempfile
import threading

import numpy as np

from .fatigue import IEC_I_REF

_rng_lock = threading.Lock()

ROTOR_RADIUS = 38.5
"""Tip radius R of the project's rotor (m): ``Rotor.fmu``'s parameter ``R`` at its default
(``crates/rotor/src/aero.rs``, 77 m diameter, 1.5 MW class)."""

DEFAULT_GRID = 7
"""Default grid of :func:`rotor_wind`: 7 × 7, of which 29 points lie on the disc."""

COHERENCE_BUDGET_BYTES = 128 * 2**20
"""Largest coherence stack (frequencies × points² × 8 bytes) generated in one piece; pyconturb
needs about 8 times this at its peak. Larger fields go frequency by frequency (slower, the
same numbers)."""

_CACHE_FORMAT = 1  # bump when the generated series changes for the same arguments


def iec_sigma(wind_speed: float, turbulence_class: str) -> float:
    """IEC 61400-1 normal turbulence model, sigma_1 = I_ref (0.75 V_hub + 5.6) (m/s)."""
    return IEC_I_REF[turbulence_class] * (0.75 * wind_speed + 5.6)


def _gen_turb(spat_df, wind_speed, turbulence_class, seed, nt, dt, hub_height, nf_chunk=1):
    """``pyconturb.gen_turb`` with this package's models: IEC Kaimal spectrum, IEC coherence,
    constant mean ``wind_speed`` at every point (no shear), and sigma_1 of the class at every
    point; the turbulence box as an array (time × points, m/s)."""
    from pyconturb import gen_turb
    from pyconturb.sig_models import iec_sig
    from pyconturb.spectral_models import kaimal_spectrum
    from pyconturb.wind_profiles import constant_profile

    # pyconturb's IEC sigma knows classes A, B, C; A+ is given as a constant sigma instead.
    cls = turbulence_class
    sigma = iec_sigma(wind_speed, cls)

    def sig_func(spat_df, **kwargs):
        return np.full(spat_df.shape[1], sigma) if cls == "A+" else iec_sig(spat_df, **kwargs)

    with _rng_lock:
        turb = gen_turb(
            spat_df,
            T=nt * dt,
            nt=nt,
            seed=seed,
            wsp_func=constant_profile,
            sig_func=sig_func,
            spec_func=kaimal_spectrum,
            u_ref=wind_speed,
            z_ref=hub_height,
            turb_class=cls if cls != "A+" else "A",
            nf_chunk=nf_chunk,
        )
    return turb.to_numpy(dtype=float)


def hub_wind(
    wind_speed: float,
    turbulence_class: str,
    seed: int,
    duration: float,
    dt: float,
    hub_height: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Times (s, from 0 in steps of ``dt``) and longitudinal hub wind speed (m/s) for one seed."""
    import pandas as pd

    nt = int(round(duration / dt))
    spat_df = pd.DataFrame(
        [[0], [0.0], [0.0], [hub_height]], index=["k", "x", "y", "z"], columns=["u_p0"]
    )
    u = _gen_turb(spat_df, wind_speed, turbulence_class, seed, nt, dt, hub_height)
    return np.arange(nt) * dt, np.ascontiguousarray(u[:, 0])


def disc_points(rotor_radius: float, grid: int) -> tuple[np.ndarray, np.ndarray]:
    """Lateral and vertical offsets from the hub (m) of the points of a ``grid`` × ``grid``
    square grid spanning [-R, R]² that lie on the rotor disc, |(y, z)| <= R.

    Each point stands for the same area (the grid's cell), so their plain mean is the area
    average over the disc. 3 × 3 gives 5 points, 5 × 5 13, 7 × 7 29, 9 × 9 49.
    """
    if isinstance(grid, bool) or not isinstance(grid, (int, np.integer)):
        raise ValueError(f"rotor grid must be an integer, got {grid!r}")
    if grid < 3:
        raise ValueError(
            f"rotor grid must be >= 3, got {grid} (a 2 x 2 grid has only the square's corners, "
            "none of them on the disc)"
        )
    if not (np.isfinite(rotor_radius) and rotor_radius > 0):
        raise ValueError(f"rotor radius must be > 0 m, got {rotor_radius}")
    g = np.linspace(-rotor_radius, rotor_radius, int(grid))
    yy, zz = np.meshgrid(g, g)
    on = np.hypot(yy, zz) <= rotor_radius * (1 + 1e-9)
    return yy[on], zz[on]


def _cache_path(cache_dir, *key) -> pathlib.Path:
    # repr of each float keeps every digit, so different arguments never share a file
    name = "-".join(repr(k) if isinstance(k, float) else str(k) for k in key)
    return pathlib.Path(cache_dir) / f"rotor-f{_CACHE_FORMAT}-{name}.npy"


def rotor_wind(
    wind_speed: float,
    turbulence_class: str,
    seed: int,
    duration: float,
    dt: float,
    hub_height: float,
    rotor_radius: float = ROTOR_RADIUS,
    grid: int = DEFAULT_GRID,
    cache_dir: str | os.PathLike | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Times (s, from 0 in steps of ``dt``) and the rotor-effective longitudinal wind (m/s):
    pyconturb's IEC field at :func:`disc_points` (hub at ``hub_height``, radius
    ``rotor_radius``), averaged over them at every instant, its mean set to ``wind_speed``.

    Not clipped (like :func:`hub_wind`): a caller feeding a rotor clips at 0 m/s. With
    ``cache_dir``, the series is kept there as ``.npy``, one file per set of arguments, and read
    back on the next call (written atomically, so parallel processes may share the folder).
    """
    if not (np.isfinite(wind_speed) and wind_speed > 0):
        raise ValueError(f"rotor wind: mean wind speed must be > 0 m/s, got {wind_speed}")
    if turbulence_class not in IEC_I_REF:
        raise ValueError(
            f"rotor wind: turbulence class must be one of {', '.join(IEC_I_REF)}, "
            f"got {turbulence_class!r}"
        )
    if not (np.isfinite(dt) and dt > 0):
        raise ValueError(f"rotor wind: dt must be > 0 s, got {dt}")
    nt = int(round(duration / dt))
    if not (np.isfinite(duration) and nt >= 10):
        raise ValueError(f"rotor wind: duration must be >= {10 * dt:g} s, got {duration}")
    y, z = disc_points(rotor_radius, grid)
    if not (np.isfinite(hub_height) and hub_height > rotor_radius):
        raise ValueError(
            f"rotor wind: hub height must exceed the rotor radius {rotor_radius:g} m (the "
            f"disc's lowest point above the ground), got {hub_height}"
        )
    t = np.arange(nt) * dt
    path = None
    if cache_dir is not None:
        path = _cache_path(
            cache_dir,
            float(wind_speed),
            turbulence_class,
            int(seed),
            int(grid),
            float(duration),
            float(dt),
            float(hub_height),
            float(rotor_radius),
        )
        if path.is_file():
            v = np.load(path)
            if v.shape == (nt,) and np.all(np.isfinite(v)):
                return t, v
    u = _disc_field(y, z, wind_speed, turbulence_class, seed, nt, dt, hub_height)
    v = u.mean(axis=1)
    v = v - v.mean() + wind_speed  # the hub mean exactly, whatever the rounding
    if path is not None:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".npy.tmp")
        try:
            with os.fdopen(fd, "wb") as fh:
                np.save(fh, v)
            os.replace(tmp, path)
        except BaseException:
            pathlib.Path(tmp).unlink(missing_ok=True)
            raise
    return t, v


def _disc_field(y, z, wind_speed, turbulence_class, seed, nt, dt, hub_height) -> np.ndarray:
    """The longitudinal field (time × points, m/s) at hub offsets (y, z)."""
    import pandas as pd

    n = len(y)
    spat_df = pd.DataFrame(
        [np.zeros(n), np.zeros(n), np.asarray(y, float), hub_height + np.asarray(z, float)],
        index=["k", "x", "y", "z"],
        columns=[f"u_p{i}" for i in range(n)],
    )
    # pyconturb 2.7 with 1 < nf_chunk < n_f gives frequency index k * nf_chunk the coherence of
    # index (k - 1) * nf_chunk (its chunk is renewed one frequency late), so a field is
    # generated either in one chunk of all frequencies or frequency by frequency: the same
    # numbers, the first about 50 times faster (7 x 7 grid, 600 s: 0.14 s against 8.4 s).
    n_f = nt // 2 + 1
    chunk = n_f if n_f * n * n * 8 <= COHERENCE_BUDGET_BYTES else 1
    return _gen_turb(spat_df, wind_speed, turbulence_class, seed, nt, dt, hub_height, chunk)


def sample(t_wind: np.ndarray, u: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Linear interpolation of the periodic wind series at times ``t`` (s)."""
    period = len(t_wind) * (t_wind[1] - t_wind[0])
    return np.interp(np.asarray(t, dtype=float), t_wind, u, period=period)

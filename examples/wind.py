"""Wind speed at the hub as a function of time, the input of the Drivetrain system.

Five kinds, each a callable ``wind(t) -> v`` in m/s, built from a short spec string that the
examples accept as ``--wind``:

- ``constant:V``                 v = V
- ``gust:V0:V1:T0[:DURATION]``   a step gust: V0 before T0, V1 from T0 on (back to V0 after
                                 T0 + DURATION when DURATION is given)
- ``csv:PATH``                   a time series from a CSV file with columns time, v (a header
                                 line is allowed), linearly interpolated, held constant
                                 before the first and after the last sample
- ``turbulent:MEAN:CLASS[:SEED[:DURATION]]``
                                 turbulent hub-height wind per IEC 61400-1 (normal turbulence
                                 model, Kaimal spectrum) from DTU's ``pyconturb``: mean speed
                                 MEAN, turbulence class A, B or C (I_ref 0.16, 0.14, 0.12),
                                 a seed (default 1; the same seed gives the same wind), a
                                 period of DURATION s (default 600), sampled every 0.1 s
- ``rotor:MEAN:CLASS[:SEED[:DURATION[:GRID]]]``
                                 the rotor-effective wind: the same IEC field at the points
                                 of a GRID x GRID grid (default 7, 29 points; at least 3) that
                                 lie on the rotor disc (R = 38.5 m, Rotor.fmu's), averaged
                                 at every instant, with the mean MEAN; what a uniform-inflow
                                 rotor should be given, as gusts smaller than the disc
                                 average out (``drivetrain.wind.rotor_wind``; cached in
                                 ``target/wind-cache``)

Used by ``examples/cosim_libcosimpy.py``, ``examples/cosim_fmpy_ssp.py``,
``controller/turbulence_scan.py`` and the tests in ``tests/python``; plain Python + numpy (and
pyconturb for turbulence, the study package ``python/drivetrain`` for the rotor-effective
wind), no master involved.
"""

from __future__ import annotations

import pathlib
import sys

import numpy as np

REPO_ROOT = pathlib.Path(__file__).resolve().parents[1]
WIND_CACHE = REPO_ROOT / "target" / "wind-cache"
"""Where the rotor-effective fields are kept between runs (``target/`` is not in git)."""

SPEC_HELP = ("constant:V | gust:V0:V1:T0[:DURATION] | csv:PATH (columns time, v) | "
             "turbulent:MEAN:CLASS[:SEED[:DURATION]] (IEC 61400-1 Kaimal at the hub, CLASS A, B "
             "or C) | rotor:MEAN:CLASS[:SEED[:DURATION[:GRID]]] (the same field averaged over "
             "the rotor disc, GRID x GRID points, default 7)")
"""The kinds of ``--wind``, for the examples' help."""


class Wind:
    """A wind speed history v(t); ``describe`` says which."""

    def __call__(self, t: float) -> float:  # pragma: no cover - interface
        raise NotImplementedError

    describe = "wind"


class Constant(Wind):
    def __init__(self, v: float):
        if not np.isfinite(v) or v < 0:
            raise ValueError(f"wind speed must be finite and >= 0 m/s, got {v}")
        self.v = float(v)
        self.describe = f"constant {self.v:g} m/s"

    def __call__(self, t: float) -> float:
        return self.v


class Gust(Wind):
    """Step from v0 to v1 at t0; back to v0 at t0 + duration if a duration is given."""

    def __init__(self, v0: float, v1: float, t0: float, duration: float | None = None):
        for name, x in (("v0", v0), ("v1", v1)):
            if not np.isfinite(x) or x < 0:
                raise ValueError(f"gust {name} must be finite and >= 0 m/s, got {x}")
        if duration is not None and not duration > 0:
            raise ValueError(f"gust duration must be > 0 s, got {duration}")
        self.v0, self.v1, self.t0, self.duration = float(v0), float(v1), float(t0), duration
        self.describe = f"gust {self.v0:g} -> {self.v1:g} m/s at t = {self.t0:g} s" + (
            f" for {duration:g} s" if duration is not None else ""
        )

    def __call__(self, t: float) -> float:
        if t < self.t0:
            return self.v0
        if self.duration is not None and t >= self.t0 + self.duration:
            return self.v0
        return self.v1


class Series(Wind):
    """Linear interpolation of samples (time, v); constant outside the sampled range."""

    def __init__(self, time, v, source: str = "samples"):
        time = np.asarray(time, dtype=float)
        v = np.asarray(v, dtype=float)
        if time.ndim != 1 or time.shape != v.shape or time.size == 0:
            raise ValueError("a wind series needs equally long, non-empty time and v columns")
        if not (np.all(np.isfinite(time)) and np.all(np.isfinite(v))):
            raise ValueError("wind series contains non-finite values")
        if np.any(np.diff(time) <= 0):
            raise ValueError("wind series time must increase strictly")
        if np.any(v < 0):
            raise ValueError("wind speed must be >= 0 m/s")
        self.time, self.v = time, v
        self.describe = f"series from {source} ({time.size} samples, {time[0]:g}..{time[-1]:g} s)"

    @classmethod
    def from_csv(cls, path) -> "Series":
        path = pathlib.Path(path)
        rows = []
        for n, line in enumerate(path.read_text().splitlines(), 1):
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            parts = [p.strip() for p in line.split(",")]
            try:
                t, v = float(parts[0]), float(parts[1])
            except (ValueError, IndexError):
                if not rows:  # a header line
                    continue
                raise ValueError(f"{path}:{n}: expected 'time, v', got {line!r}") from None
            rows.append((t, v))
        if not rows:
            raise ValueError(f"{path}: no (time, v) rows")
        t, v = zip(*rows)
        return cls(t, v, source=str(path))

    def __call__(self, t: float) -> float:
        return float(np.interp(t, self.time, self.v))


class Periodic(Series):
    """A series that repeats with the period ``len(v) * dt``, the last sample joining the first
    (a field made by an inverse FFT is periodic)."""

    def __init__(self, v, dt: float, source: str):
        super().__init__(np.arange(len(v)) * dt, v, source=source)
        self.period = len(v) * dt

    def __call__(self, t: float) -> float:
        # periodic: interpolate on the wrapped time, the last sample joining the first
        tw = float(t) % self.period
        return float(np.interp(tw, np.append(self.time, self.period), np.append(self.v, self.v[0])))


class Turbulent(Periodic):
    """Longitudinal turbulence at one point at hub height (IEC 61400-1, Kaimal spectrum),
    generated by ``pyconturb.gen_turb`` and interpolated linearly between its 0.1 s samples.

    pyconturb draws the Fourier amplitudes of the IEC Kaimal spectrum
    ``S(f) = 4 σ² L/V / (1 + 6 f L/V)^(5/3)`` with ``L = 8.1 Λ₁ = 340.2 m`` (``Λ₁ = 42 m`` at
    hub heights above 60 m) and ``σ = I_ref (0.75 V + 5.6 m/s)``, with phases from the seed; its
    series has exactly the mean ``V`` and the standard deviation ``σ``. The series is periodic
    (inverse FFT): past DURATION it repeats.
    """

    HUB_HEIGHT = 80.0  # m, hub height of a 1.5 MW turbine of this class (NREL WindPACT: 84 m)
    DT = 0.1  # s, sampling of the generated series
    I_REF = {"A": 0.16, "B": 0.14, "C": 0.12}

    def __init__(self, mean: float, turb_class: str = "A", seed: int = 1, duration: float = 600.0):
        from pyconturb import gen_spat_grid, gen_turb

        if not (np.isfinite(mean) and mean > 0):
            raise ValueError(f"turbulent mean wind speed must be > 0 m/s, got {mean}")
        cls = str(turb_class).upper()
        if cls not in self.I_REF:
            raise ValueError(f"turbulence class must be A, B or C, got {turb_class!r}")
        if not (np.isfinite(duration) and duration >= 10 * self.DT):
            raise ValueError(f"turbulent duration must be >= {10 * self.DT:g} s, got {duration}")
        nt = int(round(duration / self.DT))
        spat = gen_spat_grid(0.0, [self.HUB_HEIGHT], comps=[0])
        turb = gen_turb(spat, T=nt * self.DT, nt=nt, u_ref=float(mean), z_ref=self.HUB_HEIGHT,
                        turb_class=cls, seed=int(seed))
        v = np.maximum(turb["u_p0"].to_numpy(dtype=float), 0.0)
        super().__init__(v, self.DT, source="pyconturb")
        self.mean, self.turb_class, self.seed = float(mean), cls, int(seed)
        self.sigma = self.I_REF[cls] * (0.75 * self.mean + 5.6)
        self.describe = (f"turbulent {self.mean:g} m/s, IEC class {cls} (sigma {self.sigma:.2f} m/s), "
                         f"seed {self.seed}")


def _drivetrain_wind():
    """The study package's wind module (installed in the venv by scripts/venv.sh; else taken
    from the source tree)."""
    try:
        from drivetrain import wind
    except ImportError:
        sys.path.insert(0, str(REPO_ROOT / "python"))
        from drivetrain import wind
    return wind


class RotorEffective(Periodic):
    """The rotor-effective wind: pyconturb's IEC 61400-1 field (Kaimal spectrum, IEC coherence)
    at the points of a ``grid`` × ``grid`` grid that lie on the rotor disc, averaged at every
    instant (``drivetrain.wind.rotor_wind``), the mean set to ``mean``, clipped at 0 m/s, sampled
    every 0.1 s, periodic over ``duration``. Hub at ``Turbulent.HUB_HEIGHT``, the rotor radius
    ``drivetrain.wind.ROTOR_RADIUS`` (Rotor.fmu's ``R``). Cached in ``cache_dir``
    (``WIND_CACHE`` by default; None: not cached).

    Its standard deviation is below the point's sigma_1 = I_ref (0.75 V + 5.6 m/s) and falls
    with the disc's size: gusts smaller than the disc average out (docs/controller.md, "The wind
    the rotor sees").
    """

    DT = Turbulent.DT
    I_REF = Turbulent.I_REF

    def __init__(self, mean: float, turb_class: str = "A", seed: int = 1, duration: float = 600.0,
                 grid: int | None = None, cache_dir=WIND_CACHE):
        dw = _drivetrain_wind()
        grid = dw.DEFAULT_GRID if grid is None else grid
        cls = str(turb_class).upper()
        if cls not in self.I_REF:
            raise ValueError(f"turbulence class must be A, B or C, got {turb_class!r}")
        if not (np.isfinite(mean) and mean > 0):
            raise ValueError(f"rotor-effective mean wind speed must be > 0 m/s, got {mean}")
        if not (np.isfinite(duration) and duration >= 10 * self.DT):
            raise ValueError(f"rotor-effective duration must be >= {10 * self.DT:g} s, "
                             f"got {duration}")
        self.points = len(dw.disc_points(dw.ROTOR_RADIUS, grid)[0])  # validates the grid
        _, v = dw.rotor_wind(float(mean), cls, int(seed), float(duration), self.DT,
                             Turbulent.HUB_HEIGHT, dw.ROTOR_RADIUS, grid, cache_dir=cache_dir)
        super().__init__(np.maximum(v, 0.0), self.DT,
                         source=f"disc average of {self.points} points ({grid}x{grid} grid)")
        self.mean, self.turb_class, self.seed, self.grid = float(mean), cls, int(seed), int(grid)
        self.radius = dw.ROTOR_RADIUS
        self.sigma_hub = self.I_REF[cls] * (0.75 * self.mean + 5.6)
        self.describe = (f"rotor-effective {self.mean:g} m/s, IEC class {cls} (sigma "
                         f"{self.v.std():.2f} m/s, {self.points} points), seed {self.seed}")


def _number(text: str, field: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise ValueError(f"{field} must be a number, got {text!r}") from None


def _integer(text: str, field: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise ValueError(f"{field} must be an integer, got {text!r}") from None


def parse(spec: str) -> Wind:
    """``constant:8``, ``gust:8:12:5[:duration]``, ``csv:path``,
    ``turbulent:16:A[:seed[:duration]]`` or ``rotor:16:A[:seed[:duration[:grid]]]``."""
    kind, _, rest = spec.partition(":")
    try:
        if kind == "constant":
            return Constant(float(rest))
        if kind == "gust":
            parts = [float(x) for x in rest.split(":")]
            if len(parts) not in (3, 4):
                raise ValueError("gust needs V0:V1:T0[:DURATION]")
            return Gust(*parts)
        if kind == "csv":
            if not rest:
                raise ValueError("csv needs a path")
            return Series.from_csv(rest)
        if kind == "turbulent":
            parts = rest.split(":")
            if not 2 <= len(parts) <= 4:
                raise ValueError("turbulent needs MEAN:CLASS[:SEED[:DURATION]]")
            mean, cls = float(parts[0]), parts[1]
            seed = int(parts[2]) if len(parts) > 2 else 1
            duration = float(parts[3]) if len(parts) > 3 else 600.0
            return Turbulent(mean, cls, seed, duration)
        if kind == "rotor":
            parts = rest.split(":")
            if not 2 <= len(parts) <= 5:
                raise ValueError("rotor needs MEAN:CLASS[:SEED[:DURATION[:GRID]]]")
            mean = _number(parts[0], "MEAN")
            if not (np.isfinite(mean) and mean > 0):
                raise ValueError(f"MEAN must be > 0 m/s, got {parts[0]!r}")
            cls = parts[1]
            if cls.upper() not in RotorEffective.I_REF:
                raise ValueError(f"CLASS must be A, B or C, got {cls!r}")
            seed = _integer(parts[2], "SEED") if len(parts) > 2 else 1
            duration = _number(parts[3], "DURATION") if len(parts) > 3 else 600.0
            grid = _integer(parts[4], "GRID") if len(parts) > 4 else None
            if grid is not None and grid < 3:
                raise ValueError(f"GRID must be >= 3 (a 2 x 2 grid has no point on the disc), "
                                 f"got {grid}")
            return RotorEffective(mean, cls, seed, duration, grid)
    except ValueError as e:
        raise ValueError(f"bad wind spec {spec!r}: {e}") from None
    raise ValueError(f"bad wind spec {spec!r}: use constant:V, gust:V0:V1:T0[:DURATION], csv:PATH, "
                     "turbulent:MEAN:CLASS[:SEED[:DURATION]] or "
                     "rotor:MEAN:CLASS[:SEED[:DURATION[:GRID]]]")

"""Wind speed at the hub as a function of time, the input of the Drivetrain system.

Three kinds, each a callable ``wind(t) -> v`` in m/s, built from a short spec string that the
examples accept as ``--wind``:

- ``constant:V``                 v = V
- ``gust:V0:V1:T0[:DURATION]``   a step gust: V0 before T0, V1 from T0 on (back to V0 after
                                 T0 + DURATION when DURATION is given)
- ``csv:PATH``                   a time series from a CSV file with columns time, v (a header
                                 line is allowed), linearly interpolated, held constant
                                 before the first and after the last sample

Used by ``examples/cosim_libcosimpy.py``, ``examples/cosim_fmpy_ssp.py`` and
``tests/python/test_system.py``; plain Python + numpy, no master involved.
"""

from __future__ import annotations

import pathlib

import numpy as np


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


def parse(spec: str) -> Wind:
    """``constant:8``, ``gust:8:12:5[:duration]`` or ``csv:path``."""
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
    except ValueError as e:
        raise ValueError(f"bad wind spec {spec!r}: {e}") from None
    raise ValueError(f"bad wind spec {spec!r}: use constant:V, gust:V0:V1:T0[:DURATION] or csv:PATH")

"""The study table (TOML): validation with errors that name the field, and expansion into cases.

A study is the full factorial of wind bins × seeds × parameter variants. Every case carries
everything it needs to run (wind, system, parameters, channels, post-processing settings) and
an id that is a hash of exactly that, so the same table gives the same cases, ids and results
on any machine. See docs/studies.md for every field.
"""

from __future__ import annotations

import dataclasses
import hashlib
import itertools
import json
import math
import pathlib
import sys
from typing import Any

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

from . import fatigue
from .systems import SYSTEMS, SystemSpec, model_variables, osp_sources
from .wind import DEFAULT_GRID


class StudyError(ValueError):
    """A study table that cannot run; the message names the field and the reason."""


@dataclasses.dataclass(frozen=True)
class WindSettings:
    """Turbulent hub-height wind of the study (IEC 61400-1 normal turbulence, Kaimal)."""

    speeds: tuple[float, ...]
    """Mean hub-height wind speed of each bin (m/s)."""
    bin_width: float
    """Width of each wind bin for the Rayleigh weighting (m/s)."""
    turbulence_class: str
    """IEC turbulence class A+, A, B or C."""
    wind_class: str
    """IEC wind class I, II or III (Rayleigh V_ave 10, 8.5, 7.5 m/s)."""
    seeds: int
    """Turbulence seeds per bin."""
    base_seed: int
    """Root of the per-case seeds."""
    hub_height: float
    """Hub height (m), the Kaimal length scale's reference height."""
    dt: float
    """Time step of the generated wind (s); linearly interpolated to the system step."""
    model: str = "hub"
    """``hub``: the field at the hub point (:func:`drivetrain.wind.hub_wind`); ``rotor``: the
    rotor-effective wind, its average over the rotor disc (:func:`drivetrain.wind.rotor_wind`,
    the disc of the system's ``rotor_radius``)."""
    rotor_grid: int = DEFAULT_GRID
    """Grid of the rotor-effective wind: the points of a ``rotor_grid`` × ``rotor_grid`` grid
    that lie on the disc (7: 29 points)."""

    def hashed(self) -> dict:
        """The settings a case id is a hash of: with the hub model, without the two rotor-wind
        fields, so that the ids of tables written before those fields existed stay the same."""
        d = dataclasses.asdict(self)
        if self.model == "hub":
            del d["model"], d["rotor_grid"]
        return d


@dataclasses.dataclass(frozen=True)
class Case:
    """One simulation of a study: all its inputs, hashable and serialisable."""

    case_id: str
    """Hash of every input below (16 hex digits)."""
    name: str
    """Human-readable label, e.g. ``v08.0-s1-ks_1.1e9``."""
    wind_speed: float
    """Mean hub-height wind speed (m/s)."""
    seed_index: int
    """Which of the bin's seeds (0-based)."""
    seed: int
    """pyconturb seed of the case's turbulence."""
    variant: str
    """Label of the parameter variant."""
    parameters: tuple[tuple[str, Any], ...]
    """(``component.parameter``, value) pairs set before initialization, the variant's."""
    settings: dict = dataclasses.field(hash=False, compare=False)
    """Everything else a case needs (wind, time, system, channels, fatigue, LDD), plain data."""

    def parameter_dict(self) -> dict[str, Any]:
        """The variant's parameters as ``{"gearbox.k_s": 1.1e9, ...}``."""
        return dict(self.parameters)


@dataclasses.dataclass(frozen=True)
class Study:
    """A validated study table."""

    name: str
    """Study name."""
    wind: WindSettings
    """Wind bins, seeds, classes."""
    length: float
    """Analysed length of each case (s)."""
    transient: float
    """Simulated before the analysed length and discarded (s)."""
    system: SystemSpec
    """The coupled system to run."""
    master: str
    """``libcosim`` (libcosimpy) or ``fmpy`` (fmpy's SSP master)."""
    variants: tuple[tuple[str, tuple[tuple[str, Any], ...]], ...]
    """(label, parameters) of each parameter variant."""
    channels: tuple[str, ...]
    """Recorded ``component.variable`` channels."""
    time_series: bool
    """Whether each case's recorded time series is kept."""
    fatigue_channels: tuple[str, ...]
    """Channels whose rainflow DELs are computed."""
    wohler_slopes: tuple[float, ...]
    """Wöhler slopes m of the DELs."""
    n_ref: float
    """Reference cycle count of the DELs."""
    lifetime_years: float
    """Design life for the lifetime weighting (years)."""
    ldd: dict
    """LDD settings: channel, speed, speed_factor, min, max, width."""
    source: str
    """The table's text."""

    @property
    def v_ave(self) -> float:
        """Annual mean wind speed of the wind class (m/s)."""
        return fatigue.IEC_V_AVE[self.wind.wind_class]

    def cases(self) -> list[Case]:
        """Every case: wind bins × seeds × variants, in that nesting order."""
        settings = {
            "wind": self.wind.hashed(),
            "length": self.length,
            "transient": self.transient,
            "system": dataclasses.asdict(self.system),
            "master": self.master,
            "channels": list(self.channels),
            "time_series": self.time_series,
            "fatigue_channels": list(self.fatigue_channels),
            "wohler_slopes": list(self.wohler_slopes),
            "n_ref": self.n_ref,
            "ldd": dict(self.ldd),
        }
        out = []
        for v, s, (label, params) in itertools.product(
            self.wind.speeds, range(self.wind.seeds), self.variants
        ):
            seed = case_seed(self.wind.base_seed, v, s)
            key = {"v": v, "seed": seed, "params": [list(p) for p in params], **settings}
            digest = hashlib.sha256(json.dumps(key, sort_keys=True).encode()).hexdigest()[:16]
            out.append(
                Case(
                    case_id=digest,
                    name=f"v{v:04.1f}-s{s}-{label}",
                    wind_speed=v,
                    seed_index=s,
                    seed=seed,
                    variant=label,
                    parameters=params,
                    settings=settings,
                )
            )
        return out


def case_seed(base_seed: int, wind_speed: float, seed_index: int) -> int:
    """Seed of one bin's turbulence: a hash of (base seed, wind speed, index), below 2^32.

    Variants of a bin share its seeds, so that their loads differ by the design change alone.
    """
    text = f"{base_seed}:{float(wind_speed)!r}:{seed_index}"
    return int.from_bytes(hashlib.sha256(text.encode()).digest()[:4], "little")


# ------------------------------------------------------------------------------------------
# Validation


def _is_number(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


class _Table:
    """A TOML table being read: typed getters that name the field on error, unknown-key check."""

    def __init__(self, data: dict, prefix: str):
        if not isinstance(data, dict):
            raise StudyError(f"{prefix}: expected a table, got {type(data).__name__}")
        self.data, self.prefix, self.used = data, prefix, set()

    def field(self, key: str) -> str:
        return f"{self.prefix}.{key}" if self.prefix else key

    def get(self, key, default=dataclasses.MISSING):
        self.used.add(key)
        if key in self.data:
            return self.data[key]
        if default is dataclasses.MISSING:
            raise StudyError(f"{self.field(key)}: missing (required)")
        return default

    def number(self, key, default=dataclasses.MISSING, *, positive=False, nonnegative=False):
        x = self.get(key, default)
        if not _is_number(x):
            raise StudyError(f"{self.field(key)}: expected a finite number, got {x!r}")
        if positive and not x > 0:
            raise StudyError(f"{self.field(key)}: must be > 0, got {x!r}")
        if nonnegative and not x >= 0:
            raise StudyError(f"{self.field(key)}: must be >= 0, got {x!r}")
        return float(x)

    def integer(self, key, default=dataclasses.MISSING, *, minimum=None):
        x = self.get(key, default)
        if not isinstance(x, int) or isinstance(x, bool):
            raise StudyError(f"{self.field(key)}: expected an integer, got {x!r}")
        if minimum is not None and x < minimum:
            raise StudyError(f"{self.field(key)}: must be >= {minimum}, got {x!r}")
        return x

    def string(self, key, default=dataclasses.MISSING, *, choices=None):
        x = self.get(key, default)
        if not isinstance(x, str):
            raise StudyError(f"{self.field(key)}: expected a string, got {x!r}")
        if choices is not None and x not in choices:
            raise StudyError(f"{self.field(key)}: must be one of {', '.join(choices)}, got {x!r}")
        return x

    def boolean(self, key, default=dataclasses.MISSING):
        x = self.get(key, default)
        if not isinstance(x, bool):
            raise StudyError(f"{self.field(key)}: expected true or false, got {x!r}")
        return x

    def strings(self, key, default=dataclasses.MISSING):
        x = self.get(key, default)
        if not isinstance(x, list) or not x:
            raise StudyError(f"{self.field(key)}: expected a non-empty list of strings, got {x!r}")
        for i, s in enumerate(x):
            if not isinstance(s, str) or not s:
                raise StudyError(f"{self.field(key)}[{i}]: expected a non-empty string, got {s!r}")
        if len(set(x)) != len(x):
            raise StudyError(f"{self.field(key)}: has duplicates")
        return tuple(x)

    def sub(self, key, default=dataclasses.MISSING) -> _Table:
        return _Table(self.get(key, default), self.field(key))

    def done(self):
        unknown = sorted(set(self.data) - self.used)
        if unknown:
            raise StudyError(
                f"{self.field(unknown[0])}: unknown field (known: {', '.join(sorted(self.used))})"
            )


def _channel(name: str, field: str) -> str:
    comp, dot, var = name.partition(".")
    if not dot or not comp or not var:
        raise StudyError(f"{field}: {name!r} is not of the form component.variable")
    return name


def load_study(path: str | pathlib.Path, fmu_dir: str | pathlib.Path | None = None) -> Study:
    """Read and validate a study table; with ``fmu_dir`` also check every name against the FMUs.

    Raises :class:`StudyError` naming the field and the reason; nothing runs before this passes.
    """
    path = pathlib.Path(path)
    try:
        text = path.read_text()
    except OSError as e:
        raise StudyError(f"{path}: cannot read the study table ({e.strerror})") from e
    return parse_study(text, fmu_dir=fmu_dir, origin=str(path))


def parse_study(text: str, fmu_dir=None, origin: str = "<study>") -> Study:
    """Validate a study table given as TOML text (see :func:`load_study`)."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise StudyError(f"{origin}: not valid TOML ({e})") from e
    top = _Table(data, "")
    name = top.string("name")

    w = top.sub("wind")
    speeds_raw = w.get("speeds")
    if not isinstance(speeds_raw, list) or not speeds_raw:
        raise StudyError(f"wind.speeds: expected a non-empty list of m/s, got {speeds_raw!r}")
    for i, v in enumerate(speeds_raw):
        if not _is_number(v) or not v > 0:
            raise StudyError(f"wind.speeds[{i}]: expected a mean wind speed > 0 m/s, got {v!r}")
    speeds = tuple(float(v) for v in speeds_raw)
    if list(speeds) != sorted(set(speeds)):
        raise StudyError("wind.speeds: must be strictly increasing (one entry per bin)")
    bin_width = w.number("bin_width", positive=True)
    gaps = [b - a for a, b in zip(speeds[:-1], speeds[1:], strict=True)]
    if gaps and min(gaps) < bin_width - 1e-9:
        raise StudyError(
            f"wind.bin_width: {bin_width} m/s makes bins overlap "
            f"(closest speeds {min(gaps)} m/s apart)"
        )
    if speeds[0] - bin_width / 2 < 0:
        raise StudyError("wind.bin_width: the first bin would reach below 0 m/s")
    wind = WindSettings(
        speeds=speeds,
        bin_width=bin_width,
        turbulence_class=w.string("turbulence_class", choices=list(fatigue.IEC_I_REF)),
        wind_class=w.string("wind_class", choices=list(fatigue.IEC_V_AVE)),
        seeds=w.integer("seeds", minimum=1),
        base_seed=w.integer("base_seed", 0, minimum=0),
        hub_height=w.number("hub_height", 84.0, positive=True),
        dt=w.number("dt", 0.1, positive=True),
        model=w.string("model", "hub", choices=["hub", "rotor"]),
        rotor_grid=w.integer("rotor_grid", DEFAULT_GRID, minimum=3),
    )
    if wind.model == "hub" and "rotor_grid" in w.data:
        raise StudyError('wind.rotor_grid: only used with wind.model = "rotor"')
    w.done()

    t = top.sub("time")
    length = t.number("length", positive=True)
    transient = t.number("transient", 0.0, nonnegative=True)
    t.done()
    if wind.dt > (length + transient) / 4:
        raise StudyError(f"wind.dt: {wind.dt} s is too coarse for {length + transient} s")

    s = top.sub("system", {"name": "drivetrain"})
    sys_name = s.string("name", choices=sorted(SYSTEMS))
    base = SYSTEMS[sys_name]
    overrides = {}
    for f in dataclasses.fields(SystemSpec):
        if f.name == "name" or f.name not in s.data:
            continue
        if f.name == "start_schedule":
            raise StudyError("system.start_schedule: is the system's own, it cannot be overridden")
        value = s.get(f.name)
        if isinstance(getattr(base, f.name), str):
            if not isinstance(value, str) or not value:
                raise StudyError(f"system.{f.name}: expected a non-empty string, got {value!r}")
        elif not _is_number(value) or not value > 0:
            raise StudyError(f"system.{f.name}: expected a number > 0, got {value!r}")
        else:
            value = float(value)
        overrides[f.name] = value
    system = dataclasses.replace(base, **overrides)
    if wind.model == "rotor" and not wind.hub_height > system.rotor_radius:
        raise StudyError(
            f"wind.hub_height: {wind.hub_height} m must exceed system.rotor_radius "
            f"({system.rotor_radius} m) for the rotor-effective wind (the disc's lowest point "
            "above the ground)"
        )
    master = s.string("master", "libcosim", choices=["libcosim", "fmpy"])
    s.done()

    variants = _variants(top.get("variants", {}), system)

    o = top.sub("output")
    channels = tuple(
        _channel(c, f"output.channels[{i}]") for i, c in enumerate(o.strings("channels"))
    )
    time_series = o.boolean("time_series", False)
    o.done()

    f = top.sub("fatigue")
    fatigue_channels = f.strings("channels")
    for i, c in enumerate(fatigue_channels):
        if c not in channels:
            raise StudyError(f"fatigue.channels[{i}]: {c!r} is not in output.channels")
    slopes_raw = f.get("wohler_slopes", [3, 4, 6, 8, 10])
    if not isinstance(slopes_raw, list) or not slopes_raw:
        raise StudyError(f"fatigue.wohler_slopes: expected a non-empty list, got {slopes_raw!r}")
    for i, m in enumerate(slopes_raw):
        if not _is_number(m) or not m > 0:
            raise StudyError(f"fatigue.wohler_slopes[{i}]: expected a slope > 0, got {m!r}")
    slopes = tuple(float(m) for m in slopes_raw)
    if len(set(slopes)) != len(slopes):
        raise StudyError("fatigue.wohler_slopes: has duplicates")
    n_ref = f.number("n_ref", 1e7, positive=True)
    lifetime_years = f.number("lifetime_years", 20.0, positive=True)
    f.done()

    d = top.sub("ldd")
    ldd = {
        "channel": _channel(d.string("channel"), "ldd.channel"),
        "speed": _channel(d.string("speed"), "ldd.speed"),
        "min": d.number("min"),
        "max": d.number("max"),
        "width": d.number("width", positive=True),
    }
    factor = d.get("speed_factor", 1.0)
    if isinstance(factor, str):
        ldd["speed_factor"] = _channel(factor, "ldd.speed_factor")
    elif _is_number(factor) and factor > 0:
        ldd["speed_factor"] = float(factor)
    else:
        raise StudyError(
            f"ldd.speed_factor: expected a number > 0 or a component.variable, got {factor!r}"
        )
    for key in ("channel", "speed"):
        if ldd[key] not in channels:
            raise StudyError(f"ldd.{key}: {ldd[key]!r} is not in output.channels")
    if not ldd["max"] > ldd["min"]:
        raise StudyError(f"ldd.max: must exceed ldd.min ({ldd['min']}), got {ldd['max']}")
    n_bins = (ldd["max"] - ldd["min"]) / ldd["width"]
    if abs(n_bins - round(n_bins)) > 1e-6 or round(n_bins) > 10000:
        raise StudyError(
            f"ldd.width: (max - min) / width must be a whole number of at most 10000 bins, "
            f"got {n_bins:g}"
        )
    d.done()
    top.done()

    study = Study(
        name=name,
        wind=wind,
        length=length,
        transient=transient,
        system=system,
        master=master,
        variants=variants,
        channels=channels,
        time_series=time_series,
        fatigue_channels=fatigue_channels,
        wohler_slopes=slopes,
        n_ref=n_ref,
        lifetime_years=lifetime_years,
        ldd=ldd,
        source=text,
    )
    if fmu_dir is not None:
        check_names(study, pathlib.Path(fmu_dir))
    return study


def check_names(study: Study, fmu_dir: pathlib.Path) -> None:
    """Every channel and parameter of the study exists in the system's FMUs with a fitting type."""
    osp = fmu_dir / study.system.osp
    if not osp.is_file():
        raise StudyError(
            f"system.osp: {osp} missing (build the FMUs with `cargo run --release -p fmu-build`)"
        )
    comps = {name: model_variables(osp.parent / src) for name, src in osp_sources(osp).items()}

    def lookup(path: str, field: str):
        comp, _, var = path.partition(".")
        if comp not in comps:
            raise StudyError(
                f"{field}: no component {comp!r} in {study.system.osp} "
                f"(components: {', '.join(sorted(comps))})"
            )
        if var not in comps[comp]:
            raise StudyError(f"{field}: {comp}.{var} is not a variable of {comp}")
        return comps[comp][var]

    for i, c in enumerate(study.channels):
        _, kind = lookup(c, f"output.channels[{i}]")
        if kind != "Real":
            raise StudyError(
                f"output.channels[{i}]: {c} is {kind}; only Real channels are recorded"
            )
    for path in study.system.wind_input.split(","):
        lookup(path.strip(), "system.wind_input")
    lookup(study.system.start_speed_parameter, "system.start_speed_parameter")
    if study.system.start_pitch_parameter:
        lookup(study.system.start_pitch_parameter, "system.start_pitch_parameter")
    if isinstance(study.ldd["speed_factor"], str):
        lookup(study.ldd["speed_factor"], "ldd.speed_factor")
    for _label, params in study.variants:
        for path, value in params:
            causality, kind = lookup(
                path, f"variants.{path.removeprefix(study.system.parameter_component + '.')}"
            )
            field = f"variants.{path}"
            if causality != "parameter":
                raise StudyError(f"{field}: {path} is a {causality}, not a parameter")
            ok = {
                "Real": not isinstance(value, bool),
                "Integer": isinstance(value, int) and not isinstance(value, bool),
                "Boolean": isinstance(value, bool),
            }.get(kind, False)
            if not ok:
                raise StudyError(f"{field}: {path} is {kind}, got {value!r}")


def _format_value(x) -> str:
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, int):
        return str(x)
    return f"{x:g}"


def _variants(raw, system: SystemSpec):
    """Full factorial of ``[variants]``: each key a parameter, each value a list of values."""
    table = _Table(raw, "variants")
    axes = []
    for key in sorted(raw):
        values = table.get(key)
        field = f"variants.{key}"
        if not isinstance(values, list) or not values:
            raise StudyError(f"{field}: expected a non-empty list of values, got {values!r}")
        for i, x in enumerate(values):
            if not (isinstance(x, bool) or _is_number(x)):
                raise StudyError(f"{field}[{i}]: expected a number or true/false, got {x!r}")
            if type(x) is not type(values[0]) and not (_is_number(x) and _is_number(values[0])):
                raise StudyError(f"{field}[{i}]: mixes types with variants.{key}[0]")
        if len(set(map(repr, values))) != len(values):
            raise StudyError(f"{field}: has duplicate values")
        path = key if "." in key else f"{system.parameter_component}.{key}"
        short = key.rpartition(".")[2]
        axes.append([(path, short, x) for x in values])
    out = []
    for combo in itertools.product(*axes):
        label = "_".join(f"{short}{_format_value(x)}" for _, short, x in combo) or "base"
        out.append((label, tuple((path, x) for path, _, x in combo)))
    return tuple(out)

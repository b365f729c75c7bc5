"""One case: wind, co-simulation of the coupled system, post-processing into one result row.

:func:`run_case` never raises for a failing case: an FMU error, a non-finite output or a bad
parameter becomes a row with ``status = "failed"`` and the message, so the study goes on.
Parameters are first checked on standalone instances of each FMU through fmpy (instantiate,
set, initialize), because libcosim aborts the whole process on an FMU error during its own
initialization; the FMU's log message is kept as the case's error.
"""

from __future__ import annotations

import contextlib
import math
import os
import pathlib
import socket
import time
import traceback
from ctypes import byref

import numpy as np

from . import fatigue, wind
from .systems import Bundle, materialize, osp_sources

RESULT_SCHEMA_VERSION = 1
"""Version of the result row layout (``schema`` column)."""


class CaseError(RuntimeError):
    """A case that cannot complete: an FMU error or a non-finite output, with the reason."""


def _osp_initial_values(osp_file: pathlib.Path) -> dict[str, object]:
    """The OSP file's InitialValues, ``{"gearbox.beta": 0.001, ...}`` with Python types."""
    import xml.etree.ElementTree as ET

    from .systems import OSP_NS

    out: dict[str, object] = {}
    root = ET.parse(osp_file).getroot()
    for sim in root.iterfind("osp:Simulators/osp:Simulator", OSP_NS):
        for iv in sim.iterfind("osp:InitialValues/osp:InitialValue", OSP_NS):
            (val,) = list(iv)
            kind = val.tag.split("}")[1]
            text = val.get("value")
            value = {"Real": float, "Integer": int, "Boolean": lambda s: s == "true"}[kind](text)
            out[f"{sim.get('name')}.{iv.get('variable')}"] = value
    return out


def start_values(case, osp_file: pathlib.Path) -> dict[str, object]:
    """Parameters of a case: the system file's defaults, the start speed, then the variant."""
    system = case.settings["system"]
    values = _osp_initial_values(osp_file)
    schedule = system.get("start_schedule") or ()
    if schedule:
        v, omega, pitch = (np.array(col, dtype=float) for col in zip(*schedule, strict=True))
        values[system["start_speed_parameter"]] = float(np.interp(case.wind_speed, v, omega))
        values[system["start_pitch_parameter"]] = float(np.interp(case.wind_speed, v, pitch))
    else:
        omega0 = system["start_tip_speed_ratio"] * case.wind_speed / system["rotor_radius"]
        values[system["start_speed_parameter"]] = omega0
    values.update(case.parameter_dict())
    return values


def preflight(directory: pathlib.Path, osp_file: pathlib.Path, values: dict) -> None:
    """Instantiate each FMU standalone, set its start values and initialize: errors become
    :class:`CaseError` with the FMU's own message."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE
    from fmpy.logging import addLoggerProxy

    for comp, src in osp_sources(osp_file).items():
        fmu = osp_file.parent / src
        unzip = directory / f".preflight-{comp}"
        if not unzip.is_dir():
            extract(str(fmu), str(unzip))
        md = read_model_description(str(fmu))
        mine = {k.split(".", 1)[1]: v for k, v in values.items() if k.split(".", 1)[0] == comp}
        if not mine:
            continue
        messages = []

        def log(env, name, status, category, message, messages=messages):
            with contextlib.suppress(Exception):  # never raise into the FMU
                messages.append((message or b"").decode("utf-8", "replace"))

        callbacks = fmi2CallbackFunctions()
        logger = fmi2CallbackLoggerTYPE(log)
        callbacks.logger = logger
        addLoggerProxy(byref(callbacks))
        slave = FMU2Slave(
            guid=md.guid,
            unzipDirectory=str(unzip),
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName=comp,
        )
        vr = {v.name: (v.valueReference, v.type) for v in md.modelVariables}
        slave.instantiate(callbacks=callbacks)
        try:
            slave.setupExperiment(startTime=0.0)
            for name, value in mine.items():
                ref, kind = vr[name]
                try:
                    if kind == "Real":
                        slave.setReal([ref], [float(value)])
                    elif kind == "Integer":
                        slave.setInteger([ref], [int(value)])
                    else:
                        slave.setBoolean([ref], [bool(value)])
                except Exception as e:
                    raise CaseError(
                        f"{comp}.{name} = {value!r} refused: {'; '.join(messages) or e}"
                    ) from None
            try:
                slave.enterInitializationMode()
                slave.exitInitializationMode()
            except Exception as e:
                raise CaseError(
                    f"{comp}: initialization failed: {'; '.join(messages) or e}"
                ) from None
        finally:
            with contextlib.suppress(Exception):  # after a failed initialization
                slave.terminate()
            slave.freeInstance()
        del logger


def simulate_libcosim(directory, osp_file, values, v_steps, h, channels, extra):
    """libcosim's fixed-step master: wind set each step by an override manipulator, channels
    read after each step by a last-value observer. Returns {channel: array} and {extra: value}."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.ERROR)
    ex = CosimExecution.from_osp_config_file(str(osp_file))
    index = {s.name.decode(): s.index for s in ex.slave_infos()}
    refs = {
        name: {v.name.decode(): v.reference for v in ex.slave_variables(i)}
        for name, i in index.items()
    }

    def ref(path):
        comp, var = path.split(".", 1)
        return index[comp], refs[comp][var]

    for path, value in values.items():
        i, r = ref(path)
        if isinstance(value, bool):
            ex.boolean_initial_value(i, r, value)
        elif isinstance(value, int):
            ex.integer_initial_value(i, r, value)
        else:
            ex.real_initial_value(i, r, float(value))
    winds = [ref(path.strip()) for path in extra["wind_input"].split(",")]
    for wi, wr in winds:
        ex.real_initial_value(wi, wr, float(v_steps[0]))
    manip = CosimManipulator.create_override()
    obs = CosimObserver.create_last_value()
    ex.add_manipulator(manip)
    ex.add_observer(obs)
    groups: dict[int, tuple[list[int], list[str]]] = {}
    for c in channels:
        i, r = ref(c)
        groups.setdefault(i, ([], []))
        groups[i][0].append(r)
        groups[i][1].append(c)
    n = len(v_steps)
    record = {c: np.empty(n) for c in channels}
    for k in range(n):
        for wi, wr in winds:
            manip.slave_real_values(wi, [wr], [float(v_steps[k])])
        if not ex.step():
            from libcosimpy._internal import get_last_error_message

            raise CaseError(
                f"libcosim step {k} (t = {k * h:.2f} s) failed: {get_last_error_message()}"
            )
        for i, (rs, names) in groups.items():
            for name, value in zip(names, obs.last_real_values(i, rs), strict=True):
                record[name][k] = value
    scalars = {}
    for path in extra["scalars"]:
        i, r = ref(path)
        scalars[path] = obs.last_real_values(i, [r])[0]
    return record, scalars


def simulate_fmpy(directory, ssp_file, values, t_wind, u_wind, h, n, channels, extra):
    """fmpy's SSP master (``simulate_ssp``): Jacobi, every connector starts at 0 and the wind
    reaches the rotor one step late (docs/cosimulation.md). Rows are shifted by one step so that
    ``time[k]`` is the end of step k, as in the libcosim runner."""
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import Parameter, ParameterSet

    pset = ParameterSet(parameters=[Parameter(name=k, value=v) for k, v in values.items()])
    rows = simulate_ssp(
        str(ssp_file),
        stop_time=n * h,
        step_size=h,
        parameter_set=pset,
        input={extra["ssp_wind_input"]: lambda t: float(wind.sample(t_wind, u_wind, [t])[0])},
    )
    record = {}
    for c in channels:
        if c not in rows.dtype.names:
            raise CaseError(f"fmpy: channel {c} is not a connector of {ssp_file.name}")
        record[c] = np.asarray(rows[c][:n], dtype=float)
    if len(record[channels[0]]) < n:
        raise CaseError(f"fmpy: {len(record[channels[0]])} rows, expected {n}")
    scalars = {}
    for path in extra["scalars"]:
        raise CaseError(
            f"fmpy: {path} cannot be read after the run; give ldd.speed_factor as a number"
        )
    return record, scalars


def run_case(case, bundle: Bundle, keep_series: bool | None = None) -> tuple[dict, dict | None]:
    """Run one case on this process; returns (result row, time series or None). Never raises
    for a failing case: the row then has ``status = "failed"`` and ``error``."""
    s = case.settings
    row = case_inputs(case)
    row["fmu_digest"] = bundle.digest
    t_start, cpu_start = time.perf_counter(), time.process_time()
    series = None
    try:
        directory = materialize(bundle)
        osp_file = directory / s["system"]["osp"]
        values = start_values(case, osp_file)
        preflight(directory, osp_file, values)
        h = _step_size(osp_file)
        n_total = int(round((s["transient"] + s["length"]) / h))
        n_skip = int(round(s["transient"] / h))
        t_wind, u_wind = case_wind(case, n_total * h)
        # The Gaussian turbulence model allows a negative longitudinal speed when sigma_1 is
        # a large part of the mean (class A at 4 m/s: TI 34 %); Rotor.fmu's input v has the
        # minimum 0, so the wind is clipped there and the clipped time is reported.
        u_wind = np.maximum(u_wind, 0.0)
        # libcosim: the wind set before step k (from t_k = k h) acts in that step.
        v_steps = wind.sample(t_wind, u_wind, np.arange(n_total) * h)
        channels = list(s["channels"])
        factor = s["ldd"]["speed_factor"]
        extra = {
            "wind_input": s["system"]["wind_input"],
            "ssp_wind_input": s["system"]["ssp_wind_input"],
            "scalars": [factor] if isinstance(factor, str) else [],
        }
        if s["master"] == "libcosim":
            record, scalars = simulate_libcosim(
                directory, osp_file, values, v_steps, h, channels, extra
            )
        else:
            ssp_file = directory / s["system"]["ssp"]
            record, scalars = simulate_fmpy(
                directory, ssp_file, values, t_wind, u_wind, h, n_total, channels, extra
            )
        for c in channels:
            bad = ~np.isfinite(record[c])
            if bad.any():
                k = int(np.argmax(bad))
                raise CaseError(
                    f"{c} is {record[c][k]} at t = {(k + 1) * h:.2f} s (non-finite output)"
                )
        kept = {c: record[c][n_skip:] for c in channels}
        v_kept = v_steps[n_skip:]
        row.update(post_process(kept, v_kept, h, s, scalars))
        row["status"] = "ok"
        row["error"] = None
        if s["time_series"] if keep_series is None else keep_series:
            series = {"time": (np.arange(n_skip, n_total) + 1) * h, "wind": v_kept, **kept}
    except Exception as e:  # a failing case is a result, not a crash of the study
        row["status"] = "failed"
        row["error"] = f"{type(e).__name__}: {e}" if not isinstance(e, CaseError) else str(e)
        if not isinstance(e, CaseError):
            row["error"] += " | " + traceback.format_exc(limit=3).strip().splitlines()[-2].strip()
    row["wall_s"] = time.perf_counter() - t_start
    row["cpu_s"] = time.process_time() - cpu_start
    row["host"] = f"{socket.gethostname()}:{os.getpid()}"
    return row, series


def case_wind(case, duration: float) -> tuple[np.ndarray, np.ndarray]:
    """The case's wind series (times s, speed m/s, not clipped) over ``duration`` s: the hub
    point, or with ``wind.model = "rotor"`` the average over the disc of the system's rotor."""
    s = case.settings
    w = s["wind"]
    args = (case.wind_speed, w["turbulence_class"], case.seed, duration, w["dt"], w["hub_height"])
    model = w.get("model", "hub")
    if model == "hub":
        return wind.hub_wind(*args)
    if model == "rotor":
        return wind.rotor_wind(*args, s["system"]["rotor_radius"], w["rotor_grid"])
    raise CaseError(f'wind.model: must be one of hub, rotor, got "{model}"')


def _step_size(osp_file: pathlib.Path) -> float:
    import xml.etree.ElementTree as ET

    from .systems import OSP_NS

    return float(ET.parse(osp_file).getroot().find("osp:BaseStepSize", OSP_NS).text)


def short(channel: str) -> str:
    """Column stem of a channel: its variable name (``gearbox.M`` → ``M``)."""
    return channel.rpartition(".")[2]


def case_inputs(case) -> dict:
    """The input columns of a result row."""
    s = case.settings
    row = {
        "schema": RESULT_SCHEMA_VERSION,
        "case_id": case.case_id,
        "name": case.name,
        "wind_speed": case.wind_speed,
        "seed_index": case.seed_index,
        "seed": case.seed,
        "turbulence_class": s["wind"]["turbulence_class"],
        "wind_model": s["wind"].get("model", "hub"),
        "wind_points": (
            len(wind.disc_points(s["system"]["rotor_radius"], s["wind"]["rotor_grid"])[0])
            if s["wind"].get("model", "hub") == "rotor"
            else 1
        ),
        "variant": case.variant,
        "system": s["system"]["name"],
        "master": s["master"],
        "length_s": s["length"],
        "transient_s": s["transient"],
    }
    for path, value in case.parameters:
        row[f"param.{path}"] = value
    return row


def post_process(kept: dict, v: np.ndarray, h: float, s: dict, scalars: dict) -> dict:
    """Statistics of every channel, DELs of the fatigue channels, the LDD of the LDD channel."""
    out = {}
    ws = fatigue.statistics(v)
    out["wind_mean"] = ws["mean"]
    out["wind_std"] = ws["std"]
    out["wind_ti"] = ws["std"] / ws["mean"] if ws["mean"] else math.nan
    out["wind_min"] = ws["min"]
    out["wind_clipped_s"] = float(np.count_nonzero(v <= 0.0) * h)
    for c, x in kept.items():
        for k, val in fatigue.statistics(x).items():
            out[f"{k}_{short(c)}"] = val
    for c in s["fatigue_channels"]:
        for m, val in fatigue.dels(kept[c], s["wohler_slopes"], s["n_ref"]).items():
            out[f"del_{short(c)}_m{m:g}"] = val
    d = s["ldd"]
    factor = d["speed_factor"]
    factor = scalars[factor] if isinstance(factor, str) else factor
    edges = fatigue.ldd_edges(d["min"], d["max"], d["width"])
    time_s, revs = fatigue.load_duration(kept[d["channel"]], kept[d["speed"]] * factor, h, edges)
    out["ldd_time_s"] = time_s.tolist()
    out["ldd_revs"] = revs.tolist()
    out["ldd_speed_factor"] = float(factor)
    return out

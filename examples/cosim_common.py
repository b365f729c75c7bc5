"""Run the Drivetrain systems (Rotor ↔ Gearbox ↔ Generator ↔ Controller) in either master.

The systems are written by ``cargo run --release -p fmu-build`` from their one source,
``fmu-build/src/system.rs``:

- ``closed`` (default): the turbine under ROSCO (``Controller.fmu``), which sets the generator
  torque and the blade pitch: ``target/fmu/OspSystemStructure.xml`` (libcosim) and
  ``target/fmu/Drivetrain.ssp`` (fmpy);
- ``open``: no controller, the generator on its variable-speed law, the pitch fixed:
  ``target/fmu/OspSystemStructure_OpenLoop.xml`` and ``target/fmu/DrivetrainOpenLoop.ssp``.

This module only drives those files through the real masters — libcosim's fixed-step algorithm
(libcosimpy) and ``fmpy.ssp.simulation.simulate_ssp`` — feeding the wind (``examples/wind.py``)
to every input the system's ``v_wind`` connector drives, and recording the outputs. No coupling
is done here.

Both runners return a dict of numpy arrays keyed ``time`` and ``<component>.<variable>``, where
``time[k]`` is the time the values describe: the end of step k (fmpy labels its rows with the
start of the step; :func:`run_fmpy` shifts them by one step so that the two masters line up).

The two masters couple the same way (Jacobi: every FMU steps from t to t+h with the inputs
transferred after the previous step) but start differently; see docs/cosimulation.md:

- libcosim propagates outputs to inputs during initialization, so step 0 already sees the
  connected torques and speeds; the wind is set through an override manipulator before each step
  and acts in that step;
- fmpy starts every connector at 0.0, so step 0 runs with all inputs zero, and it copies the
  system input (the wind) to rotor.v only after each step, so the rotor sees wind(t - h).

``run_libcosim(..., emulate_fmpy=True)`` reproduces fmpy's start and wind timing through the
manipulator (all five inputs overridden to 0 in step 0, rotor.v = wind(t - h) afterwards); the
test of agreement between the masters uses it.
"""

from __future__ import annotations

import os
import pathlib
import sys
import time as _time
import xml.etree.ElementTree as ET

import numpy as np

REPO_ROOT = pathlib.Path(__file__).resolve().parents[1]


def fmu_dir() -> pathlib.Path:
    """Where fmu-build writes the FMUs and the system files (honours CARGO_TARGET_DIR)."""
    target = os.environ.get("CARGO_TARGET_DIR")
    base = pathlib.Path(target) if target else REPO_ROOT / "target"
    if not base.is_absolute():
        base = REPO_ROOT / base
    return base / "fmu"


# (OSP file, SSP file) of each system.
SYSTEMS = {
    "closed": ("OspSystemStructure.xml", "Drivetrain.ssp"),
    "open": ("OspSystemStructure_OpenLoop.xml", "DrivetrainOpenLoop.ssp"),
}


def _files(system: str) -> tuple[str, str]:
    try:
        return SYSTEMS[system]
    except KeyError:
        raise ValueError(f"system {system!r}: use one of {', '.join(SYSTEMS)}") from None


def osp_path(system: str = "closed") -> pathlib.Path:
    return fmu_dir() / _files(system)[0]


def ssp_path(system: str = "closed") -> pathlib.Path:
    return fmu_dir() / _files(system)[1]


def require_system_files(system: str = "closed") -> None:
    missing = [p for p in (osp_path(system), ssp_path(system)) if not p.is_file()]
    if missing:
        raise FileNotFoundError(
            f"{', '.join(map(str, missing))} missing: run `cargo run --release -p fmu-build` first"
        )


OSP_NS = {"osp": "http://opensimulationplatform.com/MSMI/OSPSystemStructure"}


def step_size(system: str = "closed") -> float:
    """The system's communication step size (BaseStepSize of its OSP file)."""
    root = ET.parse(osp_path(system)).getroot()
    return float(root.find("osp:BaseStepSize", OSP_NS).text)


def connections(system: str = "closed") -> list[tuple[str, str, str, str]]:
    """(from component, output, to component, input) as the OSP file lists them."""
    root = ET.parse(osp_path(system)).getroot()
    out = []
    for c in root.iterfind("osp:Connections/osp:VariableConnection", OSP_NS):
        a, b = c.findall("osp:Variable", OSP_NS)
        out.append((a.get("simulator"), a.get("name"), b.get("simulator"), b.get("name")))
    return out


def system_parameters(system: str = "closed") -> dict[str, object]:
    """Default parameter values of the system, ``{"gearbox.preload": True, ...}``, from the SSD."""
    from fmpy.ssp.ssd import read_ssd

    out: dict[str, object] = {}
    for comp in read_ssd(str(ssp_path(system))).system.elements:
        for binding in comp.parameterBindings:
            for pset in binding.parameterValues:
                for p in pset.parameters:
                    out[f"{comp.name}.{p.name}"] = _typed(p.type, p.value)
    return out


def _typed(kind: str, literal: str):
    if kind == "Real":
        return float(literal)
    if kind == "Integer":
        return int(literal)
    if kind == "Boolean":
        if literal not in ("true", "false"):
            raise ValueError(f"Boolean literal {literal!r}")
        return literal == "true"
    raise ValueError(f"unsupported parameter type {kind}")


# Outputs recorded by both runners (the SSD exposes exactly these as component connectors).
RECORDED_OPEN = {
    "rotor": ["Q1", "P_aero", "tsr", "thrust"],
    "gearbox": ["omega_rotor", "omega_gen", "M", "delta", "delta_sync", "delta_vib"],
    "generator": ["Q2", "P_el"],
}
RECORDED_CLOSED = dict(RECORDED_OPEN, controller=["Q_gen_demand", "pitch_demand"])
RECORDED = RECORDED_CLOSED


def recorded(system: str = "closed") -> dict[str, list[str]]:
    _files(system)
    return RECORDED_CLOSED if system == "closed" else RECORDED_OPEN


def wind_inputs(system: str = "closed") -> list[tuple[str, str]]:
    """(component, input) pairs the system input v_wind drives, from the SSD."""
    import zipfile

    with zipfile.ZipFile(ssp_path(system)) as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription"}
    return [(c.get("endElement"), c.get("endConnector"))
            for c in root.iterfind(".//ssd:Connection", ns)
            if c.get("startElement") is None and c.get("startConnector") == "v_wind"]


class Progress:
    """A one-line text progress bar on stderr, shown only when ``enabled``."""

    def __init__(self, total: float, label: str, enabled: bool = True, width: int = 30):
        self.total, self.label, self.enabled, self.width = total, label, enabled, width
        self.start = _time.monotonic()
        self.last = -1

    def update(self, t: float) -> None:
        if not self.enabled:
            return
        frac = min(max(t / self.total, 0.0), 1.0) if self.total > 0 else 1.0
        tty = sys.stderr.isatty()
        pct = int(frac * 100) if tty else 10 * int(frac * 10)  # a log gets every 10 %
        if pct == self.last:
            return
        self.last = pct
        n = int(frac * self.width)
        elapsed = _time.monotonic() - self.start
        line = (
            f"{self.label} [{'#' * n}{'.' * (self.width - n)}] {pct:3d}%"
            f"  t = {t:7.2f} s  ({elapsed:5.1f} s wall)"
        )
        sys.stderr.write("\r" + line if tty else line + "\n")
        sys.stderr.flush()

    def close(self) -> None:
        if self.enabled:
            self.update(self.total)
            if sys.stderr.isatty():
                sys.stderr.write("\n")
            sys.stderr.flush()


def _merged(parameters: dict | None, system: str = "closed") -> dict[str, object]:
    merged = system_parameters(system)
    merged.update(parameters or {})
    return merged


def run_fmpy(wind, stop_time: float, parameters: dict | None = None, progress: bool = False,
             system: str = "closed") -> dict:
    """``fmpy.ssp.simulation.simulate_ssp`` on the system's SSP with ``v_wind = wind(t)``.

    ``parameters`` (``{"gearbox.beta": 0.0, ...}``) override the system's defaults; fmpy's
    simulate_ssp does not read the SSD's parameter bindings itself, so they are passed as its
    ``parameter_set``.
    """
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import Parameter, ParameterSet

    require_system_files(system)
    h = step_size(system)
    pset = ParameterSet(
        parameters=[Parameter(name=k, value=v) for k, v in _merged(parameters, system).items()]
    )
    bar = Progress(stop_time, "fmpy    ", progress)

    def v_wind(t):
        bar.update(t)
        return wind(t)

    rows = simulate_ssp(
        str(ssp_path(system)), stop_time=stop_time, step_size=h, parameter_set=pset,
        input={"v_wind": v_wind},
    )
    bar.close()
    out = {"time": rows["time"] + h}  # values after the step that starts at rows["time"]
    for comp, names in recorded(system).items():
        for n in names:
            out[f"{comp}.{n}"] = np.asarray(rows[f"{comp}.{n}"], dtype=float)
    return out


def run_libcosim(
    wind,
    stop_time: float,
    parameters: dict | None = None,
    progress: bool = False,
    emulate_fmpy: bool = False,
    system: str = "closed",
) -> dict:
    """libcosim's fixed-step algorithm on the system's OSP file; the wind inputs (rotor.v, and
    controller.v_wind in the closed loop) set each step by an override manipulator.

    ``parameters`` override the system's defaults (as initial values). With ``emulate_fmpy``,
    step 0 runs with every connected input overridden to 0 and the wind = wind(t - h)
    thereafter, as in fmpy's simulate_ssp.
    """
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver

    require_system_files(system)
    log_output_level(CosimLogLevel.ERROR)
    h = step_size(system)
    ex = CosimExecution.from_osp_config_file(str(osp_path(system)))
    index = {s.name.decode(): s.index for s in ex.slave_infos()}
    vrs = {
        name: {v.name.decode(): (v.reference, v.type) for v in ex.slave_variables(i)}
        for name, i in index.items()
    }

    def ref(path):
        comp, var = path.split(".", 1)
        return index[comp], vrs[comp][var][0]

    # Overrides of the system defaults (the defaults themselves are InitialValues in the file).
    for path, value in (parameters or {}).items():
        i, r = ref(path)
        if isinstance(value, bool):
            ex.boolean_initial_value(i, r, value)
        elif isinstance(value, int):
            ex.integer_initial_value(i, r, value)
        else:
            ex.real_initial_value(i, r, float(value))
    winds = [ref(f"{c}.{v}") for c, v in wind_inputs(system)]
    # The wind during initialization (libcosim propagates it to Q1 before step 0).
    for i, r in winds:
        ex.real_initial_value(i, r, 0.0 if emulate_fmpy else float(wind(0.0)))

    manip = CosimManipulator.create_override()
    obs = CosimObserver.create_last_value()
    ex.add_manipulator(manip)
    ex.add_observer(obs)

    # every input fmpy starts at 0: the wind inputs first, then every connected one
    wind_names = [(c, v) for c, v in wind_inputs(system)]
    inputs = wind_names + [(tc, tv) for _, _, tc, tv in connections(system)]
    n_wind = len(wind_names)
    rec = recorded(system)
    n_steps = int(round(stop_time / h))
    record = {f"{c}.{n}": np.empty(n_steps) for c, names in rec.items() for n in names}
    groups = [(index[c], [vrs[c][n][0] for n in names], [f"{c}.{n}" for n in names])
              for c, names in rec.items()]
    bar = Progress(stop_time, "libcosim", progress)
    for k in range(n_steps):
        t = k * h
        bar.update(t)
        if emulate_fmpy and k == 0:
            for c, n in inputs:
                manip.slave_real_values(index[c], [vrs[c][n][0]], [0.0])
            v = 0.0
        else:
            if emulate_fmpy and k == 1:
                for c, n in inputs[n_wind:]:
                    manip.reset_variables(index[c], CosimVariableType.REAL, [vrs[c][n][0]])
            v = float(wind(t - h)) if emulate_fmpy else float(wind(t))
            for i, r in winds:
                manip.slave_real_values(i, [r], [v])
        ex.step()
        for i, refs, keys in groups:
            for key, value in zip(keys, obs.last_real_values(i, refs)):
                record[key][k] = value
    bar.close()
    record["time"] = (np.arange(n_steps) + 1) * h
    return record


def plot(result: dict, wind, path, title: str) -> pathlib.Path:
    """Wind, speeds, torques, pitch (closed loop), electrical power, δ and M against time, to a
    PNG at ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = result["time"]
    closed = "controller.pitch_demand" in result
    n = 7 if closed else 6
    fig, ax = plt.subplots(n, 1, figsize=(9, 2.0 * n + 1), sharex=True)
    ax = list(ax)
    a = ax.pop(0)
    a.plot(t, [wind(x - (t[1] - t[0] if len(t) > 1 else 0.0)) for x in t], color="tab:gray")
    a.set_ylabel("wind v [m/s]")
    a = ax.pop(0)
    a.plot(t, result["gearbox.omega_rotor"], label="omega_rotor")
    a.set_ylabel("rotor speed [rad/s]")
    ab = a.twinx()
    ab.plot(t, result["gearbox.omega_gen"], color="tab:orange", label="omega_gen")
    ab.set_ylabel("generator speed [rad/s]", color="tab:orange")
    if closed:
        a = ax.pop(0)
        a.plot(t, np.degrees(result["controller.pitch_demand"]), color="tab:purple")
        a.set_ylabel("pitch [deg]")
    a = ax.pop(0)
    a.plot(t, result["rotor.Q1"] / 1e3, label="Q1 (rotor)")
    a.plot(t, result["gearbox.M"] / 1e3, label="M (sun shaft)")
    a.set_ylabel("torque [kN.m]")
    a.legend(loc="best")
    a = ax.pop(0)
    a.plot(t, result["generator.Q2"] / 1e3, color="tab:green", label="Q2 (generator)")
    if closed:
        a.plot(t, result["controller.Q_gen_demand"] / 1e3, "--", color="k", lw=0.8,
               label="Q_gen_demand")
        a.legend(loc="best")
    a.set_ylabel("Q2 [kN.m]")
    a = ax.pop(0)
    a.plot(t, result["generator.P_el"] / 1e6, color="tab:red")
    a.set_ylabel("P_el [MW]")
    a = ax.pop(0)
    a.plot(t, result["gearbox.delta"] * 1e3, label="delta")
    a.plot(t, result["gearbox.delta_sync"] * 1e3, "--", label="delta_sync")
    a.set_ylabel("delta [mrad]")
    a.set_xlabel("time [s]")
    a.legend(loc="best")
    for a in fig.axes:
        a.grid(True, alpha=0.3)
    fig.suptitle(f"{title}: {getattr(wind, 'describe', 'wind')}")
    fig.tight_layout()
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def example_main(master: str, argv=None) -> int:
    """Command line of examples/cosim_<master>.py."""
    import argparse

    import wind as wind_mod

    name = {"libcosim": "cosim_libcosimpy", "fmpy": "cosim_fmpy_ssp"}[master]
    p = argparse.ArgumentParser(
        description=f"Run the Drivetrain system (Rotor <-> Gearbox <-> Generator <-> Controller) in "
        f"{'libcosim (OspSystemStructure.xml)' if master == 'libcosim' else 'fmpy (Drivetrain.ssp)'} "
        "and plot speeds, torques, pitch, power, delta and M."
    )
    p.add_argument("--wind", default="constant:8", help=wind_mod.SPEC_HELP)
    p.add_argument("--system", choices=sorted(SYSTEMS), default="closed",
                   help="closed: under the ROSCO controller (default); open: no controller, "
                        "generator torque law, fixed pitch")
    p.add_argument("--stop-time", type=float, default=30.0, help="simulated time in s")
    p.add_argument("--output", "-o", default=str(REPO_ROOT / "target" / f"{name}.png"),
                   help="PNG file to write")
    p.add_argument("--set", action="append", default=[], metavar="COMPONENT.VAR=VALUE",
                   help="override a system parameter, e.g. gearbox.beta=0 (repeatable)")
    p.add_argument("--no-progress", action="store_true", help="never show the progress bar")
    args = p.parse_args(argv)
    try:
        wind = wind_mod.parse(args.wind)
    except (ValueError, OSError) as e:
        p.error(str(e))
    if not args.stop_time > 0:
        p.error("--stop-time must be > 0")
    overrides = {}
    for item in args.set:
        key, _, value = item.partition("=")
        if not value:
            p.error(f"--set {item}: expected COMPONENT.VAR=VALUE")
        if value in ("true", "false"):
            overrides[key] = value == "true"
        else:
            try:
                overrides[key] = int(value)
            except ValueError:
                overrides[key] = float(value)
    try:
        require_system_files(args.system)
    except FileNotFoundError as e:
        print(e, file=sys.stderr)
        return 2
    # A progress bar on long runs (more than 1000 steps) unless told otherwise.
    progress = not args.no_progress and args.stop_time / step_size(args.system) > 1000
    run = run_libcosim if master == "libcosim" else run_fmpy
    result = run(wind, args.stop_time, overrides, progress=progress, system=args.system)
    label = "Drivetrain" if args.system == "closed" else "DrivetrainOpenLoop"
    out = plot(result, wind, args.output, f"{label} in {master}")
    last = {k: v[-1] for k, v in result.items()}
    print(
        f"t = {last['time']:.3f} s: omega_rotor = {last['gearbox.omega_rotor']:.6f} rad/s, "
        f"omega_gen = {last['gearbox.omega_gen']:.4f} rad/s, Q1 = {last['rotor.Q1']:.1f} N.m, "
        f"Q2 = {last['generator.Q2']:.2f} N.m, M = {last['gearbox.M']:.1f} N.m, "
        f"delta = {last['gearbox.delta']:.6g} rad, P_aero = {last['rotor.P_aero']:.0f} W, "
        f"P_el = {last['generator.P_el']:.0f} W"
        + (f", pitch = {np.degrees(last['controller.pitch_demand']):.3f} deg"
           if "controller.pitch_demand" in last else "")
    )
    print(f"plot: {out}")
    return 0


def for_system(system: str):
    """This module's functions bound to one system (``"closed"`` or ``"open"``), as a namespace:
    ``for_system("open").run_libcosim(wind, 10.0)``."""
    import functools
    import types

    _files(system)
    bound = {name: functools.partial(globals()[name], system=system) for name in (
        "osp_path", "ssp_path", "require_system_files", "step_size", "connections",
        "system_parameters", "recorded", "wind_inputs", "run_fmpy", "run_libcosim")}
    return types.SimpleNamespace(
        **bound, system=system, RECORDED=recorded(system), OSP_NS=OSP_NS, _typed=_typed,
        fmu_dir=fmu_dir, plot=plot)

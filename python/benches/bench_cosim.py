"""Speed of the coupled system in libcosim (libcosimpy), and libcosim's own floor.

    cargo run --release -p fmu-build            # target/fmu/
    .venv/bin/python python/benches/bench_cosim.py [--stop-time 120] [--repeats 3]

Runs, at the systems' step h = 10 ms, each for ``--stop-time`` simulated seconds:

- ``floor``: libcosim's own cost. The same structure as the open-loop system (three simulators,
  four connections, each simulator stepped every 10 ms) but every simulator a trivial FMU:
  ``Rotor.fmu`` with one span element, no induction and no wind (one free-stream blade element
  per step, no iteration), its outputs wired to the others' inputs.
- ``open loop``: ``OspSystemStructure_OpenLoop.xml`` (Rotor <-> Gearbox <-> Generator), and the
  same with ``rotor.warm_start = false`` (every BEM solve cold).
- ``closed loop``: ``OspSystemStructure.xml`` (with the ROSCO Controller.fmu).

each driven two ways: ``simulate_until`` with a constant wind (no Python in the loop), and a
Python loop of ``step()`` calls with the wind set every step by an override manipulator (a
gust-like signal 11.5 m/s +- 2 m/s), as the examples and studies drive it. Each configuration
runs with and without a last-value observer, and pinned to one core (``sched_setaffinity``,
which libcosim's worker threads inherit) or free on every core. Printed: microseconds per
communication step (wall clock and process CPU time), microseconds per step per FMU, the
real-time factor (simulated s per wall s) and, for the rotor (with the observer), the residual
evaluations per element of the last step's solve (``rotor.bem_evaluations`` / 40). libcosimpy
does not expose the fixed-step algorithm's worker-thread count, so that cannot be varied.
Nothing asserts: timings on a shared machine are noisy; the best of ``--repeats`` runs and the
spread are printed.
"""

from __future__ import annotations

import argparse
import math
import os
import pathlib
import shutil
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMU_DIR = pathlib.Path(os.environ.get("FMU_DIR", ROOT / "target" / "fmu"))
H = 0.01

FLOOR_OSP = """<?xml version="1.0" encoding="UTF-8"?>
<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">
  <StartTime>0.0</StartTime>
  <BaseStepSize>{h}</BaseStepSize>
  <Algorithm>fixedStep</Algorithm>
  <Simulators>
{simulators}
  </Simulators>
  <Connections>
{connections}
  </Connections>
</OspSystemStructure>
"""

TRIVIAL_ROTOR = """    <Simulator name="{name}" source="Rotor.fmu" stepSize="{h}">
      <InitialValues>
        <InitialValue variable="induction"><Boolean value="false"/></InitialValue>
        <InitialValue variable="n_elements"><Integer value="1"/></InitialValue>
        <InitialValue variable="v"><Real value="0.0"/></InitialValue>
      </InitialValues>
    </Simulator>"""

CONNECTION = """    <VariableConnection>
      <Variable simulator="{a}" name="{av}"/>
      <Variable simulator="{b}" name="{bv}"/>
    </VariableConnection>"""

# Four connections among three simulators, as in the open-loop system. With v = 0 every tsr
# output is 0, so the values passed stay in range (pitch and v inputs of 0).
FLOOR_CONNECTIONS = [
    ("a", "tsr", "b", "pitch"),
    ("b", "tsr", "a", "pitch"),
    ("b", "tsr", "c", "pitch"),
    ("c", "tsr", "b", "v"),
]


def floor_system(directory: pathlib.Path) -> pathlib.Path:
    """Write the trivial three-simulator system beside a copy of Rotor.fmu."""
    shutil.copy(FMU_DIR / "Rotor.fmu", directory / "Rotor.fmu")
    sims = "\n".join(TRIVIAL_ROTOR.format(name=n, h=H) for n in "abc")
    cons = "\n".join(
        CONNECTION.format(a=a, av=av, b=b, bv=bv) for a, av, b, bv in FLOOR_CONNECTIONS
    )
    path = directory / "OspSystemStructure_Floor.xml"
    path.write_text(FLOOR_OSP.format(h=H, simulators=sims, connections=cons))
    return path


def wind(t: float) -> float:
    """A gust-like wind about rated: 11.5 m/s +- 2 m/s in slow and fast parts."""
    return 11.5 + 1.5 * math.sin(2 * math.pi * 0.05 * t) + 0.5 * math.sin(2 * math.pi * 0.5 * t)


def run(osp: pathlib.Path, stop_time: float, **kw) -> dict:
    """One run with the process's standard output silenced (ROSCO's library prints a banner
    and warnings from Fortran on every instantiation)."""
    import sys

    sys.stdout.flush()
    saved = os.dup(1)
    null = os.open(os.devnull, os.O_WRONLY)
    os.dup2(null, 1)
    try:
        return _run(osp, stop_time, **kw)
    finally:
        os.dup2(saved, 1)
        os.close(saved)
        os.close(null)


def _run(
    osp: pathlib.Path,
    stop_time: float,
    *,
    loop: bool,
    observer: bool,
    wind_inputs: list[str],
    initial: dict[str, object],
) -> dict:
    """One run; returns wall and CPU seconds and the rotor's residual evaluations."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.ERROR)
    ex = CosimExecution.from_osp_config_file(str(osp))
    index = {s.name.decode(): s.index for s in ex.slave_infos()}
    refs = {
        name: {v.name.decode(): v.reference for v in ex.slave_variables(i)}
        for name, i in index.items()
    }

    def ref(path):
        comp, var = path.split(".", 1)
        return index[comp], refs[comp][var]

    for path, value in initial.items():
        i, r = ref(path)
        if isinstance(value, bool):
            ex.boolean_initial_value(i, r, value)
        elif isinstance(value, int):
            ex.integer_initial_value(i, r, value)
        else:
            ex.real_initial_value(i, r, float(value))
    winds = [ref(p) for p in wind_inputs]
    for i, r in winds:
        ex.real_initial_value(i, r, wind(0.0))
    obs = None
    if observer:
        obs = CosimObserver.create_last_value()
        ex.add_observer(obs)
    manip = CosimManipulator.create_override()
    ex.add_manipulator(manip)
    n_steps = int(round(stop_time / H))
    c0, w0 = time.process_time(), time.perf_counter()
    if loop:
        for k in range(n_steps):
            v = wind(k * H)
            for i, r in winds:
                manip.slave_real_values(i, [r], [v])
            ex.step()
    else:
        ex.simulate_until(int(round(stop_time * 1e9)))
    wall, cpu = time.perf_counter() - w0, time.process_time() - c0
    evals = None
    if "rotor" in index and obs is not None:
        # residual evaluations of the last step's solve, per span element (40 by default)
        e = obs.last_integer_values(index["rotor"], [refs["rotor"]["bem_evaluations"]])[0]
        evals = e / 40 if e else None
    return {"wall": wall, "cpu": cpu, "steps": n_steps, "fmus": len(index), "evals": evals}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--stop-time", type=float, default=120.0, help="simulated seconds per run")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--quick", action="store_true", help="only the one-core, no-observer runs")
    a = ap.parse_args(argv)
    if not (FMU_DIR / "OspSystemStructure_OpenLoop.xml").exists():
        raise SystemExit(f"{FMU_DIR} has no system files: run cargo run --release -p fmu-build")
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="bench_cosim_"))
    systems = [
        ("floor (3 trivial FMUs)", floor_system(tmp), [], {}),
        ("open loop", FMU_DIR / "OspSystemStructure_OpenLoop.xml", ["rotor.v"], {}),
        (
            "open loop, cold BEM",
            FMU_DIR / "OspSystemStructure_OpenLoop.xml",
            ["rotor.v"],
            {"rotor.warm_start": False},
        ),
    ]
    if (FMU_DIR / "OspSystemStructure.xml").exists() and (FMU_DIR / "Controller.fmu").exists():
        systems.append(
            (
                "closed loop (ROSCO)",
                FMU_DIR / "OspSystemStructure.xml",
                ["rotor.v", "controller.v_wind"],
                {"gearbox.omega_rotor_start": 1.9},
            )
        )
    all_cores = os.sched_getaffinity(0)
    one_core = {min(all_cores)}
    print(
        f"libcosim, h = {H * 1e3:.0f} ms, {a.stop_time:.0f} s simulated per run, best of "
        f"{a.repeats} (spread in brackets); load average {os.getloadavg()[0]:.1f} on "
        f"{len(all_cores)} cores"
    )
    print(
        f"{'system':24} {'drive':14} {'observer':8} {'cores':5} {'us/step wall':>14} "
        f"{'us/step CPU':>12} {'us/step/FMU':>12} {'RTF':>8} {'evals/elem':>10}"
    )
    for name, osp, winds, initial in systems:
        for loop in (False, True):
            for observer in (False,) if a.quick else (False, True):
                for cores in (one_core,) if a.quick else (one_core, all_cores):
                    os.sched_setaffinity(0, cores)
                    runs = [
                        run(
                            osp,
                            a.stop_time,
                            loop=loop,
                            observer=observer,
                            wind_inputs=winds,
                            initial=initial,
                        )
                        for _ in range(a.repeats)
                    ]
                    os.sched_setaffinity(0, all_cores)
                    best = min(runs, key=lambda r: r["wall"])
                    walls = [r["wall"] for r in runs]
                    us = 1e6 * best["wall"] / best["steps"]
                    us_cpu = 1e6 * min(r["cpu"] for r in runs) / best["steps"]
                    spread = 1e6 * (max(walls) - min(walls)) / best["steps"]
                    rtf = a.stop_time / best["wall"]
                    ev = f"{best['evals']:.2f}" if best["evals"] else "-"
                    drive = "step() + wind" if loop else "simulate_until"
                    print(
                        f"{name:24} {drive:14} {'yes' if observer else 'no':8} {len(cores):5} "
                        f"{us:8.1f} ({spread:4.1f}) {us_cpu:12.1f} {us / best['fmus']:12.1f} "
                        f"{rtf:8.0f} {ev:>10}",
                        flush=True,
                    )
    shutil.rmtree(tmp, ignore_errors=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

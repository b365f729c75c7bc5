"""The closed loop in IEC 61400-1 turbulence for variants of the ROSCO tuning: the figures of
the tuning table in docs/controller.md.

    cargo run --release -p fmu-build
    .venv/bin/python controller/turbulence_scan.py                       # the committed tuning
    .venv/bin/python controller/turbulence_scan.py --set omega_vs=0.6 --set PS_Mode=1
    .venv/bin/python controller/turbulence_scan.py --winds 16,20 --seeds 1,2,3 --class A

Each variant is tuned by ``controller/tune.py``'s ``tune`` with the ``controller_params`` of
``controller/tune.yaml`` and the ``--set`` overrides (values in YAML syntax: ``omega_pc=[0.8]``),
into a temporary DISCON file that ``Controller.fmu`` loads through ``CONTROLLER_DISCON_INFILE``.
Every (mean wind, seed) is a run of the whole system in libcosim (``examples/cosim_common.py``),
started on ROSCO's operating point for the first wind sample, in its own process (``--jobs``
at a time). Printed per run and over all runs, after the warm-up: generator speed range over
rated, mean electrical power over 1.5 MW, pitch range and standard deviation, the wind's mean
and standard deviation.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import contextlib
import io
import json
import math
import os
import pathlib
import shutil
import sys
import tempfile
import time
import warnings

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(REPO / "examples"))

OMEGA_GEN_RATED = 1800 * math.pi / 30  # rad/s
P_RATED = 1.5e6  # W


def run_one(infile: str, mean: float, cls: str, seed: int, stop: float, warm_up: float,
            disc: int = 0) -> dict:
    """One closed-loop run in libcosim with the DISCON file ``infile``; its statistics."""
    os.environ["CONTROLLER_DISCON_INFILE"] = infile
    # pyconturb's use of a deprecated pandas keyword; nothing of this project's
    warnings.filterwarnings("ignore", message="The inplace keyword")
    import cosim_common
    import wind as wind_mod

    cc = cosim_common.for_system("closed")
    if disc:
        w = wind_mod.RotorEffective(mean, cls, seed=seed, grid=disc)
    else:
        w = wind_mod.Turbulent(mean, cls, seed=seed)
    op = np.genfromtxt(HERE / "rosco_operating_points.csv", delimiter=",", names=True,
                       skip_header=2)
    v0 = w(0.0)
    start = {"gearbox.omega_rotor_start": float(np.interp(v0, op["v"], op["omega_rotor"])),
             "controller.pitch": float(np.interp(v0, op["v"], op["pitch"]))}
    t0 = time.perf_counter()
    r = cc.run_libcosim(w, stop, start)
    wall = time.perf_counter() - t0
    m = r["time"] > warm_up
    ratio = r["gearbox.omega_gen"][m] / OMEGA_GEN_RATED
    pitch = np.degrees(r["controller.pitch_demand"][m])
    v = np.array([w(t) for t in r["time"][m]])
    return {
        "mean": mean, "class": cls, "seed": seed,
        "omega_min": float(ratio.min()), "omega_max": float(ratio.max()),
        "power_mean": float(r["generator.P_el"][m].mean() / P_RATED),
        "pitch_min": float(pitch.min()), "pitch_max": float(pitch.max()),
        "pitch_std": float(pitch.std()), "pitch_wind_corr": float(np.corrcoef(v, pitch)[0, 1]),
        "wind_mean": float(v.mean()), "wind_std": float(v.std()), "wall_s": wall,
    }


def parse_set(items: list[str]) -> dict:
    import yaml

    out = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise SystemExit(f"--set {item!r}: expected NAME=VALUE")
        out[key] = yaml.safe_load(value)
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                    help="a controller_params override of tune.yaml (repeatable)")
    ap.add_argument("--committed", action="store_true",
                    help="use controller/DISCON.IN as it is instead of tuning")
    ap.add_argument("--winds", default="16,20", help="mean wind speeds in m/s")
    ap.add_argument("--seeds", default="1,2,3", help="pyconturb seeds")
    ap.add_argument("--class", dest="cls", default="A", choices=["A", "B", "C"])
    ap.add_argument("--stop-time", type=float, default=600.0, help="run length in s")
    ap.add_argument("--warm-up", type=float, default=30.0, help="s left out of the statistics")
    ap.add_argument("--disc", type=int, default=0, metavar="N",
                    help="the rotor-effective wind (examples/wind.py's rotor kind): average "
                         "over the points of an N x N grid on the rotor disc (N >= 3; 7: 29 "
                         "points); default 0, the point wind at the hub")
    ap.add_argument("--jobs", type=int, default=2, help="runs at a time (processes)")
    ap.add_argument("--json", type=pathlib.Path, help="append the results here, one line a run")
    args = ap.parse_args(argv)
    if args.disc and args.disc < 3:
        ap.error(f"--disc {args.disc}: the grid needs N >= 3 (0 for the point wind)")

    overrides = parse_set(args.set)
    tmp = tempfile.TemporaryDirectory()
    if args.committed:
        if overrides:
            raise SystemExit("--committed and --set exclude each other")
        infile = HERE / "DISCON.IN"
    else:
        import tune

        infile = pathlib.Path(tmp.name) / "DISCON.IN"
        shutil.copy(HERE / "Cp_Ct_Cq.txt", pathlib.Path(tmp.name) / "Cp_Ct_Cq.txt")
        with contextlib.redirect_stdout(io.StringIO()):
            tune.tune(infile, REPO / "modelDescription" / "modelDescription.xml", overrides)
    cases = [(float(v), int(s)) for v in args.winds.split(",") for s in args.seeds.split(",")]
    label = json.dumps(overrides) if overrides else ("committed" if args.committed else "tune.yaml")
    where = f"rotor-effective, {args.disc}x{args.disc} grid" if args.disc else "point wind"
    print(f"variant {label}: class {args.cls} ({where}), {args.stop_time:g} s, statistics after "
          f"{args.warm_up:g} s", flush=True)
    print("| mean [m/s] | seed | ω_gen / rated | mean P_el / 1.5 MW | pitch [°] | pitch σ [°] |")
    print("|---|---|---|---|---|---|", flush=True)
    results = []
    with concurrent.futures.ProcessPoolExecutor(max_workers=args.jobs) as pool:
        futures = [pool.submit(run_one, str(infile), v, args.cls, s, args.stop_time,
                               args.warm_up, args.disc) for v, s in cases]
        for f in futures:
            r = f.result()
            r["variant"] = overrides
            r["disc"] = args.disc
            results.append(r)
            print(f"| {r['mean']:g} | {r['seed']} | {r['omega_min']:.3f} … {r['omega_max']:.3f} | "
                  f"{r['power_mean']:.4f} | {r['pitch_min']:.1f} … {r['pitch_max']:.1f} | "
                  f"{r['pitch_std']:.2f} |", flush=True)
            if args.json:
                with args.json.open("a") as fh:
                    fh.write(json.dumps(r) + "\n")
    lo = min(r["omega_min"] for r in results)
    hi = max(r["omega_max"] for r in results)
    p = [r["power_mean"] for r in results]
    print(f"all runs: ω_gen {lo:.3f} … {hi:.3f} of rated, mean P_el {min(p):.4f} … {max(p):.4f} "
          f"of rated; wall {sum(r['wall_s'] for r in results):.0f} s of runs")
    tmp.cleanup()
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Throughput of a fixed small study at 1 and 2 Dask workers, and Dask's overhead per case.

    .venv/bin/python python/benches/bench_scaling.py [--cases-length 30] [--repeats 2]

Prints, for a serial run (this process, no Dask) and for LocalClusters of 1 and 2 worker
processes (started and warmed up before the clock starts): wall time, cases per minute,
simulated seconds per wall second, the scaling efficiency (throughput at 2 workers over twice
that at 1) and the overhead per case, (wall at 1 worker - serial wall) / cases, in ms. Each
configuration runs ``--repeats`` times; the best and the spread are printed. Nothing asserts:
timings on a shared machine are noisy.
"""

from __future__ import annotations

import argparse
import os
import pathlib
import tempfile
import time

import pyarrow.parquet as pq

from drivetrain.engine import run_study
from drivetrain.study import parse_study

TABLE = """
name = "bench"
[wind]
speeds = [6.0, 8.0]
bin_width = 2.0
turbulence_class = "A"
wind_class = "III"
seeds = {seeds}
[time]
length = {length}
transient = 2.0
[system]
name = "drivetrain"
[variants]
k_s = [1.1e9, 0.55e9]
[output]
channels = ["gearbox.M", "rotor.Q1", "generator.Q2", "gearbox.omega_rotor"]
[fatigue]
channels = ["gearbox.M", "rotor.Q1", "generator.Q2"]
[ldd]
channel = "gearbox.M"
speed = "gearbox.omega_rotor"
speed_factor = "gearbox.i_p"
min = 0.0
max = 150e3
width = 5e3
"""


def _once(study, **kw) -> tuple[float, float, float]:
    """(wall s of the run, sum of the cases' wall s, sum of the cases' CPU s)."""
    with tempfile.TemporaryDirectory() as out:
        t0 = time.perf_counter()
        s = run_study(study, out, progress=False, **kw)
        wall = time.perf_counter() - t0
        rows = pq.read_table(pathlib.Path(out) / "results.parquet").to_pandas()
    assert s.failed == 0 and s.ran == s.total, s
    return wall, float(rows["wall_s"].sum()), float(rows["cpu_s"].sum())


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--cases-length", type=float, default=30.0, help="analysed s per case")
    p.add_argument("--seeds", type=int, default=4, help="seeds per bin (cases = 4 x seeds)")
    p.add_argument("--repeats", type=int, default=2)
    args = p.parse_args()
    from distributed import Client, LocalCluster

    study = parse_study(TABLE.format(length=args.cases_length, seeds=args.seeds))
    n = len(study.cases())
    simulated = n * (study.length + study.transient)
    print(f"study: {n} cases of {study.length + study.transient:g} s simulated each")
    print(f"load average before: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    results = {}
    _once(parse_study(TABLE.format(length=1.0, seeds=1)), engine="serial")  # imports, unpack
    results["serial"] = [_once(study, engine="serial") for _ in range(args.repeats)]
    for workers in (1, 2):
        with (
            LocalCluster(
                n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0"
            ) as cluster,
            Client(cluster) as client,
        ):
            warm = parse_study(TABLE.format(length=1.0, seeds=workers))
            _once(warm, client=client)  # every worker imports and unpacks the FMUs once
            results[workers] = [_once(study, client=client) for _ in range(args.repeats)]
    print(
        f"{'engine':>10} {'wall s':>8} {'spread':>7} {'cases/min':>10} {'sim s/wall s':>13}"
        f" {'case wall s':>12} {'case CPU s':>11}"
    )
    best = {k: min(v) for k, v in results.items()}
    for key, runs in results.items():
        walls = [r[0] for r in runs]
        spread = (max(walls) - best[key][0]) / best[key][0]
        label = key if key == "serial" else f"{key} worker" + ("s" if key > 1 else "")
        wall, case_wall, case_cpu = best[key]
        print(
            f"{label:>10} {wall:8.2f} {100 * spread:6.1f}% {60 * n / wall:10.1f} "
            f"{simulated / wall:13.1f} {case_wall / n:12.3f} {case_cpu / n:11.3f}"
        )
    eff = best[1][0] / (2 * best[2][0])
    print(f"scaling efficiency 1 -> 2 workers (wall): {100 * eff:.1f} %")
    print(f"simulated s per CPU s in a case: {simulated / best['serial'][2]:.1f}")
    for w in (1, 2):
        wall, case_wall, _ = best[w]
        print(
            f"Dask overhead per case at {w} worker(s), wall outside the cases: "
            f"{1e3 * (w * wall - case_wall) / n:.0f} ms"
        )
    wall, case_wall, _ = best["serial"]
    outside = 1e3 * (wall - case_wall) / n
    print(f"serial run, wall outside the cases (writes): {outside:.0f} ms per case")
    print(f"load average after: {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()

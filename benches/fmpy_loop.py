"""µs per step of an fmpy FMU2Slave loop over Gearbox.fmu (full model, h = 1 ms):
setReal(Q1, Q2) + doStep + getReal(7 outputs), and doStep alone. Prints figures only.

    .venv/bin/python benches/fmpy_loop.py        (after cargo run --release -p fmu-build)
"""

import pathlib
import shutil
import sys
import tempfile
import time

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = pathlib.Path(__file__).resolve().parents[1]
FMU = ROOT / "target" / "fmu" / "Gearbox.fmu"
OUTPUTS = ["delta", "delta_sync", "delta_vib", "M", "alpha_sun", "omega_rotor", "omega_gen"]
H = 1e-3
N = 20_000


def best_of(rounds, fn):
    best = float("inf")
    for _ in range(rounds):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main():
    if not FMU.is_file():
        sys.exit(f"{FMU} is missing: run `cargo run --release -p fmu-build` first")
    md = read_model_description(str(FMU))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    d = tempfile.mkdtemp()
    try:
        extract(str(FMU), d)
        fmu = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier="Gearbox", instanceName="bench")
        fmu.instantiate()
        fmu.setupExperiment(startTime=0.0)
        fmu.setInteger([vr["model"]], [2])
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        q = [vr["Q1"], vr["Q2"]]
        out = [vr[n] for n in OUTPUTS]
        state = {"t": 0.0}

        def full_loop():
            t = state["t"]
            for k in range(N):
                fmu.setReal(q, [768.7e3 + k % 7, 7957.7])
                fmu.doStep(t, H)
                t += H
                fmu.getReal(out)
            state["t"] = t

        def step_only():
            t = state["t"]
            for _ in range(N):
                fmu.doStep(t, H)
                t += H
            state["t"] = t

        # the same doStep through the raw ctypes function, without fmpy's wrapper
        raw = fmu._functions["fmi2DoStep"]
        c = fmu.component

        def raw_step():
            t = state["t"]
            for _ in range(N):
                raw(c, t, H, 1)
                t += H
            state["t"] = t

        full_loop()  # warm-up
        a = best_of(5, full_loop) / N * 1e6
        b = best_of(5, step_only) / N * 1e6
        r = best_of(5, raw_step) / N * 1e6
        print(f"fmpy FMU2Slave, Gearbox.fmu full model, h = {H * 1e3:g} ms, best of 5 x {N} steps")
        print(f"  setReal(Q1, Q2) + doStep + getReal(7 outputs): {a:8.2f} us/step")
        print(f"  doStep alone (fmpy wrapper):                   {b:8.2f} us/step")
        print(f"  doStep alone (raw ctypes call):                {r:8.2f} us/step")
        fmu.terminate()
        fmu.freeInstance()
    finally:
        shutil.rmtree(d, ignore_errors=True)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""The closed loop's figures in docs/controller.md and docs/cosimulation.md, through libcosim:

- ``docs/figures/turbulent_16B.png``: 10 minutes above rated in a turbulent wind (IEC 61400-1
  class B, 16 m/s mean, Kaimal, pyconturb seed 1): wind, speeds, pitch, Q1, M, Q2, P_el, δ;
- ``docs/figures/operating_curve.png``: the system's steady rotor speed, pitch and electrical
  power against wind speed, beside ROSCO's own steady operating points from its toolbox
  (``controller/rosco_operating_points.csv``, written by ``controller/tune.py``).

    cargo run --release -p fmu-build
    .venv/bin/python examples/controller_figures.py [--stop-time 600] [--out docs/figures]

Each steady point is a run at constant wind from the toolbox's operating point, long enough
for the slowest loop to settle (``--settle``, 120 s), read as the mean of its last 10 s.
"""

from __future__ import annotations

import argparse
import pathlib
import sys

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import cosim_common as cc  # noqa: E402
import wind as wind_mod  # noqa: E402

REPO = HERE.parent
OP_FILE = REPO / "controller" / "rosco_operating_points.csv"
RATED_POWER = 1.5e6  # W
ROTOR_RADIUS = 38.5  # m


def rosco_operating_points() -> dict[str, np.ndarray]:
    """The toolbox's schedule: v, omega_rotor, pitch, tsr, power, cp (arrays)."""
    a = np.genfromtxt(OP_FILE, delimiter=",", names=True, skip_header=2)
    return {n: np.asarray(a[n], dtype=float) for n in a.dtype.names}


def start_values(v0: float) -> dict[str, float]:
    """Rotor speed and pitch of ROSCO's operating point at wind speed v0: a start on the
    operating curve (above rated, a start at fine pitch would stall the blade)."""
    op = rosco_operating_points()
    return {
        "gearbox.omega_rotor_start": float(np.interp(v0, op["v"], op["omega_rotor"])),
        "controller.pitch": float(np.interp(v0, op["v"], op["pitch"])),
    }


def steady_point(v: float, settle: float) -> dict[str, float]:
    """The closed loop at constant wind v: means over the last 10 s of a run of ``settle`` s."""
    r = cc.run_libcosim(wind_mod.Constant(v), settle, start_values(v))
    last = r["time"] > settle - 10.0
    return {
        "v": v,
        "omega_rotor": float(r["gearbox.omega_rotor"][last].mean()),
        "pitch": float(r["controller.pitch_demand"][last].mean()),
        "power": float(r["generator.P_el"][last].mean()),
        "tsr": float(r["rotor.tsr"][last].mean()),
        "drift": float(np.ptp(r["gearbox.omega_rotor"][last])),
    }


def operating_curve(winds, settle: float, out: pathlib.Path) -> list[dict]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    points = [steady_point(v, settle) for v in winds]
    op = rosco_operating_points()
    fig, ax = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
    v = [p["v"] for p in points]
    ax[0].plot(op["v"], op["omega_rotor"], "-", color="tab:gray", label="ROSCO toolbox")
    ax[0].plot(v, [p["omega_rotor"] for p in points], "o", label="Drivetrain (libcosim)")
    ax[0].set_ylabel("rotor speed [rad/s]")
    ax[1].plot(op["v"], np.degrees(op["pitch"]), "-", color="tab:gray")
    ax[1].plot(v, [np.degrees(p["pitch"]) for p in points], "o")
    ax[1].set_ylabel("pitch [deg]")
    ax[2].plot(op["v"], op["power"] / 1e6, "-", color="tab:gray")
    ax[2].plot(v, [p["power"] / 1e6 for p in points], "o")
    ax[2].set_ylabel("P_el [MW]")
    ax[2].set_xlabel("wind speed [m/s]")
    ax[0].legend(loc="lower right")
    for a in ax:
        a.grid(True, alpha=0.3)
    fig.suptitle("Steady operating curve: the co-simulated system against ROSCO's schedule")
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=90)
    plt.close(fig)
    return points


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", type=pathlib.Path, default=REPO / "docs" / "figures")
    ap.add_argument("--stop-time", type=float, default=600.0, help="turbulent run length in s")
    ap.add_argument("--settle", type=float, default=120.0, help="length of each steady run in s")
    ap.add_argument("--only", choices=["turbulent", "curve"], help="make one figure only")
    ap.add_argument("--turbulence-class", default="B", choices=["A", "B", "C"])
    args = ap.parse_args(argv)
    cc.require_system_files()
    if args.only in (None, "turbulent"):
        cls = args.turbulence_class
        w = wind_mod.Turbulent(16.0, cls, 1)
        r = cc.run_libcosim(w, args.stop_time, start_values(w(0.0)), progress=True)
        png = cc.plot(r, w, args.out / f"turbulent_16{cls}.png", "Drivetrain under ROSCO in libcosim")
        m = r["time"] > 30.0
        wg = r["gearbox.omega_gen"][m] / (1800 * np.pi / 30)
        print(f"{png}: omega_gen {wg.min():.4f}..{wg.max():.4f} of rated, mean P_el "
              f"{r['generator.P_el'][m].mean() / 1e6:.4f} MW, pitch "
              f"{np.degrees(r['controller.pitch_demand'][m]).min():.2f}.."
              f"{np.degrees(r['controller.pitch_demand'][m]).max():.2f} deg")
    if args.only in (None, "curve"):
        winds = [4.0, 6.0, 8.0, 10.0, 11.0, 12.0, 14.0, 16.0, 18.0, 20.0, 22.0, 24.0]
        points = operating_curve(winds, args.settle, args.out / "operating_curve.png")
        op = rosco_operating_points()
        print("| v [m/s] | omega_rotor [rad/s] | ROSCO | pitch [deg] | ROSCO | P_el [MW] | ROSCO |")
        print("|---|---|---|---|---|---|---|")
        for p in points:
            print(f"| {p['v']:g} | {p['omega_rotor']:.4f} | "
                  f"{np.interp(p['v'], op['v'], op['omega_rotor']):.4f} | "
                  f"{np.degrees(p['pitch']):.2f} | {np.degrees(np.interp(p['v'], op['v'], op['pitch'])):.2f} | "
                  f"{p['power'] / 1e6:.4f} | {np.interp(p['v'], op['v'], op['power']) / 1e6:.4f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())

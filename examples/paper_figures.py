"""Regenerate the paper's figures 4, 6, 7, 8 and 9 through Gearbox.fmu (fmpy + matplotlib).

    .venv/bin/python examples/paper_figures.py                # full horizons, PNGs in docs/figures/
    .venv/bin/python examples/paper_figures.py --stop-time 0.5 --out /tmp/figs   # a quick check

Every curve comes from the FMU as an importer sees it; docs/figures.md sets each figure beside what
the paper states.
"""

import argparse
import math
import os
import shutil
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from fmpy import extract, read_model_description  # noqa: E402
from fmpy.fmi2 import FMU2Slave  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FMU = os.path.join(ROOT, "target", "fmu", "Gearbox.fmu")

# Rated operation: 1.5 MW at 1800 rpm on the generator shaft.
Q2_RATED = 1.5e6 / (1800 * 2 * math.pi / 60)
K_S1 = 1.1e9


class Gearbox:
    """A Gearbox.fmu instance driven step by step."""

    def __init__(self, unzipped, md, **params):
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.types = {v.name: v.type for v in md.modelVariables}
        self.fmu = FMU2Slave(
            guid=md.guid,
            unzipDirectory=unzipped,
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName="gearbox",
        )
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=0.0)
        self.set(**params)
        self.fmu.enterInitializationMode()

    def set(self, **values):
        for name, value in values.items():
            kind = self.types[name]
            if kind == "Real":
                self.fmu.setReal([self.vr[name]], [float(value)])
            elif kind == "Integer":
                self.fmu.setInteger([self.vr[name]], [int(value)])
            else:
                self.fmu.setBoolean([self.vr[name]], [bool(value)])

    def get(self, *names):
        return self.fmu.getReal([self.vr[n] for n in names])

    def start(self):
        self.fmu.exitInitializationMode()

    def run(self, stop_time, h, outputs):
        n = int(round(stop_time / h))
        vrs = [self.vr[o] for o in outputs]
        data = np.empty((n + 1, len(outputs) + 1))
        data[0] = [0.0, *self.fmu.getReal(vrs)]
        t = 0.0
        for i in range(1, n + 1):
            self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            t = i * h
            data[i] = [t, *self.fmu.getReal(vrs)]
        return data

    def close(self, terminate=True):
        if terminate:
            self.fmu.terminate()
        self.fmu.freeInstance()


def fig_delta(unzipped, md, stop, out):
    """Figs. 4 and 6: delta and its parts under rated load applied at t = 0 (two-mass model)."""
    g = Gearbox(unzipped, md, model=1)
    (n,) = g.get("N")
    g.start()
    g.set(Q1=n * Q2_RATED, Q2=Q2_RATED)
    d = g.run(stop, 1e-4, ["delta", "delta_sync", "delta_vib"])
    g.close()
    fig, (a, b) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    a.plot(d[:, 0], d[:, 1] * 1e3, lw=0.8)
    a.set_ylabel("δ [mrad]")
    a.set_title("Fig. 4: dynamic transmission error δ = θ_gen − N θ_rotor (two-mass, rated load at t = 0)")
    b.plot(d[:, 0], d[:, 2] * 1e3, label="δ_sync (quasi-static)")
    b.plot(d[:, 0], d[:, 3] * 1e3, lw=0.8, label="δ_vib (free vibration)")
    b.set_xlabel("t [s]")
    b.set_ylabel("[mrad]")
    b.set_title("Fig. 6: δ = δ_sync + δ_vib")
    b.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig4_6_delta.png"), dpi=110)
    plt.close(fig)


def fig_torque(unzipped, md, stop, out):
    """Fig. 7: sun-shaft torque M for k_s1, k_s1/5 and 5 k_s1 (full model, light damping)."""
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for label, k_s in [("k_s1 = 1.1e9 N·m/rad", K_S1), ("k_s1/5", K_S1 / 5), ("5 k_s1", 5 * K_S1)]:
        g = Gearbox(unzipped, md, model=2, k_s=k_s, beta=2e-4)
        n, i_p = g.get("N", "i_p")
        g.start()
        g.set(Q1=n * Q2_RATED, Q2=Q2_RATED)
        d = g.run(stop, 1e-3, ["M"])
        g.close()
        ax.plot(d[:, 0], d[:, 1] / 1e3, lw=0.8, label=label)
    ax.axhline(n * Q2_RATED / i_p / 1e3, color="k", ls="--", lw=0.8, label="Q1/i_p")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("M [kN·m]")
    ax.set_title("Fig. 7: sun-shaft torque, rated load at t = 0 (full model, β = 2e-4 s)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig7_sun_torque.png"), dpi=110)
    plt.close(fig)


def fig_frequencies(unzipped, md, points, out):
    """Fig. 8: natural frequencies of the full model against k_s."""
    ks = np.logspace(5, 11, points)
    names = [f"f[{i}]" for i in range(2, 9)]
    f = []
    for k in ks:
        g = Gearbox(unzipped, md, model=2, k_s=k)
        f.append(g.get(*names))
        g.close(terminate=False)  # still in initialization mode, where fmi2Terminate is not allowed
    f = np.array(f)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for i in range(f.shape[1]):
        ax.loglog(ks, f[:, i], label=names[i])
    ax.axvline(K_S1, color="k", ls="--", lw=0.8)
    ax.set_xlabel("k_s [N·m/rad]")
    ax.set_ylabel("natural frequency [Hz]")
    ax.set_title("Fig. 8: natural frequencies of the full model against the sun-shaft stiffness")
    ax.legend(ncol=2, fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig8_frequencies.png"), dpi=110)
    plt.close(fig)


def fig_acceleration(unzipped, md, stop, out):
    """Fig. 9: sun-gear acceleration and its amplitude spectrum (full model, rated load at t = 0)."""
    h = 5e-5
    g = Gearbox(unzipped, md, model=2, beta=2e-6)
    freqs = g.get(*[f"f[{i}]" for i in range(2, 9)])
    (n,) = g.get("N")
    g.start()
    g.set(Q1=n * Q2_RATED, Q2=Q2_RATED)
    d = g.run(stop, h, ["alpha_sun"])
    g.close()
    a = d[1:, 1]
    spectrum = np.abs(np.fft.rfft(a * np.hanning(len(a)))) * 2 / len(a)
    f = np.fft.rfftfreq(len(a), h)
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6))
    top.plot(d[:, 0], d[:, 1], lw=0.5)
    top.set_xlabel("t [s]")
    top.set_ylabel("α_sun [rad/s²]")
    top.set_title("Fig. 9: sun-gear acceleration, rated load at t = 0 (full model, β = 2e-6 s)")
    bottom.semilogy(f[1:], spectrum[1:], lw=0.6)
    for fn in freqs:
        bottom.axvline(fn, color="r", ls=":", lw=0.8)
    bottom.set_xlabel("frequency [Hz]  (red: natural frequencies f[2..8])")
    bottom.set_ylabel("amplitude [rad/s²]")
    bottom.set_xlim(0, 6000)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig9_sun_acceleration.png"), dpi=110)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--fmu", default=FMU)
    parser.add_argument("--out", default=os.path.join(ROOT, "docs", "figures"))
    parser.add_argument("--stop-time", type=float, default=None, help="shorten every horizon to this [s]")
    args = parser.parse_args()
    if not os.path.exists(args.fmu):
        raise SystemExit(f"{args.fmu} not found: build it with `cargo run --release -p fmu-build`")
    os.makedirs(args.out, exist_ok=True)
    md = read_model_description(args.fmu)
    unzipped = extract(args.fmu, unzipdir=tempfile.mkdtemp())
    try:
        short = args.stop_time
        fig_delta(unzipped, md, short or 0.5, args.out)
        fig_torque(unzipped, md, short or 10.0, args.out)
        fig_frequencies(unzipped, md, 12 if short else 61, args.out)
        fig_acceleration(unzipped, md, short or 10.0, args.out)
    finally:
        shutil.rmtree(unzipped, ignore_errors=True)
    print(f"figures written to {args.out}")


if __name__ == "__main__":
    main()

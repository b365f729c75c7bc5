"""Study-level results: lifetime-weighted DELs and LDD per variant, tables and plots.

Weights: the IEC 61400-1 Rayleigh probability of each wind bin for the study's wind class
(:func:`drivetrain.fatigue.rayleigh_bin_probabilities`), not renormalised, so the lifetime
figures cover exactly the time the bins cover (``coverage``, printed and stored); time below
the first and above the last bin adds nothing. Cases that failed are left out and counted.
"""

from __future__ import annotations

import pathlib

import numpy as np
import pandas as pd
import pyarrow.parquet as pq

from . import fatigue
from .results import ResultStore
from .study import Study, parse_study


def load(results_dir) -> tuple[Study, pd.DataFrame]:
    """The study table and the result rows of a results folder."""
    root = pathlib.Path(results_dir)
    table = root / "study.toml"
    if not table.is_file():
        raise FileNotFoundError(f"{table} missing: is {root} the results folder of a study?")
    study = parse_study(table.read_text(), origin=str(table))
    store = ResultStore(root)
    path = root / "results.parquet"
    if not path.is_file():
        path = store.write_study_table([c.case_id for c in study.cases()])
    return study, pq.read_table(path).to_pandas()


def lifetime(study: Study, df: pd.DataFrame) -> tuple[pd.DataFrame, dict[str, dict]]:
    """Lifetime DELs per variant and channel/slope (a DataFrame), and the lifetime LDD per
    variant (``{variant: {"time_h": array, "revs": array, "coverage": float}}``)."""
    speeds = list(study.wind.speeds)
    p = fatigue.rayleigh_bin_probabilities(speeds, study.wind.bin_width, study.v_ave)
    life_s = study.lifetime_years * fatigue.SECONDS_PER_YEAR
    ok = df[df["status"] == "ok"] if len(df) else df
    rows, ldds = [], {}
    for label, _params in study.variants:
        mine = ok[ok["variant"] == label] if len(ok) else ok
        row = {"variant": label, "cases_ok": len(mine), "coverage": float(np.sum(p))}
        per_bin = [mine[mine["wind_speed"] == v] for v in speeds]
        for c in study.fatigue_channels:
            s = c.rpartition(".")[2]
            for m in study.wohler_slopes:
                col = f"del_{s}_m{m:g}"
                row[f"lifetime_{col}"] = (
                    fatigue.lifetime_del(
                        p,
                        [b[col].to_numpy() for b in per_bin],
                        study.length,
                        life_s,
                        m,
                        study.n_ref,
                    )
                    if len(mine)
                    else np.nan
                )
        rows.append(row)
        if len(mine):
            t = fatigue.lifetime_ldd(
                p, [list(b["ldd_time_s"]) for b in per_bin], study.length, life_s
            )
            r = fatigue.lifetime_ldd(
                p, [list(b["ldd_revs"]) for b in per_bin], study.length, life_s
            )
            ldds[label] = {"time_h": t / 3600.0, "revs": r, "coverage": float(np.sum(p))}
    return pd.DataFrame(rows), ldds


def del_table(study: Study, df: pd.DataFrame, channel: str = "M") -> pd.DataFrame:
    """Seed-mean DEL of a channel per wind bin (rows) and variant × slope (columns)."""
    ok = df[df["status"] == "ok"]
    cols = [f"del_{channel}_m{m:g}" for m in study.wohler_slopes]
    return ok.groupby(["variant", "wind_speed"])[cols].mean()


def plots(study: Study, df: pd.DataFrame, ldds: dict, out_dir) -> list[pathlib.Path]:
    """``del_M_vs_wind.png`` and ``ldd_M_lifetime.png`` in ``out_dir``; one line per variant."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    ok = df[df["status"] == "ok"]
    ch = study.ldd["channel"].rpartition(".")[2]
    slopes = list(study.wohler_slopes)
    fig, axes = plt.subplots(1, len(slopes), figsize=(3.2 * len(slopes), 3.4), squeeze=False)
    for ax, m in zip(axes[0], slopes, strict=True):
        col = f"del_{ch}_m{m:g}"
        for label, _ in study.variants:
            mine = ok[ok["variant"] == label]
            mean = mine.groupby("wind_speed")[col].mean()
            line = ax.plot(mean.index, mean.to_numpy() / 1e3, "o-", label=label)[0]
            ax.plot(mine["wind_speed"], mine[col] / 1e3, ".", color=line.get_color(), alpha=0.5)
        ax.set_title(f"m = {m:g}")
        ax.set_xlabel("mean wind speed [m/s]")
        ax.grid(True, alpha=0.3)
    axes[0][0].set_ylabel(f"DEL of {ch} at N_ref = {study.n_ref:g} [kN.m]")
    axes[0][-1].legend(fontsize="small")
    fig.suptitle(f"{study.name}: {study.length:g} s DEL of {ch} per case (dots) and seed mean")
    fig.tight_layout()
    p1 = out_dir / f"del_{ch}_vs_wind.png"
    fig.savefig(p1, dpi=90)
    plt.close(fig)

    edges = fatigue.ldd_edges(study.ldd["min"], study.ldd["max"], study.ldd["width"])
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    for label, ldd in ldds.items():
        # cumulative from the top: time / revolutions at or above each torque, the rating form
        for a, key in zip(ax, ("time_h", "revs"), strict=True):
            inner = ldd[key][1:-1]
            over = ldd[key][-1]
            cum = np.cumsum(inner[::-1])[::-1] + over
            a.step(edges[:-1] / 1e3, cum, where="post", label=label)
    ax[0].set_ylabel("hours at or above torque [h]")
    ax[1].set_ylabel("revolutions at or above torque [1]")
    for a in ax:
        a.set_yscale("log")
        a.set_xlabel(f"{ch} [kN.m]")
        a.grid(True, alpha=0.3, which="both")
        a.legend(fontsize="small")
    cov = next(iter(ldds.values()))["coverage"] if ldds else float("nan")
    fig.suptitle(
        f"{study.name}: lifetime LDD of {ch} ({study.lifetime_years:g} years, wind class "
        f"{study.wind.wind_class}, bins cover {100 * cov:.0f} % of the time)"
    )
    fig.tight_layout()
    p2 = out_dir / f"ldd_{ch}_lifetime.png"
    fig.savefig(p2, dpi=90)
    plt.close(fig)
    if len(study.variants) < 2:
        return [p1, p2]
    return [p1, p2, _variant_effect(study, ok, ldds, ch, edges, out_dir, plt)]


def _variant_effect(study, ok, ldds, ch, edges, out_dir, plt) -> pathlib.Path:
    """Each variant against the first: seed-mean DEL ratio per bin and slope, and the
    difference of the lifetime LDD (hours per torque bin)."""
    ref_label = study.variants[0][0]
    ref = ok[ok["variant"] == ref_label].groupby("wind_speed")
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    styles = ["-", "--", ":", "-."]
    for k, (label, _) in enumerate(study.variants[1:]):
        mine = ok[ok["variant"] == label].groupby("wind_speed")
        for m in study.wohler_slopes:
            col = f"del_{ch}_m{m:g}"
            ratio = mine[col].mean() / ref[col].mean()
            ax[0].plot(
                ratio.index,
                100 * (ratio - 1),
                styles[k % 4],
                marker="o",
                label=f"{label}, m = {m:g}",
            )
        if label in ldds and ref_label in ldds:
            diff = ldds[label]["time_h"][1:-1] - ldds[ref_label]["time_h"][1:-1]
            ax[1].step(edges[:-1] / 1e3, diff, where="post", label=label)
    ax[0].set_xlabel("mean wind speed [m/s]")
    ax[0].set_ylabel(f"DEL of {ch}: change against {ref_label} [%]")
    ax[1].set_xlabel(f"{ch} [kN.m]")
    ax[1].set_ylabel(f"lifetime hours per bin: minus {ref_label} [h]")
    for a in ax:
        a.grid(True, alpha=0.3)
        a.legend(fontsize="x-small")
    fig.suptitle(f"{study.name}: effect of the variants on the DEL and the lifetime LDD of {ch}")
    fig.tight_layout()
    path = out_dir / f"variants_{ch}.png"
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def report(results_dir, out_dir=None) -> str:
    """Write the lifetime tables (CSV) and plots; return a text summary."""
    study, df = load(results_dir)
    out_dir = pathlib.Path(out_dir or pathlib.Path(results_dir) / "report")
    out_dir.mkdir(parents=True, exist_ok=True)
    life, ldds = lifetime(study, df)
    life.to_csv(out_dir / "lifetime_del.csv", index=False)
    edges = fatigue.ldd_edges(study.ldd["min"], study.ldd["max"], study.ldd["width"])
    lower = np.concatenate([[-np.inf], edges])
    upper = np.concatenate([edges, [np.inf]])
    ldd_rows = []
    for label, ldd in ldds.items():
        for lo, hi, th, rv in zip(lower, upper, ldd["time_h"], ldd["revs"], strict=True):
            ldd_rows.append({"variant": label, "lower": lo, "upper": hi, "time_h": th, "revs": rv})
    pd.DataFrame(ldd_rows).to_csv(out_dir / "ldd_lifetime.csv", index=False)
    figs = plots(study, df, ldds, out_dir) if ldds else []
    n_failed = int((df["status"] != "ok").sum()) if len(df) else 0
    lines = [
        f"study {study.name}: {len(df)} of {len(study.cases())} cases in {results_dir}, "
        f"{n_failed} failed",
    ]
    ch = study.ldd["channel"].rpartition(".")[2]
    if len(df) and (df["status"] == "ok").any():
        lines.append(f"seed-mean DEL of {ch} [kN.m] per wind bin:")
        lines.append((del_table(study, df, ch) / 1e3).round(2).to_string())
    lines.append("lifetime DEL [unit of the channel]:")
    lines.append(life.to_string(index=False))
    for f in figs:
        lines.append(f"figure: {f}")
    lines.append(f"tables: {out_dir / 'lifetime_del.csv'}, {out_dir / 'ldd_lifetime.csv'}")
    ok = df[df["status"] == "ok"] if len(df) else df
    for label, _ in study.variants:
        for v in study.wind.speeds:
            n = int(((ok["variant"] == label) & (ok["wind_speed"] == v)).sum()) if len(ok) else 0
            if n < study.wind.seeds:
                lines.append(
                    f"incomplete: {label} at {v:g} m/s has {n} of {study.wind.seeds} seeds; "
                    "its lifetime figures average the seeds it has (none: the bin adds nothing)"
                )
    if n_failed:
        for _, r in df[df["status"] != "ok"].iterrows():
            lines.append(f"failed {r['name']} ({r['case_id']}): {r['error']}")
    return "\n".join(lines)

"""Fatigue and load-duration post-processing of one case and of a whole study.

Definitions (units follow the signal: N.m for torques):

- **Rainflow counting** after ASTM E1049-85 §5.4.4, by the ``rainflow`` package: every closed
  cycle counts 1, every range left in the residue counts 1/2.
- **Damage-equivalent load** of Wöhler slope m at N_ref cycles:
  ``DEL = (sum_i n_i S_i^m / N_ref)^(1/m)``, the range of the constant-amplitude load that
  does in N_ref cycles the Miner damage the counted cycles (ranges S_i, counts n_i) do.
- **Load-duration distribution** (LDD): for torque bins, the time the signal spends in each bin
  (each sample stands for one communication step dt) and the revolutions the shaft turns while
  in it, ``sum |omega| dt / (2 pi)`` — the form gear rating (ISO 6336-6) uses.
- **Lifetime weighting** over the IEC 61400-1 Rayleigh distribution of hub-height mean wind
  speed: a wind bin with probability p_b contributes p_b T_life / T_case times the seed-mean of
  its cases' damage sums (DEL) or durations (LDD).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import rainflow

SECONDS_PER_YEAR = 365.25 * 24 * 3600.0
"""Seconds in a Julian year (s)."""

IEC_V_AVE = {"I": 10.0, "II": 8.5, "III": 7.5}
"""IEC 61400-1 annual mean wind speed at hub height per wind class, V_ave = 0.2 V_ref (m/s)."""

IEC_I_REF = {"A+": 0.18, "A": 0.16, "B": 0.14, "C": 0.12}
"""IEC 61400-1 ed. 4 reference turbulence intensity at 15 m/s per turbulence class (1)."""


def rainflow_cycles(signal: Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
    """Rainflow ranges S_i and counts n_i (1 full, 0.5 half cycle) of a signal (ASTM E1049-85)."""
    ranges, counts = [], []
    for rng, _mean, count, _i0, _i1 in rainflow.extract_cycles(np.asarray(signal, dtype=float)):
        ranges.append(rng)
        counts.append(count)
    return np.asarray(ranges, dtype=float), np.asarray(counts, dtype=float)


def damage_sum(ranges: np.ndarray, counts: np.ndarray, m: float) -> float:
    """Miner sum without the S-N constant, sum_i n_i S_i^m (unit of the signal to the m)."""
    if len(ranges) == 0:
        return 0.0
    return float(np.sum(counts * np.power(ranges, m)))


def damage_equivalent_load(ranges: np.ndarray, counts: np.ndarray, m: float, n_ref: float) -> float:
    """DEL = (sum_i n_i S_i^m / N_ref)^(1/m): equivalent constant range over N_ref cycles."""
    return (damage_sum(ranges, counts, m) / n_ref) ** (1.0 / m)


def dels(signal: Sequence[float], slopes: Sequence[float], n_ref: float) -> dict[float, float]:
    """The DEL of a signal for each Wöhler slope m, {m: DEL} (unit of the signal)."""
    ranges, counts = rainflow_cycles(signal)
    return {m: damage_equivalent_load(ranges, counts, m, n_ref) for m in slopes}


def ldd_edges(lower: float, upper: float, width: float) -> np.ndarray:
    """Bin edges lower, lower + width, ..., upper of a load-duration distribution."""
    n = int(round((upper - lower) / width))
    return lower + width * np.arange(n + 1)


def load_duration(
    load: np.ndarray, speed: np.ndarray | float, dt: float, edges: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Time (s) and revolutions (1) per load bin; a sample stands for one step dt.

    Returns arrays of ``len(edges) + 1`` entries: below ``edges[0]``, the ``len(edges) - 1``
    bins ``[edges[j], edges[j+1])``, and at or above ``edges[-1]``, so that the times sum to the
    duration ``len(load) * dt`` and the revolutions to ``sum |speed| dt / (2 pi)``.
    ``speed`` (rad/s) is the speed of the shaft whose revolutions are counted.
    """
    load = np.asarray(load, dtype=float)
    speed = np.broadcast_to(np.asarray(speed, dtype=float), load.shape)
    index = np.searchsorted(edges, load, side="right")  # 0: below, len(edges): at or above top
    n_bins = len(edges) + 1
    time_s = np.bincount(index, minlength=n_bins).astype(float) * dt
    revs = np.bincount(index, weights=np.abs(speed) * dt / (2.0 * math.pi), minlength=n_bins)
    return time_s, revs


def statistics(x: np.ndarray) -> dict[str, float]:
    """Mean, standard deviation (population), minimum, maximum and largest magnitude."""
    x = np.asarray(x, dtype=float)
    return {
        "mean": float(np.mean(x)),
        "std": float(np.std(x)),
        "min": float(np.min(x)),
        "max": float(np.max(x)),
        "absmax": float(np.max(np.abs(x))),
    }


def rayleigh_cdf(v: np.ndarray | float, v_ave: float) -> np.ndarray:
    """IEC 61400-1 Rayleigh distribution of the 10-min mean wind speed at hub height,
    P(V < v) = 1 - exp(-pi/4 (v/V_ave)^2)."""
    v = np.maximum(np.asarray(v, dtype=float), 0.0)
    return 1.0 - np.exp(-math.pi / 4.0 * (v / v_ave) ** 2)


def rayleigh_bin_probabilities(
    speeds: Sequence[float], bin_width: float, v_ave: float
) -> np.ndarray:
    """Probability of each wind bin [v - width/2, v + width/2) under the Rayleigh distribution."""
    v = np.asarray(speeds, dtype=float)
    return rayleigh_cdf(v + bin_width / 2, v_ave) - rayleigh_cdf(v - bin_width / 2, v_ave)


def lifetime_del(
    bin_probability: Sequence[float],
    bin_case_dels: Sequence[Sequence[float]],
    case_length_s: float,
    lifetime_s: float,
    m: float,
    n_ref: float,
) -> float:
    """Lifetime DEL over wind bins: (sum_b p_b T_life/T_case mean_s(DEL_bs^m N_ref) / N_ref)^(1/m).

    ``bin_case_dels[b]`` are the DELs (at ``n_ref``) of the seeds of bin b, each over a case of
    ``case_length_s`` analysed seconds.
    """
    total = 0.0
    for p, case_dels in zip(bin_probability, bin_case_dels, strict=True):
        d = np.asarray(case_dels, dtype=float)
        if len(d) == 0:
            continue
        total += p * lifetime_s / case_length_s * float(np.mean(d**m))
    return total ** (1.0 / m)


def lifetime_ldd(
    bin_probability: Sequence[float],
    bin_case_ldds: Sequence[Sequence[np.ndarray]],
    case_length_s: float,
    lifetime_s: float,
) -> np.ndarray:
    """Lifetime time or revolutions per load bin: sum_b p_b T_life/T_case mean_s(LDD_bs)."""
    total = None
    for p, ldds in zip(bin_probability, bin_case_ldds, strict=True):
        if len(ldds) == 0:
            continue
        mean = np.mean(np.asarray(ldds, dtype=float), axis=0)
        term = p * lifetime_s / case_length_s * mean
        total = term if total is None else total + term
    if total is None:
        raise ValueError("lifetime_ldd: no case in any wind bin")
    return total

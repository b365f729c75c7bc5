"""Turbulent hub-height wind of a case: pyconturb, IEC 61400-1 normal turbulence, Kaimal spectrum.

One point at hub height, longitudinal component only (the rotor model takes one hub wind speed):
``pyconturb.gen_turb`` with the IEC Kaimal spectrum (``kaimal_spectrum``, length scale from the
hub height), the IEC normal turbulence model standard deviation
``sigma_1 = I_ref (0.75 V_hub + 5.6)`` (``iec_sig``) and a constant mean ``V_hub``
(``power_profile`` evaluated at its own reference height). The series is periodic over its
length (an inverse FFT), so it is sampled with wrap-around.

Deterministic per seed: pyconturb draws its phases from numpy's global generator after
``np.random.seed(seed)``; a process-wide lock makes that safe when a worker runs several
threads.
"""

from __future__ import annotations

import threading

import numpy as np

from .fatigue import IEC_I_REF

_rng_lock = threading.Lock()


def iec_sigma(wind_speed: float, turbulence_class: str) -> float:
    """IEC 61400-1 normal turbulence model, sigma_1 = I_ref (0.75 V_hub + 5.6) (m/s)."""
    return IEC_I_REF[turbulence_class] * (0.75 * wind_speed + 5.6)


def hub_wind(
    wind_speed: float,
    turbulence_class: str,
    seed: int,
    duration: float,
    dt: float,
    hub_height: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Times (s, from 0 in steps of ``dt``) and longitudinal hub wind speed (m/s) for one seed."""
    import pandas as pd
    from pyconturb import gen_turb
    from pyconturb.sig_models import iec_sig
    from pyconturb.spectral_models import kaimal_spectrum
    from pyconturb.wind_profiles import constant_profile

    nt = int(round(duration / dt))
    spat_df = pd.DataFrame(
        [[0], [0.0], [0.0], [hub_height]], index=["k", "x", "y", "z"], columns=["u_p0"]
    )
    # pyconturb's IEC sigma knows classes A, B, C; A+ is given as a constant sigma instead.
    cls = turbulence_class
    sigma = iec_sigma(wind_speed, cls)

    def sig_func(spat_df, **kwargs):
        return np.full(spat_df.shape[1], sigma) if cls == "A+" else iec_sig(spat_df, **kwargs)

    with _rng_lock:
        turb = gen_turb(
            spat_df,
            T=nt * dt,
            nt=nt,
            seed=seed,
            wsp_func=constant_profile,
            sig_func=sig_func,
            spec_func=kaimal_spectrum,
            u_ref=wind_speed,
            z_ref=hub_height,
            turb_class=cls if cls != "A+" else "A",
        )
    u = np.ascontiguousarray(turb["u_p0"].to_numpy(dtype=float))
    return np.arange(nt) * dt, u


def sample(t_wind: np.ndarray, u: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Linear interpolation of the periodic wind series at times ``t`` (s)."""
    period = len(t_wind) * (t_wind[1] - t_wind[0])
    return np.interp(np.asarray(t, dtype=float), t_wind, u, period=period)

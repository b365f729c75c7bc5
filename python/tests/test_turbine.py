"""The controlled system in a study: above rated wind only ROSCO (Controller.fmu) keeps the
rotor near its rated speed, so a study of the ``turbine`` system at 16 m/s must stay there."""

from __future__ import annotations

import numpy as np
from conftest import small_study

from drivetrain.engine import run_study
from drivetrain.study import parse_study

# Rated generator speed 1800 rpm through the total ratio N = 96.595: the rotor's rated speed.
OMEGA_ROTOR_RATED = 1800 * 2 * np.pi / 60 / (111 / 23 + 1) / (99 / 23) / (104 / 27)


def test_turbine_system_holds_rated_speed_above_rated(tmp_path, fmu_dir):
    text = (
        small_study(name="turbine", length=20.0, k_s="1.1e9")
        .replace('name = "drivetrain"', 'name = "turbine"')
        .replace("speeds = [6.0, 8.0]", "speeds = [16.0]")
        .replace("seeds = 2", "seeds = 1")
        .replace("transient = 1.0", "transient = 10.0")
    )
    summary = run_study(
        parse_study(text), tmp_path, fmu_dir=fmu_dir, engine="serial", progress=False
    )
    assert (summary.ran, summary.failed) == (1, 0)
    import pyarrow.parquet as pq

    row = pq.read_table(tmp_path / "results.parquet").to_pandas().iloc[0]
    assert row["status"] == "ok", row["error"]
    # The open-loop system overspeeds at 16 m/s; under ROSCO the mean rotor speed of the analysed
    # 10 s stays within 10 % of rated (the closed-loop tests in tests/python hold +-10 %).
    assert abs(row["mean_omega_rotor"] / OMEGA_ROTOR_RATED - 1) < 0.1, row["mean_omega_rotor"]

"""The command line: a refused table, a serial run, resume, the report; the fmpy master."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pyarrow.parquet as pq
import pytest
from conftest import small_study

from drivetrain.engine import run_study
from drivetrain.study import parse_study


def _cli(*args, cwd=None):
    return subprocess.run(
        [sys.executable, "-m", "drivetrain.cli", *map(str, args)],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=300,
    )


def test_malformed_table_exits_2_naming_the_field(tmp_path):
    table = tmp_path / "bad.toml"
    table.write_text(small_study().replace("seeds = 2", "seeds = -1"))
    r = _cli("run", table, "-o", tmp_path / "out")
    assert r.returncode == 2
    assert "wind.seeds: must be >= 1, got -1" in r.stderr
    assert not (tmp_path / "out").exists(), "nothing runs before the table is valid"


def test_run_resume_and_report(tmp_path):
    table = tmp_path / "study.toml"
    table.write_text(small_study(length=2.0))
    out = tmp_path / "res"
    r = _cli("run", table, "-o", out, "--serial", "--no-progress")
    assert r.returncode == 0, r.stderr
    assert "8 run (0 failed), 0 already done, of 8" in r.stdout
    again = _cli("run", table, "-o", out, "--serial", "--no-progress")
    assert "0 run (0 failed), 8 already done, of 8" in again.stdout
    rep = _cli("report", out)
    assert rep.returncode == 0, rep.stderr
    names = (
        "del_M_vs_wind.png",
        "ldd_M_lifetime.png",
        "variants_M.png",
        "lifetime_del.csv",
        "ldd_lifetime.csv",
    )
    for name in names:
        assert (out / "report" / name).stat().st_size > 0
    assert "lifetime DEL" in rep.stdout


def test_report_lifetime_figures_follow_from_the_rows(tmp_path, fmu_dir):
    from drivetrain import fatigue, report

    text = small_study(length=2.0).replace("k_s = [1.1e9, 0.55e9]", "k_s = [1.1e9]")
    study = parse_study(text)
    run_study(study, tmp_path, fmu_dir=fmu_dir, engine="serial", progress=False)
    study, df = report.load(tmp_path)
    life, ldds = report.lifetime(study, df)
    # by hand: p_b from the Rayleigh CDF of class II (V_ave 8.5), 20 years over 2 s cases
    cdf = lambda v: 1 - np.exp(-np.pi / 4 * (v / 8.5) ** 2)  # noqa: E731
    p = {6.0: cdf(7) - cdf(5), 8.0: cdf(9) - cdf(7)}
    scale = 20 * 365.25 * 86400 / 2.0
    for m in (3, 10):
        d = sum(p[v] * scale * np.mean(g[f"del_M_m{m}"] ** m) for v, g in df.groupby("wind_speed"))
        assert life[f"lifetime_del_M_m{m}"].iloc[0] == pytest.approx(d ** (1 / m), rel=1e-12)
    hours = ldds[study.variants[0][0]]["time_h"]
    assert hours.sum() == pytest.approx((p[6.0] + p[8.0]) * 20 * 365.25 * 24, rel=1e-9)
    assert fatigue.SECONDS_PER_YEAR == 365.25 * 86400


def test_fmpy_master_agrees_with_libcosim_after_the_start(tmp_path, fmu_dir):
    # The two masters differ only in how they start (fmpy: every connector 0 in step 0, the
    # wind one step late; docs/cosimulation.md); after the discarded start the sun-shaft
    # torque agrees to 1 % of its fluctuation and its DEL to 1 %.
    text = small_study(length=4.0).replace("k_s = [1.1e9, 0.55e9]", "k_s = [1.1e9]")
    text = text.replace("transient = 1.0", "transient = 3.0").replace(
        "speeds = [6.0, 8.0]", "speeds = [8.0]"
    )
    text = text.replace("seeds = 2", "seeds = 1")
    a = run_study(
        parse_study(text), tmp_path / "l", fmu_dir=fmu_dir, engine="serial", progress=False
    )
    b = run_study(
        parse_study(
            text.replace('"libcosim"', '"fmpy"').replace(
                'speed_factor = "gearbox.i_p"', "speed_factor = 5.826086956521739"
            )
        ),
        tmp_path / "f",
        fmu_dir=fmu_dir,
        engine="serial",
        progress=False,
    )
    assert a.failed == 0 and b.failed == 0
    ra = pq.read_table(tmp_path / "l" / "results.parquet").to_pylist()[0]
    rb = pq.read_table(tmp_path / "f" / "results.parquet").to_pylist()[0]
    assert rb["master"] == "fmpy"
    assert rb["mean_M"] == pytest.approx(ra["mean_M"], abs=0.01 * ra["std_M"])
    assert rb["mean_omega_rotor"] == pytest.approx(ra["mean_omega_rotor"], rel=1e-3)
    assert rb["del_M_m4"] == pytest.approx(ra["del_M_m4"], rel=0.01)


def test_time_series_are_kept_and_match_the_row(tmp_path, fmu_dir):
    from drivetrain.results import ResultStore

    text = small_study(length=2.0).replace("k_s = [1.1e9, 0.55e9]", "k_s = [1.1e9]")
    text = text.replace(
        '"gearbox.omega_rotor"]\n', '"gearbox.omega_rotor"]\ntime_series = true\n', 1
    )
    study = parse_study(text)
    assert study.time_series
    run_study(study, tmp_path, fmu_dir=fmu_dir, engine="serial", progress=False)
    row = pq.read_table(tmp_path / "results.parquet").to_pylist()[0]
    series = ResultStore(tmp_path).read_series(row["case_id"]).to_pandas()
    # 2 s analysed at h = 0.01 s after the 1 s transient; times are the ends of the steps
    assert len(series) == 200
    assert series["time"].iloc[0] == pytest.approx(1.01) and series["time"].iloc[
        -1
    ] == pytest.approx(3.0)
    assert series["gearbox.M"].mean() == pytest.approx(row["mean_M"], rel=1e-12)
    assert np.std(series["wind"].to_numpy()) == pytest.approx(row["wind_std"], rel=1e-9)

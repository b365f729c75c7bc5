"""The engine: Dask against serial bit for bit, a killed worker, resume, a failing case."""

from __future__ import annotations

import os
import signal

import numpy as np
import pyarrow.parquet as pq
import pytest
from conftest import small_study

from drivetrain.engine import run_study
from drivetrain.results import ResultStore
from drivetrain.study import parse_study

# Columns that say where and how fast a case ran, not what it computed.
RUN_COLUMNS = ["wall_s", "cpu_s", "host"]


def _table(results_dir):
    df = pq.read_table(results_dir / "results.parquet").to_pandas()
    return df.drop(columns=RUN_COLUMNS).sort_values("case_id").reset_index(drop=True)


def _assert_identical(a, b):
    assert list(a.columns) == list(b.columns)
    assert list(a["case_id"]) == list(b["case_id"])
    for col in a.columns:
        for x, y in zip(a[col], b[col], strict=True):
            if isinstance(x, (float, np.floating)):
                assert np.float64(x).tobytes() == np.float64(y).tobytes(), col
            elif isinstance(x, np.ndarray):
                assert np.asarray(x).tobytes() == np.asarray(y).tobytes(), col
            else:
                assert x == y, col


@pytest.fixture(scope="module")
def serial(tmp_path_factory, fmu_dir):
    """The 8-case study run serially in this process, without Dask."""
    out = tmp_path_factory.mktemp("serial")
    summary = run_study(
        parse_study(small_study()), out, fmu_dir=fmu_dir, engine="serial", progress=False
    )
    assert (summary.ran, summary.failed, summary.skipped) == (8, 0, 0)
    return _table(out)


@pytest.fixture(scope="module")
def client():
    from distributed import Client, LocalCluster

    cluster = LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0"
    )
    c = Client(cluster)
    yield c
    c.close()
    cluster.close()


def test_serial_results_are_physical(serial):
    # Every case ran; the LDD speed factor is the planetary ratio 1 + z_ring / z_sun.
    assert (serial["status"] == "ok").all()
    i_p = 1 + 111 / 23
    np.testing.assert_allclose(serial["ldd_speed_factor"], i_p, rtol=1e-12)
    # Torques are positive and bounded by the counted extremes; DELs grow with the slope m
    # (the m-power mean of the ranges grows with m, and so does (n / N_ref)^(1/m) for n < N_ref).
    assert (serial["min_M"] > 0).all() and (serial["max_M"] >= serial["mean_M"]).all()
    dels = serial[[f"del_M_m{m}" for m in (3, 4, 6, 8, 10)]].to_numpy()
    assert (np.diff(dels, axis=1) > 0).all()
    # The LDD holds the analysed length, 3 s, and the sun shaft's revolutions.
    for t, r, w in zip(
        serial["ldd_time_s"], serial["ldd_revs"], serial["mean_omega_rotor"], strict=True
    ):
        assert np.sum(t) == pytest.approx(3.0, rel=1e-9)
        assert np.sum(r) == pytest.approx(3.0 * w * i_p / (2 * np.pi), rel=1e-9)


def test_local_cluster_is_bit_identical_to_serial(serial, client, tmp_path, fmu_dir):
    summary = run_study(
        parse_study(small_study()), tmp_path, fmu_dir=fmu_dir, client=client, progress=False
    )
    assert (summary.ran, summary.failed) == (8, 0)
    hosts = pq.read_table(tmp_path / "results.parquet").column("host").to_pylist()
    assert len(set(hosts)) == 2, "both workers should have run cases"
    _assert_identical(_table(tmp_path), serial)


def test_failing_case_is_recorded_and_the_rest_finish(client, tmp_path, fmu_dir):
    study = parse_study(small_study(k_s="1.1e9, -1.0"))
    # through the scheduler's address, as `--scheduler ADDRESS` does
    summary = run_study(
        study, tmp_path, fmu_dir=fmu_dir, scheduler=client.scheduler.address, progress=False
    )
    assert (summary.ran, summary.failed) == (8, 4)
    df = pq.read_table(tmp_path / "results.parquet").to_pandas()
    bad = df[df["param.gearbox.k_s"] < 0]
    good = df[df["param.gearbox.k_s"] > 0]
    assert (bad["status"] == "failed").all() and (good["status"] == "ok").all()
    for msg in bad["error"]:
        assert "gearbox.k_s = -1.0 refused" in msg and "below its minimum" in msg
    assert bad["mean_M"].isna().all()


def test_interrupted_study_resumes_without_duplicates(serial, tmp_path, fmu_dir):
    study = parse_study(small_study())
    seen = []

    def stop_after_three(row, _client):
        seen.append(row["case_id"])
        if len(seen) == 3:
            raise KeyboardInterrupt

    first = run_study(
        study,
        tmp_path,
        fmu_dir=fmu_dir,
        engine="serial",
        progress=False,
        on_result=stop_after_three,
    )
    assert first.interrupted and first.ran == 3
    # a half-written case file (as a crash during the write leaves it) is not a result
    (tmp_path / "cases" / f".{seen[-1]}.parquet.x.tmp").write_bytes(b"PAR1 half")
    assert set(ResultStore(tmp_path).done()) == set(seen)
    second = run_study(study, tmp_path, fmu_dir=fmu_dir, engine="serial", progress=False)
    assert (second.skipped, second.ran, second.interrupted) == (3, 5, False)
    _assert_identical(_table(tmp_path), serial)


def test_killed_worker_still_completes_every_case_once(serial, tmp_path, fmu_dir):
    from distributed import Client, LocalCluster

    killed = {}

    def kill_a_busy_worker(row, client):
        if killed:
            return
        processing = {w: ks for w, ks in client.processing().items() if ks}
        pids = client.run(os.getpid)
        worker = next(iter(processing))
        killed.update(worker=worker, keys=list(processing[worker]), pid=pids[worker])
        os.kill(pids[worker], signal.SIGKILL)

    # Longer cases so that the killed worker is mid-case.
    text = small_study(length=8.0)
    with (
        LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0"
        ) as cluster,
        Client(cluster) as client,
    ):
        summary = run_study(
            parse_study(text),
            tmp_path,
            fmu_dir=fmu_dir,
            client=client,
            progress=False,
            on_result=kill_a_busy_worker,
        )
    assert killed and killed["keys"], "a worker with a case in progress was killed"
    assert (summary.ran, summary.failed) == (8, 0)
    df = _table(tmp_path)
    assert len(df) == 8 and df["case_id"].is_unique
    files = list((tmp_path / "cases").glob("*.parquet"))
    assert len(files) == 8
    # the re-run cases are the same as a serial run of the same table
    ref_out = tmp_path / "ref"
    run_study(parse_study(text), ref_out, fmu_dir=fmu_dir, engine="serial", progress=False)
    _assert_identical(df, _table(ref_out))

"""The results folder of a study: a Parquet file per case, written atomically; the study table.

Layout of ``RESULTS/``::

    study.toml               the table the results came from (copied at the first run)
    cases/<case_id>.parquet  one row per case, written to a temporary name and renamed
    series/<case_id>.parquet the case's time series (when output.time_series), written first
    results.parquet          every case of the study, one row each, rebuilt from cases/

A case file exists only complete (``os.replace`` is atomic on one file system), so an
interrupted study keeps every finished case and no half case; the next run skips them. The id
of a case is a hash of all its inputs, so a changed table never picks up stale rows.
"""

from __future__ import annotations

import os
import pathlib
import tempfile

import pyarrow as pa
import pyarrow.parquet as pq


def _atomic_write_table(table: pa.Table, path: pathlib.Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        pq.write_table(table, tmp)
        os.replace(tmp, path)
    except BaseException:
        pathlib.Path(tmp).unlink(missing_ok=True)
        raise


class ResultStore:
    """Reads and writes the results folder of one study."""

    def __init__(self, root: str | pathlib.Path):
        self.root = pathlib.Path(root)
        self.cases_dir = self.root / "cases"
        self.series_dir = self.root / "series"

    def init(self, study_source: str) -> None:
        """Create the folder; keep the first table's text beside the results."""
        self.cases_dir.mkdir(parents=True, exist_ok=True)
        table = self.root / "study.toml"
        if not table.exists():
            table.write_text(study_source)

    def done(self) -> dict[str, str]:
        """{case_id: status} of every complete case file."""
        out = {}
        if not self.cases_dir.is_dir():
            return out
        for p in self.cases_dir.glob("*.parquet"):
            if p.name.startswith("."):
                continue
            status = pq.read_table(p, columns=["status"]).column("status")[0].as_py()
            out[p.stem] = status
        return out

    def write_case(self, row: dict, series: dict | None) -> None:
        """Write one case: its series first (if any), then its row; each atomically."""
        if series is not None:
            _atomic_write_table(pa.table(series), self.series_dir / f"{row['case_id']}.parquet")
        _atomic_write_table(
            pa.Table.from_pylist([row]), self.cases_dir / f"{row['case_id']}.parquet"
        )

    def read_series(self, case_id: str):
        """The time series of a case as a pyarrow Table."""
        return pq.read_table(self.series_dir / f"{case_id}.parquet")

    def gather(self, case_ids: list[str] | None = None) -> pa.Table:
        """One table of every case file (of ``case_ids``, in that order, when given)."""
        files = sorted(p for p in self.cases_dir.glob("*.parquet") if not p.name.startswith("."))
        by_id = {p.stem: p for p in files}
        ids = [i for i in case_ids if i in by_id] if case_ids is not None else sorted(by_id)
        tables = [pq.read_table(by_id[i]) for i in ids]
        if not tables:
            return pa.table({})
        return pa.concat_tables(tables, promote_options="permissive")

    def write_study_table(self, case_ids: list[str] | None = None) -> pathlib.Path:
        """Rebuild ``results.parquet`` from the case files (atomically)."""
        path = self.root / "results.parquet"
        _atomic_write_table(self.gather(case_ids), path)
        return path

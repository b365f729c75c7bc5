"""Design-load-case studies of the Rotor ↔ Gearbox ↔ Generator FMUs on Dask.

A study table (TOML, :mod:`drivetrain.study`) expands into cases (wind bin × seed × parameter
variant); each case co-simulates the coupled system in libcosim (or fmpy's SSP master) with
turbulent hub-height wind from pyconturb (:mod:`drivetrain.wind`), and is post-processed into
statistics, rainflow DELs and a load-duration distribution (:mod:`drivetrain.fatigue`). The
engine (:mod:`drivetrain.engine`) runs the cases on Dask distributed and writes one Parquet row
per case (:mod:`drivetrain.results`); :mod:`drivetrain.report` makes the lifetime tables and
plots. The FMUs are used as files from ``target/fmu/``.
"""

from .engine import Summary, run_study
from .study import Case, Study, StudyError, load_study, parse_study

__all__ = ["Case", "Study", "StudyError", "Summary", "load_study", "parse_study", "run_study"]

"""``drivetrain-study``: run a study table, report a results folder.

    drivetrain-study check study.toml
    drivetrain-study run study.toml [-o RESULTS] [--scheduler ADDRESS | --workers N | --serial]
    drivetrain-study report RESULTS [--out DIR]

Exit status: 0 done, 1 some cases failed, 2 bad table or arguments, 130 interrupted.
"""

from __future__ import annotations

import argparse
import pathlib
import sys

from .study import StudyError, load_study
from .systems import default_fmu_dir


def main(argv=None) -> int:
    """Entry point of the ``drivetrain-study`` command."""
    p = argparse.ArgumentParser(prog="drivetrain-study", description=__doc__.split("\n")[0])
    sub = p.add_subparsers(dest="command", required=True)
    fmu_help = "folder of the FMUs and system files (default: target/fmu of the repository)"

    c = sub.add_parser("check", help="validate a study table and list its cases")
    c.add_argument("study")
    c.add_argument("--fmu-dir", default=None, help=fmu_help)

    r = sub.add_parser("run", help="run (or resume) a study")
    r.add_argument("study")
    r.add_argument("-o", "--output", default=None, help="results folder (default results/<name>)")
    r.add_argument("--fmu-dir", default=None, help=fmu_help)
    g = r.add_mutually_exclusive_group()
    g.add_argument("--scheduler", default=None, help="address of an existing Dask scheduler")
    g.add_argument("--serial", action="store_true", help="run in this process, without Dask")
    r.add_argument(
        "--workers", type=int, default=None, help="LocalCluster workers (default: cores)"
    )
    r.add_argument("--retry-failed", action="store_true", help="re-run cases recorded as failed")
    r.add_argument("--no-progress", action="store_true", help="no progress bar")

    o = sub.add_parser("report", help="lifetime tables and plots of a results folder")
    o.add_argument("results")
    o.add_argument(
        "--out", default=None, help="folder of tables and figures (default RESULTS/report)"
    )

    args = p.parse_args(argv)
    try:
        if args.command == "report":
            from .report import report

            print(report(args.results, args.out))
            return 0
        fmu_dir = pathlib.Path(args.fmu_dir) if args.fmu_dir else default_fmu_dir()
        study = load_study(args.study, fmu_dir=fmu_dir)
    except (StudyError, FileNotFoundError) as e:
        print(f"drivetrain-study: {e}", file=sys.stderr)
        return 2
    cases = study.cases()
    if args.command == "check":
        print(f"study {study.name}: {len(cases)} cases, {study.length + study.transient:g} s each")
        for case in cases:
            print(f"  {case.case_id}  {case.name}  seed {case.seed}")
        return 0
    if args.workers is not None and args.workers < 1:
        print("drivetrain-study: --workers must be >= 1", file=sys.stderr)
        return 2
    from .engine import run_study

    out = pathlib.Path(args.output or pathlib.Path("results") / study.name)
    summary = run_study(
        study,
        out,
        fmu_dir=fmu_dir,
        engine="serial" if args.serial else "dask",
        scheduler=args.scheduler,
        n_workers=args.workers,
        progress=not args.no_progress,
        retry_failed=args.retry_failed,
    )
    print(
        f"{out}: {summary.ran} run ({summary.failed} failed), {summary.skipped} already done, "
        f"of {summary.total}; {summary.wall_s:.1f} s wall"
    )
    if summary.interrupted:
        print("interrupted: run the same command again to resume", file=sys.stderr)
        return 130
    return 1 if summary.failed else 0


if __name__ == "__main__":
    sys.exit(main())

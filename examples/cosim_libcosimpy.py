#!/usr/bin/env python3
"""Run the Drivetrain system (Rotor <-> Gearbox <-> Generator under the ROSCO Controller; with
--system open, without it) in libcosim's fixed-step master (libcosimpy), loaded from
target/fmu/OspSystemStructure.xml; the wind is set on rotor.v and controller.v_wind before every
step through an override manipulator.

    cargo run --release -p fmu-build          # writes the FMUs and the system files
    .venv/bin/python examples/cosim_libcosimpy.py --wind gust:8:12:5 --stop-time 20 -o target/gust.png

Options: --wind constant:V | gust:V0:V1:T0[:DURATION] | csv:PATH |
turbulent:MEAN:CLASS[:SEED[:DURATION]] | rotor:MEAN:CLASS[:SEED[:DURATION[:GRID]]],
--system closed|open, --stop-time, --output, --set COMPONENT.VAR=VALUE. See docs/cosimulation.md.
"""

import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))

from cosim_common import example_main  # noqa: E402

if __name__ == "__main__":
    sys.exit(example_main("libcosim"))

#!/usr/bin/env python3
"""Run the Drivetrain system (Rotor <-> Gearbox <-> Generator under the ROSCO Controller; with
--system open, without it) in fmpy's SSP master (fmpy.ssp.simulation.simulate_ssp), loaded from
target/fmu/Drivetrain.ssp; the wind is the system input connector v_wind, connected to rotor.v
and controller.v_wind.

    cargo run --release -p fmu-build          # writes the FMUs and the system files
    .venv/bin/python examples/cosim_fmpy_ssp.py --wind gust:8:12:5 --stop-time 20 -o target/gust.png

Options: --wind constant:V | gust:V0:V1:T0[:DURATION] | csv:PATH |
turbulent:MEAN:CLASS[:SEED[:DURATION]] | rotor:MEAN:CLASS[:SEED[:DURATION[:GRID]]],
--system closed|open, --stop-time, --output, --set COMPONENT.VAR=VALUE. See docs/cosimulation.md.
"""

import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))

from cosim_common import example_main  # noqa: E402

if __name__ == "__main__":
    sys.exit(example_main("fmpy"))

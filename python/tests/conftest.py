"""Fixtures of the study package's tests: the built FMUs and small study tables."""

from __future__ import annotations

import pathlib

import pytest

from drivetrain.systems import default_fmu_dir

SMALL = """
name = "{name}"

[wind]
speeds = [6.0, 8.0]
bin_width = 2.0
turbulence_class = "B"
wind_class = "II"
seeds = 2
base_seed = 7
dt = 0.1

[time]
length = {length}
transient = 1.0

[system]
name = "drivetrain"
master = "{master}"

[variants]
k_s = [{k_s}]

[output]
channels = ["gearbox.M", "rotor.Q1", "generator.Q2", "gearbox.omega_rotor"]

[fatigue]
channels = ["gearbox.M", "rotor.Q1", "generator.Q2"]

[ldd]
channel = "gearbox.M"
speed = "gearbox.omega_rotor"
speed_factor = "gearbox.i_p"
min = 0.0
max = 150e3
width = 5e3
"""


def small_study(name="small", length=3.0, k_s="1.1e9, 0.55e9", master="libcosim") -> str:
    """A study of 8 short cases (2 wind bins x 2 seeds x 2 k_s) unless told otherwise."""
    return SMALL.format(name=name, length=length, k_s=k_s, master=master)


@pytest.fixture(scope="session")
def fmu_dir() -> pathlib.Path:
    d = default_fmu_dir()
    if not (d / "OspSystemStructure.xml").is_file():
        pytest.fail(
            f"{d} has no system files: build them with `cargo run --release -p fmu-build`",
            pytrace=False,
        )
    return d

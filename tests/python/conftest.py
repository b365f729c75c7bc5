"""Shared fixtures of the importer-side tests of Gearbox.fmu.

The FMU under test is ``target/fmu/Gearbox.fmu`` relative to the repository root (built by
``cargo run --release -p fmu-build``; ``scripts/test.sh`` builds it before running pytest).
"""

import pathlib
import shutil
import tempfile

import pytest

REPO_ROOT = pathlib.Path(__file__).resolve().parents[2]
FMU_PATH = REPO_ROOT / "target" / "fmu" / "Gearbox.fmu"


def _require_fmu() -> pathlib.Path:
    if not FMU_PATH.is_file():
        pytest.fail(
            f"{FMU_PATH} is missing: build it first with "
            "`cargo run --release -p fmu-build` (scripts/test.sh does this)",
            pytrace=False,
        )
    return FMU_PATH


@pytest.fixture(scope="session")
def repo_root() -> pathlib.Path:
    return REPO_ROOT


@pytest.fixture(scope="session")
def fmu_path() -> pathlib.Path:
    return _require_fmu()


@pytest.fixture(scope="session")
def model_description(fmu_path):
    from fmpy import read_model_description

    return read_model_description(str(fmu_path))


@pytest.fixture(scope="session")
def unzipped(fmu_path):
    """The FMU extracted once per session into a temporary directory."""
    from fmpy import extract

    d = tempfile.mkdtemp(prefix="gearbox_fmu_")
    extract(str(fmu_path), d)
    yield d
    shutil.rmtree(d, ignore_errors=True)


@pytest.fixture(scope="session")
def vr(model_description):
    """Value reference by variable name."""
    return {v.name: v.valueReference for v in model_description.modelVariables}


@pytest.fixture(scope="session")
def start_values(model_description):
    """Start values of the parameters, parsed from modelDescription.xml."""
    out = {}
    for v in model_description.modelVariables:
        if v.start is None:
            continue
        if v.type == "Real":
            out[v.name] = float(v.start)
        elif v.type == "Integer":
            out[v.name] = int(v.start)
        elif v.type == "Boolean":
            out[v.name] = str(v.start).lower() in ("true", "1")
    return out


@pytest.fixture
def slave_factory(model_description, unzipped):
    """Create FMU2Slave instances with a capturing logger; every instance is freed at teardown."""
    from gearbox_importer import Slave

    made = []

    def make(**kwargs):
        s = Slave(model_description, unzipped, **kwargs)
        made.append(s)
        return s

    yield make
    for s in made:
        s.free()

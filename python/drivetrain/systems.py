"""The coupled systems a study can run, and how their FMUs travel to the workers.

A system is an OSP system structure (libcosim) and, for fmpy's SSP master, an SSP archive, both
written by ``cargo run --release -p fmu-build`` into ``target/fmu/``. This package uses them as
files only. A study names a system of :data:`SYSTEMS` and may override any of its fields in the
``[system]`` table, so a new system (e.g. one with a controller) is one more entry or a few
lines of the table.

**How the FMUs reach the workers**: the system's files are read once by the client into a
:class:`Bundle` (a few MB), which is scattered to every worker; each worker process unpacks it
once into a cache directory named by its SHA-256. So every worker runs byte-identical FMUs with
no shared file system, on a laptop, a SLURM cluster or Kubernetes alike, and a rebuilt FMU can
never be mixed with an old one within a study (the digest is recorded with every case).
"""

from __future__ import annotations

import dataclasses
import hashlib
import os
import pathlib
import tempfile
import threading
import xml.etree.ElementTree as ET
import zipfile

from .wind import ROTOR_RADIUS

OSP_NS = {"osp": "http://opensimulationplatform.com/MSMI/OSPSystemStructure"}


@dataclasses.dataclass(frozen=True)
class SystemSpec:
    """A coupled system: its files in the FMU directory and how a case drives it."""

    name: str
    """Name a study table uses (``[system] name``)."""
    osp: str
    """OSP system structure file, relative to the FMU directory (libcosim)."""
    ssp: str
    """SSP archive, relative to the FMU directory (fmpy's SSP master)."""
    wind_input: str
    """``component.variable`` set to the hub-height wind speed each step (m/s), libcosim; several
    separated by commas where more than one component takes the wind (the rotor and a
    controller that measures it)."""
    ssp_wind_input: str
    """Name of the SSP system input connector fed with the wind, fmpy."""
    parameter_component: str
    """Component of parameters given without one in ``[variants]`` (e.g. ``k_s``)."""
    start_speed_parameter: str
    """``component.parameter`` of the initial rotor speed (rad/s), set per case."""
    start_tip_speed_ratio: float
    """Tip-speed ratio of the initial rotor speed omega_0 = tsr V / R (1)."""
    rotor_radius: float
    """Rotor radius R for the initial speed (m)."""
    start_pitch_parameter: str = ""
    """``component.variable`` of the initial blade pitch (rad), set per case with a schedule."""
    start_schedule: tuple[tuple[float, float, float], ...] = ()
    """Steady operating points (wind m/s, rotor speed rad/s, pitch rad): when given, a case
    starts on them at its mean wind speed instead of at ``start_tip_speed_ratio`` and fine pitch
    (above rated wind, fine pitch at rated speed would stall or overspeed the rotor)."""


def _rosco_schedule() -> tuple[tuple[float, float, float], ...]:
    """ROSCO's steady operating points for this turbine, from the toolbox's tuning
    (``controller/rosco_operating_points.csv``, written by ``controller/tune.py``)."""
    path = pathlib.Path(__file__).resolve().parents[2] / "controller" / "rosco_operating_points.csv"
    rows = []
    for line in path.read_text().splitlines():
        if line.startswith("#") or line.startswith("v,") or not line.strip():
            continue
        v, omega, pitch = (float(x) for x in line.split(",")[:3])
        rows.append((v, omega, pitch))
    return tuple(rows)


SYSTEMS = {
    "drivetrain": SystemSpec(
        name="drivetrain",
        osp="OspSystemStructure_OpenLoop.xml",
        ssp="DrivetrainOpenLoop.ssp",
        wind_input="rotor.v",
        ssp_wind_input="v_wind",
        parameter_component="gearbox",
        start_speed_parameter="gearbox.omega_rotor_start",
        # The below-rated operating point of Rotor.fmu with the Generator's k_opt law:
        # 1.35670 rad/s at 8 m/s, R = 38.5 m (docs/cosimulation.md), tsr = 6.529.
        start_tip_speed_ratio=6.529,
        rotor_radius=ROTOR_RADIUS,
    ),
    "turbine": SystemSpec(
        name="turbine",
        osp="OspSystemStructure.xml",
        ssp="Drivetrain.ssp",
        wind_input="rotor.v,controller.v_wind",
        ssp_wind_input="v_wind",
        parameter_component="gearbox",
        start_speed_parameter="gearbox.omega_rotor_start",
        start_tip_speed_ratio=6.529,
        rotor_radius=ROTOR_RADIUS,
        # every case starts on ROSCO's own steady schedule at its mean wind speed
        start_pitch_parameter="controller.pitch",
        start_schedule=_rosco_schedule(),
    ),
}
"""Systems known by name. ``drivetrain``: Rotor ↔ Gearbox ↔ Generator, no controller (the
Generator's k·ω² law, fixed pitch: below rated wind only). ``turbine``: the same under NREL's
ROSCO (Controller.fmu: generator torque and blade pitch), for every wind speed."""


def default_fmu_dir() -> pathlib.Path:
    """``$DRIVETRAIN_FMU_DIR``, else ``$CARGO_TARGET_DIR/fmu``, else ``target/fmu`` of the repo."""
    if os.environ.get("DRIVETRAIN_FMU_DIR"):
        return pathlib.Path(os.environ["DRIVETRAIN_FMU_DIR"])
    repo = pathlib.Path(__file__).resolve().parents[2]
    target = os.environ.get("CARGO_TARGET_DIR")
    base = pathlib.Path(target) if target else repo / "target"
    if not base.is_absolute():
        base = repo / base
    return base / "fmu"


def osp_sources(osp_file: pathlib.Path) -> dict[str, str]:
    """{simulator name: FMU file relative to the OSP file}."""
    root = ET.parse(osp_file).getroot()
    return {
        s.get("name"): s.get("source")
        for s in root.iterfind("osp:Simulators/osp:Simulator", OSP_NS)
    }


@dataclasses.dataclass(frozen=True)
class Bundle:
    """The files of one system, as bytes: what travels to the workers."""

    files: tuple[tuple[str, bytes], ...]
    """(name relative to the FMU directory, content)."""
    digest: str
    """SHA-256 over names and contents (hex)."""

    @staticmethod
    def from_dir(fmu_dir: pathlib.Path, system: SystemSpec, master: str) -> Bundle:
        """Read the system's files from ``fmu_dir`` (the OSP file, its FMUs, the SSP for fmpy)."""
        fmu_dir = pathlib.Path(fmu_dir)
        osp = fmu_dir / system.osp
        if not osp.is_file():
            raise FileNotFoundError(
                f"system {system.name}: {osp} missing; "
                "build it with `cargo run --release -p fmu-build`"
            )
        names = [system.osp, *sorted(set(osp_sources(osp).values()))]
        if master == "fmpy":
            names.append(system.ssp)
        files = []
        h = hashlib.sha256()
        for n in names:
            p = fmu_dir / n
            if not p.is_file():
                raise FileNotFoundError(f"system {system.name}: {p} missing")
            data = p.read_bytes()
            files.append((n, data))
            h.update(n.encode() + b"\0" + len(data).to_bytes(8, "little") + data)
        return Bundle(files=tuple(files), digest=h.hexdigest())


_unpacked: dict[str, pathlib.Path] = {}
_unpack_lock = threading.Lock()


def materialize(bundle: Bundle) -> pathlib.Path:
    """The bundle's files on local disk, unpacked once per process into a digest-named folder."""
    with _unpack_lock:
        if bundle.digest in _unpacked:
            return _unpacked[bundle.digest]
        root = pathlib.Path(tempfile.gettempdir()) / "drivetrain-fmus"
        root.mkdir(parents=True, exist_ok=True)
        final = root / bundle.digest
        if not final.is_dir():
            tmp = pathlib.Path(tempfile.mkdtemp(prefix=".unpack-", dir=root))
            for name, data in bundle.files:
                (tmp / name).parent.mkdir(parents=True, exist_ok=True)
                (tmp / name).write_bytes(data)
            try:
                os.rename(tmp, final)  # atomic; another process may have won the race
            except OSError:
                if not final.is_dir():
                    raise
        _unpacked[bundle.digest] = final
        return final


def model_variables(fmu: pathlib.Path) -> dict[str, tuple[str, str]]:
    """{variable name: (causality, type)} from an FMU's modelDescription.xml."""
    with zipfile.ZipFile(fmu) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    out = {}
    for v in root.iter("ScalarVariable"):
        kind = next(
            c.tag for c in v if c.tag in ("Real", "Integer", "Boolean", "String", "Enumeration")
        )
        out[v.get("name")] = (v.get("causality", "local"), kind)
    return out

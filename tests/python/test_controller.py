"""Controller.fmu against ROSCO's own Python interface, and its behaviour as an FMU.

The reference is ``rosco.toolbox.control_interface.ControllerInterface`` (ROSCO's Python
bridge to the same ``libdiscon.so``): a recorded input sequence goes through both and the
demands must be identical, call by call. The toolbox's interface sends stand-in values at its
first call (1 rad/s speeds, 10 m/s wind, zero torque) where the FMU sends the real state; the
reference is ROSCO's class with only that first call's records replaced by the real state
(through its own ``call_discon``), so that both send the same raw ``avrSWAP`` array at every
call.
"""

from __future__ import annotations

import pathlib
import shutil
import subprocess
import sys

import numpy as np
import pytest
from fmpy import extract, read_model_description

from gearbox_importer import Slave

REPO = pathlib.Path(__file__).resolve().parents[2]
FMU = REPO / "target" / "fmu" / "Controller.fmu"
DISCON_IN = REPO / "controller" / "DISCON.IN"
DT = 0.01
N_RATIO = 96.5948  # gearbox ratio i_p i_2 i_3
INPUTS = ["omega_gen", "omega_rotor", "Q_gen", "P_el", "pitch", "v_wind"]


@pytest.fixture(scope="module")
def fmu():
    if not FMU.is_file():
        pytest.fail(f"{FMU} missing: run `cargo run --release -p fmu-build`", pytrace=False)
    md = read_model_description(str(FMU))
    d = extract(str(FMU))
    yield md, d
    shutil.rmtree(d, ignore_errors=True)


def recorded_sequence(n: int = 600) -> list[dict]:
    """A turbine state per call: speed swinging ±6 % about rated, wind 12-16 m/s, the torque
    a lagged copy of rated, power = speed · torque (efficiency 1, as the interface computes it)."""
    t = np.arange(n) * DT
    w_gen = 188.5 * (1 + 0.06 * np.sin(2 * np.pi * 0.3 * t) + 0.02 * np.sin(2 * np.pi * 1.7 * t))
    torque = 7957.7 * (1 + 0.05 * np.cos(2 * np.pi * 0.3 * t))
    ws = 14.0 + 2.0 * np.sin(2 * np.pi * 0.05 * t)
    return [
        {"t": float(t[k]), "omega_gen": float(w_gen[k]), "omega_rotor": float(w_gen[k] / N_RATIO),
         "Q_gen": float(torque[k]), "P_el": float(w_gen[k] * torque[k]), "pitch": 0.05,
         "v_wind": float(ws[k])}
        for k in range(n)
    ]


def _state(s: dict, status: int) -> dict:
    return {"iStatus": status, "t": s["t"], "dt": DT, "bld_pitch": s["pitch"],
            "gen_speed": s["omega_gen"], "gen_torque": s["Q_gen"], "gen_eff": 1.0,
            "rot_speed": s["omega_rotor"], "ws": s["v_wind"], "Y_MeasErr": 0.0,
            "Yaw_fromNorth": 0.0}


def rosco_reference(seq: list[dict]) -> np.ndarray:
    """(torque, pitch) per call from ROSCO's ControllerInterface, first call with the real state."""
    from rosco.toolbox.control_interface import ControllerInterface
    import rosco

    lib = pathlib.Path(rosco.__file__).parent / "lib" / "libdiscon.so"
    first = seq[0]

    class RealFirstCall(ControllerInterface):
        def call_discon(self):
            if self.avrSWAP[0] == 0:  # ROSCO's first call: the real state, written as
                s = _state(first, 0)  # call_controller writes every later one
                a = self.avrSWAP
                a[1], a[2] = s["t"], s["dt"]
                a[3] = a[32] = a[33] = s["bld_pitch"]
                a[14] = s["gen_speed"] * s["gen_torque"] * s["gen_eff"]
                a[22], a[19], a[20] = s["gen_torque"], s["gen_speed"], s["rot_speed"]
                a[23], a[26], a[36], a[82], a[52] = 0.0, s["ws"], 0.0, 0.0, 0.0
            super().call_discon()

    ci = RealFirstCall(str(lib), param_filename=str(DISCON_IN), DT=DT)
    out = [(float(ci.avrSWAP[46]), float(ci.avrSWAP[41]))]
    for s in seq[1:]:
        torque, pitch, _ = ci.call_controller(_state(s, 1))
        out.append((float(torque), float(pitch)))
    ci.kill_discon()
    return np.array(out)


def fmu_run(md, d, seq: list[dict], name="controller") -> np.ndarray:
    """(torque, pitch) after each call: the first at the end of initialization, call k in the
    step from t_k, with the inputs set at t_k."""
    s = Slave(md, d, instance_name=name)
    s.fmu.setupExperiment(startTime=0.0)
    s.set(**{k: seq[0][k] for k in INPUTS}, dt=DT)
    s.fmu.enterInitializationMode()
    s.fmu.exitInitializationMode()
    out = [(s.real("Q_gen_demand"), s.real("pitch_demand"))]
    s.fmu.doStep(0.0, DT)  # sample 0 was the initialization call: no call in this step
    assert s.fmu.getInteger([s.vr["calls"]])[0] == 1
    for k, st in enumerate(seq[1:], start=1):
        s.set(**{n: st[n] for n in INPUTS})
        s.fmu.doStep(k * DT, DT)
        out.append((s.real("Q_gen_demand"), s.real("pitch_demand")))
    assert s.fmu.getInteger([s.vr["calls"]])[0] == len(seq)
    s.free()
    return np.array(out)


def test_demands_equal_rosco_python_interface_call_by_call(fmu):
    md, d = fmu
    seq = recorded_sequence()
    ref = rosco_reference(seq)
    got = fmu_run(md, d, seq)
    assert got.shape == ref.shape
    # bit-identical: the same f32 avrSWAP into the same library
    assert np.array_equal(got, ref), np.abs(got - ref).max(axis=0)
    # and the run is not trivial: ROSCO pitched in response to the overspeed swings
    assert np.ptp(got[:, 1]) > np.radians(0.5)
    # above rated with VS_ConstPower 0, the torque is held at rated power / PC_RefSpd
    assert got[-1, 0] == pytest.approx(1.5e6 / 188.50482, rel=1e-6)


def test_the_toolbox_first_call_stand_ins_make_a_different_run(fmu):
    """What the comparison above guards against: ROSCO's unmodified interface, whose first
    call sends 1 rad/s speeds and 10 m/s wind, gives different demands afterwards."""
    from rosco.toolbox.control_interface import ControllerInterface
    import rosco

    md, d = fmu
    seq = recorded_sequence(100)
    ci = ControllerInterface(str(pathlib.Path(rosco.__file__).parent / "lib" / "libdiscon.so"),
                             param_filename=str(DISCON_IN), DT=DT)
    plain = [ci.call_controller(_state(s, 1))[:2] for s in seq[1:]]
    ci.kill_discon()
    got = fmu_run(md, d, seq)[1:]
    assert not np.array_equal(np.array(plain, dtype=float), got)


def test_two_instances_side_by_side_are_independent(fmu):
    md, d = fmu
    seq = recorded_sequence(200)
    alone = fmu_run(md, d, seq)
    other = [dict(s, omega_gen=s["omega_gen"] * 1.04, omega_rotor=s["omega_rotor"] * 1.04)
             for s in seq]
    a = Slave(md, d, instance_name="a")
    b = Slave(md, d, instance_name="b")
    for s, q in ((a, seq), (b, other)):
        s.fmu.setupExperiment(startTime=0.0)
        s.set(**{k: q[0][k] for k in INPUTS})
        s.fmu.enterInitializationMode()
        s.fmu.exitInitializationMode()
        s.fmu.doStep(0.0, DT)
    out_a, out_b = [], []
    for k in range(1, len(seq)):
        for s, q, out in ((a, seq, out_a), (b, other, out_b)):
            s.set(**{n: q[k][n] for n in INPUTS})
            s.fmu.doStep(k * DT, DT)
            out.append((s.real("Q_gen_demand"), s.real("pitch_demand")))
    a.free()
    b.free()
    assert np.array_equal(np.array(out_a), alone[1:])
    assert not np.array_equal(np.array(out_a), np.array(out_b))


def test_a_bad_parameter_file_is_an_error_with_roscos_message(fmu, monkeypatch, tmp_path):
    md, d = fmu
    bad = tmp_path / "DISCON.IN"
    bad.write_text("! an empty ROSCO parameter file\n")
    monkeypatch.setenv("CONTROLLER_DISCON_INFILE", str(bad))
    s = Slave(md, d, instance_name="bad")
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    with pytest.raises(Exception):
        s.fmu.exitInitializationMode()
    text = "\n".join(m[2] for m in s.messages)
    assert "aviFAIL = -1" in text and "ROSCO" in text, text
    s.free()


def test_a_missing_library_is_an_error_naming_it(fmu, monkeypatch):
    md, d = fmu
    monkeypatch.setenv("CONTROLLER_DISCON_LIBRARY", "/nonexistent/libdiscon.so")
    s = Slave(md, d, instance_name="nolib")
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    with pytest.raises(Exception):
        s.fmu.exitInitializationMode()
    assert any("/nonexistent/libdiscon.so" in m[2] for m in s.messages), s.messages
    s.free()


def test_the_committed_tuning_is_what_the_toolbox_makes_of_the_committed_inputs():
    """controller/tune.py --check re-tunes from controller/Cp_Ct_Cq.txt and tune.yaml."""
    proc = subprocess.run([sys.executable, str(REPO / "controller" / "tune.py"), "--check"],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_the_committed_cp_surface_is_the_rotors(tmp_path):
    """controller/Cp_Ct_Cq.txt, the tuning's input, is what today's Rotor makes of its default
    blade: a change to the aerodynamics must come with a new surface (and a re-tune)."""
    out = tmp_path / "Cp_Ct_Cq.txt"
    proc = subprocess.run(["cargo", "run", "--release", "-q", "-p", "rotor", "--example",
                           "cp_surface", "--", str(out)],
                          cwd=REPO, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    committed = (REPO / "controller" / "Cp_Ct_Cq.txt").read_text()
    assert out.read_text() == committed, "controller/Cp_Ct_Cq.txt is stale: see controller/tune.py"


# ---------------------------------------------------------------------------------------------
# The final call (status -1)


def _open_debug_files() -> list[str]:
    """The files ending in .RO.dbg this process has open (ROSCO's debug output)."""
    out = []
    for fd in pathlib.Path("/proc/self/fd").iterdir():
        try:
            target = fd.readlink()
        except OSError:  # the directory's own descriptor, closed meanwhile
            continue
        if str(target).endswith(".RO.dbg"):
            out.append(str(target))
    return out


def _logging_infile(tmp_path) -> pathlib.Path:
    """The committed DISCON.IN with LoggingLevel 1 (ROSCO writes <OUTNAME>.RO.dbg each call)."""
    lines = DISCON_IN.read_text().splitlines()
    k = next(i for i, line in enumerate(lines) if "! LoggingLevel" in line)
    lines[k] = "1" + lines[k][1:]
    infile = tmp_path / "DISCON.IN"
    infile.write_text("\n".join(lines) + "\n")
    shutil.copy(DISCON_IN.parent / "Cp_Ct_Cq.txt", tmp_path / "Cp_Ct_Cq.txt")
    return infile


def test_roscos_final_call_closes_its_files_and_computes_no_demand(tmp_path, monkeypatch):
    """The reference: ROSCO's own Python interface, ended as the toolbox's ``Sim`` ends a run
    (a last ``call_controller`` with iStatus -1, then ``kill_discon``). Its debug file closes
    at the final call and the demands stay; ``kill_discon`` alone leaves the file open."""
    from rosco.toolbox.control_interface import ControllerInterface
    import rosco

    monkeypatch.chdir(tmp_path)
    infile = _logging_infile(tmp_path)
    lib = str(pathlib.Path(rosco.__file__).parent / "lib" / "libdiscon.so")
    seq = recorded_sequence(50)
    for final, name in ((True, "with_final"), (False, "without_final")):
        ci = ControllerInterface(lib, param_filename=str(infile), DT=DT, sim_name=name)
        for s in seq[1:]:
            last = ci.call_controller(_state(s, 1))[:2]
        dbg = str(tmp_path / f"{name}.RO.dbg")
        assert dbg in _open_debug_files()
        if final:
            assert ci.call_controller(_state(seq[-1], -1))[:2] == last
            assert ci.aviFAIL.value == 0
            assert dbg not in _open_debug_files()
        ci.kill_discon()
        assert (dbg in _open_debug_files()) == (not final)


def test_terminating_or_freeing_makes_the_final_call(fmu, tmp_path, monkeypatch):
    """Controller.fmu ends the run as ROSCO expects: at fmi2Terminate (or at reset, or when
    freed without terminating) its ROSCO has made the final call, which closed its debug file, and the
    file holds every regular call."""
    md, d = fmu
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("CONTROLLER_DISCON_INFILE", str(_logging_infile(tmp_path)))
    dbg = str(tmp_path / "Controller.RO.dbg")
    seq = recorded_sequence(40)
    for end in ("terminate", "free", "reset"):
        s = Slave(md, d, instance_name=end)
        s.fmu.setupExperiment(startTime=0.0)
        s.set(**{k: seq[0][k] for k in INPUTS})
        s.fmu.enterInitializationMode()
        s.fmu.exitInitializationMode()
        for k, st in enumerate(seq):
            s.set(**{n: st[n] for n in INPUTS})
            s.fmu.doStep(k * DT, DT)
        calls = s.fmu.getInteger([s.vr["calls"]])[0]
        assert calls == len(seq)
        assert dbg in _open_debug_files()
        if end == "terminate":
            s.fmu.terminate()  # the final call is terminate's, before the instance is freed
            assert dbg not in _open_debug_files()
        elif end == "reset":
            s.fmu.reset()
            assert dbg not in _open_debug_files()
        s.free()
        assert dbg not in _open_debug_files(), end
        # header lines, then one line per regular call (ROSCO writes none at the final call)
        rows = [line for line in pathlib.Path(dbg).read_text().splitlines()
                if line.strip() and line.split()[0].replace(".", "", 1).isdigit()]
        assert len(rows) == calls, (end, len(rows), calls)
        assert not any("error" in m[2].lower() for m in s.messages), s.messages

"""String variables through fmpy: Controller.fmu's file parameters ``discon_library`` and
``discon_infile``, FMI 2.0 and FMI 3.0.

The references are the standard's rules (FMI 2.0 sections 2.1.7 and 2.2.7; FMI 3.0
``fmi3GetString``, ``fmi3SetString`` and ``<String>``: a fixed parameter only before the end of
initialization, the FMU copies what it is given) and ROSCO itself: a parameter file chosen by
the parameter must give exactly the demands the same file gives when bundled, and a file with
another rated power must change them.
"""

from __future__ import annotations

import ctypes
import pathlib
import shutil

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu

from gearbox_importer import FMI2_ERROR, FMI2_OK, Slave, call_status

REPO = pathlib.Path(__file__).resolve().parents[2]
FMU2 = REPO / "target" / "fmu" / "Controller.fmu"
FMU3 = REPO / "target" / "fmu" / "fmi3" / "Controller.fmu"
DISCON_IN = REPO / "controller" / "DISCON.IN"
STRING_MAX_BYTES = 4096


def _need(path: pathlib.Path) -> None:
    if not path.is_file():
        pytest.fail(f"{path} missing: run `cargo run --release -p fmu-build`", pytrace=False)


@pytest.fixture(scope="module")
def fmu2():
    _need(FMU2)
    md = read_model_description(str(FMU2))
    d = extract(str(FMU2))
    yield md, d
    shutil.rmtree(d, ignore_errors=True)


def _copy_infile(directory: pathlib.Path, name: str = "DISCON.IN", rated_power_factor=None):
    """The committed DISCON.IN (and the Cp table it names, relative to itself) in `directory`;
    with `rated_power_factor`, VS_RtPwr and VS_RtTq scaled by it."""
    directory.mkdir(parents=True, exist_ok=True)
    lines = DISCON_IN.read_text().splitlines()
    if rated_power_factor is not None:
        for k, line in enumerate(lines):
            for key in ("! VS_RtPwr", "! VS_RtTq"):
                if key in line:
                    value, rest = line.split(maxsplit=1)
                    lines[k] = f"{float(value) * rated_power_factor:.6e}  {rest}"
    path = directory / name
    path.write_text("\n".join(lines) + "\n")
    shutil.copy(DISCON_IN.parent / "Cp_Ct_Cq.txt", directory / "Cp_Ct_Cq.txt")
    return path


def _run(fmu: pathlib.Path, **start_values) -> np.ndarray:
    """2 s at rated power and a generator speed 0.8 % above ROSCO's reference (region 3, where
    ROSCO holds rated torque), 200 controller calls."""
    start = {"omega_gen": 190.0, "omega_rotor": 190.0 / 96.5948, **start_values}
    r = simulate_fmu(str(fmu), stop_time=2.0, step_size=0.01, output_interval=0.01,
                     start_values=start, output=["Q_gen_demand", "pitch_demand", "calls"])
    return np.column_stack([r["Q_gen_demand"], r["pitch_demand"], r["calls"]])


@pytest.mark.parametrize("fmu", [FMU2, FMU3], ids=["fmi2", "fmi3"])
def test_the_model_descriptions_declare_two_fixed_string_parameters_starting_empty(fmu):
    _need(fmu)
    md = read_model_description(str(fmu), validate=True)
    by_name = {v.name: v for v in md.modelVariables}
    for name in ("discon_library", "discon_infile"):
        v = by_name[name]
        assert (v.type, v.causality, v.variability) == ("String", "parameter", "fixed")
        assert v.start == ""
        assert v.description


@pytest.mark.parametrize("fmu", [FMU2, FMU3], ids=["fmi2", "fmi3"])
def test_simulate_fmu_start_values_choose_the_parameter_file(fmu, tmp_path):
    _need(fmu)
    bundled = _run(fmu)
    same = _run(fmu, discon_infile=str(_copy_infile(tmp_path / "same")))
    # the same file from elsewhere: bit-identical demands, every call made
    assert np.array_equal(same, bundled)
    assert same[-1, 2] == 200
    # a file with 10 % less rated power: ROSCO holds less torque, so the file was read
    lower = _run(fmu, discon_infile=str(_copy_infile(tmp_path / "lower", rated_power_factor=0.9)))
    assert lower[-1, 0] == pytest.approx(0.9 * bundled[-1, 0], rel=1e-3)
    # the library parameter: the bundled ROSCO named explicitly gives the same run
    d = extract(str(fmu))
    try:
        lib = next(pathlib.Path(d, "resources").rglob("libdiscon.so"))
        named = _run(fmu, discon_library=str(lib))
    finally:
        shutil.rmtree(d, ignore_errors=True)
    assert np.array_equal(named, bundled)


def _instance(fmu2, name="strings", **reals) -> Slave:
    md, d = fmu2
    s = Slave(md, d, instance_name=name)
    s.fmu.setupExperiment(startTime=0.0)
    s.set(**reals)
    return s


def _init(s: Slave) -> int:
    def both():
        s.fmu.enterInitializationMode()
        s.fmu.exitInitializationMode()

    return call_status(both)


def test_set_string_round_trips_and_a_fixed_parameter_is_refused_after_initialization(
        fmu2, tmp_path):
    s = _instance(fmu2)
    vr = s.vr["discon_infile"]
    assert s.fmu.getString([vr]) == [b""] or s.fmu.getString([vr]) == [""]
    path = str(_copy_infile(tmp_path / "Grüße"))  # non-ASCII UTF-8 goes through unchanged
    s.fmu.setString([vr], [path])
    got = s.fmu.getString([vr])[0]
    assert (got.decode() if isinstance(got, bytes) else got) == path
    assert _init(s) == FMI2_OK, s.messages
    s.fmu.doStep(0.0, 0.01)
    n = len(s.messages)
    assert call_status(s.fmu.setString, [vr], ["/elsewhere/DISCON.IN"]) == FMI2_ERROR
    text = "\n".join(m[2] for m in s.messages[n:])
    assert "discon_infile (parameter, fixed) can only be set in" in text, text
    got = s.fmu.getString([vr])[0]
    assert (got.decode() if isinstance(got, bytes) else got) == path
    s.free()


def test_the_parameter_beats_the_environment_variable(fmu2, tmp_path, monkeypatch):
    empty = tmp_path / "empty" / "DISCON.IN"
    empty.parent.mkdir()
    empty.write_text("! an empty ROSCO parameter file\n")
    monkeypatch.setenv("CONTROLLER_DISCON_INFILE", str(empty))
    # parameter empty: the environment variable is used, and ROSCO refuses the empty file
    s = _instance(fmu2, "env")
    assert _init(s) == FMI2_ERROR
    assert "aviFAIL = -1" in "\n".join(m[2] for m in s.messages), s.messages
    s.free()
    # parameter given: it wins
    s = _instance(fmu2, "param")
    s.fmu.setString([s.vr["discon_infile"]], [str(_copy_infile(tmp_path / "good"))])
    assert _init(s) == FMI2_OK, s.messages
    s.free()


def test_a_relative_path_is_taken_from_the_current_directory(fmu2, tmp_path, monkeypatch):
    _copy_infile(tmp_path / "run")
    monkeypatch.chdir(tmp_path)
    s = _instance(fmu2, "relative")
    s.fmu.setString([s.vr["discon_infile"]], ["run/DISCON.IN"])
    assert _init(s) == FMI2_OK, s.messages
    s.free()
    s = _instance(fmu2, "missing")
    s.fmu.setString([s.vr["discon_infile"]], ["nowhere/DISCON.IN"])
    assert _init(s) == FMI2_ERROR
    text = "\n".join(m[2] for m in s.messages)
    assert (f"controller parameter file {tmp_path / 'nowhere' / 'DISCON.IN'} does not exist"
            in text), text
    assert 'parameter discon_infile = "nowhere/DISCON.IN"' in text, text
    s.free()


def test_a_missing_library_is_an_error_at_the_end_of_initialization_naming_it(fmu2):
    s = _instance(fmu2, "nolib")
    s.fmu.setString([s.vr["discon_library"]], ["/nonexistent/libdiscon.so"])
    assert _init(s) == FMI2_ERROR
    text = "\n".join(m[2] for m in s.messages)
    assert ("fmi2ExitInitializationMode: controller library /nonexistent/libdiscon.so does not "
            "exist or is not a file") in text, text
    s.free()


def _raw_set_string(s: Slave, vrs, values) -> int:
    """fmi2SetString with raw C values (None is NULL; bytes are passed as they are)."""
    vr_arr = (ctypes.c_uint * len(vrs))(*vrs)
    val_arr = (ctypes.c_char_p * len(values))(*values)
    return call_status(s.fmu.fmi2SetString, s.fmu.component, vr_arr, len(vrs), val_arr)


def test_misuse_is_fmi2error_naming_the_variable_and_sets_nothing(fmu2):
    s = _instance(fmu2, "misuse")
    lib, infile = s.vr["discon_library"], s.vr["discon_infile"]

    def last():
        return s.messages[-1][2] if s.messages else ""

    def value(vr):
        v = s.fmu.getString([vr])[0]
        return v.decode() if isinstance(v, bytes) else v

    # each refusal is fmi2Error and puts the instance in state Error (FMI 2.0 section 2.1.3),
    # where the getters still answer; a restore of the state taken before resumes the run
    saved = [s.fmu.getFMUstate()]

    def back():
        n = len(s.messages)
        assert _raw_set_string(s, [infile], [b"in state Error"]) == FMI2_ERROR
        assert "called in state Error" in s.messages[-1][2], s.messages[n:]
        s.fmu.setFMUstate(saved[0])

    # a NULL element, after a good one: refused, named, and the good one not applied
    assert _raw_set_string(s, [lib, infile], [b"/a/libdiscon.so", None]) == FMI2_ERROR
    assert last() == "fmi2SetString: discon_infile: value[1] is a NULL string"
    assert value(lib) == ""
    back()
    # not UTF-8 (Latin-1 ü)
    assert _raw_set_string(s, [infile], [b"/tmp/Gr\xfc\xdfe/DISCON.IN"]) == FMI2_ERROR
    assert last() == ("fmi2SetString: discon_infile: value is not valid UTF-8 "
                      "(invalid byte at offset 7)")
    back()
    # the length limit, in bytes
    assert _raw_set_string(s, [infile], [b"x" * STRING_MAX_BYTES]) == FMI2_OK
    saved[0] = s.fmu.getFMUstate()
    assert _raw_set_string(s, [infile], [b"y" * (STRING_MAX_BYTES + 1)]) == FMI2_ERROR
    assert last() == (f"fmi2SetString: discon_infile: value of {STRING_MAX_BYTES + 1} bytes is "
                      f"longer than {STRING_MAX_BYTES} bytes")
    assert value(infile) == "x" * STRING_MAX_BYTES
    back()
    # a String setter on a Real, a Real getter on a String, an unknown value reference
    assert _raw_set_string(s, [s.vr["dt"]], [b"0.01"]) == FMI2_ERROR
    assert "variable dt (value reference 100) is of type Real, not String" in last()
    back()
    assert call_status(s.fmu.getReal, [lib]) == FMI2_ERROR
    assert "variable discon_library (value reference 101) is of type String, not Real" in last()
    back()
    assert _raw_set_string(s, [999], [b"a"]) == FMI2_ERROR
    assert last() == "fmi2SetString: unknown value reference 999"
    back()
    # a NULL value array with n > 0
    vr_arr = (ctypes.c_uint * 1)(lib)
    assert call_status(s.fmu.fmi2SetString, s.fmu.component, vr_arr, 1, None) == FMI2_ERROR
    assert last() == "fmi2SetString: value is NULL but its length is 1"
    s.free()


def test_fmi3_set_string_and_misuse(tmp_path):
    _need(FMU3)
    from fmpy.fmi3 import FMU3Slave
    from fmpy.fmi1 import FMICallException

    md = read_model_description(str(FMU3))
    d = extract(str(FMU3))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu = FMU3Slave(guid=md.guid, unzipDirectory=d,
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="three")
    try:
        fmu.instantiate()
        path = str(_copy_infile(tmp_path / "three"))
        fmu.setString([vr["discon_infile"]], [path])
        got = fmu.getString([vr["discon_infile"]])[0]
        assert (got.decode() if isinstance(got, bytes) else got) == path
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        fmu.doStep(0.0, 0.01)
        with pytest.raises(FMICallException):
            fmu.setString([vr["discon_infile"]], ["/elsewhere/DISCON.IN"])
        # the error made the instance Terminated (FMI 3.0 section 2.3.1): fmi3Terminate is refused
        with pytest.raises(FMICallException):
            fmu.terminate()
        fmu.freeInstance()
    finally:
        shutil.rmtree(d, ignore_errors=True)



def _moved_binary_run(fmu2, tmp_path, unzip_dir):
    """Controller.so copied out of the FMU's folder tree and loaded from there (fmpy's
    ``libraryPath``), with ``fmuResourceLocation`` the ``resources`` of ``unzip_dir``: the
    status of initialization and one step, and the log."""
    from fmpy.fmi2 import (FMU2Slave, calloc, fmi2CallbackAllocateMemoryTYPE,
                           fmi2CallbackFreeMemoryTYPE, fmi2CallbackFunctions,
                           fmi2CallbackLoggerTYPE, free)

    md, d = fmu2
    lib = tmp_path / "elsewhere" / "Controller.so"
    lib.parent.mkdir(parents=True)
    shutil.copy(pathlib.Path(d, "binaries", "linux64", "Controller.so"), lib)
    messages = []

    def logger(_env, _name, _status, _category, message):
        messages.append(message.decode(errors="replace"))

    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(logger)
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    fmu = FMU2Slave(guid=md.guid, modelIdentifier=md.coSimulation.modelIdentifier,
                    unzipDirectory=str(unzip_dir), libraryPath=str(lib), instanceName="moved")
    fmu.instantiate(callbacks=callbacks)

    def init_and_step():
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        fmu.doStep(0.0, 0.01)
        fmu.terminate()

    status = call_status(init_and_step)
    fmu.freeInstance()
    fmu.freeLibrary()
    return status, "\n".join(messages)


def test_bundled_files_come_from_the_resource_location_the_importer_names(fmu2, tmp_path):
    # The binary alone elsewhere (its own path leads to no resources/): the bundled ROSCO and
    # DISCON.IN come from the fmuResourceLocation the importer passes (FMI 2.0, fmi2Instantiate).
    _, d = fmu2
    status, log = _moved_binary_run(fmu2, tmp_path / "a", d)
    assert status == FMI2_OK, log
    # A resource location without resources, and none beside the binary: the bundled files are
    # not found, and the error says where it looked.
    empty = tmp_path / "empty"
    empty.mkdir()
    status, log = _moved_binary_run(fmu2, tmp_path / "b", empty)
    assert status == FMI2_ERROR
    assert "the importer named no resources directory that exists" in log, log
    assert str(empty / "resources") in log, log

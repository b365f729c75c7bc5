"""The FMUs pass fmpy's own validation, and their descriptions keep the interface contract."""

import zipfile
import xml.etree.ElementTree as ET

import pytest
from fmpy.validation import validate_fmu

INPUTS = ["Q1", "Q2"]
OUTPUTS = ["delta", "delta_sync", "delta_vib", "M", "alpha_sun", "omega_rotor", "omega_gen"]
DIRECT_FEEDTHROUGH = {"alpha_sun", "delta_sync", "delta_vib"}


def test_validate_fmu_finds_no_problems(fmu_path):
    problems = validate_fmu(str(fmu_path))
    assert problems == [], "\n".join(problems)


@pytest.mark.parametrize("name", ["Gearbox", "Rotor", "Generator"])
def test_every_archive_validates_and_offers_both_interfaces(repo_root, name):
    """fmpy's validation finds nothing, and modelDescription.xml has a <ModelExchange> and a
    <CoSimulation> element for the same model identifier (FMI 2.0 section 2.2.1)."""
    path = repo_root / "target" / "fmu" / f"{name}.fmu"
    problems = validate_fmu(str(path))
    assert problems == [], "\n".join(problems)
    with zipfile.ZipFile(path) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    assert root.tag == "fmiModelDescription" and root.get("fmiVersion") == "2.0"
    me = root.findall("ModelExchange")
    cs = root.findall("CoSimulation")
    assert len(me) == 1 and len(cs) == 1, f"{name}: {len(me)} <ModelExchange>, {len(cs)} <CoSimulation>"
    assert me[0].get("modelIdentifier") == cs[0].get("modelIdentifier") == name
    if name == "Gearbox":
        assert me[0].get("providesDirectionalDerivative") == "true"
        assert cs[0].get("providesDirectionalDerivative") == "true"


def test_contract_names_causality_and_units(model_description):
    by_name = {v.name: v for v in model_description.modelVariables}
    for name in INPUTS:
        v = by_name[name]
        assert (v.causality, v.variability, v.type) == ("input", "continuous", "Real"), name
        assert float(v.start) == 0.0
        assert v.unit == "N.m"
    for name in OUTPUTS:
        v = by_name[name]
        assert (v.causality, v.variability, v.type) == ("output", "continuous", "Real"), name
        assert v.unit, f"{name} has no unit"
    assert by_name["model"].type == "Integer" and int(by_name["model"].start) == 2
    assert by_name["solver"].type == "Integer" and int(by_name["solver"].start) == 1
    assert by_name["preload"].type == "Boolean"
    for k in range(1, 9):
        v = by_name[f"f[{k}]"]
        assert v.causality == "calculatedParameter" and v.unit == "Hz"
    for name in ["i_p", "i_2", "i_3", "N"]:
        assert by_name[name].causality == "calculatedParameter"
    cs = model_description.coSimulation
    assert cs.modelIdentifier == "Gearbox"
    assert cs.canHandleVariableCommunicationStepSize
    assert cs.canInterpolateInputs
    assert cs.maxOutputDerivativeOrder == 1
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate


def test_every_real_has_a_description_and_unit_or_is_dimensionless(model_description):
    dimensionless = {"i_p", "i_2", "i_3", "N"}
    for v in model_description.modelVariables:
        assert v.description, f"{v.name} has no description"
        if v.type == "Real" and v.name not in dimensionless:
            assert v.unit, f"{v.name} has no unit"


def test_model_structure_declares_exactly_the_direct_feedthrough(model_description):
    """Of the inputs, exactly the direct-feedthrough outputs depend on Q1 and Q2 (the other
    dependencies of an output are continuous states, listed for Model Exchange)."""
    deps = {}
    for unknown in model_description.outputs:
        deps[unknown.variable.name] = {d.name for d in (unknown.dependencies or [])}
    assert set(deps) == set(OUTPUTS)
    for name in OUTPUTS:
        expected = set(INPUTS) if name in DIRECT_FEEDTHROUGH else set()
        on_inputs = deps[name] & set(INPUTS)
        assert on_inputs == expected, f"{name} depends on {on_inputs}, expected {expected}"
        others = deps[name] - set(INPUTS)
        assert all(d.startswith("x[") for d in others), f"{name}: {others}"

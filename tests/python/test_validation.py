"""The FMU passes fmpy's own validation, and its description keeps the interface contract."""

from fmpy.validation import validate_fmu

INPUTS = ["Q1", "Q2"]
OUTPUTS = ["delta", "delta_sync", "delta_vib", "M", "alpha_sun", "omega_rotor", "omega_gen"]
DIRECT_FEEDTHROUGH = {"alpha_sun", "delta_sync", "delta_vib"}


def test_validate_fmu_finds_no_problems(fmu_path):
    problems = validate_fmu(str(fmu_path))
    assert problems == [], "\n".join(problems)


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
    deps = {}
    for unknown in model_description.outputs:
        deps[unknown.variable.name] = {d.name for d in (unknown.dependencies or [])}
    assert set(deps) == set(OUTPUTS)
    for name in OUTPUTS:
        expected = set(INPUTS) if name in DIRECT_FEEDTHROUGH else set()
        assert deps[name] == expected, f"{name} depends on {deps[name]}, expected {expected}"

"""The study table: malformed tables are refused naming the field; expansion into cases."""

from __future__ import annotations

import pytest
from conftest import small_study

from drivetrain.study import StudyError, case_seed, parse_study


def _edit(text: str, old: str, new: str) -> str:
    assert old in text, old
    return text.replace(old, new, 1)


BAD = [
    # (old, new, the field the error must name)
    ("speeds = [6.0, 8.0]", "speeds = []", "wind.speeds"),
    ("speeds = [6.0, 8.0]", "speeds = [6.0, -8.0]", "wind.speeds[1]"),
    ("speeds = [6.0, 8.0]", "speeds = [8.0, 6.0]", "wind.speeds"),
    ("speeds = [6.0, 8.0]", 'speeds = [6.0, "8"]', "wind.speeds[1]"),
    ("bin_width = 2.0", "bin_width = 3.0", "wind.bin_width"),
    ('turbulence_class = "B"', 'turbulence_class = "D"', "wind.turbulence_class"),
    ('wind_class = "II"', 'wind_class = "IV"', "wind.wind_class"),
    ("seeds = 2", "seeds = 0", "wind.seeds"),
    ("seeds = 2", "seeds = 2.5", "wind.seeds"),
    ("seeds = 2", "seeds = 2\nsped = 3", "wind.sped"),
    ("length = 3.0", "length = -3.0", "time.length"),
    ("transient = 1.0", "transient = nan", "time.transient"),
    ('master = "libcosim"', 'master = "dymola"', "system.master"),
    ('name = "drivetrain"', 'name = "windfarm"', "system.name"),
    ("k_s = [1.1e9, 0.55e9]", "k_s = []", "variants.k_s"),
    ("k_s = [1.1e9, 0.55e9]", 'k_s = ["stiff"]', "variants.k_s[0]"),
    ("k_s = [1.1e9, 0.55e9]", "k_s = [1.1e9, 1.1e9]", "variants.k_s"),
    (
        'channels = ["gearbox.M", "rotor.Q1", "generator.Q2", "gearbox.omega_rotor"]',
        'channels = ["gearbox.M", "Q1"]',
        "output.channels[1]",
    ),
    (
        'channels = ["gearbox.M", "rotor.Q1", "generator.Q2"]',
        'channels = ["gearbox.M", "gearbox.delta"]',
        "fatigue.channels[1]",
    ),
    ("[fatigue]", "[fatigue]\nwohler_slopes = [3, 0]", "fatigue.wohler_slopes[1]"),
    ("[fatigue]", "[fatigue]\nn_ref = 0", "fatigue.n_ref"),
    ("width = 5e3", "width = 7e3", "ldd.width"),
    ("max = 150e3", "max = -1.0", "ldd.max"),
    ('speed_factor = "gearbox.i_p"', "speed_factor = -2", "ldd.speed_factor"),
    ('speed = "gearbox.omega_rotor"', 'speed = "gearbox.omega_gen"', "ldd.speed"),
    ('name = "small"', "name = 3", "name"),
    ("dt = 0.1", 'dt = 0.1\nmodel = "disc"', "wind.model"),
    ("dt = 0.1", "dt = 0.1\nrotor_grid = 7", "wind.rotor_grid"),
    ("dt = 0.1", 'dt = 0.1\nmodel = "rotor"\nrotor_grid = 2', "wind.rotor_grid"),
    ("dt = 0.1", 'dt = 0.1\nmodel = "rotor"\nrotor_grid = 7.0', "wind.rotor_grid"),
    ("dt = 0.1", 'dt = 0.1\nmodel = "rotor"\nhub_height = 30.0', "wind.hub_height"),
]


@pytest.mark.parametrize(("old", "new", "field"), BAD, ids=[b[2] for b in BAD])
def test_malformed_table_is_refused_naming_the_field(old, new, field):
    with pytest.raises(StudyError) as e:
        parse_study(_edit(small_study(), old, new))
    assert str(e.value).startswith(field + ":"), str(e.value)


def test_missing_section_and_bad_toml():
    text = small_study()
    with pytest.raises(StudyError, match=r"^time: missing"):
        parse_study(text.replace("[time]\nlength = 3.0\ntransient = 1.0\n", ""))
    with pytest.raises(StudyError, match="not valid TOML"):
        parse_study(text + "\n[[[")


BAD_NAMES = [
    ("k_s = [1.1e9, 0.55e9]", "k_x = [1.0]", "variants.k_x"),
    ("k_s = [1.1e9, 0.55e9]", "model = [1.5]", "variants.gearbox.model"),
    ("k_s = [1.1e9, 0.55e9]", "M = [1.0]", "variants.gearbox.M"),
    ("k_s = [1.1e9, 0.55e9]", '"blade.R" = [1.0]', "variants.blade.R"),
    ('"gearbox.omega_rotor"]', '"gearbox.omega_rotor", "gearbox.model"]', "output.channels[4]"),
    ('"gearbox.omega_rotor"]', '"gearbox.omega_rotor", "gearbox.nope"]', "output.channels[4]"),
    ('speed_factor = "gearbox.i_p"', 'speed_factor = "gearbox.i_q"', "ldd.speed_factor"),
]


@pytest.mark.parametrize(("old", "new", "field"), BAD_NAMES, ids=[b[2] for b in BAD_NAMES])
def test_names_are_checked_against_the_fmus(fmu_dir, old, new, field):
    text = _edit(small_study(), old, new)
    parse_study(text)  # well-formed: only the FMUs can tell
    with pytest.raises(StudyError) as e:
        parse_study(text, fmu_dir=fmu_dir)
    assert str(e.value).startswith(field + ":"), str(e.value)


def test_expansion_is_the_full_factorial_with_stable_ids():
    study = parse_study(small_study())
    cases = study.cases()
    assert len(cases) == 2 * 2 * 2
    assert len({c.case_id for c in cases}) == 8
    assert [c.case_id for c in parse_study(small_study()).cases()] == [c.case_id for c in cases]
    # variants of a bin share its seeds; bins and seed indices do not
    seeds = {(c.wind_speed, c.seed_index): set() for c in cases}
    for c in cases:
        seeds[(c.wind_speed, c.seed_index)].add(c.seed)
    assert all(len(s) == 1 for s in seeds.values())
    assert len({next(iter(s)) for s in seeds.values()}) == 4
    assert cases[0].seed == case_seed(7, 6.0, 0)
    assert {c.parameter_dict()["gearbox.k_s"] for c in cases} == {1.1e9, 0.55e9}
    # any change of what a case computes changes its id
    longer = parse_study(small_study(length=4.0)).cases()
    assert not {c.case_id for c in longer} & {c.case_id for c in cases}


def test_variants_are_a_full_factorial_over_parameters():
    text = _edit(
        small_study(),
        "k_s = [1.1e9, 0.55e9]",
        'k_s = [1e9, 2e9]\nmodel = [1, 2]\n"generator.tau" = [0.0, 0.1, 0.2]',
    )
    study = parse_study(text)
    assert len(study.variants) == 12
    assert len(study.cases()) == 2 * 2 * 12
    labels = {v[0] for v in study.variants}
    assert len(labels) == 12
    paths = {p for _, params in study.variants for p, _ in params}
    assert paths == {"gearbox.k_s", "gearbox.model", "generator.tau"}


def test_system_fields_can_be_overridden_and_are_checked():
    text = _edit(small_study(), 'master = "libcosim"', 'master = "libcosim"\nrotor_radius = 40')
    assert parse_study(text).system.rotor_radius == 40.0
    with pytest.raises(StudyError, match=r"^system.rotor_radius:"):
        parse_study(_edit(text, "rotor_radius = 40", "rotor_radius = -1"))
    with pytest.raises(StudyError, match=r"^system.osp:"):
        parse_study(_edit(text, "rotor_radius = 40", "osp = 3"))


def test_the_wind_model_is_part_of_a_case_and_hub_is_the_default():
    hub = [c.case_id for c in parse_study(small_study()).cases()]
    explicit = _edit(small_study(), "dt = 0.1", 'dt = 0.1\nmodel = "hub"')
    assert [c.case_id for c in parse_study(explicit).cases()] == hub
    rotor = parse_study(_edit(small_study(), "dt = 0.1", 'dt = 0.1\nmodel = "rotor"'))
    assert rotor.wind.model == "rotor" and rotor.wind.rotor_grid == 7
    rotor_ids = [c.case_id for c in rotor.cases()]
    assert not set(rotor_ids) & set(hub)
    # the same seeds: the two models see the same turbulence draw per bin and index
    assert [c.seed for c in rotor.cases()] == [c.seed for c in parse_study(small_study()).cases()]
    grid5 = _edit(small_study(), "dt = 0.1", 'dt = 0.1\nmodel = "rotor"\nrotor_grid = 5')
    assert not {c.case_id for c in parse_study(grid5).cases()} & set(rotor_ids)

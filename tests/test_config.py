"""Config validation (sloshride.config_checks): every bad value names its key and what is allowed."""

import copy
import re
from pathlib import Path

import pytest
import yaml

from sloshride import config, config_checks

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = config.load_schema()
#: The schema file read as plain YAML, independently of sloshride.config (no reference inlining, no defaults logic).
RAW_SCHEMA = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())
SHIPPED = yaml.safe_load((ROOT / "config.yaml").read_text())


def test_shipped_and_test_configs_are_valid():
    config_checks.validate(SHIPPED, SCHEMA)
    config_checks.validate(yaml.safe_load((ROOT / "tests/config/test.yaml").read_text()), SCHEMA)


@pytest.mark.parametrize("edit, match", [
    (lambda c: c["fills"].__setitem__(0, 1.2), r"fills\[0\] = 1.2: .*maximum of 1.*strictly between 0 and 1"),
    (lambda c: c["fills"].__setitem__(0, 0.0), r"fills\[0\] = 0.0"),
    (lambda c: c["tank"].__setitem__("radius", -0.3), r"tank.radius = -0.3"),
    (lambda c: c.__setitem__("colour", "red"), r"'colour' was unexpected"),
    (lambda c: c["tank"].__setitem__("radiuss", 1), r"tank: .*'radiuss' was unexpected.*Known keys here: .*density"),
    (lambda c: c["fit"].__setitem__("loss", "lar"), r"fit.loss = 'lar': 'lar' is not one of"),
    (lambda c: c.__setitem__("dataset", "nope"), r"dataset = 'nope' is not a key of datasets; allowed: paper"),
    (lambda c: c["fit"].__setitem__("excitation", "harmonic"), r"fit.excitation = 'harmonic' must name a step"),
    (lambda c: c["datasets"]["paper"].__setitem__("provenance", "guess"), r"'guess' is not one of"),
    (lambda c: c["halfcar"].__setitem__("tyre_contact", "unilaterel"),
     r"halfcar.tyre_contact = 'unilaterel': 'unilaterel' is not one of \['linear', 'unilateral'\]"),
    (lambda c: c["halfcar"].__setitem__("fixed_liquid_inertia", "spin"),
     r"halfcar.fixed_liquid_inertia = 'spin': 'spin' is not one of \['proportional', 'point_mass'\]"),
])
def test_bad_values_name_the_key(edit, match):
    cfg = copy.deepcopy(SHIPPED)
    edit(cfg)
    with pytest.raises(config.ConfigError, match=match):
        config_checks.validate(cfg, SCHEMA)


def test_fixed_liquid_inertia_default_and_values_are_the_libraries():
    from sloshride.vehicle import halfcar
    cfg = copy.deepcopy(SHIPPED)
    del cfg["halfcar"]["fixed_liquid_inertia"]
    assert config.with_defaults(cfg, SCHEMA)["halfcar"]["fixed_liquid_inertia"] == halfcar.DEFAULT_FIXED_LIQUID_INERTIA
    entry = SCHEMA["properties"]["halfcar"]["properties"]["fixed_liquid_inertia"]
    assert tuple(entry["enum"]) == halfcar.FIXED_LIQUID_INERTIAS


def test_defaults_are_filled():
    cfg = copy.deepcopy(SHIPPED)
    del cfg["datasets"]["paper"]["format"]
    filled = config.with_defaults(cfg, SCHEMA)
    assert filled["datasets"]["paper"]["format"] == "auto"
    assert "format" not in cfg["datasets"]["paper"]  # input not modified


def test_road_and_sweep_coherence_default_to_isotropic():
    cfg = copy.deepcopy(SHIPPED)
    del cfg["roads"]["iso_E"]["coherence"], cfg["sweep"]["field"]["coherence"]
    config_checks.validate(cfg, SCHEMA)
    filled = config.with_defaults(cfg, SCHEMA)
    assert filled["roads"]["iso_E"]["coherence"] == "isotropic"
    assert filled["sweep"]["field"]["coherence"] == "isotropic"
    assert "coherence" not in filled["roads"]["bump"]  # the bump branch has no coherence


@pytest.mark.parametrize("where, value", [("roads", "isotropc"), ("roads", 1.5), ("sweep", "coherent"),
                                          ("sweep", -0.1)])
def test_bad_coherence_names_the_key_and_the_allowed_values(where, value):
    cfg = copy.deepcopy(SHIPPED)
    key = "roads.iso_E.coherence" if where == "roads" else "sweep.field.coherence"
    (cfg["roads"]["iso_E"] if where == "roads" else cfg["sweep"]["field"])["coherence"] = value
    with pytest.raises(config.ConfigError, match=rf"{key} = {value!r}: .*isotropic .*independent .*number in \[0, 1\]"):
        config_checks.validate(cfg, SCHEMA)


def test_negative_track_width_names_the_key():
    cfg = copy.deepcopy(SHIPPED)
    cfg["halfcar"].setdefault("vehicle", {})["track_width"] = -0.75
    with pytest.raises(config.ConfigError, match=r"halfcar.vehicle.track_width = -0.75"):
        config_checks.validate(cfg, SCHEMA)


def _object_schemas(node):
    if isinstance(node, dict):
        if "properties" in node:
            yield node
        for value in node.values():
            yield from _object_schemas(value)
    elif isinstance(node, list):
        for value in node:
            yield from _object_schemas(value)


def test_no_key_is_both_required_and_defaulted():
    # a default of a required key never applies: defaults live in the schema, and a key with one is optional
    both = [(key, sorted(node["properties"])[:3]) for node in _object_schemas(RAW_SCHEMA)
            for key in node.get("required", []) if "default" in node["properties"].get(key, {})]
    assert both == []


def _raw_vehicle_defaults() -> dict:
    """halfcar.vehicle defaults read straight from the schema file with yaml."""
    block = RAW_SCHEMA["properties"]["halfcar"]["properties"]["vehicle"]["properties"]
    return {key: sub["default"] for key, sub in block.items()}


def test_the_workflow_schema_is_the_package_schema():
    # one file: the package's schema (read for the defaults) is the workflow's, not a copy of it
    assert config.SCHEMA_PATH.resolve() == (ROOT / "workflow/schemas/config.schema.yaml").resolve()
    assert config.SCHEMA_PATH.parent == (ROOT / "src/sloshride")
    assert '"config.schema.yaml"' in (ROOT / "pyproject.toml").read_text()  # shipped as package data


def test_vehicle_defaults_come_from_the_schema():
    cfg = copy.deepcopy(SHIPPED)
    cfg["halfcar"].pop("vehicle", None)
    config_checks.validate(cfg, SCHEMA)
    assert config.with_defaults(cfg, SCHEMA)["halfcar"]["vehicle"] == _raw_vehicle_defaults()
    assert config.defaults("halfcar.vehicle") == _raw_vehicle_defaults()
    assert _raw_vehicle_defaults()["sprung_mass"] == 103.7  # the paper's Table 7


def test_shipped_configs_do_not_repeat_vehicle_defaults():
    defaults = _raw_vehicle_defaults()
    for path in ("config.yaml", "tests/config/test.yaml"):
        given = yaml.safe_load((ROOT / path).read_text())["halfcar"].get("vehicle", {})
        assert {k: v for k, v in given.items() if defaults.get(k) == v} == {}, path


def test_vehicle_parameters_from_an_empty_mapping_are_the_schema_defaults():
    from dataclasses import MISSING, asdict, fields

    from sloshride.vehicle.halfcar import VehicleParameters

    assert asdict(VehicleParameters.from_config({})) == _raw_vehicle_defaults()
    assert {f.name for f in fields(VehicleParameters)} == set(_raw_vehicle_defaults())  # a field per schema key
    assert all(f.default is MISSING and f.default_factory is MISSING for f in fields(VehicleParameters))
    v = VehicleParameters.from_config({"sprung_mass": 150.0}, suspension_damping=0.0)
    assert (v.sprung_mass, v.suspension_damping) == (150.0, 0.0)
    assert v.tyre_stiffness == _raw_vehicle_defaults()["tyre_stiffness"]
    with pytest.raises(ValueError, match=r"halfcar.vehicle: unknown key\(s\) sprung_mas; allowed: sprung_mass"):
        VehicleParameters.from_config({"sprung_mas": 1.0})


def test_defaults_of_an_unknown_block_name_the_known_keys():
    with pytest.raises(ValueError, match=r"'halfcar.vehicel': no config block 'vehicel' in halfcar; known: sources"):
        config.defaults("halfcar.vehicel")


@pytest.mark.parametrize(("edit", "message"), [
    (lambda c: c.setdefault("validation", {}).setdefault("bench", {}).update(excitation="sine"),
     "validation.bench.excitation = 'sine' is not a key of excitations"),
    (lambda c: c["sweep"]["field"].update(batches=10_000), "sweep.field.batches:"),
    (lambda c: c["sweep"]["field"].update(vehicle={"track_width": [0.7, 0.8]}),
     "sweep.field.vehicle.track_width is varied"),
    (lambda c: c["coupled"].update(fills=[0.1, 0.45]), "coupled.fills[1] = 0.45 is not a configured fill"),
    (lambda c: c["coupled"].update(two_way=["bump/fill_0.300"]), "coupled.two_way[0] = 'bump/fill_0.300'"),
    (lambda c: c["coupled"].update(two_way=["bump/fill_0.100"],
                                   case_overrides={"bump/fill_0.500": {"relaxation": 0.4}}),
     "coupled.case_overrides.bump/fill_0.500: not a two-way case"),
    (lambda c: c["coupled"]["resolution"].update(cases=["bump/fill_0.300"]),
     "coupled.resolution.cases[0] = 'bump/fill_0.300'"),
    (lambda c: c["coupled"]["resolution"]["variants"].update(probe={"motion_scale": 1.01, "cases": ["iso_E/x"]}),
     "coupled.resolution.variants.probe.cases[0] = 'iso_E/x'"),
    (lambda c: c["coupled"].setdefault("rollover", {}).update(manoeuvre="swerve"),
     "coupled.rollover.manoeuvre = 'swerve' is not a key of manoeuvres"),
    (lambda c: c["coupled"].setdefault("rollover", {}).update(manoeuvre="headland_turn_iso_E_slope"),
     "the CFD check needs a manoeuvre on a flat, level road (manoeuvres.headland_turn_iso_E_slope has slope = 5.0"),
    (lambda c: c["coupled"].setdefault("rollover", {}).update(fills=[0.4]),
     "coupled.rollover.fills[0] = 0.4 is not in rollover.fills"),
    (lambda c: c["coupled"].setdefault("rollover", {}).update(source="cfd"),
     "coupled.rollover.source = 'cfd' is not a key of halfcar.sources"),
    (lambda c: c["coupled"].setdefault("rollover", {}).update(two_way=["path_change/fill_0.900"]),
     "coupled.rollover.two_way[0] = 'path_change/fill_0.900' is not a rollover CFD case"),
])
def test_cross_checks_live_in_config_validate(edit, message):
    # every config check is in sloshride.config_checks.validate (common.smk only calls it)
    cfg = copy.deepcopy(SHIPPED)
    edit(cfg)
    with pytest.raises(config.ConfigError, match=re.escape(message)):
        config_checks.validate(cfg, SCHEMA)


def test_from_block_fills_a_settings_dataclass_from_the_schema_and_names_what_is_missing():
    from dataclasses import dataclass

    @dataclass(frozen=True)
    class Tank:
        radius: float
        length: float
        density: float

    tank = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())["properties"]["tank"]
    assert config.from_block(Tank, "tank", {"length": 2.0}) == Tank(tank["properties"]["radius"]["default"], 2.0,
                                                                     tank["properties"]["density"]["default"])

    @dataclass(frozen=True)
    class Wider(Tank):
        wall: float  # a field added to the dataclass but not to the schema

    with pytest.raises(ValueError, match=r"tank: no value given and no default in .*config.schema.yaml for wall"):
        config.from_block(Wider, "tank")
    assert config.from_block(Wider, "tank", wall=0.01).wall == 0.01


def test_coupled_case_overrides_reject_unknown_settings():
    cfg = copy.deepcopy(SHIPPED)
    cfg["coupled"]["case_overrides"] = {"bump/fill_0.500": {"relax": 0.4}}
    with pytest.raises(config.ConfigError, match="coupled.case_overrides"):
        config_checks.validate(cfg, SCHEMA)

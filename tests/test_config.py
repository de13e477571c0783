"""Config validation: every bad value names its key and what is allowed."""

import copy
from pathlib import Path

import pytest
import yaml

from sloshride import config

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = config.load_schema(ROOT / "workflow/schemas/config.schema.yaml")
SHIPPED = yaml.safe_load((ROOT / "config.yaml").read_text())


def test_shipped_and_test_configs_are_valid():
    config.validate(SHIPPED, SCHEMA)
    config.validate(yaml.safe_load((ROOT / "tests/config/test.yaml").read_text()), SCHEMA)


@pytest.mark.parametrize("edit, match", [
    (lambda c: c["fills"].__setitem__(0, 1.2), r"fills\[0\] = 1.2: .*maximum of 1.*strictly between 0 and 1"),
    (lambda c: c["fills"].__setitem__(0, 0.0), r"fills\[0\] = 0.0"),
    (lambda c: c["tank"].__setitem__("radius", -0.3), r"tank.radius = -0.3"),
    (lambda c: c.__setitem__("colour", "red"), r"'colour' was unexpected"),
    (lambda c: c["tank"].__setitem__("radiuss", 1), r"tank: .*'radiuss' was unexpected.*Known keys here: density"),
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
        config.validate(cfg, SCHEMA)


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
    config.validate(cfg, SCHEMA)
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
        config.validate(cfg, SCHEMA)


def test_negative_track_width_names_the_key():
    cfg = copy.deepcopy(SHIPPED)
    cfg["halfcar"]["vehicle"]["track_width"] = -0.75
    with pytest.raises(config.ConfigError, match=r"halfcar.vehicle.track_width = -0.75"):
        config.validate(cfg, SCHEMA)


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
    raw = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())
    both = [(key, sorted(node["properties"])[:3]) for node in _object_schemas(raw) for key in node.get("required", [])
            if "default" in node["properties"].get(key, {})]
    assert both == []


def test_vehicle_defaults_come_from_the_schema():
    cfg = copy.deepcopy(SHIPPED)
    cfg["halfcar"]["vehicle"] = {}
    config.validate(cfg, SCHEMA)
    vehicle = config.with_defaults(cfg, SCHEMA)["halfcar"]["vehicle"]
    assert vehicle == SHIPPED["halfcar"]["vehicle"]  # the shipped config states the schema's Table 7 values


@pytest.mark.parametrize(("edit", "message"), [
    (lambda c: c.setdefault("validation", {}).setdefault("bench", {}).update(excitation="sine"),
     "validation.bench.excitation = 'sine' is not a key of excitations"),
    (lambda c: c["sweep"]["field"].update(batches=10_000), "sweep.field.batches:"),
    (lambda c: c["sweep"]["field"].update(vehicle={"track_width": [0.7, 0.8]}),
     "sweep.field.vehicle.track_width is varied"),
])
def test_cross_checks_live_in_config_validate(edit, message):
    # every config check is in sloshride.config.validate (common.smk only calls it)
    cfg = copy.deepcopy(SHIPPED)
    edit(cfg)
    with pytest.raises(config.ConfigError, match=message.replace(".", r"\.").replace("(", r"\(")):
        config.validate(cfg, SCHEMA)

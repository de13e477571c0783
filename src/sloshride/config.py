"""The config schema and its defaults: the low layer every stage, ``vehicle`` and ``cfd`` read settings from.

The schema ``workflow/schemas/config.schema.yaml`` (:data:`SCHEMA_PATH`, the package's link to it; a build
copies it into the package as package data, so an installed sloshride has it) is the one place where a
default is written:
:func:`defaults` reads a block's defaults from it (``sloshride defaults halfcar.vehicle`` prints them),
:func:`from_block` builds a settings dataclass from a block and them, and :func:`with_defaults` fills a
config with them.

This module imports no other sloshride module. Validating a whole config (the schema and the checks across
keys, some of which know the stages) is :mod:`sloshride.config_checks`, above the stages; it raises
:class:`ConfigError`.
"""

from __future__ import annotations

import copy
import dataclasses
import functools
from collections.abc import Mapping
from pathlib import Path
from typing import TypeVar

import yaml

#: The config schema (JSON Schema in YAML): every key, its allowed values and its default. In the repository
#: a link to workflow/schemas/config.schema.yaml; in a built package the file itself (pyproject package-data).
SCHEMA_PATH = Path(__file__).with_name("config.schema.yaml")

#: Parameter sources made by the pipeline itself, not from a dataset (results/parameters/<name>.nc).
RESERVED_SOURCES = ("theory", "paper_table4")

#: `datasets.<name>.excitations` entry of files that hold only a free decay (no recorded excitation).
FREE_DECAY = "free_decay"


class ConfigError(ValueError):
    """Invalid configuration; the message lists every problem found."""


def _resolve_refs(schema: Mapping, root: Mapping) -> Mapping:
    """Inline local ``$ref`` so that error.schema carries the referenced description."""
    if isinstance(schema, Mapping):
        if "$ref" in schema:
            target = root
            for part in schema["$ref"].lstrip("#/").split("/"):
                target = target[part]
            merged = {**_resolve_refs(target, root), **{k: v for k, v in schema.items() if k != "$ref"}}
            return merged
        return {k: _resolve_refs(v, root) for k, v in schema.items()}
    if isinstance(schema, list):
        return [_resolve_refs(v, root) for v in schema]
    return schema


def load_schema(path: str | Path = SCHEMA_PATH) -> dict:
    """Read the YAML schema (default: the package's, :data:`SCHEMA_PATH`) and inline its local references."""
    raw = yaml.safe_load(Path(path).read_text())
    return _resolve_refs(raw, raw)


@functools.cache
def _package_schema() -> dict:
    return load_schema(SCHEMA_PATH)


def block_schema(key: str, schema: Mapping | None = None) -> Mapping:
    """The schema of the config block `key` (dotted, e.g. ``"halfcar.vehicle"``; ``""`` the whole config).

    `schema` defaults to the package's. A ``ValueError`` names the first unknown part and the known keys there.
    """
    node = _package_schema() if schema is None else schema
    done = []
    for part in filter(None, key.split(".")):
        props = node.get("properties", {})
        if part not in props:
            where = ".".join(done) or "the top level"
            raise ValueError(f"{key!r}: no config block {part!r} in {where}; known: {', '.join(props) or '(none)'}")
        node = props[part]
        done.append(part)
    return node


def defaults(key: str, schema: Mapping | None = None) -> dict:
    """Every default the schema gives inside the config block `key` (:func:`block_schema`), nested blocks too.

    E.g. ``defaults("halfcar.vehicle")["sprung_mass"]`` is the schema's sprung mass (the paper's Table 7).
    """
    return with_defaults({}, block_schema(key, schema))


_Settings = TypeVar("_Settings")


def from_block(cls: type[_Settings], key: str, settings: Mapping[str, object] | None = None,
               **overrides: object) -> _Settings:
    """The dataclass `cls` built from `settings` (the config block `key`, any key may be left out) and `overrides`.

    Each field neither gives takes the schema's default for ``key.<field>`` (:func:`defaults`): a dataclass of
    settings declares its fields without literal defaults, so a default is written once, in the schema. A key
    that is not a field is a ``ValueError`` naming it and the fields; so is a field the schema has no default for.
    """
    given = {**(settings or {}), **overrides}
    names = [f.name for f in dataclasses.fields(cls)]
    unknown = sorted(set(given) - set(names))
    if unknown:
        raise ValueError(f"{key}: unknown key(s) {', '.join(unknown)}; allowed: {', '.join(names)}")
    values = {**defaults(key), **given}
    missing = [name for name in names if name not in values]
    if missing:
        raise ValueError(f"{key}: no value given and no default in {SCHEMA_PATH} for {', '.join(missing)}")
    return cls(**{name: values[name] for name in names})


def with_defaults(instance: object, schema: Mapping) -> object:
    """Copy of `instance` with every missing key that has a schema ``default`` filled in."""
    if not isinstance(instance, Mapping):
        return instance
    for branch in schema.get("oneOf", []):  # a oneOf over {type: const}: the branch of the instance's type
        if branch.get("properties", {}).get("type", {}).get("const", object()) == instance.get("type"):
            return with_defaults(instance, branch)
    props = schema.get("properties", {})
    extra = schema.get("additionalProperties")
    out = {}
    for key, value in instance.items():
        sub = props.get(key, extra if isinstance(extra, Mapping) else {})
        out[key] = with_defaults(value, sub)
    for key, sub in props.items():
        if key not in out and "default" in sub:
            out[key] = with_defaults(copy.deepcopy(sub["default"]), sub)
    return out

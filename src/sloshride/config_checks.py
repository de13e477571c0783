"""Whole-config validation: the schema, then the checks across keys, some of which know the stages.

The top of the package's import graph, next to :mod:`sloshride.cli`: it imports the stages whose rules it
checks (:mod:`sloshride.stages.sweep`, :mod:`sloshride.stages.coupled_study`,
:mod:`sloshride.stages.rollover_cfd`) and nothing below imports it.
The workflow (workflow/rules/common.smk) calls :func:`validate` before any job, ``sloshride check`` calls it
on a file; the physics reads its settings from the low :mod:`sloshride.config` (schema and defaults) alone.

Each error names the config key (``fills[8]``, ``tank.radius``), the bad
value and what is allowed (the schema's own description), e.g.::

    config.yaml: fills[8] = 1.2 is not allowed: must be below 1.
    Allowed: fill level as a fraction, liquid depth / tank height (a circular tank's diameter), strictly
    between 0 and 1
"""

from __future__ import annotations

from collections.abc import Mapping

import jsonschema

from . import section
from .cfd import case as cfd_case
from .config import FREE_DECAY, RESERVED_SOURCES, ConfigError, with_defaults
from .stages import rollover_cfd, shapes, sweep
from .stages.coupled_study import case_key, check_cases
from .tank import Tank, tank_with_section
from .vehicle import manoeuvres


def _key(path) -> str:
    out = ""
    for part in path:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out or "(top level)"


def _describe(error: jsonschema.ValidationError) -> str:
    schema = error.schema if isinstance(error.schema, Mapping) else {}
    allowed = schema.get("description")
    if error.validator == "additionalProperties":
        known = sorted(error.schema.get("properties", {}))
        return f"{error.message}. Known keys here: {', '.join(known) or '(user-named entries)'}"
    if error.validator == "enum":
        return f"{error.instance!r} is not one of {error.validator_value}"
    text = error.message
    return f"{text}. Allowed: {allowed}" if allowed else text


def validate(config: Mapping, schema: Mapping, *, source: str = "config.yaml") -> None:
    """Raise :class:`ConfigError` listing every schema violation and cross-reference problem."""
    validator = jsonschema.Draft202012Validator(schema)
    problems = []
    for err in sorted(validator.iter_errors(config), key=lambda e: list(map(str, e.absolute_path))):
        if err.validator == "oneOf" and err.context:
            err = _matching_alternative(err)
        value = f" = {err.instance!r}" if not isinstance(err.instance, (dict, list)) else ""
        problems.append(f"{source}: {_key(err.absolute_path)}{value}: {_describe(err)}")
    if not problems:
        problems += _cross_checks(with_defaults(config, schema), source, schema)
    if problems:
        raise ConfigError("\n".join(problems))


def _matching_alternative(err: jsonschema.ValidationError) -> jsonschema.ValidationError:
    """For a oneOf over {type: const}, the error of the alternative whose `type` the user wrote."""
    branches: dict[int, list] = {}
    for sub in err.context:
        branches.setdefault(sub.relative_schema_path[0], []).append(sub)
    for subs in branches.values():
        if not any(list(s.relative_path) == ["type"] for s in subs):
            return subs[0]
    kinds = [b.get("properties", {}).get("type", {}).get("const") for b in err.validator_value]
    err.message = f"type must be one of {kinds}"
    return err


def validation_settings(config: Mapping, schema: Mapping) -> dict:
    """config `validation:` with every schema default filled in; the block and its parts may be absent."""
    given = config.get("validation", {})
    seeded = {**given, "bench": dict(given.get("bench", {})), "equivalent": dict(given.get("equivalent", {}))}
    return with_defaults(seeded, schema["properties"]["validation"])


def _validation_checks(config: Mapping, source: str, schema: Mapping) -> list[str]:
    """Excitations and parameter sources named by `validation:` exist."""
    settings, problems = validation_settings(config, schema), []
    named = [("validation.bench.excitation", settings["bench"]["excitation"])]
    named += [(f"validation.equivalent.excitations[{i}]", e)
              for i, e in enumerate(settings["equivalent"]["excitations"])]
    for key, name in named:
        if name not in config["excitations"]:
            problems.append(f"{source}: {key} = {name!r} is not a key of excitations; "
                            f"allowed: {', '.join(config['excitations'])}")
    known = [*RESERVED_SOURCES, *config["datasets"]]
    for i, name in enumerate(settings["equivalent"]["sources"]):
        if name not in known:
            problems.append(f"{source}: validation.equivalent.sources[{i}] = {name!r} is not a parameter "
                            f"source; allowed: {', '.join(known)}")
    return problems


def _sweep_checks(config: Mapping, source: str) -> list[str]:
    """Every sweep's batch count fits its road cases, its vehicle design points can run, its sources exist."""
    problems = []
    for name, spec in config.get("sweep", {}).items():
        try:
            sweep.batch_slices(len(sweep.road_cases(spec)), spec["batches"])
        except ValueError as err:
            problems.append(f"{source}: sweep.{name}.batches: {err}")
        try:
            sweep.check_design(spec, name=name)
        except ValueError as err:
            problems.append(f"{source}: {err}")
        try:
            sweep.check_sources(spec, name=name, allowed=list(config["halfcar"]["sources"]))
        except ValueError as err:
            problems.append(f"{source}: {err}")
    return problems


def _coupled_checks(config: Mapping, source: str) -> list[str]:
    """The coupled cases' fills and roads are configured; two-way cases and their overrides are cases."""
    c = config.get("coupled")
    if not c:
        return []
    try:
        cases = check_cases(c["fills"], c["roads"], configured_fills=config["fills"],
                            configured_roads=list(config["roads"]))
    except ValueError as err:
        return [f"{source}: {err}"]
    names = [case_key(road, fill) for fill, road in cases]
    problems = [f"{source}: coupled.two_way[{i}] = {key!r} is not a coupled case; allowed: {', '.join(names)}"
                for i, key in enumerate(c["two_way"]) if key not in names]
    two_way = [*c["two_way"], *c["rollover"]["two_way"]]
    problems += [f"{source}: coupled.case_overrides.{key}: not a two-way case; allowed (coupled.two_way, "
                 f"coupled.rollover.two_way): {', '.join(two_way)}" for key in c["case_overrides"]
                 if key not in two_way]
    problems += _rollover_cfd_checks(config, source)
    problems += [f"{source}: coupled.resolution.cases[{i}] = {key!r} is not a coupled case; allowed: "
                 f"{', '.join(names)}" for i, key in enumerate(c["resolution"]["cases"]) if key not in names]
    problems += [f"{source}: coupled.resolution.variants.{v}.cases[{i}] = {key!r} is not a coupled case; "
                 f"allowed: {', '.join(names)}" for v, spec in c["resolution"]["variants"].items()
                 for i, key in enumerate(spec.get("cases", [])) if key not in names]
    return problems


def _rollover_cfd_checks(config: Mapping, source: str) -> list[str]:
    """``coupled.rollover``: a flat-road manoeuvre, fills of ``rollover.fills``, a half-car source, its own cases."""
    r = config["coupled"]["rollover"]
    name, specs = r["manoeuvre"], config.get("manoeuvres", {})
    if name not in specs:
        return [f"{source}: coupled.rollover.manoeuvre = {name!r} is not a key of manoeuvres; allowed: "
                f"{', '.join(specs)}"]
    problems = []
    try:
        rollover_cfd.check_manoeuvre(name, specs[name])
    except ValueError as err:
        problems.append(f"{source}: {err}")
    fills = config["rollover"]["fills"]
    problems += [f"{source}: coupled.rollover.fills[{i}] = {f!r} is not in rollover.fills; allowed: "
                 f"{', '.join(f'{x:g}' for x in fills)}" for i, f in enumerate(r["fills"]) if f not in fills]
    sources = config["halfcar"]["sources"]
    if r["source"] not in sources:
        problems.append(f"{source}: coupled.rollover.source = {r['source']!r} is not a key of halfcar.sources; "
                        f"allowed: {', '.join(sources)}")
    names = [rollover_cfd.case_key(name, f) for f in r["fills"]]
    problems += [f"{source}: coupled.rollover.two_way[{i}] = {key!r} is not a rollover CFD case; allowed: "
                 f"{', '.join(names)}" for i, key in enumerate(r["two_way"]) if key not in names]
    return problems


def _tank_section_checks(config: Mapping, source: str, schema: Mapping) -> list[str]:
    """The section every ride stage reads is `tank`'s: the run's dataset and each ``halfcar.sources`` dataset
    must hold it (no ``section`` key, or one of the same section); a non-circular tank excludes what exists
    only for the paper's circular tank (:func:`_circular_only_checks`)."""
    datasets, sections = config["datasets"], config["shapes"]["sections"]
    try:
        tank = Tank(**config["tank"])
    except ValueError:
        return []  # reported by section.config_checks
    problems = [f"{source}: datasets.{name}.section = {ds['section']!r} is not a key of shapes.sections; allowed: "
                f"{', '.join(sections)}" for name, ds in datasets.items()
                if ds.get("section") is not None and ds["section"] not in sections]
    used = [n for n in dict.fromkeys([config["dataset"], *config["halfcar"]["sources"]]) if n in datasets]
    for name in used:
        own = datasets[name].get("section")
        if own in sections and not shapes.same_section(tank_with_section(config, own, key=f"datasets.{name}.section"),
                                                       tank):
            problems.append(f"{source}: datasets.{name}.section = {own!r} is not the section of `tank` "
                            f"(shape {tank.shape or 'circular'!r}): the run's dataset and the halfcar.sources "
                            "datasets must hold the tank's section; allowed: a dataset without `section` or with "
                            "that of `tank`; compare other sections with shapes.cfd")
    return problems if tank.circular else problems + _circular_only_checks(config, source, schema, tank, used)


def _circular_only_checks(config: Mapping, source: str, schema: Mapping, tank: Tank, used: list[str]) -> list[str]:
    """What a non-circular `tank` cannot use: the ``paper_table4`` source, a synthetic reconstruction of the
    paper's moments among the `used` datasets, and the coupled CFD reference (its cases and data are circular)."""
    why = (f"tank.shape = {tank.shape!r}, tank.compartments = {tank.compartments!r}: not the paper's circular tank "
           "without walls, which")
    paper = [f"halfcar.sources.{n}" for n, spec in config["halfcar"]["sources"].items()
             if spec.get("method") == "paper_table4"]
    paper += ["validation.equivalent.sources"] * ("paper_table4" in validation_settings(config, schema)["equivalent"][
        "sources"])
    problems = [f"{source}: {key}: {why} the paper's Table 4 describes; allowed: theory or a dataset of this "
                "section" for key in paper]
    problems += [f"{source}: datasets.{n}: {why} its synthetic reconstruction of the paper's moments assumes; "
                 "allowed: a dataset of this section (CFD of the tank)" for n in used if "synthetic" in config[
                     "datasets"][n]]
    if "coupled" in config:
        problems.append(f"{source}: coupled: {why} the coupled CFD-vehicle reference meshes (its committed data "
                        "are circular); allowed: no `coupled` block for this tank")
    return problems


def _cross_checks(config: Mapping, source: str, schema: Mapping) -> list[str]:
    """Checks the schema cannot express (names that must be keys of other blocks); `config` has its defaults."""
    problems = _validation_checks(config, source, schema) + _sweep_checks(config, source) + _coupled_checks(
        config, source)
    problems += section.config_checks(config, source)
    problems += shapes.config_problems(config, source)
    problems += manoeuvres.config_problems(config, source)
    problems += cfd_case.config_problems(config, source)
    datasets, excitations = config["datasets"], config["excitations"]
    if config["dataset"] not in datasets:
        problems.append(f"{source}: dataset = {config['dataset']!r} is not a key of datasets; "
                        f"allowed: {', '.join(datasets)}")
    problems += _tank_section_checks(config, source, schema)
    for name, ds in datasets.items():
        if name in RESERVED_SOURCES:
            problems.append(f"{source}: datasets.{name}: the name is reserved for a built-in parameter source; "
                            f"rename the dataset (reserved: {', '.join(RESERVED_SOURCES)})")
        for exc in ds.get("excitations", ["step"]):
            if exc not in excitations and exc != FREE_DECAY:
                problems.append(f"{source}: datasets.{name}.excitations: {exc!r} is not a key of "
                                f"excitations; allowed: {', '.join(excitations)} or {FREE_DECAY}")
    for name in config.get("halfcar", {}).get("sources", {}):
        if name not in datasets and name not in RESERVED_SOURCES:
            problems.append(f"{source}: halfcar.sources.{name}: not a dataset nor a built-in source; "
                            f"allowed: {', '.join([*RESERVED_SOURCES, *datasets])}")
    drain = config.get("drain", {})
    if drain and drain["source"] not in config["halfcar"]["sources"]:
        problems.append(f"{source}: drain.source = {drain['source']!r} is not a key of halfcar.sources; "
                        f"allowed: {', '.join(config['halfcar']['sources'])}")
    for name, sc in drain.get("scenarios", {}).items():
        if ("final_fill" in sc) == ("duration" in sc):
            problems.append(f"{source}: drain.scenarios.{name}: give exactly one of final_fill and duration")
        if sc["road"] not in config["roads"]:
            problems.append(f"{source}: drain.scenarios.{name}.road = {sc['road']!r} is not a key of roads; "
                            f"allowed: {', '.join(config['roads'])}")
        if "final_fill" in sc and sc["final_fill"] > sc["initial_fill"]:
            problems.append(f"{source}: drain.scenarios.{name}: final_fill {sc['final_fill']} is above "
                            f"initial_fill {sc['initial_fill']}; a spraying tank only empties")
    fit_exc = config["fit"]["excitation"]
    if fit_exc not in excitations or excitations[fit_exc]["type"] != "step":
        steps = [k for k, v in excitations.items() if v["type"] == "step"]
        problems.append(f"{source}: fit.excitation = {fit_exc!r} must name a step excitation; "
                        f"allowed: {', '.join(steps)}")
    return problems

"""``sloshride inspect FILE...`` describes moment files; ``sloshride defaults [BLOCK]`` prints config defaults;
``sloshride check [CONFIG]`` validates a config file.

``inspect``: for each file (or OpenFOAM ``postProcessing/<name>`` directory), the detected format, the
columns, the time range and step statistics, the restarts, runs and joins found, the centre of moments
(CofR) the header names, and a ``datasets:`` snippet for config.yaml. ``inspect --section FILE``: a tank
cross-section of your own, a CSV/whitespace table of ``y z`` vertices (m, tank frame, lowest at z = 0),
checked (a self-intersecting outline is an error naming the line) and described, with the
``shapes.sections`` snippet that compares it (docs/running.md, "Your own tank section").

``defaults``: the defaults of one config block (dotted, e.g. ``halfcar.vehicle``; none: the whole config),
as YAML with each key's description, read from the schema (:data:`sloshride.config.SCHEMA_PATH`), the one
place they are written.

``check``: the validation the workflow runs before any job (:func:`sloshride.config_checks.validate`: the
schema, then the checks across keys) on a config file (default ``config.yaml``); every problem on one line
naming the key and what is allowed, exit status 1 if there is one.

Run as ``sloshride <command>`` or ``python -m sloshride.cli <command>``.
"""

from __future__ import annotations

import argparse
import re
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import yaml

from . import config, config_checks, io, section

EXCITATION_WORDS = ("step", "harmonic", "free_decay")

#: Suggested resampling steps (s): each divides 0.1 s, the step excitation of config.yaml.
GRID_STEPS = (1e-4, 2e-4, 5e-4, 1e-3, 2e-3, 5e-3, 1e-2, 2e-2, 5e-2)


def _suggest_pattern(path: Path, name: str) -> tuple[str, str | None]:
    """A `moments` pattern from the path: a 0.xyz fill -> {fill}, an excitation word -> {excitation}."""
    text = path.as_posix()
    fill = re.search(r"(?<![\d.])0\.\d{3}(?!\d)", text)
    parts = text.split("/")
    exc = next((p for p in parts if p in EXCITATION_WORDS), None)
    if fill and exc:
        pattern = "/".join("{excitation}" if p == exc else p for p in parts)
        return pattern.replace(fill.group(0), "{fill}"), None
    suffix = path.suffix if path.is_file() else ""
    return (f"data/raw/{name}/{{excitation}}/fill_{{fill}}{suffix or ('' if path.is_dir() else '.txt')}",
            f"copy {path} (one file per excitation and fill) to the place this pattern names")


def _steps(time: np.ndarray) -> tuple[str, float, bool]:
    dt = np.diff(time)
    med = float(np.median(dt))
    uniform = float(dt.max() - dt.min()) <= 1e-6 * med
    return (f"{dt.size} steps: min {dt.min():.6g} s, median {med:.6g} s, max {dt.max():.6g} s"
            f" ({'uniform' if uniform else 'not uniform'})"), med, uniform


def inspect_one(path: Path, *, name: str, series: str | None = None, run: str | int | None = None) -> str:
    """The report on one file (see the module docstring); raises io.InputError where the file cannot be read."""
    out = [f"== {path}"]
    labels = []
    if path.is_file() and io.detect_format(path, path.open(errors="replace").readline()) == "fluent-xy":
        labels = io.xy_series_labels(path.read_text(errors="replace").splitlines())
        if series is None and len(labels) > 1:
            out.append(f"Fluent XY file with {len(labels)} series: {', '.join(labels)}; each below "
                       "(pick one with `series:`)")
            return "\n".join(out + [inspect_one(path, name=name, series=s, run=run) for s in labels])
    settings: dict[str, object] = {}
    try:
        hist = io.read_history(path, series=series, run=run)
    except io.InputError as err:
        if "second run" not in str(err):
            raise
        out.append(f"several runs appended: {err}")
        run = "last"
        hist = io.read_history(path, series=series, run=run)
    settings["format"] = hist.fmt
    if series is not None:
        settings["series"] = series
    if hist.runs > 1:
        settings["run"] = run
    generation = f" ({hist.generation})" if hist.fmt == "openfoam" else ""
    kind = {"moment": "moments", "force": "forces", "forces": "forces and moments"}.get(hist.kind or "", "")
    out.append(f"format: {hist.fmt}{generation}" + (f", holds {kind}" if kind else ""))
    if len(hist.files) > 1:
        out.append(f"files joined: {len(hist.files)}")
    out.append(f"columns: {', '.join(hist.columns)}")
    time = hist.data[:, hist.time_index]
    out.append(f"time: {time[0]:.6g} s to {time[-1]:.6g} s, {time.size} rows")
    steps, med, uniform = _steps(time)
    out.append(f"steps: {steps}")
    out.append(f"runs: {hist.runs}" + ("" if hist.runs == 1 else f" (the snippet keeps run = {run!r})"))
    for note in hist.notes:
        out.append(f"note: {note}")
    out.append(f"CofR (centre of moments in the header): {hist.centre if hist.centre is not None else 'none'}")
    settings["time_column"] = hist.columns[hist.time_index]
    try:
        s = io.read_series(path, series=series, run=run)
        settings["moment_column"] = s.column
        out.append(f"moment column (automatic): {s.column}, from {s.value.min():.6g} to {s.value.max():.6g}")
    except io.InputError as err:
        out.append(f"moment column: not found: {err}")
        settings["moment_column"] = "<name of the moment column>"
    pattern, todo = _suggest_pattern(path, name)
    out.append("")
    out.append("datasets:   # paste under config.yaml `datasets:`; keys: workflow/schemas/config.schema.yaml")
    out.append(f"  {name}:")
    out.append("    description: >-")
    out.append("      <what the data are: solver, mesh, who made them, where they come from>")
    out.append("    provenance: cfd           # or measured; synthetic if not real")
    out.append(f'    moments: "{pattern}"' + (f"   # {todo}" if todo else "   # relative to the project directory"))
    for key, value in settings.items():
        out.append(f"    {key}: {value}")
    out.append("    moment_sign: 1.0          # -1.0 if a positive moment tips the tank towards -y")
    if hist.centre is not None:
        out.append(f"    moment_about: bottom_centre   # the header's CofR is {hist.centre} (mesh coordinates): "
                   "set axis, or [y, z] in the tank frame, if that is not the tank bottom centre")
    if not uniform:
        grid = max((g for g in GRID_STEPS if g <= med), default=GRID_STEPS[0])
        out.append(f"    resample_dt: {grid:g}         # steps not uniform: a grid step that divides the step "
                   "excitation's duration")
    word = next((p for p in path.as_posix().split("/") if p in EXCITATION_WORDS), "step")
    out.append(f"    excitations: [{word}]       # the excitations you have files for; "
               "[free_decay] for a free decay only")
    return "\n".join(out)


def section_report(path: Path, *, name: str) -> str:
    """Geometry of a polygon section read from `path` (rows ``y z``, m) and its config snippet."""
    rows = []
    for i, line in enumerate(path.read_text().splitlines(), start=1):
        text = line.split("#")[0].replace(",", " ").split()
        if not text:
            continue
        try:
            y, z = (float(v) for v in text)
        except ValueError:
            raise io.InputError(path, f"expected two numbers 'y z' (m), got {line.strip()!r}", line=i) from None
        rows.append((i, [y, z]))
    try:
        sec = section.polygon([v for _, v in rows])
    except ValueError as err:
        hit = re.search(r"edges (\d+) and (\d+)", str(err))
        where = f" (lines {rows[int(hit.group(1))][0]} and {rows[int(hit.group(2))][0]})" if hit else ""
        raise io.InputError(path, f"{err}{where}") from None
    lo, hi = sec.extent(0)
    out = [f"== {path}", f"polygon section: {len(rows)} vertices, width {hi - lo:.6g} m (y from {lo:.6g} to "
           f"{hi:.6g}), height {sec.height:.6g} m, area {sec.area:.6g} m^2",
           "liquid area at 25 / 50 / 75 % fill: "
           + ", ".join(f"{float(sec.liquid_area(f)):.6g}" for f in (0.25, 0.5, 0.75)) + " m^2", "",
           "shapes:      # paste under config.yaml; compared with the other sections at the tank's capacity",
           "  sections:", f"    {name}:", "      shape: polygon",
           "      vertices: [" + ", ".join(f"[{y:.6g}, {z:.6g}]" for _, (y, z) in rows) + "]",
           "      equal_area: true   # false: keep these dimensions (m)",
           "  cfd:        # optional: CFD moments of the section as compared (equal_area: true: scaled to the tank's "
           "capacity; set false for CFD of these dimensions), identified beside its theory",
           f"    {name}: {name}_cfd",
           "datasets:    # one moment file per excitation and fill (sloshride inspect FILE checks each)",
           f"  {name}_cfd:",
           f"    description: your CFD of the {name} section (solver, mesh, what was run)",
           "    provenance: cfd",
           f"    section: {name}      # the shapes.sections entry the simulations are of",
           f"    moments: data/raw/{name}_cfd/{{excitation}}/fill_{{fill}}.dat",
           "# its CFD made by this pipeline (OpenFOAM and gmsh; docs/model/cfd.md, \"Any other section\"): with this",
           f"# block `snakemake -j2 cfd`, then copy results/cfd/{name}_cfd to data/raw/{name}_cfd",
           f"# cfd: {{section: {name}, output_dir: results/cfd/{name}_cfd, work_dir: results/cfd_cases_{name}}}",
           "# or the whole pipeline on this section (docs/model/sections.md, \"A non-circular tank through the "
           "pipeline\"):",
           "# this `tank` (with your length and density), its CFD as `dataset` (without `section`), no `coupled`",
           "# block, and parameter sources of this section (theory, your dataset)",
           "# tank: {shape: polygon, vertices: [" + ", ".join(f"[{y:.6g}, {z:.6g}]" for _, (y, z) in rows)
           + "], length: 1.0, density: 1000.0}"]
    return "\n".join(out)


def defaults_yaml(block: str = "") -> str:
    """The defaults of the config block `block` as YAML to paste under it, each key with its description."""
    lines = [f"# defaults of {block or 'the whole config'}, from {config.SCHEMA_PATH}",
             "# (the one place they are written); set in config.yaml only what differs"]
    _yaml_lines(config.defaults(block), config.block_schema(block), lines, indent="")
    return "\n".join(lines) + "\n"


def _yaml_lines(values: dict, schema: dict, lines: list[str], *, indent: str) -> None:
    """``key: value  # description`` per key (flow-style values), nested blocks indented."""
    for name, value in values.items():
        sub = schema.get("properties", {}).get(name, {})
        if isinstance(value, dict) and value:
            lines.append(f"{indent}{name}:")
            _yaml_lines(value, sub, lines, indent=indent + "  ")
            continue
        text = yaml.safe_dump(value, default_flow_style=True, width=10**6).removesuffix("...\n").strip()
        description = " ".join(str(sub.get("description", "")).split())
        lines.append(f"{indent}{name}: {text}" + (f"  # {description}" if description else ""))


def check_file(path: Path) -> list[str]:
    """Every problem :func:`sloshride.config_checks.validate` finds in the config file `path` (empty: valid)."""
    try:
        cfg = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as err:
        return [f"{path}: cannot read: {err}"]
    try:
        config_checks.validate(cfg if cfg is not None else {}, config.load_schema(), source=str(path))
    except config.ConfigError as err:
        return str(err).splitlines()
    return []


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="sloshride", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    ins = sub.add_parser("inspect", help="describe moment files and print the datasets: entry to paste")
    ins.add_argument("files", nargs="+", type=Path, metavar="FILE")
    ins.add_argument("--section", action="store_true",
                     help="FILE holds the vertices 'y z' (m) of your own tank cross-section (a polygon)")
    ins.add_argument("--name", default="mydata", help="dataset name in the snippet (default mydata)")
    ins.add_argument("--series", help="series of a Fluent XY file with several")
    ins.add_argument("--run", help="run to keep where runs are appended: last, first or a 0-based index")
    dfl = sub.add_parser("defaults", help="print the defaults of a config block (e.g. halfcar.vehicle) as YAML")
    dfl.add_argument("block", nargs="?", default="", help="dotted config block (default: the whole config)")
    chk = sub.add_parser("check", help="validate a config file as the workflow does before any job")
    chk.add_argument("config_file", nargs="?", default=Path("config.yaml"), type=Path, metavar="CONFIG",
                     help="config file (default config.yaml)")
    args = parser.parse_args(argv)
    if args.command == "check":
        problems = check_file(args.config_file)
        if problems:
            print("\n".join(problems), file=sys.stderr)
            return 1
        print(f"{args.config_file}: valid")
        return 0
    if args.command == "defaults":
        try:
            print(defaults_yaml(args.block), end="")
        except ValueError as err:
            print(f"sloshride defaults: {err}", file=sys.stderr)
            return 2
        return 0
    run = int(args.run) if args.run is not None and args.run.lstrip("-").isdigit() else args.run
    status = 0
    for path in args.files:
        try:
            print(section_report(path, name=args.name) if args.section else
                  inspect_one(path, name=args.name, series=args.series, run=run))
        except io.InputError as err:
            print(f"== {path}\ncannot read: {err}")
            status = 1
        print()
    return status


if __name__ == "__main__":
    sys.exit(main())

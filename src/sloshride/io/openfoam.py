"""OpenFOAM ``forces`` function-object output, every generation, and ``postProcessing/<name>`` directories.

Generations (``Table.generation``):

``esi-grouped`` (OpenFOAM.com v1906-v2006)
    ``moment.dat`` / ``force.dat``; header ``# Time (total_x total_y total_z) (pressure_x ...)
    (viscous_x ...)`` [``(porous_x ...)``], rows ``t (x y z) (x y z) (x y z)``.
``esi-tabbed`` (OpenFOAM.com v2006 and later)
    ``moment.dat`` / ``force.dat``; ``# Moment``, ``# CofR : (x y z)``, then
    ``# Time total_x total_y total_z pressure_x ...`` (tab-separated), plain rows.
``org`` (OpenFOAM.org, and OpenFOAM.com up to v1812)
    one ``forces.dat``; ``# Time forces(pressure viscous [porous]) moment[s](pressure viscous [porous])``,
    rows ``t ((px py pz) (vx vy vz) [(...)]) ((mpx mpy mpz) (mvx mvy mvz) [(...)])``.

Columns are renamed to ``time``, ``force_<part>_<c>`` and ``moment_<part>_<c>`` (part total, pressure,
viscous, porous; c x, y, z); ``total`` is the sum of the parts where the file has none. The names the
file itself uses (``total_x`` of a ``moment.dat``) stay accepted as aliases.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from .common import InputError, Table, numbers

PARTS = ("total", "pressure", "viscous", "porous")
_CENTRE = re.compile(r"CofR\s*:?\s*\(([^)]*)\)", re.IGNORECASE)
_ORG_FORCE = re.compile(r"\bforces?\s*\(([^)]*)\)", re.IGNORECASE)
_ORG_MOMENT = re.compile(r"\bmoments?\s*\(([^)]*)\)", re.IGNORECASE)
_COLUMN = re.compile(r"^(total|pressure|viscous|porous)_([xyz])$")


def _kind(path: Path, first_comment: str) -> str | None:
    """'moment' or 'force' from the first header line (``# Moment``, ``# Force``), else from the file name."""
    word = first_comment.lstrip("#").strip().split(" ")[0].lower() if first_comment else ""
    for name in (word, path.name.lower()):
        if name.startswith("moment"):
            return "moment"
        if name.startswith("forces"):
            return "forces"
        if name.startswith("force"):
            return "force"
    return None


def _time_header(path: Path, lines: list[str]) -> tuple[int, str]:
    """(line number, text after '#') of the last comment line that starts with 'Time'."""
    found = [(i, ln.lstrip()[1:].strip()) for i, ln in enumerate(lines, start=1)
             if ln.lstrip().startswith("#") and ln.lstrip()[1:].strip().lower().startswith("time")]
    if not found:
        raise InputError(path, "no '# Time ...' header line naming the columns (an OpenFOAM forces file has one, "
                         "e.g. '# Time total_x total_y total_z pressure_x ...')")
    return found[-1]


def _org_columns(path: Path, header: str, lineno: int) -> list[str]:
    forces, moments = _ORG_FORCE.search(header), _ORG_MOMENT.search(header)
    cols = ["time"]
    for kind, match in (("force", forces), ("moment", moments)):
        parts = match.group(1).replace(",", " ").split()
        bad = [p for p in parts if p not in PARTS]
        if bad:
            raise InputError(path, f"unknown {kind} part(s) {bad} in the header; known: {', '.join(PARTS)}", lineno)
        cols += [f"{kind}_{p}_{c}" for p in parts for c in "xyz"]
    return cols


def _esi_columns(path: Path, header: str, lineno: int, kind: str | None) -> list[str]:
    names = header.replace("(", " ").replace(")", " ").split()[1:]
    bad = [n for n in names if not _COLUMN.match(n)]
    if bad or not names:
        raise InputError(path, f"column name(s) {bad or names} in the '# Time' header are not <part>_<x|y|z> "
                         f"(part one of {', '.join(PARTS)})", lineno)
    if kind not in ("moment", "force"):
        raise InputError(path, "the file does not say whether it holds forces or moments: neither its first line "
                         "('# Moment' / '# Force') nor its name (moment*.dat / force*.dat) does; rename it", 1)
    return ["time"] + [f"{kind}_{n}" for n in names]


def read_openfoam(path: Path, lines: list[str]) -> Table:
    """One ``forces`` output file of any generation, with canonical column names (module docstring)."""
    comments = [ln for ln in lines if ln.lstrip().startswith("#")]
    lineno, header = _time_header(path, lines)
    kind = _kind(path, comments[0] if comments else "")
    if _ORG_FORCE.search(header) and _ORG_MOMENT.search(header):
        generation, columns, kind = "org", _org_columns(path, header, lineno), "forces"
    else:
        generation = "esi-grouped" if "(" in header else "esi-tabbed"
        columns = _esi_columns(path, header, lineno, kind)
    centre = next((m.group(1) for ln in comments for m in [_CENTRE.search(ln)] if m), None)
    table = Table(columns, [], [], header="".join(comments), kind=kind, generation=generation, header_line=lineno,
                  centre=tuple(float(v) for v in centre.split()) if centre else None)
    for i, line in enumerate(lines, start=1):
        if line.strip() and not line.lstrip().startswith("#"):
            table.rows.append(numbers(path, line.replace("(", " ").replace(")", " "), i, len(columns)))
            table.lines.append(i)
    _add_totals(table)
    own = "force_" if kind == "force" else "moment_"
    table.aliases = {c.split("_", 1)[1]: c for c in table.columns[1:] if c.startswith(own)}
    return table


def _add_totals(table: Table) -> None:
    """total = sum of the parts, for each of force/moment that the file gives in parts only."""
    if not table.rows:
        return
    data = np.asarray(table.rows, dtype=float)
    extra = []
    for kind in ("force", "moment"):
        for c in "xyz":
            total = f"{kind}_total_{c}"
            parts = [i for i, n in enumerate(table.columns) if re.fullmatch(f"{kind}_(pressure|viscous|porous)_{c}", n)]
            if total not in table.columns and parts:
                extra.append((total, data[:, parts].sum(axis=1)))
    if extra:
        table.columns += [name for name, _ in extra]
        table.rows = np.column_stack([data] + [v for _, v in extra]).tolist()
        table.notes.append(f"{', '.join(name for name, _ in extra)} = sum of the parts (the file has no total)")


def _time_dirs(path: Path) -> list[tuple[float, Path]]:
    out = []
    for d in path.iterdir():
        try:
            out.append((float(d.name), d))
        except ValueError:
            continue
    return sorted((t, d) for t, d in out if d.is_dir())


_SUFFIX = re.compile(r"^(?P<base>[A-Za-z]+)(?:_(?P<time>[-+0-9.eE]+))?\.dat$")


def directory_files(path: Path, quantity: str) -> list[Path]:
    """The files of a ``postProcessing/<name>`` directory that hold `quantity`, in write order.

    Write order: time directories by their time, in each the plain file (``moment.dat``) before the
    restart copies (``moment_<time>.dat``) by their time. A directory holding both a ``forces.dat``
    (one-file generation) and ``moment.dat``/``force.dat`` files mixes generations: an error.
    """
    found: dict[str, list[tuple[float, float, Path]]] = {}
    for t, d in _time_dirs(path):
        for f in d.iterdir():
            m = _SUFFIX.match(f.name)
            if m and f.is_file():
                found.setdefault(m.group("base").lower(), []).append(
                    (t, float(m.group("time")) if m.group("time") else -np.inf, f))
    if not found:
        raise InputError(path, "no time directories with .dat files (an OpenFOAM postProcessing/<name> directory "
                         "holds <time>/moment.dat, <time>/force.dat or <time>/forces.dat)")
    single = "moment" if quantity == "moment" else "force"
    if "forces" in found and single in found:
        raise InputError(path, f"mixed OpenFOAM generations: {found['forces'][0][2]} (forces.dat, one file) and "
                         f"{found[single][0][2]} ({single}.dat); keep one run's files in the directory or point "
                         "the dataset's `moments` at one file")
    base = single if single in found else "forces" if "forces" in found else None
    if base is None:
        raise InputError(path, f"no {single}*.dat or forces*.dat files; found {', '.join(sorted(found))}")
    return [f for _, _, f in sorted(found[base], key=lambda x: (x[0], x[1], x[2].name))]

"""Fluent exports: report files (``.out``), monitor histories and XY plot files (``.xy``).

Report file (``.out``): quoted header lines, the last naming the columns,
in parentheses or not, e.g.::

    "moment-1-rfile"
    "Convergence history of Moment on wall"
    ("Time Step" "moment-1" "flow-time")
    1 0.5 0.01

Monitor history (older Fluent, ``.out`` / ``.txt``): a quoted title, then
the quoted column names without parentheses, two-column rows::

    "Drag Convergence"
    "Flow Time" "cd"
    0.01 0.52

XY plot file: ``(title "...")``, ``(labels "x" "y")``, then one or several
series ``((xy/key/label "name")`` ... ``)`` of ``x y`` pairs.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from .common import InputError, Table, numbers

_QUOTED = re.compile(r'"([^"]*)"')
_XY_LABEL = re.compile(r'\(\(xy/key/label\s+"([^"]*)"')


def _is_header(line: str) -> bool:
    s = line.lstrip()
    return s.startswith(('"', "("))


def read_fluent_out(path: Path, lines: list[str]) -> Table:
    """Report file or monitor history: quoted header lines, the last with two or more names the columns."""
    n_head = 0
    while n_head < len(lines) and (_is_header(lines[n_head]) or not lines[n_head].strip()):
        n_head += 1
    named = [(i, _QUOTED.findall(lines[i])) for i in range(n_head)]
    named = [(i, names) for i, names in named if len(names) >= 2]
    if not named:
        raise InputError(path, "no quoted column names in the header lines; a Fluent report or monitor file "
                         'names its columns like ("Time Step" "moment-1" "flow-time") or "Flow Time" "cd"')
    head_line, names = named[-1]
    table = Table(names, [], [], header="".join(lines[:n_head]), header_line=head_line + 1)
    for i, line in enumerate(lines[head_line + 1 :], start=head_line + 2):
        if line.strip() and not (i <= n_head and _is_header(line)):
            table.rows.append(numbers(path, line, i, len(names)))
            table.lines.append(i)
    return table


def xy_series_labels(lines: list[str]) -> list[str]:
    """The ``(xy/key/label ...)`` names of an XY file, in file order."""
    return [m.group(1) for ln in lines for m in [_XY_LABEL.search(ln)] if m]


def read_fluent_xy(path: Path, lines: list[str], series: str | None = None) -> Table:
    """One series of an XY plot file: the only one, or the one labelled `series`.

    A file with several series needs `series` (the dataset setting ``series``); the error lists them.
    """
    labels = next((_QUOTED.findall(ln) for ln in lines if ln.lstrip().startswith("(labels")), None)
    columns = labels if labels and len(labels) == 2 else ["x", "y"]
    keys = xy_series_labels(lines)
    at = [i for i, ln in enumerate(lines, start=1) if _XY_LABEL.search(ln)]
    if series is None and len(keys) > 1:
        raise InputError(path, f"{len(keys)} series in the XY file ({', '.join(map(repr, keys))}); pick one with "
                         "the dataset setting `series: <label>` (read_series(..., series=...))", at[1])
    if series is not None and series not in keys:
        raise InputError(path, f"no series {series!r} in the XY file; it has {', '.join(map(repr, keys)) or 'none'}"
                         " (dataset setting `series`)", at[0] if at else None)
    wanted = series if series is not None else (keys[0] if keys else None)
    table = Table(columns, [], [], header="".join(ln for ln in lines if ln.lstrip().startswith("(") and
                                                  not ln.lstrip().startswith("((")),
                  header_line=next((i for i, ln in enumerate(lines, 1) if ln.lstrip().startswith("(labels")), None))
    current = None
    for i, line in enumerate(lines, start=1):
        s = line.strip()
        m = _XY_LABEL.search(s)
        if m:
            current = m.group(1)
        elif s and not s.startswith("(") and s != ")" and current == wanted:
            table.rows.append(numbers(path, s, i, 2))
            table.lines.append(i)
    if wanted is not None:
        table.header += f'((xy/key/label "{wanted}")\n'
    return table


def write_fluent_out(path: str | Path, time: np.ndarray, moment: np.ndarray, *, title: str,
                     column: str = "moment-1") -> None:
    """Write a Fluent report file (``.out``): title, blank-ish line, quoted column names, rows.

    The title line is where a synthetic file says that it is synthetic.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w") as f:
        f.write(f'"{title}"\n"Convergence history of {column}"\n("Time Step" "{column}" "flow-time")\n')
        for k, (t, m) in enumerate(zip(time, moment)):
            f.write(f"{k} {m:.9e} {t:.6f}\n")

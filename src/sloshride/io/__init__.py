"""Readers for the moment histories users actually have.

Supported formats (``fmt`` argument, or chosen from the file's name and first line):

``fluent-out`` / ``fluent-monitor``
    Fluent report file (``.out``; quoted header lines, the last naming the columns, e.g.
    ``("Time Step" "moment-1" "flow-time")``) or older monitor history (``"Drag Convergence"``,
    ``"Flow Time" "cd"``, two-column rows); :mod:`sloshride.io.fluent`.
``fluent-xy``
    Fluent XY plot file with one or several ``((xy/key/label "name")`` series (``series=`` picks one).
``table``
    Plain CSV or whitespace table with one header line of column names; :mod:`sloshride.io.tables`.
``openfoam``
    OpenFOAM ``forces`` output of every generation (``moment.dat``, ``force.dat``, ``forces.dat``), or a
    ``postProcessing/<name>`` directory read as one history; :mod:`sloshride.io.openfoam`. Columns
    ``time``, ``force_<part>_<c>``, ``moment_<part>_<c>``; the file's own names (``total_x``) also work.

Nothing is dropped silently. A restart (time jumps back to a time an earlier row has) keeps the later rows
and says which rows it replaced; a second run appended to a file (time jumps back to the first step) is an
error unless the dataset's ``run`` setting (``last``, ``first`` or a 0-based index) picks one; files of a
directory are joined in time order, later writes winning. Every such decision is in ``Series.notes``.
Every reader raises :class:`InputError` naming the file, the line and the problem.
"""

from __future__ import annotations

import logging
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import fluent, openfoam
from .common import FileMetadata, InputError, Table
from .fluent import write_fluent_out, xy_series_labels
from .tables import read_table

__all__ = ["FORMATS", "FileMetadata", "History", "InputError", "Series", "Table", "detect_format", "discover_fills",
           "read_history", "read_series", "read_table", "write_fluent_out", "xy_series_labels"]

log = logging.getLogger(__name__)

FORMATS = ("fluent-out", "fluent-monitor", "fluent-xy", "table", "openfoam")
RUN_CHOICES = "`run: last | first | <index>` (0 = the first run)"


@dataclass(frozen=True)
class Series:
    """One time history read from a file: strictly increasing `time` (s) and `value`.

    `centre` is the centre of moments the file's header names (OpenFOAM ``CofR``; None where the format
    has none); `notes` are the reader's decisions (restarts resolved, runs picked, files joined, totals summed).
    """

    time: np.ndarray
    value: np.ndarray
    column: str
    path: str
    header: str
    centre: tuple[float, ...] | None = None
    notes: tuple[str, ...] = ()
    fmt: str = ""
    header_line: int | None = None


@dataclass
class History(FileMetadata):
    """Every column of one file (or postProcessing directory) after runs, restarts and joins are resolved.

    ``data[k]`` is the row written at ``files[source[k]]``, line ``lines[k]``. The metadata
    (:class:`~sloshride.io.common.FileMetadata`) is the first file's; `notes` add the resolution's decisions.
    """

    path: Path
    fmt: str
    columns: list[str]
    data: np.ndarray
    files: list[str]
    source: np.ndarray
    lines: np.ndarray
    runs: int = 1
    time_index: int = 0

    def where(self, k: int) -> tuple[str, int]:
        """(file, line) of row k."""
        return self.files[int(self.source[k])], int(self.lines[k])

    def index(self, wanted: str | None, patterns: tuple[str, ...], what: str, setting: str) -> int:
        """Column index of `wanted` (or an alias of it), or of the first name matching `patterns`."""
        if wanted is not None:
            name = self.aliases.get(wanted, wanted)
            if name not in self.columns:
                raise InputError(self.files[0], f"no {what} column {wanted!r}; the file has {self.columns} "
                                 f"(dataset setting `{setting}`)", self.header_line)
            return self.columns.index(name)
        for pattern in patterns:
            for i, name in enumerate(self.columns):
                if re.search(pattern, name, re.IGNORECASE):
                    return i
        raise InputError(self.files[0], f"no {what} column found automatically among {self.columns}; "
                         f"name it in the dataset's config ({setting})", self.header_line)

    def column(self, i: int) -> np.ndarray:
        """Column i, checked finite (the error names the file and line of the first bad row)."""
        bad = ~np.isfinite(self.data[:, i])
        if bad.any():
            raise InputError(*self._where_args(int(np.argmax(bad)), "NaN or inf value"))
        return self.data[:, i]

    def _where_args(self, k: int, problem: str) -> tuple[str, str, int]:
        f, line = self.where(k)
        return f, problem, line


def detect_format(path: str | Path, first_line: str) -> str:
    """Guess the format from the path (a directory is OpenFOAM's postProcessing), suffix and first line."""
    path = Path(path)
    s = first_line.lstrip("\ufeff").lstrip()
    if path.is_dir():
        return "openfoam"
    if s.startswith("(title") or path.suffix == ".xy":
        return "fluent-xy"
    if s.startswith("#") and (path.suffix == ".dat" or re.search(r"time|force|moment", s, re.IGNORECASE)):
        return "openfoam"
    if s.startswith('"') or path.suffix == ".out":
        return "fluent-out" if path.suffix == ".out" else "fluent-monitor"
    return "table"


def _read_table(path: Path, fmt: str, series: str | None) -> Table:
    if not path.is_file():
        raise InputError(path, "file not found")
    lines = path.read_text(errors="replace").splitlines(keepends=True)
    if not lines:
        raise InputError(path, "file is empty")
    lines[0] = lines[0].lstrip("\ufeff")
    if fmt == "auto":
        fmt = detect_format(path, lines[0])
    if fmt not in FORMATS:
        raise InputError(path, f"unknown format {fmt!r}; allowed: {', '.join(FORMATS)} or 'auto'")
    if fmt == "fluent-xy":
        return fluent.read_fluent_xy(path, lines, series)
    if series is not None:
        raise InputError(path, f"`series` = {series!r} is set, but only Fluent XY files hold named series "
                         f"(this file reads as {fmt}); remove the dataset setting `series`")
    reader = {"fluent-out": fluent.read_fluent_out, "fluent-monitor": fluent.read_fluent_out,
              "table": read_table, "openfoam": openfoam.read_openfoam}[fmt]
    table = reader(path, lines)
    table.generation = table.generation or fmt
    return table


_TIME_PATTERNS = (r"^flow[-_ ]?time$", r"^time$", r"^t$", r"time")
_VALUE_PATTERNS = {"moment": (r"^moment_total_x$", r"moment", r"^m$", r"torque", r"^total_x$", r"^y$"),
                   "force": (r"^force_total_x$", r"force", r"^total_x$", r"^y$")}


def read_history(path: str | Path, *, fmt: str = "auto", time_column: str | None = None, series: str | None = None,
                 run: str | int | None = None, quantity: str = "moment") -> History:
    """Read a file, or a ``postProcessing/<name>`` directory, as one resolved history (module docstring).

    `quantity` ("moment" or "force") picks a directory's files; `run` picks one of several runs
    appended to one file; `series` one series of a Fluent XY file.
    """
    path = Path(path)
    if path.is_dir():
        if fmt not in ("auto", "openfoam"):
            raise InputError(path, f"a directory reads only as format 'openfoam' (postProcessing/<name>), not {fmt!r}")
        files = openfoam.directory_files(path, quantity)
        fmt = "openfoam"
    else:
        files = [path]
    tables = [_read_table(f, fmt, series) for f in files]
    fmt = fmt if fmt != "auto" else _detected(path)
    hists = [_resolve_file(f, t, time_column, run, i) for i, (f, t) in enumerate(zip(files, tables))]
    hist = hists[0] if len(hists) == 1 else _join(path, hists)
    hist.fmt = fmt
    if hist.data.shape[0] < 2:
        raise InputError(path, "fewer than two distinct time samples")
    for note in hist.notes:
        log.info("%s: %s", path, note)
    return hist


def _detected(path: Path) -> str:
    with path.open(errors="replace") as f:
        return detect_format(path, f.readline())


def _resolve_file(path: Path, table: Table, time_column: str | None, run, index: int) -> History:
    if not table.rows:
        raise InputError(path, "no numeric data rows")
    data = np.asarray(table.rows, dtype=float)
    hist = History(path, "", table.columns, data, [str(path)], np.full(len(data), index), np.asarray(table.lines),
                   **table.metadata())
    it = hist.index(time_column, _TIME_PATTERNS, "time", "time_column")
    time = hist.column(it)
    keep, notes, runs = resolve_rows(path, time, table.lines, run)
    hist.data, hist.lines, hist.source = data[keep], hist.lines[keep], hist.source[keep]
    hist.notes += notes
    hist.runs = runs
    hist.time_index = it
    return hist


def resolve_rows(path: Path, time: np.ndarray, lines: list[int], run) -> tuple[np.ndarray, list[str], int]:
    """Row indices to keep: one run, and for every time the last row written (a restart).

    A jump back to the first step (or before it) starts another run appended to the file: an error
    unless `run` (``last``, ``first`` or a 0-based index) picks one. A jump back to a time an earlier
    row has (to 1e-9 relative) is a restart: the earlier rows from that time on are dropped, and said
    so. A jump back to a time no earlier row has is an error.
    """
    tol = 1e-9 * max(1.0, abs(time[0])) + 1e-12
    starts = [0] + [k for k in range(1, time.size) if time[k] < time[k - 1] and time[k] <= time[0] + tol]
    notes = []
    if len(starts) > 1:
        found = ", ".join(f"lines {lines[a]}-{lines[b - 1]}" for a, b in zip(starts, starts[1:] + [time.size]))
        if run is None:
            raise InputError(path, f"time jumps back to {time[starts[1]]:g} s, the first step: a second run is "
                             f"appended to the file ({len(starts)} runs: {found}); pick one with the dataset "
                             f"setting {RUN_CHOICES}", lines[starts[1]])
        k = {"last": len(starts) - 1, "first": 0}.get(run, run)
        if not isinstance(k, int) or not -len(starts) <= k < len(starts):
            raise InputError(path, f"run = {run!r} is not one of the {len(starts)} runs in the file ({found}); "
                             f"allowed: {RUN_CHOICES}")
        k %= len(starts)
        notes.append(f"{len(starts)} runs in the file ({found}); run = {run!r} kept run {k} "
                     f"(t = {time[starts[k]]:g}-{time[(starts + [time.size])[k + 1] - 1]:g} s)")
    else:
        k = 0
    lo, hi = starts[k], (starts + [time.size])[k + 1]
    idx = np.arange(lo, hi)
    t = time[lo:hi]
    keep = np.ones(t.size, dtype=bool)
    for j in np.flatnonzero(np.diff(t) <= 0) + 1:
        earlier = t[:j]
        if not np.isclose(earlier, t[j], rtol=1e-9, atol=1e-12).any():
            raise InputError(path, f"time goes back to {t[j]:g} s, which no earlier row has "
                             "(not a restart): time must increase", lines[idx[j]])
        dropped = np.flatnonzero(keep[:j] & (earlier >= t[j] - 1e-12 * max(1.0, abs(t[j]))))
        keep[dropped] = False
        notes.append(f"restart at line {lines[idx[j]]} (t = {t[j]:g} s): {dropped.size} earlier row(s) on lines "
                     f"{lines[idx[dropped[0]]]}-{lines[idx[dropped[-1]]]} (t = {t[dropped[0]]:g}-{t[dropped[-1]]:g} s)"
                     " replaced by the later rows")
    return idx[keep], notes, len(starts)


def _join(path: Path, hists: list[History]) -> History:
    """Files of a directory in write order: each later file replaces the earlier rows from its first time on."""
    first = hists[0]
    for h in hists[1:]:
        if h.generation != first.generation or h.columns != first.columns:
            raise InputError(h.files[0], f"mixed OpenFOAM generations in {path}: {first.files[0]} is "
                             f"{first.generation} with columns {first.columns}, this file is {h.generation} with "
                             f"{h.columns}; keep one generation's files in the directory or point the dataset's "
                             "`moments` at one file", h.header_line)
    it = first.time_index
    data, source, lines = first.data, first.source, first.lines
    notes = list(first.notes)
    for h in hists[1:]:
        start = h.data[0, it]
        over = data[:, it] >= start - 1e-9 * max(1.0, abs(start))
        if over.any():
            notes.append(f"join: {h.files[0]} (from t = {start:g} s) replaces {int(over.sum())} row(s) "
                         f"(t = {data[over, it].min():g}-{data[over, it].max():g} s) written earlier")
        data = np.vstack([data[~over], h.data])
        source = np.concatenate([source[~over], h.source])
        lines = np.concatenate([lines[~over], h.lines])
        notes += h.notes
    files = [h.files[0] for h in hists]
    spans = ", ".join(f"{f} (t = {h.data[0, it]:g}-{h.data[-1, it]:g} s)" for f, h in zip(files, hists))
    notes.insert(0, f"joined {len(files)} files in write order, later writes winning: {spans}")
    joined = History(path, "openfoam", first.columns, data, files, source, lines, runs=max(h.runs for h in hists),
                     time_index=it, **{**first.metadata(), "notes": notes})
    centres = {h.centre for h in hists}
    if len(centres) > 1:
        raise InputError(hists[-1].files[0], f"the files of {path} name different centres of moments (CofR) "
                         f"{sorted(map(str, centres))}; the moments cannot be joined", 1)
    return joined


def read_series(path: str | Path, *, fmt: str = "auto", time_column: str | None = None,
                value_column: str | None = None, series: str | None = None, run: str | int | None = None,
                quantity: str = "moment") -> Series:
    """Read one time history from `path` (a file, or an OpenFOAM ``postProcessing/<name>`` directory).

    Columns are chosen by name (`time_column`, `value_column`; an OpenFOAM file also takes its own
    names, e.g. ``total_x``) or, if not given, by the first name matching "flow-time"/"time" and
    "moment"/"torque". `quantity` "moment" refuses a force column or file. Restarts, runs and joins:
    :func:`read_history`.

    Raises
    ------
    InputError
        missing file, unknown format, no numeric rows, NaN or inf values, missing column, mixed column
        counts, a force where a moment is asked, several XY series without `series`, several runs
        without `run`, or a time that goes backwards other than a restart.
    """
    hist = read_history(path, fmt=fmt, time_column=time_column, series=series, run=run, quantity=quantity)
    if quantity == "moment" and hist.kind == "force":
        raise InputError(hist.files[0], "this is a force file (header '# Force' or name force*.dat), but a moment "
                         "is asked for: point the dataset's `moments` at the moment file (moment.dat)",
                         hist.header_line)
    if quantity not in _VALUE_PATTERNS:
        raise ValueError(f"quantity {quantity!r} is not known; allowed: {', '.join(_VALUE_PATTERNS)}")
    iv = hist.index(value_column, _VALUE_PATTERNS[quantity], "value", f"{quantity}_column")
    name = hist.columns[iv]
    if quantity == "moment" and name.startswith("force_"):
        raise InputError(hist.files[0], f"column {value_column!r} is a force ({name}), but a moment is asked for; "
                         "set the dataset's `moment_column` to a moment column "
                         f"({', '.join(c for c in hist.columns if c.startswith('moment_'))})", hist.header_line)
    return Series(hist.data[:, hist.time_index], hist.column(iv), name, str(path), hist.header, hist.centre,
                  tuple(hist.notes), hist.fmt, hist.header_line)


def discover_fills(pattern: str, excitation: str) -> list[float]:
    """Fills for which files (or postProcessing directories) named by a dataset's `moments` pattern exist.

    The pattern's ``{fill}`` matches a fill written with three decimals (``0.500``); ``fills: auto``.
    """
    if "{fill}" not in pattern:
        raise ValueError(f"the moments pattern {pattern!r} has no {{fill}}, so `fills: auto` finds no fills")
    concrete = pattern.replace("{excitation}", excitation)
    head, _, tail = concrete.partition("{fill}")
    regex = re.compile(re.escape(head) + r"(\d\.\d{3})" + re.escape(tail).replace(re.escape("{fill}"), r"\1") + "$")
    root = Path(head).parent if not head.endswith("/") else Path(head)
    found = set()
    if root.is_dir():
        for p in root.rglob("*"):
            m = regex.match(p.as_posix())
            if m:
                found.add(round(float(m.group(1)), 3))
    fills = sorted(f for f in found if 0 < f < 1)
    if not fills:
        raise ValueError(f"`fills: auto` found no file named like {concrete!r} (fill with three decimals, "
                         "e.g. 0.500); add the files or list the dataset's `fills`")
    return fills

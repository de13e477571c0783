"""Free-surface curves: digitised bench traces and CFD free-surface CSVs, one format, one reader.

The format (documented for users in ``data/raw/bench/README.md``) is a tidy
CSV: optional ``#`` comment lines (where the data come from), one header
line, then one row per point::

    # bench: high-speed camera, 1000 fps, digitised with ...
    fill,time,y,elevation
    0.5,0.3,-0.291,0.262
    ...

``time``
    monitoring time, s, from the start of the excitation;
``y``
    lateral position, m, from the tank's vertical centre line, positive in
    the direction of positive tank acceleration (shared conventions);
``elevation``
    free-surface height above the tank bottom O, m;
``fill``
    fill fraction (liquid depth / tank height). Optional when the file holds
    one fill (the fill is then given by the caller, from the file name).

The rows of one curve (one fill and monitoring time) are in order of
strictly increasing or strictly decreasing ``y``. Along a line where the
wall is dry the level equals the wall height ``z_b(y)`` (``R - sqrt(R^2 - y^2)``
for the circular tank, the lower boundary of the section for another; what
the CFD stage writes at sampling lines outside the liquid); such dry
points at either end of a curve are not part of the free surface and are
dropped before the checks below.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..tank import Tank
from .common import InputError
from .tables import read_table

#: Required columns of a free-surface file; ``fill`` is optional.
COLUMNS = ("time", "y", "elevation")

#: A point within this fraction of the half-height (R) above the wall is dry (the CFD stage writes z_b to 1e-6 m).
DRY_TOLERANCE = 1e-3

#: A point more than this fraction of the half-height (R) below the wall is outside the tank (digitising error).
WALL_TOLERANCE = 1e-2

#: Two times within this many seconds are the same monitoring time (camera frames are >= 1e-4 s apart).
TIME_TOLERANCE = 1e-6

#: Two fills within this are the same fill (files write fills with three decimals).
FILL_TOLERANCE = 5e-4


@dataclass(frozen=True)
class SurfaceCurve:
    """One free-surface curve: increasing `position` (m) and `elevation` above the tank bottom (m)."""

    fill: float
    time: float
    position: np.ndarray
    elevation: np.ndarray
    path: str
    first_line: int


def wall_height(position: np.ndarray, tank: Tank) -> np.ndarray:
    """Height of the tank's lower wall above its bottom at lateral position y: ``R - sqrt(R^2 - y^2)`` for the
    circular tank; for another section the lowest crossing of the vertical at y with its outline (a polygon of
    4096 points: within 1e-6 of the height for the analytic shapes, exact for a polygon's straight edges)."""
    y = np.asarray(position, dtype=float)
    if tank.circular:
        return tank.radius - np.sqrt(np.clip(tank.radius**2 - y**2, 0.0, None))
    outline = tank.section.outline(4096)
    (y0, z0), (y1, z1) = outline, np.roll(outline, -1, axis=1)
    lo, hi = np.minimum(y0, y1), np.maximum(y0, y1)
    flat = y1 == y0
    u = (y[..., None] - y0) / np.where(flat, 1.0, y1 - y0)
    z = np.where((y[..., None] >= lo) & (y[..., None] <= hi), np.where(flat, np.minimum(z0, z1), z0 + u * (z1 - z0)),
                 np.inf)
    return np.min(z, axis=-1)


def read_surface_curves(path: str | Path, *, tank: Tank, fills: Sequence[float],
                        monitor_times: Sequence[float], fill: float | None = None,
                        min_coverage: float) -> list[SurfaceCurve]:
    """Read the free-surface curves of `fills` at `monitor_times` from one file.

    Parameters
    ----------
    path : str or Path
        CSV in the module's format.
    tank : Tank
        The tank: positions must lie within its section's width (``|y| <= R``
        for the circle), elevations between 0 and its height (2R) and no more
        than ``WALL_TOLERANCE`` of its half-height below the wall.
    fills : sequence of float
        Fills wanted from this file; rows of other fills are ignored.
    monitor_times : sequence of float
        Monitoring times wanted, s; rows at other times are ignored.
    fill : float, optional
        The fill of a one-fill file without a ``fill`` column (from the file
        name). With a ``fill`` column every row must have this fill.
    min_coverage : float
        Smallest allowed span of a curve's wetted points, as a fraction of the
        still free-surface width (:meth:`sloshride.tank.Tank.free_surface_width`).

    Returns
    -------
    list of SurfaceCurve
        Sorted by fill, then time, positions increasing, dry ends removed.

    Raises
    ------
    InputError
        naming the file and line: missing file or column, non-numeric, NaN or
        inf value, a position or elevation outside the tank, a fill that
        differs from the file name's, duplicate or non-monotonic positions
        within a curve, fewer than three wetted points, a curve covering less
        than `min_coverage` of the free-surface width, a wanted fill or time
        missing from the file.
    """
    path = Path(path)
    if not 0 < min_coverage <= 1:
        raise ValueError(f"min_coverage={min_coverage!r} must be in (0, 1]")
    if not path.is_file():
        raise InputError(path, "file not found")
    table = read_table(path, path.read_text(errors="replace").splitlines(keepends=True))
    missing = [c for c in COLUMNS if c not in table.columns]
    if missing:
        raise InputError(path, f"no column {missing[0]!r}; the header has {table.columns}, expected "
                         f"{', '.join(COLUMNS)} (and optionally fill)")
    has_fill = "fill" in table.columns
    if not has_fill and fill is None:
        raise InputError(path, "no 'fill' column and no fill given by the file name; add a fill column "
                         "or use one file per fill ({fill} in the dataset's path pattern)")
    if not table.rows:
        raise InputError(path, "no data rows")
    data = np.asarray(table.rows, dtype=float)
    lines = np.asarray(table.lines)
    col = {name: table.columns.index(name) for name in table.columns}
    _check_values(path, data, lines, col, tank)
    row_fill = data[:, col["fill"]] if has_fill else np.full(len(data), float(fill))
    if has_fill and fill is not None:
        off = np.flatnonzero(np.abs(row_fill - fill) > FILL_TOLERANCE)
        if off.size:
            raise InputError(path, f"fill {row_fill[off[0]]:g} differs from the file's fill {fill:g} "
                             "(from its name)", int(lines[off[0]]))
    curves = []
    for f in fills:
        for t in monitor_times:
            rows = np.flatnonzero((np.abs(row_fill - f) <= FILL_TOLERANCE)
                                  & (np.abs(data[:, col["time"]] - t) <= TIME_TOLERANCE))
            if rows.size == 0:
                raise InputError(path, f"no curve for fill {f:g} at monitoring time {t:g} s")
            curves.append(_curve(path, f, t, data[rows, col["y"]], data[rows, col["elevation"]],
                                 lines[rows], tank, min_coverage))
    return curves


def _check_values(path: Path, data: np.ndarray, lines: np.ndarray, col: dict, tank: Tank) -> None:
    used = [col[c] for c in (*COLUMNS, "fill") if c in col]
    bad = ~np.isfinite(data[:, used]).all(axis=1)
    if bad.any():
        raise InputError(path, "NaN or inf value", int(lines[np.argmax(bad)]))
    y, z = data[:, col["y"]], data[:, col["elevation"]]
    (lo, hi), height = tank.section.extent(0), tank.section.height
    slack = 1e-9 * height
    checks = [
        ((y < lo - slack) | (y > hi + slack),
         lambda k: f"position y = {y[k]:g} m is outside the tank ({lo:g} <= y <= {hi:g} m); "
                   "positions are in metres from the centre line"),
        ((z < 0) | (z > height + slack),
         lambda k: f"elevation {z[k]:g} m is outside the tank (0 to its height {height:g} m above the "
                   "tank bottom); elevations are in metres"),
        (z < wall_height(y, tank) - WALL_TOLERANCE * height / 2,
         lambda k: f"elevation {z[k]:g} m at y = {y[k]:g} m is below the tank wall "
                   f"({float(wall_height(y[k], tank)):.4g} m there): outside the tank"),
    ]
    if "fill" in col:
        f = data[:, col["fill"]]
        checks.append(((f <= 0) | (f >= 1),
                       lambda k: f"fill {f[k]:g} is not a fraction in (0, 1) (liquid depth / tank height)"))
    for mask, message in checks:
        if mask.any():
            k = int(np.argmax(mask))
            raise InputError(path, message(k), int(lines[k]))


def _curve(path: Path, fill: float, time: float, y: np.ndarray, z: np.ndarray, lines: np.ndarray,
           tank: Tank, min_coverage: float) -> SurfaceCurve:
    where = f"curve at fill {fill:g}, time {time:g} s"
    step = np.diff(y)
    if np.any(step == 0):
        k = int(np.argmax(step == 0)) + 1
        raise InputError(path, f"{where}: duplicate position y = {y[k]:g} m (also on line {lines[k - 1]})",
                         int(lines[k]))
    if step.size and not (np.all(step > 0) or np.all(step < 0)):
        k = int(np.argmax(np.sign(step) != np.sign(step[0]))) + 1
        raise InputError(path, f"{where}: positions are not monotonic: y = {y[k]:g} m after "
                         f"{y[k - 1]:g} m (line {lines[k - 1]}); list each curve in increasing or "
                         "decreasing y", int(lines[k]))
    order = np.argsort(y)
    y, z, lines = y[order], z[order], lines[order]
    wet = np.flatnonzero(z > wall_height(y, tank) + DRY_TOLERANCE * tank.section.height / 2)
    if wet.size < 3:
        raise InputError(path, f"{where}: {wet.size} wetted point(s), at least 3 needed", int(lines.min()))
    keep = slice(wet[0], wet[-1] + 1)
    width = float(tank.free_surface_width(fill))
    coverage = float(y[keep][-1] - y[keep][0]) / width
    if coverage < min_coverage:
        raise InputError(path, f"{where}: the curve covers {100 * coverage:.0f} % of the free-surface width "
                         f"{width:.4g} m, at least {100 * min_coverage:.0f} % needed "
                         "(validation.bench.min_coverage); a trace of a smaller bench tank must be "
                         "scaled to the configured tank first", int(lines.min()))
    return SurfaceCurve(float(fill), float(time), y[keep], z[keep], str(path), int(lines.min()))


def read_pattern(pattern: str, *, excitation: str, fills: Sequence[float], tank: Tank,
                 monitor_times: Sequence[float], min_coverage: float) -> list[SurfaceCurve]:
    """Curves of `fills` from the files a dataset's path pattern names.

    With ``{fill}`` in `pattern` there is one file per fill, named with the
    fill to three decimals (``surface_0.500.csv``); without it one file holds
    every fill in its ``fill`` column. ``{excitation}`` is replaced by
    `excitation` where present. See :func:`read_surface_curves`.
    """
    options = {"tank": tank, "monitor_times": monitor_times, "min_coverage": min_coverage}
    if "{fill}" not in pattern:
        return read_surface_curves(pattern.format(excitation=excitation), fills=fills, **options)
    curves = []
    for f in fills:
        path = pattern.format(excitation=excitation, fill=f"{float(f):.3f}")
        curves += read_surface_curves(path, fills=[f], fill=float(f), **options)
    return curves

"""Figures of the linear sloshing theory (:func:`sloshride.theory.modes.theory_dataset`).

Each function draws on `ax` when given (returning its figure) or on a new
``matplotlib.figure.Figure`` (no pyplot state, safe with the Agg backend), and
never shows it. ``overlays`` maps a legend label to ``(fills, values)`` of
identified parameters (for example the paper's Table 3/4 values or a fit),
scattered on top of the theory.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import xarray as xr
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from numpy.typing import ArrayLike

Overlays = Mapping[str, tuple[ArrayLike, ArrayLike]]
FILL_LABEL = "fill level $h_f / 2R$ (-)"
MARKERS = "osD^v<>p*hX"


def _axes(ax: Axes | None) -> Axes:
    return Figure(figsize=(6.0, 4.0), layout="constrained").add_subplot() if ax is None else ax


def _modes(theory: xr.Dataset, modes: Sequence[int]) -> list[int]:
    available = [int(m) for m in theory["mode"].values]
    missing = [m for m in modes if m not in available]
    if missing:
        raise ValueError(f"modes {missing} not in the theory dataset; available modes are {available}")
    return list(modes)


def _scatter(ax: Axes, overlays: Overlays | None) -> None:
    for i, (label, (fills, values)) in enumerate((overlays or {}).items()):
        fills, values = np.asarray(fills, dtype=float), np.asarray(values, dtype=float)
        if fills.shape != values.shape:
            raise ValueError(f"overlay {label!r}: fills {fills.shape} and values {values.shape} differ in shape")
        ax.scatter(fills, values, marker=MARKERS[i % len(MARKERS)], zorder=3, label=label)


def plot_frequency_vs_fill(theory: xr.Dataset, *, modes: Sequence[int] = (1,), overlays: Overlays | None = None,
                           ax: Axes | None = None) -> Figure:
    """Natural frequency (rad/s) of antisymmetric `modes` against fill, with optional overlays."""
    ax = _axes(ax)
    for mode in _modes(theory, modes):
        omega = theory["natural_frequency"].sel(mode=mode)
        ax.plot(theory["fill"], omega, label=f"linear theory, mode {mode}")
    _scatter(ax, overlays)
    ax.set_xlabel(FILL_LABEL)
    ax.set_ylabel(r"natural frequency $\omega$ (rad/s)")
    ax.legend()
    return ax.figure


def plot_mass_ratio_vs_fill(theory: xr.Dataset, *, modes: Sequence[int] = (1,), show_fixed: bool = True,
                            overlays: Overlays | None = None, ax: Axes | None = None) -> Figure:
    """Sloshing-mass ratio m_n/m of `modes` (and the impulsive m0/m, where the dataset has it: the circular
    tank's) against fill, with optional overlays."""
    ax = _axes(ax)
    show_fixed = show_fixed and "fixed_mass_ratio" in theory
    for mode in _modes(theory, modes):
        ax.plot(theory["fill"], theory["sloshing_mass_ratio"].sel(mode=mode), label=f"$m_{mode}/m$, linear theory")
    if show_fixed:
        ax.plot(theory["fill"], theory["fixed_mass_ratio"], linestyle="--", label="$m_0/m$ (impulsive), linear theory")
    _scatter(ax, overlays)
    ax.set_xlabel(FILL_LABEL)
    ax.set_ylabel("mass / liquid mass (-)")
    ax.set_ylim(0.0, 1.05)
    ax.legend()
    return ax.figure


def plot_surface_shapes(theory: xr.Dataset, *, fill: float, symmetric: bool = False,
                        ax: Axes | None = None) -> Figure:
    """Free-surface mode shapes at one `fill` of the dataset against the lateral position (m), over the whole
    surface (circular tank) or each mode's own chamber (any section: ``surface_position`` has a mode dim)."""
    fills = theory["fill"].values
    if not np.any(np.isclose(fills, fill)):
        raise ValueError(f"fill={fill!r} not in the theory dataset; available fills are {fills.tolist()}")
    at = theory.sel(fill=fills[np.isclose(fills, fill)][0])
    shapes = at["symmetric_surface_shape" if symmetric else "surface_shape"]
    ax = _axes(ax)
    kind = "symmetric" if symmetric else "antisymmetric"
    for mode in at["mode"].values:
        position = at["surface_position"]
        ax.plot(position.sel(mode=mode) if "mode" in position.dims else position, shapes.sel(mode=mode),
                label=f"{kind} mode {int(mode)}")
    ax.axhline(0.0, color="0.6", linewidth=0.8)
    ax.set_xlabel("lateral position $y$ (m)")
    ax.set_ylabel("free-surface elevation shape (-)")
    ax.set_title(f"fill {float(at['fill']):.2f}")
    ax.legend()
    return ax.figure

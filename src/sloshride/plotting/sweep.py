"""Design maps of a ride sweep: indicators over fill x speed for each road class, slosh off, on and the change.

Each map cell is the median over the sweep's seeds (road realisations); the
annotation under it is the seed spread, the interquartile range (IQR) over
seeds. Thresholds: peak |LTR| 0.6 (hatched ``//``) and 1.0 (wheel lift-off,
hatched ``xx``); the Wk-weighted r.m.s. body acceleration is coloured by
the ISO 2631-1 Annex C comfort bands (:data:`sloshride.vehicle.metrics.COMFORT_SCALE`).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import xarray as xr
from matplotlib import colormaps
from matplotlib.colors import BoundaryNorm, Normalize
from matplotlib.figure import Figure

from ..vehicle.metrics import COMFORT_SCALE

#: Load transfer ratio thresholds drawn on the LTR maps: (value, hatch, meaning).
LTR_THRESHOLDS = ((0.6, "//", "|LTR| >= 0.6"), (1.0, "xx", "|LTR| >= 1: wheel lift-off"))
#: Top of the LTR colour scale (larger values saturate).
LTR_COLOUR_MAX = 1.2
#: Upper edges of the Annex C comfort bands used as colour boundaries, m/s^2 (overlapping bands: their upper ends).
COMFORT_EDGES = tuple(high for _, high, _ in COMFORT_SCALE[:-1])
#: Indicators mapped: variable -> (file stem, title, unit label, scale to the plotted unit).
MAPS: Mapping[str, tuple[str, str, str, float]] = {
    "load_transfer_ratio_peak": ("ltr_peak", "peak |load transfer ratio|", "1", 1.0),
    "body_acceleration_wk_rms": ("wk_rms", "ISO 2631-1 Wk-weighted r.m.s. body acceleration", "m/s$^2$", 1.0),
    "roll_angle_rms": ("roll_rms", "r.m.s. roll angle", "deg", float(np.degrees(1.0))),
}
#: Dimensions a map shows or summarises; any further (parameter source, varied design parameter) is shown at
#: its first value, named in the title.
MAP_DIMS = ("fill", "road_class", "speed", "seed", "slosh")
#: The sweep dimension of a list of parameter sources (:data:`sloshride.stages.sweep.SOURCE_DIM`).
SOURCE_DIM = "parameter_source"


def map_names() -> list[str]:
    """File stems of the maps :func:`design_map` draws, in :data:`MAPS` order."""
    return [stem for stem, *_ in MAPS.values()]


def _at_first_of_other_dims(da: xr.DataArray) -> tuple[xr.DataArray, str]:
    """`da` at the first value of every dimension not in :data:`MAP_DIMS`, and a note naming the vehicle ones.

    The parameter source (a list of sources) is named by the title's "parameter source", not in the note.
    """
    extra = [d for d in da.dims if d not in MAP_DIMS]
    design = [d for d in extra if d != SOURCE_DIM]
    note = ", ".join(f"{d} = {da[d].values[0]:g} {da[d].attrs.get('units', '')}".rstrip() for d in design)
    if design:
        note += " (first value of each varied vehicle parameter)"
    return da.isel({d: 0 for d in extra}), note


def _source_label(ds: xr.Dataset) -> str:
    """The parameter source a map shows: the sweep's, or the first of its list of sources."""
    if SOURCE_DIM not in ds.dims:
        return str(ds.attrs.get("parameter_source", "?"))
    names = [str(v) for v in ds[SOURCE_DIM].values]
    return f"{names[0]} (first of: {', '.join(names)})" if len(names) > 1 else names[0]


def _cells(ax, values: np.ndarray, spread: np.ndarray, *, cmap, norm, fmt: str):
    """Cells of a fill x speed grid (rows fill, columns speed) with their median and IQR written in."""
    mesh = ax.pcolormesh(np.arange(values.shape[1] + 1) - 0.5, np.arange(values.shape[0] + 1) - 0.5, values,
                         cmap=cmap, norm=norm, shading="flat")
    for (i, j), v in np.ndenumerate(values):
        rgba = mesh.cmap(mesh.norm(v))
        colour = "white" if 0.299 * rgba[0] + 0.587 * rgba[1] + 0.114 * rgba[2] < 0.5 else "black"
        ax.text(j, i, f"{_clean(v, fmt)}\nIQR {_clean(spread[i, j], fmt)}", ha="center", va="center", fontsize=6.5,
                color=colour)
    return mesh


def _clean(v: float, fmt: str) -> str:
    """`v` formatted, without a minus sign on a value that rounds to zero."""
    text = f"{v:{fmt}}"
    return text[1:] if text.startswith("-") and float(text) == 0.0 else text


def _hatch_ltr(ax, values: np.ndarray) -> None:
    for threshold, hatch, _ in LTR_THRESHOLDS:
        for i, j in zip(*np.nonzero(values >= threshold)):
            ax.add_patch(_rect(j, i, hatch))


def _rect(x: float, y: float, hatch: str):
    from matplotlib.patches import Rectangle

    return Rectangle((x - 0.5, y - 0.5), 1.0, 1.0, fill=False, hatch=hatch, edgecolor="0.15", lw=0.0)


def design_map(ds: xr.Dataset, variable: str, *, sweep: str) -> Figure:
    """Map of `variable` over fill x speed, one column per road class; rows slosh off, slosh on, on - off.

    Medians over ``seed``; the slosh effect column is the median over seeds
    of the per-seed difference (on - off). Cells carry the median and the
    IQR over seeds. A sweep over a list of parameter sources or vehicle
    parameters is drawn at the first source and first value of each (named
    in the title).
    """
    _, title, unit, scale = MAPS[variable]
    da, note = _at_first_of_other_dims(scale * ds[variable])
    da = da.transpose("road_class", "fill", "speed", "seed", "slosh")
    q1, med, q3 = (da.quantile(q, dim="seed").values for q in (0.25, 0.5, 0.75))
    diff = da.sel(slosh=1) - da.sel(slosh=0)
    d1, dmed, d3 = (diff.quantile(q, dim="seed").values for q in (0.25, 0.5, 0.75))
    classes, fills, speeds = ds.road_class.values, ds.fill.values, ds.speed.values
    slosh_index = list(ds.slosh.values)

    if variable == "body_acceleration_wk_rms":
        top = max(float(np.nanmax(med)), COMFORT_EDGES[-1] * 1.2)
        edges = [0.0, *COMFORT_EDGES, top]
        norm, cmap = BoundaryNorm(edges, 256), colormaps["YlOrRd"]
    else:
        norm, cmap = Normalize(0.0, float(np.nanmax(med)) or 1.0), colormaps["viridis"]
    if variable == "load_transfer_ratio_peak":  # fixed scale: the thresholds keep their colour between sweeps
        norm = Normalize(0.0, LTR_COLOUR_MAX)
    # a change below 5 % of the largest value stays pale: round-off (e.g. bounce, which slosh does not couple) is white
    dmax = max(float(np.nanmax(np.abs(dmed))), 0.05 * float(np.nanmax(np.abs(med)))) or 1.0
    dnorm, dcmap = Normalize(-dmax, dmax), colormaps["RdBu_r"]
    fmt = ".2f"

    n = len(classes)
    # wide (at least 16:9): fits a laptop window when the report scales it to the window's width
    fig = Figure(figsize=(max(3.2 * n + 1.4, 16.0), 9.0), layout="constrained")
    axes = fig.subplots(3, n, squeeze=False, sharex=True, sharey=True)
    rows = (("slosh off (rigid liquid)", med[..., slosh_index.index(0)], (q3 - q1)[..., slosh_index.index(0)]),
            ("slosh on (equivalent model)", med[..., slosh_index.index(1)], (q3 - q1)[..., slosh_index.index(1)]),
            ("slosh effect: on - off", dmed, d3 - d1))
    for r, (label, values, spread) in enumerate(rows):
        for c, road_class in enumerate(classes):
            ax = axes[r, c]
            mesh = _cells(ax, values[c], spread[c], cmap=dcmap if r == 2 else cmap, norm=dnorm if r == 2 else norm,
                          fmt=fmt)
            if variable == "load_transfer_ratio_peak" and r < 2:
                _hatch_ltr(ax, values[c])
            ax.set_xticks(range(speeds.size), [f"{v:g}" for v in speeds])
            ax.set_yticks(range(fills.size), [f"{v:g}" for v in fills])
            if r == 2:
                ax.set_xlabel("speed (m/s)")
            if c == 0:
                ax.set_ylabel(f"{label}\nfill (depth / diameter)", fontsize=9)
            ax.set_title(f"ISO 8608 class {road_class}" if r == 0 else "", fontsize=9)
        if r >= 1:
            bar = fig.colorbar(mesh, ax=axes[:2] if r == 1 else axes[2], shrink=0.9, aspect=30 if r == 1 else 15,
                               extend="max" if r == 1 and variable == "load_transfer_ratio_peak" else "neither")
            bar.set_label(f"{'on - off, ' if r == 2 else ''}{unit}", fontsize=8)
            if variable == "body_acceleration_wk_rms" and r == 1:
                bar.set_ticks(list(COMFORT_EDGES))
    threshold_note = ""
    if variable == "load_transfer_ratio_peak":
        threshold_note = "; hatched: " + ", ".join(f"{h} {m}" for _, h, m in LTR_THRESHOLDS)
    elif variable == "body_acceleration_wk_rms":
        threshold_note = "; colour steps: ISO 2631-1 Annex C comfort band edges " + \
            ", ".join(f"{e:g}" for e in COMFORT_EDGES) + " m/s$^2$"
    source = _source_label(ds)
    fig.suptitle(f"Sweep {sweep}: {title} ({unit}), median over {ds.seed.size} seeds (IQR over seeds in cells)\n"
                 f"parameter source: {source}{'; ' + note if note else ''}{threshold_note}", fontsize=10)
    return fig

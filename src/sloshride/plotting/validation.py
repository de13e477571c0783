"""Figures of the validation stage: Table 6 heat maps, Fig. 9 surface overlays, Figs. 11-12 moment overlays."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd
import xarray as xr
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from .fit import provenance_note


def _heat_map(ax: Axes, values: np.ndarray, fills: Sequence[float], times: Sequence[float], *, title: str,
              threshold: float) -> object:
    image = ax.imshow(values, cmap="RdYlGn", vmin=0.0, vmax=1.0, aspect="auto")
    for i in range(values.shape[0]):
        for j in range(values.shape[1]):
            v = values[i, j]
            text = "n/a" if not np.isfinite(v) else f"{v:.3f}"
            below = np.isfinite(v) and v < threshold
            ax.text(j, i, text, ha="center", va="center", fontsize=8, fontweight="bold" if below else "normal")
    ax.set_xticks(range(len(times)), [f"{t:g}" for t in times])
    ax.set_yticks(range(len(fills)), [f"{f:g}" for f in fills])
    ax.set_xlabel("monitoring time (s)")
    ax.set_ylabel("fill level")
    ax.set_title(title, fontsize=9)
    return image


def correlation_tables(bench: xr.Dataset, table6: pd.DataFrame, *, threshold: float) -> Figure:
    """Eq. 13 per fill x monitoring time laid out like Table 6, beside the paper's own Table 6.

    Values below `threshold` are bold. The paper's values are its Fluent vs
    high-speed-camera correlations as printed, not recomputed.
    """
    fig = Figure(figsize=(12.5, 0.45 * max(bench.fill.size, len(table6)) + 2.2), layout="constrained")
    left, right = fig.subplots(1, 2)
    ours = (f"sloshride: {bench.attrs['simulated_label']}\nvs {bench.attrs['reference_label']}"
            f" ({bench.attrs['excitation']})")
    image = _heat_map(left, bench.correlation.values, bench.fill.values, bench.monitor_time.values,
                      title=ours, threshold=threshold)
    times = [float(c) for c in table6.columns if c != "fill"]
    _heat_map(right, table6.drop(columns="fill").to_numpy(dtype=float), table6.fill.values, times,
              title="the paper's Table 6 (Fluent vs bench camera), as printed", threshold=threshold)
    fig.colorbar(image, ax=[left, right], shrink=0.8, label="correlation coefficient (Eq. 13)")
    fig.suptitle(f"Free-surface correlation, Eq. 13 (bold: below {threshold}) - {provenance_note(bench)}",
                 fontsize=10)
    return fig


def surface_overlays(bench: xr.Dataset, *, fills: Sequence[float]) -> Figure:
    """Simulated and reference free surface at each monitoring time for `fills` (the paper's Fig. 9)."""
    rows, times = list(fills), bench.monitor_time.values
    fig = Figure(figsize=(max(2.6 * times.size + 1, 8.0), 2.2 * len(rows) + 1.4), layout="constrained")
    axes = fig.subplots(len(rows), times.size, squeeze=False, sharey="row")
    for i, fill in enumerate(rows):
        for j, t in enumerate(times):
            ax = axes[i, j]
            q = bench.sel(fill=fill, monitor_time=t)
            ax.plot(q.position, q.reference_elevation, color="k", lw=1.2, label=bench.attrs["reference_label"])
            ax.plot(q.position, q.simulated_elevation, color="C0", lw=1.2, ls="--",
                    label=bench.attrs["simulated_label"])
            ax.axhline(float(bench.attrs["tank_height_m"]) * fill, color="0.7", lw=0.6)
            ax.set_title(f"fill {fill:g}, t = {t:g} s: r = {float(q.correlation):.3f}", fontsize=8)
            if i == len(rows) - 1:
                ax.set_xlabel("y (m)")
            if j == 0:
                ax.set_ylabel("elevation (m)")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=2, fontsize=8)
    fig.suptitle(f"Free surface across the tank ({bench.attrs['excitation']} excitation; grey: still level)\n"
                 f"{provenance_note(bench)}", fontsize=10)
    return fig


def moment_overlays(eq: xr.Dataset, excitation: str) -> Figure:
    """Dataset moment and each method's equivalent-model moment for one excitation (Figs. 11-12).

    Flagged (not usable) parameter sets are dashed and say so. The vertical
    axis spans 1.6 times the largest |data| moment (or, without data, of the
    usable models); curves beyond it are clipped, their errors are in the
    NetCDF and the summary.
    """
    q = eq.sel(excitation=excitation)
    has_data = bool(int(q.data_available))
    n = q.fill.size
    cols = min(3, n)
    rows = int(np.ceil(n / cols))
    fig = Figure(figsize=(4.4 * cols, 2.7 * rows + 0.8), layout="constrained")
    axes = fig.subplots(rows, cols, squeeze=False, sharex=True)
    t = q.time.values
    for ax, fill in zip(axes.ravel(), q.fill.values):
        p = q.sel(fill=fill)
        if has_data:
            ax.plot(t, p.data_moment, color="k", lw=1.4, label="data")
        for k, method in enumerate(p.identification.values):
            r = p.sel({"identification": method})
            usable = bool(int(r.usable))
            metrics = f", NRMSE {float(r.nrmse):.2f}" if has_data and np.isfinite(r.nrmse) else ""
            ax.plot(t, r.model_moment, color=f"C{k}", lw=0.9, ls="-" if usable else "--",
                    label=f"{method}{'' if usable else ' (flagged)'}{metrics}")
        ref = p.data_moment.values if has_data else p.model_moment.values[p.usable.values.astype(bool)]
        span = np.nanmax(np.abs(ref)) if np.isfinite(ref).any() else np.nan
        if np.isfinite(span) and span > 0:
            ax.set_ylim(-1.6 * span, 1.6 * span)
        ax.set_title(f"fill {fill:g}", fontsize=9)
        ax.set_ylabel("moment (N m)")
        ax.legend(fontsize=6, loc="upper right")
    for ax in axes.ravel()[n:]:
        ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    note = "" if has_data else f": NO {eq.attrs.get('dataset')} DATA for this excitation, model predictions only"
    fig.suptitle(f"Equivalent model vs moment data, {excitation} excitation{note}\n(dashed: flagged parameters) - "
                 f"{provenance_note(eq)}", fontsize=10)
    return fig

"""Figure of the drain stage: indicators along a pass against remaining fill, draining vs frozen fill."""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from ..stages.drain import WINDOW_METRICS

SCALE = {"roll_angle_rms": (np.degrees(1.0), "deg"), "suspension_deflection_rms": (1e3, "mm")}


def drain_vs_frozen(windows: xr.Dataset, frozen: xr.Dataset, *, title: str) -> Figure:
    """Top row: each indicator against remaining fill; bottom: relative difference draining - frozen."""
    names = list(WINDOW_METRICS)
    fig = Figure(figsize=(3.2 * len(names), 6.0), layout="constrained")
    axes = fig.subplots(2, len(names), sharex=True)
    for k, name in enumerate(names):
        scale, unit = SCALE.get(name, (1.0, WINDOW_METRICS[name][0]))
        top, bottom = axes[0, k], axes[1, k]
        top.plot(windows.fill, scale * windows[name], "-", color="C0", label="draining")
        top.plot(frozen.fill, scale * frozen[name], "o", ms=3, mfc="none", color="C3", label="frozen fill")
        top.set_ylabel(f"{WINDOW_METRICS[name][1]} ({unit})", fontsize=8)
        bottom.plot(windows.fill, 100 * (windows[name] / frozen[name] - 1), "-", color="0.3")
        bottom.axhline(0, color="0.7", lw=0.8)
        bottom.set_ylabel("draining / frozen - 1 (%)", fontsize=8)
        bottom.set_xlabel("remaining fill (liquid depth / diameter)")
        top.invert_xaxis()
    axes[0, 0].legend(fontsize=8)
    fig.suptitle(title, fontsize=10)
    return fig

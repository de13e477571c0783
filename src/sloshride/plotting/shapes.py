"""Figure of the shape comparison (:func:`sloshride.stages.shapes.comparison`)."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

MARKERS = "osD^v<>p*hX"


def comparison_figure(ds: xr.Dataset, outlines: Mapping[str, tuple[np.ndarray, tuple]]) -> Figure:
    """Three panels: the sections to scale, first natural frequency and sloshing mass fraction against fill."""
    fig = Figure(figsize=(12.0, 4.0), layout="constrained")
    ax_shape, ax_freq, ax_mass = fig.subplots(1, 3)
    for k, name in enumerate(ds.shape.values):
        pts, walls = outlines[str(name)]
        (line,) = ax_shape.plot(*np.concatenate([pts, pts[:, :1]], axis=1), label=str(name))
        for w in walls:
            inside = pts[1][np.abs(pts[0] - w) < 0.02 * np.ptp(pts[0])]
            ax_shape.plot([w, w], [inside.min(), inside.max()], color=line.get_color(), lw=1)
        q = ds.sel(shape=name)
        kw = {"marker": MARKERS[k % len(MARKERS)], "color": line.get_color(), "label": str(name)}
        ax_freq.plot(ds.fill, q.natural_frequency, **kw)
        ax_mass.plot(ds.fill, q.sloshing_mass_fraction, **kw)
    ax_shape.set(aspect="equal", xlabel="lateral position y (m)", ylabel="height above the bottom z (m)",
                 title="sections (equal area)")
    ax_freq.set(xlabel="fill level (liquid depth / section height) (-)", ylabel="first natural frequency (rad/s)",
                title="first sloshing mode")
    ax_mass.set(xlabel="fill level (liquid depth / section height) (-)",
                ylabel="sloshing mass / liquid mass (-)", title="first-mode sloshing mass fraction")
    for ax in (ax_shape, ax_freq, ax_mass):
        ax.grid(alpha=0.3)
    ax_shape.legend(fontsize="small")
    return fig

"""Figure of the shape comparison (:func:`sloshride.stages.shapes.comparison`)."""

from __future__ import annotations

import textwrap
from collections.abc import Mapping

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from sloshride.plotting import report_figsize

MARKERS = "osD^v<>p*hX"


def comparison_figure(ds: xr.Dataset, outlines: Mapping[str, tuple[np.ndarray, tuple]]) -> Figure:
    """Five panels: the sections to scale; against fill the first natural frequency, the sloshing mass fraction
    (theory lines; open markers: identified from a section's CFD dataset, where `ds` has them), the expected
    slosh change of the r.m.s. roll and the quasi-static rollover threshold (exact liquid)."""
    fig = Figure(figsize=report_figsize(13.0, 7.0), layout="constrained")
    (ax_shape, ax_freq, ax_mass), (ax_roll, ax_srt, ax_none) = fig.subplots(2, 3)
    ax_none.set_axis_off()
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
        if "cfd_natural_frequency" in q and np.isfinite(q.cfd_natural_frequency).any():
            cfd = {"marker": kw["marker"], "color": kw["color"], "ls": "none", "mfc": "none", "ms": 10,
                   "label": f"{name}: CFD"}
            ax_freq.plot(ds.fill, q.cfd_natural_frequency, **cfd)
            ax_mass.plot(ds.fill, q.cfd_sloshing_mass_fraction, **cfd)
        ax_roll.plot(ds.fill, 100 * q.roll_angle_rms_slosh_change, **kw)
        ax_srt.plot(ds.fill, q.static_rollover_threshold, **kw)
    ax_shape.set(aspect="equal", xlabel="lateral position y (m)", ylabel="height above the bottom z (m)",
                 title="sections (equal area)")
    ax_freq.set(xlabel="fill level (liquid depth / section height) (-)", ylabel="first natural frequency (rad/s)",
                title="first sloshing mode")
    ax_mass.set(xlabel="fill level (liquid depth / section height) (-)",
                ylabel="sloshing mass / liquid mass (-)", title="first-mode sloshing mass fraction")
    road = ds.roll_angle_rms_slosh_change.attrs.get("conditions", "")
    ax_roll.axhline(0.0, color="0.5", lw=0.8)
    ax_roll.set(xlabel="fill level (liquid depth / section height) (-)",
                ylabel="r.m.s. roll, slosh on vs off (%)",
                title="expected r.m.s. roll change\n" + textwrap.fill(road, 40))
    ax_srt.set(xlabel="fill level (liquid depth / section height) (-)",
               ylabel="static rollover threshold (g)", title="quasi-static rollover threshold\nexact liquid shift")
    for ax in (ax_shape, ax_freq, ax_mass, ax_roll, ax_srt):
        ax.grid(alpha=0.3)
    ax_none.legend(*ax_freq.get_legend_handles_labels(), loc="center", title="section")
    return fig

"""Figures of the expected (random-vibration theory) half-car response: slosh changes against fill, roll PSDs."""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from sloshride.plotting import report_figsize

#: Slosh changes drawn against fill: (variable, axis label).
CURVES = (("roll_angle_rms_slosh_change", "slosh change of r.m.s. roll angle (%)"),
          ("roll_acceleration_we_rms_slosh_change", "slosh change of We r.m.s. roll acc. (%)"))


#: Smallest figure width, in (one road column would otherwise make the figures tall and narrow).
MIN_WIDTH = 8.0


def slosh_change_curves(curves: xr.Dataset) -> Figure:
    """Expected slosh change (on / off - 1) of r.m.s. roll and We roll acceleration against fill, one line per speed,
    one column per ISO 8608 road."""
    roads = list(curves.road.values)
    fig = Figure(figsize=report_figsize(max(5.2 * len(roads), MIN_WIDTH), 6.5), layout="constrained")
    axes = np.atleast_2d(fig.subplots(len(CURVES), len(roads), sharex=True, squeeze=False))
    for j, road in enumerate(roads):
        for i, (var, label) in enumerate(CURVES):
            ax = axes[i, j]
            for k, speed in enumerate(curves.speed.values):
                ax.plot(curves.fill, 100 * curves[var].sel(road=road, speed=speed), "-", color=f"C{k}",
                        label=f"{speed:g} m/s")
            ax.axhline(0.0, color="0.5", lw=0.6)
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
        axes[0, j].set_title(f"road {road}", fontsize=9)
        axes[-1, j].set_xlabel("fill (liquid depth / tank height)")
    axes[0, 0].legend(fontsize=8, title="speed")
    fig.suptitle(f"Expected slosh change, linear tyre (random-vibration theory) - parameters: "
                 f"{curves.attrs.get('parameter_source', '?')}", fontsize=10)
    return fig


def roll_psd(expected: xr.Dataset) -> Figure:
    """One-sided roll-angle PSD with the slosh off and on, per fill (rows) and ISO 8608 road (columns); the first
    sloshing frequency of the equivalent model marked."""
    fills, roads = expected.fill.values, list(expected.road.values)
    fig = Figure(figsize=report_figsize(max(5.2 * len(roads), MIN_WIDTH), 2.6 * fills.size), layout="constrained")
    axes = fig.subplots(fills.size, len(roads), sharex=True, squeeze=False)
    f = expected.frequency
    for i, fill in enumerate(fills):
        f1 = float(expected.equivalent_natural_frequency.sel(fill=fill)) / (2 * np.pi)
        for j, road in enumerate(roads):
            ax = axes[i, j]
            for s, name in ((0, "slosh off (rigid liquid)"), (1, "slosh on (equivalent model)")):
                ax.loglog(f, np.degrees(1.0) ** 2 * expected.roll_angle_psd.sel(fill=fill, road=road, slosh=s),
                          color=f"C{s}", lw=1.0, label=name)
            ax.axvline(f1, color="k", ls="--", lw=0.8, label=f"first sloshing frequency {f1:.2f} Hz")
            ax.set_ylabel("roll PSD (deg$^2$/Hz)")
            ax.set_title(f"fill {fill:.2f}, road {road}", fontsize=9)
            ax.grid(alpha=0.3, which="both")
            ax.legend(fontsize=7)
        for ax in axes[-1]:
            ax.set_xlabel("frequency (Hz)")
    fig.suptitle(f"Expected roll PSD at {expected.attrs.get('speed', '?')} m/s - parameters: "
                 f"{expected.attrs.get('parameter_source', '?')}", fontsize=10)
    return fig


#: Panels of the spectral fill x speed map: (variable, title, scale, colour-bar label, diverging).
MAP_PANELS = (("roll_angle_rms_slosh_change", "slosh change of r.m.s. roll", 100.0, "%", True),
              ("roll_acceleration_we_rms_slosh_change", "slosh change of We r.m.s. roll acc.", 100.0, "%", True),
              ("roll_angle_rms", "r.m.s. roll, slosh on", float(np.degrees(1.0)), "deg", False))


def speed_fill_map(expected_map: xr.Dataset) -> Figure:
    """Expected values over fill x speed (random-vibration theory, linear tyre) for one ISO 8608 road: the slosh
    changes of r.m.s. roll and We roll acceleration (diverging colours, zero white) and the r.m.s. roll."""
    fig = Figure(figsize=(15, 4.6), layout="constrained")
    axes = fig.subplots(1, len(MAP_PANELS))
    speed, fill = expected_map.speed.values, expected_map.fill.values
    if fill.size > 1:  # fills left out (flagged parameters) stay blank: onto the uniform grid of the finest step
        step = float(np.min(np.diff(fill)))
        fill = np.round(np.arange(fill[0], fill[-1] + step / 2, step), 9)
    for ax, (var, title, scale, unit, diverging) in zip(axes, MAP_PANELS):
        da = expected_map[var].reindex(fill=fill, method="nearest", tolerance=1e-6)
        v = scale * (da.sel(slosh=1) if "slosh" in da.dims else da).transpose("fill", "speed").values
        if diverging:
            top = float(np.nanmax(np.abs(v)))
            mesh = ax.pcolormesh(speed, fill, v, cmap="RdBu_r", vmin=-top, vmax=top, shading="nearest")
            ax.contour(speed, fill, v, levels=[0.0], colors="k", linewidths=0.8)
        else:
            mesh = ax.pcolormesh(speed, fill, v, cmap="viridis", shading="nearest")
        fig.colorbar(mesh, ax=ax, label=unit)
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("speed (m/s)")
        ax.set_ylabel("fill (liquid depth / tank height)")
    fig.suptitle(f"Expected values, road {expected_map.attrs.get('road_name', '?')}, linear tyre (random-vibration "
                 f"theory) - parameters: {expected_map.attrs.get('parameter_source', '?')}", fontsize=10)
    return fig

"""Figures of the rollover stage: the tank-vehicle threshold curve, dynamic thresholds, histories at threshold."""

from __future__ import annotations

import textwrap

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from sloshride.plotting import report_figsize
from sloshride.plotting.coupled import STYLES as LINES

STYLES = {"rigid": ("k", "-"), "exact": ("C3", "-"), "equivalent": ("C0", "--"), "pendulum": ("C2", ":")}
#: Lines of the CFD check: the coupled reference's, and the one-way CFD with the linear frozen-liquid reference.
CHECK_LINES = {**LINES, "one_way_cfd_linear_reference": {"color": "C9", "lw": 0.9, "ls": "-."}}


def worst_fill(ds: xr.Dataset) -> float:
    """Fill where the exact liquid lowers the static threshold most below the rigid one (relative)."""
    srt = ds.static_rollover_threshold
    reduction = 1 - srt.sel(liquid_model="exact") / srt.sel(liquid_model="rigid")
    return float(reduction.idxmax("fill"))


def _note(ds: xr.Dataset) -> str:
    return f"parameters: {ds.attrs.get('parameter_source', '?')}"


def threshold_against_fill(ds: xr.Dataset) -> Figure:
    """Static rollover threshold and tilt-table angle against fill for every liquid model, worst fill marked."""
    fig = Figure(figsize=(10, 4.2), layout="constrained")
    axes = fig.subplots(1, 2, sharex=True)
    worst = worst_fill(ds)
    for ax, var, label in ((axes[0], "static_rollover_threshold", "static rollover threshold (g)"),
                           (axes[1], "tilt_table_angle", "tilt-table angle (deg)")):
        for model in ds.liquid_model.values:
            color, style = STYLES.get(str(model), ("C7", "-"))
            ax.plot(ds.fill, ds[var].sel(liquid_model=model), style, color=color, label=str(model),
                    marker="." if model in ("equivalent", "pendulum") else None)
        ax.axvline(worst, color="C7", lw=0.8)
        ax.set_xlabel("fill (liquid depth / diameter)")
        ax.set_ylabel(label)
    axes[0].annotate(f"largest liquid cost: fill {worst:.2f}", (worst, float(
        ds.static_rollover_threshold.sel(fill=worst, liquid_model="exact"))), xytext=(10, -25),
        textcoords="offset points", fontsize=8, arrowprops={"arrowstyle": "->", "lw": 0.6})
    axes[0].legend(fontsize=8)
    fig.suptitle(f"Quasi-static roll stability against fill - {_note(ds)}", fontsize=10)
    return fig


def dynamic_against_fill(ds: xr.Dataset) -> Figure:
    """Dynamic threshold per manoeuvre against fill, slosh off (dashed) and on (solid); static ones in grey."""
    fig = Figure(figsize=(10, 4.8), layout="constrained")
    ax = fig.subplots()
    dyn = ds.dynamic_rollover_threshold.dropna("fill", how="all")
    for i, name in enumerate(ds.manoeuvre.values):
        for s, style in ((0, "--"), (1, "-")):
            ax.plot(dyn.fill, dyn.sel(manoeuvre=name, slosh=s), style, marker="o", ms=3, color=f"C{i}",
                    label=f"{name}, slosh {'on' if s else 'off'}")
    for model, style in (("rigid", "--"), ("exact", "-")):
        ax.plot(ds.fill, ds.static_rollover_threshold.sel(liquid_model=model), style, color="0.7", lw=2, zorder=0,
                label=f"quasi-static, {model}")
    ax.set_xlabel("fill (liquid depth / diameter)")
    ax.set_ylabel("dynamic rollover threshold (g)")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.set_title(f"Smallest a_y amplitude lifting a wheel - {_note(ds)}", fontsize=10)
    return fig


def histories_at_threshold(h: xr.Dataset) -> Figure:
    """LTR (top row) and roll angle (bottom row) of every manoeuvre (one column each) at its threshold amplitude,
    at the fill nearest 0.5; wide rather than tall, so that it fits a laptop window in the report."""
    fill = float(h.fill.sel(fill=0.5, method="nearest"))
    names = list(h.manoeuvre.values)
    fig = Figure(figsize=report_figsize(max(3.4 * len(names), 8.0), 4.4), layout="constrained")
    axes = fig.subplots(2, len(names), sharey="row", squeeze=False)
    for j, name in enumerate(names):
        q = h.sel(manoeuvre=name, fill=fill)
        for s in (0, 1):
            label = f"slosh {'on' if s else 'off'}, A = {float(q.amplitude.sel(slosh=s)):.3f} g"
            axes[0, j].plot(q.time, q.load_transfer_ratio.sel(slosh=s), color=f"C{s}", lw=0.9, label=label)
            axes[1, j].plot(q.time, np.degrees(q.roll_angle.sel(slosh=s)), color=f"C{s}", lw=0.9)
        axes[0, j].set_title(textwrap.fill(str(name), 20), fontsize=9)
        axes[0, j].legend(fontsize=6)
        axes[1, j].set_xlabel("time (s)")
    axes[0, 0].set_ylabel("LTR (-)")
    axes[1, 0].set_ylabel("roll angle (deg)")
    fig.suptitle(f"At the dynamic threshold, fill {fill:.2f} - {_note(h)}", fontsize=10)
    return fig


def cfd_check(ds: xr.Dataset, *, sources: tuple[str, ...] = ()) -> Figure:
    """LTR histories of the frozen liquid, the equivalent models `sources` and the CFD at each case's amplitude
    (one column per fill), and the thresholds they imply against fill (``results/rollover/cfd_check.nc``)."""
    fills = ds.fill.values
    models = ["frozen", *sources, "one_way_cfd", "coupled_cfd", "one_way_cfd_linear_reference"]
    fig = Figure(figsize=report_figsize(13.0, 6.5), layout="constrained")
    axes = fig.subplots(1, len(fills) + 1, squeeze=False)[0]
    for j, fill in enumerate(fills):
        ax, sel = axes[j], ds.sel(fill=fill)
        for k, model in enumerate(models):
            y = sel.load_transfer_ratio.sel(model=model).values
            if not np.all(np.isnan(y)):
                ax.plot(ds.time, y, label=model, **CHECK_LINES.get(model, {"color": f"C{k}", "lw": 0.9}))
        ax.axhline(1.0, color="k", lw=0.5)
        ax.axhline(-1.0, color="k", lw=0.5)
        ax.set(xlabel="time (s)", ylabel="LTR (-), linear tyre",
               title=f"fill {fill:.1f}: {float(sel.amplitude):.3f} g ({sel.cfd_status.item()})")
    axes[0].legend(fontsize=7)
    ax = axes[-1]
    for k, model in enumerate(models):
        y = ds.implied_threshold.sel(model=model).values
        if not np.all(np.isnan(y)):
            ax.plot(fills, y, "o-", label=model, color=CHECK_LINES.get(model, {"color": f"C{k}"})["color"])
    ax.set(xlabel="fill (-)", ylabel="implied dynamic threshold (g)", title="amplitude / peak |LTR|")
    fig.suptitle(textwrap.fill(f"{ds.attrs.get('manoeuvre', '?')} at the frozen liquid's dynamic threshold: "
                               f"{ds.attrs.get('cfd_reference_note', '')}", 160), fontsize=8)
    return fig

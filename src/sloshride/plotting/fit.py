"""Figures of the extraction stage: Eq. 9 fit overlays and parameters against fill."""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr
from matplotlib.figure import Figure

from ..slosh.fitting import damped_sinusoid


def provenance_note(ds: xr.Dataset) -> str:
    """One-line provenance for a figure footer, e.g. "dataset paper (SYNTHETIC reconstruction)"."""
    kind = ds.attrs.get("data_provenance", "unknown")
    label = {"synthetic": "SYNTHETIC reconstruction, not CFD or measured", "cfd": "CFD",
             "measured": "measured"}.get(kind, kind)
    return f"dataset {ds.attrs.get('dataset', '?')} ({label})"


def overlays(moments: xr.Dataset, fits: xr.Dataset) -> Figure:
    """Data and Eq. 9 fit for every fill, with R^2 and any flag."""
    n = moments.fill.size
    cols = min(3, n)
    rows = int(np.ceil(n / cols))
    fig = Figure(figsize=(4.2 * cols, 2.6 * rows), layout="constrained")
    axes = fig.subplots(rows, cols, squeeze=False, sharex=True)
    t0 = float(fits.attrs.get("time_origin_s", 0.0))
    for ax, fill in zip(axes.ravel(), moments.fill.values):
        m, f = moments.moment.sel(fill=fill), fits.sel(fill=fill)
        t = m.time.values
        ax.plot(t, m.values, ".", ms=2, color="0.4", label="data")
        sel = t >= t0
        model = damped_sinusoid(t[sel] - t0, *(float(f[k]) for k in "ABCD"), float(f.phi0))
        ax.plot(t[sel], model, color="C3" if f.fit_ok else "C1", lw=1.2, label="Eq. 9 fit")
        status = "" if int(f.fit_ok) else "  FLAGGED"
        ax.set_title(f"fill {fill:.2f}: R$^2$ = {float(f.r2):.3f}{status}", fontsize=9)
        ax.set_ylabel("moment (N m)")
    for ax in axes.ravel()[n:]:
        ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    axes[0, 0].legend(fontsize=8)
    fig.suptitle(f"Eq. 9 fits of the free decay after the excitation (t >= {t0:g} s) - {provenance_note(moments)}",
                 fontsize=10)
    return fig


def _clip(ax, var: str, params: xr.Dataset) -> None:
    """Keep mass and height panels on the physical range; wilder (flagged) values are left off-axis."""
    m_max = float(params.liquid_mass.max())
    height = float(params.attrs["tank_height_m"])
    limits = {"sloshing_mass": (-0.5 * m_max, 2.0 * m_max), "fixed_mass": (-0.5 * m_max, 2.0 * m_max),
              "sloshing_height": (-height, 3 * height), "fixed_height": (-height, 3 * height)}
    if var in limits:
        lo, hi = ax.get_ylim()
        ax.set_ylim(max(lo, limits[var][0]), min(hi, limits[var][1]))


def parameters(params: xr.Dataset, table4: pd.DataFrame, table3: pd.DataFrame) -> Figure:
    """Equivalent-model parameters against fill, each method beside the paper's Table 4 (and Table 3's omega, xi)."""
    panels = [("natural_frequency", "omega1 (rad/s)"), ("damping_ratio", "xi1 (-)"),
              ("sloshing_mass", "m1 (kg)"), ("sloshing_height", "h1 (m)"),
              ("fixed_mass", "m0 (kg)"), ("fixed_height", "h0 (m)")]
    t4 = table4.assign(natural_frequency=np.sqrt(table4.k1 / table4.m1),
                       damping_ratio=table4.c1 / (2 * np.sqrt(table4.k1 * table4.m1)),
                       sloshing_mass=table4.m1, sloshing_height=table4.h1, fixed_mass=table4.m0,
                       fixed_height=table4.h0)
    w3 = np.hypot(table3.B, table3.C)
    t3 = {"natural_frequency": w3, "damping_ratio": -table3.B / w3}
    fig = Figure(figsize=(12, 6.5), layout="constrained")
    axes = fig.subplots(2, 3).ravel()
    for ax, (var, label) in zip(axes, panels):
        for k, method in enumerate(params.identification.values):
            p = params.sel({"identification": method})
            usable = p.usable.values.astype(bool)
            x, y = p.fill.values, p[var].values
            ax.plot(x, y, "-", color=f"C{k}", lw=0.8, alpha=0.6)
            ax.plot(x[usable], y[usable], "o", color=f"C{k}", label=f"sloshride: {method}")
            ax.plot(x[~usable], y[~usable], "x", color=f"C{k}", ms=8, label=f"sloshride: {method} (flagged)")
        ax.plot(t4.fill, t4[var], "s", mfc="none", color="k", label="paper Table 4")
        if var in t3:
            ax.plot(table3.fill, t3[var], "^", mfc="none", color="0.5", label="paper Table 3 (exact Eq. 10)")
        if var == "sloshing_mass":
            ax.plot(params.fill, params.liquid_mass, "--", color="0.3", lw=1, label="liquid mass")
        _clip(ax, var, params)
        ax.set_xlabel("fill (liquid depth / diameter)")
        ax.set_ylabel(label)
    handles, labels = axes[2].get_legend_handles_labels()
    uniq = dict(zip(labels, handles))
    fig.legend(uniq.values(), uniq.keys(), loc="outside lower center", ncol=4, fontsize=8)
    fig.suptitle(f"Equivalent-model parameters - {provenance_note(params)}; x = flagged (not used); "
                 "mass and height axes clipped to -0.5..2 x liquid mass and -1..3 x tank height", fontsize=10)
    return fig

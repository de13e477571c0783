"""Figures of the coupled CFD-vehicle reference (issue 17): histories against the CFD, errors against fill."""

from __future__ import annotations

import textwrap

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

#: Line styles: the CFD references solid black/grey, the equivalent models coloured.
STYLES = {"coupled_cfd": {"color": "k", "lw": 1.6}, "one_way_cfd": {"color": "0.55", "lw": 1.6, "ls": "--"},
          "frozen": {"color": "C7", "lw": 0.9, "ls": ":"}}


def _note(ds: xr.Dataset) -> str:
    return textwrap.fill(str(ds.attrs.get("cfd_reference_note", "")), 150)


def histories(ride: xr.Dataset, *, road: str) -> Figure:
    """Roll angle and LTR of every model against the CFD references, one column per fill, on `road`."""
    fills = ride.fill.values
    fig = Figure(figsize=(4.2 * len(fills), 6.0), layout="constrained")
    axes = fig.subplots(2, len(fills), sharex=True, squeeze=False)
    for j, fill in enumerate(fills):
        sel = ride.sel(road=road, fill=fill)
        for i, (var, label, scale) in enumerate((("roll_angle", "roll angle (deg)", np.degrees(1.0)),
                                                 ("load_transfer_ratio", "LTR (-)", 1.0))):
            ax = axes[i, j]
            for k, model in enumerate(ride.model.values):
                y = scale * sel[var].sel(model=model).values
                if np.all(np.isnan(y)):
                    continue
                ax.plot(sel.time, y, label=str(model), **STYLES.get(str(model), {"color": f"C{k}", "lw": 0.9}))
            ax.set_ylabel(label)
            if i == 0:
                ax.set_title(f"{road}, fill {fill:.1f} ({sel.cfd_status.item()})")
        axes[-1, j].set_xlabel("time in case window (s)")
    axes[0, -1].legend(fontsize=7)
    fig.suptitle(f"Roll and load transfer: equivalent models vs CFD reference.\n{_note(ride)}", fontsize=8)
    return fig


def errors_against_fill(metrics: xr.Dataset, *, reference: str) -> Figure:
    """Relative error of r.m.s. roll and of peak |LTR| against `reference`, per road, against fill."""
    roads = metrics.road.values
    fig = Figure(figsize=(4.5 * len(roads), 6.0), layout="constrained")
    axes = fig.subplots(2, len(roads), sharex=True, squeeze=False)
    for j, road in enumerate(roads):
        for i, (var, label) in enumerate((("roll_rms_error", "r.m.s. roll error (%)"),
                                          ("peak_ltr_error", "peak |LTR| error (%)"))):
            ax = axes[i, j]
            for k, model in enumerate(metrics.model.values):
                if str(model) in ("coupled_cfd", "one_way_cfd"):
                    continue
                y = 100 * metrics[var].sel(model=model, road=road, reference=reference).values
                ax.plot(metrics.fill, y, "o-", label=str(model), **{kk: v for kk, v in
                                                                     STYLES.get(str(model), {"color": f"C{k}"}).items()
                                                                     if kk == "color"})
            ax.axhline(0.0, color="k", lw=0.6)
            ax.set_ylabel(label)
            if i == 0:
                ax.set_title(f"{road}: against {reference}")
        axes[-1, j].set_xlabel("fill (-)")
    axes[0, -1].legend(fontsize=7)
    fig.suptitle(_note(metrics), fontsize=8)
    return fig

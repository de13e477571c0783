"""Self-describing xarray results: coordinates, units, long names and provenance attributes."""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import xarray as xr

from . import __version__

FILL_ATTRS = {"units": "1", "long_name": "fill level (liquid depth / tank height)"}
TIME_ATTRS = {"units": "s", "long_name": "time"}


def fill_coord(fills) -> xr.DataArray:
    """The `fill` coordinate (fraction) with its attributes."""
    return xr.DataArray(np.asarray(fills, dtype=float), dims="fill", attrs=FILL_ATTRS)


def json_attr(value) -> str:
    """A dict or list as a NetCDF attribute: JSON (``json.loads`` reads it back), keys sorted."""
    return json.dumps(value, sort_keys=True, default=str)


def provenance(*, dataset: str, dataset_config: Mapping, stage: str, settings: Mapping | None = None) -> dict:
    """Global attributes every result carries: what the data are, which settings made them."""
    return {
        "title": f"sloshride {stage}: dataset {dataset}",
        "dataset": dataset,
        "data_provenance": dataset_config.get("provenance", "unknown"),
        "data_description": " ".join(str(dataset_config.get("description", "")).split()),
        "stage": stage,
        "settings": json_attr(settings or {}),
        "software": f"sloshride {__version__}",
        "Conventions": "CF-1.10",
    }


def write_netcdf(ds: xr.Dataset, path: str | Path) -> None:
    """Write `ds` atomically (a temporary file renamed into place: no partial output on failure)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(path.suffix + ".part")
    try:
        ds.to_netcdf(tmp)
        tmp.replace(path)
    finally:
        tmp.unlink(missing_ok=True)

"""Monte-Carlo ensembles of the half-car on ISO 8608 roads: paired slosh off/on records, means and 95 % intervals.

Each road record (seed ``1 .. N`` of ``halfcar.ensemble.seeds``, ``duration`` s) is driven with the slosh off and
on (common random numbers) by :func:`sloshride.stages.sweep.simulate_batch` with the stage's tyre law (the
unilateral tyre: wheel lift-off), and reduced to every indicator of :func:`sloshride.stages.ride.indicators`.
:func:`statistics` turns the records into ``(statistic = mean, ci_low, ci_high)``:

- an r.m.s. indicator ``v`` (name ending ``_rms``, and ``relative_dynamic_tyre_load``): the pooled r.m.s.
  ``sqrt(mean(v^2))`` (the r.m.s. of all records end to end, the estimator of the expected r.m.s.), interval by
  the delta method on ``mean(v^2)``;
- every other indicator: the mean, Student-t interval;
- slosh changes: the pooled ratio ``sqrt(mean(v_on^2) / mean(v_off^2)) - 1`` (r.m.s.) or ``mean(v_on) /
  mean(v_off) - 1`` (others), interval by the delta method on the log of the ratio of the paired means
  (:func:`ratio_interval`), which uses the covariance of the pair: common random numbers make it narrow.

Records start at the static equilibrium on their first road heights (as the half-car stage's); no warm-up is
cut, so a record's start-up transient is part of each indicator (its share falls as 1 / duration).
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping, Sequence

import numpy as np
import xarray as xr
from scipy import stats as scipy_stats

from ..results import fill_coord
from ..tank import Tank
from ..vehicle import halfcar
from . import expected, ride, sweep

#: Two-sided confidence level of every interval.
CONFIDENCE = 0.95
STATISTICS = ("mean", "ci_low", "ci_high")
STATISTIC_ATTRS = {"long_name": "ensemble statistic: mean (pooled r.m.s. for r.m.s. indicators, pooled ratio for "
                                "slosh changes) and the bounds of its 95 % confidence interval"}
CI_METHOD = ("95 % intervals: delta method (normal quantile) on the pooled mean square (r.m.s. indicators) and on "
             "the log of the paired pooled ratio (slosh changes, covariance of the slosh off/on pair included); "
             "Student-t on the mean for other indicators")


def ensemble_spec(road_spec: Mapping, *, fills: Sequence[float], speed: float, settings: Mapping,
                  source: str) -> dict:
    """The :mod:`sloshride.stages.sweep` spec of one ISO 8608 road's ensemble (one class, one speed, seeds 1..N)."""
    return {"source": source, "fills": [float(f) for f in fills], "road_classes": [road_spec["class"]],
            "speeds": [float(speed)], "seeds": list(range(1, int(settings["seeds"]) + 1)),
            "coherence": road_spec["coherence"], "duration": float(settings["duration"]), "dt": float(settings["dt"]),
            "batches": int(settings["batches"])}


def simulate_records(params: xr.Dataset, *, batch: int, source: str, tank: Tank, vehicle: halfcar.VehicleParameters,
                     roads: Mapping[str, Mapping], settings: Mapping, hold: str, gravity_roll_stiffness: bool,
                     settle_band: float, tyre_contact: str, fixed_liquid_inertia: str) -> xr.Dataset:
    """Per-record indicators of batch `batch` (a slice of the seeds) on every ISO 8608 road, over
    (road, seed, fill, slosh); the slosh changes and the roll lag over (road, seed, fill)."""
    per_road = []
    for name, spec in expected.iso_roads(roads).items():
        s = ensemble_spec(spec, fills=params.fill.values, speed=vehicle.speed, settings=settings, source=source)
        ds = sweep.simulate_batch(params, s, batch=batch, tank=tank, vehicle=vehicle, hold=hold,
                                  gravity_roll_stiffness=gravity_roll_stiffness, settle_band=settle_band,
                                  tyre_contact=tyre_contact, fixed_liquid_inertia=fixed_liquid_inertia)
        ds = ds.isel(design=0, drop=True).swap_dims(road_case="seed").drop_vars(["road_case", "road_class", "speed"])
        per_road.append(ds.expand_dims(road=[name]))
    out = xr.concat(per_road, dim="road")
    out["road"].attrs["long_name"] = "road profile"
    return out


def _is_rms(name: str) -> bool:
    return name.endswith("_rms") or name == "relative_dynamic_tyre_load"


def ratio_interval(a: np.ndarray, b: np.ndarray, *, axis: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Ratio ``mean(a) / mean(b)`` of paired samples and its delta-method interval (level :data:`CONFIDENCE`).

    ``var(log(abar / bbar)) = (s_a^2 / abar^2 + s_b^2 / bbar^2 - 2 s_ab / (abar bbar)) / N`` (first order), the
    interval ``ratio exp(+-z sd)``, z the normal quantile. NaN pairs are dropped.
    """
    ok = np.isfinite(a) & np.isfinite(b)
    a, b = np.where(ok, a, np.nan), np.where(ok, b, np.nan)
    n = ok.sum(axis=axis)
    ma, mb = np.nanmean(a, axis=axis), np.nanmean(b, axis=axis)
    da, db = a - np.expand_dims(ma, axis), b - np.expand_dims(mb, axis)
    with np.errstate(divide="ignore", invalid="ignore"):
        va, vb, cab = (np.nansum(x, axis=axis) / (n - 1) for x in (da * da, db * db, da * db))
        var_log = (va / ma**2 + vb / mb**2 - 2 * cab / (ma * mb)) / n
        ratio = ma / mb
        half = scipy_stats.norm.ppf(0.5 + CONFIDENCE / 2) * np.sqrt(np.maximum(var_log, 0.0))
    return ratio, ratio * np.exp(-half), ratio * np.exp(half)


def mean_interval(v: np.ndarray, *, axis: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mean of `v` along `axis` and its Student-t interval (NaN dropped)."""
    n = np.isfinite(v).sum(axis=axis)
    with np.errstate(divide="ignore", invalid="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN slices (no lift-off in any record): NaN
        m, sd = np.nanmean(v, axis=axis), np.nanstd(v, axis=axis, ddof=1)
        half = scipy_stats.t.ppf(0.5 + CONFIDENCE / 2, np.maximum(n - 1, 1)) * sd / np.sqrt(n)
    return m, m - half, m + half


def rms_interval(v: np.ndarray, *, axis: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Pooled r.m.s. ``sqrt(mean(v^2))`` and its interval: the normal interval of ``mean(v^2)``, square-rooted."""
    m, lo, hi = mean_interval(v**2, axis=axis)
    with np.errstate(invalid="ignore"):
        return np.sqrt(m), np.sqrt(np.maximum(lo, 0.0)), np.sqrt(hi)


def statistics(records: xr.Dataset, *, attrs: Mapping) -> xr.Dataset:
    """Ensemble statistics over (statistic, fill, road, slosh) of the per-record indicators of :func:`simulate_records`.

    Slosh changes are formed here from the pooled values (the per-record ``*_slosh_change`` are not averaged: a
    mean of ratios is biased); the roll lag (no slosh axis) is averaged.
    """
    out = xr.Dataset(coords={"statistic": ("statistic", list(STATISTICS), STATISTIC_ATTRS),
                             "fill": fill_coord(records.fill.values), "road": records.road,
                             "slosh": records.slosh}, attrs=dict(attrs))
    n = records.seed.size
    for name, var in records.data_vars.items():
        if name.endswith("_slosh_change"):
            continue
        v = var.transpose("seed", ...)
        three = rms_interval(v.values) if _is_rms(name) else mean_interval(v.values)
        dims = v.dims[1:]
        out[name] = (("statistic", *dims), np.stack(three), {**var.attrs, "long_name": "ensemble " +
                                                                var.attrs["long_name"]})
        changed = f"{name}_slosh_change"
        if changed in records and "slosh" in dims:
            on, off = (v.sel(slosh=s).values for s in (1, 0))
            ratio = ratio_interval(on**2, off**2) if _is_rms(name) else ratio_interval(on, off)
            ratio = tuple(np.sqrt(r) for r in ratio) if _is_rms(name) else ratio
            out[changed] = (("statistic", *[d for d in dims if d != "slosh"]), np.stack(ratio) - 1.0,
                            {"units": "1", "long_name": "ensemble " + records[changed].attrs["long_name"]})
    out = out.transpose("statistic", "fill", "road", ...)
    out["record_sd_roll_angle_rms_slosh_change"] = (
        ("fill", "road"), records.roll_angle_rms_slosh_change.std("seed", ddof=1).transpose("fill", "road").values,
        {"units": "1", "long_name": "standard deviation of one record's slosh change of r.m.s. roll (spread of a "
                                    "single record)"})
    out.attrs.update(n_records=n, ci_method=CI_METHOD, confidence=CONFIDENCE)
    return out


def gather(batches: Sequence[xr.Dataset], *, seeds: int) -> xr.Dataset:
    """Per-record indicators of every batch, seeds 1..N each once (an error otherwise)."""
    ds = xr.concat(list(batches), dim="seed").sortby("seed")
    if list(ds.seed.values) != list(range(1, seeds + 1)):
        raise ValueError(f"ensemble batches hold seeds {list(ds.seed.values)}; expected 1 .. {seeds} once each")
    return ds


def records_simulated(settings: Mapping, roads: Mapping[str, Mapping], fills: Sequence[float]) -> int:
    """Scenarios an ensemble simulates: seeds x ISO roads x fills x slosh off/on."""
    return int(settings["seeds"]) * len(expected.iso_roads(roads)) * len(fills) * len(ride.SLOSH)

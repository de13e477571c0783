"""Monte-Carlo ensembles of the half-car on ISO 8608 roads: paired slosh off/on records, means and 95 % intervals.

Each road record (seed ``1 .. N`` of ``halfcar.ensemble.seeds``, ``duration`` s) is driven with the slosh off and
on (common random numbers) by :func:`sloshride.stages.sweep.simulate_batch` and reduced to every indicator of
:func:`sloshride.stages.ride.indicators`. Two levels (a two-level Monte-Carlo, as in multilevel Monte-Carlo):
every record with the linear tyre (cheap: block solver), and the ``unilateral_seeds`` records spread over the
seeds also with the stage's tyre law (the unilateral tyre: each flight is stepped). The stage's expected value is
``E[x_lin] + E[x_stage - x_lin]``: the first from all N records, the second from the paired difference, which is
exactly zero in every record whose tyres stay down (there the two solvers agree bit for bit) and small elsewhere.
:func:`statistics` turns the records into ``(statistic = mean, ci_low, ci_high)``:

- an r.m.s. indicator ``v`` (name ending ``_rms``, and ``relative_dynamic_tyre_load``): the pooled r.m.s.
  ``sqrt(mean(v^2))`` (the r.m.s. of all records end to end, the estimator of the expected r.m.s.);
- every other indicator: the mean; the lift-off indicators from the nonlinear records alone;
- slosh changes: the pooled ratio ``sqrt(mean(v_on^2) / mean(v_off^2)) - 1`` (r.m.s.) or ``mean(v_on) /
  mean(v_off) - 1`` (others);

each with a 95 % delta-method interval (:func:`interval`, :func:`ratio_interval`) that includes the covariance of
the slosh off/on pair (common random numbers make it narrow). Records start at the static equilibrium on their
first road heights (as the half-car stage's); no warm-up is cut, so a record's start-up transient is part of each
indicator (its share falls as 1 / duration).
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
CI_METHOD = ("95 % intervals, normal quantile, delta method on the influence functions of the two-level mean "
             "(linear tyre on every record plus the paired stage-minus-linear difference on a subset): on the pooled "
             "mean square (r.m.s. indicators, then square-rooted), on the mean (others) and on the log of the pooled "
             "slosh off/on ratio (slosh changes, the covariance of the pair included)")


def ensemble_spec(road_spec: Mapping, *, fills: Sequence[float], speed: float, settings: Mapping, source: str,
                  seeds: Sequence[int] | None = None, batches: int | None = None) -> dict:
    """The :mod:`sloshride.stages.sweep` spec of one ISO 8608 road's ensemble (one class, one speed; seeds 1..N
    unless `seeds` are given)."""
    return {"source": source, "fills": [float(f) for f in fills], "road_classes": [road_spec["class"]],
            "speeds": [float(speed)],
            "seeds": list(range(1, int(settings["seeds"]) + 1)) if seeds is None else [int(k) for k in seeds],
            "coherence": road_spec["coherence"], "duration": float(settings["duration"]), "dt": float(settings["dt"]),
            "batches": int(settings["batches"]) if batches is None else batches}


def unilateral_seeds(seeds: int, unilateral: int) -> list[int]:
    """The `unilateral` seeds of ``1 .. seeds`` also driven with the nonlinear tyre, spread evenly (every batch
    gets its share)."""
    n = min(int(unilateral), int(seeds))
    return sorted({int(k) for k in np.round(np.linspace(1, seeds, n))})


def simulate_records(params: xr.Dataset, *, batch: int, source: str, tank: Tank, vehicle: halfcar.VehicleParameters,
                     roads: Mapping[str, Mapping], settings: Mapping, hold: str, gravity_roll_stiffness: bool,
                     settle_band: float, tyre_contact: str, fixed_liquid_inertia: str) -> xr.Dataset:
    """Per-record indicators of batch `batch` (a slice of the seeds) on every ISO 8608 road, over
    (tyre, road, seed, fill, slosh); the slosh changes and the roll lag without slosh.

    ``tyre = linear`` for every seed; ``tyre = `` `tyre_contact` only for the seeds of :func:`unilateral_seeds`
    (NaN elsewhere); with ``tyre_contact = linear`` the two are the same records.
    """
    n = int(settings["seeds"])
    mine = list(range(1, n + 1))[sweep.batch_slices(n, int(settings["batches"]))[batch]]
    nonlinear = [k for k in unilateral_seeds(n, settings["unilateral_seeds"]) if k in mine]
    common = dict(tank=tank, vehicle=vehicle, hold=hold, gravity_roll_stiffness=gravity_roll_stiffness,
                  settle_band=settle_band, fixed_liquid_inertia=fixed_liquid_inertia)
    per_road = []
    for name, spec in expected.iso_roads(roads).items():
        runs = []
        for tyre, seeds in (("linear", mine), (tyre_contact, nonlinear)):
            if tyre == "linear" and runs:
                runs.append(runs[0].sel(seed=nonlinear))
                continue
            s = ensemble_spec(spec, fills=params.fill.values, speed=vehicle.speed, settings=settings, source=source,
                              seeds=seeds, batches=1)
            ds = sweep.simulate_batch(params, s, batch=0, tyre_contact=tyre, **common)
            runs.append(ds.isel(design=0, drop=True).swap_dims(road_case="seed")
                        .drop_vars(["road_case", "road_class", "speed"]))
        both = xr.concat(runs, dim=xr.DataArray(list(TYRES), dims="tyre"), join="outer")
        per_road.append(both.expand_dims(road=[name]))
    out = xr.concat(per_road, dim="road")
    out["road"].attrs["long_name"] = "road profile"
    out["tyre"].attrs["long_name"] = f"tyre law: linear, and the stage's ({tyre_contact}) on a subset of the seeds"
    return out


#: The two levels of the records: the linear tyre (every seed) and the stage's tyre law (a subset).
TYRES = ("linear", "stage")


def _is_rms(name: str) -> bool:
    return name.endswith("_rms") or name == "relative_dynamic_tyre_load"


def two_level(linear: np.ndarray, stage: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two-level Monte-Carlo mean of the stage's tyre law and its influence functions, along axis 0 (records).

    ``m = mean_N(x_lin) + mean_n(x_stage - x_lin)`` with the difference over the n records that have both
    (``stage`` NaN elsewhere): unbiased for ``E[x_stage]``, and the paired difference (zero wherever no tyre
    lifts) has a small variance. Influence ``psi_i = c_N (x_lin,i - mean_N) + c_n (N / n) [i in n] (d_i - mean_n(d))``
    with ``c_k = sqrt(k / (k - 1))`` (the unbiased sample variances), so ``var(m) = sum psi_i^2 / N^2`` (exact for
    the mean). With n = N it is the plain mean of `stage`.
    Records where `linear` is NaN (no value in that record) are dropped from both levels, non-finite values
    (a diverged record: a roll-over) from their level.
    """
    lin = np.asarray(linear, dtype=float)
    lin = np.where(np.isfinite(lin), lin, np.nan)
    d = np.asarray(stage, dtype=float) - lin
    d = np.where(np.isfinite(d), d, np.nan)  # a diverged record (inf) is left out: counted by statistics()
    big, small = np.isfinite(lin), np.isfinite(d)
    n_big, n_small = big.sum(axis=0), small.sum(axis=0)
    with np.errstate(divide="ignore", invalid="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN slices (no value in any record): NaN
        m_lin, m_d = np.nanmean(lin, axis=0), np.nanmean(d, axis=0)
        psi = (np.where(big, np.sqrt(n_big / (n_big - 1)) * (lin - m_lin), 0.0)
               + np.where(small, np.sqrt(n_small / (n_small - 1)) * (n_big / n_small) * (d - m_d), 0.0))
    return m_lin + m_d, psi / np.where(n_big > 0, n_big, np.nan)


def interval(estimate: np.ndarray, psi: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``estimate +- z sqrt(sum psi^2)`` (psi already divided by N), z the normal quantile of :data:`CONFIDENCE`."""
    half = scipy_stats.norm.ppf(0.5 + CONFIDENCE / 2) * np.sqrt(np.nansum(psi**2, axis=0))
    return estimate, estimate - half, estimate + half


def ratio_interval(num: tuple[np.ndarray, np.ndarray], den: tuple[np.ndarray, np.ndarray]
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Ratio of two estimates ``(m, psi)`` of :func:`two_level` and its delta-method interval on the log:
    ``psi_log = psi_num / m_num - psi_den / m_den`` (the pair's covariance included), ``ratio exp(+-z sd)``."""
    (mn, pn), (md, pd) = num, den
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = mn / md
        _, lo, hi = interval(np.zeros_like(ratio), pn / mn - pd / md)
    return ratio, ratio * np.exp(lo), ratio * np.exp(hi)


def statistics(records: xr.Dataset, *, attrs: Mapping) -> xr.Dataset:
    """Ensemble statistics over (statistic, fill, road, slosh) of the records of :func:`simulate_records`.

    Every indicator is the two-level mean (:func:`two_level`) of the stage's tyre law, except the lift-off
    indicators (:data:`sloshride.stages.ride.LIFT_OFF_INDICATORS`), which are means over the nonlinear records
    alone (with the linear tyre they count pulling, not lifting). r.m.s. indicators are pooled (``sqrt`` of the
    mean square); slosh changes are formed from the pooled values (the per-record ``*_slosh_change`` are not
    averaged: a mean of ratios is biased). Besides, ``linear_<name>`` holds the linear-tyre ensemble's mean and
    interval of the slosh change of r.m.s. roll (the check against the spectral value).
    """
    coords = {"statistic": ("statistic", list(STATISTICS), STATISTIC_ATTRS), "fill": fill_coord(records.fill.values),
              "road": records.road, "slosh": records.slosh}
    out = xr.Dataset(coords=coords, attrs=dict(attrs))
    for name, var in records.data_vars.items():
        if name.endswith("_slosh_change"):
            continue
        v = var.transpose("tyre", "seed", ...)
        dims = v.dims[2:]
        lin, stage = (v.sel(tyre=t).values for t in TYRES)
        if name in ride.LIFT_OFF_INDICATORS:
            lin = stage  # the nonlinear records only
        rms = _is_rms(name)
        est = two_level(lin**2, stage**2) if rms else two_level(lin, stage)
        three = interval(*est)
        if rms:
            three = tuple(np.sqrt(np.maximum(x, 0.0)) for x in three)
        out[name] = (("statistic", *dims), np.stack(three), {**var.attrs, "long_name": "ensemble " +
                                                                var.attrs["long_name"]})
        changed = f"{name}_slosh_change"
        if changed in records and "slosh" in dims:
            k = dims.index("slosh")
            on, off = ((np.take(est[0], s, axis=k), np.take(est[1], s, axis=k + 1)) for s in (1, 0))
            ratio = ratio_interval(on, off)
            ratio = tuple(np.sqrt(r) for r in ratio) if rms else ratio
            out[changed] = (("statistic", *[d for d in dims if d != "slosh"]), np.stack(ratio) - 1.0,
                            {"units": "1", "long_name": "ensemble " + records[changed].attrs["long_name"]})
            if name == "roll_angle_rms":
                lin_on, lin_off = (two_level(np.take(lin, s, axis=k + 1) ** 2, np.take(lin, s, axis=k + 1) ** 2)
                                   for s in (1, 0))
                r = tuple(np.sqrt(x) - 1.0 for x in ratio_interval(lin_on, lin_off))
                out[f"linear_{changed}"] = (("statistic", *[d for d in dims if d != "slosh"]), np.stack(r),
                                            {"units": "1", "long_name": "ensemble with the linear tyre: "
                                                                        + records[changed].attrs["long_name"]})
    out = out.transpose("statistic", "fill", "road", ...)
    spread = records.roll_angle_rms_slosh_change.sel(tyre="linear").std("seed", ddof=1)
    out["record_sd_roll_angle_rms_slosh_change"] = (
        ("fill", "road"), spread.transpose("fill", "road").values,
        {"units": "1", "long_name": "standard deviation of one record's slosh change of r.m.s. roll, linear tyre "
                                    "(the spread of a single record)"})
    stage = records.roll_angle_rms.sel(tyre="stage")
    out["diverged_records"] = (
        ("fill", "road", "slosh"), np.isinf(stage).sum("seed").transpose("fill", "road", "slosh").values,
        {"units": "1", "long_name": "records with the stage's tyre law whose roll diverged (a wheel off the ground "
                                    "and the weight's roll moment exceed the remaining roll stiffness: roll-over "
                                    "of the linearised half-car); left out of every mean"})
    n_stage = int(np.isfinite(stage).any(["road", "fill", "slosh"]).sum())
    out.attrs.update(n_records=records.seed.size, n_records_stage_tyre=n_stage, ci_method=CI_METHOD,
                     confidence=CONFIDENCE)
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

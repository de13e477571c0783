"""Validation, equivalent model against the dataset's moments (paper Figs. 11-12).

Each identified parameter set is simulated from rest under each excitation and compared with the dataset's
moment of that excitation where it exists: NRMSE, correlation (Eq. 13), peak error and lag
(cross-correlation). :func:`equivalent_checks` turns the metrics into the summary's checks
(:mod:`sloshride.stages.validation_summary`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import xarray as xr

from ..results import TIME_ATTRS, fill_coord, json_attr
from ..slosh import equivalent, excitation
from ..tank import Tank
from .validation_bench import correlation
from .validation_summary import PROVENANCE_LABELS, Check, within


def simulate_moment(parameters: Mapping[str, float], spec: Mapping, time: np.ndarray) -> np.ndarray:
    """Moment (N m) of the equivalent model from rest at t = 0 under `spec`, on the uniform grid `time`.

    :func:`sloshride.slosh.equivalent.moment_response` with the hold of
    :func:`sloshride.slosh.excitation.hold`: exact (ZOH, mid-interval samples) for
    a step whose edges lie on the grid, FOH for a harmonic. NaN everywhere if
    omega, xi, m1 or h1 is not finite (a failed identification). The fixed
    mass acts only through ``-m0 h0 a``: where ``a = 0`` (a free decay) the
    moment does not depend on m0 h0, so an unidentified h0 (NaN, as the
    ``paper`` method leaves it when m1 exceeds the liquid) makes the moment
    NaN only while the tank accelerates.
    """
    keys = ("natural_frequency", "damping_ratio", "sloshing_mass", "sloshing_height")
    if not all(np.isfinite(parameters[k]) for k in keys):
        return np.full(np.shape(time), np.nan)
    dt = float(time[1] - time[0])
    hold = excitation.hold(spec)
    accel = excitation.acceleration(spec, time + (0.5 * dt if hold == "zoh" else 0.0))
    sloshing = equivalent.moment_response(
        time, accel, omega=parameters["natural_frequency"], xi=parameters["damping_ratio"],
        m1=parameters["sloshing_mass"], h1=parameters["sloshing_height"], m0=0.0, h0=0.0, hold=hold)
    rigid = np.where(accel == 0, 0.0, -parameters["fixed_mass"] * parameters["fixed_height"] * accel)
    return sloshing + rigid


def phase_lag(time: np.ndarray, model: np.ndarray, data_time: np.ndarray, data: np.ndarray, *,
              max_lag: float) -> float:
    """Lag (s) of `model` behind `data` from their cross-correlation, positive when the model is late.

    `model` is on the uniform grid `time` (step ``dt``). For each lag ``k dt``
    with ``|k dt| <= max_lag`` the Eq. 13 correlation of ``model(t_d + k dt)``
    (interpolated on the grid) with ``data(t_d)`` is computed over the data
    times ``t_d`` for which ``t_d + k dt`` stays within the data's span (so
    both curves are compared over the same window: a model that also covers
    an excitation phase the data lack is not shifted into it), with at least
    half the data times; the lag is the ``k dt`` of the largest. The data are
    never interpolated (across a step's jump that would invent values). A
    copy ``model(t) = data(t - tau)`` gives exactly 1 at ``k dt = tau``: a lag
    on the grid is found exactly, any other to ``dt / 2``. Lags where the
    shifted model is NaN are skipped. Keep `max_lag` below half a period:
    beyond it the lag is ambiguous by whole periods.
    """
    dt = float(time[1] - time[0])
    k_max = int(np.floor(max_lag / dt + 1e-9))
    lags = np.arange(-k_max, k_max + 1)
    r = np.full(lags.size, np.nan)
    for i, k in enumerate(lags):
        shifted = data_time + k * dt
        ok = (shifted >= max(time[0], data_time[0]) - 1e-9) & (shifted <= min(time[-1], data_time[-1]) + 1e-9)
        if ok.sum() >= max(3, data_time.size // 2):
            r[i] = correlation(np.interp(shifted[ok], time, model), data[ok])
    if not np.isfinite(r).any():
        return float("nan")
    return float(lags[int(np.nanargmax(r))] * dt)


def compare_moments(time: np.ndarray, model: np.ndarray, data_time: np.ndarray, data: np.ndarray, *,
                    period: float) -> dict[str, float]:
    """NRMSE, correlation, peak error and lag of a model moment against data.

    `model` is on the uniform simulation grid `time`; `data` at `data_time`.
    The amplitude metrics are computed at the data times inside the grid's
    span, with the model interpolated there (exact where a data time is a
    grid time), so no interpolated data enter them (interpolating data
    across the step's jump would invent values):

    ``nrmse`` = r.m.s.(model - data) / (max - min of data) (the fitting
    stage's normalisation); ``correlation`` Eq. 13; ``peak_error`` =
    (max |model| - max |data|) / max |data|.

    ``lag`` from :func:`phase_lag` within half of `period` (NaN if `period`
    is not finite); ``lag_fraction`` = lag / `period`. All NaN if fewer than
    three data times fall in the grid or the model is not finite at them (an
    unidentified parameter set). Lags that shift the model into a span where
    it is NaN (the excitation phase of a set without h0) are not considered.
    """
    nan = {k: float("nan") for k in ("nrmse", "correlation", "peak_error", "lag", "lag_fraction")}
    inside = (data_time >= time[0] - 1e-9) & (data_time <= time[-1] + 1e-9)
    if inside.sum() < 3:
        return nan
    t_d, d = data_time[inside], data[inside]
    m = np.interp(t_d, time, model)
    if not np.isfinite(m).all():
        return nan
    peak = np.max(np.abs(d))
    lag = float("nan")
    if np.isfinite(period) and period > 0:
        lag = phase_lag(time, model, t_d, d, max_lag=0.5 * period)
    return {"nrmse": float(np.sqrt(np.mean((m - d) ** 2)) / np.ptp(d)), "correlation": correlation(m, d),
            "peak_error": float((np.max(np.abs(m)) - peak) / peak), "lag": lag,
            "lag_fraction": lag / period if np.isfinite(lag) else float("nan")}


@dataclass(frozen=True)
class ParameterSet:
    """One identification method's equivalent-model parameters at the validated fills."""

    method: str
    source: str
    values: list[dict[str, float]]
    usable: list[bool]
    flags: list[str]


def parameter_sets(parameter_files: Mapping[str, xr.Dataset], fills: Sequence[float],
                   tank: Tank) -> list[ParameterSet]:
    """Every method of every parameter file, at `fills`.

    A fill present in a file is taken as it is; one between its fills is
    interpolated (:func:`sloshride.slosh.equivalent.interpolate`) and flagged; one
    outside its range gives NaN parameters, flagged. A method name that
    occurs in two files is prefixed with the file's label.
    """
    sets, seen = [], set()
    fills = np.asarray(fills, dtype=float)
    for label, ds in parameter_files.items():
        for method in [str(m) for m in ds.identification.values]:
            p = ds.sel({"identification": method})
            values, usable, flags = [], [], []
            for fill in fills:
                hit = np.flatnonzero(np.isclose(p.fill.values, fill, atol=1e-6))
                if hit.size:
                    q = p.isel(fill=int(hit[0]))
                    values.append({k: float(q[k]) for k in equivalent.PARAMETERS})
                    usable.append(bool(int(q.usable)))
                    flags.append(str(q.flags.item()))
                    continue
                try:
                    q = equivalent.interpolate(ds, method, np.array([fill]), tank.liquid_mass(np.array([fill])))
                except ValueError as err:
                    values.append({k: float("nan") for k in equivalent.PARAMETERS})
                    usable.append(False)
                    flags.append(str(err))
                    continue
                values.append({k: float(q[k].values[0]) for k in equivalent.PARAMETERS})
                usable.append(False)
                flags.append("interpolated between identified fills (PCHIP)")
            name = method if method not in seen else f"{label}:{method}"
            seen.add(name)
            sets.append(ParameterSet(name, label, values, usable, flags))
    return sets


def equivalent_dataset(sets: Sequence[ParameterSet], data: Mapping[str, xr.Dataset | None],
                       specs: Mapping[str, Mapping], fills: Sequence[float], *, dt: float, end_time: float,
                       attrs: Mapping) -> xr.Dataset:
    """Equivalent model vs data over (excitation, identification, fill), with the histories for Figs. 11-12.

    Parameters
    ----------
    sets : sequence of ParameterSet
        From :func:`parameter_sets`; flagged sets are compared too (``usable`` = 0).
    data : mapping
        Excitation name -> moments Dataset (``moment`` over fill, time, as from
        :func:`sloshride.stages.extraction.collect_moments`) or None where the
        dataset has no moment of that excitation.
    specs : mapping
        Excitation name -> excitation spec.
    fills : sequence of float
    dt, end_time : float
        The model is simulated from rest on ``0, dt, ..., end_time`` (the
        paper's Simulink run: 0.001 s, 5000 steps) and compared with the data
        at the data times (:func:`compare_moments`). ``data_moment`` holds the
        data interpolated linearly onto that grid where they exist, for figures.
    attrs : mapping
        Global attributes (provenance).
    """
    time = dt * np.arange(int(round(end_time / dt)) + 1)
    excs, methods, fills = list(specs), [s.method for s in sets], np.asarray(fills, dtype=float)
    shape = (len(excs), len(methods), fills.size)
    model = np.full((*shape, time.size), np.nan)
    observed = np.full((len(excs), fills.size, time.size), np.nan)
    metric_names = ("nrmse", "correlation", "peak_error", "lag", "lag_fraction")
    metrics = {k: np.full(shape, np.nan) for k in metric_names}
    period = np.full(shape, np.nan)
    for e, exc in enumerate(excs):
        spec = specs[exc]
        ds = data.get(exc)
        for f, fill in enumerate(fills):
            if ds is not None:
                m = ds.moment.sel(fill=fill)
                t = m.time.values
                inside = (time >= t[0] - 1e-12) & (time <= t[-1] + 1e-12)
                observed[e, f, inside] = np.interp(time[inside], t, m.values)
            for s, pset in enumerate(sets):
                p = pset.values[f]
                model[e, s, f] = simulate_moment(p, spec, time)
                period[e, s, f] = (1 / spec["frequency"] if spec["type"] == "harmonic"
                                   else 2 * np.pi / p["natural_frequency"])
                if ds is not None:
                    res = compare_moments(time, model[e, s, f], t, m.values, period=period[e, s, f])
                    for k in metric_names:
                        metrics[k][e, s, f] = res[k]
    dims = ("excitation", "identification", "fill")
    info = {
        "nrmse": ("1", "r.m.s. model - data / (max - min of data)"),
        "correlation": ("1", "correlation coefficient of model and data moments (Eq. 13)"),
        "peak_error": ("1", "(max |model| - max |data|) / max |data|"),
        "lag": ("s", "lag of the model behind the data (cross-correlation), positive = model late"),
        "lag_fraction": ("1", "lag / reference_period"),
    }
    out = xr.Dataset({k: (dims, metrics[k], {"units": u, "long_name": ln}) for k, (u, ln) in info.items()},
                     coords={"excitation": ("excitation", excs, {"long_name": "excitation (config.yaml excitations)"}),
                             "identification": ("identification", methods, {"long_name": "identification method"}),
                             "fill": fill_coord(fills), "time": ("time", time, TIME_ATTRS)},
                     attrs=dict(attrs))
    out["reference_period"] = (dims, period, {"units": "s", "long_name":
                               "period of the lag: forcing period (harmonic) or model's natural period (step)"})
    out["model_moment"] = ((*dims, "time"), model, {"units": "N m", "long_name":
                           "equivalent-model moment about the tank bottom centre, from rest at t = 0"})
    out["data_moment"] = (("excitation", "fill", "time"), observed, {"units": "N m", "long_name":
                          "dataset moment about the tank bottom centre (NaN where the dataset has none)"})
    out["data_available"] = ("excitation", np.array([data.get(x) is not None for x in excs], dtype=np.int8),
                             {"units": "1", "long_name": "1 if the dataset has moments of this excitation"})
    out["usable"] = (("identification", "fill"), np.array([s.usable for s in sets], dtype=np.int8),
                     {"units": "1", "long_name": "1 if the parameter set is usable (not flagged)"})
    out["flags"] = (("identification", "fill"), np.array([s.flags for s in sets], dtype=object),
                    {"long_name": "reasons the parameter set is flagged (empty = none)"})
    out["method_source"] = ("identification", np.array([s.source for s in sets], dtype=object),
                            {"long_name": "parameter file the method comes from"})
    out.attrs.update(excitations=json_attr({k: dict(v) for k, v in specs.items()}), simulation_dt_s=dt,
                     end_time_s=end_time)
    return out


# ---------------------------------------------------------------------------------------------------------
# Pass/fail


def equivalent_passes(q: xr.Dataset, settings: Mapping) -> np.ndarray:
    """Per fill of one (excitation, method): all four thresholds of :func:`equivalent_checks` met."""
    return (within(q.nrmse.values, maximum=settings["max_nrmse"])
            & within(q.correlation.values, minimum=settings["min_correlation"])
            & within(q.peak_error.values, maximum=settings["max_peak_error"])
            & within(q.lag_fraction.values, maximum=settings["max_lag_fraction"]))


def equivalent_checks(ds: xr.Dataset, settings: Mapping) -> list[Check]:
    """One check per (excitation with data, method): every fill within all four thresholds.

    Thresholds: ``max_nrmse``, ``min_correlation``, ``max_peak_error`` (|relative|) and
    ``max_lag_fraction`` (|lag| / reference period).
    """
    criterion = (f"NRMSE <= {settings['max_nrmse']}, r >= {settings['min_correlation']}, "
                 f"|peak error| <= {settings['max_peak_error']}, |lag| <= {settings['max_lag_fraction']} period")
    provenance = PROVENANCE_LABELS.get(ds.attrs.get("data_provenance"), ds.attrs.get("data_provenance"))
    checks = []
    for exc in ds.excitation.values:
        if not int(ds.data_available.sel(excitation=exc)):
            continue
        for method in ds.identification.values:
            q = ds.sel({"excitation": exc, "identification": method})
            ok = equivalent_passes(q, settings)
            usable = q.usable.values.astype(bool)
            flagged = ("" if usable.all()
                       else f", parameters flagged (not usable) at {int((~usable).sum())}/{usable.size} fills")
            fills = q.fill.values
            worst = [_worst("NRMSE", q.nrmse.values, fills, "{:.3f}", largest=True),
                     _worst("r", q.correlation.values, fills, "{:.3f}", largest=False),
                     _worst("peak error", q.peak_error.values, fills, "{:+.2f}", largest=True),
                     _worst("lag", q.lag.values, fills, "{:+.3f} s", largest=True)]
            seen = np.isfinite(q.data_moment.values).any(axis=0)
            window = f"compared over t = {q.time.values[seen][0]:g}-{q.time.values[seen][-1]:g} s"
            detail = f"{window}; {int(ok.sum())}/{ok.size} fills pass"
            if not ok.all():
                detail += f" (fail at fill {', '.join(f'{f:g}' for f in fills[~ok])})"
            detail += "; worst: " + ", ".join(worst)
            checks.append(Check(f"equivalent model `{method}` vs moments, {exc}",
                                f"{provenance} moments of dataset {ds.attrs.get('dataset')} vs model "
                                f"({q.method_source.item()}){flagged}", criterion, bool(ok.all()), detail))
    return checks


def _worst(name: str, values: np.ndarray, fills: np.ndarray, fmt: str, *, largest: bool) -> str:
    """``"NRMSE 0.532 (fill 0.9)"``: the worst value (largest magnitude, or smallest) and its fill."""
    if not np.isfinite(values).any():
        return f"{name} not computed"
    i = int(np.nanargmax(np.abs(values))) if largest else int(np.nanargmin(values))
    return f"{name} {fmt.format(values[i])} (fill {fills[i]:g})"


def equivalent_notes(ds: xr.Dataset, specs: Mapping[str, Mapping]) -> list[str]:
    """Cautions: step data that start after the step ended do not test the fixed mass (``-m0 h0 a``)."""
    notes = []
    for exc in ds.excitation.values:
        spec = specs[str(exc)]
        seen = np.isfinite(ds.data_moment.sel(excitation=exc).values).any(axis=0)
        if spec["type"] == "step" and seen.any() and ds.time.values[seen][0] >= excitation.end_time(spec):
            notes.append(f"The {exc} data start at t = {ds.time.values[seen][0]:g} s, after the step ended "
                         f"({excitation.end_time(spec):g} s): only the free decay is compared, so the fixed mass "
                         "m0 h0 (which acts only while the tank accelerates) is not tested.")
    return notes

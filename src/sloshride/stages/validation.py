"""Validation stage: free-surface correlation (paper Eq. 13, Table 6) and equivalent model vs data (Figs. 11-12).

Two checks, each against the data a dataset actually has:

* **Free surface** (the paper's bench test). A simulated free-surface curve
  (the dataset's CFD surfaces, or linear theory) is compared with a
  reference curve (measured bench traces, or, when the dataset has none,
  linear theory's forced response under the same excitation) at each fill
  and monitoring time: Eq. 13 correlation, r.m.s. difference and peak-height
  error. A reference from linear theory is labelled "reference: linear
  theory" everywhere, never "bench".
* **Equivalent model vs moments.** Each identified parameter set is
  simulated from rest under each excitation and compared with the dataset's
  moment of that excitation where it exists: NRMSE, correlation, peak error
  and lag (cross-correlation).

:func:`summary_markdown` states pass/fail of every check against the
``validation:`` thresholds of config.yaml and lists the checks that could
not run and why.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import xarray as xr

from .. import tank as tank_geometry
from ..io.surfaces import SurfaceCurve
from ..results import TIME_ATTRS, fill_coord, json_attr
from ..slosh import equivalent, excitation
from ..tank import Tank
from ..theory import modes as theory
from ..theory.response import forced_response

#: Label of a reference computed from linear theory (never called "bench").
LINEAR_THEORY = "linear theory"

#: How each dataset provenance (config.yaml `datasets.<name>.provenance`) is named in the outputs.
PROVENANCE_LABELS = {"synthetic": "SYNTHETIC (not CFD, not measured)", "cfd": "CFD", "measured": "measured"}


# ---------------------------------------------------------------------------------------------------------
# Curves: common grid and Eq. 13


def overlap_grid(x1: np.ndarray, x2: np.ndarray, *, n_points: int) -> np.ndarray:
    """`n_points` equally spaced positions over the span both abscissae cover, ``[max(min), min(max)]``."""
    if not isinstance(n_points, (int, np.integer)) or n_points < 3:
        raise ValueError(f"n_points={n_points!r} must be an integer >= 3")
    lo, hi = max(np.min(x1), np.min(x2)), min(np.max(x1), np.max(x2))
    if not hi > lo:
        raise ValueError(f"the curves do not overlap: spans [{np.min(x1):g}, {np.max(x1):g}] and "
                         f"[{np.min(x2):g}, {np.max(x2):g}]")
    return np.linspace(lo, hi, n_points)


def resample_pair(x1: np.ndarray, y1: np.ndarray, x2: np.ndarray, y2: np.ndarray, *,
                  n_points: int = 201) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Both curves linearly interpolated onto one uniform grid over their overlapping span.

    Eq. 13 sums products of paired samples, but a digitised bench trace and a
    CFD curve are sampled at different positions (a digitiser clicks densely
    near crests, a CFD stage samples on fixed lines), so they must be paired
    on a common abscissa first. The grid is

    * the **overlap** of the two spans only: outside it one curve would have
      to be extrapolated, i.e. invented;
    * **uniform**: each part of the surface then weighs the same in Eq. 13
      (the sum is a Riemann sum of the continuous correlation integral),
      however densely either curve was sampled;
    * filled by **linear interpolation**, which never overshoots (no invented
      crests) and is second-order accurate in the input spacing.

    `x1` and `x2` must be strictly increasing. Returns ``(grid, y1_on_grid, y2_on_grid)``.
    """
    for name, x in (("x1", x1), ("x2", x2)):
        if np.any(np.diff(x) <= 0):
            raise ValueError(f"{name} must be strictly increasing")
    grid = overlap_grid(x1, x2, n_points=n_points)
    return grid, np.interp(grid, x1, y1), np.interp(grid, x2, y2)


def correlation(y1: np.ndarray, y2: np.ndarray) -> float:
    """Paper Eq. 13, the (Pearson) correlation coefficient of two paired samples.

    ``r = sum (y1 - mean y1)(y2 - mean y2) / sqrt(sum (y1 - mean y1)^2 sum (y2 - mean y2)^2)``.
    It is invariant to ``y -> a y + b`` with ``a > 0`` (so it ignores amplitude
    and the still level) and changes sign with ``a < 0``. NaN when either curve
    is constant (to 1e-12 of its magnitude), where Eq. 13 is undefined.
    """
    y1, y2 = np.asarray(y1, dtype=float), np.asarray(y2, dtype=float)
    if y1.shape != y2.shape or y1.ndim != 1 or y1.size < 2:
        raise ValueError(f"y1 and y2 must be 1-D of equal length >= 2, got shapes {y1.shape} and {y2.shape}")
    d1, d2 = y1 - y1.mean(), y2 - y2.mean()
    s1, s2 = np.sqrt(np.sum(d1**2)), np.sqrt(np.sum(d2**2))
    scale = 1e-12 * np.sqrt(y1.size)
    if s1 <= scale * np.max(np.abs(y1)) or s2 <= scale * np.max(np.abs(y2)):
        return float("nan")
    return float(np.sum(d1 * d2) / (s1 * s2))


def compare_curves(simulated: SurfaceCurve, reference: SurfaceCurve, *, n_points: int,
                   width: float) -> dict[str, np.ndarray | float]:
    """Eq. 13 and amplitude errors of a simulated against a reference free-surface curve.

    On the common grid of :func:`resample_pair`: ``correlation`` (Eq. 13),
    ``rms_difference`` (m), ``peak_height_error`` = highest simulated minus
    highest reference elevation (m; correlation alone ignores amplitude),
    the ``*_wave_height`` (max - min elevation, m) of both, and
    ``overlap_fraction`` = grid span / still free-surface `width`.
    """
    grid, sim, ref = resample_pair(simulated.position, simulated.elevation, reference.position,
                                   reference.elevation, n_points=n_points)
    return {"position": grid, "simulated": sim, "reference": ref, "correlation": correlation(sim, ref),
            "rms_difference": float(np.sqrt(np.mean((sim - ref) ** 2))),
            "peak_height_error": float(sim.max() - ref.max()),
            "simulated_wave_height": float(np.ptp(sim)), "reference_wave_height": float(np.ptp(ref)),
            "overlap_fraction": float((grid[-1] - grid[0]) / width)}


def linear_theory_curves(fills: Sequence[float], tank: Tank, spec: Mapping, *, monitor_times: Sequence[float],
                         n_modes: int, resolution: int, viscosity: float, n_points: int,
                         dt: float = 1e-3) -> list[SurfaceCurve]:
    """Free surface of linear theory's forced response at `monitor_times` (the reference without bench data).

    The tank starts from rest at t = 0 under the excitation `spec`
    (:mod:`sloshride.slosh.excitation`); the modal response
    (:func:`sloshride.theory.response.forced_response`, `n_modes` modes,
    Stokes-layer damping, static correction) is exact for an acceleration
    piecewise linear between samples `dt` apart: second order in `dt` for the
    harmonic, a ramp of one `dt` at each edge of a step. Elevations are above
    the tank bottom (still level ``2 R F`` plus the linear elevation), on
    `n_points` positions across the still free surface.
    """
    t_end = float(max(monitor_times))
    time = dt * np.arange(int(np.ceil(t_end / dt - 1e-9)) + 1)
    accel = excitation.acceleration(spec, time)
    curves = []
    for fill in fills:
        modes = theory.sloshing_modes(float(fill), tank.radius, n_modes=n_modes, resolution=resolution)
        r = forced_response(modes, tank, accel, dt, viscosity=viscosity, snapshot_times=list(monitor_times),
                            n_surface=n_points)
        still = 2 * tank.radius * float(fill)
        for t in monitor_times:
            curves.append(SurfaceCurve(float(fill), float(t), r.lateral_position.values,
                                       r.elevation.sel(snapshot_time=t).values + still, LINEAR_THEORY, 0))
    return curves


def bench_dataset(simulated: Sequence[SurfaceCurve], reference: Sequence[SurfaceCurve], *, radius: float,
                  n_points: int, simulated_label: str, reference_label: str, excitation_name: str,
                  attrs: Mapping) -> xr.Dataset:
    """Table 6 over (fill, monitor_time): Eq. 13 and the amplitude errors, with the resampled curves.

    `simulated` and `reference` must hold the same (fill, time) curves. The
    labels say what each curve is (e.g. ``"CFD surfaces of dataset openfoam"``,
    ``"reference: linear theory"``) and are kept in the attributes
    ``simulated_label``, ``reference_label``; `excitation_name` is the
    excitation both curves were made under.
    """
    key = {(round(c.fill, 6), round(c.time, 6)): c for c in reference}
    fills = sorted({round(c.fill, 6) for c in simulated})
    times = sorted({round(c.time, 6) for c in simulated})
    metrics = ("correlation", "rms_difference", "peak_height_error", "simulated_wave_height",
               "reference_wave_height", "overlap_fraction")
    out = {m: np.full((len(fills), len(times)), np.nan) for m in metrics}
    curves = {m: np.full((len(fills), len(times), n_points), np.nan) for m in ("position", "simulated", "reference")}
    for c in simulated:
        i, j = fills.index(round(c.fill, 6)), times.index(round(c.time, 6))
        if (fills[i], times[j]) not in key:
            raise ValueError(f"no reference curve for fill {c.fill:g} at {c.time:g} s")
        width = float(tank_geometry.free_surface_width(c.fill, radius))
        res = compare_curves(c, key[fills[i], times[j]], n_points=n_points, width=width)
        for m in metrics:
            out[m][i, j] = res[m]
        for m in curves:
            curves[m][i, j] = res[m]
    dims = ("fill", "monitor_time")
    info = {
        "correlation": ("1", "correlation coefficient of the simulated and reference free surface (paper Eq. 13)"),
        "rms_difference": ("m", "r.m.s. difference of the elevations on the common grid"),
        "peak_height_error": ("m", "highest simulated minus highest reference elevation"),
        "simulated_wave_height": ("m", "max - min elevation of the simulated curve on the common grid"),
        "reference_wave_height": ("m", "max - min elevation of the reference curve on the common grid"),
        "overlap_fraction": ("1", "span of the common grid / still free-surface width"),
    }
    ds = xr.Dataset({m: (dims, out[m], {"units": u, "long_name": ln}) for m, (u, ln) in info.items()},
                    coords={"fill": fill_coord(fills),
                            "monitor_time": ("monitor_time", np.asarray(times), {"units": "s",
                                             "long_name": "monitoring time from the start of the excitation"}),
                            "point": ("point", np.arange(n_points), {"long_name": "index on the common grid"})},
                    attrs=dict(attrs))
    ds["position"] = ((*dims, "point"), curves["position"],
                      {"units": "m", "long_name": "lateral position of the common grid (overlap of both curves)"})
    ds["simulated_elevation"] = ((*dims, "point"), curves["simulated"],
                                 {"units": "m", "long_name": "simulated free-surface elevation above the tank bottom"})
    ds["reference_elevation"] = ((*dims, "point"), curves["reference"],
                                 {"units": "m", "long_name": "reference free-surface elevation above the tank bottom"})
    widths = tank_geometry.free_surface_width(np.asarray(fills), radius)[:, None]
    ds["reference_steepness"] = (dims, out["reference_wave_height"] / widths, {"units": "1", "long_name":
                                 "reference wave height / still free-surface width (small for linear theory)"})
    ds.attrs.update(simulated_label=simulated_label, reference_label=reference_label, excitation=excitation_name,
                    radius_m=radius,
                    grid=f"{n_points} uniform points over the overlap of both curves, linear interpolation")
    return ds


# ---------------------------------------------------------------------------------------------------------
# Equivalent model against moment data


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
# Pass/fail and the summary


def within(values: np.ndarray, *, minimum: float | None = None, maximum: float | None = None) -> np.ndarray:
    """True where ``minimum <= value`` and ``|value| <= maximum`` (each if given); NaN never passes."""
    v = np.asarray(values, dtype=float)
    ok = np.isfinite(v)
    if minimum is not None:
        ok &= np.where(ok, v, -np.inf) >= minimum
    if maximum is not None:
        ok &= np.abs(np.where(ok, v, np.inf)) <= maximum
    return ok


@dataclass(frozen=True)
class Check:
    """One line of the summary: what was checked on which data, and whether it passed."""

    name: str
    data: str
    criterion: str
    passed: bool | None  # None: nothing could be assessed
    detail: str


def bench_passes(ds: xr.Dataset, settings: Mapping) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """``(assessed, {"correlation": ok, "peak_height": ok})`` over (fill, monitor_time), as :func:`bench_checks`."""
    assessed = ds.reference_wave_height.values >= settings["min_wave_height"]
    rel_peak = ds.peak_height_error.values / ds.reference_wave_height.values
    return assessed, {"correlation": within(ds.correlation.values, minimum=settings["min_correlation"]),
                      "peak_height": within(rel_peak, maximum=settings["max_peak_error"])}


def equivalent_passes(q: xr.Dataset, settings: Mapping) -> np.ndarray:
    """Per fill of one (excitation, method): all four thresholds of :func:`equivalent_checks` met."""
    return (within(q.nrmse.values, maximum=settings["max_nrmse"])
            & within(q.correlation.values, minimum=settings["min_correlation"])
            & within(q.peak_error.values, maximum=settings["max_peak_error"])
            & within(q.lag_fraction.values, maximum=settings["max_lag_fraction"]))


def bench_checks(ds: xr.Dataset, settings: Mapping) -> list[Check]:
    """Free-surface checks: Eq. 13 >= ``min_correlation`` and |peak-height error| <= ``max_peak_error``
    times the reference wave height, at every (fill, time) whose reference wave height is at least
    ``min_wave_height`` (flatter curves are not assessed: Eq. 13 of a flat curve measures noise).
    ``passed`` is None when no curve can be assessed."""
    data = f"{ds.attrs['simulated_label']} vs {ds.attrs['reference_label']} ({ds.attrs['excitation']} excitation)"
    assessed, passes = bench_passes(ds, settings)
    rel_peak = ds.peak_height_error.values / ds.reference_wave_height.values
    rows = [("free-surface correlation (Eq. 13, Table 6)", f">= {settings['min_correlation']}",
             passes["correlation"], ds.correlation.values, "r = {:.3f}"),
            ("free-surface peak height", f"|peak error| <= {settings['max_peak_error']} x reference wave height",
             passes["peak_height"], rel_peak, "{:+.2f} wave heights")]
    checks = []
    for name, criterion, ok, values, fmt in rows:
        failures = [f"fill {ds.fill.values[i]:g} at {ds.monitor_time.values[j]:g} s: " + fmt.format(values[i, j])
                    for i, j in zip(*np.nonzero(assessed & ~ok))]
        skipped = int((~assessed).sum())
        detail = f"{int((assessed & ok).sum())}/{int(assessed.sum())} curves pass"
        if skipped:
            detail += f"; {skipped} not assessed (reference wave height < {settings['min_wave_height']} m)"
        if failures:
            detail += "; fail: " + ", ".join(failures)
        checks.append(Check(name, data, criterion, not failures if assessed.any() else None, detail))
    return checks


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


def linear_theory_notes(ds: xr.Dataset, *, max_steepness: float = 0.2) -> list[str]:
    """Cautions for a free-surface check against linear theory: curves too steep for a linear theory.

    Linear theory assumes small waves; above a wave height of about 0.2 of the
    free-surface width (the slosh-amplitude ratio at which the README calls the
    linear slosh model stretched) a disagreement does not by itself fault the
    simulation.
    """
    if LINEAR_THEORY not in ds.attrs.get("reference_label", "") + ds.attrs.get("simulated_label", ""):
        return []
    steep = ds.reference_steepness.values > max_steepness
    if not steep.any():
        return []
    return [f"{int(steep.sum())} of {steep.size} reference curves have wave height / free-surface width above "
            f"{max_steepness} (up to {np.nanmax(ds.reference_steepness.values):.2f}): linear theory is a "
            "small-amplitude theory, so disagreement there does not by itself fault the simulation."]


def summary_markdown(*, dataset: str, dataset_config: Mapping, checks: Sequence[Check],
                     not_run: Sequence[tuple[str, str]], thresholds: Mapping, notes: Sequence[str] = ()) -> str:
    """One-page Markdown summary: every check with PASS/FAIL, the data it used, and the checks not run."""
    kind = dataset_config.get("provenance", "unknown")
    lines = [f"# Validation summary: dataset `{dataset}`", "",
             f"Data: {PROVENANCE_LABELS.get(kind, kind)}. "
             + " ".join(str(dataset_config.get("description", "")).split()), "",
             "Thresholds (config.yaml `validation:`): "
             + "; ".join(f"{k} {', '.join(f'{n} = {v}' for n, v in t.items())}" for k, t in thresholds.items()), "",
             "| check | data used | criterion | result | details |", "|---|---|---|---|---|"]
    for c in checks:
        result = "NOT ASSESSED" if c.passed is None else ("PASS" if c.passed else "FAIL")
        cells = [c.name, c.data, c.criterion, f"**{result}**", c.detail]
        lines.append("| " + " | ".join(cell.replace("|", "\\|") for cell in cells) + " |")
    if not checks:
        lines.append("| (none could run) | | | | |")
    if notes:
        lines += ["", "## Notes", ""] + [f"* {n}" for n in notes]
    lines += ["", "## Checks that could not run", ""]
    lines += [f"* **{name}**: {reason}" for name, reason in not_run] or ["* none"]
    return "\n".join(lines) + "\n"


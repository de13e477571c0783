"""Validation, free surface: the paper's bench test (Eq. 13 correlation, Table 6).

A simulated free-surface curve (the dataset's CFD surfaces, or linear theory) is compared with a reference
curve (measured bench traces, or, when the dataset has none, linear theory's forced response under the same
excitation) at each fill and monitoring time: Eq. 13 correlation, r.m.s. difference and peak-height error.
A reference from linear theory is labelled "reference: linear theory" everywhere, never "bench".
:func:`bench_checks` turns the metrics into the summary's checks
(:mod:`sloshride.stages.validation_summary`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import xarray as xr

from ..io.surfaces import SurfaceCurve
from ..results import fill_coord
from ..slosh import excitation
from ..tank import Tank
from ..theory import modes as theory
from ..theory import section_fem, section_response
from ..theory.response import forced_response
from .validation_summary import Check, within

#: Label of a reference computed from linear theory (never called "bench").
LINEAR_THEORY = "linear theory"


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
                  n_points: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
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
                         section_resolution: int = section_fem.DEFAULT_RESOLUTION,
                         dt: float = 1e-3) -> list[SurfaceCurve]:
    """Free surface of linear theory's forced response at `monitor_times` (the reference without bench data).

    The tank starts from rest at t = 0 under the excitation `spec`
    (:mod:`sloshride.slosh.excitation`); the modal response
    (:func:`sloshride.theory.response.forced_response`, `n_modes` modes,
    Stokes-layer damping, static correction) is exact for an acceleration
    piecewise linear between samples `dt` apart: second order in `dt` for the
    harmonic, a ramp of one `dt` at each edge of a step. Elevations are above
    the tank bottom (still level ``F H``, H the tank height, plus the linear
    elevation), on `n_points` positions across the still free surface. A
    non-circular single-chamber tank: the section modes of
    :func:`sloshride.theory.section_response.surface_elevation`
    (`section_resolution` elements per height) instead of the circle's.
    """
    t_end = float(max(monitor_times))
    time = dt * np.arange(int(np.ceil(t_end / dt - 1e-9)) + 1)
    accel = excitation.acceleration(spec, time)
    curves = []
    for fill in fills:
        if tank.circular:
            modes = theory.sloshing_modes(float(fill), tank.radius, n_modes=n_modes, resolution=resolution)
            r = forced_response(modes, tank, accel, dt, viscosity=viscosity, snapshot_times=list(monitor_times),
                                n_surface=n_points)
        else:
            r = section_response.surface_elevation(tank, float(fill), accel, dt, snapshot_times=monitor_times,
                                                   n_modes=n_modes, resolution=section_resolution,
                                                   viscosity=viscosity, n_surface=n_points)
        still = tank.section.height * float(fill)
        for t in monitor_times:
            curves.append(SurfaceCurve(float(fill), float(t), r.lateral_position.values,
                                       r.elevation.sel(snapshot_time=t).values + still, LINEAR_THEORY, 0))
    return curves


def bench_dataset(simulated: Sequence[SurfaceCurve], reference: Sequence[SurfaceCurve], *, tank: Tank,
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
        width = float(tank.free_surface_width(c.fill))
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
    widths = tank.free_surface_width(np.asarray(fills))[:, None]
    ds["reference_steepness"] = (dims, out["reference_wave_height"] / widths, {"units": "1", "long_name":
                                 "reference wave height / still free-surface width (small for linear theory)"})
    ds.attrs.update(simulated_label=simulated_label, reference_label=reference_label, excitation=excitation_name,
                    tank_height_m=tank.section.height,
                    grid=f"{n_points} uniform points over the overlap of both curves, linear interpolation")
    return ds


# ---------------------------------------------------------------------------------------------------------
# Pass/fail


def bench_passes(ds: xr.Dataset, settings: Mapping) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """``(assessed, {"correlation": ok, "peak_height": ok})`` over (fill, monitor_time), as :func:`bench_checks`."""
    assessed = ds.reference_wave_height.values >= settings["min_wave_height"]
    rel_peak = ds.peak_height_error.values / ds.reference_wave_height.values
    return assessed, {"correlation": within(ds.correlation.values, minimum=settings["min_correlation"]),
                      "peak_height": within(rel_peak, maximum=settings["max_peak_error"])}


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

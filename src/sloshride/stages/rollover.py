"""Roll-stability stage: quasi-static thresholds per fill and liquid model, dynamic thresholds per manoeuvre.

Builds ``results/rollover/<source>.nc`` (thresholds) and ``<source>_histories.nc`` (the manoeuvres at their
threshold amplitudes) from one parameter source, with :mod:`sloshride.vehicle.rollover` (statics) and
:mod:`sloshride.vehicle.manoeuvres` (dynamics). Derivation: docs/model/rollover.md.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence

import numpy as np
import xarray as xr

from .. import GRAVITY
from ..results import TIME_ATTRS, fill_coord, json_attr
from ..tank import Tank
from ..vehicle import halfcar, manoeuvres, rollover, simulate
from . import ride

#: Slosh states of the dynamic thresholds (0: liquid frozen, 1: equivalent model), as the half-car stage's.
SLOSH = (0, 1)
#: Time histories written to <source>_histories.nc at each threshold amplitude (unilateral tyre).
HISTORIES = ("roll_angle", "load_transfer_ratio", "slosh_displacement", "tyre_contact_left", "tyre_contact_right")
#: Road hold of the manoeuvre simulations (the lateral acceleration is held linearly between samples).
HOLD = "foh"
MANOEUVRE_ATTRS = {"long_name": "manoeuvre (config manoeuvres)", "units": "1"}
LIQUID_ATTRS = {"long_name": "liquid model of the quasi-static threshold (rigid: frozen; exact: free surface "
                             "normal to the effective gravity; equivalent: linear spring-mass static deflection; "
                             "pendulum: nonlinear equivalent hung at the metacentre)", "units": "1"}


def equivalent_liquids(params: xr.Dataset, *, method: str, fills: Sequence[float], tank: Tank, allow_flagged: bool,
                       source: str) -> dict[float, halfcar.LiquidParameters]:
    """Equivalent-model liquids of the source at those `fills` it has usable parameters for (PCHIP between).

    A fill outside the identified fills (no extrapolation) or bracketed by a flagged one (unless
    `allow_flagged`) is left out (:func:`sloshride.stages.ride.select_parameters` says why).
    """
    out = {}
    for f in fills:
        try:
            p = ride.select_parameters(params, method=method, fills=[f], tank=tank, allow_flagged=allow_flagged,
                                       source=source)
        except ValueError:
            continue
        out[f] = ride.liquid_at(tank, f, p.sel(fill=f))
    return out


def or_nan(compute) -> float:
    """`compute()`, or NaN where the model has no answer (unstable body, no pendulum): a ValueError."""
    try:
        return float(compute())
    except ValueError:
        return np.nan


#: Quasi-static results over (fill, liquid_model): name -> (key in static_thresholds, units, long name).
STATIC_VARIABLES = {
    "static_rollover_threshold": ("srt", "g", "steady lateral acceleration at which the inner wheel unloads, level "
                                              "ground (ISO 22135 calculated steady-state rollover threshold)"),
    "tilt_table_angle": ("tilt", "deg", "tilt-table platform angle at which the upper wheel unloads (ISO 16333, "
                                        "ISO 16231-2)"),
    "roll_angle_at_threshold": ("roll", "deg", "body roll angle at the static rollover threshold"),
    "liquid_tilt_at_threshold": ("liquid_tilt", "deg", "tilt of the effective gravity in the tank at the static "
                                                       "rollover threshold (negative: towards the outside)"),
    "static_rollover_threshold_large_angle": ("srt_large", "g", "static rollover threshold with every rotation of "
                                                                "the roll-plane kinematics exact (sensitivity to "
                                                                "the half-car's small-angle kinematics)"),
}


def static_thresholds(tank: Tank, vehicle: halfcar.VehicleParameters, fills: Sequence[float],
                      liquids: Mapping[float, halfcar.LiquidParameters], slopes: Sequence[float]) -> xr.Dataset:
    """Quasi-static thresholds over (fill, liquid_model) and the slope limits over (slope, fill, liquid_model).

    NaN where the liquid model has no parameters (a fill the source does not span) or no answer.
    """
    models, fills = rollover.LIQUID_MODELS, [float(f) for f in fills]
    shape = (len(fills), len(models))
    out = {name: np.full(shape, np.nan) for name in ("srt", "tilt", "roll", "liquid_tilt", "srt_large")}
    slope = np.full((len(slopes), *shape), np.nan)
    for i, f in enumerate(fills):
        for j, model in enumerate(models):
            if model in ("equivalent", "pendulum") and f not in liquids:
                continue
            try:
                lq = rollover.liquid_model(model, tank, f, liquids.get(f))
            except ValueError:
                continue
            srt = or_nan(lambda lq=lq: rollover.static_rollover_threshold(vehicle, lq))
            out["srt"][i, j] = srt
            if np.isfinite(srt):
                eq = rollover.equilibrium(vehicle, lq, lateral=srt * GRAVITY)
                out["roll"][i, j], out["liquid_tilt"][i, j] = np.degrees(eq.roll_angle), np.degrees(eq.liquid_tilt)
            out["tilt"][i, j] = or_nan(lambda lq=lq: rollover.tilt_table_angle(vehicle, lq))
            out["srt_large"][i, j] = or_nan(lambda lq=lq: rollover.static_rollover_threshold(
                vehicle, lq, kinematics="large_angle"))
            for k, beta in enumerate(slopes):
                slope[k, i, j] = or_nan(lambda lq=lq, beta=beta: rollover.slope_limit(vehicle, lq, beta))
    dims = ("fill", "liquid_model")
    ds = xr.Dataset(coords={"fill": fill_coord(fills), "liquid_model": ("liquid_model", list(models), LIQUID_ATTRS),
                            "slope": ("slope", np.asarray(slopes, dtype=float),
                                      {"units": "deg", "long_name": "road cross-slope, the right side up"})})
    for name, (key, unit, long_name) in STATIC_VARIABLES.items():
        ds[name] = (dims, out[key], {"units": unit, "long_name": long_name})
    ds["slope_limit"] = (("slope", *dims), slope, {
        "units": "g", "long_name": "steady lateral acceleration towards the downhill side at which the uphill "
                                   "wheel unloads, on the cross-slope"})
    return ds


def manoeuvre_settings(spec: Mapping, *, settle: float, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Time grid (s) and unit-peak lateral shape of the manoeuvre `spec`."""
    t = np.arange(int(round(manoeuvres.manoeuvre_duration(spec, settle) / dt)) + 1) * dt
    return t, manoeuvres.lateral_shape(spec, t)


def dynamic_thresholds(vehicle: halfcar.VehicleParameters, liquids: Sequence[halfcar.LiquidParameters],
                       specs: Mapping[str, Mapping], *, dt: float, settle: float, tolerance: float,
                       max_amplitude: float, gravity_roll_stiffness: bool, fixed_liquid_inertia: str,
                       roads: Mapping[str, Mapping] | None = None
                       ) -> tuple[np.ndarray, np.ndarray, dict[str, dict[str, np.ndarray]]]:
    """Thresholds (g) over (manoeuvre, fill, slosh) by bisection, and each manoeuvre's histories at them.

    Every scenario of a manoeuvre (fills x slosh off/on) is bisected together
    (:func:`sloshride.vehicle.manoeuvres.bisect_threshold`; a wheel lifts where the linear tyre's load reaches
    0). The threshold is the bracket's upper end (a wheel lifts there). The histories are simulated with the
    unilateral tyre at its lower end (no wheel lifts, |LTR| within the tolerance of 1: past a lift-off the
    linear roll model would capsize without bound); NaN amplitudes at `max_amplitude`.
    A manoeuvre with a ``road`` (a key of `roads`, config ``roads``) drives it at ``vehicle.speed``
    (:func:`sloshride.stages.ride.road_tracks`). Returns the thresholds, the histories' amplitudes and the histories.
    """
    n = len(liquids) * len(SLOSH)
    thresholds = np.full((len(specs), len(liquids), len(SLOSH)), np.nan)
    below = thresholds.copy()
    histories = {}
    for i, (name, spec) in enumerate(specs.items()):
        systems = manoeuvres.lateral_systems(vehicle, liquids, [bool(s) for s in SLOSH], slope=spec["slope"],
                                             gravity_roll_stiffness=gravity_roll_stiffness,
                                             fixed_liquid_inertia=fixed_liquid_inertia)
        t, shape = manoeuvre_settings(spec, settle=settle, dt=dt)
        road = None if "road" not in spec else ride.road_tracks(
            roads[spec["road"]], name=spec["road"], speed=vehicle.speed, duration=float(t[-1]), dt=dt,
            track_width=vehicle.track_width)

        def lifts(amplitude: np.ndarray, systems=systems, shape=shape, spec=spec, road=road) -> np.ndarray:
            u = manoeuvres.inputs(shape, amplitude, slope=spec["slope"], road=road)
            return manoeuvres.lowest_tyre_load(systems, u, dt, hold=HOLD) <= 0

        lo, hi = manoeuvres.bisect_threshold(lifts, n, upper=max_amplitude, tolerance=tolerance)
        thresholds[i], below[i] = hi.reshape(len(liquids), len(SLOSH)), lo.reshape(len(liquids), len(SLOSH))
        u = manoeuvres.inputs(shape, np.nan_to_num(lo, nan=max_amplitude), slope=spec["slope"], road=road)
        out = simulate.simulate(systems, u, dt, hold=HOLD, tyre_contact="unilateral", outputs=list(HISTORIES))
        out["lateral_acceleration"], out["road_left"], out["road_right"] = u[:, 2], u[:, 0], u[:, 1]
        histories[name] = {"time": t, **out}
    return thresholds, below, histories


def _histories_dataset(histories: Mapping[str, Mapping[str, np.ndarray]], fills: Sequence[float],
                       amplitudes: np.ndarray) -> xr.Dataset:
    """(manoeuvre, fill, slosh, time) histories, NaN after a shorter manoeuvre's end."""
    names = list(histories)
    n_time = max(h["time"].size for h in histories.values())
    longest = next(h["time"] for h in histories.values() if h["time"].size == n_time)
    units = {**{k: v[:2] for k, v in halfcar.OUTPUTS.items()},
             "lateral_acceleration": ("m/s^2", "lateral acceleration of the vehicle plus g sin(cross-slope)"),
             "road_left": ("m", "left road displacement (0 on a flat road)"),
             "road_right": ("m", "right road displacement (0 on a flat road)")}
    ds = xr.Dataset(coords={"manoeuvre": ("manoeuvre", names, MANOEUVRE_ATTRS),
                            "fill": fill_coord(fills), "slosh": ("slosh", list(SLOSH), ride.SLOSH_ATTRS),
                            "time": ("time", longest, TIME_ATTRS)})
    for var in ("lateral_acceleration", "road_left", "road_right", *HISTORIES):
        data = np.full((len(names), len(fills) * len(SLOSH), n_time), np.nan)
        for i, name in enumerate(names):
            values = histories[name][var]
            data[i, :, :values.shape[1]] = values
        unit, long_name = units[var]
        ds[var] = (("manoeuvre", "fill", "slosh", "time"), data.reshape(len(names), len(fills), len(SLOSH), n_time),
                   {"units": unit, "long_name": long_name + " (at the threshold amplitude)"})
    ds["amplitude"] = (("manoeuvre", "fill", "slosh"), amplitudes,
                       {"units": "g", "long_name": "lateral-acceleration amplitude of the histories: the bisection's "
                                                   "last amplitude at which no wheel lifted (the threshold minus at "
                                                   "most the tolerance)"})
    return ds


def rollover_stage(params: xr.Dataset, *, source: str, method: str, allow_flagged: bool, tank: Tank,
                   vehicle: halfcar.VehicleParameters, static_fills: Sequence[float], fills: Sequence[float],
                   slopes: Sequence[float], specs: Mapping[str, Mapping], settings: Mapping,
                   gravity_roll_stiffness: bool, fixed_liquid_inertia: str, attrs: Mapping,
                   roads: Mapping[str, Mapping] | None = None) -> tuple[xr.Dataset, xr.Dataset]:
    """The stage's two Datasets: thresholds (``<source>.nc``) and histories (``<source>_histories.nc``).

    `settings` is config ``rollover`` (dt, settle, tolerance, max_amplitude); `roads` config ``roads`` (for
    manoeuvres with a ``road``); `fills` the dynamic fills, which
    the source must span (a ``ValueError`` names the source and fill otherwise).
    """
    all_fills = sorted({round(float(f), 6) for f in [*static_fills, *fills]})
    liquids = equivalent_liquids(params, method=method, fills=all_fills, tank=tank, allow_flagged=allow_flagged,
                                 source=source)
    missing = [f for f in fills if round(float(f), 6) not in liquids]
    if missing:
        raise ValueError(f"rollover.fills {missing}: parameter source {source!r} has no usable parameters there "
                         f"(its fills span {params.fill.values.min():g}..{params.fill.values.max():g}, no "
                         "extrapolation; flagged ones need allow_flagged); change rollover.fills")
    ds = static_thresholds(tank, vehicle, all_fills, liquids, slopes)
    dyn_liquids = [liquids[round(float(f), 6)] for f in fills]
    amplitudes, below, hist = dynamic_thresholds(
        vehicle, dyn_liquids, specs, dt=settings["dt"], settle=settings["settle"], tolerance=settings["tolerance"],
        max_amplitude=settings["max_amplitude"], gravity_roll_stiffness=gravity_roll_stiffness,
        fixed_liquid_inertia=fixed_liquid_inertia, roads=roads)
    dyn = xr.DataArray(amplitudes, dims=("manoeuvre", "fill", "slosh"),
                       coords={"manoeuvre": list(specs), "fill": fill_coord(fills), "slosh": list(SLOSH)})
    ds = ds.assign_coords(manoeuvre=("manoeuvre", list(specs)), slosh=("slosh", list(SLOSH)))
    tol = settings["tolerance"]
    ds["dynamic_rollover_threshold"] = dyn.reindex(fill=ds.fill).assign_attrs(
        units="g", long_name=f"smallest lateral-acceleration amplitude at which a wheel lifts (bisection: the "
                             f"threshold lies within {tol:g} g below; NaN at fills not in rollover.fills or "
                             f"where nothing lifts at {settings['max_amplitude']:g} g)")
    speed = np.sqrt(dyn * GRAVITY * xr.DataArray([spec.get("radius", np.nan) for spec in specs.values()],
                                                 dims="manoeuvre", coords={"manoeuvre": list(specs)}))
    ds["dynamic_threshold_speed"] = speed.reindex(fill=ds.fill).assign_attrs(
        units="m/s", long_name="speed u = sqrt(a R) of a headland turn at its threshold (NaN for other manoeuvres)")
    linear = [[manoeuvres.linear_static_threshold(s) for s in manoeuvres.lateral_systems(
        vehicle, [lq], [bool(s) for s in SLOSH], slope=0.0, gravity_roll_stiffness=gravity_roll_stiffness,
        fixed_liquid_inertia=fixed_liquid_inertia)] for lq in dyn_liquids]
    ds["linear_static_threshold"] = xr.DataArray(np.array(linear), dims=("fill", "slosh"),
                                                 coords={"fill": fill_coord(fills)}).reindex(fill=ds.fill).assign_attrs(
        units="g", long_name="static limit of the dynamic (linear) half-car: steady a_y at which a tyre unloads")
    for name, (unit, long_name) in {"sloshing_mass": ("kg", "equivalent sloshing mass m1"),
                                    "natural_frequency": ("rad/s", "equivalent model's first-mode frequency")}.items():
        values = [np.nan if f not in liquids else (liquids[f].sloshing_mass if name == "sloshing_mass" else
                  np.sqrt(liquids[f].stiffness / liquids[f].sloshing_mass) if liquids[f].sloshing_mass > 0 else np.nan)
                  for f in all_fills]
        ds[f"equivalent_{name}"] = ("fill", np.array(values, dtype=float), {"units": unit, "long_name": long_name})
    ds["liquid_mass"] = ("fill", tank.liquid_mass(all_fills), {"units": "kg", "long_name": "liquid mass"})
    ds["manoeuvre"].attrs.update(MANOEUVRE_ATTRS)
    ds["slosh"].attrs.update(ride.SLOSH_ATTRS)
    ds["fill"].attrs.update(fill_coord([]).attrs)
    geometry = dataclasses.asdict(vehicle)
    ds.attrs.update(dict(attrs), vehicle=json_attr(geometry), bisection_tolerance_g=tol,
                    kinematics="small_angle (the half-car's roll plane, first order in the body roll; liquid exact)")
    h = _histories_dataset(hist, fills, below)
    h.attrs.update(dict(attrs), vehicle=json_attr(geometry), tyre_contact="unilateral")
    return ds, h

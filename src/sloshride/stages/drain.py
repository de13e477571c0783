"""A sprayer that empties while it drives: time-varying liquid mass on the half-car.

The tank drains at the boom's flow rate Q (L/min): ``m(t) = m(0) - rho Q t``,
and the fill follows by inverting the segment area
(:func:`sloshride.tank.Tank.fill_from_mass`). The liquid mass, roll inertia
and equivalent-model parameters (PCHIP over the identified fills, as in the
half-car stage) follow the instantaneous fill.

Discretisation: the parameters are held constant over segments of
`segment` seconds, evaluated at the segment's mid-time fill, and each
segment is simulated exactly (:func:`sloshride.vehicle.simulate.simulate`). The
state (positions and velocities) is continuous across segment boundaries;
since the model's coordinates are deviations from the static equilibrium of
the current mass, the equilibrium shift ``q_s(old) - q_s(new)`` is added to
the positions at each boundary. The error this makes, O(segment x rate of
change), is measured by halving the segment (``docs/model.md``).

Momentum: the sprayed liquid leaves through pump, boom and nozzles that move
with the body, so it carries away the body's own velocity and exerts no
force on it (``m v' = F + mdot (u - v)`` with ``u = v``). The nozzle jets'
reaction ``rho Q v_jet`` is a near-constant vertical force: at 25 L/min and
20 m/s it is 8.4 N, 0.3 % of the sprung weight, and is neglected.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace

import numpy as np
import xarray as xr

from ..results import TIME_ATTRS
from ..slosh import equivalent
from ..tank import Tank
from ..vehicle import halfcar, metrics, simulate
from .ride import HISTORIES, liquid_at, road_tracks

LITRE_PER_MIN = 1e-3 / 60.0  # m^3/s


def fill_history(time: np.ndarray, *, tank: Tank, initial_fill: float, flow_rate: float) -> np.ndarray:
    """Fill at `time` (s) for a tank draining at `flow_rate` L/min from `initial_fill`.

    Raises if the tank would run dry within `time`, naming the time.
    """
    mass = tank.liquid_mass(initial_fill) - tank.density * flow_rate * LITRE_PER_MIN * np.asarray(time)
    if np.any(mass < 0):
        t_dry = float(tank.liquid_mass(initial_fill) / (tank.density * flow_rate * LITRE_PER_MIN))
        raise ValueError(f"the tank runs dry at t = {t_dry:.1f} s, before the scenario ends at {time[-1]:.1f} s")
    return tank.fill_from_mass(mass)


def pass_duration(*, tank: Tank, initial_fill: float, final_fill: float, flow_rate: float) -> float:
    """Time (s) to drain from `initial_fill` to `final_fill` at `flow_rate` L/min."""
    lost = tank.liquid_mass(initial_fill) - tank.liquid_mass(final_fill)
    return float(lost / (tank.density * flow_rate * LITRE_PER_MIN)) if flow_rate > 0 else np.inf


def _check_range(fills: np.ndarray, times: np.ndarray, known: np.ndarray) -> None:
    outside = (fills < known.min() - 1e-9) | (fills > known.max() + 1e-9)
    if outside.any():
        k = int(np.argmax(outside))
        raise ValueError(f"the fill {fills[k]:.4f} at t = {times[k]:.2f} s leaves the identified range "
                         f"[{known.min():.3f}, {known.max():.3f}] of the equivalent-model parameters")


def simulate_drain(params: xr.Dataset, *, method: str, tank: Tank, vehicle: halfcar.VehicleParameters,
                   tracks: np.ndarray, dt: float, initial_fill: float, flow_rate: float, segment: float,
                   hold: str, gravity_roll_stiffness: bool, tyre_contact: str, fixed_liquid_inertia: str
                   ) -> xr.Dataset:
    """Time histories (time) of a draining pass over the road `tracks` (2, n), with the fill."""
    n = tracks.shape[-1]
    time = np.arange(n) * dt
    steps = max(int(round(segment / dt)), 1)
    starts = np.arange(0, n - 1, steps)
    stops = np.minimum(starts + steps, n - 1)
    mid_fill = fill_history(0.5 * (starts + stops) * dt, tank=tank, initial_fill=initial_fill, flow_rate=flow_rate)
    _check_range(fill_history(time[[0, -1]], tank=tank, initial_fill=initial_fill, flow_rate=flow_rate),
                 time[[0, -1]], params.fill.values)
    _check_range(mid_fill, 0.5 * (starts + stops) * dt, params.fill.values)
    p = equivalent.interpolate(params, method, mid_fill, tank.liquid_mass(mid_fill))
    out = {name: np.empty(n) for name in HISTORIES}
    static = np.empty(n)
    x0, q_prev = None, None
    for i, (a, b) in enumerate(zip(starts, stops)):
        system = halfcar.build_system(vehicle, liquid_at(tank, mid_fill[i], p.isel(fill=i)), slosh=True,
                                      gravity_roll_stiffness=gravity_roll_stiffness,
                                      fixed_liquid_inertia=fixed_liquid_inertia)
        q_static = halfcar.static_deflection(system)["q"]
        if x0 is None:
            initial: str | np.ndarray = "equilibrium"
        else:
            initial = x0.copy()
            initial[: q_static.size] += q_prev - q_static  # absolute positions are continuous
            initial = initial[None]
        res = simulate.simulate([system], tracks[None, :, a:b + 1], dt, hold=hold,
                                outputs=[*HISTORIES, "static_tyre_load_left"], initial=initial, states=True,
                                tyre_contact=tyre_contact)
        for name in HISTORIES:
            out[name][a:b + 1] = res[name][0]
        static[a:b + 1] = res["static_tyre_load_left"][0]
        x0, q_prev = res["state"][0, :, -1], q_static
    ds = xr.Dataset(coords={"time": ("time", time, TIME_ATTRS)})
    for name in HISTORIES:
        unit, long_name, _ = halfcar.OUTPUTS[name]
        ds[name] = ("time", out[name], {"units": unit, "long_name": long_name})
    ds["fill"] = ("time", fill_history(time, tank=tank, initial_fill=initial_fill, flow_rate=flow_rate),
                  {"units": "1", "long_name": "instantaneous fill level (liquid depth / tank height)"})
    ds["static_tyre_load"] = ("time", static, {"units": "N", "long_name": "static load of each tyre (current mass)"})
    ds.attrs.update(segment_s=segment, flow_rate_l_per_min=flow_rate, initial_fill=initial_fill)
    return ds


WINDOW_METRICS = {
    "body_acceleration_wk_rms": ("m/s^2", "Wk-weighted r.m.s. body vertical acceleration"),
    "roll_angle_rms": ("rad", "r.m.s. roll angle"),
    "load_transfer_ratio_peak": ("1", "peak |load transfer ratio|"),
    "suspension_deflection_rms": ("m", "r.m.s. suspension deflection (worse side)"),
    "tyre_load_dynamic_rms": ("N", "r.m.s. dynamic tyre load (worse side)"),
}


def _indicators(series: Mapping[str, np.ndarray], *, dt: float, size: int, n_win: int) -> dict[str, np.ndarray]:
    """:data:`WINDOW_METRICS` over `n_win` windows of `size` samples; arrays (..., time) -> (..., n_win)."""
    def cut(x: np.ndarray) -> np.ndarray:
        return x[..., : n_win * size].reshape(*x.shape[:-1], n_win, size)

    weighted = metrics.weighted_signal(series["body_acceleration"], dt, "Wk")
    worse = {k: np.maximum(metrics.rms(cut(series[f"{k}_left"])), metrics.rms(cut(series[f"{k}_right"])))
             for k in ("suspension_deflection", "tyre_load_dynamic")}
    return {"body_acceleration_wk_rms": metrics.rms(cut(weighted)),
            "roll_angle_rms": metrics.rms(cut(series["roll_angle"])),
            "load_transfer_ratio_peak": metrics.peak(cut(series["load_transfer_ratio"])),
            "suspension_deflection_rms": worse["suspension_deflection"],
            "tyre_load_dynamic_rms": worse["tyre_load_dynamic"]}


def window_metrics(h: xr.Dataset, *, window: float) -> xr.Dataset:
    """Indicators over consecutive windows of `window` s, with each window's mean fill."""
    dt = float(h.time[1] - h.time[0])
    size = int(round(window / dt))
    n_win = h.time.size // size
    if n_win < 1:
        raise ValueError(f"window = {window} s is longer than the record ({float(h.time[-1]):.1f} s)")
    values = _indicators({k: h[k].values for k in HISTORIES}, dt=dt, size=size, n_win=n_win)
    ds = xr.Dataset(coords={"window": ("window", np.arange(n_win), {"long_name": "window index"}),
                            "window_start": ("window", h.time.values[: n_win * size: size], TIME_ATTRS)})
    ds["fill"] = ("window", h.fill.values[: n_win * size].reshape(n_win, size).mean(axis=1),
                  {"units": "1", "long_name": "mean fill over the window"})
    for name, (unit, long_name) in WINDOW_METRICS.items():
        ds[name] = ("window", values[name], {"units": unit, "long_name": long_name})
    ds.attrs["window_s"] = window
    return ds


def frozen_window_metrics(params: xr.Dataset, *, method: str, tank: Tank, vehicle: halfcar.VehicleParameters,
                          tracks: np.ndarray, dt: float, windows: xr.Dataset, hold: str,
                          gravity_roll_stiffness: bool, tyre_contact: str, fixed_liquid_inertia: str
                          ) -> xr.Dataset:
    """Each window again, with the fill frozen at the window's mean fill over the whole pass so far.

    Window i's frozen run drives the same road from t = 0 (from static equilibrium, like the drain), so
    both carry the same history; only the indicators of window i are kept (``reduce``: memory stays
    bounded by one chunk of scenarios). A slosh mode that rings for minutes (the laminar theory
    damping) would make any shorter warm-up compare memories, not masses.
    """
    size = int(round(float(windows.window_s) / dt))
    fills = windows.fill.values
    n_win = fills.size
    p = equivalent.interpolate(params, method, fills, tank.liquid_mass(fills))
    systems = [halfcar.build_system(vehicle, liquid_at(tank, fill, p.isel(fill=i)), slosh=True,
                                    gravity_roll_stiffness=gravity_roll_stiffness,
                                    fixed_liquid_inertia=fixed_liquid_inertia) for i, fill in enumerate(fills)]
    length = n_win * size + 1

    def reduce(out: dict[str, np.ndarray], sl: slice) -> dict[str, np.ndarray]:
        values = _indicators(out, dt=dt, size=size, n_win=n_win)
        own = np.arange(sl.start, sl.stop) - sl.start, np.arange(sl.start, sl.stop)
        return {k: v[own] for k, v in values.items()}

    road = np.broadcast_to(tracks[:, :length], (n_win, 2, length))
    res = simulate.simulate(systems, road, dt, hold=hold, outputs=list(HISTORIES), reduce=reduce,
                            tyre_contact=tyre_contact)
    out = xr.Dataset(coords={"window": windows.window, "window_start": windows.window_start})
    out["fill"] = windows.fill
    for name, (unit, long_name) in WINDOW_METRICS.items():
        out[name] = ("window", res[name], {"units": unit, "long_name": f"{long_name}, fill frozen"})
    return out


def run_scenario(params: xr.Dataset, *, method: str, scenario: Mapping, road_spec: Mapping, road_name: str,
                 tank: Tank, vehicle: halfcar.VehicleParameters, dt: float, window: float, segment: float,
                 output_dt: float, hold: str, gravity_roll_stiffness: bool, tyre_contact: str,
                 fixed_liquid_inertia: str) -> xr.Dataset:
    """One draining pass: stored histories (every `output_dt`), window indicators, frozen-fill indicators."""
    flow = float(scenario["flow_rate"])
    if "duration" in scenario:
        duration = float(scenario["duration"])
    else:
        duration = pass_duration(tank=tank, initial_fill=scenario["initial_fill"], final_fill=scenario["final_fill"],
                                 flow_rate=flow)
        if not np.isfinite(duration):
            raise ValueError("flow_rate = 0 never reaches final_fill; give a duration instead")
        duration = np.floor(duration / dt + 1e-9) * dt  # the last sample must not pass final_fill
    vehicle = replace(vehicle, speed=float(scenario["speed"]))
    spec = {**road_spec, **({"seed": scenario["seed"]} if "seed" in scenario else {})}
    tracks = road_tracks(spec, name=road_name, speed=vehicle.speed, duration=duration, dt=dt,
                         track_width=vehicle.track_width)
    common = dict(method=method, tank=tank, vehicle=vehicle, tracks=tracks, dt=dt, hold=hold,
                  gravity_roll_stiffness=gravity_roll_stiffness, tyre_contact=tyre_contact,
                  fixed_liquid_inertia=fixed_liquid_inertia)
    h = simulate_drain(params, initial_fill=scenario["initial_fill"], flow_rate=flow, segment=segment, **common)
    windows = window_metrics(h, window=window)
    frozen = frozen_window_metrics(params, windows=windows, **common)
    every = max(int(round(output_dt / dt)), 1)
    out = h.isel(time=slice(None, None, every))
    for name in WINDOW_METRICS:
        out[f"window_{name}"] = windows[name]
        out[f"frozen_{name}"] = frozen[name].assign_attrs(
            units=windows[name].attrs["units"], long_name=f"{windows[name].attrs['long_name']}, fill frozen")
    out["window_fill"] = windows.fill
    out = out.assign_coords(window_start=windows.window_start)
    out.attrs.update(h.attrs, window_s=window, duration_s=duration, road=road_name, speed_m_per_s=vehicle.speed,
                     liquid_lost_kg=float(tank.liquid_mass(h.fill.values[0]) - tank.liquid_mass(h.fill.values[-1])))
    return out

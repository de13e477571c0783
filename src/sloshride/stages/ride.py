"""Half-car ride stage: scenarios fill x road x slosh on/off, their time histories and metrics.

Assembles :mod:`sloshride.vehicle.halfcar` systems from identified equivalent-model
parameters, roads from :mod:`sloshride.vehicle.road`, simulates them together with
:mod:`sloshride.vehicle.simulate` and reduces them with :mod:`sloshride.vehicle.metrics`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import xarray as xr

from ..results import TIME_ATTRS, fill_coord
from ..slosh import equivalent
from ..tank import Tank
from ..vehicle import halfcar, metrics, road, simulate

SLOSH_ATTRS = {"long_name": "liquid model: 1 = equivalent slosh model, 0 = liquid frozen as a rigid body",
               "units": "1"}
#: Time histories written to results/halfcar/<dataset>.nc.
HISTORIES = ("body_acceleration", "roll_angle", "roll_rate", "roll_acceleration", "suspension_deflection_left",
             "suspension_deflection_right", "tyre_load_dynamic_left", "tyre_load_dynamic_right",
             "slosh_displacement", "load_transfer_ratio", "tyre_contact_left", "tyre_contact_right")
ROAD_TYPES = ("bump", "iso8608")
#: Time histories :func:`indicators` reads (a subset of :data:`HISTORIES`).
INDICATOR_INPUTS = ("body_acceleration", "roll_angle", "roll_rate", "roll_acceleration", "suspension_deflection_left",
                    "suspension_deflection_right", "tyre_load_dynamic_left", "tyre_load_dynamic_right",
                    "slosh_displacement", "load_transfer_ratio", "tyre_contact_left", "tyre_contact_right")
#: Indicators of wheel lift-off: no slosh change is formed of them (they are 0 in most scenarios).
LIFT_OFF_INDICATORS = ("tyre_lift_off_left", "tyre_lift_off_right", "first_lift_off_time", "lift_off")
#: Slosh states along the slosh axis of :func:`indicators`: 0 = liquid frozen, 1 = equivalent slosh model.
SLOSH = (0, 1)
#: Largest lag searched between the roll angles with slosh on and off, s.
MAX_ROLL_LAG = 1.0


def road_tracks(spec: Mapping, *, name: str, speed: float, duration: float, dt: float,
                track_width: float) -> np.ndarray:
    """Left and right road displacements (2, n), m, for the road `spec` of config.yaml ``roads``.

    `track_width` (m, ``halfcar.vehicle.track_width``) is the distance between
    the wheel tracks of the isotropic two-track road model.
    """
    kind = spec.get("type")
    if kind == "bump":
        t = road.time_grid(duration, dt)
        return road.two_track_bump(t, speed=speed, height=spec["height"], length=spec["length"],
                                   left_start=spec["left_start"], right_start=spec["right_start"],
                                   shape=spec["shape"])
    if kind == "iso8608":
        return road.two_track_profiles(spec["class"], speed, duration, dt, spec["seed"],
                                       coherence=spec["coherence"], track_width=track_width)
    raise ValueError(f"roads.{name}.type = {kind!r} is not known; allowed: {', '.join(ROAD_TYPES)}")


def select_parameters(params: xr.Dataset, *, method: str, fills: Sequence[float], tank: Tank,
                      allow_flagged: bool, source: str) -> xr.Dataset:
    """Parameters of `method` at `fills` (PCHIP between identified fills), refusing flagged ones.

    Every identified fill that brackets a requested fill must be ``usable`` unless
    `allow_flagged`; the error names the fills and their flags.
    """
    if method not in params.identification.values:
        raise ValueError(f"halfcar.sources.{source}.method = {method!r} is not in results/parameters/{source}.nc; "
                         f"available: {[str(m) for m in params.identification.values]}")
    p = params.sel({"identification": method})
    fills = np.asarray(fills, dtype=float)
    out = equivalent.interpolate(params, method, fills, tank.liquid_mass(fills))  # range checked here
    known, usable = p.fill.values, p.usable.values.astype(bool)
    hi = np.clip(np.searchsorted(known, fills - 1e-9), 0, known.size - 1)
    lo = np.where(np.isclose(known[hi], fills, atol=1e-9), hi, np.maximum(hi - 1, 0))
    flagged = ~usable[lo] | ~usable[hi]
    if flagged.any() and not allow_flagged:
        bad = sorted(set(lo[flagged]) | set(hi[flagged]))
        detail = "; ".join(f"fill {known[i]:.3f}: {p.flags.values[i]}" for i in bad if not usable[i])
        raise ValueError(f"halfcar.sources.{source}: parameters of method {method!r} are flagged and "
                         f"allow_flagged is false: {detail}")
    out["flagged_source"] = ("fill", flagged.astype(np.int8),
                             {"units": "1", "long_name": "1 where flagged parameters were used (allow_flagged)"})
    return out


def liquid_at(tank: Tank, fill: float, p: xr.Dataset) -> halfcar.LiquidParameters:
    """LiquidParameters for `fill` from one fill of a parameter Dataset (m0 = tank liquid mass - m1)."""
    return halfcar.LiquidParameters.from_tank(
        tank, fill, sloshing_mass=float(p.sloshing_mass), sloshing_height=float(p.sloshing_height),
        stiffness=float(p.stiffness), damping=float(p.damping), fixed_height=float(p.fixed_height))


def simulate_stage(params: xr.Dataset, *, tank: Tank, vehicle: halfcar.VehicleParameters,
                   roads: Mapping[str, Mapping], duration: float, dt: float, hold: str,
                   gravity_roll_stiffness: bool, attrs: Mapping, tyre_contact: str, fixed_liquid_inertia: str
                   ) -> xr.Dataset:
    """Time histories over (fill, road, slosh, time) for every scenario, simulated in one batch.

    `tyre_contact` is the tyre law of :func:`sloshride.vehicle.simulate.simulate` (``unilateral``: lift-off);
    `fixed_liquid_inertia` that of :func:`sloshride.vehicle.halfcar.build_system`.
    """
    fills, names, sloshes = params.fill.values, list(roads), [0, 1]
    tracks = {n: road_tracks(roads[n], name=n, speed=vehicle.speed, duration=duration, dt=dt,
                             track_width=vehicle.track_width) for n in names}
    systems, inputs = [], []
    for fill in fills:
        liquid = liquid_at(tank, fill, params.sel(fill=fill))
        for n in names:
            for s in sloshes:
                systems.append(halfcar.build_system(vehicle, liquid, slosh=bool(s),
                                                    gravity_roll_stiffness=gravity_roll_stiffness,
                                                    fixed_liquid_inertia=fixed_liquid_inertia))
                inputs.append(tracks[n])
    out = simulate.simulate(systems, np.stack(inputs), dt, hold=hold, outputs=[*HISTORIES, "static_tyre_load_left"],
                            tyre_contact=tyre_contact)
    shape = (fills.size, len(names), len(sloshes), -1)
    time = np.arange(next(iter(tracks.values())).shape[-1]) * dt
    ds = xr.Dataset(coords={"fill": fill_coord(fills), "road": ("road", names, {"long_name": "road profile"}),
                            "slosh": ("slosh", sloshes, SLOSH_ATTRS), "time": ("time", time, TIME_ATTRS)},
                    attrs=dict(attrs))
    for name in HISTORIES:
        unit, long_name, _ = halfcar.OUTPUTS[name]
        ds[name] = (("fill", "road", "slosh", "time"), out[name].reshape(shape),
                    {"units": unit, "long_name": long_name})
    ds.attrs["tyre_contact"] = tyre_contact
    for i, side in enumerate(("left", "right")):
        ds[f"road_{side}"] = (("road", "time"), np.stack([tracks[n][i] for n in names]),
                              {"units": "m", "long_name": f"{side} road displacement"})
    static = out["static_tyre_load_left"].reshape(shape[:3])
    ds["static_tyre_load"] = (("fill", "road", "slosh"), static,
                              {"units": "N", "long_name": "static load of each tyre"})
    for var in ("sloshing_mass", "natural_frequency", "damping_ratio", "interpolated", "flagged_source"):
        ds[f"equivalent_{var}"] = ("fill", params[var].values, dict(params[var].attrs))
    ds["liquid_mass"] = ("fill", tank.liquid_mass(fills), {"units": "kg", "long_name": "liquid mass"})
    ds["free_surface_width"] = ("fill", tank.free_surface_width(fills),
                                {"units": "m", "long_name": "free-surface width"})
    return ds


def metrics_dataset(h: xr.Dataset, *, roads: Mapping[str, Mapping], speed: float, settle_band: float) -> xr.Dataset:
    """Ride and roll indicators over (fill, road, slosh), and their change with slosh on.

    The indicators are those of :func:`indicators` (one implementation for
    the half-car stage and the sweeps), computed on plain arrays; the
    Dataset is built once at the end. The roll settling time is measured
    after the bump (``right_start + length / speed``) on bump roads and is
    NaN on the others.
    """
    h = h.sel(slosh=list(SLOSH)) if list(h.slosh.values) != list(SLOSH) else h
    dims = ("fill", "road", "slosh", "time")
    hist = {name: h[name].transpose(*dims).values for name in INDICATOR_INPUTS}
    after = np.array([roads[n]["right_start"] + roads[n]["length"] / speed if roads[n]["type"] == "bump" else np.nan
                      for n in h.road.values])
    values = indicators(hist, h.time.values, static_tyre_load=h.static_tyre_load.transpose(*dims[:3]).values,
                        free_surface_width=h.free_surface_width.values[:, None, None],
                        settle_after=np.broadcast_to(after, (h.fill.size, h.road.size)), settle_band=settle_band)
    return xr.Dataset({name: (dims[:v.ndim], v, {"units": unit, "long_name": long_name})
                       for name, (v, unit, long_name) in values.items()},
                      coords={k: h[k] for k in dims[:3]}, attrs=dict(h.attrs))


def indicators(hist: Mapping[str, np.ndarray], time: np.ndarray, *, static_tyre_load: np.ndarray,
               free_surface_width: np.ndarray, settle_after: np.ndarray | None = None,
               settle_band: float) -> dict[str, tuple[np.ndarray, str, str]]:
    """Ride and roll indicators of histories shaped ``(..., slosh, time)``, slosh = (off, on) = :data:`SLOSH`.

    One pass over each history; the Wk-weighted body acceleration is
    filtered once and gives both ``a_w`` (ISO 2631-1 Eq. 1) and the VDV
    (Eq. 9), the We-weighted roll acceleration once. Worse side = the larger
    of left and right. Slosh changes are ``on / off - 1`` of every indicator
    that is not a slosh quantity; the roll lag is
    :func:`sloshride.vehicle.metrics.response_lag` of the roll angle with slosh on
    behind slosh off within +-:data:`MAX_ROLL_LAG` s.

    Parameters
    ----------
    hist : mapping of str to ndarray
        :data:`INDICATOR_INPUTS` (more keys are ignored), each ``(..., 2, n)``.
    time : ndarray
        Uniform sample times, s, shape ``(n,)``.
    static_tyre_load : ndarray
        Static load of each tyre, N, broadcastable to ``(..., 2)``.
    free_surface_width : ndarray
        Free-surface width, m, broadcastable to ``(..., 2)``.
    settle_after : ndarray, optional
        Shape ``(...)``: end of the bump, s, NaN on roads without one; the
        roll settling time (band `settle_band` of the peak) is NaN there.
        ``None`` leaves the settling time out.

    Returns
    -------
    dict of str to (values, units, long_name)
        Per-scenario indicators ``(..., 2)``; the slosh changes and the
        roll lag ``(...)``.
    """
    t = np.asarray(time, dtype=float)
    dt = float(t[1] - t[0])
    hist = {name: _time_contiguous(hist[name]) for name in INDICATOR_INPUTS}
    out: dict[str, tuple[np.ndarray, str, str]] = {}

    def put(name: str, values: np.ndarray, unit: str, long_name: str) -> None:
        out[name] = (np.asarray(values, dtype=float), unit, long_name)

    def worse(stat, side: str) -> np.ndarray:
        return np.maximum(stat(hist[f"{side}_left"]), stat(hist[f"{side}_right"]))

    acc = hist["body_acceleration"]
    put("body_acceleration_rms", metrics.rms(acc), "m/s^2", "r.m.s. body vertical acceleration")
    put("body_acceleration_peak", metrics.peak(acc), "m/s^2", "peak |body vertical acceleration|")
    acc_wk = metrics.weighted_signal(acc, dt, "Wk")
    put("body_acceleration_wk_rms", metrics.rms(acc_wk), "m/s^2",
        "ISO 2631-1 Wk-weighted r.m.s. body vertical acceleration")
    put("body_acceleration_vdv", metrics.vdv(acc_wk, dt, None), "m s^-1.75", "ISO 2631-1 vibration dose value (Wk)")
    del acc_wk
    put("roll_acceleration_we_rms", metrics.weighted_rms(hist["roll_acceleration"], dt, "We"), "rad/s^2",
        "ISO 2631-1 We-weighted r.m.s. roll acceleration")
    put("roll_angle_rms", metrics.rms(hist["roll_angle"]), "rad", "r.m.s. roll angle")
    put("roll_angle_peak", metrics.peak(hist["roll_angle"]), "rad", "peak |roll angle|")
    put("roll_rate_rms", metrics.rms(hist["roll_rate"]), "rad/s", "r.m.s. roll rate")
    put("suspension_deflection_rms", worse(metrics.rms, "suspension_deflection"), "m",
        "r.m.s. suspension deflection (worse side)")
    put("suspension_deflection_peak", worse(metrics.peak, "suspension_deflection"), "m",
        "peak |suspension deflection| (worse side)")
    tyre_rms = worse(metrics.rms, "tyre_load_dynamic")
    put("tyre_load_dynamic_rms", tyre_rms, "N", "r.m.s. dynamic tyre load (worse side)")
    put("tyre_load_dynamic_peak", worse(metrics.peak, "tyre_load_dynamic"), "N",
        "peak |dynamic tyre load| (worse side)")
    put("relative_dynamic_tyre_load", tyre_rms / static_tyre_load, "1",
        "r.m.s. dynamic tyre load / static tyre load (about 1/3 is the usual limit)")
    # LTR is 0/0 = NaN while both wheels are in the air: the peak is taken where a tyre is down
    put("load_transfer_ratio_peak", metrics.peak(np.nan_to_num(hist["load_transfer_ratio"], nan=0.0)), "1",
        "peak |load transfer ratio| while a tyre is on the ground (1 = wheel lift-off)")
    _lift_off(put, hist, t)
    slosh_peak = metrics.peak(hist["slosh_displacement"])
    put("slosh_displacement_peak", slosh_peak, "m", "peak |slosh displacement|")
    put("slosh_linearity_ratio", slosh_peak / (0.5 * free_surface_width), "1",
        "peak |slosh displacement| / free-surface half-width: above about 0.2 the linear slosh model is "
        "stretched beyond small motions (the paper's assumption 3)")
    roll = hist["roll_angle"]
    if settle_after is not None:
        after = np.asarray(settle_after, dtype=float)
        settle = np.full(roll.shape[:-1], np.nan)
        for a in np.unique(after[np.isfinite(after)]):
            where = after == a
            settle[where] = metrics.settling_time(t, roll[where], after=float(a), band=settle_band)
        put("roll_settling_time", settle, "s",
            f"time after the bump until |roll angle| stays within {settle_band:g} of its peak (bump roads only)")
    for name in [n for n in out if not n.startswith("slosh_") and n not in LIFT_OFF_INDICATORS]:
        v, _, long_name = out[name]
        with np.errstate(divide="ignore", invalid="ignore"):
            put(f"{name}_slosh_change", v[..., 1] / v[..., 0] - 1, "1",
                f"relative change of {long_name} with slosh on (on / off - 1)")
    put("roll_angle_lag", metrics.response_lag(t, roll[..., 0, :], roll[..., 1, :], max_lag=MAX_ROLL_LAG), "s",
        "lag of the roll angle with slosh on behind slosh off (cross-correlation; the paper's hysteresis)")
    return out


def _lift_off(put, hist: Mapping[str, np.ndarray], t: np.ndarray) -> None:
    """Wheel lift-off indicators from the contact histories (1 = tyre on the ground)."""
    off = [1.0 - hist[f"tyre_contact_{side}"] for side in ("left", "right")]
    for side, o in zip(("left", "right"), off):
        put(f"tyre_lift_off_{side}", o.mean(axis=-1), "1",
            f"fraction of the time the {side} tyre is off the ground (with the linear tyre: pulling it)")
    either = np.maximum(off[0], off[1]) > 0
    first = np.where(either.any(axis=-1), t[np.argmax(either, axis=-1)], np.nan)
    put("first_lift_off_time", first, "s", "time of the first wheel lift-off (NaN: none)")
    put("lift_off", np.isfinite(first).astype(float), "1",
        "flag: 1 where a wheel left the ground (or, with the linear tyre, pulled it); that scenario's indicators "
        "include the flight (with the linear tyre they are not physical after first_lift_off_time)")


def _time_contiguous(x: np.ndarray) -> np.ndarray:
    """`x` as float with unit stride along time (the last axis), copied only if it is not already."""
    x = np.asarray(x, dtype=float)
    return x if x.strides[-1] == x.itemsize else np.ascontiguousarray(x)

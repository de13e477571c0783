"""Lateral manoeuvres of the half-car and their dynamic rollover thresholds (config.yaml ``manoeuvres``).

A manoeuvre is a lateral-acceleration history ``a_y(t) = A s(t)`` (``A`` the amplitude, ``s`` of unit peak,
:func:`lateral_shape`) on an optional cross-slope. Its dynamic rollover threshold is the smallest ``A`` at
which a wheel lifts (:func:`bisect_threshold`), simulated with the lateral half-car
(:func:`sloshride.vehicle.halfcar.build_system` with ``lateral=True``; docs/model/rollover.md). Until the first
lift-off the unilateral tyre is the linear one (:mod:`sloshride.vehicle.liftoff`), so whether a wheel lifts
is read from the linear tyre's load, the fast path of :func:`sloshride.vehicle.simulate.simulate`.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence

import numpy as np

from .. import GRAVITY
from . import halfcar, simulate

#: Manoeuvre types (config ``manoeuvres.<name>.type``).
MANOEUVRE_TYPES = ("steady_ramp", "path_change", "lane_change", "headland_turn")
#: Directions: ``right`` is a_y > 0 (towards +y, the right wheel inside), ``left`` the mirror image.
DIRECTIONS = {"right": 1.0, "left": -1.0}
#: Time before a manoeuvre starts, s (the vehicle at rest in its static equilibrium).
LEAD = 0.5


def smooth_ramp(x: np.ndarray) -> np.ndarray:
    """``x - sin(2 pi x) / (2 pi)`` on [0, 1] (0 below, 1 above): a ramp from 0 to 1 starting and ending at rest."""
    x = np.clip(x, 0.0, 1.0)
    return x - np.sin(2 * np.pi * x) / (2 * np.pi)


def manoeuvre_duration(spec: Mapping, settle: float) -> float:
    """Simulated time of the manoeuvre `spec`, s: :data:`LEAD`, the manoeuvre, then `settle`."""
    kind = spec["type"]
    if kind == "steady_ramp":
        length = spec["duration"]
    elif kind == "path_change":
        length = spec["period"]
    elif kind == "lane_change":
        length = 2 * spec["period"] + spec["gap"]
    elif kind == "headland_turn":
        length = 2 * spec["ramp"] + spec["hold"]
    else:
        raise ValueError(f"manoeuvre type {kind!r} is not known; allowed: {', '.join(MANOEUVRE_TYPES)}")
    return LEAD + length + settle


def lateral_shape(spec: Mapping, t: np.ndarray) -> np.ndarray:
    """Unit-peak lateral acceleration ``s(t)`` of the manoeuvre `spec` (signed by its ``direction``).

    ``steady_ramp``: :func:`smooth_ramp` over ``duration``, then held (a_y rising slowly: its threshold is the
    quasi-static one). ``path_change``: one sine period ``sin(2 pi tau / period)`` (ISO 14791 single lane change).
    ``lane_change``: that period, ``gap`` s straight, then the opposite period (a double lane change).
    ``headland_turn``: :func:`smooth_ramp` up over ``ramp`` to the steady ``u^2 / R``, ``hold``, ramp out.
    ``tau = t - LEAD``.
    """
    tau = np.asarray(t, dtype=float) - LEAD
    kind = spec["type"]
    if kind == "steady_ramp":
        s = smooth_ramp(tau / spec["duration"])
    elif kind == "path_change":
        s = _sine_period(tau, spec["period"])
    elif kind == "lane_change":
        p = spec["period"]
        s = _sine_period(tau, p) - _sine_period(tau - p - spec["gap"], p)
    elif kind == "headland_turn":
        r, h = spec["ramp"], spec["hold"]
        s = smooth_ramp(tau / r) - smooth_ramp((tau - r - h) / r)
    else:
        raise ValueError(f"manoeuvre type {kind!r} is not known; allowed: {', '.join(MANOEUVRE_TYPES)}")
    return DIRECTIONS[spec["direction"]] * s


def _sine_period(tau: np.ndarray, period: float) -> np.ndarray:
    return np.where((tau > 0) & (tau < period), np.sin(2 * np.pi * tau / period), 0.0)


def inputs(shape: np.ndarray, amplitude: np.ndarray, *, slope: float, road: np.ndarray | None = None,
           g: float = GRAVITY) -> np.ndarray:
    """Half-car inputs (S, 3, N): the `road` tracks (2, N), m (default flat) and ``a_y = A g s(t) + g sin(slope)``
    for amplitudes `A` (in g)."""
    amplitude = np.asarray(amplitude, dtype=float)
    u = np.zeros((amplitude.size, 3, shape.size))
    if road is not None:
        u[:, :2] = road
    u[:, 2] = g * (amplitude[:, None] * shape[None, :] + np.sin(np.radians(slope)))
    return u


def config_problems(config: Mapping, source: str) -> list[str]:
    """Cross-key checks of the ``manoeuvres`` block (`config` with its defaults): each ``road`` is a key of roads."""
    roads = config.get("roads", {})
    return [f"{source}: manoeuvres.{name}.road = {spec['road']!r} is not a key of roads; allowed: {', '.join(roads)}"
            for name, spec in config.get("manoeuvres", {}).items() if "road" in spec and spec["road"] not in roads]


def lowest_tyre_load(systems: Sequence[halfcar.HalfCarSystem], u: np.ndarray, dt: float, *, hold: str) -> np.ndarray:
    """Smallest total load of either tyre (N) over each scenario with the linear tyre (negative: it pulls)."""
    out = simulate.simulate(systems, u, dt, hold=hold, tyre_contact="linear",
                            outputs=["tyre_load_dynamic_left", "tyre_load_dynamic_right", "static_tyre_load_left",
                                     "static_tyre_load_right"])
    left = out["static_tyre_load_left"][:, None] + out["tyre_load_dynamic_left"]
    right = out["static_tyre_load_right"][:, None] + out["tyre_load_dynamic_right"]
    return np.minimum(left.min(axis=1), right.min(axis=1))


def bisect_threshold(lifts: Callable[[np.ndarray], np.ndarray], n: int, *, upper: float, tolerance: float
                     ) -> tuple[np.ndarray, np.ndarray]:
    """Bracket ``(lo, hi)`` of the smallest amplitude in (0, `upper`] at which ``lifts`` is true, by bisection.

    ``lifts(amplitudes (n,)) -> bool (n,)`` for `n` scenarios at once. A wheel lifts at ``hi`` and not at
    ``lo``, ``hi - lo <= tolerance``; both NaN where nothing lifts at `upper`, both 0 where a wheel lifts at
    amplitude 0 already (a rough road on a slope). Assumes the lift-off is monotone in the amplitude.
    """
    lo, hi = np.zeros(n), np.full(n, float(upper))
    found = lifts(hi)
    hi[lifts(lo)] = 0.0
    while np.any(hi - lo > tolerance):
        mid = 0.5 * (lo + hi)
        up = lifts(mid)
        hi, lo = np.where(up, mid, hi), np.where(up, lo, mid)
    return np.where(found, lo, np.nan), np.where(found, hi, np.nan)


def lateral_systems(vehicle: halfcar.VehicleParameters, liquids: Sequence[halfcar.LiquidParameters],
                    sloshes: Sequence[bool], *, slope: float, gravity_roll_stiffness: bool,
                    fixed_liquid_inertia: str, g: float = GRAVITY) -> list[halfcar.HalfCarSystem]:
    """Lateral half-cars (inputs ``z_tL, z_tR, a_y``) for every liquid x slosh state, gravity ``g cos(slope)``."""
    g_n = g * np.cos(np.radians(slope))
    return [halfcar.build_system(vehicle, lq, slosh=s, gravity_roll_stiffness=gravity_roll_stiffness, g=g_n,
                                 fixed_liquid_inertia=fixed_liquid_inertia, lateral=True)
            for lq in liquids for s in sloshes]


def linear_static_threshold(system: halfcar.HalfCarSystem, g: float = GRAVITY) -> float:
    """Steady ``a_y`` (in g) at which a tyre of the lateral half-car `system` unloads: ``K q = E (0, 0, a)``.

    The static limit of the dynamic model (linear in ``a``): the load ``F_s - k_t q_w a`` of each tyre
    reaches 0 at ``a = F_s / (k_t q_w)`` on the side whose ``q_w`` (wheel rise per unit ``a``) is positive.
    """
    idx = np.flatnonzero(system.active)
    q = np.zeros(5)
    q[idx] = np.linalg.solve(system.stiffness[np.ix_(idx, idx)], system.road_input[idx, 2])
    rise = q[[2, 3]] * system.vehicle.tyre_stiffness
    with np.errstate(divide="ignore"):
        a = np.where(rise > 0, system.static_tyre_load / rise, np.inf)
    return float(a.min() / g)

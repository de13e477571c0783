"""Wheel lift-off: exact switched-linear continuation of the scenarios whose tyres leave the ground.

The unilateral tyre carries ``F_t = max(0, phi)`` with the would-be load
``phi = F_s + k_t (z_t - Z_w)`` (static load plus the linear spring's dynamic
load). ``phi`` is continuous in time, so the contact state of each tyre is
simply ``phi > 0``. Between switches the half-car is linear in each of four
contact modes (both tyres on, left off, right off, both off:
:func:`sloshride.vehicle.halfcar.contact_system`), and each mode is discretised exactly
for the road hold. So the scheme is *exact switched-linear*:

- steps without a switch use the mode's exact discrete matrices;
- in a step where a tyre's ``phi`` changes sign, the switching instant is
  found by Brent's method on ``phi`` of the exact fractional-step solution
  (to ``1e-12`` of the step), the state is carried to it exactly, the mode is
  switched and the rest of the step is taken in the new mode (repeatedly, if
  the other tyre switches too).

The only errors are the road hold's (as in the linear path) and switches
missed inside one step (a tyre that leaves and regains the ground within one
step, here 1 ms). :func:`sloshride.vehicle.simulate.simulate` runs the fast linear
path first and hands over only the scenarios whose linear tyre load turns
negative, from the sample before the first crossing; a scenario in which no
tyre lifts is never touched, so it stays identical to the linear path. While
both tyres of a handed-over scenario are down, the fast block solver carries
it ahead again; only its flights are stepped sample by sample.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
from scipy.optimize import brentq

from .. import lti
from .halfcar import HalfCarSystem, contact_system

#: Holds the switched continuation supports (the input inside a step is constant or linear).
SWITCHED_HOLDS = ("zoh", "foh")
#: Contact modes, index ``2 * left + right`` (1 = in contact).
MODES = ((False, False), (False, True), (True, False), (True, True))
#: Most switches handled inside one step before the step is accepted as it is.
MAX_SWITCHES_PER_STEP = 8
#: Relative tolerance of the switching instant, fraction of the step.
EVENT_TOLERANCE = 1e-12


def would_be_load(static: np.ndarray, kt: np.ndarray, road: np.ndarray, wheel: np.ndarray) -> np.ndarray:
    """``phi = F_s + k_t (z_t - Z_w)``, N: the tyre load if the tyre could pull; contact iff ``phi > 0``."""
    return static + kt * (road - wheel)


class _Modes:
    """Continuous and exact discrete matrices of every scenario in each contact mode."""

    def __init__(self, systems: Sequence[HalfCarSystem], dt: float, hold: str, rows: Sequence[int]):
        mats = [[contact_system(s, mode) for mode in MODES] for s in systems]
        self.a = np.array([[m[0] for m in per] for per in mats])          # (S, 4, n, n)
        self.b = np.array([[m[1] for m in per] for per in mats])          # (S, 4, n, 3)
        self.c = np.array([[m[2][rows] for m in per] for per in mats])    # (S, 4, p, n)
        self.d = np.array([[m[3][rows] for m in per] for per in mats])    # (S, 4, p, 3)
        self.ad, self.b0, self.b1 = lti.discretise(self.a, self.b, dt, hold=hold)
        self.static = np.stack([s.static_tyre_load for s in systems])    # (S, 2)
        self.kt = np.array([s.vehicle.tyre_stiffness for s in systems])[:, None]
        self.hold = hold


#: Samples the linear path is first predicted ahead while both tyres are on the ground; doubled while no
#: tyre lifts, reset after a flight.
MIN_HORIZON = 256

Predict = Callable[[int, np.ndarray, int, int], tuple[np.ndarray, np.ndarray]]


def continue_switched(systems: Sequence[HalfCarSystem], u: np.ndarray, dt: float, hold: str,
                      rows: Sequence[int], starts: np.ndarray, y: np.ndarray, states: np.ndarray,
                      predict: Predict) -> np.ndarray:
    """Overwrite outputs `y` and `states` of each scenario from its sample `starts[s]` on with the
    unilateral-tyre solution.

    While both tyres are on the ground the scenario is linear: `predict` (the
    fast block solver) carries it ahead over a horizon, which is accepted up
    to the sample before the next negative tyre load. Through a flight the
    scenario is stepped sample by sample in its contact mode
    (:func:`_step_with_switches` where a tyre switches inside a step), until
    both tyres are down again.

    Parameters
    ----------
    systems : the scenarios' systems (S)
    u : ndarray (S, 2, N)
        Road samples.
    rows : indices into :data:`~sloshride.vehicle.halfcar.LINEAR_OUTPUTS` of the rows of `y`.
    starts : ndarray (S,) of int
        Per scenario, a sample before which no tyre lifted (the linear path is exact up to it).
    y, states : ndarray (S, p, N), (S, 10, N)
        Outputs and states of the linear path; replaced from `starts` on.
    predict : callable ``(s, x_k, k, k1) -> (y (p, k1 - k + 1), x (10, k1 - k + 1))``
        Both-tyres-on linear solution of scenario `s` from state `x_k` at sample `k` to `k1`.

    Returns
    -------
    ndarray (S, 2, N), int8
        Contact of the left and right tyre at every sample (1 in contact).
    """
    if hold not in SWITCHED_HOLDS:
        raise ValueError(f"hold={hold!r} cannot be continued through a wheel lift-off; the unilateral tyre "
                         f"supports the holds {', '.join(SWITCHED_HOLDS)} (use halfcar.hold: foh, or "
                         "halfcar.tyre_contact: linear)")
    modes = _Modes(systems, dt, hold, rows)
    n_sys, n_time = u.shape[0], u.shape[2]
    u_aug = np.concatenate([u, np.ones((n_sys, 1, n_time))], axis=1)  # the lifted tyre's constant force rides on 1
    contact = np.ones((n_sys, 2, n_time), dtype=np.int8)
    for s in range(n_sys):
        _continue_one(modes, s, u[s], u_aug[s], dt, int(starts[s]), y[s], states[s], contact[s], predict)
    return contact


def _continue_one(modes: _Modes, s: int, u: np.ndarray, u_aug: np.ndarray, dt: float, k: int, y: np.ndarray,
                  states: np.ndarray, contact: np.ndarray, predict: Predict) -> None:
    """:func:`continue_switched` for scenario `s` (arrays of that scenario only, written in place)."""
    n_time = u.shape[1]
    static, kt = modes.static[s], modes.kt[s, 0]
    road_end = 0 if modes.hold == "zoh" else 1  # road just before t_k+1 is u_k (zoh) or u_k+1 (foh)
    x = states[:, k].copy()
    horizon = MIN_HORIZON
    while True:
        on = would_be_load(static, kt, u[:2, k], x[2:4]) > 0
        if on.all() and k < n_time - 1:
            k1 = min(k + horizon, n_time - 1)
            ys, xs = predict(s, x, k, k1)
            pulls = np.flatnonzero((would_be_load(static[:, None], kt, u[:2, k:k1 + 1], xs[2:4]) <= 0).any(axis=0))
            last = k1 - k if pulls.size == 0 else pulls[0] - 1  # accepted up to here (pulls[0] >= 1)
            y[:, k:k + last + 1], states[:, k:k + last + 1] = ys[:, :last + 1], xs[:, :last + 1]
            contact[:, k:k + last + 1] = 1
            horizon = 2 * horizon if pulls.size == 0 else MIN_HORIZON
            k, x = k + last, xs[:, last].copy()
            if pulls.size == 0:
                if k == n_time - 1:
                    return
                continue
        mode = 2 * on[0] + on[1]
        contact[:, k] = on
        states[:, k] = x
        y[:, k] = modes.c[s, mode] @ x + modes.d[s, mode] @ u_aug[:, k]
        if k == n_time - 1:
            return
        x_next = modes.ad[s, mode] @ x + modes.b0[s, mode] @ u_aug[:, k] + modes.b1[s, mode] @ u_aug[:, k + 1]
        if np.any((would_be_load(static, kt, u[:2, k + road_end], x_next[2:4]) > 0) != on):
            x_next = _step_with_switches(modes, s, x, on, u_aug[:, k], u_aug[:, k + 1], dt)
        k, x = k + 1, x_next


def _step_with_switches(modes: _Modes, s: int, x: np.ndarray, on: np.ndarray, ua: np.ndarray,
                        u_next: np.ndarray, dt: float) -> np.ndarray:
    """One step of scenario `s` through its tyre switches, each located by Brent's method."""
    ub = ua if modes.hold == "zoh" else u_next
    on = on.copy()

    def road(t: float) -> np.ndarray:  # held input at time t in the step (zoh: constant)
        return ua + (ub - ua) * (t / dt)

    def propagate(t0: float, x0: np.ndarray, t1: float) -> np.ndarray:
        mode = 2 * on[0] + on[1]
        if t1 <= t0:
            return x0
        ad, b0, b1 = lti.discretise(modes.a[s, mode], modes.b[s, mode], t1 - t0, hold="foh")
        return ad @ x0 + b0 @ road(t0) + b1 @ road(t1)

    def phi(t1: float, t0: float, x0: np.ndarray, side: int) -> float:
        xt = propagate(t0, x0, t1)
        return float(would_be_load(modes.static[s, side], modes.kt[s, 0], road(t1)[side], xt[2 + side]))

    t = 0.0
    for _ in range(MAX_SWITCHES_PER_STEP):
        x_end = propagate(t, x, dt)
        switching = []
        for side in (0, 1):
            end = float(would_be_load(modes.static[s, side], modes.kt[s, 0], ub[side], x_end[2 + side]))
            if (end > 0) == bool(on[side]):
                continue
            lo = t + 1e3 * EVENT_TOLERANCE * dt  # safely past a switch just made
            if (phi(lo, t, x, side) > 0) != bool(on[side]):
                switching.append((t, side))  # across already at the start of the sub-step
            else:
                switching.append((brentq(phi, lo, dt, args=(t, x, side), xtol=EVENT_TOLERANCE * dt,
                                         rtol=4 * np.finfo(float).eps), side))
        if not switching:
            return x_end
        t_switch, side = min(switching)
        x = propagate(t, x, t_switch)
        t = t_switch
        on[side] = not on[side]
    return propagate(t, x, dt)

"""The half-car with the liquid rigid, driven by the sloshing part of the liquid's loads.

The sloshing part's vertical force and roll moment are generalised forces ``(Q_Z, Q_theta)`` on the
half-car's ``Z_b`` and ``theta`` (:func:`external_from`); :func:`simulate_with_loads` runs the half-car
(slosh off) under them and returns its tank motion; :func:`linear_tyre_ltr` its load transfer ratio.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import lti
from ..vehicle import simulate
from ..vehicle.halfcar import HalfCarSystem
from .loads import LiquidLoads
from .motion import TankMotion


def external_from(loads: LiquidLoads) -> np.ndarray:
    """Generalised forces (n, 2) ``(Q_Z, Q_theta)`` of a sloshing part."""
    return np.stack([loads.vertical_force, loads.roll_moment], axis=1)


def external_input_matrix(system: HalfCarSystem) -> np.ndarray:
    """State-space input matrix (10, 2) of generalised forces ``(Q_Z, Q_theta)`` on ``Z_b`` and ``theta``.

    ``x' = A x + B u + B_ext Q`` with ``B_ext = [[0], [M^-1 E_ext]]`` on the
    active degrees of freedom, ``E_ext`` the unit columns of ``Z_b`` and
    ``theta`` (the same construction as the road input of
    :func:`sloshride.vehicle.halfcar.build_system`).
    """
    n = system.mass.shape[0]
    idx = np.flatnonzero(system.active)
    e_ext = np.zeros((n, 2))
    e_ext[0, 0] = e_ext[1, 1] = 1.0
    b = np.zeros((2 * n, 2))
    b[n + idx] = np.linalg.solve(system.mass[np.ix_(idx, idx)], e_ext[idx])
    return b


@dataclass(frozen=True)
class HalfCarSolution:
    """States (N, 10), their rates (N, 10) and the tank motion of one half-car run."""

    state: np.ndarray
    rate: np.ndarray
    motion: TankMotion


def simulate_with_loads(system: HalfCarSystem, road: np.ndarray, dt: float, external: np.ndarray) -> HalfCarSolution:
    """Half-car `system` on `road` with generalised forces `external` (N, 2) = ``(Q_Z, Q_theta)``.

    `road` holds the system's inputs: (2, N) road tracks, or (3, N) road tracks and the lateral
    acceleration ``a_y`` of a lateral half-car (``build_system(..., lateral=True)``), which then is the
    tank motion's lateral acceleration (O is on the roll axis). Exact for first-order holds of inputs
    and loads (:func:`sloshride.lti.discretise`); starts in the static equilibrium under the initial
    inputs and loads (``K q = E u(0) + E_ext Q(0)`` on the active degrees of freedom), as
    :func:`sloshride.vehicle.simulate.simulate` does for the inputs alone.
    """
    b_ext = external_input_matrix(system)
    b_all = np.hstack([system.b, b_ext])
    m = system.b.shape[1]
    road = np.asarray(road, dtype=float)
    if road.ndim != 2 or road.shape[0] != m:
        raise ValueError(f"half-car inputs have shape {road.shape}; this system takes ({m}, N): "
                         + ("left and right road, a_y" if system.lateral else "left and right road"))
    u = np.hstack([road.T, np.asarray(external, dtype=float)])
    ad, b0, b1 = lti.discretise(system.a, b_all, dt, hold="foh")
    x0 = simulate.equilibrium_state([system], u[None, 0, :m])[0]
    n = system.mass.shape[0]
    idx = np.flatnonzero(system.active)
    load0 = np.zeros(n)
    load0[[0, 1]] = u[0, m:]
    x0[idx] += np.linalg.solve(system.stiffness[np.ix_(idx, idx)], load0[idx])
    x = lti.simulate(ad, b0, b1, u, x0)
    rate = x @ system.a.T + u @ b_all.T
    time = np.arange(x.shape[0]) * dt
    motion = TankMotion(time=time, roll_angle=x[:, 1], roll_rate=x[:, n + 1], roll_acceleration=rate[:, n + 1],
                        heave_acceleration=rate[:, n], lateral_acceleration=road[2] if system.lateral else None,
                        g=system.g)
    return HalfCarSolution(state=x, rate=rate, motion=motion)


def linear_tyre_ltr(system: HalfCarSystem, state: np.ndarray, road: np.ndarray) -> np.ndarray:
    """Load transfer ratio (F_zR - F_zL) / (F_zR + F_zL) of the linear tyre from the states (n, 10) on `road`.

    `road`: the inputs of :func:`simulate_with_loads`; its first two rows are the road tracks.
    """
    kt = system.vehicle.tyre_stiffness
    static = np.asarray(system.static_tyre_load, dtype=float).reshape(-1)
    left = static[0] + kt * (road[0] - state[:, 2])
    right = static[-1] + kt * (road[1] - state[:, 3])
    return (right - left) / (right + left)

"""Loads of the liquid on the tank and their rigid and sloshing parts, Eqs. (C2) and (C3).

Loads (:class:`LiquidLoads`): the force ``(F_y, F_z)`` (tank-frame components)
and the moment ``M_x`` about O (positive about +x, i.e. in the sense of
``theta``; the tipping moment of the conventions is ``-M_x``) that the liquid
exerts on the tank, static weight included. Rigid part (:func:`rigid_part`):
the liquid frozen at rest, mass ``m``, centroid ``r_c = (0, h_c)``, roll inertia
``J`` about O:

``F = m (g_eff - dOmega/dt x r_c - Omega x (Omega x r_c))``,   ``M_x = -m h_c g_eff,y - J theta''``   (C2)

and its first-order (linear) part, which is what the linear half-car with
the slosh off carries,

``F_y = m (h_c theta'' - g theta - a_y)``, ``F_z = -m (g + a_z)``, ``M_x = m h_c (g theta + a_y) - J theta''``.   (C3)

The sloshing part (:func:`sloshing_part`) is the total minus (C3); its vertical force and moment
are the generalised forces ``(Q_Z, Q_theta)`` the half-car (slosh off) needs
(:func:`sloshride.coupling.halfcar.external_from`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..vehicle.halfcar import LiquidParameters
from .motion import TankMotion

#: Load components, tank frame (``roll_moment`` about O, about +x).
LOAD_NAMES = ("lateral_force", "vertical_force", "roll_moment")


@dataclass(frozen=True)
class LiquidLoads:
    """Force (tank-frame ``y``, ``z``, N) and moment about O (about +x, N m) of the liquid on the tank."""

    time: np.ndarray
    lateral_force: np.ndarray
    vertical_force: np.ndarray
    roll_moment: np.ndarray

    def stack(self) -> np.ndarray:
        """Array (3, N) in the order of :data:`LOAD_NAMES`."""
        return np.stack([np.asarray(getattr(self, k), dtype=float) for k in LOAD_NAMES])

    @property
    def tipping_moment(self) -> np.ndarray:
        """The conventions' tipping moment (positive towards +y): ``-roll_moment``."""
        return -np.asarray(self.roll_moment)


def rigid_part(motion: TankMotion, liquid: LiquidParameters, *, linear: bool) -> LiquidLoads:
    """Loads of the liquid frozen at rest (mass m at ``(0, h_c)``, inertia J about O): Eq. (C2), or (C3) if `linear`."""
    m, hc, j = liquid.liquid_mass, liquid.centroid_height, liquid.rigid_roll_inertia
    th, w, dw = motion.roll_angle, motion.roll_rate, motion.roll_acceleration
    if linear:
        lateral_g = -motion.g * th - motion.a_y
        return LiquidLoads(motion.time, m * (hc * dw + lateral_g), -m * (motion.g + motion.heave_acceleration),
                           -m * hc * lateral_g - j * dw)
    gy, gz = motion.effective_gravity()
    return LiquidLoads(motion.time, m * (gy + dw * hc), m * (gz + w**2 * hc), -m * hc * gy - j * dw)


#: Frozen liquid subtracted from a fluid's total loads (:func:`sloshing_part`): ``linear`` (C3), ``exact`` (C2).
SLOSHING_REFERENCES = ("linear", "exact")


def sloshing_part(total: LiquidLoads, motion: TankMotion, liquid: LiquidParameters, *,
                  reference: str = "linear") -> LiquidLoads:
    """Total liquid loads minus the frozen liquid's loads under the same motion.

    ``reference="linear"``: minus (C3), the rigid part the slosh-off half-car carries, so that the half-car
    (C3 + this part) feels the fluid's total loads. ``"exact"``: minus (C2), the frozen liquid with exact
    kinematics, so that the part is the liquid's own motion relative to the tank and the half-car (C3 + it)
    keeps its linear kinematics, as every linear liquid model does. The two differ at second order in the
    roll angle: for a tank that rolls by tens of degrees (a manoeuvre near rollover) the tank-frame vertical
    force of (C2) is ``-m g cos(theta) + m a_y sin(theta)``, which (C3) takes as ``-m g``
    (docs/model/coupled.md, "Frozen-liquid reference").
    """
    if reference not in SLOSHING_REFERENCES:
        raise ValueError(f"sloshing reference {reference!r} is not known; allowed: {', '.join(SLOSHING_REFERENCES)}")
    rigid = rigid_part(motion, liquid, linear=reference == "linear")
    return LiquidLoads(motion.time, *(total.stack() - rigid.stack()))


def resample_loads(loads: LiquidLoads, time: np.ndarray, *, case: str, source: str = "fluid") -> LiquidLoads:
    """Loads linearly interpolated on `time`; ``ValueError`` naming `case` if they miss part of its span.

    A CFD history (adaptive time steps) must cover ``[time[0], time[-1]]``
    to within a thousandth of the grid step (the solver prints times to 10
    significant digits); no extrapolation beyond that.
    """
    t = np.asarray(loads.time, dtype=float)
    tol = 1e-3 * float(time[1] - time[0])
    if t.size < 2 or t[0] > time[0] + tol or t[-1] < time[-1] - tol:
        span = f"[{t[0]:.6g}, {t[-1]:.6g}] s" if t.size else "no times"
        raise ValueError(f"coupled case {case!r}: the {source} output covers {span}; the motion needs "
                         f"[{time[0]:.6g}, {time[-1]:.6g}] s (missing time range)")
    if np.any(np.diff(t) <= 0):
        raise ValueError(f"coupled case {case!r}: the {source} output times are not increasing")
    return LiquidLoads(np.asarray(time), *(np.interp(time, t, v) for v in loads.stack()))

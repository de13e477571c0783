"""Planar rigid motion of the tank frame about O and the effective gravity it gives, Eq. (C1).

Axes: :mod:`sloshride.coupling`. The body frame rotates about O with
``Omega = (theta', 0, 0)``, ``dOmega/dt = (theta'', 0, 0)``; O has the inertial
acceleration ``a_O = (a_y, a_z)`` (the half-car: ``a_y = 0``, ``a_z = Z_b''``).
With ``R(theta)`` the rotation about x, gravity and ``a_O`` in the tank frame are
``R^T (0, -g)`` and ``R^T a_O``; the effective gravity felt in the tank frame is

``g_eff = R^T ((0, -g) - a_O)``
``= (-(g + a_z) sin(theta) - a_y cos(theta), -(g + a_z) cos(theta) + a_y sin(theta))``          (C1)

and a fluid particle at ``r`` (tank frame) feels in addition
``-Omega x (Omega x r) - dOmega/dt x r - 2 Omega x u``.

:func:`motion_table` writes a motion as OpenFOAM's ``tabulatedAccelerationSource`` table.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from .. import GRAVITY, config

#: Default admissible roll range of a tank motion, degrees: the schema's ``coupled.max_roll_angle``.
MAX_ROLL_ANGLE = config.defaults("coupled")["max_roll_angle"]


@dataclass(frozen=True)
class TankMotion:
    """Planar rigid motion of the tank frame about O, on a uniform time grid (physical units).

    ``heave_acceleration`` and ``lateral_acceleration`` are the inertial
    vertical and lateral accelerations of O (m/s^2); roll angle, rate and
    acceleration in rad, rad/s, rad/s^2.
    """

    time: np.ndarray
    roll_angle: np.ndarray
    roll_rate: np.ndarray
    roll_acceleration: np.ndarray
    heave_acceleration: np.ndarray
    lateral_acceleration: np.ndarray | None = None
    g: float = GRAVITY

    def __post_init__(self) -> None:
        n = np.asarray(self.time).shape
        for name in ("roll_angle", "roll_rate", "roll_acceleration", "heave_acceleration", "lateral_acceleration"):
            value = getattr(self, name)
            if value is None:
                continue
            arr = np.asarray(value, dtype=float)
            if arr.shape != n or not np.all(np.isfinite(arr)):
                raise ValueError(f"TankMotion.{name} has shape {arr.shape} (or non-finite values); "
                                 f"expected finite values of the time grid's shape {n}")

    @classmethod
    def from_halfcar(cls, time: np.ndarray, outputs: Mapping[str, np.ndarray], *, g: float = GRAVITY,
                     lateral_acceleration: np.ndarray | None = None) -> TankMotion:
        """Motion of the half-car body from its outputs (:data:`sloshride.vehicle.halfcar.OUTPUTS`, one scenario).

        O is the roll centre; it moves laterally with the vehicle's `lateral_acceleration` ``a_y``
        (a manoeuvre's input; None: ``a_y = 0``, a road alone); ``body_acceleration`` is ``Z_b''``.
        """
        return cls(time=np.asarray(time, dtype=float), roll_angle=np.asarray(outputs["roll_angle"], dtype=float),
                   roll_rate=np.asarray(outputs["roll_rate"], dtype=float),
                   roll_acceleration=np.asarray(outputs["roll_acceleration"], dtype=float),
                   heave_acceleration=np.asarray(outputs["body_acceleration"], dtype=float),
                   lateral_acceleration=None if lateral_acceleration is None else np.asarray(lateral_acceleration,
                                                                                             dtype=float), g=g)

    @property
    def a_y(self) -> np.ndarray:
        return np.zeros_like(self.time) if self.lateral_acceleration is None else np.asarray(self.lateral_acceleration)

    def effective_gravity(self) -> tuple[np.ndarray, np.ndarray]:
        """Tank-frame components ``(g_y, g_z)`` of gravity minus the acceleration of O, Eq. (C1)."""
        s, c = np.sin(self.roll_angle), np.cos(self.roll_angle)
        vertical = self.g + self.heave_acceleration
        return -vertical * s - self.a_y * c, -vertical * c + self.a_y * s


def check_roll_range(motion: TankMotion, *, case: str, max_roll_angle: float = MAX_ROLL_ANGLE) -> None:
    """``ValueError`` naming `case` and ``coupled.max_roll_angle`` if ``|theta|`` leaves the admissible range."""
    if not np.isfinite(max_roll_angle) or not 0 < max_roll_angle < 90:
        raise ValueError(f"coupled.max_roll_angle={max_roll_angle!r} must lie in (0, 90) degrees")
    worst = int(np.argmax(np.abs(motion.roll_angle)))
    angle = float(np.degrees(motion.roll_angle[worst]))
    if abs(angle) > max_roll_angle:
        raise ValueError(f"coupled case {case!r}: the tank motion reaches a roll angle of {angle:.2f} deg at "
                         f"t = {motion.time[worst]:.4g} s, outside the admissible range |theta| <= "
                         f"coupled.max_roll_angle = {max_roll_angle:g} deg")


def motion_table(motion: TankMotion, *, case: str, origin: Sequence[float] = (0.0, 0.0),
                 max_roll_angle: float = MAX_ROLL_ANGLE) -> np.ndarray:
    """Rows ``(t, ax, ay, az, wx, wy, wz, dwx, dwy, dwz)`` of a ``tabulatedAccelerationSource`` table.

    Physical units (the case writer scales them). OpenFOAM (v1912,
    ``tabulatedAccelerationSourceTemplates.C``) sets the solver's gravity to
    ``g0 - a`` with ``g0`` the fixed ``constant/g`` = (0, 0, -g), and adds the
    centrifugal, Euler and Coriolis forces with the cell centres' positions
    relative to the mesh origin (docs/model/coupled.md). The table therefore
    carries ``a = g0 - g_eff(origin)``: the rotated gravity and the
    acceleration of the mesh origin, Eq. (C1). `origin` is the mesh origin's
    position ``(y, z)`` in the tank frame relative to O (m, physical); for
    the case generator's mesh it is O itself, ``(0, 0)``. For another origin
    P the acceleration of P is that of O plus ``dOmega/dt x (P - O) + Omega x
    (Omega x (P - O))``. ``Omega`` and ``dOmega/dt`` are ``(theta', 0, 0)`` and
    ``(theta'', 0, 0)``.
    """
    check_roll_range(motion, case=case, max_roll_angle=max_roll_angle)
    gy, gz = motion.effective_gravity()
    py, pz = (float(v) for v in origin)
    w, dw = motion.roll_rate, motion.roll_acceleration
    # acceleration of P relative to O, tank frame: dw x r = (-dw r_z, dw r_y), Omega x (Omega x r) = -w^2 r
    gy = gy - (-dw * pz - w**2 * py)
    gz = gz - (dw * py - w**2 * pz)
    n = motion.time.size
    table = np.zeros((n, 10))
    table[:, 0] = motion.time
    table[:, 2], table[:, 3] = -gy, -motion.g - gz
    table[:, 4], table[:, 7] = w, dw
    return table

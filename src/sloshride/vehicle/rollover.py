"""Quasi-static roll stability of the half-car with its liquid load: rollover threshold, tilt-table angle, slope.

Derivation and sign conventions: ``docs/model/rollover.md``. The roll-plane model is the half-car's
(:mod:`sloshride.vehicle.halfcar`): the body rolls by ``theta`` (positive right side up) about the roll axis P,
``h_rc`` above the ground, which moves only vertically; the wheels move vertically; suspensions ``k_s`` and
tyres ``k_t`` are springs at ``y = +-B/2``. In the vehicle's (road-aligned) frame the effective gravity per unit
mass is ``(-a, -g_n)``: ``a`` the lateral acceleration towards +y plus the slope's ``g sin(beta)``, ``g_n`` the
normal gravity ``g cos(beta)``. Nothing is linearised: the body's points turn by ``theta`` exactly, the springs'
arms are ``(B/2) cos(theta)``, and the liquid's position follows the effective gravity *in the tank*, which the
roll tilts further (the feedback of the body roll into the liquid shift).

Equilibrium (one equation in ``theta`` once the forces are eliminated)::

    dF(theta)  = -sum_i tau_i(theta) / (B cos theta)         half the suspension-force difference, right - left
    tau_i      = m_i (-y_i g_z - z_i g_y)                    moment about P of sprung mass i at (y_i, z_i) in the
                                                             body frame, (g_y, -g_z) the effective gravity there:
    g_y        = -(a cos theta + g_n sin theta),   g_z = g_n cos theta - a sin theta
    M_u        = a (m_b h_rc + 2 m_w h_w)                    moment of the roll-centre and unsprung forces
    r(theta)   = B sin theta + 2 dF (1/k_s + 1/k_t) - 2 M_u / (B k_t) = 0     (compatibility of the deflections)
    F_zR, F_zL = (m_w + m_b / 2) g_n +- (dF - M_u / B)       tyre loads

A threshold is where the unloaded tyre's load reaches zero (a wheel lifts: the unilateral tyre), found by
Brent's method on the load with ``theta`` solved inside by Brent's method at every trial.

Liquid models (:data:`LIQUID_MODELS`), each a set of sprung point masses in the body frame:

* ``rigid``: the frozen liquid, ``m`` at ``(0, h_c)``.
* ``exact``: the free surface normal to the effective gravity in the tank (tilt ``alpha = atan2(g_y, g_z)``):
  ``m`` at :meth:`sloshride.tank.Tank.tilted_liquid_centroid`.
* ``equivalent``: the linear spring-mass model's static deflection, ``m0`` at ``(0, h0)`` and ``m1`` at
  ``(y1, h1)`` with ``k1 y1 = m1 g_y``.
* ``pendulum``: a nonlinear equivalent, a pendulum of length ``L = g / omega1^2`` (small-amplitude frequency
  the source's first mode) hung at the metacentre ``z_p = h_c + d`` (the tank axis for a circular section),
  ``d = dy_c/dalpha`` at 0, with mass ``m_p = m d / L``; the rest ``m - m_p`` at ``z_p``. It hangs along the
  effective gravity, so its static moment is that of the exact shift at every angle (a circular section).

Heights in the results are above P (``+ e`` = ``vehicle.tank_height`` for the tank's points).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from .. import GRAVITY
from ..tank import Tank
from .halfcar import LiquidParameters, VehicleParameters

#: Liquid models of the quasi-static thresholds, in the order of the results' ``liquid_model`` axis.
LIQUID_MODELS = ("rigid", "exact", "equivalent", "pendulum")
#: Roll-plane kinematics of :func:`equilibrium`.
KINEMATICS = ("small_angle", "large_angle")
#: Largest body roll searched for the equilibrium, rad (beyond it the body is taken as unstable).
MAX_ROLL = np.pi / 3
#: Step of the search for the stable equilibrium from the upright, rad (2 deg).
ROLL_STEP = np.radians(2.0)
#: Absolute tolerance of every root (roll angle in rad; accelerations in m/s^2; tilt in rad).
ROOT_XTOL = 1e-12
#: Largest steady lateral acceleration searched for a threshold, g.
MAX_LATERAL = 2.0
#: Step of the central difference for the metacentric distance d = dy_c/dalpha at 0, rad.
METACENTRE_STEP = 1e-5


@dataclass(frozen=True)
class Liquid:
    """The liquid load of one liquid model: a function of the effective gravity in the tank frame.

    ``points(g_y, g_z)`` returns the masses (kg) and their lateral and vertical positions (m) in the tank frame
    (origin O, the tank's bottom centre) for the effective gravity ``(g_y, -g_z)`` per unit mass in that frame.
    """

    model: str
    mass: float
    points: Callable[[float, float], tuple[tuple[float, float, float], ...]]


def liquid_model(model: str, tank: Tank, fill: float, liquid: LiquidParameters | None = None) -> Liquid:
    """The :class:`Liquid` of `model` (:data:`LIQUID_MODELS`) for `tank` at `fill`.

    `liquid` carries the equivalent model's parameters (``equivalent``, ``pendulum``: its ``k1 / m1`` is the
    first mode's ``omega1^2``); ``rigid`` and ``exact`` need only the tank.
    """
    if model not in LIQUID_MODELS:
        raise ValueError(f"liquid_model={model!r} is not known; allowed: {', '.join(LIQUID_MODELS)}")
    m, hc = float(tank.liquid_mass(fill)), float(tank.centroid_height(fill))
    if model == "rigid":
        return Liquid(model, m, lambda gy, gz: ((m, 0.0, hc),))
    if model == "exact":
        def exact(gy: float, gz: float) -> tuple[tuple[float, float, float], ...]:
            y, z = tank.tilted_liquid_centroid(fill, np.arctan2(gy, gz))
            return ((m, float(y), float(z)),)
        return Liquid(model, m, exact)
    if liquid is None:
        raise ValueError(f"liquid_model={model!r} needs the equivalent model's parameters (liquid=...)")
    lq = liquid
    if model == "equivalent":
        k1 = lq.stiffness
        return Liquid(model, m, lambda gy, gz: ((lq.fixed_mass, 0.0, lq.fixed_height),
                                                (lq.sloshing_mass, lq.sloshing_mass * gy / k1 if k1 > 0 else 0.0,
                                                 lq.sloshing_height)))
    m_p, length, pivot = pendulum_parameters(tank, fill, lq)

    def pendulum(gy: float, gz: float) -> tuple[tuple[float, float, float], ...]:
        norm = np.hypot(gy, gz)
        return ((m - m_p, 0.0, pivot), (m_p, length * gy / norm, pivot - length * gz / norm))
    return Liquid(model, m, pendulum)


def pendulum_parameters(tank: Tank, fill: float, liquid: LiquidParameters) -> tuple[float, float, float]:
    """Mass ``m_p`` (kg), length ``L = g / omega1^2`` (m) and pivot height ``z_p`` (m above O) of the pendulum.

    ``omega1^2 = k1 / m1`` of `liquid`; ``d = dy_c/dalpha`` at 0 by a central difference of
    :meth:`~sloshride.tank.Tank.tilted_liquid_centroid` (relative error ``METACENTRE_STEP^2 / 6``);
    ``z_p = h_c + d``, ``m_p = m d / L``. A ``ValueError`` if there is no sloshing mode or ``m_p > m``.
    """
    if liquid.sloshing_mass <= 0 or liquid.stiffness <= 0:
        raise ValueError(f"pendulum liquid model: no sloshing mode at {liquid.describe()} (m1 = 0)")
    length = GRAVITY * liquid.sloshing_mass / liquid.stiffness
    step = METACENTRE_STEP
    d = float(tank.tilted_liquid_centroid(fill, step)[0] - tank.tilted_liquid_centroid(fill, -step)[0]) / (2 * step)
    m = float(tank.liquid_mass(fill))
    m_p = m * d / length
    if m_p > m:
        raise ValueError(f"pendulum liquid model: m_p = m d / L = {m_p:.4g} kg exceeds the liquid mass {m:.4g} kg "
                         f"at {liquid.describe()} (omega1^2 d / g > 1)")
    return m_p, length, float(tank.centroid_height(fill)) + d


@dataclass(frozen=True)
class Equilibrium:
    """A static equilibrium: roll angle (rad), tyre loads (N, left and right), liquid tilt in the tank (rad)."""

    roll_angle: float
    tyre_load_left: float
    tyre_load_right: float
    liquid_tilt: float


def equilibrium(vehicle: VehicleParameters, liquid: Liquid, *, lateral: float, normal: float = GRAVITY,
                kinematics: str = "small_angle") -> Equilibrium:
    """The static equilibrium under the effective gravity ``(-lateral, -normal)`` (m/s^2) of the vehicle frame.

    Solves ``r(theta) = 0`` of the module docstring (:func:`_stable_root`: the branch nearest the upright).
    `kinematics` (:data:`KINEMATICS`): ``small_angle``, the half-car's roll-plane kinematics to first order in
    ``theta`` (``sin theta -> theta``, ``cos theta -> 1``: the dynamic model's, so that its slow ramp is this
    static answer) with the liquid exact in the tilt of the effective gravity; ``large_angle``, every rotation
    exact (a sensitivity: the half-car's vertical springs and wheels are a small-angle idealisation). The
    frame's mass comes from `vehicle` (``frame_plus_liquid`` or ``total``, as the half-car).
    """
    if kinematics not in KINEMATICS:
        raise ValueError(f"kinematics={kinematics!r} is not known; allowed: {', '.join(KINEMATICS)}")
    exact_rotation = kinematics == "large_angle"
    m_frame = _frame_mass(vehicle, liquid.mass)
    m_b = m_frame + liquid.mass
    half, e = vehicle.track_width / 2, vehicle.tank_height
    compliance = 1.0 / vehicle.suspension_stiffness + 1.0 / vehicle.tyre_stiffness
    moment_u = lateral * (m_b * vehicle.roll_centre_height + 2 * vehicle.unsprung_mass * vehicle.unsprung_mass_height)

    def split(theta: float) -> tuple[float, float]:
        c, s = (np.cos(theta), np.sin(theta)) if exact_rotation else (1.0, theta)
        gy, gz = -(lateral * c + normal * s), normal * c - lateral * s
        tau = -m_frame * vehicle.frame_cog_height * gy
        for mass, y, z in liquid.points(gy, gz):
            tau += mass * (-y * gz - (z + e) * gy)
        return -tau / (2 * half * c), float(np.arctan2(gy, gz))

    def residual(theta: float) -> float:
        arm = np.sin(theta) if exact_rotation else theta
        return 2 * half * arm + 2 * split(theta)[0] * compliance - moment_u / (half * vehicle.tyre_stiffness)

    theta = _stable_root(residual, f"lateral {lateral:.4g} m/s^2, normal {normal:.4g} m/s^2 "
                                   f"({liquid.model} liquid)")
    d_force, tilt = split(theta)
    base = (vehicle.unsprung_mass + m_b / 2) * normal
    shift = d_force - moment_u / (2 * half)
    return Equilibrium(theta, base - shift, base + shift, tilt)


def _stable_root(residual: Callable[[float], float], where: str) -> float:
    """The equilibrium nearest the upright: the first sign change of `residual` stepping from 0 in steps of
    :data:`ROLL_STEP` towards the side it points to (the stable branch), refined by Brent's method."""
    r0 = residual(0.0)
    if r0 == 0:
        return 0.0
    direction = -np.sign(r0)
    a = 0.0
    while abs(a) < MAX_ROLL:
        b = a + direction * ROLL_STEP
        if np.sign(residual(b)) != np.sign(r0):
            return brentq(residual, min(a, b), max(a, b), xtol=ROOT_XTOL)
        a = b
    raise ValueError(f"no static equilibrium within |roll| <= {np.degrees(MAX_ROLL):.0f} deg at {where}: the body "
                     "is statically unstable in roll")


def _frame_mass(vehicle: VehicleParameters, liquid_mass: float) -> float:
    if vehicle.sprung_mass_mode == "frame_plus_liquid":
        return vehicle.sprung_mass
    rest = vehicle.sprung_mass - liquid_mass
    if rest < 0:
        raise ValueError(f"vehicle.sprung_mass={vehicle.sprung_mass!r} kg with sprung_mass_mode='total' is less "
                         f"than the liquid mass {liquid_mass:.4g} kg")
    return rest


#: Step of the search for a bracket of the unloading root (in g, or rad for the tilt table).
BRACKET_STEP = 0.1


def _unloading(load: Callable[[float], float], lo: float, hi: float, what: str) -> float:
    """Root of the unloaded tyre's `load` between `lo` and `hi`: steps of :data:`BRACKET_STEP` from `lo` until
    the load is <= 0, then Brent's method in the last step. A ``ValueError`` if the body becomes statically
    unstable first (no equilibrium, :func:`equilibrium`) or nothing lifts up to `hi`."""
    a = lo
    while a < hi:
        b = min(a + BRACKET_STEP, hi)
        if load(b) <= 0:
            return brentq(load, a, b, xtol=ROOT_XTOL)
        a = b
    raise ValueError(f"no wheel lifts up to {what} = {hi:.4g}")


def static_rollover_threshold(vehicle: VehicleParameters, liquid: Liquid, *, g: float = GRAVITY,
                              kinematics: str = "small_angle") -> float:
    """Steady lateral acceleration (in g) at which the inner (right) wheel unloads on level ground."""
    return _unloading(lambda a: equilibrium(vehicle, liquid, lateral=a * g, normal=g,
                                            kinematics=kinematics).tyre_load_right,
                      0.0, MAX_LATERAL, "lateral acceleration (g)")


def tilt_table_angle(vehicle: VehicleParameters, liquid: Liquid, *, g: float = GRAVITY) -> float:
    """Platform angle (deg) at which the upper (right) wheel unloads: ISO 16333 / ISO 16231-2 tilt table.

    The platform tilts the effective gravity of the vehicle frame to ``(-g sin beta, -g cos beta)``.
    """
    def load(beta: float) -> float:
        return equilibrium(vehicle, liquid, lateral=g * np.sin(beta), normal=g * np.cos(beta)).tyre_load_right
    return float(np.degrees(_unloading(load, 0.0, np.pi / 2, "platform angle (rad)")))


def slope_limit(vehicle: VehicleParameters, liquid: Liquid, slope: float, *, g: float = GRAVITY) -> float:
    """Steady lateral acceleration (in g) towards the downhill side at which the uphill wheel unloads.

    On a cross-slope `slope` (deg, the right side up) the vehicle frame's effective gravity is
    ``(-(a + g sin beta), -g cos beta)``; negative where the slope alone exceeds the tilt-table angle (then
    the vehicle needs an uphill acceleration of that size to keep both wheels down).
    """
    beta = np.radians(slope)
    s, c = np.sin(beta), np.cos(beta)
    return _unloading(lambda a: equilibrium(vehicle, liquid, lateral=(a + s) * g, normal=c * g).tyre_load_right,
                      -s, MAX_LATERAL, "lateral acceleration (g)")


def rigid_threshold(vehicle: VehicleParameters, liquid_mass: float, liquid_height: float) -> float:
    """``T / (2 h_cg)`` (in g): the threshold of the vehicle made rigid (closed form for the tests' check).

    ``h_cg`` is the centre of mass above the ground of the frame, the unsprung masses and the liquid
    (`liquid_height` above O), with P at ``roll_centre_height``.
    """
    m_frame = _frame_mass(vehicle, liquid_mass)
    p = vehicle.roll_centre_height
    masses = np.array([m_frame, liquid_mass, 2 * vehicle.unsprung_mass])
    heights = np.array([p + vehicle.frame_cog_height, p + vehicle.tank_height + liquid_height,
                        vehicle.unsprung_mass_height])
    return vehicle.track_width / (2 * float(masses @ heights / masses.sum()))

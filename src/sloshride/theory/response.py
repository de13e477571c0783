"""Forced linear sloshing response of the horizontal circular tank by modal superposition.

The tank translates laterally with a prescribed acceleration ``a(t)``. In the
tank frame the relative potential is expanded in the antisymmetric modes of
:mod:`sloshride.theory.modes`; with the coordinates ``y_n`` of the spring-mass
analogue (shared conventions) each mode obeys

    y_n'' + 2 zeta_n omega_n y_n' + omega_n^2 y_n = -a(t),

and the free-surface elevation is ``eta = sum_n lambda_n P_n y_n f_n(y)``
(``f_n`` the mass-normalised surface trace, ``P_n`` its first moment / R^2).
From the liquid's momentum and angular momentum (gravity and the inertial
body force ``-a`` included) the force of the liquid on the tank and its
moment about O (positive when it tips the tank toward ``+y``) are

    F = -m a - sum_n m_n y_n'',
    M = sum_n m_n (g y_n - a_n y_n'') - a (m z_G + rho L S),

where ``a_n = R Q_n / (lambda_n P_n)`` is the arm from the modal angular
momentum ``Q_n`` (a volume integral of the finite-element mode, equal to
``R - g/omega_n^2`` in exact arithmetic), ``z_G`` the liquid's centroid height
and ``S`` the static correction below. The theory gives ``M = R F`` for
inviscid motion; the damping terms correspond to dampers acting at ``h_n``.

Static correction (mode-acceleration method, on by default): the modes not
computed respond quasi-statically, adding ``-(a/g) r(y)`` to the elevation,
with ``r = y - R sum_n P_n f_n`` the part of the lateral coordinate the
computed modes do not represent, and ``S = int y r dy`` to the moment; without
it those modes move with the tank.

Time discretisation is exact for an acceleration that is piecewise linear
between the samples (first-order hold): each oscillator, augmented with the
input and its slope, is advanced by a matrix exponential.
"""

from __future__ import annotations

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike
from scipy.linalg import expm

from sloshride.tank import Tank
from sloshride.theory.modes import WATER_VISCOSITY, SloshModes, stokes_damping_ratio


def _augmented(omega: float, zeta: float) -> np.ndarray:
    """State matrix of (y, y', a, a') with y'' = -omega^2 y - 2 zeta omega y' - a and a'' = 0."""
    return np.array([[0.0, 1.0, 0.0, 0.0],
                     [-omega**2, -2 * zeta * omega, -1.0, 0.0],
                     [0.0, 0.0, 0.0, 1.0],
                     [0.0, 0.0, 0.0, 0.0]])


def _propagate(omega: np.ndarray, zeta: np.ndarray, a: np.ndarray, dt: float) -> np.ndarray:
    """(y_n, y_n') of each oscillator at every sample ``k dt`` (shape (time, mode, 2)), from rest, under the
    acceleration `a` held piecewise linear: each step is the exact matrix exponential of :func:`_augmented`."""
    slope = np.diff(a) / dt
    steps = np.array([expm(_augmented(w, z) * dt)[:2] for w, z in zip(omega, zeta)])  # (mode, 2, 4)
    state = np.zeros((a.size, omega.size, 2))
    for k in range(a.size - 1):
        drive = np.array([a[k], slope[k]])
        state[k + 1] = (np.einsum("nij,nj->ni", steps[:, :, :2], state[k])
                        + np.einsum("nij,j->ni", steps[:, :, 2:], drive))
    return state


def _at_times(omega: np.ndarray, zeta: np.ndarray, a: np.ndarray, dt: float, state: np.ndarray,
              times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(y_n at `times` (time, mode), a at `times`): each propagated exactly from the sample before it."""
    slope = np.diff(a) / dt
    y_t, a_t = np.zeros((times.size, omega.size)), np.zeros(times.size)
    for i, t in enumerate(times):
        k = min(int(t // dt), a.size - 2)
        delta = t - k * dt
        a_t[i] = a[k] + slope[k] * delta
        y_t[i] = [expm(_augmented(w, z) * delta)[0] @ np.array([*state[k, n], a[k], slope[k]])
                  for n, (w, z) in enumerate(zip(omega, zeta))]
    return y_t, a_t


def modal_states(omega: ArrayLike, zeta: ArrayLike, acceleration: ArrayLike, dt: float,
                 times: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Modal coordinates of ``y_n'' + 2 zeta_n omega_n y_n' + omega_n^2 y_n = -a(t)`` from rest at `times` (s),
    shape (time, mode), and ``a`` there, for `acceleration` sampled every `dt` s and held piecewise linear (exact
    matrix-exponential steps, as :func:`forced_response`)."""
    omega, zeta = np.asarray(omega, dtype=float), np.asarray(zeta, dtype=float)
    a, times = np.asarray(acceleration, dtype=float), np.atleast_1d(np.asarray(times, dtype=float))
    if a.ndim != 1 or a.size < 2 or np.any(~np.isfinite(a)):
        raise ValueError(f"acceleration must be a finite 1-D array of at least 2 samples, got shape {a.shape}")
    if np.any(times < 0) or np.any(times > dt * (a.size - 1) * (1 + 1e-12)):
        raise ValueError(f"times must lie in [0, {dt * (a.size - 1)!r}] s, got {times!r}")
    return _at_times(omega, zeta, a, dt, _propagate(omega, zeta, a, dt), times)


def _damping(modes: SloshModes, damping_ratio: float | ArrayLike | None, viscosity: float) -> np.ndarray:
    if damping_ratio is None:
        return stokes_damping_ratio(modes, viscosity=viscosity)
    zeta = np.broadcast_to(np.asarray(damping_ratio, dtype=float), (modes.n_modes,)).copy()
    if np.any(~np.isfinite(zeta)) or np.any(zeta < 0):
        raise ValueError(f"damping_ratio must be finite and >= 0 (a scalar or one per mode), got {damping_ratio!r}")
    return zeta


def forced_response(modes: SloshModes, tank: Tank, acceleration: ArrayLike, dt: float, *,
                    damping_ratio: float | ArrayLike | None = None, viscosity: float = WATER_VISCOSITY,
                    snapshot_times: ArrayLike = (), n_surface: int = 41,
                    static_correction: bool = True) -> xr.Dataset:
    """Linear response to a lateral tank acceleration sampled at ``t_k = k dt``.

    Parameters
    ----------
    modes : SloshModes
        Antisymmetric modes (:func:`sloshride.theory.modes.sloshing_modes`) of the tank's radius.
    tank : Tank
        Supplies the liquid mass (density, length); its radius must equal ``modes.radius``.
    acceleration : array_like
        Tank acceleration a(t_k), m/s^2, piecewise linear between samples. The
        liquid is at rest with a flat surface before t = 0 (a nonzero ``a[0]`` is
        a step at t = 0).
    dt : float
        Sample spacing, s.
    damping_ratio : float or array_like, optional
        Modal damping ratios; default the Stokes-layer estimate of
        :func:`sloshride.theory.modes.stokes_damping_ratio` with `viscosity`.
    snapshot_times : array_like
        Times (s, within the record) at which to return the free-surface
        elevation; the state there is propagated exactly from the previous sample.
    n_surface : int
        Number of equally spaced lateral positions across the free surface.
    static_correction : bool
        Add the quasi-static response of the modes not computed (module docstring).

    Returns
    -------
    xarray.Dataset
        ``acceleration``, ``force`` (N, liquid on tank, +y), ``moment`` (N m about O,
        tipping toward +y) over ``time``; ``modal_displacement`` (m) over
        ``(mode, time)``; ``elevation`` (m) over ``(snapshot_time, lateral_position)``;
        ``natural_frequency`` and ``damping_ratio`` over ``mode``.
    """
    if modes.symmetry != "antisymmetric":
        raise ValueError(f"modes.symmetry={modes.symmetry!r}: lateral excitation drives antisymmetric modes only")
    if not np.isclose(tank.radius, modes.radius, rtol=1e-12):
        raise ValueError(f"tank.radius={tank.radius!r} differs from modes.radius={modes.radius!r}")
    a = np.asarray(acceleration, dtype=float)
    if a.ndim != 1 or a.size < 2 or np.any(~np.isfinite(a)):
        raise ValueError(f"acceleration must be a finite 1-D array of at least 2 samples, got shape {a.shape}")
    if not np.isfinite(dt) or dt <= 0:
        raise ValueError(f"dt must be a positive number of seconds, got {dt!r}")
    t_end = dt * (a.size - 1)
    snaps = np.atleast_1d(np.asarray(snapshot_times, dtype=float))
    if np.any(~np.isfinite(snaps)) or np.any(snaps < 0) or np.any(snaps > t_end * (1 + 1e-12)):
        raise ValueError(f"snapshot_times must lie in [0, {t_end!r}] s, got {snaps!r}")
    if not isinstance(n_surface, (int, np.integer)) or n_surface < 2:
        raise ValueError(f"n_surface must be an integer >= 2, got {n_surface!r}")

    omega = modes.natural_frequency
    zeta = _damping(modes, damping_ratio, viscosity)
    state = _propagate(omega, zeta, a, dt)
    y, v = state[..., 0], state[..., 1]
    y_acc = -(omega**2) * y - 2 * zeta * omega * v - a[:, None]

    g, radius = modes.gravity, modes.radius
    liquid = float(tank.liquid_mass(modes.fill))
    masses = modes.sloshing_mass_ratio * liquid
    arms = radius * modes.angular_momentum / (modes.frequency_parameter * modes.lateral_moment)
    b = modes.half_width
    residual_moment = (2 * b**3 / 3 - radius**3 * np.sum(modes.lateral_moment**2)) if static_correction else 0.0
    z_g = float(tank.centroid_height(modes.fill))
    force = -liquid * a - y_acc @ masses
    moment = (g * y - y_acc * arms) @ masses - a * (liquid * z_g + tank.density * tank.length * residual_moment)

    positions = np.linspace(-b, b, n_surface)
    shapes = modes.surface_shape(positions)  # (mode, position)
    y_t, a_t = _at_times(omega, zeta, a, dt, state, snaps)
    elevation = np.zeros((snaps.size, n_surface))
    for i in range(snaps.size):  # row by row: the same sums (to the last bit) as one snapshot at a time
        elevation[i] = (modes.frequency_parameter * modes.lateral_moment * y_t[i]) @ shapes
        if static_correction:
            elevation[i] -= a_t[i] / g * (positions - radius * modes.lateral_moment @ shapes)

    time = dt * np.arange(a.size)
    mode = np.arange(1, modes.n_modes + 1)
    ds = xr.Dataset(
        {
            "acceleration": ("time", a, {"units": "m/s^2", "long_name": "lateral tank acceleration"}),
            "force": ("time", force, {"units": "N", "long_name": "lateral force of the liquid on the tank"}),
            "moment": ("time", moment, {"units": "N m",
                                        "long_name": "moment of the liquid about O (bottom centre), +y tipping"}),
            "modal_displacement": (("mode", "time"), y.T,
                                   {"units": "m", "long_name": "sloshing-mass displacement relative to the tank"}),
            "elevation": (("snapshot_time", "lateral_position"), elevation,
                          {"units": "m", "long_name": "free-surface elevation"}),
            "natural_frequency": ("mode", omega, {"units": "rad/s", "long_name": "natural sloshing frequency"}),
            "damping_ratio": ("mode", zeta, {"units": "1", "long_name": "modal damping ratio"}),
        },
        coords={
            "time": ("time", time, {"units": "s", "long_name": "time"}),
            "mode": ("mode", mode, {"units": "1", "long_name": "antisymmetric mode number"}),
            "snapshot_time": ("snapshot_time", snaps, {"units": "s", "long_name": "snapshot time"}),
            "lateral_position": ("lateral_position", positions, {"units": "m", "long_name": "lateral position y"}),
        },
    )
    ds.attrs = {"fill": modes.fill, "radius_m": radius, "input_hold": "first-order (piecewise-linear acceleration)",
                "static_correction": int(static_correction), "resolution": modes.resolution}
    return ds

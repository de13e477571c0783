"""Forced free-surface response of a tank of any single-chamber section (the validation's linear reference).

The circular tank's response is :func:`sloshride.theory.response.forced_response` (conformal modes). For any
other section without compartment walls the modes are those of :func:`sloshride.theory.section_fem.chamber_modes`
(per unit length and density, ``int_S f_n^2 dy = 1``, ``P_n = int_S y f_n dy``); each obeys the same oscillator

    y_n'' + 2 zeta_n omega_n y_n' + omega_n^2 y_n = -a(t),    omega_n^2 = g kappa_n,

and the free-surface elevation is

    eta(y, t) = sum_n kappa_n P_n y_n f_n(y) - (a / g) (y - y_S - sum_n P_n f_n(y)),

the last term the modes not computed, responding quasi-statically (mode-acceleration method); ``y_S`` is the
free surface's centre (the uniform rise is excluded by volume conservation, ``int_S f_n dy = 0``). Under a
steady acceleration every mode settles at ``y_n = -a / omega_n^2`` and ``eta = -(a/g) (y - y_S)``: the level
normal to the effective gravity, exactly. ``zeta_n`` is the Stokes-layer estimate of each mode
(:meth:`sloshride.theory.section_fem.ChamberModes.damping_ratio`, as for the first mode in
:func:`sloshride.theory.section_fem.first_mode`).
"""

from __future__ import annotations

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike

from sloshride import GRAVITY
from sloshride.tank import Tank
from sloshride.theory import section_fem
from sloshride.theory.modes import WATER_VISCOSITY
from sloshride.theory.response import modal_states


def surface_elevation(tank: Tank, fill: float, acceleration: ArrayLike, dt: float, *, snapshot_times: ArrayLike,
                      n_modes: int, resolution: int = section_fem.DEFAULT_RESOLUTION,
                      viscosity: float = WATER_VISCOSITY, n_surface: int = 41,
                      gravity: float = GRAVITY) -> xr.Dataset:
    """Free-surface elevation (m, above the still level) at `snapshot_times` across the still free surface of
    `tank`'s section at `fill`, under the lateral acceleration `acceleration` sampled every `dt` s (piecewise
    linear; liquid at rest before t = 0), from `n_modes` section modes (module docstring).

    Returns ``elevation`` over ``(snapshot_time, lateral_position)`` and the modes' ``natural_frequency`` and
    ``damping_ratio``. A section with compartment walls raises ``ValueError`` (one free surface per chamber).
    """
    if tank.section.compartments:
        raise ValueError(f"compartments {list(tank.section.compartments)!r}: the free-surface response is for a "
                         "section of one chamber; allowed: none")
    (modes, _), = section_fem.section_modes(tank.section, float(fill), n_modes=n_modes, resolution=resolution)
    omega = np.sqrt(gravity * modes.kappa)
    zeta = modes.damping_ratio(gravity, viscosity)
    a = np.asarray(acceleration, dtype=float)
    snaps = np.atleast_1d(np.asarray(snapshot_times, dtype=float))
    y_t, a_t = modal_states(omega, zeta, a, dt, snaps)
    y_s, trace = modes.surface_position, modes.surface_trace
    positions = np.linspace(y_s[0], y_s[-1], n_surface)
    shapes = np.array([np.interp(positions, y_s, f) for f in trace])  # (mode, position)
    centre = 0.5 * (y_s[0] + y_s[-1])
    residual = positions - centre - modes.lateral_moment @ shapes
    elevation = (modes.kappa * modes.lateral_moment * y_t) @ shapes - np.outer(a_t / gravity, residual)
    mode = np.arange(1, n_modes + 1)
    return xr.Dataset(
        {"elevation": (("snapshot_time", "lateral_position"), elevation,
                       {"units": "m", "long_name": "free-surface elevation above the still level"}),
         "natural_frequency": ("mode", omega, {"units": "rad/s", "long_name": "natural sloshing frequency"}),
         "damping_ratio": ("mode", zeta, {"units": "1", "long_name": "modal damping ratio (Stokes layer)"})},
        coords={"snapshot_time": ("snapshot_time", snaps, {"units": "s", "long_name": "snapshot time"}),
                "lateral_position": ("lateral_position", positions, {"units": "m", "long_name": "lateral position y"}),
                "mode": ("mode", mode, {"units": "1", "long_name": "laterally excited mode number"})},
        attrs={"fill": float(fill), **section_fem.provenance(tank.section, resolution=resolution)})

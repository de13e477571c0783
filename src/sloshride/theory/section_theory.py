"""Linear sloshing theory over fill for a tank of any section: results/theory/modes.nc of a non-circular tank.

The circular tank's dataset is :func:`sloshride.theory.modes.theory_dataset` (conformal finite elements);
:func:`theory_dataset` here holds the same quantities from the section finite elements of
:mod:`sloshride.theory.section_fem`, per chamber, for ``tank.shape`` elliptical, rounded_rectangle or polygon
and for compartments. The modes of all chambers are one list, lowest frequency first; a chamber mirroring
another (:meth:`sloshride.section.Section.mirrored_chambers`) has the same modes, and a lateral acceleration
drives both in phase, so each such mode counts with its multiplicity c (its mass is c times the chamber's):

    omega_n = sqrt(g kappa_n),   m_n / m = c kappa_n P_n^2 / A,   k_n = m_n omega_n^2,
    h_n = M_n / F_n - g / omega_n^2   (above the tank bottom O)

``surface_shape`` is the free-surface elevation f_n over the mode's own chamber (``surface`` = position
across that chamber's free surface, -1 to 1), scaled to max |f_n| = 1 over the surface nodes and signed by
``P_n = int_S y f_n dy > 0`` (:class:`sloshride.theory.section_fem.ChamberModes`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike

from sloshride import GRAVITY
from sloshride.results import FILL_ATTRS
from sloshride.tank import Tank
from sloshride.theory import modes, section_fem
from sloshride.theory.modes import WATER_VISCOSITY, check_fills

#: Variables over (fill, mode): name -> (units, long_name).
MODE_VARIABLES = {
    "natural_frequency": ("rad/s", "natural frequency"),
    "sloshing_mass_ratio": ("1", "sloshing mass / liquid mass"),
    "sloshing_mass": ("kg", "sloshing mass"),
    "stiffness": ("N/m", "spring stiffness m_n omega_n^2"),
    "spring_height": ("m", "spring (sloshing mass) height above the tank bottom"),
}


def _section_modes(tank: Tank, fill: float, *, n_modes: int, resolution: int, gravity: float,
                   viscosity: float) -> list[tuple]:
    """(kappa, sloshing area, spring height, Stokes damping ratio, surface position, surface trace) of the
    `n_modes` lowest laterally excited modes over all chambers (mirror chambers counted by multiplicity), lowest
    first."""
    rows = []
    for chamber, count in section_fem.section_modes(tank.section, fill, n_modes=n_modes, resolution=resolution):
        zeta = chamber.damping_ratio(gravity, viscosity)
        rows += [(chamber.kappa[n], count * chamber.sloshing_mass[n], chamber.spring_height[n], zeta[n],
                  chamber.surface_position, chamber.surface_trace[n]) for n in range(n_modes)]
    return sorted(rows, key=lambda row: row[0])[:n_modes]


def _shape_on(xi: np.ndarray, y: np.ndarray, f: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(positions, shape) of the trace ``f(y)`` on ``xi`` in [-1, 1] across its surface, scaled to max |f| = 1."""
    at = y[0] + (xi + 1) / 2 * (y[-1] - y[0])
    return at, np.interp(at, y, f) / np.max(np.abs(f))


def theory_dataset(fills: Sequence[float] | ArrayLike, tank: Tank, *, n_modes: int, gravity: float = GRAVITY,
                   resolution: int = section_fem.DEFAULT_RESOLUTION, viscosity: float = WATER_VISCOSITY,
                   n_surface: int = 41) -> xr.Dataset:
    """Linear sloshing theory of `tank`'s section over `fills` (module docstring).

    Dims ``(fill, mode)``: :data:`MODE_VARIABLES`; over ``fill``: ``liquid_mass``, ``damping_ratio_estimate``
    (Stokes layer, first mode, :func:`sloshride.theory.section_fem.first_mode`); ``surface_shape`` and
    ``surface_position`` (m) over ``(fill, mode, surface)``.
    """
    f = check_fills(fills)
    xi = np.linspace(-1.0, 1.0, n_surface)
    values = {name: np.zeros((f.size, n_modes)) for name in MODE_VARIABLES}
    shapes, positions = np.zeros((2, f.size, n_modes, n_surface))
    damping = np.zeros(f.size)
    for i, fill in enumerate(f):
        area = tank.section.liquid_area(float(fill))
        rows = _section_modes(tank, float(fill), n_modes=n_modes, resolution=resolution, gravity=gravity,
                              viscosity=viscosity)
        damping[i] = rows[0][3]  # the first mode's, as section_fem.first_mode
        for n, (kappa, m_area, height, _, y, trace) in enumerate(rows):
            omega = np.sqrt(gravity * kappa)
            mass = tank.density * tank.length * m_area
            row = {"natural_frequency": omega, "sloshing_mass_ratio": m_area / area, "sloshing_mass": mass,
                   "stiffness": mass * omega**2, "spring_height": height}
            for name in MODE_VARIABLES:
                values[name][i, n] = row[name]
            positions[i, n], shapes[i, n] = _shape_on(xi, y, trace)
    ds = xr.Dataset(
        {name: (("fill", "mode"), values[name], {"units": u, "long_name": long})
         for name, (u, long) in MODE_VARIABLES.items()},
        coords={"fill": ("fill", f, FILL_ATTRS), "mode": ("mode", np.arange(1, n_modes + 1)),
                "surface": ("surface", xi, {"units": "1", "long_name": "position across the mode's chamber "
                                                                       "free surface / its half-width"})})
    ds = ds.assign(
        liquid_mass=("fill", tank.liquid_mass(f), {"units": "kg", "long_name": "liquid mass"}),
        damping_ratio_estimate=("fill", damping, {"units": "1", "long_name": "laminar Stokes-layer damping "
                                                                             "ratio, mode 1"}),
        surface_shape=(("fill", "mode", "surface"), shapes,
                       {"units": "1", "long_name": "free-surface elevation shape (max |shape| = 1)"}),
        surface_position=(("fill", "mode", "surface"), positions,
                          {"units": "m", "long_name": "lateral position on the mode's free surface"}))
    ds.attrs = {**section_fem.provenance(tank.section, resolution=resolution),
                "length_m": tank.length, "density_kg_m3": tank.density, "gravity_m_s2": float(gravity),
                "kinematic_viscosity_m2_s": float(viscosity), "references": "docs/model/sections.md"}
    return ds


def tank_theory_dataset(fills: Sequence[float] | ArrayLike, tank: Tank, *, n_modes: int, resolution: int,
                        section_resolution: int, viscosity: float = WATER_VISCOSITY) -> xr.Dataset:
    """results/theory/modes.nc of `tank`: the conformal finite elements of
    :func:`sloshride.theory.modes.theory_dataset` (refinement `resolution`) for the circular tank, the section
    finite elements of :func:`theory_dataset` (`section_resolution` elements per height) for any other."""
    if tank.circular:
        return modes.theory_dataset(fills, tank, n_modes=n_modes, resolution=resolution, viscosity=viscosity)
    return theory_dataset(fills, tank, n_modes=n_modes, resolution=section_resolution, viscosity=viscosity)

"""Linear potential-flow sloshing theory of the partly filled horizontal circular tank.

The tank is long, so the flow is two-dimensional in the cross-section
(coordinates of the shared conventions: ``y`` lateral, ``z`` up, origin O at
the bottom of the tank). For fill fraction ``F`` (liquid depth / diameter) the
linear sloshing modes solve

    lap(phi) = 0 in the liquid,  d(phi)/dn = 0 on the wetted wall,
    d(phi)/dz = (lambda / R) phi on the free surface z = 2 R F,

with ``lambda = omega^2 R / g`` (McIver 1989, J. Fluid Mech. 201; Faltinsen and
Timokha, *Sloshing*, 2009). :mod:`sloshride.theory.fem` solves this by finite
elements in conformal coordinates; derivations, the convergence table and
the comparison with the paper are in ``docs/model/theory.md``.

Lateral excitation drives only the antisymmetric modes. Each is represented
by the spring-mass analogue of the shared conventions (paper Fig. 5):

    m_n / m = lambda_n P_n^2 / A,   k_n = m_n omega_n^2,   h_n = R - g / omega_n^2,

with ``P_n`` the first moment of the mass-normalised surface trace and ``A``
the segment area, and a fixed (impulsive) mass ``m0`` at ``h0 = R``, computed
independently from the frozen-free-surface problem (so that
``m0 + sum(m_n) = m`` can be tested). Equivalently mode ``n`` is a pendulum of
length ``g / omega_n^2`` hinged at the tank centre.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike

from sloshride import GRAVITY, config
from sloshride import tank as tank_geometry
from sloshride.results import FILL_ATTRS
from sloshride.slosh.equivalent import PARAMETERS
from sloshride.tank import Tank
from sloshride.theory import section_fem
from sloshride.theory.fem import (
    DEFAULT_RESOLUTION,
    SYMMETRIES,
    TRUNCATION,
    SloshModes,
    impulsive_mass_ratio,
    solve_modes,
)

__all__ = [
    "DEFAULT_N_MODES",
    "DEFAULT_RESOLUTION",
    "WATER_VISCOSITY",
    "SloshModes",
    "first_mode_parameters",
    "fixed_mass_ratio",
    "pressure_spring_height",
    "sloshing_modes",
    "spring_mass_parameters",
    "stokes_damping_ratio",
    "theory_dataset",
]

#: Kinematic viscosity of water near 20 degC, m^2/s.
WATER_VISCOSITY = 1.0e-6
#: Default number of sloshing modes per symmetry: the config schema's ``theory.n_modes``.
DEFAULT_N_MODES = config.defaults("theory")["n_modes"]

#: Measured accuracy at DEFAULT_RESOLUTION (docs/model/theory.md, convergence table).
ACCURACY = ("max relative error at resolution 8 over fills 0.05-0.98 (reference: resolution 32): "
            "lambda_1 2.3e-7, lambda_2 6.4e-6, lambda_4 1.4e-4, symmetric lambda_1 1.6e-6, m_1/m 5.0e-7, "
            "fixed mass ratio 1.9e-6 (fill <= 0.7; 1.6e-5 at 0.9, 3.5e-4 at 0.98), "
            "Stokes wall integral 1.7e-6")


def _scalar_fill(fill: float) -> float:
    f = tank_geometry.check_fill(fill, closed=False)
    if f.ndim != 0:
        raise ValueError(f"fill must be a scalar here, got an array of shape {f.shape}; "
                         "use theory_dataset for several fills")
    return float(f)


def _positive(name: str, value: float) -> float:
    if not np.isfinite(value) or value <= 0:
        raise ValueError(f"{name} must be a positive number, got {value!r}")
    return float(value)


def sloshing_modes(fill: float, radius: float, *, n_modes: int = DEFAULT_N_MODES, symmetry: str = "antisymmetric",
                   gravity: float = GRAVITY, resolution: int = DEFAULT_RESOLUTION) -> SloshModes:
    """First `n_modes` linear sloshing modes of one symmetry class at one fill.

    Parameters
    ----------
    fill : float
        Liquid depth / diameter, in (0, 1).
    radius : float
        Tank radius R, m.
    n_modes : int
        Number of modes, lowest first.
    symmetry : {"antisymmetric", "symmetric"}
        Antisymmetric modes (odd free-surface shape) are the laterally excited ones.
    gravity : float
        g, m/s^2.
    resolution : int
        Elements per unit length of the conformal strip; the error of
        ``lambda`` falls like ``resolution**-4`` (``docs/model/theory.md``).

    Returns
    -------
    SloshModes
        ``frequency_parameter`` lambda_n = omega_n^2 R / g, ``natural_frequency``
        (rad/s), ``sloshing_mass_ratio``, ``surface_shape(y)`` and the modal
        integrals used by :mod:`sloshride.theory.response`.

    Examples
    --------
    >>> modes = sloshing_modes(0.5, 1.0, n_modes=1)
    >>> round(float(modes.frequency_parameter[0]), 4)
    1.3557
    """
    return solve_modes(_scalar_fill(fill), n_modes=n_modes, symmetry=symmetry, resolution=resolution,
                       radius=_positive("radius", radius), gravity=_positive("gravity", gravity))


def fixed_mass_ratio(fill: float, *, resolution: int = DEFAULT_RESOLUTION) -> float:
    """Fixed (impulsive) mass m0 / m_liquid from the frozen-free-surface problem.

    ``m0 = rho L int |grad Phi|^2 dA`` for the potential ``Phi`` of the liquid at
    the instant a lateral motion of unit velocity starts: ``Phi = 0`` on the free
    surface, ``dPhi/dn = n_y`` on the wall (see
    :func:`sloshride.theory.fem.impulsive_mass_ratio`). It equals
    ``1 - sum_n m_n / m`` over all antisymmetric modes. Independent of R and g.
    """
    return impulsive_mass_ratio(_scalar_fill(fill), resolution=resolution)


def stokes_damping_ratio(modes: SloshModes, *, viscosity: float = WATER_VISCOSITY) -> np.ndarray:
    """Laminar boundary-layer damping ratio of each mode (derived here, not a cited formula).

    An oscillating slip velocity ``U_t(s) cos(omega t)`` along the wetted wall
    carries a Stokes layer of thickness ``sqrt(2 nu / omega)`` dissipating, on
    time average, ``(rho / 2) sqrt(nu omega / 2) U_t^2`` per unit wall area. The
    modal energy is ``(rho / 2) int |grad phi|^2 dA = (rho / 2) lambda int f^2 dy / R``
    (the Dirichlet-to-Neumann identity), and ``zeta = D / (2 omega E)`` gives

        zeta_n = sqrt(nu / (2 omega_n)) * R int (d phi_n / ds)^2 ds / (2 R lambda_n),

    with the tangential wall velocity of the inviscid mode. Dissipation in the
    interior, at the free surface and at the contact lines is neglected; the
    estimate needs the layer to be thin compared with the depth.

    Parameters
    ----------
    modes : SloshModes
    viscosity : float
        Kinematic viscosity nu, m^2/s (default water).
    """
    nu = _positive("viscosity", viscosity)
    return (np.sqrt(nu / (2 * modes.natural_frequency)) * modes.wall_dissipation
            / (2 * modes.radius * modes.frequency_parameter))


def pressure_spring_height(modes: SloshModes) -> np.ndarray:
    """Spring heights h_n (m) computed from the wall pressure of each free mode.

    In free oscillation of mode n the dynamic wall pressure ``-rho d(phi)/dt``
    gives a lateral force F and a moment M about O (integrated over the wetted
    wall with the normal of the conformal map, not assumed radial). The
    analogue gives ``F = k_n y_n`` and ``M = h_n k_n y_n + m_n g y_n``, hence
    ``h_n = M / F - g / omega_n^2``. It checks ``h_n = R - g / omega_n^2``
    (pressure through the centre, ``M = R F``).
    """
    if modes.symmetry != "antisymmetric":
        raise ValueError(f"modes.symmetry={modes.symmetry!r}: spring heights need antisymmetric modes")
    arm = modes.radius * modes.wall_moment / modes.wall_force
    return arm - modes.gravity / modes.natural_frequency**2


def spring_mass_parameters(modes: SloshModes, tank: Tank) -> xr.Dataset:
    """Spring-mass analogue of each antisymmetric mode (shared conventions, paper Fig. 5).

    ``m_n = (m_n/m) m``, ``k_n = m_n omega_n^2``, ``h_n = R - g/omega_n^2``
    (from ``M = R F``, see :func:`pressure_spring_height`), pendulum length
    ``l_n = g/omega_n^2`` hinged at the tank centre (bob at ``R - l_n = h_n``).
    """
    if modes.symmetry != "antisymmetric":
        raise ValueError(f"modes.symmetry={modes.symmetry!r}: the analogue needs antisymmetric modes")
    if not np.isclose(tank.radius, modes.radius, rtol=1e-12):
        raise ValueError(f"tank.radius={tank.radius!r} differs from modes.radius={modes.radius!r}")
    omega = modes.natural_frequency
    mass = modes.sloshing_mass_ratio * float(tank.liquid_mass(modes.fill))
    length = modes.gravity / omega**2
    mode = np.arange(1, modes.n_modes + 1)
    variables = {
        "frequency_parameter": (modes.frequency_parameter, "1", "frequency parameter omega^2 R / g"),
        "natural_frequency": (omega, "rad/s", "natural sloshing frequency"),
        "sloshing_mass_ratio": (modes.sloshing_mass_ratio, "1", "sloshing mass / liquid mass"),
        "sloshing_mass": (mass, "kg", "sloshing (modal) mass"),
        "stiffness": (mass * omega**2, "N/m", "spring stiffness k_n = m_n omega_n^2"),
        "spring_height": (modes.radius - length, "m", "spring (sloshing mass) height above the tank bottom"),
        "pendulum_length": (length, "m", "equivalent pendulum length g / omega^2, hinged at the tank centre"),
    }
    return xr.Dataset(
        {name: ("mode", value, {"units": units, "long_name": long})
         for name, (value, units, long) in variables.items()},
        coords={"mode": ("mode", mode, {"units": "1", "long_name": "antisymmetric mode number"})},
    )


def check_fills(fills: ArrayLike) -> np.ndarray:
    """`fills` as a non-empty 1-D array strictly inside (0, 1); ``ValueError`` naming ``fills`` otherwise."""
    f = tank_geometry.check_fill(fills, closed=False, name="fills")
    if f.ndim != 1 or f.size == 0:
        raise ValueError(f"fills must be a non-empty 1-D sequence, got shape {f.shape}")
    return f


def theory_dataset(fills: Sequence[float] | ArrayLike, tank: Tank, *, n_modes: int = DEFAULT_N_MODES,
                   gravity: float = GRAVITY, resolution: int = DEFAULT_RESOLUTION,
                   viscosity: float = WATER_VISCOSITY, n_surface: int = 41) -> xr.Dataset:
    """Linear sloshing theory over a list of fills, as an ``xarray.Dataset``.

    Dims ``(fill, mode)``: ``frequency_parameter``, ``natural_frequency``,
    ``sloshing_mass_ratio``, ``sloshing_mass``, ``stiffness``, ``spring_height``,
    ``pendulum_length`` (antisymmetric modes) and ``symmetric_frequency_parameter``,
    ``symmetric_natural_frequency``. Over ``fill``: ``liquid_mass``,
    ``fixed_mass_ratio`` (impulsive, all modes), ``fixed_height`` (= R),
    ``damping_ratio_estimate`` (Stokes layer, first mode) and
    ``mass_balance_residual`` = 1 - m0/m - sum of the computed m_n/m (the mass
    of the modes not computed). Mode shapes ``surface_shape`` and
    ``symmetric_surface_shape`` (fill, mode, surface), normalised to a maximum
    modulus of 1 and positive at the ``+y`` wall, on the coordinate ``surface``
    = y / b, with ``surface_position`` = y in m.
    """
    f = check_fills(fills)
    if not isinstance(n_surface, (int, np.integer)) or n_surface < 2:
        raise ValueError(f"n_surface must be an integer >= 2, got {n_surface!r}")
    xi = np.linspace(-1.0, 1.0, n_surface)
    per_fill, shapes, sym_shapes, sym_lambda, fixed, damping, positions = [], [], [], [], [], [], []
    for fill in f:
        anti = sloshing_modes(fill, tank.radius, n_modes=n_modes, gravity=gravity, resolution=resolution)
        sym = sloshing_modes(fill, tank.radius, n_modes=n_modes, symmetry="symmetric", gravity=gravity,
                             resolution=resolution)
        per_fill.append(spring_mass_parameters(anti, tank))
        y = xi * anti.half_width
        positions.append(y)
        shapes.append(_normalised_shapes(anti, y))
        sym_shapes.append(_normalised_shapes(sym, y))
        sym_lambda.append(sym.frequency_parameter)
        fixed.append(fixed_mass_ratio(fill, resolution=resolution))
        damping.append(stokes_damping_ratio(anti, viscosity=viscosity)[0])
    ds = xr.concat(per_fill, dim=xr.DataArray(f, dims="fill", attrs=FILL_ATTRS))
    fixed = np.asarray(fixed)
    sym_lambda = np.asarray(sym_lambda)
    shape_attrs = {"units": "1", "long_name": "free-surface elevation shape (max |shape| = 1)"}
    ds = ds.assign(
        liquid_mass=("fill", tank.liquid_mass(f), {"units": "kg", "long_name": "liquid mass"}),
        fixed_mass_ratio=("fill", fixed, {"units": "1",
                                          "long_name": "fixed (impulsive) mass / liquid mass, all modes"}),
        fixed_height=("fill", np.full(f.size, tank.radius),
                      {"units": "m", "long_name": "fixed mass height above the tank bottom"}),
        damping_ratio_estimate=("fill", np.asarray(damping),
                                {"units": "1", "long_name": "laminar Stokes-layer damping ratio, mode 1"}),
        mass_balance_residual=("fill", 1 - fixed - ds["sloshing_mass_ratio"].sum("mode").values,
                               {"units": "1", "long_name": "1 - m0/m - sum of computed m_n/m"}),
        symmetric_frequency_parameter=(("fill", "mode"), sym_lambda,
                                       {"units": "1", "long_name": "symmetric-mode frequency parameter"}),
        symmetric_natural_frequency=(("fill", "mode"), np.sqrt(sym_lambda * gravity / tank.radius),
                                     {"units": "rad/s", "long_name": "symmetric-mode natural frequency"}),
        surface_shape=(("fill", "mode", "surface"), np.asarray(shapes), shape_attrs),
        symmetric_surface_shape=(("fill", "mode", "surface"), np.asarray(sym_shapes), shape_attrs),
        surface_position=(("fill", "surface"), np.asarray(positions),
                          {"units": "m", "long_name": "lateral position on the free surface"}),
    )
    ds = ds.assign_coords(surface=("surface", xi, {"units": "1",
                                                   "long_name": "lateral position / free-surface half-width"}))
    ds.attrs = _provenance(tank, gravity=gravity, resolution=resolution, viscosity=viscosity)
    return ds


def first_mode_parameters(fills: Sequence[float] | ArrayLike, tank: Tank, *, gravity: float = GRAVITY,
                          resolution: int = DEFAULT_RESOLUTION,
                          viscosity: float = WATER_VISCOSITY,
                          section_resolution: int = section_fem.DEFAULT_RESOLUTION) -> xr.Dataset:
    """First-mode equivalent model (shared conventions) over fill, named as in parameter extraction.

    A tank whose section is not the plain circle (``tank.circular`` false) is solved by
    :func:`sloshride.theory.section_fem.first_mode` (mesh `section_resolution`): h1 from the wall
    pressure, h0 from the quasi-static moment, not the circular-wall values.

    ``natural_frequency`` (rad/s), ``damping_ratio`` (Stokes-layer estimate),
    ``sloshing_mass`` m1 (kg), ``sloshing_height`` h1 = R - g/omega1^2 (m),
    ``stiffness`` k1 = m1 omega1^2 (N/m), ``damping`` c1 = 2 zeta m1 omega1
    (N s/m), ``fixed_mass`` m0 = m - m1 (kg) and ``fixed_height`` h0 = R (m).
    In a one-mode model the higher modes move with the tank, so ``fixed_mass``
    here is ``m - m1``, larger than the impulsive mass of
    :func:`theory_dataset` by the higher modal masses.
    """
    f = check_fills(fills)
    rows = []
    for fill in f:
        if not tank.circular:  # any other section: finite elements on the liquid domain
            rows.append(_section_row(tank, fill, gravity=gravity, viscosity=viscosity,
                                     resolution=section_resolution))
            continue
        modes = sloshing_modes(fill, tank.radius, n_modes=1, gravity=gravity, resolution=resolution)
        omega = float(modes.natural_frequency[0])
        m1 = float(modes.sloshing_mass_ratio[0] * tank.liquid_mass(fill))
        zeta = float(stokes_damping_ratio(modes, viscosity=viscosity)[0])
        rows.append((omega, zeta, m1, tank.radius - gravity / omega**2, m1 * omega**2, 2 * zeta * m1 * omega,
                     float(tank.liquid_mass(fill)) - m1, tank.radius))
    names = {name: (units, f"{long_name} (first mode, linear theory)")
             for name, (units, long_name) in PARAMETERS.items()}
    values = np.asarray(rows).T
    ds = xr.Dataset(
        {name: ("fill", column, {"units": units, "long_name": long})
         for (name, (units, long)), column in zip(names.items(), values)},
        coords={"fill": ("fill", f, FILL_ATTRS)},
    )
    ds.attrs = _provenance(tank, gravity=gravity, resolution=resolution, viscosity=viscosity)
    if not tank.circular:
        ds.attrs.update(section_fem.provenance(tank.section, resolution=section_resolution))
    return ds


def _section_row(tank: Tank, fill: float, *, gravity: float, viscosity: float, resolution: int) -> tuple:
    """One row of :func:`first_mode_parameters` from the section finite elements (per unit length -> kg)."""
    p = section_fem.first_mode(tank.section, fill, gravity=gravity, viscosity=viscosity, resolution=resolution)
    return tuple(section_parameters(tank, p).values())


def section_parameters(tank: Tank, first: dict[str, float]) -> dict[str, float]:
    """The equivalent model (:data:`PARAMETERS` names, in their order, SI units) of `tank` from a
    :func:`sloshride.theory.section_fem.first_mode` result `first` (per unit length and density):
    ``m1 = rho L A_1``, ``k1 = m1 omega1^2``, ``c1 = 2 zeta m1 omega1``, ``m0 = rho L A - m1``, h1 and h0 as given.
    """
    omega, zeta = first["natural_frequency"], first["damping_ratio"]
    m1 = tank.density * tank.length * first["sloshing_area"]
    return {"natural_frequency": omega, "damping_ratio": zeta, "sloshing_mass": m1,
            "sloshing_height": first["sloshing_height"], "stiffness": m1 * omega**2, "damping": 2 * zeta * m1 * omega,
            "fixed_mass": tank.density * tank.length * first["liquid_area"] - m1, "fixed_height": first["fixed_height"]}


def _normalised_shapes(modes: SloshModes, y: np.ndarray) -> np.ndarray:
    """Surface shapes at `y` scaled to max |f_n| = 1 over the finite-element trace nodes."""
    return modes.surface_shape(y) / np.max(np.abs(modes.surface_trace), axis=1, keepdims=True)


def _provenance(tank: Tank, *, gravity: float, resolution: int, viscosity: float) -> dict:
    return {
        "title": "linear potential-flow sloshing theory, horizontal circular tank",
        "method": ("Q2 finite elements of the linear sloshing (mixed Steklov) problem in conformal "
                   "coordinates y + i(z - H) = b tanh(w/2) of the circular segment "
                   f"(sloshride.theory.fem, strip cut at |u| = {TRUNCATION})"),
        "resolution": int(resolution),
        "accuracy": ACCURACY,
        "radius_m": tank.radius, "length_m": tank.length, "density_kg_m3": tank.density,
        "gravity_m_s2": float(gravity), "kinematic_viscosity_m2_s": float(viscosity),
        "symmetries": ", ".join(SYMMETRIES),
        "references": "McIver (1989) J. Fluid Mech. 201; Faltinsen & Timokha (2009) Sloshing; docs/model/theory.md",
    }

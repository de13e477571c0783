"""Finite elements for linear sloshing in a horizontal circular cylinder (conformal coordinates).

The liquid cross-section (a circular segment, see :mod:`sloshride.tank`) is
mapped conformally onto a strip. With lengths in units of the radius ``R``,
``beta = acos(1 - 2F)`` the angle between the free surface and the wall at the
contact points, ``b = sin(beta)`` the free-surface half-width and
``H = 1 - cos(beta)`` the depth, the map

    y + i (z - H) = b tanh(w / 2),    w = u + i v,   -beta <= v <= 0,

sends the line ``v = 0`` onto the free surface (``y = b tanh(u/2)``), the line
``v = -beta`` onto the wetted wall, and ``u -> +-inf`` onto the two contact
points. Laplace's equation and the Dirichlet integral are invariant under a
conformal map, so the sloshing problem

    lap(phi) = 0,  d(phi)/dn = 0 on the wall,  d(phi)/dz = lambda phi on the surface

(``lambda = omega^2 R / g``) becomes, in the strip,

    int grad(phi).grad(chi) du dv = lambda int_{v=0} phi chi (dy/du) du,
    dy/du = (b/2) sech^2(u/2).

The contact points, where the solution is not smooth, are sent to infinity, where
the solution tends exponentially to its contact-point value: a uniform mesh in
``u`` is a mesh refined geometrically toward the contact points, and the
strip is cut at ``|u| = TRUNCATION`` (the omitted corner regions have a
surface weight below ``2 b exp(-TRUNCATION)``). The strip is meshed with
biquadratic (Q2) quadrilaterals, half of it (``u >= 0``) by symmetry:
antisymmetric modes vanish on ``u = 0``, symmetric modes have zero flux there.
All modal quantities in this module are dimensionless (``R = 1``, unit density,
unit length of tank); :mod:`sloshride.theory.modes` gives them units.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse.linalg as spla
from numpy.typing import ArrayLike
from skfem import Basis, BilinearForm, ElementQuad2, FacetBasis, LinearForm, MeshQuad, asm, condense, solve
from skfem.helpers import dot, grad

from sloshride import config, tank

#: Conformal coordinate |u| at which the strip is cut (contact-point regions of size ~2b e^-24 omitted).
TRUNCATION = 24.0
#: Element size 1/resolution is uniform on 0 <= u <= CORE and grows like exp((u - CORE)/GRADING) beyond.
CORE = 6.0
GRADING = 4.0
#: Default number of elements per unit length of the conformal strip (see docs/model/theory.md): the config
#: schema's ``theory.resolution``.
DEFAULT_RESOLUTION = config.defaults("theory")["resolution"]
SYMMETRIES = ("antisymmetric", "symmetric")


@dataclass(frozen=True)
class SloshModes:
    """Linear sloshing modes of one fill level, from :func:`solve_modes`.

    Arrays are dimensionless (lengths in units of ``radius``) and indexed by
    mode (increasing frequency). Each surface trace ``f_n`` is normalised by
    ``(1/R) int f_n^2 dy = 1`` over the whole free surface and is positive at the
    ``+y`` contact point. Integrals are over the whole cross-section:

    ``lateral_moment``   P_n = int y f_n dy / R^2 (free surface)
    ``angular_momentum`` Q_n = int (z d_y phi_n - y d_z phi_n) dA / R^2 (liquid)
    ``wall_force``       F_n = int phi_n n_y ds / R (wetted wall, n out of the liquid)
    ``wall_moment``      M_n = int phi_n (z n_y - y n_z) ds / R^2 (about O)
    ``wall_dissipation`` W_n = R int (d phi_n / ds)^2 ds (wetted wall)
    """

    fill: float
    radius: float
    gravity: float
    symmetry: str
    resolution: int
    frequency_parameter: np.ndarray
    surface_u: np.ndarray
    surface_trace: np.ndarray
    lateral_moment: np.ndarray
    angular_momentum: np.ndarray
    wall_force: np.ndarray
    wall_moment: np.ndarray
    wall_dissipation: np.ndarray

    @property
    def n_modes(self) -> int:
        """Number of modes held."""
        return self.frequency_parameter.size

    @property
    def natural_frequency(self) -> np.ndarray:
        """omega_n = sqrt(lambda_n g / R), rad/s."""
        return np.sqrt(self.frequency_parameter * self.gravity / self.radius)

    @property
    def half_width(self) -> float:
        """Free-surface half-width b, m."""
        return float(tank.free_surface_width(self.fill, self.radius)) / 2

    @property
    def sloshing_mass_ratio(self) -> np.ndarray:
        """m_n / m_liquid = lambda_n P_n^2 / A (dimensionless A; zero for symmetric modes)."""
        area = float(tank.segment_area(self.fill, 1.0))
        return self.frequency_parameter * self.lateral_moment**2 / area

    def surface_shape(self, y: ArrayLike) -> np.ndarray:
        """Mass-normalised surface traces f_n at lateral positions `y` (m), shape (n_modes, len(y)).

        ``|y|`` must not exceed the half-width; the trace is the exact piecewise
        quadratic finite-element trace, continued by symmetry to ``y < 0``.
        """
        y = np.atleast_1d(np.asarray(y, dtype=float))
        b = self.half_width
        if np.any(~np.isfinite(y)) or np.any(np.abs(y) > b * (1 + 1e-12)):
            raise ValueError(f"y must lie on the free surface, |y| <= {b!r} m; got values in "
                             f"[{np.nanmin(y)!r}, {np.nanmax(y)!r}]")
        ratio = np.clip(np.abs(y) / b, 0.0, 1.0)
        with np.errstate(divide="ignore"):
            u = np.minimum(2 * np.arctanh(ratio), TRUNCATION)
        values = _quadratic_trace(self.surface_u, self.surface_trace, u)
        parity = np.where(y < 0, -1.0, 1.0) if self.symmetry == "antisymmetric" else 1.0
        return values * parity


def half_angle(fill: ArrayLike) -> np.ndarray:
    """Angle beta = acos(1 - 2F) between free surface and wall at the contact points, rad."""
    return tank.central_angle(fill) / 2


def conformal_map(w: np.ndarray, beta: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Physical position (y, z) and derivative d(y + i z)/dw of the map, R = 1.

    ``y + i (z - H) = b tanh(w/2)`` with ``b = sin(beta)``, ``H = 1 - cos(beta)``.
    """
    b, depth = np.sin(beta), 1.0 - np.cos(beta)
    t = np.tanh(w / 2)
    zeta = b * t
    return zeta.real, depth + zeta.imag, 0.5 * b * (1 - t**2)


def strip_grid(beta: float, resolution: int) -> tuple[np.ndarray, np.ndarray]:
    """Node coordinates (u >= 0, v) of the tensor mesh of the half strip.

    Element size ``1/resolution`` across the strip (at least two elements) and
    along it for ``u <= CORE``; beyond, where the solution approaches its
    contact-point value like ``exp(-u)``, the size grows like
    ``exp((u - CORE) / GRADING)`` up to ``TRUNCATION``.
    """
    if not isinstance(resolution, (int, np.integer)) or resolution < 1:
        raise ValueError(f"resolution must be a positive integer, got {resolution!r}")
    h = 1.0 / resolution
    u = [0.0]
    while u[-1] < TRUNCATION:
        size = h * np.exp(max(u[-1] - CORE, 0.0) / GRADING)
        u.append(min(u[-1] + size, TRUNCATION))
    v = np.linspace(-beta, 0.0, max(2, int(np.ceil(beta * resolution))) + 1)
    return np.asarray(u), v


@BilinearForm
def _dirichlet(a, c, _):
    return dot(grad(a), grad(c))


@BilinearForm
def _surface_mass(a, c, w):
    return a * c * conformal_map(w.x[0] + 0j, w.beta)[2].real


@LinearForm
def _surface_first_moment(c, w):
    y, _, dydu = conformal_map(w.x[0] + 0j, w.beta)
    return y * dydu.real * c


@LinearForm
def _angular_momentum(c, w):
    # z d_y(phi) - y d_z(phi) integrated over dA = |f'|^2 du dv, where
    # (d_y - i d_z) phi = (d_u - i d_v) phi / f', so the integrand is built from conj(f').
    y, z, d = conformal_map(w.x[0] + 1j * w.x[1], w.beta)
    gu, gv = grad(c)
    q = (gu - 1j * gv) * np.conj(d)
    return z * q.real + y * q.imag


def _wall_normal(w):
    y, z, d = conformal_map(w.x[0] + 1j * w.x[1], w.beta)
    n = -1j * d / np.abs(d)  # outward normal: tangent d/|d| turned clockwise
    return y, z, n, np.abs(d)


@LinearForm
def _wall_force(c, w):
    _, _, n, ds = _wall_normal(w)
    return c * n.real * ds


@LinearForm
def _wall_moment(c, w):
    y, z, n, ds = _wall_normal(w)
    return c * (z * n.real - y * n.imag) * ds


@BilinearForm
def _wall_dissipation(a, c, w):
    _, _, _, ds = _wall_normal(w)
    return grad(a)[0] * grad(c)[0] / ds


@LinearForm
def _lateral_velocity(c, w):
    # int grad(y).grad(chi) du dv, with y = Re f(w): grad_w y = (Re f', -Im f')
    _, _, d = conformal_map(w.x[0] + 1j * w.x[1], w.beta)
    gu, gv = grad(c)
    return d.real * gu - d.imag * gv


def _bases(fill: float, resolution: int):
    beta = float(half_angle(fill))
    u, v = strip_grid(beta, resolution)
    mesh = MeshQuad.init_tensor(u, v).with_boundaries({
        "surface": lambda x: np.isclose(x[1], 0.0),
        "wall": lambda x: np.isclose(x[1], -beta),
        "axis": lambda x: np.isclose(x[0], 0.0),
    })
    element = ElementQuad2()
    volume = Basis(mesh, element, intorder=6)
    surface = FacetBasis(mesh, element, facets="surface", intorder=8)
    wall = FacetBasis(mesh, element, facets="wall", intorder=8)
    return beta, volume, surface, wall


def solve_modes(fill: float, *, n_modes: int, symmetry: str, resolution: int,
                radius: float, gravity: float) -> SloshModes:
    """First `n_modes` sloshing modes of one symmetry class at one fill (see module docstring).

    The generalized eigenproblem ``K x = lambda M x`` (``M`` the free-surface
    mass, singular off the surface) is solved by shift-invert Lanczos about
    ``-1/2``; for symmetric modes the spurious ``lambda = 0`` (uniform rise,
    excluded by volume conservation) is dropped.
    """
    if symmetry not in SYMMETRIES:
        raise ValueError(f"symmetry={symmetry!r} is not one of {SYMMETRIES}")
    if not isinstance(n_modes, (int, np.integer)) or n_modes < 1:
        raise ValueError(f"n_modes must be a positive integer, got {n_modes!r}")
    beta, volume, surface, wall = _bases(fill, resolution)
    stiffness = asm(_dirichlet, volume)
    mass = asm(_surface_mass, surface, beta=beta)
    antisymmetric = symmetry == "antisymmetric"
    fixed = volume.get_dofs("axis").all() if antisymmetric else np.array([], dtype=int)
    free = volume.complement_dofs(fixed)
    extra = 0 if antisymmetric else 1
    # a fixed start vector: ARPACK's random one makes the last digits differ between runs
    values, vectors = spla.eigsh(stiffness[free][:, free], k=n_modes + extra, M=mass[free][:, free],
                                 sigma=-0.5, which="LM", v0=np.ones(free.size))
    order = np.argsort(values)
    if not antisymmetric and abs(values[order[0]]) > 1e-8:
        raise RuntimeError(f"expected the uniform-rise eigenvalue 0 first, got {values[order[0]]!r}")
    order = order[extra:]
    x = np.zeros((volume.N, n_modes))
    x[free] = vectors[:, order]

    # Whole-section integrals are twice the half-strip ones for even integrands, zero for odd ones.
    even, odd = 2.0, (2.0 if antisymmetric else 0.0)
    x /= np.sqrt(even * np.sum(x * (mass @ x), axis=0))
    trace_dofs = surface.get_dofs("surface").all()
    u_nodes = volume.doflocs[0, trace_dofs]
    sort = np.argsort(u_nodes)
    trace_dofs, u_nodes = trace_dofs[sort], u_nodes[sort]
    x *= np.sign(x[trace_dofs[-1]])
    # The wall weight 1/|f'| grows like e^u: subtract the contact-point value before forming
    # the quadratic form (its gradient vanishes) so that round-off in the nearly constant
    # far field is not amplified.
    shifted = x - x[trace_dofs[-1]]
    wall_w = asm(_wall_dissipation, wall, beta=beta)
    return SloshModes(
        fill=float(fill), radius=float(radius), gravity=float(gravity), symmetry=symmetry,
        resolution=int(resolution),
        frequency_parameter=values[order],
        surface_u=u_nodes,
        surface_trace=x[trace_dofs].T.copy(),
        lateral_moment=odd * (asm(_surface_first_moment, surface, beta=beta) @ x),
        angular_momentum=odd * (asm(_angular_momentum, volume, beta=beta) @ x),
        wall_force=odd * (asm(_wall_force, wall, beta=beta) @ x),
        wall_moment=odd * (asm(_wall_moment, wall, beta=beta) @ x),
        wall_dissipation=even * np.sum(shifted * (wall_w @ shifted), axis=0),
    )


def impulsive_mass_ratio(fill: float, *, resolution: int) -> float:
    """Fixed (impulsive) mass ratio m0/m from the frozen-free-surface problem.

    The potential of the liquid at the instant an acceleration starts, per
    unit tank velocity, solves ``lap(Phi) = 0`` with ``Phi = 0`` on the free
    surface and ``dPhi/dn = n_y`` on the wall; its momentum gives
    ``m0 = rho L int |grad Phi|^2 dA``. With ``Phi = y + chi`` the weak form is
    ``int grad(Phi).grad(c) = int grad(y).grad(c)`` for all ``c`` vanishing on
    the surface (and, by antisymmetry, on ``y = 0``), so
    ``m0 / m = int grad(y).grad(Phi) dA / A``.
    """
    beta, volume, _surface, _ = _bases(fill, resolution)
    stiffness = asm(_dirichlet, volume)
    load = asm(_lateral_velocity, volume, beta=beta)
    fixed = np.union1d(volume.get_dofs("surface").all(), volume.get_dofs("axis").all())
    phi = solve(*condense(stiffness, load, D=fixed))
    return float(2.0 * load @ phi / tank.segment_area(fill, 1.0))


def _quadratic_trace(u_nodes: np.ndarray, trace: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Evaluate piecewise-quadratic traces (nodes: vertex, midpoint, vertex, ...) at `u`."""
    vertices = u_nodes[::2]
    e = np.clip(np.searchsorted(vertices, u) - 1, 0, vertices.size - 2)
    u0, um, u1 = u_nodes[2 * e], u_nodes[2 * e + 1], u_nodes[2 * e + 2]
    l0 = (u - um) * (u - u1) / ((u0 - um) * (u0 - u1))
    lm = (u - u0) * (u - u1) / ((um - u0) * (um - u1))
    l1 = (u - u0) * (u - um) / ((u1 - u0) * (u1 - um))
    return trace[:, 2 * e] * l0 + trace[:, 2 * e + 1] * lm + trace[:, 2 * e + 2] * l1

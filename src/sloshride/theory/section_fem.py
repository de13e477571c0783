"""Linear sloshing in a tank of any cross-section (sloshride.section): finite elements on the liquid domain.

Per chamber the liquid domain ``D`` (the section clipped at the fill level) carries the sloshing problem

    lap(phi) = 0 in D,  d(phi)/dn = 0 on the wetted wall,  d(phi)/dz = kappa phi on the free surface,

``kappa = omega^2 / g``, in the weak form ``int grad(phi).grad(chi) dA = kappa int_S phi chi dy``. It is
discretised by isoparametric quadratic triangles (P2 on a P2 geometry: the midpoints of wall edges lie on
the exact wall, arcs included) on a mesh made here: boundary nodes at spacing ``h = height / resolution``,
an equilateral lattice inside, a Delaunay triangulation (checked: its area equals the polygon's), then
``GRADING_LEVELS`` red-green refinements of the elements near the contact points, where the free surface
meets the wall and the solution is singular for a wall angle above 90 degrees. scikit-fem's own refinement
is used instead of gmsh: no new dependency, no system libraries, the same mesh on every machine.

Modes are normalised by ``int_S f_n^2 dy = 1`` (f the surface trace, m^-1/2). Per unit length and density:

    sloshing mass    m_n = kappa_n P_n^2,           P_n = int_S y f_n dy
    wall force       F_n = int_wall phi_n n_y ds,   moment about O  M_n = int_wall phi_n (z n_y - y n_z) ds
    spring height    h_n = M_n / F_n - 1 / kappa_n  (the wall pressure -rho phi_t of the free mode)
    Stokes damping   zeta_n = sqrt(nu / (2 omega_n)) int_wall (d phi_n / ds)^2 ds / (2 kappa_n)

(the same definitions as :mod:`sloshride.theory.fem` for the circle). Compartment walls are wetted walls of
their chambers. Modes with ``m_n`` below ``SYMMETRIC_MASS`` of the chamber's liquid are symmetric (not
excited laterally: zero in exact arithmetic for a symmetric chamber).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import scipy.sparse.linalg as spla
from scipy.sparse import coo_matrix
from scipy.spatial import Delaunay
from skfem import Basis, BilinearForm, ElementTriP2, LinearForm, MeshTri1, MeshTri2, asm
from skfem.helpers import dot, grad

from sloshride import section as sections

#: Red-green refinements toward the contact points (each halves the element size there).
GRADING_LEVELS = 7
#: A mode whose sloshing mass is below this fraction of its chamber's liquid is symmetric (not excited).
SYMMETRIC_MASS = 1e-7
DEFAULT_RESOLUTION = 48


@dataclass(frozen=True)
class ChamberModes:
    """Modes of one chamber (per unit length, unit density; SI units), lowest first, laterally excited only.

    ``surface_trace`` (mode, node): f_n at the free-surface nodes of the P2 mesh, at lateral positions
    ``surface_position`` (m, increasing); normalised by ``int_S f_n^2 dy = 1`` with ``P_n > 0``.
    """

    area: float
    centroid: np.ndarray
    surface_inertia: float
    kappa: np.ndarray
    lateral_moment: np.ndarray
    wall_force: np.ndarray
    wall_moment: np.ndarray
    wall_dissipation: np.ndarray
    symmetric_kappa: np.ndarray
    n_elements: int
    surface_position: np.ndarray
    surface_trace: np.ndarray

    @property
    def sloshing_mass(self) -> np.ndarray:
        """m_n / (rho L) = kappa_n P_n^2, m^2."""
        return self.kappa * self.lateral_moment**2

    @property
    def spring_height(self) -> np.ndarray:
        """h_n = M_n / F_n - g / omega_n^2 above O, m."""
        return self.wall_moment / self.wall_force - 1 / self.kappa

    def damping_ratio(self, gravity: float, viscosity: float) -> np.ndarray:
        """Stokes-layer estimate of each mode, ``zeta_n = sqrt(nu / (2 omega_n)) int_wall (d phi_n / ds)^2 ds /
        (2 kappa_n)`` with ``omega_n = sqrt(g kappa_n)``."""
        omega = np.sqrt(gravity * self.kappa)
        return np.sqrt(viscosity / (2 * omega)) * self.wall_dissipation / (2 * self.kappa)


# -- mesh ------------------------------------------------------------------------------------------------
def _boundary(sec: sections.Section, pieces: list, level: float, h: float):
    """Boundary nodes (physical, counter-clockwise), their surface flags, and the arcs of the wall."""
    scale = np.asarray(sec.scale)
    clipped, chords = sections.clip(pieces, np.array([0.0, 1.0]), level)  # level in reference coordinates
    arcs = [p for p in clipped if isinstance(p, sections.Arc)]
    pts, surface = [], []
    for p in clipped:
        if isinstance(p, sections.Arc):
            t = np.linspace(p.t0, p.t1, 400)
            length = np.sum(np.hypot(*np.diff(p.point(t) * scale[:, None], axis=1)))
            n = max(2, int(np.ceil(length / h)))
            xy = p.point(np.linspace(p.t0, p.t1, n + 1)[:-1]) * scale[:, None]
        else:
            length = float(np.hypot(*((np.subtract(p.end, p.start)) * scale)))
            if length <= 1e-12 * sec.height:  # a rounding gap, not a piece
                continue
            n = max(1, int(np.ceil(length / h)))
            xy = p.point(np.linspace(0, 1, n + 1)[:-1]) * scale[:, None]
        on_surface = p in chords
        if on_surface:
            xy[1] = level * scale[1]
        pts.append(xy)
        surface += [on_surface] * xy.shape[1]
    pts = np.concatenate(pts, axis=1)
    contact = np.abs(pts[1] - level * scale[1]) <= 64 * np.finfo(float).eps * sec.height
    pts[1, contact] = level * scale[1]  # the contact points exactly on the surface (arc ends carry rounding)
    return pts, np.asarray(surface) | contact, arcs


def _inside(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Crossing-number test of points (2, n) against a closed polygon (2, m)."""
    y, z = points[:, :, None]
    y0, z0 = polygon
    y1, z1 = np.roll(polygon, -1, axis=1)
    crosses = ((z0 <= z) != (z1 <= z)) & (y < y0 + (z - z0) * (y1 - y0) / np.where(z1 == z0, 1.0, z1 - z0))
    return np.count_nonzero(crosses, axis=-1) % 2 == 1


def _distance(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    a, b = polygon, np.roll(polygon, -1, axis=1)
    d = b - a
    t = np.clip(np.einsum("kpm,km->pm", points[:, :, None] - a[:, None, :], d) / np.sum(d * d, axis=0), 0, 1)
    closest = a[:, None, :] + d[:, None, :] * t
    return np.min(np.hypot(*(points[:, :, None] - closest)), axis=1)


def _snap(points: np.ndarray, arcs: list, scale: np.ndarray, tol: float) -> np.ndarray:
    """Move points lying (within `tol`, m) on an arc of the wall onto it (radially in reference coordinates)."""
    out = points.copy()
    for arc in arcs:
        xi = points / scale[:, None] - np.asarray(arc.centre)[:, None]
        r = np.hypot(*xi)
        t = np.arctan2(xi[1], xi[0])
        t = t + 2 * np.pi * np.ceil((arc.t0 - t) / (2 * np.pi))  # into [t0, t0 + 2 pi)
        near = (np.abs(r - arc.radius) * np.min(scale) < tol) & (t <= arc.t1 + 1e-12)
        out[:, near] = (np.asarray(arc.centre)[:, None] + arc.radius * xi[:, near] / r[near]) * scale[:, None]
    return out


def liquid_mesh(sec: sections.Section, pieces: list, fill: float, resolution: int):
    """Isoparametric P2 mesh of one chamber's liquid, its surface and wall facets (see module docstring)."""
    if not isinstance(resolution, (int, np.integer)) or resolution < 2:
        raise ValueError(f"resolution must be an integer >= 2, got {resolution!r}")
    h = sec.height / resolution
    level = fill * sec.height / sec.scale[1]
    bnd, on_surface, arcs = _boundary(sec, pieces, level, h)
    scale = np.asarray(sec.scale)
    lo, hi = bnd.min(axis=1), bnd.max(axis=1)
    gy, gz = np.meshgrid(np.arange(lo[0], hi[0] + h, h), np.arange(lo[1], hi[1] + h, h * np.sqrt(3) / 2))
    gy = gy + (np.arange(gz.shape[0]) % 2)[:, None] * h / 2
    lattice = np.array([gy.ravel(), gz.ravel()])
    keep = _inside(lattice, bnd)
    lattice = lattice[:, keep]
    lattice = lattice[:, _distance(lattice, bnd) > 0.55 * h]
    points = np.concatenate([bnd, lattice], axis=1)
    tri = Delaunay(points.T).simplices
    centres = points[:, tri].mean(axis=2)
    tri = tri[_inside(centres, bnd)]
    area = 0.5 * np.abs(np.sum(bnd[0] * np.roll(bnd[1], -1) - np.roll(bnd[0], -1) * bnd[1]))
    e1, e2 = points[:, tri[:, 1]] - points[:, tri[:, 0]], points[:, tri[:, 2]] - points[:, tri[:, 0]]
    det = e1[0] * e2[1] - e1[1] * e2[0]
    tri[det < 0] = tri[det < 0][:, [0, 2, 1]]  # counter-clockwise elements
    if not np.isclose(0.5 * np.sum(np.abs(det)), area, rtol=1e-10):
        raise RuntimeError("liquid mesh: the triangulation does not cover the liquid polygon; "
                           "raise the resolution")
    mesh = MeshTri1(points, tri.T)
    surface_z = level * scale[1]
    contacts = bnd[:, on_surface & (np.roll(~on_surface, 1) | np.roll(~on_surface, -1))]
    for j in range(GRADING_LEVELS):
        near = np.min(np.hypot(*(mesh.p[:, mesh.t].mean(axis=1)[:, :, None] - contacts[:, None, :])), axis=1)
        mesh = mesh.refined(np.flatnonzero(near < 2.5 * h * 0.5**j))
        wall = np.unique(mesh.facets[:, mesh.boundary_facets()])
        wall = wall[mesh.p[1, wall] != surface_z]
        p = mesh.p.copy()
        p[:, wall] = _snap(p[:, wall], arcs, scale, 0.5 * h)
        mesh = replace(mesh, doflocs=p)
    iso = MeshTri2.from_mesh(mesh)
    facets = iso.boundary_facets()
    z = iso.p[1, iso.facets[:, facets]]
    surface = facets[np.all(z == surface_z, axis=0)]
    wall = np.setdiff1d(facets, surface)
    dofs = iso.dofs.get_facet_dofs(wall).flatten()
    doflocs = iso.doflocs.copy()
    doflocs[:, dofs] = _snap(doflocs[:, dofs], arcs, scale, 0.5 * h)
    return replace(iso, doflocs=doflocs), surface, wall


# -- forms -----------------------------------------------------------------------------------------------
@BilinearForm
def _stiffness(u, v, _):
    return dot(grad(u), grad(v))


@LinearForm
def _lateral_derivative(v, _):
    return grad(v)[0]


@LinearForm
def _angular(v, w):
    return w.x[1] * grad(v)[0] - w.x[0] * grad(v)[1]


_GAUSS_S, _GAUSS_W = np.polynomial.legendre.leggauss(6)
_GAUSS_S, _GAUSS_W = 0.5 * (_GAUSS_S + 1), 0.5 * _GAUSS_W
# 1-D quadratic Lagrange functions on s in [0, 1] at (vertex 0, vertex 1, midpoint) and their derivatives
_N = np.array([(1 - _GAUSS_S) * (1 - 2 * _GAUSS_S), _GAUSS_S * (2 * _GAUSS_S - 1), 4 * _GAUSS_S * (1 - _GAUSS_S)])
_DN = np.array([4 * _GAUSS_S - 3, 4 * _GAUSS_S - 1, 4 - 8 * _GAUSS_S])


def _facet_matrices(basis: Basis, facets: np.ndarray):
    """Facet integrals on the quadratic (isoparametric) boundary edges, by 6-point Gauss-Legendre in the edge
    parameter: the P2 trace on an edge is the 1-D quadratic through its three nodes.

    Returns the mass matrix int phi_i phi_j dl, the vector int y phi_i dl and the tangential-derivative
    matrix int (d phi_i / dl)(d phi_j / dl) dl.
    """
    mesh = basis.mesh
    nodal = basis.dofs.nodal_dofs[0]
    dofs = np.vstack([nodal[mesh.facets[0, facets]], nodal[mesh.facets[1, facets]],
                      basis.dofs.facet_dofs[0, facets]])  # (3, n)
    x = basis.doflocs[:, dofs]  # (2, 3, n)
    pos = np.einsum("kin,iq->knq", x, _N)
    tangent = np.einsum("kin,iq->knq", x, _DN)
    jac = np.hypot(*tangent)  # dl / ds, (n, q)
    mass = np.einsum("iq,jq,nq,q->nij", _N, _N, jac, _GAUSS_W)
    first = np.einsum("iq,nq,nq,q->ni", _N, pos[0], jac, _GAUSS_W)
    tang = np.einsum("iq,jq,nq,q->nij", _DN, _DN, 1 / jac, _GAUSS_W)
    rows, cols = np.repeat(dofs.T, 3, axis=1), np.tile(dofs.T, (1, 3))

    def sparse(values):
        return coo_matrix((values.ravel(), (rows.ravel(), cols.ravel())), shape=(basis.N, basis.N)).tocsr()

    vector = np.zeros(basis.N)
    np.add.at(vector, dofs.T, first)
    return sparse(mass), vector, sparse(tang)


def chamber_modes(sec: sections.Section, pieces: list, fill: float, *, n_modes: int,
                  resolution: int = DEFAULT_RESOLUTION) -> ChamberModes:
    """First `n_modes` laterally excited modes of one chamber (and its symmetric ones below them).

    The wall force and moment are volume integrals (divergence theorem, the surface has n_y = 0):
    ``F_n = int_D d_y phi dA``, ``M_n = int_D (z d_y phi - y d_z phi) dA + P_n``.
    """
    mesh, surface, wall = liquid_mesh(sec, pieces, fill, resolution)
    try:
        volume = Basis(mesh, ElementTriP2(), intorder=4)
    except Exception as err:  # scikit-fem raises a bare Exception on a degenerate curved element
        raise RuntimeError(f"{sec.shape} section at fill {fill}: the liquid mesh has a degenerate element "
                           f"({err}); raise the resolution (now {resolution})") from None
    k = asm(_stiffness, volume)
    m, first, _ = _facet_matrices(volume, surface)
    _, _, tangential = _facet_matrices(volume, wall)
    n_eig = min(3 * n_modes + 1, volume.N - 2)
    values, x = spla.eigsh(k, k=n_eig, M=m, sigma=-0.5 / sec.height, which="LM", v0=np.ones(volume.N))
    order = np.argsort(values)[1:]  # the first is the uniform rise, kappa = 0 (excluded by volume conservation)
    values, x = values[order], x[:, order]
    x /= np.sqrt(np.sum(x * (m @ x), axis=0))
    p = first @ x
    x *= np.where(p < 0, -1.0, 1.0)
    p = np.abs(p)
    liquid = sec.chamber_liquid(pieces, fill)
    region = liquid.region
    nodes = np.unique(volume.get_dofs(surface).flatten())
    along = np.argsort(volume.doflocs[0, nodes])
    lateral = values * p**2 > SYMMETRIC_MASS * region.area
    if np.count_nonzero(lateral) < n_modes:
        raise RuntimeError(f"only {np.count_nonzero(lateral)} laterally excited modes among the lowest {n_eig}")
    idx = np.flatnonzero(lateral)[:n_modes]
    xs = x[:, idx]
    return ChamberModes(
        area=region.area, centroid=region.centroid, surface_inertia=liquid.surface_inertia,
        kappa=values[idx], lateral_moment=p[idx], wall_force=asm(_lateral_derivative, volume) @ xs,
        wall_moment=asm(_angular, volume) @ xs + p[idx], wall_dissipation=np.sum(xs * (tangential @ xs), axis=0),
        symmetric_kappa=values[~lateral][values[~lateral] < values[idx[-1]]], n_elements=mesh.nelements,
        surface_position=volume.doflocs[0, nodes[along]], surface_trace=xs[nodes[along]].T)


def section_modes(sec: sections.Section, fill: float, *, n_modes: int = 1,
                  resolution: int = DEFAULT_RESOLUTION) -> list[tuple[ChamberModes, int]]:
    """Modes of every distinct chamber with its multiplicity (a chamber mirroring an earlier one is not solved)."""
    mirrors = sec.mirrored_chambers()
    solved: dict[int, list] = {}  # chamber index -> [modes, multiplicity]
    for i, pieces in enumerate(sec.chambers()):
        if mirrors[i] in solved:
            solved[mirrors[i]][1] += 1
        else:
            solved[i] = [chamber_modes(sec, pieces, fill, n_modes=n_modes, resolution=resolution), 1]
    return [(modes, count) for modes, count in solved.values()]


def first_mode(sec: sections.Section, fill: float, *, gravity: float, viscosity: float,
               resolution: int = DEFAULT_RESOLUTION) -> dict[str, float]:
    """First-mode equivalent model of a section at one fill, per unit length and density (areas in m^2).

    The first mode is the lowest laterally excited mode of any chamber (mirror chambers add their masses).
    ``sloshing_area`` m1 / (rho L) = multiplicity kappa_1 P_1^2, ``natural_frequency`` sqrt(g kappa_1),
    ``sloshing_height`` h1 = M_1/F_1 - g/omega_1^2, ``damping_ratio`` the Stokes-layer estimate.
    The other modes respond quasi-statically (as the circle's h0 = R assumes): with all modes,
    ``sum_n m_n g / omega_n^2 = rho L sum_c I_c`` (I_c the second moment of chamber c's free surface about
    its centre), so the quasi-static moment about O is ``-a rho L (A z_G + sum_c I_c) = -a m z_M`` and

        m0 h0 = m z_M - m1 (h1 + g / omega_1^2),    m0 = m - m1,

    ``fixed_height`` h0; ``metacentre_height`` z_M = z_G + sum_c I_c / A and ``wall_arm`` h1 + g/omega_1^2
    are what the constrained identification ties the heights to. For the circle z_M = arm = R, h0 = R.
    """
    chambers = section_modes(sec, fill, n_modes=1, resolution=resolution)
    area = sum(count * c.area for c, count in chambers)
    z_m = sum(count * (c.area * c.centroid[1] + c.surface_inertia) for c, count in chambers) / area
    first, count = min(chambers, key=lambda item: item[0].kappa[0])
    kappa = float(first.kappa[0])
    omega = float(np.sqrt(gravity * kappa))
    m1 = count * float(first.sloshing_mass[0])
    arm = float(first.wall_moment[0] / first.wall_force[0])
    zeta = float(first.damping_ratio(gravity, viscosity)[0])
    return {"natural_frequency": omega, "damping_ratio": zeta, "sloshing_area": m1, "liquid_area": area,
            "sloshing_height": arm - 1 / kappa, "fixed_height": (area * z_m - m1 * arm) / (area - m1),
            "metacentre_height": z_m, "wall_arm": arm}


def provenance(sec: sections.Section, *, resolution: int) -> dict:
    """NetCDF attributes of results from this module."""
    return {"title": f"linear potential-flow sloshing theory, {sec.shape} section",
            "method": ("isoparametric P2 finite elements of the sloshing (mixed Steklov) problem on the liquid "
                       f"domain of each chamber (sloshride.theory.section_fem, {resolution} elements per section "
                       f"height, {GRADING_LEVELS} refinements toward the contact points)"),
            "section_shape": sec.shape, "section_compartments_m": ", ".join(f"{w:.6g}" for w in sec.compartments)}

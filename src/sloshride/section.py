"""Tank cross-sections of any shape: circular, elliptical, rounded-rectangular, polygonal, with compartments.

A section is a closed counter-clockwise outline of straight segments and circular arcs in a *reference*
plane ``xi``, mapped to the tank frame by the diagonal scaling ``x = (s_y xi_y, s_z xi_z)`` (an ellipse is
the image of a circle). Tank-frame coordinates: ``y`` lateral from the vertical through the bottom centre
O, ``z`` up from the bottom (the lowest point of the section, ``z = 0``). Fill keeps its meaning: liquid
depth / section height. Vertical longitudinal walls (`compartments`, lateral positions in m) split the
section into chambers, each filled to the same depth and re-levelling on its own.

Geometry is exact: the liquid region is the outline clipped by a half-plane ``u . x <= c`` (Sutherland-
Hodgman, chords on the clip line closing the gaps; for a non-convex outline the extra chords overlap in
opposite directions and cancel), and its area, first and second moments are Green's-theorem line
integrals, closed form on every piece: a polynomial of degree 3 on a segment (3-point Gauss-Legendre is
exact) and a trigonometric polynomial of degree 4 on an arc (integrated term by term from its exact
Fourier coefficients). See docs/model/sections.md.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from itertools import pairwise

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import brentq

#: Shapes of `tank.shape` and the keys each needs besides `compartments`.
SHAPES = {"circular": ("radius",), "elliptical": ("width", "height"),
          "rounded_rectangle": ("width", "height", "corner_radius"), "polygon": ("vertices",)}
#: Keys of a section block (tank.* or shapes.sections.*) that describe the section.
SECTION_KEYS = ("shape", "radius", "width", "height", "corner_radius", "vertices", "compartments")
_GAUSS_S, _GAUSS_W = np.polynomial.legendre.leggauss(3)
_GAUSS_S, _GAUSS_W = 0.5 * (_GAUSS_S + 1), 0.5 * _GAUSS_W
_FOURIER_SAMPLES = 16  # > 2 x degree 4: the sampled trigonometric integrands are resolved exactly
_ON_CUT = 64 * np.finfo(float).eps  # a point this close (relative) to a clipping line lies on it (as `clip`'s gaps)


@dataclass(frozen=True)
class Line:
    """Straight piece from ``start`` to ``end`` (reference coordinates)."""

    start: tuple[float, float]
    end: tuple[float, float]

    def point(self, s: ArrayLike) -> np.ndarray:
        """Points at parameters s in [0, 1], shape (2, n)."""
        s = np.asarray(s, dtype=float)
        p0, p1 = np.asarray(self.start), np.asarray(self.end)
        return p0[:, None] + (p1 - p0)[:, None] * s[None, :]

    def clip(self, u: np.ndarray, c: float) -> list[Line]:
        """Part with ``u . x <= c`` (0 or 1 pieces). An end within rounding of ``u . x = c`` is on it: a piece on
        the line or above it up to one end on it is dropped, so a horizontal edge at the fill level (a sump's
        shelf) leaves no zero-depth sliver or zero-length piece, and the chord closes the gap."""
        tol = _ON_CUT * (1 + abs(c))
        f0, f1 = (0.0 if abs(f) <= tol else f for f in (u @ np.asarray(self.start) - c, u @ np.asarray(self.end) - c))
        if f0 >= 0 and f1 >= 0:
            return []
        if f0 <= 0 and f1 <= 0:
            return [self]
        cut = tuple(self.point([f0 / (f0 - f1)])[:, 0])
        return [Line(self.start, cut)] if f0 <= 0 else [Line(cut, self.end)]

    def extremes(self, u: ArrayLike = (0.0, 1.0)) -> np.ndarray:
        """Points where a linear function ``u . x`` (or a coordinate) can be extreme on the piece, shape (2, n)."""
        return np.array([self.start, self.end]).T


@dataclass(frozen=True)
class Arc:
    """Circular arc ``centre + radius (cos t, sin t)``, t from ``t0`` to ``t1`` (counter-clockwise: t1 > t0)."""

    centre: tuple[float, float]
    radius: float
    t0: float
    t1: float

    def point(self, t: ArrayLike) -> np.ndarray:
        t = np.asarray(t, dtype=float)
        return np.array([self.centre[0] + self.radius * np.cos(t), self.centre[1] + self.radius * np.sin(t)])

    @property
    def start(self) -> tuple[float, float]:
        return tuple(self.point([self.t0])[:, 0])

    @property
    def end(self) -> tuple[float, float]:
        return tuple(self.point([self.t1])[:, 0])

    def clip(self, u: np.ndarray, c: float) -> list[Arc]:
        """Parts with ``u . x <= c``: f(t) = u.centre - c + r |u| cos(t - phi) changes sign at most twice."""
        d = float(u @ np.asarray(self.centre)) - c
        amp = self.radius * float(np.hypot(*u))
        phi = float(np.arctan2(u[1], u[0]))
        cuts = [self.t0, self.t1]
        if abs(d) < amp:
            alpha = float(np.arccos(-d / amp))
            for root in (phi + alpha, phi - alpha):
                k = np.arange(np.floor((self.t0 - root) / (2 * np.pi)), np.ceil((self.t1 - root) / (2 * np.pi)) + 1)
                cuts += [r for r in root + 2 * np.pi * k if self.t0 < r < self.t1]
        cuts = np.unique(cuts)
        cuts = cuts[np.concatenate([[True], np.diff(cuts) > 1e-12])]  # a root at an end point: no sliver arc
        cuts[-1] = self.t1
        kept = [Arc(self.centre, self.radius, a, b) for a, b in pairwise(cuts)
                if d + amp * np.cos(0.5 * (a + b) - phi) <= 0]
        merged: list[Arc] = []
        for arc in kept:  # adjacent kept intervals (a tangent root) join
            if merged and merged[-1].t1 == arc.t0:
                merged[-1] = Arc(self.centre, self.radius, merged[-1].t0, arc.t1)
            else:
                merged.append(arc)
        return merged

    def integrals(self) -> np.ndarray:
        """Green's-theorem contributions: exact integrals of degree-4 trigonometric polynomials in t."""
        t = 2 * np.pi * np.arange(_FOURIER_SAMPLES) / _FOURIER_SAMPLES
        y, z = self.point(t)
        dy, dz = -self.radius * np.sin(t), self.radius * np.cos(t)
        coef = np.fft.rfft(_line_integrands(y, z, dy, dz), axis=1) / _FOURIER_SAMPLES  # f = sum c_k e^{ikt} + cc
        k = np.arange(1, coef.shape[1] - 1)
        a, b = 2 * coef[:, 1:-1].real, -2 * coef[:, 1:-1].imag  # f = c_0 + sum a_k cos kt + b_k sin kt
        s = (np.sin(k * self.t1) - np.sin(k * self.t0)) / k
        cc = (np.cos(k * self.t1) - np.cos(k * self.t0)) / k
        return coef[:, 0].real * (self.t1 - self.t0) + a @ s - b @ cc

    def extremes(self, u: ArrayLike = (0.0, 1.0)) -> np.ndarray:
        """End points, the points where ``u . x`` is stationary and those where a coordinate is, shape (2, n)."""
        phi = float(np.arctan2(u[1], u[0]))
        roots = np.concatenate([phi + np.pi * np.arange(-4, 5), np.pi / 2 * np.arange(-8, 9)])
        return self.point(np.concatenate([[self.t0, self.t1], roots[(roots > self.t0) & (roots < self.t1)]]))


def _line_integrands(y, z, dy, dz) -> np.ndarray:
    """Integrands (per unit parameter) whose closed-curve integrals are, over the enclosed region,
    ``[A, int y, int z, int y^2, int z^2, int y z]`` (Green's theorem, counter-clockwise)."""
    return np.array([0.5 * (y * dz - z * dy), 0.5 * y**2 * dz, -0.5 * z**2 * dy, y**3 / 3 * dz,
                     -(z**3) / 3 * dy, 0.5 * y**2 * z * dz])


def clip(pieces: Sequence, u: ArrayLike, c: float) -> tuple[list, list[Line]]:
    """The closed outline `pieces` clipped to ``u . x <= c``, and the chords on ``u . x = c`` closing its gaps."""
    u = np.asarray(u, dtype=float)
    kept = [part for piece in pieces for part in piece.clip(u, c)]
    closed, chords = [], []
    for i, piece in enumerate(kept):
        closed.append(piece)
        nxt = kept[(i + 1) % len(kept)]
        gap = np.subtract(piece.end, nxt.start)
        if np.any(np.abs(gap) > _ON_CUT * (1 + np.abs(piece.end))):  # not a rounding gap
            chords.append(Line(piece.end, nxt.start))
            closed.append(chords[-1])
    return closed, chords


@dataclass(frozen=True)
class Region:
    """Integrals of a region in the tank frame: area (m^2), first moments (m^3), second moments (m^4)."""

    area: float
    first: np.ndarray   # (int y, int z)
    second: np.ndarray  # (int y^2, int z^2, int y z)

    @property
    def centroid(self) -> np.ndarray:
        """(y, z) of the centroid, m."""
        return self.first / self.area

    @property
    def polar_moment(self) -> float:
        """Polar second moment about O, int (y^2 + z^2) dA, m^4."""
        return float(self.second[0] + self.second[1])


def _region(pieces: Sequence, scale: np.ndarray) -> Region:
    """Region integrals of a closed reference outline mapped by ``x = scale * xi``."""
    lines = np.array([(*p.start, *p.end) for p in pieces if isinstance(p, Line)]).reshape(-1, 4)
    total = sum((p.integrals() for p in pieces if isinstance(p, Arc)), np.zeros(6))
    if lines.size:  # every segment at once: 3-point Gauss-Legendre, exact for the cubic integrands
        y = lines[:, :1] + (lines[:, 2:3] - lines[:, :1]) * _GAUSS_S
        z = lines[:, 1:2] + (lines[:, 3:4] - lines[:, 1:2]) * _GAUSS_S
        dy, dz = np.broadcast_to(lines[:, 2:3] - lines[:, :1], y.shape), np.broadcast_to(
            lines[:, 3:4] - lines[:, 1:2], y.shape)
        total = total + np.einsum("qnk,k->q", _line_integrands(y, z, dy, dz), _GAUSS_W)
    sy, sz = scale
    factors = np.array([sy * sz, sy**2 * sz, sy * sz**2, sy**3 * sz, sy * sz**3, sy**2 * sz**2])
    v = total * factors
    return Region(float(v[0]), v[1:3], v[3:6])


@dataclass(frozen=True)
class Chamber:
    """Liquid in one chamber at one fill: region integrals and the free surface (level case)."""

    region: Region
    surface: np.ndarray  # [y_left, y_right] pairs of the free-surface chords, m, shape (n, 2)

    @property
    def surface_width(self) -> float:
        """Free-surface width, m."""
        return float(np.sum(self.surface[:, 1] - self.surface[:, 0]))

    @property
    def surface_inertia(self) -> float:
        """Second moment of the free-surface line about its own centre, int (y - y_s)^2 dy, m^3."""
        m0 = self.surface_width
        if m0 == 0:
            return 0.0
        m1 = np.sum(self.surface[:, 1] ** 2 - self.surface[:, 0] ** 2) / 2
        m2 = np.sum(self.surface[:, 1] ** 3 - self.surface[:, 0] ** 3) / 3
        return float(m2 - m1**2 / m0)


@dataclass(frozen=True)
class Section:
    """A tank cross-section: reference outline (CCW pieces), scaling to the tank frame, compartment walls."""

    shape: str
    pieces: tuple
    scale: tuple[float, float] = (1.0, 1.0)
    compartments: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        lo, hi = self.extent(0)
        for i, y in enumerate(self.compartments):
            if not lo < y < hi:
                raise ValueError(f"compartments[{i}] = {y!r} m: the wall is outside the section "
                                 f"(lateral extent {lo:.6g} to {hi:.6g} m)")
        if list(self.compartments) != sorted(set(self.compartments)):
            raise ValueError(f"compartments = {list(self.compartments)!r}: wall positions must increase strictly")

    # -- outline --------------------------------------------------------------------------------------
    def _physical(self, xi: np.ndarray) -> np.ndarray:
        return xi * np.asarray(self.scale)[:, None]

    def _reference_normal(self, u: np.ndarray) -> np.ndarray:
        return np.asarray(u, dtype=float) * np.asarray(self.scale)

    def extent(self, axis: int) -> tuple[float, float]:
        """Smallest and largest tank-frame coordinate (0: y, 1: z) of the outline, m."""
        pts = self._physical(np.concatenate([p.extremes() for p in self.pieces], axis=1))[axis]
        return float(pts.min()), float(pts.max())

    @property
    def height(self) -> float:
        """Section height (bottom at z = 0), m."""
        return self.extent(1)[1]

    @property
    def area(self) -> float:
        """Cross-section area, m^2."""
        return _region(self.pieces, np.asarray(self.scale)).area

    def outline(self, n: int = 64) -> np.ndarray:
        """Tank-frame outline points, counter-clockwise, `n` per arc and the vertices of segments, shape (2, m)."""
        pts = [p.point(np.linspace(p.t0, p.t1, n, endpoint=False)) if isinstance(p, Arc) else p.point([0.0])
               for p in self.pieces]
        return self._physical(np.concatenate(pts, axis=1))

    def chambers(self) -> list[list]:
        """Reference outlines of the chambers, left to right."""
        walls = [-np.inf, *self.compartments, np.inf]
        out = []
        for lo, hi in pairwise(walls):
            pieces = list(self.pieces)
            if np.isfinite(lo):
                pieces = clip(pieces, self._reference_normal([-1.0, 0.0]), -lo)[0]
            if np.isfinite(hi):
                pieces = clip(pieces, self._reference_normal([1.0, 0.0]), hi)[0]
            out.append(pieces)
        return out

    # -- level liquid ---------------------------------------------------------------------------------
    def liquid(self, fill: float) -> list[Chamber]:
        """Liquid of every chamber at `fill` (depth / height), surface level ``z = fill * height``."""
        return [self.chamber_liquid(pieces, fill) for pieces in self.chambers()]

    def chamber_liquid(self, pieces: Sequence, fill: float) -> Chamber:
        """Liquid of the chamber outline `pieces` (reference coordinates, :meth:`chambers`) at `fill`."""
        level = float(fill) * self.height / self.scale[1]
        u = np.array([0.0, 1.0])
        clipped, chords = clip(pieces, u, level) if 0 < fill < 1 else (list(pieces) if fill else [], [])
        # a chord runs right to left (counter-clockwise, liquid below): [y_end, y_start] = [left, right]
        ys = np.array([[p.end[0], p.start[0]] for p in chords]).reshape(-1, 2) * self.scale[0]
        return Chamber(_region(clipped, np.asarray(self.scale)), ys)

    def liquid_area(self, fill: ArrayLike) -> np.ndarray:
        """Liquid cross-section area, m^2."""
        return _map(fill, lambda f: sum(c.region.area for c in self.liquid(f)))

    def fill_from_area(self, area: ArrayLike) -> np.ndarray:
        """Fill whose liquid area is `area` (m^2): inverse of :meth:`liquid_area` (monotone; Brent to rounding)."""
        a = np.asarray(area, dtype=float)
        total = self.area
        if np.any(~np.isfinite(a) | (a < 0) | (a > total * (1 + 1e-12))):
            raise ValueError(f"area must lie in [0, {total:.6g}] m^2 (the section area)")
        return np.vectorize(lambda x: 0.0 if x <= 0 else 1.0 if x >= total else brentq(
            lambda f: float(self.liquid_area(f)) - x, 0.0, 1.0, xtol=1e-15, rtol=4 * np.finfo(float).eps),
            otypes=[float])(a)

    def centroid_height(self, fill: ArrayLike) -> np.ndarray:
        """Height of the liquid centroid above the bottom, m."""
        return _map(fill, lambda f: _combined(self.liquid(f))[1] if f > 0 else 0.0)

    def free_surface_width(self, fill: ArrayLike) -> np.ndarray:
        """Total free-surface width over the chambers, m."""
        return _map(fill, lambda f: sum(c.surface_width for c in self.liquid(f)))

    def polar_moment_about_bottom(self, fill: ArrayLike) -> np.ndarray:
        """Polar second moment of the liquid area about O, m^4 (times rho L: the rigid-liquid roll inertia)."""
        return _map(fill, lambda f: sum(c.region.polar_moment for c in self.liquid(f)))

    # -- liquid under tilted gravity -------------------------------------------------------------------
    def tilted_chambers(self, fill: float, angle: float) -> list[Region]:
        """Liquid of each chamber re-levelled normal to gravity tilted by `angle` (rad, toward +y), same area.

        The free surface of a chamber is the line ``u . x = c`` with ``u = (-sin angle, cos angle)``; `c`
        solves ``A_chamber(c) = A_chamber(level)`` (monotone in c; Brent's method to rounding).
        """
        u = np.array([-np.sin(angle), np.cos(angle)])
        ur = self._reference_normal(u)
        out = []
        for pieces, level in zip(self.chambers(), self.liquid(fill)):
            target = level.region.area
            xs = self._physical(np.concatenate([p.extremes(ur) for p in pieces], axis=1))
            lo, hi = float(np.min(u @ xs)), float(np.max(u @ xs))
            if target <= 0 or fill >= 1:
                out.append(level.region)
                continue
            c = brentq(lambda c, pieces=pieces, target=target: self._clipped(pieces, ur, c).area - target, lo, hi,
                       xtol=4e-16 * (hi - lo), rtol=4 * np.finfo(float).eps)
            out.append(self._clipped(pieces, ur, c))
        return out

    def _clipped(self, pieces: Sequence, u_reference: np.ndarray, c: float) -> Region:
        return _region(clip(pieces, u_reference, c)[0], np.asarray(self.scale))

    def tilted_liquid_centroid(self, fill: ArrayLike, angle: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Lateral and vertical liquid centroid (m, from O, tank frame) under gravity tilted by `angle`.

        Same conventions as :meth:`sloshride.tank.Tank.tilted_liquid_centroid`: `angle` is the tilt of the
        effective gravity from the tank vertical, rad, positive toward +y; each chamber re-levels at
        constant area (:meth:`tilted_chambers`). `fill` and `angle` broadcast.
        """
        f, a = np.broadcast_arrays(np.asarray(fill, dtype=float), np.asarray(angle, dtype=float))
        out = np.zeros((2, *f.shape))
        for idx in np.ndindex(f.shape):
            if f[idx] == 0:
                out[(slice(None), *idx)] = (0.0, 0.0) if not self.compartments else np.nan
                continue
            out[(slice(None), *idx)] = _combined([Chamber(r, np.zeros((0, 2)))
                                                  for r in self.tilted_chambers(float(f[idx]), float(a[idx]))])
        return out[0], out[1]

    def mirrored_chambers(self) -> list[int | None]:
        """For each chamber the index of an earlier chamber it mirrors (y -> -y), or None."""
        outlines = [np.sort(self._physical(np.concatenate([p.extremes() for p in ch], axis=1)), axis=1)
                    for ch in self.chambers()]
        out: list[int | None] = []
        for i, pts in enumerate(outlines):
            mirror = np.array([-pts[0], pts[1]])
            match = [j for j in range(i) if outlines[j].shape == pts.shape and np.allclose(
                np.sort(mirror, axis=1), outlines[j], rtol=0, atol=1e-12 * self.height)
                and np.isclose(_region(self.chambers()[j], np.asarray(self.scale)).area,
                               _region(self.chambers()[i], np.asarray(self.scale)).area, rtol=1e-12)]
            out.append(match[0] if match else None)
        return out


def _combined(chambers: Sequence[Chamber]) -> np.ndarray:
    area = sum(c.region.area for c in chambers)
    return np.sum([c.region.first for c in chambers], axis=0) / area


def _map(fill: ArrayLike, fn) -> np.ndarray:
    f = np.asarray(fill, dtype=float)
    if np.any(~np.isfinite(f) | (f < 0) | (f > 1)):
        raise ValueError(f"fill must lie in [0, 1] (liquid depth / section height), got {fill!r}")
    return np.vectorize(lambda x: float(fn(float(x))), otypes=[float])(f)


# -- constructors --------------------------------------------------------------------------------------
def circular(radius: float, compartments: Sequence[float] = ()) -> Section:
    """Circle of `radius`, centre (0, R)."""
    return Section("circular", (Arc((0.0, 1.0), 1.0, -np.pi / 2, 3 * np.pi / 2),), (radius, radius),
                   tuple(compartments))


def elliptical(width: float, height: float, compartments: Sequence[float] = ()) -> Section:
    """Ellipse of semi-axes a = width/2 (lateral), b = height/2, centre (0, b): the unit circle scaled."""
    return Section("elliptical", (Arc((0.0, 1.0), 1.0, -np.pi / 2, 3 * np.pi / 2),), (width / 2, height / 2),
                   tuple(compartments))


def rounded_rectangle(width: float, height: float, corner_radius: float,
                      compartments: Sequence[float] = ()) -> Section:
    """Rectangle width x height, corners rounded by quarter circles of `corner_radius` (<= min(width, height)/2)."""
    a, h, r = width / 2, height, corner_radius
    corners = [((a - r, r), -np.pi / 2), ((a - r, h - r), 0.0), ((-a + r, h - r), np.pi / 2), ((-a + r, r), np.pi)]
    arcs = [Arc(centre, r, t0, t0 + np.pi / 2) for centre, t0 in corners]
    pieces: list = []
    for arc, nxt in zip(arcs, arcs[1:] + arcs[:1]):
        if r > 0:
            pieces.append(arc)
        if arc.end != nxt.start and not np.allclose(arc.end, nxt.start, rtol=0, atol=1e-15 * max(a, h)):
            pieces.append(Line(arc.end, nxt.start))
    return Section("rounded_rectangle", tuple(pieces), (1.0, 1.0), tuple(compartments))


def polygon(vertices: Sequence[Sequence[float]], compartments: Sequence[float] = ()) -> Section:
    """Simple polygon through `vertices` [[y, z], ...] (tank frame, m; the lowest at z = 0), either orientation."""
    v = np.asarray(vertices, dtype=float)
    if v.ndim != 2 or v.shape[1] != 2 or v.shape[0] < 3 or not np.all(np.isfinite(v)):
        raise ValueError("vertices must be a list of at least 3 [y, z] pairs of finite numbers (m)")
    if (crossing := _self_intersection(v)) is not None:
        raise ValueError(f"vertices: the polygon intersects itself (edges {crossing[0]} and {crossing[1]}, "
                         "counted from 0 = vertices[0]-vertices[1])")
    if abs(v[:, 1].min()) > 0:
        raise ValueError("vertices: the lowest vertex must be at z = 0 (the tank bottom O), "
                         f"got {float(v[:, 1].min())!r} m")
    signed = 0.5 * np.sum(v[:, 0] * np.roll(v[:, 1], -1) - np.roll(v[:, 0], -1) * v[:, 1])
    if signed == 0:
        raise ValueError("vertices: the polygon has zero area")
    if signed < 0:
        v = v[::-1]
    pts = [tuple(map(float, p)) for p in v]
    return Section("polygon", tuple(Line(p, q) for p, q in zip(pts, pts[1:] + pts[:1])), (1.0, 1.0),
                   tuple(compartments))


def _self_intersection(v: np.ndarray) -> tuple[int, int] | None:
    """First pair of non-adjacent edges that cross or touch (or a zero-length edge), or None."""
    n = len(v)
    p, q = v, np.roll(v, -1, axis=0)
    zero = np.flatnonzero(np.all(p == q, axis=1))
    if zero.size:
        return (int(zero[0]), int((zero[0] + 1) % n))

    def orient(a, b, c):  # sign of the cross product (b - a) x (c - a), broadcast over edge pairs
        return np.sign((b[..., 0] - a[..., 0]) * (c[..., 1] - a[..., 1])
                       - (b[..., 1] - a[..., 1]) * (c[..., 0] - a[..., 0]))

    def within(a, b, c):  # c in the bounding box of segment ab
        return np.all((np.minimum(a, b) <= c) & (c <= np.maximum(a, b)), axis=-1)

    P1, P2, Q1, Q2 = p[:, None], q[:, None], p[None, :], q[None, :]
    d1, d2, d3, d4 = orient(Q1, Q2, P1), orient(Q1, Q2, P2), orient(P1, P2, Q1), orient(P1, P2, Q2)
    hit = ((d1 * d2 < 0) & (d3 * d4 < 0)) | ((d1 == 0) & within(Q1, Q2, P1)) | ((d2 == 0) & within(Q1, Q2, P2)) \
        | ((d3 == 0) & within(P1, P2, Q1)) | ((d4 == 0) & within(P1, P2, Q2))
    i, j = np.triu_indices(n, 2)
    keep = ~((i == 0) & (j == n - 1))  # adjacent through the closing vertex
    i, j = i[keep], j[keep]
    bad = np.flatnonzero(hit[i, j])
    return (int(i[bad[0]]), int(j[bad[0]])) if bad.size else None


def from_config(block: Mapping, *, key: str = "tank") -> Section:
    """The section of a config block (`tank` or a `shapes.sections` entry); errors name ``key.<field>``."""
    problems = config_problems(block, key=key)
    if problems:
        raise ValueError("; ".join(problems))
    return _build(block)


def _build(block: Mapping) -> Section:
    shape, walls = block.get("shape", "circular"), [float(w) for w in block.get("compartments") or []]
    if shape == "circular":
        return circular(block["radius"], walls)
    if shape == "elliptical":
        return elliptical(block["width"], block["height"], walls)
    if shape == "rounded_rectangle":
        return rounded_rectangle(block["width"], block["height"], block["corner_radius"], walls)
    return polygon(block["vertices"], walls)


def config_problems(block: Mapping, *, key: str = "tank") -> list[str]:
    """Problems of a section block the schema cannot see: keys that do not belong to the shape, corner radius,
    a self-intersecting polygon, a wall outside the section. Each names ``key.<field>``."""
    shape = block.get("shape", "circular")
    if shape not in SHAPES:
        return [f"{key}.shape = {shape!r} is not known; allowed: {', '.join(SHAPES)}"]
    needed = SHAPES[shape]
    problems = [f"{key}.{k}: required for shape {shape!r}" for k in needed if block.get(k) is None]
    others = {k for keys in SHAPES.values() for k in keys} - {"radius"} - set(needed)  # radius has a default
    problems += [f"{key}.{k}: not a key of shape {shape!r} (it takes {', '.join(needed)})"
                 for k in sorted(others) if block.get(k) is not None]
    if shape == "rounded_rectangle" and not problems:
        limit = min(block["width"], block["height"]) / 2
        if not 0 <= block["corner_radius"] <= limit:
            problems.append(f"{key}.corner_radius = {block['corner_radius']!r} must lie in [0, min(width, height)/2]"
                            f" = [0, {limit!r}] m")
    if not problems:
        try:
            _build(block)
        except ValueError as err:  # messages start with the field: "vertices: ..." or "compartments[i] = ..."
            problems.append(f"{key}.{err}")
    return problems


def config_checks(config: Mapping, source: str) -> list[str]:
    """Cross-key checks of ``tank`` and ``shapes.sections.*`` for :func:`sloshride.config_checks.validate`.

    Any section of :data:`SHAPES` (and compartments) is a valid ``tank``; what a non-circular tank excludes
    (the paper's circular-tank sources, the coupled CFD reference) is checked in
    :func:`sloshride.config_checks.validate`.
    """
    problems = [f"{source}: {p}" for p in config_problems(config["tank"], key="tank")]
    for name, entry in config.get("shapes", {}).get("sections", {}).items():
        problems += [f"{source}: {p}" for p in config_problems(_entry_block(entry), key=f"shapes.sections.{name}")]
    return problems


def _entry_block(entry: Mapping) -> dict:
    """A `shapes.sections` entry as a section block: without equal_area; a circle without radius has radius 1."""
    block = {k: v for k, v in entry.items() if k != "equal_area"}
    if block.get("shape", "circular") == "circular":
        block.setdefault("radius", 1.0)
    return block


def comparison_block(entry: Mapping, area: float) -> dict:
    """The section block of a `shapes.sections` entry, scaled about O to cross-section `area` (m^2) when
    ``equal_area`` (default true): every length (radius, width, height, corner radius, vertices, wall
    positions) times ``sqrt(area / A_entry)``."""
    block = _entry_block(entry)
    if not entry.get("equal_area", True):
        return block
    k = float(np.sqrt(area / from_config(block, key="shapes.sections").area))
    out = {key: (value * k if key in ("radius", "width", "height", "corner_radius") and value is not None
                 else value) for key, value in block.items()}
    if block.get("vertices") is not None:
        out["vertices"] = [[k * y, k * z] for y, z in block["vertices"]]
    out["compartments"] = [k * w for w in block.get("compartments") or []]
    return out

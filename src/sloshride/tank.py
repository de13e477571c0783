"""Geometry of a partly filled horizontal circular cylinder.

The fill level is the paper's ``h_f / 2R`` (Table 1): the liquid *depth* as a
fraction of the diameter, not a volume fraction. Every function here takes
that fraction. Heights are measured upwards from the bottom of the tank
(the point about which the paper reports moments), lateral positions from
the vertical through the centre.

The cross-section occupied by the liquid is a circular segment of central
angle ``theta = 2 acos((R - H) / R)`` for depth ``H``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike

from sloshride import section as sections


def check_fill(fill: ArrayLike, *, closed: bool = True, name: str = "fill") -> np.ndarray:
    """Return `fill` as an array, raising ``ValueError`` if it leaves [0, 1].

    With ``closed=False`` the end points 0 and 1 are rejected too (a
    sloshing problem needs a free surface).
    """
    f = np.asarray(fill, dtype=float)
    bad = ~np.isfinite(f) | (f < 0) | (f > 1) if closed else ~np.isfinite(f) | (f <= 0) | (f >= 1)
    if np.any(bad):
        allowed = "[0, 1]" if closed else "(0, 1), end points excluded"
        raise ValueError(f"{name}={f[bad].ravel()[0]!r} is outside the allowed range {allowed} "
                         "(fill is liquid depth / tank height)")
    return f


def depth(fill: ArrayLike, radius: float) -> np.ndarray:
    """Liquid depth H = 2 R F in m for fill fraction F."""
    return 2.0 * radius * check_fill(fill)


def central_angle(fill: ArrayLike) -> np.ndarray:
    """Central angle of the liquid segment, theta = 2 acos(1 - 2F), rad."""
    return 2.0 * np.arccos(1.0 - 2.0 * check_fill(fill))


def segment_area(fill: ArrayLike, radius: float) -> np.ndarray:
    """Cross-section area of the liquid, m^2 (audit's corrected Eq. 11).

    ``A = R^2 acos((R-H)/R) - (R-H) sqrt(2RH - H^2)``, equivalently
    ``A = R^2 (theta - sin theta) / 2``.

    >>> round(float(segment_area(0.5, 1.0)), 6) == round(np.pi / 2, 6)
    True
    """
    theta = central_angle(fill)
    return 0.5 * radius**2 * (theta - np.sin(theta))


def fill_from_area(area: ArrayLike, radius: float) -> np.ndarray:
    """Inverse of :func:`segment_area`: the fill whose liquid cross-section is `area` (m^2).

    Solves ``theta - sin theta = 2 A / R^2`` (monotone in theta on [0, 2 pi]) by
    vectorised bisection to machine precision, then ``F = (1 - cos(theta/2)) / 2``.
    """
    c = 2.0 * np.asarray(area, dtype=float) / radius**2
    if np.any(~np.isfinite(c) | (c < 0) | (c > 2 * np.pi * (1 + 1e-12))):
        raise ValueError(f"area must lie in [0, pi R^2] = [0, {np.pi * radius**2:.6g}] m^2")
    lo, hi = np.zeros_like(c), np.full_like(c, 2 * np.pi)
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        below = mid - np.sin(mid) < c
        lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
    return (1.0 - np.cos(0.25 * (lo + hi))) / 2


def liquid_mass(fill: ArrayLike, radius: float, length: float, density: float) -> np.ndarray:
    """Liquid mass m = rho L A(F), kg (replaces the paper's garbled Eq. 11)."""
    return density * length * segment_area(fill, radius)


def centroid_height(fill: ArrayLike, radius: float) -> np.ndarray:
    """Height of the liquid's centre of mass above the tank bottom, m.

    The centroid of a segment lies ``d = 4 R sin^3(theta/2) / (3 (theta - sin theta))``
    below the centre; the height above the bottom is ``R - d``. The limit
    F -> 0 is 0 (returned exactly); F = 1 gives R.
    """
    theta = central_angle(fill)
    with np.errstate(invalid="ignore", divide="ignore"):
        d = 4.0 * radius * np.sin(theta / 2) ** 3 / (3.0 * (theta - np.sin(theta)))
    return np.where(theta > 0, radius - d, 0.0)


def free_surface_width(fill: ArrayLike, radius: float) -> np.ndarray:
    """Width of the free surface, 2 sqrt(2RH - H^2) = 2 R sin(theta/2), m."""
    return 2.0 * radius * np.sin(central_angle(fill) / 2)


def polar_moment_about_bottom(fill: ArrayLike, radius: float) -> np.ndarray:
    """Polar second moment of the segment area about the tank bottom, m^4.

    About the circle centre, sector minus the triangle with its apex at the
    centre: ``J_c = R^4 theta / 4 - R^4 (c^3 s + c s^3 / 3) / 2`` with
    ``c = cos(theta/2)``, ``s = sin(theta/2)`` (the triangle term changes sign
    by itself when the segment passes half fill). Moved to the bottom point
    through the centroid (distance d below the centre):
    ``J_b = J_c + A R^2 - 2 A R d``. Full tank: ``3 pi R^4 / 2``.
    """
    theta = central_angle(fill)
    c, s = np.cos(theta / 2), np.sin(theta / 2)
    area = segment_area(fill, radius)
    j_centre = radius**4 * theta / 4 - radius**4 * (c**3 * s + c * s**3 / 3) / 2
    d = radius - centroid_height(fill, radius)
    return j_centre + area * radius**2 - 2 * area * radius * d


@dataclass(frozen=True)
class Tank:
    """A horizontal cylinder: radius and length in m, liquid density in kg/m^3.

    The section is circular (of `radius`) unless `shape` names another one of :mod:`sloshride.section`
    (``width``, ``height``, ``corner_radius``, ``vertices`` as in config ``tank.*``; ``compartments`` are
    wall positions, m). ``None`` (the default of every section key here) is the circular section; the
    config's defaults are in the schema. For another shape the geometry methods use :attr:`section` and
    `radius` is not used by them.
    """

    radius: float
    length: float
    density: float
    shape: str | None = None
    width: float | None = None
    height: float | None = None
    corner_radius: float | None = None
    vertices: list | None = None
    compartments: list | None = None

    def __post_init__(self) -> None:
        for name in ("radius", "length", "density"):
            value = getattr(self, name)
            if not np.isfinite(value) or value <= 0:
                raise ValueError(f"tank.{name} must be a positive number, got {value!r}")
        if not self.circular:
            _ = self.section  # validates the section keys (errors name tank.<key>)

    @property
    def circular(self) -> bool:
        """True for the circular section without compartments (the closed forms of this module apply)."""
        return (self.shape or "circular") == "circular" and not self.compartments

    @cached_property
    def section(self) -> sections.Section:
        """The cross-section (:mod:`sloshride.section`) built from the section keys."""
        keys = {k: getattr(self, k) for k in sections.SECTION_KEYS}
        return sections.from_config({**keys, "shape": self.shape or "circular"})

    @property
    def axis_height(self) -> float:
        """Height of the section's centre above the bottom, m: the axis of a circular (R) or elliptical tank,
        the mid-height of any other section."""
        return float(self.radius) if self.circular else 0.5 * self.section.height

    def with_section(self, entry: Mapping) -> Tank:
        """This tank's length and density with the section of a ``shapes.sections`` entry, scaled to this
        tank's cross-section area when the entry is ``equal_area`` (:func:`sloshride.section.comparison_block`)."""
        area = self.section.area if not self.circular else float(np.pi * self.radius**2)
        block = sections.comparison_block(entry, area)
        return Tank(block.get("radius", self.radius), self.length, self.density,
                    **{k: block.get(k) for k in sections.SECTION_KEYS if k != "radius"})

    def depth(self, fill: ArrayLike) -> np.ndarray:
        """Liquid depth in m."""
        if not self.circular:
            return check_fill(fill) * self.section.height
        return depth(fill, self.radius)

    def liquid_mass(self, fill: ArrayLike) -> np.ndarray:
        """Liquid mass in kg."""
        if not self.circular:
            return self.density * self.length * self.section.liquid_area(check_fill(fill))
        return liquid_mass(fill, self.radius, self.length, self.density)

    def fill_from_mass(self, mass: ArrayLike) -> np.ndarray:
        """Fill fraction holding the liquid `mass` (kg)."""
        if not self.circular:
            return self.section.fill_from_area(np.asarray(mass, dtype=float) / (self.density * self.length))
        return fill_from_area(np.asarray(mass, dtype=float) / (self.density * self.length), self.radius)

    def centroid_height(self, fill: ArrayLike) -> np.ndarray:
        """Liquid centre-of-mass height above the bottom, m."""
        if not self.circular:
            return self.section.centroid_height(check_fill(fill))
        return centroid_height(fill, self.radius)

    def free_surface_width(self, fill: ArrayLike) -> np.ndarray:
        """Free-surface width, m."""
        if not self.circular:
            return self.section.free_surface_width(check_fill(fill))
        return free_surface_width(fill, self.radius)

    def rigid_roll_inertia(self, fill: ArrayLike) -> np.ndarray:
        """Roll inertia of the liquid frozen as a rigid body, about the tank bottom, kg m^2."""
        if not self.circular:
            return self.density * self.length * self.section.polar_moment_about_bottom(check_fill(fill))
        return self.density * self.length * polar_moment_about_bottom(fill, self.radius)

    def tilted_liquid_centroid(self, fill: ArrayLike, angle: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Centroid of the liquid whose free surface is normal to an effective gravity tilted by `angle`, m.

        Tank frame: y lateral (positive towards the tank's +y side), z up along the tank's vertical, origin
        the tank's bottom centre O. `angle` (rad) is the tilt of the effective gravity from the tank's
        downward vertical, positive towards +y: gravity along ``(sin angle, -cos angle)``. In a circular
        section the liquid segment turns rigidly about the tank axis ``(0, R)``, so its centroid stays at the
        distance ``d = R - h_c(F)`` from the axis and lies on the effective gravity's line through it:

            y_c = d sin(angle),    z_c = R - d cos(angle)

        exact at any angle (no small-slosh assumption). ``angle = 0`` gives ``(0, h_c)``; half fill has
        ``d = 4 R / (3 pi)``; a full tank (``d = 0``) does not shift. Returns ``(y_c, z_c)``. Any other section
        (or compartments): :meth:`sloshride.section.Section.tilted_liquid_centroid`, each chamber re-levelled.
        """
        if not self.circular:
            return self.section.tilted_liquid_centroid(fill, angle)
        d = self.radius - self.centroid_height(fill)
        a = np.asarray(angle, dtype=float)
        return d * np.sin(a), self.radius - d * np.cos(a)


def tank_with_section(config: Mapping, section: str | None, *, key: str) -> Tank:
    """`tank` of a config, or `tank` with the section of its ``shapes.sections`` entry `section`
    (:meth:`Tank.with_section`); a name that is not a key raises ``ValueError`` naming `key` and the allowed."""
    tank = Tank(**config["tank"])
    if section is None:
        return tank
    sections = config.get("shapes", {}).get("sections", {})
    if section not in sections:
        raise ValueError(f"{key} = {section!r} is not a key of shapes.sections; allowed: {', '.join(sections)}")
    return tank.with_section(sections[section])

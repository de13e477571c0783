"""OpenFOAM interFoam case for the tank cross-section (paper Section 2.1).

The paper's raw moment histories come from ANSYS Fluent (VOF, 2D
cross-section). This module writes the open equivalent: a 2D (one cell
thick, front/back ``empty``) interFoam case of the circular tank, water and
air, liquid depth ``2 R F``, excited in the tank frame by a tabulated lateral
acceleration (``tabulatedAccelerationSource``: the solver uses the effective
gravity ``g - a(t)``) or, with the ``motion`` excitation, by a general planar
rigid motion (linear acceleration, roll rate and roll acceleration about the
mesh origin O; table from `sloshride.coupling.motion.motion_table`, what OpenFOAM does
with it in docs/model/coupled.md).

Geometry: OpenFOAM ``x`` is the slab (tank length) direction, ``y`` lateral,
``z`` up; the origin O is the bottom centre of the tank, so the circle's
centre is at ``z = R``. The mesh is a blockMesh O-grid (a central square and
four arc blocks). An elliptical section (``CaseSpec.stretch``) is the exact
affine image of that circle's mesh: ``transformPoints -scale (1 s_y s_z)``
about O maps every wall point onto the ellipse of semi-axes ``(s_y R, s_z R)``
(the same map as `sloshride.section.elliptical`, a scaled circle). A central
compartment wall (``CaseSpec.walls = (0.0,)``, a ``compartments: [0.0]`` section)
is the plane of mesh faces at ``y = 0`` (the O-grid has one when its divisions
``n`` are even) made a wall by ``topoSet`` (the faces, as a face zone) and
``createBaffles`` (both sides added to the ``walls`` patch, so the forces
include the pressure on the wall). Every other section - a rounded
rectangle, a polygon, walls anywhere (``CaseSpec.section``) - is meshed by
gmsh (`sloshride.cfd.section_mesh`), its walls made baffles the same way.

Dynamic similarity (``Similarity``). interFoam at lab scale is unstable with
this build on non-orthogonal meshes (see docs/model/cfd.md), so the case is
run at geometric scale ``s``: lengths ``x s``, time ``x sqrt(s)``, kinematic
viscosities ``x s^1.5``, accelerations and densities unchanged. The Froude
number ``a T^2 / L`` and the Reynolds number ``L^2 / (nu T)`` are then those
of the physical tank, so (without surface tension, which the case omits)
the scaled flow is the physical one in scaled units, exactly.
"""

from __future__ import annotations

import math
import os
import shutil
import subprocess
import time
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import brentq

from sloshride import GRAVITY, config
from sloshride import section as sections
from sloshride.cfd import section_mesh
from sloshride.slosh.excitation import harmonic_acceleration, step_acceleration
from sloshride.tank import Tank, check_fill, tank_with_section

#: Lateral-only excitations with a built-in table (``rest``: no acceleration, a check case).
LATERAL_EXCITATIONS = ("step", "harmonic", "rest")
#: Excitations a case can be driven by: the lateral ones and ``motion``, a general planar
#: rigid motion given as a table (`MOTION_COLUMNS`; see `motion_rows` and docs/model/coupled.md).
EXCITATIONS = LATERAL_EXCITATIONS + ("motion",)
#: Columns of a ``motion`` table (physical units): time, linear acceleration (the tank frame's
#: ``g0 - g_eff``, see `sloshride.coupling.motion.motion_table`), angular velocity, angular acceleration.
MOTION_COLUMNS = ("t", "ax", "ay", "az", "wx", "wy", "wz", "dwx", "dwy", "dwz")

#: Default shell file that puts the OpenFOAM environment in place (Debian's v1912).
FOAM_BASHRC = "/usr/share/openfoam/etc/bashrc"

#: Domain decomposition of parallel runs: ``simple``, equal-count horizontal slices (along
#: z; the case is one cell thick in x). Not ``scotch``: Debian's v1912 resolves it to its
#: dummy library and fails. Not slices along y: the cut at y = 0 would run along the
#: central vertical sampling line, whose points both neighbouring ranks then report.
DECOMPOSITION_METHOD = "simple"


# --------------------------------------------------------------------------- similarity
@dataclass(frozen=True)
class Similarity:
    """Froude-Reynolds similarity between the physical tank and the scaled case.

    With geometric scale ``s`` (model length = ``s`` x physical length) and
    gravity and density unchanged, equal Froude numbers give the time scale
    ``sqrt(s)`` and equal Reynolds numbers the viscosity scale ``s^1.5``.
    Pressure (``rho g z``) then scales by ``s``, a force on a slab whose
    thickness is also scaled by ``s`` by ``s^3`` (``s^2`` per unit
    thickness), a moment by ``s^4`` (``s^3`` per unit thickness).
    """

    scale: float

    def __post_init__(self) -> None:
        if not np.isfinite(self.scale) or self.scale <= 0:
            raise ValueError(f"scale={self.scale!r} must be a positive number")

    def length(self, x: ArrayLike) -> np.ndarray:
        """Model length of physical length ``x``."""
        return np.asarray(x, dtype=float) * self.scale

    def time(self, t: ArrayLike) -> np.ndarray:
        """Model time of physical time ``t``."""
        return np.asarray(t, dtype=float) * math.sqrt(self.scale)

    def viscosity(self, nu: ArrayLike) -> np.ndarray:
        """Model kinematic viscosity of physical ``nu``."""
        return np.asarray(nu, dtype=float) * self.scale**1.5

    def force_factor(self, *, per_unit_thickness: bool = False) -> float:
        """Model force / physical force: ``s^3`` (slab scaled too) or ``s^2`` per unit thickness."""
        return self.scale ** (2 if per_unit_thickness else 3)

    def moment_factor(self, *, per_unit_thickness: bool = False) -> float:
        """Model moment / physical moment: ``s^4`` or ``s^3`` per unit thickness."""
        return self.scale ** (3 if per_unit_thickness else 4)


# --------------------------------------------------------------------------- excitation
# step_acceleration (Eq. 14) and harmonic_acceleration (Eq. 15) live in sloshride.excitation; the table below
# gives the step's end node the step value (include_end=True), as interFoam samples the end of each step.


def openfoam_spline(x: ArrayLike, xs: ArrayLike, ys: ArrayLike) -> np.ndarray:
    """Value of a table as OpenFOAM's ``interpolateSplineXY`` reads it.

    A Catmull-Rom cubic in the table *index* (node spacing ignored) through
    ``ys[lo-1..hi+1]`` on the interval ``xs[lo] < x <= xs[hi]``, end values
    extended linearly (``y_{-1} = 2 y_0 - y_1``), constant outside the table.
    It passes through every node, reproduces constants exactly, and rings
    on the three intervals around a jump: a table with a discontinuity is
    exact at the solver's sample times only if no sample falls there.
    """
    xs = np.asarray(xs, dtype=float)
    ys = np.asarray(ys, dtype=float)
    x = np.atleast_1d(np.asarray(x, dtype=float))
    n = xs.size
    hi = np.clip(np.searchsorted(xs, x, side="left"), 1, n - 1)
    lo = hi - 1
    y1, y2 = ys[lo], ys[hi]
    y0 = np.where(lo == 0, 2 * y1 - y2, ys[np.maximum(lo - 1, 0)])
    y3 = np.where(hi + 1 == n, 2 * y2 - y1, ys[np.minimum(hi + 1, n - 1)])
    mu = (x - xs[lo]) / (xs[hi] - xs[lo])
    value = 0.5 * (2 * y1 + mu * (-y0 + y2 + mu * (2 * y0 - 5 * y1 + 4 * y2 - y3
                                                   + mu * (-y0 + 3 * y1 - 3 * y2 + y3))))
    return np.where(x <= xs[0], ys[0], np.where(x >= xs[-1], ys[-1], value))


def acceleration_table(excitation: str, *, end_time: float, acceleration: float = 0.0,
                       duration: float = 0.0, amplitude: float = 0.0, frequency: float = 1.0,
                       step_spacing: float = 1e-4, points_per_period: int = 200
                       ) -> tuple[np.ndarray, np.ndarray]:
    """Physical-time table ``(t, a)`` of the lateral acceleration over ``[0, end_time]``.

    One guard node follows ``end_time`` (the same formula, one table interval
    later): OpenFOAM's table is fatal for a time beyond its last node, and the
    solver's final time can exceed ``end_time`` by round-off.

    ``step``: nodes every ``step_spacing`` on ``[0, duration + 3 step_spacing]``
    and then every ``duration`` to ``end_time``; the spline (see
    `openfoam_spline`) equals Eq. 14 exactly everywhere except on
    ``(duration - step_spacing, duration + 2 step_spacing)``, which no solver
    time step samples when the steps are longer than ``2 step_spacing`` and
    one ends at ``duration`` (``write_interval`` divides ``duration``).
    ``harmonic``: ``points_per_period`` uniform nodes per period of Eq. 15's
    acceleration (relative spline error below ``(2 pi / points_per_period)^3``).
    ``rest``: zero.
    """
    if excitation not in LATERAL_EXCITATIONS:
        raise ValueError(f"excitation={excitation!r} is not one of {LATERAL_EXCITATIONS} "
                         "(a 'motion' case carries its own table)")
    if not end_time > 0:
        raise ValueError(f"end_time={end_time!r} must be positive")
    if excitation == "step":
        if not 0 < duration < end_time:
            raise ValueError(f"duration={duration!r} must lie in (0, end_time={end_time})")
        n_fine = int(round(duration / step_spacing))
        if n_fine < 3 or not math.isclose(n_fine * step_spacing, duration, rel_tol=1e-9):
            raise ValueError(f"step_spacing={step_spacing!r} must divide duration={duration!r} "
                             "into at least 3 intervals")
        fine = step_spacing * np.arange(n_fine + 4)
        coarse = np.arange(2, int(math.floor(end_time / duration)) + 1) * duration
        t = np.unique(np.concatenate([fine, coarse[coarse > fine[-1]], [end_time]]))
        t = np.append(t[t <= end_time], end_time + duration)
        a = step_acceleration(t, acceleration=acceleration, duration=duration, include_end=True)
        a[np.arange(t.size) > n_fine] = 0.0  # the node at `duration` keeps the step value
        return t, a
    if excitation == "harmonic":
        if points_per_period < 16:
            raise ValueError(f"points_per_period={points_per_period!r} must be >= 16")
        n = int(math.ceil(end_time * frequency * points_per_period))
        t = np.linspace(0.0, end_time, n + 1)
        t = np.append(t, end_time + t[1])
        return t, harmonic_acceleration(t, amplitude=amplitude, frequency=frequency)
    return np.array([0.0, end_time, 2 * end_time]), np.zeros(3)


# --------------------------------------------------------------------------- case spec
@dataclass(frozen=True)
class CaseSettings:
    """Numerical settings of a case (the ``cfd.settings`` config block, physical units).

    Build with :func:`settings_from_config`: the fields have no defaults here, the defaults are written once,
    in the config schema's ``cfd.settings`` (``sloshride defaults cfd.settings`` prints them).

    ``cell_size`` is the nominal cell edge in m at physical scale; the mesh
    has ``n = round(1.21 R / cell_size)`` cells along each side of the
    central square and each quarter arc and ``m = round(0.5 R / cell_size)``
    radially, ``n^2 + 4 n m`` cells in all. An elliptical section keeps the
    divisions of its reference circle (`CaseSpec.stretch`): its cells are
    the circle's, stretched by ``s_y`` laterally and ``s_z`` vertically.
    A gmsh section (`CaseSpec.section`) is meshed at the target edge
    ``cell_size`` (`sloshride.cfd.section_mesh.write_msh`).
    """

    scale: float
    cell_size: float
    end_time: float
    write_interval: float
    max_courant: float
    max_alpha_courant: float
    max_delta_t: float
    n_correctors: int
    n_non_orth_correctors: int
    n_alpha_subcycles: int
    c_alpha: float
    water_viscosity: float
    air_density: float
    air_viscosity: float
    monitoring_times: tuple[float, ...]
    surface_lines: int
    surface_points: int
    step_spacing: float
    points_per_period: int

    def __post_init__(self) -> None:
        positive = ("scale", "cell_size", "end_time", "write_interval", "max_courant",
                    "max_alpha_courant", "max_delta_t", "water_viscosity", "air_density",
                    "air_viscosity", "step_spacing")
        for name in positive:
            value = getattr(self, name)
            if not np.isfinite(value) or value <= 0:
                raise ValueError(f"cfd.{name}={value!r} must be a positive number")
        for name in ("n_correctors", "n_alpha_subcycles", "surface_lines", "surface_points"):
            if int(getattr(self, name)) < 1:
                raise ValueError(f"cfd.{name}={getattr(self, name)!r} must be an integer >= 1")
        for t in self.monitoring_times:
            if not 0 < t <= self.end_time or not _is_multiple(t, self.write_interval):
                raise ValueError(f"cfd.monitoring_times entry {t!r} must lie in (0, end_time="
                                 f"{self.end_time}] and be a multiple of write_interval="
                                 f"{self.write_interval}")

    def mesh_divisions(self, radius: float) -> tuple[int, int]:
        """O-grid divisions ``(n, m)``: tangential (per quarter / square side) and radial."""
        return (max(4, round(1.21 * radius / self.cell_size)),
                max(2, round(0.5 * radius / self.cell_size)))


@dataclass(frozen=True)
class CaseSpec:
    """One case: tank, fill, excitation (physical units) and settings.

    ``stretch = (s_y, s_z)``: the section is the circle of ``radius`` mapped by
    ``(y, z) -> (s_y y, s_z z)`` about O, an ellipse of semi-axes ``(s_y R, s_z R)``
    (``(1, 1)``: the circular tank; `geometry_from_tank` gives it for a tank's
    section). Fill is liquid depth over section height ``2 s_z R``. ``walls``:
    lateral positions (m) of compartment walls; ``()`` or ``(0.0,)`` (the
    central wall, on the plane of faces at y = 0: `CENTRAL_WALL`).

    ``section``: a section block (`sloshride.section.SECTION_KEYS`) meshed by
    gmsh instead of the O-grid (`sloshride.cfd.section_mesh`): any shape, walls
    anywhere (``walls`` must then be its ``compartments``, ``radius`` half its
    height and ``stretch`` ``(1, 1)``; `geometry_from_tank` gives all three).
    """

    radius: float
    length: float
    density: float
    fill: float
    excitation: str
    excitation_params: dict = field(default_factory=dict)
    settings: CaseSettings = field(default_factory=lambda: settings_from_config({}))
    stretch: tuple[float, float] = (1.0, 1.0)
    walls: tuple[float, ...] = ()
    section: dict | None = None

    def __post_init__(self) -> None:
        check_fill(self.fill)
        if self.section is not None:
            self._check_gmsh_geometry()
        elif tuple(self.walls) not in ((), CENTRAL_WALL):
            raise ValueError(f"walls={self.walls!r}: the O-grid case has a compartment wall at y = 0 only (its "
                             f"plane of faces); allowed: () or {CENTRAL_WALL}")
        n, _ = self.settings.mesh_divisions(self.radius)
        if self.walls and not self.gmsh and n % 2:
            raise ValueError(f"cfd.settings.cell_size = {self.settings.cell_size!r}: the central wall needs an even "
                             f"number of O-grid divisions across (round(1.21 R / cell_size) = {n}); allowed: a cell "
                             "size that makes it even")
        if len(self.stretch) != 2 or not all(np.isfinite(s) and s > 0 for s in self.stretch):
            raise ValueError(f"stretch={self.stretch!r} must be two positive numbers (s_y, s_z)")
        if self.excitation not in EXCITATIONS:
            raise ValueError(f"excitation={self.excitation!r} is not one of {EXCITATIONS}")
        for name in ("radius", "length", "density"):
            value = getattr(self, name)
            if not np.isfinite(value) or value <= 0:
                raise ValueError(f"tank.{name}={value!r} must be a positive number")
        if self.excitation == "motion":
            check_motion_table(self.excitation_params.get("table"), end_time=self.settings.end_time)
            roll = self.excitation_params.get("initial_roll", 0.0)
            if not np.isfinite(roll) or abs(roll) >= math.pi / 2:
                raise ValueError(f"excitation_params['initial_roll']={roll!r} must be a roll angle in rad "
                                 "with |angle| < pi/2")
        if self.excitation == "step":
            d = self.excitation_params.get("duration", 0.0)
            if not _is_multiple(d, self.settings.write_interval):
                raise ValueError(f"step duration={d!r} must be a multiple of "
                                 f"cfd.write_interval={self.settings.write_interval} so that "
                                 "a time step ends exactly at the end of the step")

    def _check_gmsh_geometry(self) -> None:
        sec = self.outline_section
        expected = {"radius": 0.5 * sec.height, "stretch": (1.0, 1.0), "walls": sec.compartments}
        got = {"radius": self.radius, "stretch": tuple(self.stretch), "walls": tuple(self.walls)}
        if not math.isclose(got["radius"], expected["radius"], rel_tol=1e-12) or any(
                got[k] != expected[k] for k in ("stretch", "walls")):
            raise ValueError(f"a gmsh case (section={self.section!r}) needs {expected}, got {got} "
                             "(sloshride.cfd.case.geometry_from_tank)")

    @property
    def similarity(self) -> Similarity:
        return Similarity(self.settings.scale)

    @property
    def gmsh(self) -> bool:
        """True when the section is meshed by gmsh (`section` given), False for the O-grid."""
        return self.section is not None

    @property
    def outline_section(self) -> sections.Section:
        """The `sloshride.section.Section` of the case (tank frame, physical m)."""
        if self.gmsh:
            return sections.from_config(self.section, key="cfd.section")
        if self.stretched:
            return sections.elliptical(2 * self.half_width, 2 * self.half_height, self.walls)
        return sections.circular(self.radius, self.walls)

    @property
    def circular(self) -> bool:
        """True for the circular O-grid section without walls (``stretch == (1, 1)``, no ``walls``)."""
        return not self.stretched and not self.walls and not self.gmsh

    @property
    def stretched(self) -> bool:
        """True when the mesh is mapped onto an ellipse (``stretch != (1, 1)``)."""
        return tuple(self.stretch) != (1.0, 1.0)

    @property
    def half_width(self) -> float:
        """Lateral semi-axis ``s_y R``, m (physical)."""
        return self.stretch[0] * self.radius

    @property
    def half_height(self) -> float:
        """Vertical semi-axis ``s_z R``, m (physical): the section's centre height above O."""
        return self.stretch[1] * self.radius

    def table(self) -> tuple[np.ndarray, np.ndarray]:
        """Physical lateral-acceleration table ``(t, a_y)`` of this case (see `acceleration_table`).

        For a ``motion`` case: its table's ``t`` and ``ay`` columns.
        """
        p = self.excitation_params
        if self.excitation == "motion":
            table = np.asarray(p["table"], dtype=float)
            return table[:, 0], table[:, 2]
        return acceleration_table(self.excitation, end_time=self.settings.end_time,
                                  acceleration=p.get("acceleration", 0.0),
                                  duration=p.get("duration", 0.0),
                                  amplitude=p.get("amplitude", 0.0),
                                  frequency=p.get("frequency", 1.0),
                                  step_spacing=self.settings.step_spacing,
                                  points_per_period=self.settings.points_per_period)


#: Sections the O-grid meshes: a circle and its affine image; every other section is meshed by gmsh.
OGRID_SHAPES = ("circular", "elliptical")
#: The compartment walls the O-grid can have: none, or one on its plane of faces at y = 0.
CENTRAL_WALL = (0.0,)


def geometry_from_tank(tank: Tank) -> dict:
    """`CaseSpec` geometry keys of a tank's section: ``radius``, ``stretch``, and ``walls`` / ``section`` where
    they apply.

    The O-grid (`OGRID_SHAPES`, no wall or `CENTRAL_WALL`): a circle of radius
    ``R`` is ``(R, (1, 1))``; an ellipse of width ``2a`` and height ``2b`` the
    circle of the same area, ``R = sqrt(a b)``, stretched by ``(a / R, b / R)``
    (so the mesh keeps that circle's divisions); the central wall adds
    ``"walls": (0.0,)``. Any other section (a rounded rectangle, a polygon,
    walls elsewhere) is meshed by gmsh: ``radius`` half its height, no
    stretch, ``walls`` its compartments and ``section`` its block.
    """
    shape = tank.shape or "circular"
    walls = tuple(float(w) for w in tank.compartments or ())
    if shape in OGRID_SHAPES and walls in ((), CENTRAL_WALL):
        if shape == "circular":
            out = {"radius": float(tank.radius), "stretch": (1.0, 1.0)}
        else:
            a, b = 0.5 * float(tank.width), 0.5 * float(tank.height)
            r = math.sqrt(a * b)
            out = {"radius": r, "stretch": (a / r, b / r)}
        return {**out, "walls": walls} if walls else out
    block = {"shape": shape, **{k: getattr(tank, k) for k in sections.SHAPES[shape]}, "compartments": list(walls)}
    return {"radius": 0.5 * tank.section.height, "stretch": (1.0, 1.0), "walls": walls, "section": block}


def tank_from_config(config: Mapping) -> Tank:
    """The tank of the cfd target: `tank` when ``cfd.section`` is null, else `tank` with that
    `shapes.sections` entry's section (`sloshride.tank.tank_with_section`)."""
    return tank_with_section(config, config["cfd"].get("section"), key="cfd.section")


def config_problems(config: Mapping, source: str) -> list[str]:
    """``cfd.section`` and ``cfd.excitations`` problems for `sloshride.config_checks.validate` (each names the
    file and the key); none without a ``cfd`` block. Every section has a case (`geometry_from_tank`)."""
    if "cfd" not in config:
        return []
    problems = [f"{source}: cfd.excitations[{i}] = {name!r} is not a key of excitations; allowed: "
                f"{', '.join(config['excitations'])}" for i, name in enumerate(config["cfd"].get("excitations") or [])
                if name not in config["excitations"]]
    try:
        tank_from_config(config)
    except ValueError as err:
        problems.append(f"{source}: {err}")
    return problems


def check_motion_table(table, *, end_time: float) -> np.ndarray:
    """A ``motion`` table as a float array (N, 10); ``ValueError`` naming ``excitation_params['table']``.

    Needs finite values, strictly increasing times from ``t <= 0`` to beyond
    ``end_time`` (a guard node: OpenFOAM's table is fatal past its last
    node), at least four rows, columns `MOTION_COLUMNS`.
    """
    if table is None:
        raise ValueError("excitation_params['table'] is missing; a 'motion' case needs a table with columns "
                         f"{MOTION_COLUMNS} (sloshride.coupling.motion.motion_table)")
    t = np.asarray(table, dtype=float)
    if t.ndim != 2 or t.shape[1] != len(MOTION_COLUMNS) or t.shape[0] < 4:
        raise ValueError(f"excitation_params['table'] has shape {t.shape}; expected (N >= 4, "
                         f"{len(MOTION_COLUMNS)}) with columns {MOTION_COLUMNS}")
    if not np.all(np.isfinite(t)) or np.any(np.diff(t[:, 0]) <= 0):
        raise ValueError("excitation_params['table'] must hold finite values with strictly increasing times")
    if t[0, 0] > 0 or not t[-1, 0] > end_time:
        raise ValueError(f"excitation_params['table'] spans [{t[0, 0]:.6g}, {t[-1, 0]:.6g}] s; it must start at "
                         f"t <= 0 and end after cfd.end_time = {end_time:g} s (guard node)")
    return t


def motion_rows(table: np.ndarray, similarity: Similarity) -> np.ndarray:
    """A physical ``motion`` table in model units: t x sqrt(s), a unchanged, omega / sqrt(s), dOmega/dt / s.

    Froude similarity: times scale by ``sqrt(s)``, so rates by ``1/sqrt(s)``
    and angular accelerations by ``1/s``; the centrifugal and Euler
    accelerations ``omega^2 r`` and ``dOmega/dt r`` are then unchanged, as
    the linear accelerations are.
    """
    out = np.array(table, dtype=float)
    root = math.sqrt(similarity.scale)
    out[:, 0] *= root
    out[:, 4:7] /= root
    out[:, 7:10] /= similarity.scale
    return out


def settings_from_config(block: Mapping | None = None, /, **overrides) -> CaseSettings:
    """`CaseSettings` from the ``cfd.settings`` config block and `overrides`; missing keys take the schema's
    defaults (:func:`sloshride.config.from_block`). Raises ``ValueError`` naming unknown keys.
    """
    settings = config.from_block(CaseSettings, "cfd.settings", block, **overrides)
    return replace(settings, monitoring_times=tuple(float(t) for t in settings.monitoring_times))


def _is_multiple(x: float, unit: float) -> bool:
    k = round(x / unit)
    return k >= 1 and math.isclose(k * unit, x, rel_tol=1e-9)


# --------------------------------------------------------------------------- writing
def _header(cls: str, obj: str, location: str = "") -> str:
    loc = f'    location    "{location}";\n' if location else ""
    return ("FoamFile\n{\n    version     2.0;\n    format      ascii;\n"
            f"    class       {cls};\n{loc}    object      {obj};\n}}\n\n")


def _vec(v) -> str:
    return "(" + " ".join(f"{x:.12g}" for x in v) + ")"


def block_mesh_dict(spec: CaseSpec) -> str:
    """blockMeshDict of the O-grid: centre square (corners at 0.6 R) and four arc blocks.

    In-plane vertices are listed counter-clockwise in (y, z) so that every
    block is right-handed with the extrusion along +x (slab thickness
    ``s L``); patches ``walls`` (wall), ``front`` and ``back`` (empty).
    """
    sim = spec.similarity
    r_m = float(sim.length(spec.radius))
    thick = float(sim.length(spec.length))
    n, m = spec.settings.mesh_divisions(spec.radius)
    c = 0.6 * r_m / math.sqrt(2)
    r = r_m / math.sqrt(2)
    plane = [(-c, -c), (c, -c), (c, c), (-c, c), (-r, -r), (r, -r), (r, r), (-r, r)]
    verts = [(0.0, y, z + r_m) for y, z in plane] + [(thick, y, z + r_m) for y, z in plane]
    blocks = [((0, 1, 2, 3), (n, n)), ((4, 5, 1, 0), (n, m)), ((5, 6, 2, 1), (n, m)),
              ((6, 7, 3, 2), (n, m)), ((7, 4, 0, 3), (n, m))]
    arcs = [(4, 5, (0.0, -r_m)), (5, 6, (r_m, 0.0)), (6, 7, (0.0, r_m)), (7, 4, (-r_m, 0.0))]
    out = [_header("dictionary", "blockMeshDict", "system"), "scale 1;\n\nvertices\n(\n"]
    out += [f"    {_vec(v)}  // {i}\n" for i, v in enumerate(verts)]
    out.append(");\n\nblocks\n(\n")
    for q, (n1, n2) in blocks:
        ids = " ".join(str(i) for i in q + tuple(i + 8 for i in q))
        out.append(f"    hex ({ids}) ({n1} {n2} 1) simpleGrading (1 1 1)\n")
    out.append(");\n\nedges\n(\n")
    for off, x in ((0, 0.0), (8, thick)):
        for a, b, (y, z) in arcs:
            out.append(f"    arc {a + off} {b + off} {_vec((x, y, z + r_m))}\n")
    out.append(");\n\nboundary\n(\n    walls\n    {\n        type wall;\n        faces\n        (\n")
    for a, b, _ in arcs:
        out.append(f"            ({a} {a + 8} {b + 8} {b})\n")
    out.append("        );\n    }\n")
    for name, off in (("front", 0), ("back", 8)):
        out.append(f"    {name}\n    {{\n        type empty;\n        faces\n        (\n")
        for q, _ in blocks:
            out.append("            (" + " ".join(str(i + off) for i in q) + ")\n")
        out.append("        );\n    }\n")
    out.append(");\n\nmergePatchPairs\n(\n);\n")
    return "".join(out)


def _control_dict(spec: CaseSpec, functions: str) -> str:
    st, sim = spec.settings, spec.similarity
    return (_header("dictionary", "controlDict", "system")
            + "application     interFoam;\nstartFrom       startTime;\nstartTime       0;\n"
            f"stopAt          endTime;\nendTime         {float(sim.time(st.end_time)):.12g};\n"
            f"deltaT          {float(sim.time(st.max_delta_t)) / 10:.12g};\n"
            "writeControl    adjustable;\n"
            f"writeInterval   {float(sim.time(st.write_interval)):.12g};\n"
            "purgeWrite      2;\nwriteFormat     ascii;\nwritePrecision  10;\n"
            "writeCompression off;\ntimeFormat      general;\ntimePrecision   12;\n"
            f"runTimeModifiable no;\nadjustTimeStep  yes;\nmaxCo           {st.max_courant:.6g};\n"
            f"maxAlphaCo      {st.max_alpha_courant:.6g};\n"
            f"maxDeltaT       {float(sim.time(st.max_delta_t)):.12g};\n\n"
            f"functions\n{{\n{functions}}}\n")


def surface_line_positions(spec: CaseSpec) -> np.ndarray:
    """Lateral positions (physical, m) of the vertical free-surface sampling lines.

    ``surface_lines`` points evenly spread over the section's lateral extent
    (``(-a, a)``, ``a`` the lateral semi-axis, on the O-grid), at the centres
    of equal intervals so that none touches the wall; a line on a compartment
    wall (within ``1e-9`` of the section's height) is left out.
    """
    k = spec.settings.surface_lines
    if spec.gmsh:
        lo, hi = spec.outline_section.extent(0)
        y = lo + (hi - lo) * (2 * np.arange(k) + 1) / (2 * k)
    else:
        y = spec.stretch[0] * (spec.radius * (-1 + (2 * np.arange(k) + 1) / k))
    if not spec.walls:
        return y
    gap = np.min(np.abs(y[:, None] - np.asarray(spec.walls)[None, :]), axis=1)
    return y[gap > 1e-9 * spec.radius]


def surface_line_spans(spec: CaseSpec) -> list[tuple[float, float, float]]:
    """``(y, z_centre, half)`` of each sampling line: it crosses the wall at ``z_centre -+ half``, model units.

    On the reference circle of radius ``r`` (model) the line ``y_ref`` spans
    ``r -+ sqrt(r^2 - y_ref^2)``; the stretch maps it to ``y = s_y y_ref`` and
    the span to ``s_z`` times that (exactly the circle's numbers for ``(1, 1)``).
    A gmsh section: the lowest and highest crossing of the line with the
    section's outline (`sloshride.cfd.section_mesh.vertical_span`; 4096 points
    per arc, so within ``1e-6`` of the height of the true outline).
    """
    sim = spec.similarity
    if spec.gmsh:
        outline = spec.outline_section.outline(4096).T
        spans = [section_mesh.vertical_span(outline, y) for y in surface_line_positions(spec)]
        return [(float(sim.length(y)), float(sim.length(0.5 * (lo + hi))), float(sim.length(0.5 * (hi - lo))))
                for y, (lo, hi) in zip(surface_line_positions(spec), spans, strict=True)]
    r_m = float(sim.length(spec.radius))
    sy, sz = spec.stretch
    return [(y, sz * r_m, sz * math.sqrt(r_m**2 - (y / sy) ** 2))
            for y in sim.length(surface_line_positions(spec))]


def _functions(spec: CaseSpec) -> str:
    sim = spec.similarity
    x_mid = 0.5 * float(sim.length(spec.length))
    sets = []
    for j, (y, centre, half) in enumerate(surface_line_spans(spec)):
        dz = 2 * half / spec.settings.surface_points
        start, end = (x_mid, y, centre - half + dz / 2), (x_mid, y, centre + half - dz / 2)
        sets.append(f"            line{j:03d}\n            {{\n                type uniform;\n"
                    f"                axis xyz;\n                start {_vec(start)};\n"
                    f"                end {_vec(end)};\n"
                    f"                nPoints {spec.settings.surface_points};\n            }}\n")
    return ("    forces\n    {\n        type forces;\n        libs (\"libforces.so\");\n"
            "        writeControl timeStep;\n        writeInterval 1;\n        patches (walls);\n"
            "        rho rho;\n        pRef 0;\n"
            f"        CofR ({x_mid:.12g} 0 0);\n    }}\n"
            "    liquidVolume\n    {\n        type volFieldValue;\n"
            "        libs (\"libfieldFunctionObjects.so\");\n        writeControl timeStep;\n"
            "        writeInterval 1;\n        writeFields false;\n        regionType all;\n"
            "        operation volIntegrate;\n        fields (alpha.water);\n    }\n"
            "    surface\n    {\n        type sets;\n        libs (\"libsampling.so\");\n"
            "        writeControl writeTime;\n        setFormat raw;\n"
            "        interpolationScheme cell;\n        fields (alpha.water);\n        sets\n"
            "        (\n" + "".join(sets) + "        );\n    }\n")


def _fv_solution(spec: CaseSpec) -> str:
    st, sim = spec.settings, spec.similarity
    ref = (0.5 * float(sim.length(spec.length)), *(float(v) for v in sim.length(reference_point(spec))))
    return (_header("dictionary", "fvSolution", "system")
            + "solvers\n{\n    \"alpha.water.*\"\n    {\n        nAlphaCorr      2;\n"
            f"        nAlphaSubCycles {st.n_alpha_subcycles};\n        cAlpha          {st.c_alpha:g};\n"
            "        MULESCorr       yes;\n        nLimiterIter    5;\n"
            "        solver          smoothSolver;\n        smoother        symGaussSeidel;\n"
            "        tolerance       1e-9;\n        relTol          0;\n    }\n"
            "    \"pcorr.*\"\n    {\n        solver PCG;\n        preconditioner DIC;\n"
            "        tolerance 1e-7;\n        relTol 0;\n    }\n"
            "    p_rgh\n    {\n        solver PCG;\n        preconditioner DIC;\n"
            "        tolerance 1e-8;\n        relTol 0.01;\n    }\n"
            "    p_rghFinal\n    {\n        $p_rgh;\n        relTol 0;\n    }\n"
            "    \"U.*\"\n    {\n        solver smoothSolver;\n        smoother symGaussSeidel;\n"
            "        tolerance 1e-8;\n        relTol 0;\n    }\n}\n\n"
            "PIMPLE\n{\n    momentumPredictor no;\n    nOuterCorrectors 1;\n"
            f"    nCorrectors     {st.n_correctors};\n"
            f"    nNonOrthogonalCorrectors {st.n_non_orth_correctors};\n"
            f"    pRefPoint       {_vec(ref)};\n    pRefValue       0;\n}}\n\n"
            "relaxationFactors\n{\n    equations\n    {\n        \".*\" 1;\n    }\n}\n")


def reference_point(spec: CaseSpec) -> tuple[float, float]:
    """``(y, z)`` (physical, m) of the pressure reference ``pRefPoint``, in the air of the first chamber.

    The O-grid: ``(0, 1.9 b)`` on the vertical axis. A gmsh section: 95 % of
    the way up the first chamber's vertical span at that chamber's lateral
    centre (so inside it, and above the liquid up to fill 0.95 of that span);
    ``ValueError`` naming ``cfd.section`` if that point is outside it.
    """
    if not spec.gmsh:
        return 0.0, 1.9 * spec.half_height
    first = section_mesh.chamber_outlines(spec.outline_section, spec.radius / 64)[0]
    y = 0.5 * (first[:, 0].min() + first[:, 0].max())
    z_lo, z_hi = section_mesh.vertical_span(first, y)
    point = (float(y), z_lo + 0.95 * (z_hi - z_lo))
    if not section_mesh.contains(first, point):
        raise ValueError(f"cfd.section: the pressure reference point {point} m is outside the section's first "
                         "chamber (a non-convex section); allowed: a section whose first chamber holds the point "
                         "at its lateral centre, 95 % of the way up")
    return point


_FV_SCHEMES = ("ddtSchemes\n{\n    default Euler;\n}\n\ngradSchemes\n{\n    default Gauss linear;\n}\n\n"
               "divSchemes\n{\n    div(rhoPhi,U) Gauss linearUpwind grad(U);\n"
               "    div(phi,alpha) Gauss vanLeer;\n    div(phirb,alpha) Gauss linear;\n"
               "    div(((rho*nuEff)*dev2(T(grad(U))))) Gauss linear;\n}\n\n"
               "laplacianSchemes\n{\n    default Gauss linear corrected;\n}\n\n"
               "interpolationSchemes\n{\n    default linear;\n}\n\n"
               "snGradSchemes\n{\n    default corrected;\n}\n")


def _field(cls: str, name: str, dims: str, internal: str, wall: str) -> str:
    return (_header(cls, name, "0") + f"dimensions      {dims};\n\ninternalField   {internal};\n\n"
            "boundaryField\n{\n    walls\n    {\n" + wall
            + "    }\n    front\n    {\n        type empty;\n    }\n"
            "    back\n    {\n        type empty;\n    }\n}\n")


def check_n_procs(n_procs: int) -> int:
    """``n_procs`` as an int; ``ValueError`` unless it is an integer >= 1."""
    if isinstance(n_procs, bool) or not isinstance(n_procs, (int, np.integer)) or n_procs < 1:
        raise ValueError(f"cfd.n_procs={n_procs!r} must be an integer >= 1")
    return int(n_procs)


def decompose_par_dict(n_procs: int) -> str:
    """``system/decomposeParDict``: ``n_procs`` subdomains, `DECOMPOSITION_METHOD` ``(1 1 n_procs)``.

    ``simple`` sorts the cells by their centres' z and cuts them into
    equal counts, so every subdomain holds ``n_cells / n_procs`` cells (to
    one). With two and an even ``n`` (`CaseSettings.mesh_divisions`; the
    O-grid is symmetric about ``z = R``) the cut is the mid-height face row
    ``z = R``, where no surface-sampling point lies (they are the midpoints
    of an even number of equal intervals of chords centred on ``z = R``).
    """
    n = check_n_procs(n_procs)
    return (_header("dictionary", "decomposeParDict", "system")
            + f"numberOfSubdomains {n};\n\nmethod          {DECOMPOSITION_METHOD};\n\n"
            f"coeffs\n{{\n    n       (1 1 {n});\n}}\n")


def write_case(spec: CaseSpec, case_dir: str | Path, *, n_procs: int = 1) -> Path:
    """Write the complete case (everything except the mesh and ``0/alpha.water``).

    Run ``blockMesh``, then `write_initial_alpha`, then ``interFoam`` (see
    `run_case`). With ``n_procs > 1`` the case also gets
    ``system/decomposeParDict`` (`decompose_par_dict`); with 1 it has none.
    Returns the case directory.
    """
    n_procs = check_n_procs(n_procs)
    case = Path(case_dir)
    if case.exists():
        shutil.rmtree(case)
    for sub in ("0", "constant", "system"):
        (case / sub).mkdir(parents=True)
    st, sim = spec.settings, spec.similarity
    files = {
        "system/controlDict": _control_dict(spec, _functions(spec)),
        "system/fvSchemes": _header("dictionary", "fvSchemes", "system") + _FV_SCHEMES,
        "system/fvSolution": _fv_solution(spec),
        "constant/g": (_header("uniformDimensionedVectorField", "g", "constant")
                       + f"dimensions [0 1 -2 0 0 0 0];\nvalue (0 0 {-GRAVITY});\n"),
        "constant/transportProperties": (
            _header("dictionary", "transportProperties", "constant") + "phases (water air);\n\n"
            f"water\n{{\n    transportModel Newtonian;\n    nu {float(sim.viscosity(st.water_viscosity)):.12g};\n"
            f"    rho {spec.density:.12g};\n}}\n\n"
            f"air\n{{\n    transportModel Newtonian;\n    nu {float(sim.viscosity(st.air_viscosity)):.12g};\n"
            f"    rho {st.air_density:.12g};\n}}\n\nsigma 0;\n"),
        "constant/turbulenceProperties": (_header("dictionary", "turbulenceProperties", "constant")
                                          + "simulationType laminar;\n"),
        "constant/fvOptions": (_header("dictionary", "fvOptions", "constant")
                               + "tankAcceleration\n{\n    type tabulatedAccelerationSource;\n"
                               "    active yes;\n    tabulatedAccelerationSourceCoeffs\n    {\n"
                               "        timeDataFileName \"$FOAM_CASE/constant/acceleration.dat\";\n    }\n}\n"),
        "constant/acceleration.dat": _acceleration_file(spec),
        "0/U": _field("volVectorField", "U", "[0 1 -1 0 0 0 0]", "uniform (0 0 0)",
                      "        type noSlip;\n"),
        "0/p_rgh": _field("volScalarField", "p_rgh", "[1 -1 -2 0 0 0 0]", "uniform 0",
                          "        type fixedFluxPressure;\n        value uniform 0;\n"),
    }
    if n_procs > 1:
        files["system/decomposeParDict"] = decompose_par_dict(n_procs)
    if not spec.gmsh:
        files["system/blockMeshDict"] = block_mesh_dict(spec)
    if spec.walls:
        files["system/topoSetDict"] = topo_set_dict(spec)
        files["system/createBafflesDict"] = CREATE_BAFFLES_DICT
    for rel, text in files.items():
        (case / rel).write_text(text)
    return case


def topo_set_dict(spec: CaseSpec) -> str:
    """topoSetDict of the compartment walls: the internal faces whose centres lie on a wall's plane y = w (within
    a thousandth of a cell; a wall is a line of mesh faces, and the nearest other face centres are about half a
    cell away), together as the face zone ``compartmentWall``."""
    sim = spec.similarity
    eps = 1e-3 * float(sim.length(spec.settings.cell_size))
    big = 10 * float(sim.length(max(spec.length, 2 * spec.half_height)))
    boxes = "".join(
        "    {\n        name compartmentWallFaces;\n        type faceSet;\n"
        f"        action {'new' if i == 0 else 'add'};\n"
        f"        source boxToFace;\n        box ({-big:.12g} {w - eps:.12g} {-big:.12g}) ({big:.12g} {w + eps:.12g} "
        f"{big:.12g});\n    }}\n" for i, w in enumerate(float(sim.length(y)) for y in spec.walls))
    return (_header("dictionary", "topoSetDict", "system") + "actions\n(\n" + boxes
            + "    {\n        name compartmentWall;\n        type faceZoneSet;\n        action new;\n"
            "        source setToFaceZone;\n        faceSet compartmentWallFaces;\n    }\n);\n")


#: createBafflesDict: both sides of the face zone ``compartmentWall`` join the ``walls`` patch (forces, no-slip).
CREATE_BAFFLES_DICT = (_header("dictionary", "createBafflesDict", "system")
                       + "internalFacesOnly true;\n\nbaffles\n{\n    compartmentWall\n    {\n"
                       "        type faceZone;\n        zoneName compartmentWall;\n        patches\n        {\n"
                       "            master\n            {\n                name walls;\n                type wall;\n"
                       "            }\n            slave\n            {\n                name walls;\n"
                       "                type wall;\n            }\n        }\n    }\n}\n")


def _acceleration_file(spec: CaseSpec) -> str:
    """Rows ``(t ((ax ay az) (wx wy wz) (dwx dwy dwz)))`` in model time; lateral is ``y``.

    A lateral excitation writes ``(0 a 0) (0 0 0) (0 0 0)``; a ``motion`` case
    every column of its table in model units (`motion_rows`), in the same
    number format (zeros without sign), so a motion table with only the
    lateral column set writes the same numbers as the lateral case with the
    same nodes (the lateral writer keeps the sign of a zero acceleration).
    """
    if spec.excitation == "motion":
        rows = motion_rows(spec.excitation_params["table"], spec.similarity) + 0.0  # + 0.0: no "-0"
        text = "".join(f"({r[0]:.15g} (({r[1]:.15g} {r[2]:.15g} {r[3]:.15g}) ({r[4]:.15g} {r[5]:.15g} {r[6]:.15g}) "
                       f"({r[7]:.15g} {r[8]:.15g} {r[9]:.15g})))\n" for r in rows)
        return f"{rows.shape[0]}\n(\n{text})\n"
    t, a = spec.table()
    t_m = spec.similarity.time(t)
    rows = "".join(f"({tm:.15g} ((0 {ai:.15g} 0) (0 0 0) (0 0 0)))\n" for tm, ai in zip(t_m, a))
    return f"{t.size}\n(\n{rows})\n"


# --------------------------------------------------------------------------- mesh reading
def _foam_list(path: Path) -> list[str]:
    """Entries of an ascii OpenFOAM list file (points, faces, owner)."""
    text = path.read_text()
    body = text[text.index("}", text.index("FoamFile")) + 1:]
    lines = [ln.strip() for ln in body.splitlines()]
    lines = [ln for ln in lines if ln and not ln.startswith("//")]
    n = int(lines[0])
    return lines[2:2 + n]


def _patch_range(boundary: Path, patch: str) -> tuple[int, int]:
    text = boundary.read_text()
    i = text.index(patch, text.index("FoamFile") + 10)
    block = text[i:text.index("}", i)]
    get = {k: int(v.strip(" ;")) for k, v in
           (ln.split(None, 1) for ln in block.splitlines()[1:] if ln.strip().startswith(("nFaces", "startFace")))}
    return get["startFace"], get["nFaces"]


def cell_polygons(case_dir: str | Path) -> list[np.ndarray]:
    """In-plane (y, z) polygon of every cell, from the ``front`` patch of an ascii polyMesh."""
    mesh = Path(case_dir) / "constant" / "polyMesh"
    pts = np.array([[float(x) for x in p.strip("()").split()] for p in _foam_list(mesh / "points")])
    faces = _foam_list(mesh / "faces")
    owner = np.array([int(o) for o in _foam_list(mesh / "owner")])
    start, count = _patch_range(mesh / "boundary", "front")
    polys: list[np.ndarray] = [np.empty((0, 2))] * (owner.max() + 1)
    for f in range(start, start + count):
        ids = [int(i) for i in faces[f][faces[f].index("(") + 1:-1].split()]
        polys[owner[f]] = pts[ids][:, 1:]
    return polys


def polygon_area(poly: np.ndarray) -> float:
    """Unsigned shoelace area of a polygon given as ``(k, 2)`` vertices."""
    y, z = poly[:, 0], poly[:, 1]
    return 0.5 * abs(float(np.dot(y, np.roll(z, -1)) - np.dot(z, np.roll(y, -1))))


def polygon_centroid(poly: np.ndarray) -> np.ndarray:
    """Centroid ``(y, z)`` of a simple polygon given as ``(k, 2)`` vertices (shoelace moments)."""
    y, z = poly[:, 0], poly[:, 1]
    cross = y * np.roll(z, -1) - np.roll(y, -1) * z
    return np.array([((y + np.roll(y, -1)) * cross).sum(), ((z + np.roll(z, -1)) * cross).sum()]) / (3 * cross.sum())


def clip_below(poly: np.ndarray, level: float) -> np.ndarray:
    """Part of a convex or simple polygon with ``z <= level`` (Sutherland-Hodgman, one edge)."""
    out = []
    for p, q in zip(poly, np.roll(poly, -1, axis=0)):
        p_in, q_in = p[1] <= level, q[1] <= level
        if p_in:
            out.append(p)
        if p_in != q_in:
            u = (level - p[1]) / (q[1] - p[1])
            out.append(p + u * (q - p))
    return np.array(out) if out else np.empty((0, 2))


def _chambers(polys: list[np.ndarray], spec: CaseSpec) -> list[np.ndarray]:
    """Indices of the cells of each chamber, left to right: all cells, or those between consecutive walls (by the
    cell centroid's lateral position, model units)."""
    index = np.array([i for i, p in enumerate(polys) if len(p)])
    if not spec.walls:
        return [index]
    y = np.array([polygon_centroid(polys[i])[0] for i in index])
    side = np.searchsorted(spec.similarity.length(np.asarray(spec.walls)), y)
    return [index[side == k] for k in range(len(spec.walls) + 1)]


def write_initial_alpha(spec: CaseSpec, case_dir: str | Path) -> float:
    """Write ``0/alpha.water`` with the exact area fraction of each cell below ``z = F H s``.

    ``H = 2 s_z R`` is the section height. For a ``motion`` case with
    ``excitation_params['initial_roll'] = theta0`` (rad) the liquid starts in
    the tilted hydrostatic state of the tank frame instead: the cells are
    rotated by ``+theta0`` about the section's centre and clipped below a
    level with the same liquid area, so the free surface is normal to the
    tilted gravity. For the circle that level is ``F H s`` itself (the
    rotation maps the circle onto itself); for an ellipse, and for each
    chamber of a section with the central wall (its own area), it is solved
    for (Brent, to ``1e-12`` of the height). Returns the liquid cross-section area
    of the mesh (model units, m^2); it differs from the section's exact area
    (`sloshride.tank.segment_area` for the circle) by the polygonal wall only.
    """
    level = float(spec.similarity.length(2 * spec.half_height * spec.fill))
    polys = cell_polygons(case_dir)
    tilt = float(spec.excitation_params.get("initial_roll", 0.0)) if spec.excitation == "motion" else 0.0
    areas = np.array([polygon_area(p) for p in polys])

    def wet_areas(cells: list[np.ndarray], z: float) -> np.ndarray:
        return np.array([polygon_area(clip_below(p, z)) if len(p) else 0.0 for p in cells])

    wet = wet_areas(polys, level)
    if tilt:
        centre = np.array([0.0, float(spec.similarity.length(spec.half_height))])
        c, s = math.cos(tilt), math.sin(tilt)
        rot = np.array([[c, -s], [s, c]])
        tilted = [(p - centre) @ rot.T + centre if len(p) else p for p in polys]
        if spec.circular:  # the rotation maps the circle onto itself: the same level holds the same area
            wet = wet_areas(tilted, level)
        else:  # each chamber (cells on either side of the wall) re-levelled at its own area
            for cells in _chambers(polys, spec):
                part = [tilted[i] for i in cells]
                lo, hi = min(p[:, 1].min() for p in part), max(p[:, 1].max() for p in part)
                target = wet[cells].sum()
                z = brentq(lambda z, part=part, target=target: wet_areas(part, z).sum() - target, lo, hi,
                           xtol=1e-12 * centre[1])
                wet[cells] = wet_areas(part, z)
    alpha = np.clip(wet / areas, 0.0, 1.0)
    values = "".join(f"{a:.12g}\n" for a in alpha)
    text = _field("volScalarField", "alpha.water", "[0 0 0 0 0 0 0]",
                  f"nonuniform List<scalar>\n{alpha.size}\n(\n{values})",
                  "        type zeroGradient;\n")
    (Path(case_dir) / "0" / "alpha.water").write_text(text)
    return float(wet.sum())


# --------------------------------------------------------------------------- running
def solver_command(n_procs: int, *, as_root: bool) -> str:
    """Command line of the solver: ``interFoam``, or ``mpirun -np N ... interFoam -parallel``.

    OpenMPI refuses to start as root without ``--allow-run-as-root``;
    ``--oversubscribe`` lets it start more ranks than the cores it detects
    (containers and cgroup CPU limits often report fewer).
    """
    n = check_n_procs(n_procs)
    if n == 1:
        return "interFoam"
    root = "--allow-run-as-root " if as_root else ""
    return f"mpirun -np {n} {root}--oversubscribe interFoam -parallel"


def run_tool(cmd: str, case: Path, *, log: str | Path, foam_bashrc: str = FOAM_BASHRC, niceness: int = 10) -> None:
    """Run the OpenFOAM tool command `cmd` on `case` (``nice -n niceness``, environment from `foam_bashrc`),
    appending its output to `log`; ``RuntimeError`` naming the log if it fails."""
    env = f"source {foam_bashrc} >/dev/null 2>&1; "
    with open(log, "a") as fh:
        fh.write(f"\n### {cmd}\n")
        fh.flush()
        done = subprocess.run(["bash", "-c", env + f"nice -n {niceness} {cmd} -case {case}"],
                              stdout=fh, stderr=subprocess.STDOUT)
    if done.returncode:
        raise RuntimeError(f"{cmd} failed with exit code {done.returncode}; see {log}")


def mesh_case(spec: CaseSpec, case_dir: str | Path, *, log: str | Path, foam_bashrc: str = FOAM_BASHRC,
              niceness: int = 10, n_procs: int = 1) -> Path:
    """Write the case (`write_case`), mesh it and write ``0/alpha.water`` (`write_initial_alpha`): everything
    before the solver. Starts `log` afresh. Returns the case directory.

    The O-grid: ``blockMesh``; for an ellipse ``transformPoints -scale (1 s_y s_z)`` about O; for the central
    wall ``topoSet`` and ``createBaffles -overwrite``. A gmsh section: `sloshride.cfd.section_mesh.write_msh`
    (``section.msh``, model units), ``gmshToFoam`` and the patch types, its walls as the O-grid's, then
    ``checkMesh`` (its statistics in the log: one region per chamber)."""
    case = write_case(spec, case_dir, n_procs=n_procs)
    Path(log).write_text("")

    def tool(cmd: str) -> None:
        run_tool(cmd, case, log=log, foam_bashrc=foam_bashrc, niceness=niceness)

    if spec.gmsh:
        sim = spec.similarity
        outlines = section_mesh.chamber_outlines(spec.outline_section, spec.settings.cell_size)
        msh = section_mesh.write_msh([sim.length(o) for o in outlines], case / "section.msh",
                                     cell_size=float(sim.length(spec.settings.cell_size)),
                                     thickness=float(sim.length(spec.length)))
        tool(f"gmshToFoam {msh.resolve()}")
        section_mesh.set_patch_types(case / "constant" / "polyMesh" / "boundary")
    else:
        tool("blockMesh")
        if spec.stretched:
            tool(f"transformPoints -scale '(1 {spec.stretch[0]:.15g} {spec.stretch[1]:.15g})'")
    if spec.walls:
        tool("topoSet")
        tool("createBaffles -overwrite")
    if spec.gmsh:
        tool("checkMesh")
    write_initial_alpha(spec, case)
    return case


def run_case(spec: CaseSpec, case_dir: str | Path, *, log: str | Path,
             foam_bashrc: str = FOAM_BASHRC, niceness: int = 10, n_procs: int = 1) -> float:
    """Write, mesh, initialise and run the case; return the interFoam wall time, s.

    The OpenFOAM environment comes from sourcing ``foam_bashrc``; every tool
    runs under ``nice -n niceness``. Output of all tools goes to ``log``.
    With ``n_procs > 1`` the case is split by ``decomposePar``, solved by
    ``n_procs`` MPI ranks (`solver_command`) and put back together by
    ``reconstructPar``; the function objects' ``postProcessing`` output is
    written once, by the master rank, into the case directory, as in a
    serial run. Raises ``RuntimeError`` if a tool fails or ``mpirun`` is
    missing (Debian: package ``openmpi-bin``, the MPI the ``openfoam``
    package is built against).
    """
    n_procs = check_n_procs(n_procs)
    env = f"source {foam_bashrc} >/dev/null 2>&1; "
    if n_procs > 1 and subprocess.run(["bash", "-c", env + "command -v mpirun"],
                                      capture_output=True).returncode:
        raise RuntimeError(f"n_procs={n_procs} needs mpirun, which is not on PATH after sourcing "
                           f"{foam_bashrc}; install openmpi-bin (the MPI of Debian's openfoam)")
    case = mesh_case(spec, case_dir, log=log, foam_bashrc=foam_bashrc, niceness=niceness, n_procs=n_procs)

    def tool(cmd: str) -> None:
        run_tool(cmd, case, log=log, foam_bashrc=foam_bashrc, niceness=niceness)

    if n_procs > 1:
        tool("decomposePar")
    start = time.perf_counter()
    tool(solver_command(n_procs, as_root=os.geteuid() == 0))
    wall = time.perf_counter() - start
    if n_procs > 1:
        tool("reconstructPar")
    return wall

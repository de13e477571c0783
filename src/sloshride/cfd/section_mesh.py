"""gmsh mesh of any tank cross-section for the OpenFOAM case (issue 24 item 4).

The O-grid of `sloshride.cfd.case` meshes the circle and its affine image,
the ellipse, with a compartment wall at y = 0 only. Every other section - a
rounded rectangle, a user's polygon, walls anywhere - is meshed here: each
chamber of the section (`sloshride.section.Section.chambers`, the outline cut
by the walls) is one plane surface of gmsh, meshed with quadrilaterals
(Frontal-Delaunay for quads, Blossom recombination; a few triangles may
remain, which become prisms) of edge ``cell_size`` and extruded by one cell
along x. Neighbouring chambers share their wall curve (gmsh merges the
coincident points), so the mesh is conformal with a line of faces on each
wall; ``gmshToFoam`` converts it, `set_patch_types` makes ``front`` and
``back`` empty and ``walls`` a wall, and ``topoSet`` + ``createBaffles`` (as
for the O-grid's central wall, `sloshride.cfd.case.topo_set_dict`) make each
wall's faces a wall of both chambers in the patch ``walls``: the forces
include its pressure, and no liquid crosses it.

The curved pieces are sampled at chords of at most ``cell_size`` (the wall of
the mesh is an inscribed polygon, as the O-grid's is); straight pieces are
split by gmsh at that size.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np

from sloshride.section import Arc, Section

#: Debian packages of the system libraries the gmsh wheel (PyPI) links against: X11 and OpenGL, even headless.
GMSH_SYSTEM_PACKAGES = ("libglu1-mesa", "libgl1", "libxrender1", "libxcursor1", "libxft2", "libxinerama1")
#: The mesh's physical surfaces: the OpenFOAM patches and the types `set_patch_types` gives them.
PATCH_TYPES = {"front": "empty", "back": "empty", "walls": "wall"}
_ARC_LENGTH_SAMPLES = 2049  # chord sum of the arc's length: relative error ~ (pi / 2048)^2 / 24 < 1e-7


def chamber_outlines(section: Section, spacing: float) -> list[np.ndarray]:
    """Counter-clockwise tank-frame polygons ``(k, 2)`` (y, z in m) of the chambers, left to right.

    Straight pieces keep their two ends (gmsh splits them); each arc is
    sampled at equal parameter steps, ``ceil(length / spacing)`` chords, so
    no chord is longer than about `spacing` and every vertex lies on the
    section's outline.
    """
    if not np.isfinite(spacing) or spacing <= 0:
        raise ValueError(f"spacing={spacing!r} must be a positive length, m")
    scale = np.asarray(section.scale, dtype=float)[:, None]
    out = []
    for pieces in section.chambers():
        points = [_arc_points(piece, scale, spacing) if isinstance(piece, Arc)
                  else np.asarray(piece.start, dtype=float)[:, None] * scale for piece in pieces]
        poly = np.concatenate(points, axis=1).T
        keep = np.concatenate([[True], np.hypot(*np.diff(poly, axis=0).T) > 1e-12 * spacing])
        poly = poly[keep]
        if np.hypot(*(poly[-1] - poly[0])) <= 1e-12 * spacing:
            poly = poly[:-1]
        out.append(poly)
    return out


def _arc_points(arc: Arc, scale: np.ndarray, spacing: float) -> np.ndarray:
    """Tank-frame points ``(2, n)`` of `arc` (reference coordinates, mapped by `scale`) at ``n = ceil(length /
    spacing)`` equal parameter steps, its end left to the next piece."""
    dense = arc.point(np.linspace(arc.t0, arc.t1, _ARC_LENGTH_SAMPLES)) * scale
    n = max(1, math.ceil(float(np.sum(np.hypot(*np.diff(dense, axis=1)))) / spacing))
    return arc.point(np.linspace(arc.t0, arc.t1, n + 1)[:-1]) * scale


def load_gmsh():
    """The ``gmsh`` module; ``RuntimeError`` saying what to install when the package or its libraries are missing
    (the wheel's library links against X11 and OpenGL: `GMSH_SYSTEM_PACKAGES`)."""
    try:
        import gmsh
    except (ImportError, OSError) as err:
        raise RuntimeError(f"the gmsh mesh of a section needs the gmsh package (pip install 'sloshride[cfd]') and "
                           f"its system libraries (Debian: apt-get install {' '.join(GMSH_SYSTEM_PACKAGES)}); "
                           f"loading it failed: {err}") from err
    return gmsh


def write_msh(outlines: list[np.ndarray], path: str | Path, *, cell_size: float, thickness: float) -> Path:
    """Write the gmsh mesh (MSH 2.2, ascii) of the chamber `outlines` (model units, m) extruded to `thickness`.

    Each outline becomes a plane surface at ``x = 0`` in the ``(y, z)``
    plane, meshed with quadrilaterals of target edge `cell_size` and extruded
    by one layer of cells to ``x = thickness``. Physical groups: ``front``
    (x = 0), ``back`` (x = thickness), ``walls`` (the extruded outline, walls
    included) and the volume ``fluid``. Needs the ``gmsh`` package (`load_gmsh`).
    """
    gmsh = load_gmsh()
    path = Path(path)
    gmsh.initialize(["-noenv"], readConfigFiles=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.model.add("section")
        geo = gmsh.model.geo
        fronts = []
        for poly in outlines:
            tags = [geo.addPoint(0.0, float(y), float(z), cell_size) for y, z in poly]
            lines = [geo.addLine(a, b) for a, b in zip(tags, tags[1:] + tags[:1], strict=True)]
            fronts.append(geo.addPlaneSurface([geo.addCurveLoop(lines)]))
            geo.mesh.setRecombine(2, fronts[-1])
        backs, volumes, walls = [], [], []
        for front in fronts:
            out = geo.extrude([(2, front)], thickness, 0.0, 0.0, numElements=[1], recombine=True)
            backs.append(out[0][1])
            volumes.append(out[1][1])
            walls += [tag for dim, tag in out[2:] if dim == 2]
        geo.synchronize()
        for dim, tags, name in ((2, fronts, "front"), (2, backs, "back"), (2, walls, "walls"), (3, volumes, "fluid")):
            gmsh.model.setPhysicalName(dim, gmsh.model.addPhysicalGroup(dim, tags), name)
        gmsh.option.setNumber("Mesh.Algorithm", 8)  # Frontal-Delaunay for quads
        gmsh.option.setNumber("Mesh.RecombinationAlgorithm", 1)  # Blossom
        gmsh.option.setNumber("Mesh.MeshSizeMax", cell_size)
        gmsh.option.setNumber("Mesh.MshFileVersion", 2.2)
        gmsh.option.setNumber("Mesh.Binary", 0)
        gmsh.model.mesh.generate(3)
        path.parent.mkdir(parents=True, exist_ok=True)
        gmsh.write(str(path))
    finally:
        gmsh.finalize()
    return path


def set_patch_types(boundary: str | Path, types: dict[str, str] | None = None) -> None:
    """Set the ``type`` of the named patches in an OpenFOAM ``constant/polyMesh/boundary`` file (`PATCH_TYPES`).

    ``gmshToFoam`` writes every physical surface as a ``patch``; a patch
    named in `types` but missing from the file raises ``ValueError`` naming
    the file, as does one whose block has no ``type`` entry.
    """
    path = Path(boundary)
    text = path.read_text()
    for name, kind in (PATCH_TYPES if types is None else types).items():
        block = re.compile(rf"(\n\s*{re.escape(name)}\s*\{{)([^}}]*)\}}")
        found = block.search(text)
        if found is None:
            raise ValueError(f"{path}: no patch {name!r} (the gmsh physical groups are {sorted(PATCH_TYPES)})")
        body, n = re.subn(r"(\n\s*type\s+)\w+;", rf"\g<1>{kind};", found[2], count=1)
        if not n:
            raise ValueError(f"{path}: patch {name!r} has no type entry")
        body = re.sub(r"\n\s*physicalType\s+\w+;", "", body)
        text = text[:found.start(2)] + body + text[found.end(2):]
    path.write_text(text)


def vertical_span(outline: np.ndarray, y: float) -> tuple[float, float]:
    """Lowest and highest ``z`` where the vertical line at `y` crosses the closed polygon `outline` ``(k, 2)``.

    ``ValueError`` when the line misses the polygon.
    """
    p, q = outline, np.roll(outline, -1, axis=0)
    lo, hi = np.minimum(p[:, 0], q[:, 0]), np.maximum(p[:, 0], q[:, 0])
    hit = (lo <= y) & (y <= hi) & (hi > lo)
    if not hit.any():
        raise ValueError(f"the vertical line y = {y!r} m misses the section")
    u = (y - p[hit, 0]) / (q[hit, 0] - p[hit, 0])
    z = p[hit, 1] + u * (q[hit, 1] - p[hit, 1])
    return float(z.min()), float(z.max())


def contains(outline: np.ndarray, point: tuple[float, float]) -> bool:
    """True when `point` (y, z) lies inside the closed polygon `outline` ``(k, 2)`` (even-odd ray casting)."""
    y, z = point
    p, q = outline, np.roll(outline, -1, axis=0)
    crosses = (p[:, 1] > z) != (q[:, 1] > z)
    with np.errstate(divide="ignore", invalid="ignore"):
        y_cross = p[:, 0] + (z - p[:, 1]) * (q[:, 0] - p[:, 0]) / (q[:, 1] - p[:, 1])
    return bool(np.count_nonzero(crosses & (y_cross > y)) % 2)

"""The gmsh mesh of any section for the OpenFOAM case (sloshride.cfd.section_mesh), without OpenFOAM.

The chamber outlines against the section's closed forms (vertices on the outline, the chords' area deficit), the
polygon helpers against closed forms, the patch-type edit on a boundary file as gmshToFoam writes it, and - with
the gmsh package - the written mesh: its front faces tile the outlines exactly, and each wall is a line of nodes.
The level-liquid clip at a sump's shelf (sloshride.section.Line.clip), which the sump polygon's CFD check found.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from conftest import gmsh_or_skip

from sloshride import GRAVITY
from sloshride import section as sections
from sloshride.cfd.case import polygon_area
from sloshride.cfd.section_mesh import (
    GMSH_SYSTEM_PACKAGES,
    chamber_outlines,
    contains,
    set_patch_types,
    vertical_span,
    write_msh,
)
from sloshride.theory import section_fem

#: A polygon with a sump (not convex), 1.6 x 1.0 with a 0.8 x 0.3 sump, and an off-centre wall in the sump.
SUMP = [[-0.8, 0.3], [-0.4, 0.3], [-0.4, 0.0], [0.4, 0.0], [0.4, 0.3], [0.8, 0.3], [0.8, 1.0], [-0.8, 1.0]]


def _rounded(walls=()) -> sections.Section:
    return sections.rounded_rectangle(1.6, 1.0, 0.25, walls)


# --------------------------------------------------------------------------- chamber outlines
def test_chamber_outlines_lie_on_the_outline_and_lose_the_chords_segments():
    """Every vertex of the rounded rectangle's outline lies on its arcs or its straight sides, and the polygon's area
    falls short of the section's by exactly the circular segments cut off by the chords: ``n r^2 / 2 (d - sin d)``
    per quarter arc of ``n`` chords of angle ``d = pi / (2 n)``."""
    sec, h, r = _rounded(), 0.02, 0.25
    (poly,) = chamber_outlines(sec, h)
    centres = np.array([(0.55, 0.25), (0.55, 0.75), (-0.55, 0.75), (-0.55, 0.25)])
    on_arc = np.min(np.abs(np.linalg.norm(poly[:, None, :] - centres[None], axis=2) - r), axis=1) < 1e-12
    on_side = (np.abs(np.abs(poly[:, 0]) - 0.8) < 1e-12) | (np.abs(poly[:, 1] - 0.5) > 0.5 - 1e-12)
    assert np.all(on_arc | on_side)
    n = math.ceil(r * math.pi / 2 / h)
    d = math.pi / (2 * n)
    deficit = 4 * n * r**2 / 2 * (d - math.sin(d))
    assert polygon_area(poly) == pytest.approx(sec.area - deficit, rel=1e-12)
    chords = np.hypot(*np.diff(np.vstack([poly, poly[:1]]), axis=0).T)
    assert chords[chords < 0.4].max() <= h  # the arcs' chords; the straight sides (0.5 and 1.1 m) are left to gmsh


def test_chamber_outlines_split_at_the_walls():
    """An off-centre wall splits the outline into two chambers whose areas add up to the whole polygon's and whose
    shared edge is the wall: the left chamber ends at y = w, the right one starts there."""
    w = 0.3
    whole, = chamber_outlines(_rounded(), 0.02)
    left, right = chamber_outlines(_rounded((w,)), 0.02)
    assert polygon_area(left) + polygon_area(right) == pytest.approx(polygon_area(whole), rel=1e-12)
    assert left[:, 0].max() == pytest.approx(w, abs=1e-15) and right[:, 0].min() == pytest.approx(w, abs=1e-15)
    assert polygon_area(right) == pytest.approx(float(sections.rounded_rectangle(1.6, 1.0, 0.25).area) / 2
                                                - 1.0 * w, rel=1e-3)  # the chords' deficit, 1e-4 of the area


def test_chamber_outlines_refuse_a_bad_spacing():
    with pytest.raises(ValueError, match="spacing=0.0 must be a positive length"):
        chamber_outlines(_rounded(), 0.0)


# --------------------------------------------------------------------------- polygon helpers
def test_vertical_span_and_contains_on_the_sump_polygon():
    poly = np.array(SUMP, dtype=float)
    assert vertical_span(poly, 0.0) == (0.0, 1.0)
    assert vertical_span(poly, -0.6) == (0.3, 1.0)  # the shelf, above the sump
    with pytest.raises(ValueError, match="misses the section"):
        vertical_span(poly, 0.9)
    assert contains(poly, (0.0, 0.1)) and not contains(poly, (0.6, 0.1)) and contains(poly, (0.6, 0.5))


# --------------------------------------------------------------------------- boundary patch types
_BOUNDARY = """FoamFile
{
    version     2.0;
    format      ascii;
    class       polyBoundaryMesh;
    location    "constant/polyMesh";
    object      boundary;
}

3
(
    front
    {
        type            patch;
        physicalType    patch;
        nFaces          10;
        startFace       20;
    }
    walls
    {
        type            patch;
        physicalType    patch;
        nFaces          4;
        startFace       30;
    }
    back
    {
        type            patch;
        physicalType    patch;
        nFaces          10;
        startFace       34;
    }
)
"""


def test_set_patch_types_edits_the_named_patches_only(tmp_path):
    path = tmp_path / "boundary"
    path.write_text(_BOUNDARY)
    set_patch_types(path)
    text = path.read_text()
    blocks = {name: text[text.index(f"    {name}\n"):].split("}")[0] for name in ("front", "walls", "back")}
    assert "type            empty;" in blocks["front"] and "type            empty;" in blocks["back"]
    assert "type            wall;" in blocks["walls"] and "physicalType" not in text
    for name, (count, start) in {"front": (10, 20), "walls": (4, 30), "back": (10, 34)}.items():
        assert f"nFaces          {count};" in blocks[name] and f"startFace       {start};" in blocks[name]


def test_set_patch_types_names_a_missing_patch(tmp_path):
    path = tmp_path / "boundary"
    path.write_text(_BOUNDARY.replace("walls", "sides"))
    with pytest.raises(ValueError, match=rf"{path}: no patch 'walls'"):
        set_patch_types(path)


# --------------------------------------------------------------------------- the gmsh mesh
def _front_cells(path):
    """Node coordinates (y, z) of every element of the physical surface ``front`` of a written mesh, and the node
    coordinates of every mesh node."""
    gmsh = gmsh_or_skip()
    gmsh.initialize(["-noenv"], readConfigFiles=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.open(str(path))
        groups = {gmsh.model.getPhysicalName(d, t): (d, t) for d, t in gmsh.model.getPhysicalGroups()}
        tags, coords, _ = gmsh.model.mesh.getNodes()
        xyz = dict(zip(tags, coords.reshape(-1, 3), strict=True))
        cells = []
        for entity in gmsh.model.getEntitiesForPhysicalGroup(*groups["front"]):
            types, _, nodes = gmsh.model.mesh.getElements(2, entity)
            for kind, conn in zip(types, nodes, strict=True):
                k = gmsh.model.mesh.getElementProperties(kind)[3]
                cells += [np.array([xyz[n][1:] for n in row]) for row in conn.reshape(-1, k)]
        return cells, np.array(list(xyz.values())), sorted(groups)
    finally:
        gmsh.finalize()


def test_written_mesh_tiles_the_chambers_and_keeps_the_wall(tmp_path):
    """The front faces of the written mesh cover the chambers' polygons exactly (area to rounding), none crosses the
    wall, the wall is a line of nodes from the bottom of the section to its top, and the mesh has the physical
    groups the OpenFOAM case names."""
    gmsh_or_skip()
    w, h = 0.3, 0.05
    outlines = chamber_outlines(_rounded((w,)), h)
    cells, nodes, groups = _front_cells(write_msh(outlines, tmp_path / "m.msh", cell_size=h, thickness=0.1))
    assert groups == ["back", "fluid", "front", "walls"]
    assert sum(polygon_area(c) for c in cells) == pytest.approx(sum(polygon_area(o) for o in outlines), rel=1e-12)
    assert all(c[:, 0].max() <= w + 1e-12 or c[:, 0].min() >= w - 1e-12 for c in cells)
    on_wall = np.sort(nodes[(np.abs(nodes[:, 1] - w) < 1e-12) & (nodes[:, 0] == 0.0), 2])
    assert on_wall[0] == pytest.approx(0.0, abs=1e-12) and on_wall[-1] == pytest.approx(1.0, abs=1e-12)
    assert np.diff(on_wall).max() <= 1.5 * h


# --------------------------------------------------------------------------- a sump's shelf at the fill level
def test_level_at_the_sump_shelf_is_the_sump_liquid():
    """At the fill whose level is the shelf of the sump, the liquid is the sump: its area is the sump's, its free
    surface the sump's width (the limit from below), and its modes are those just below that fill (the clip used to
    keep the shelf as a zero-depth sliver, and the finite elements failed on it)."""
    sec = sections.polygon(SUMP, [0.15])
    shelf = 0.3
    liquid = sec.liquid(shelf)
    assert sum(c.region.area for c in liquid) == pytest.approx(0.8 * 0.3, rel=1e-14)
    assert [c.surface_width for c in liquid] == pytest.approx([0.55, 0.25], rel=1e-14)
    below = section_fem.first_mode(sec, shelf - 1e-9, gravity=GRAVITY, viscosity=1e-6)["natural_frequency"]
    at = section_fem.first_mode(sec, shelf, gravity=GRAVITY, viscosity=1e-6)["natural_frequency"]
    assert at == pytest.approx(below, rel=1e-6)


def test_ci_installs_the_libraries_gmsh_needs():
    """.ci/run installs every Debian package `load_gmsh` names, so the gmsh tests run in CI, not skip."""
    ci = (Path(__file__).resolve().parents[1] / ".ci" / "run").read_text()
    apt = ci[ci.index("apt-get install"):].split("> /dev/null")[0].split()
    assert set(GMSH_SYSTEM_PACKAGES) <= set(apt), sorted(set(GMSH_SYSTEM_PACKAGES) - set(apt))

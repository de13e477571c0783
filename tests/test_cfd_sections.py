"""The OpenFOAM case of a non-circular section (sloshride.cfd.case ``stretch``, ``walls``, ``section``; config
``cfd.section``).

Without OpenFOAM: the geometry of the elliptical case (the circle of the same area, stretched), its sampling
lines on the ellipse, the gmsh geometry of every other section, the config errors, and the committed datasets
(data/raw/openfoam_elliptical and the linear checks of the walled circle, the rounded rectangle and the sump
polygon with its off-centre wall) against each section's linear theory (sloshride.theory.section_fem). With
OpenFOAM (skipped without ``interFoam``, and gmsh for its sections; slow): the exact checks per shape (the
ellipse, the circle with its central wall, the rounded rectangle, the sump polygon with its off-centre wall) -
a full tank under the lateral step moves rigidly, a tank at rest under a constant roll angle, started in the
tilted hydrostatic state of its section (sloshride.section), stays there, and a slow lateral ramp leaves the
exact shift.
"""

from __future__ import annotations

import functools
import math
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from conftest import gmsh_or_skip, largest_line_above

from sloshride import GRAVITY, config, config_checks
from sloshride import section as sections
from sloshride.cfd.case import (
    CaseSpec,
    geometry_from_tank,
    reference_point,
    settings_from_config,
    surface_line_positions,
    surface_line_spans,
    tank_from_config,
    topo_set_dict,
)
from sloshride.cfd.post import modal_frequencies, read_forces_dat, tipping_moment, zero_crossing_frequency
from sloshride.cfd.section_mesh import chamber_outlines, contains, vertical_span
from sloshride.tank import Tank
from sloshride.theory import section_fem

ROOT = Path(__file__).resolve().parents[1]
RAW = ROOT / "data" / "raw" / "openfoam_elliptical"
#: The linear checks: a 1 m/s^2 step (0.1 s) at SMALL_FILLS, on the default 10 mm and on 6.6 mm cells.
SMALL = ROOT / "data" / "raw" / "openfoam_elliptical_small"
SMALL_FINE = ROOT / "data" / "raw" / "openfoam_elliptical_small_6.6mm"
SMALL_FILLS = [0.1, 0.3, 0.5, 0.7, 0.9]
#: The same linear check (1 m/s^2 step, 10 mm) of the circle with the central compartment wall, of the rounded
#: rectangle and of the sump polygon with its off-centre wall (gmsh meshes; the polygon's section is in its overlay).
WALLED = ROOT / "data" / "raw" / "openfoam_circular_compartments_small"
ROUNDED = ROOT / "data" / "raw" / "openfoam_rounded_rectangle_small"
SUMP = ROOT / "data" / "raw" / "openfoam_sump_polygon_small"
#: The sections of the exact checks: the O-grid's (ellipse, walled circle) and gmsh's (the other two).
SECTIONS = ["elliptical", "circular_compartments", "rounded_rectangle", "sump_polygon"]
FILLS = [round(0.1 * k, 1) for k in range(1, 10)]
RADIUS, LENGTH, DENSITY = 0.3, 1.0, 1000.0
STEP = {"acceleration": 5.0, "duration": 0.1}
HARMONIC = {"amplitude": 0.02, "frequency": 4.0}
needs_blockmesh = pytest.mark.skipif(shutil.which("blockMesh") is None,
                                     reason="blockMesh (OpenFOAM) is not on PATH")
needs_interfoam = pytest.mark.skipif(shutil.which("interFoam") is None,
                                     reason="interFoam (OpenFOAM) is not on PATH; the exact checks need it")


def _config(**cfd) -> dict:
    """The default config with `cfd` keys set; its shapes.sections also hold the sump polygon of SUMP's overlay."""
    cfg = config.with_defaults(yaml.safe_load((ROOT / "config.yaml").read_text()), config.load_schema())
    cfg["cfd"].update(cfd)
    cfg["shapes"]["sections"]["sump_polygon"] = _overlay(SUMP)["shapes"]["sections"]["sump_polygon"]
    return cfg


def _overlay(folder: Path) -> dict:
    """The cfd.yaml overlay that regenerates a committed linear check."""
    return yaml.safe_load((folder / "cfd.yaml").read_text())


def _needs_gmsh(section: str) -> None:
    """Skip without the gmsh package for the sections the O-grid does not mesh."""
    if section in ("rounded_rectangle", "sump_polygon"):
        gmsh_or_skip()


def _tank(section: str = "elliptical") -> Tank:
    """The tank of `cfd.section = section`: a shapes.sections entry at the capacity of the paper's tank."""
    return tank_from_config(_config(section=section))


def _ellipse() -> Tank:
    return _tank("elliptical")


def _spec(fill: float, excitation: str = "step", params: dict | None = None, *, section: str = "elliptical",
          **settings) -> CaseSpec:
    return CaseSpec(**geometry_from_tank(_tank(section)), length=LENGTH, density=DENSITY, fill=fill,
                    excitation=excitation, excitation_params=STEP if params is None else params,
                    settings=settings_from_config(**settings))


# --------------------------------------------------------------------------- geometry and config
def test_elliptical_case_is_the_equal_area_circle_stretched():
    tank = _ellipse()
    # shapes.sections.elliptical: width / height 1.6 at the capacity of the paper's tank
    assert (tank.shape, tank.length, tank.density) == ("elliptical", LENGTH, DENSITY)
    assert tank.width / tank.height == pytest.approx(1.6, rel=1e-14)
    assert tank.section.area == pytest.approx(math.pi * RADIUS**2, rel=1e-13)
    g = geometry_from_tank(tank)
    sy, sz = g["stretch"]
    assert g["radius"] == pytest.approx(RADIUS, rel=1e-14)  # the circle of the same area
    assert sy * sz == pytest.approx(1.0, rel=1e-14) and sy / sz == pytest.approx(1.6, rel=1e-14)
    spec = _spec(0.5)
    assert (2 * spec.half_width, 2 * spec.half_height) == pytest.approx((tank.width, tank.height), rel=1e-14)
    assert not spec.circular
    assert geometry_from_tank(Tank(RADIUS, LENGTH, DENSITY)) == {"radius": RADIUS, "stretch": (1.0, 1.0)}


def test_sampling_lines_end_on_the_ellipse():
    spec = _spec(0.5)
    s = spec.similarity.scale
    a, b = s * spec.half_width, s * spec.half_height
    spans = surface_line_spans(spec)
    assert len(spans) == spec.settings.surface_lines
    for y, centre, half in spans:
        assert abs(y) < a and centre == pytest.approx(b, rel=1e-14)
        assert (y / a) ** 2 + (half / b) ** 2 == pytest.approx(1.0, rel=1e-12)


def test_an_unknown_cfd_section_is_a_config_error():
    with pytest.raises(config.ConfigError, match=r"cfd\.section = 'oval' is not a key of shapes\.sections; allowed: "
                                                 r"circular, elliptical, rounded_rectangle, circular_compartments"):
        config_checks.validate(_config(section="oval"), config.load_schema())


@pytest.mark.parametrize("section", ["rounded_rectangle", "sump_polygon", "offset"])
def test_other_sections_are_meshed_by_gmsh(section):
    """Any section the O-grid does not mesh (another shape, a wall off the centre) is a gmsh case: its block, no
    stretch, half its height as ``radius``, its walls; the config accepts it; its sampling lines end on the outline
    and skip the walls, and its pressure reference lies in the air of its first chamber."""
    cfg = _config(section=section)
    cfg["shapes"]["sections"]["offset"] = {"shape": "circular", "compartments": [0.1]}
    config_checks.validate(cfg, config.load_schema())
    tank = tank_from_config(cfg)
    g = geometry_from_tank(tank)
    sec = tank.section
    assert g == {"radius": pytest.approx(0.5 * sec.height, rel=1e-14), "stretch": (1.0, 1.0),
                 "walls": tuple(sec.compartments), "section": g["section"]}
    assert sections.from_config(g["section"]) == sec
    spec = CaseSpec(**g, length=LENGTH, density=DENSITY, fill=0.5, excitation="step", excitation_params=STEP)
    assert spec.gmsh and not spec.circular and spec.outline_section == sec
    s = spec.similarity.scale
    outline = sec.outline(4096).T
    for y, centre, half in surface_line_spans(spec):
        lo, hi = vertical_span(outline, y / s)
        assert (centre - half, centre + half) == pytest.approx((s * lo, s * hi), rel=1e-12)
        assert min(abs(y / s - w) for w in sec.compartments or [np.inf]) > 1e-3 * sec.height
    y, z = reference_point(spec)
    first = chamber_outlines(sec, 0.001)[0]
    assert contains(first, (y, z)) and z > 0.9 * sec.height


def test_gmsh_geometry_must_be_the_sections():
    g = geometry_from_tank(_tank("rounded_rectangle"))
    with pytest.raises(ValueError, match=r"a gmsh case .* needs .*'radius': 0\.21380229393206"):
        CaseSpec(**{**g, "radius": RADIUS}, length=LENGTH, density=DENSITY, fill=0.5, excitation="step",
                 excitation_params=STEP)
    with pytest.raises(ValueError, match=r"a gmsh case .* needs .*'walls': \(\)"):
        CaseSpec(**{**g, "walls": (0.0,)}, length=LENGTH, density=DENSITY, fill=0.5, excitation="step",
                 excitation_params=STEP)


def test_central_wall_geometry_and_sampling_lines():
    g = geometry_from_tank(_tank("circular_compartments"))
    assert g == {"radius": pytest.approx(RADIUS, rel=1e-14), "stretch": (1.0, 1.0), "walls": (0.0,)}
    spec = _spec(0.5, section="circular_compartments")
    assert not spec.circular and not spec.stretched
    y = surface_line_positions(spec)  # 41 lines; the one on the wall left out
    assert y.size == spec.settings.surface_lines - 1 and np.min(np.abs(y)) > 0.01 * RADIUS
    text = topo_set_dict(spec)
    eps = 1e-3 * spec.settings.cell_size * spec.settings.scale
    big = 10 * max(LENGTH, 2 * RADIUS) * spec.settings.scale  # beyond the slab and the section
    assert f"box (-{big:.12g} -{eps:.12g} -{big:.12g}) ({big:.12g} {eps:.12g} {big:.12g})" in text
    assert "setToFaceZone" in text


def test_off_centre_o_grid_walls_and_odd_divisions_are_refused():
    with pytest.raises(ValueError, match=r"walls=\(0\.1,\): .* allowed: \(\) or \(0\.0,\)"):
        CaseSpec(radius=RADIUS, length=LENGTH, density=DENSITY, fill=0.5, excitation="step", excitation_params=STEP,
                 walls=(0.1,))
    # round(1.21 R / 0.0099) = 37: no plane of faces at y = 0
    with pytest.raises(ValueError, match=r"cfd\.settings\.cell_size = 0\.0099: the central wall needs an even "
                                         r"number of O-grid divisions across \(round\(1\.21 R / cell_size\) = 37\)"):
        _spec(0.5, section="circular_compartments", cell_size=0.0099)


def test_bad_stretch_raises():
    with pytest.raises(ValueError, match=r"stretch=\(1\.0, 0\.0\) must be two positive numbers"):
        CaseSpec(radius=RADIUS, length=LENGTH, density=DENSITY, fill=0.5, excitation="step",
                 excitation_params=STEP, stretch=(1.0, 0.0))


# --------------------------------------------------------------------------- committed elliptical dataset
def _committed(excitation: str) -> list[float]:
    present = [f for f in FILLS if (RAW / excitation / f"fill_{f:.3f}.dat").exists()]
    assert present == FILLS, f"{RAW}/{excitation}: missing fills {sorted(set(FILLS) - set(present))}"
    return present


def test_committed_elliptical_dataset_and_provenance():
    for excitation in ("step", "harmonic"):
        for f in _committed(excitation):
            for name in (f"force_{f:.3f}.dat", f"surface_{f:.3f}.csv"):
                assert (RAW / excitation / name).exists(), name
    sy, sz = geometry_from_tank(_ellipse())["stretch"]
    for folder, acceleration, cell in ((RAW, 5.0, 0.01), (SMALL, 1.0, 0.01), (SMALL_FINE, 1.0, 0.0066)):
        text = (folder / "PROVENANCE.md").read_text()
        assert f"# Provenance of data/raw/{folder.name}" in text
        assert f"transformPoints -scale '(1 {sy:.12g} {sz:.12g})'" in text
        assert "'shape': 'elliptical'" in text
        assert f"'step': {{'type': 'step', 'acceleration': {acceleration}, 'duration': 0.1}}" in text
        assert f"'cell_size': {cell}," in text
    for f in SMALL_FILLS:
        assert (SMALL / "step" / f"fill_{f:.3f}.dat").exists() and (SMALL_FINE / "step" / f"fill_{f:.3f}.dat").exists()


@functools.cache
def _theory_omega(fill: float, section: str = "elliptical") -> float:
    """First natural frequency of the comparison's `section` at `fill` from its linear theory, rad/s."""
    return section_fem.first_mode(_tank(section).section, fill, gravity=GRAVITY,
                                  viscosity=1e-6)["natural_frequency"]


def _frequency_errors(folder: Path, fills: list[float], section: str = "elliptical") -> np.ndarray:
    """CFD first-mode frequency (zero crossings of the step moment after 1 s, as for the circle) over the
    section's linear theory, minus 1, at `fills` of the committed step files in `folder`."""
    out = []
    for f in fills:
        m = read_forces_dat(folder / "step" / f"fill_{f:.3f}.dat")
        w_cfd = zero_crossing_frequency(m["time"].to_numpy(), tipping_moment(m), t_start=1.0)
        out.append(w_cfd / _theory_omega(f, section) - 1)
    return np.array(out)


def test_committed_linear_check_first_mode_frequency_against_section_theory():
    """Issue 24 item 4: in the linear regime (a 1 m/s^2 step) on the 6.6 mm mesh the CFD first-mode frequency
    of the ellipse is within 2 % of the section's linear theory at every fill of the check."""
    errors = _frequency_errors(SMALL_FINE, SMALL_FILLS)
    assert np.all(np.abs(errors) < 0.02), dict(zip(SMALL_FILLS, np.round(errors, 4), strict=True))


def test_committed_central_wall_check_first_mode_frequency_against_section_theory():
    """Issue 24 item 4 for compartments: the circle with its central wall (each chamber a half circle) under a
    1 m/s^2 step on the default 10 mm mesh: the CFD first-mode frequency is within 2 % of the section's linear
    theory (the chambers' first mode, sloshride.theory.section_fem) at every fill of the check."""
    errors = _frequency_errors(WALLED, SMALL_FILLS, "circular_compartments")
    assert np.all(np.abs(errors) < 0.02), dict(zip(SMALL_FILLS, np.round(errors, 4), strict=True))
    text = (WALLED / "PROVENANCE.md").read_text()
    assert "# Provenance of data/raw/openfoam_circular_compartments_small" in text
    assert "'compartments': [0.0]" in text and "`topoSet` + `createBaffles`" in text
    assert "'step': {'type': 'step', 'acceleration': 1.0, 'duration': 0.1}" in text


def _chamber_frequency_errors(folder: Path, fills: list[float], section: str) -> np.ndarray:
    """CFD frequency of each chamber's first mode (`modal_frequencies`, after 1 s, from the theory's) over the
    section's linear theory, minus 1, lowest first, at `fills` of the committed step files: shape (fills, 2)."""
    sec = _tank(section).section
    out = []
    for f in fills:
        theory = np.sort([math.sqrt(GRAVITY * float(c.kappa[0]))
                          for c, _ in section_fem.section_modes(sec, f, n_modes=1)])
        m = read_forces_dat(folder / "step" / f"fill_{f:.3f}.dat")
        out.append(modal_frequencies(m["time"].to_numpy(), tipping_moment(m), theory, t_start=1.0) / theory - 1)
    return np.array(out)


def test_committed_gmsh_checks_first_mode_frequency_against_section_theory():
    """Issue 24 item 4 on gmsh meshes (1 m/s^2 step, default 10 mm): the rounded rectangle's first-mode frequency
    (zero crossings, as for the others) and the sump polygon's, whose off-centre wall makes two chambers sloshing
    at different frequencies (a two-mode fit, `modal_frequencies`), are within 2 % of the section's linear theory
    at every fill of the check. The polygon's narrower chamber is a finding, not asserted (docs/model/cfd.md)."""
    rounded = _frequency_errors(ROUNDED, SMALL_FILLS, "rounded_rectangle")
    assert np.all(np.abs(rounded) < 0.02), dict(zip(SMALL_FILLS, np.round(rounded, 4), strict=True))
    sump = _chamber_frequency_errors(SUMP, SMALL_FILLS, "sump_polygon")
    assert np.all(np.abs(sump[:, 0]) < 0.02), dict(zip(SMALL_FILLS, np.round(sump[:, 0], 4), strict=True))
    for folder in (ROUNDED, SUMP):
        text = (folder / "PROVENANCE.md").read_text()
        assert f"# Provenance of data/raw/{folder.name}" in text and "converted by `gmshToFoam`" in text
        assert "'step': {'type': 'step', 'acceleration': 1.0, 'duration': 0.1}" in text
        assert _overlay(folder)["fills"] == SMALL_FILLS
    assert "'compartments': [0.0683939987236546" in (SUMP / "PROVENANCE.md").read_text()


def test_modal_frequencies_separates_two_chambers():
    """Two damped modes plus an offset are recovered exactly (to the solver's tolerance) from guesses 5 % off; a
    guess with no mode near it is refused."""
    t = np.linspace(0.0, 5.0, 5001)
    m = 3 + 2 * np.exp(-0.1 * t) * np.cos(7.0 * t + 0.3) + 1.2 * np.exp(-0.2 * t) * np.sin(9.3 * t + 1.0)
    np.testing.assert_allclose(modal_frequencies(t, m, [7.35, 8.85], t_start=1.0), [7.0, 9.3], rtol=1e-8)
    single = 3 + 2 * np.exp(-0.1 * t) * np.cos(7.0 * t + 0.3)
    with pytest.raises(ValueError, match="no mode separated"):
        modal_frequencies(t, single, [7.0, 8.0], t_start=1.0)


def test_committed_elliptical_frequency_error_falls_with_the_cell_size():
    """At low fill the mapped mesh's error dominates (the amplitude adds nothing there: the 1 and 5 m/s^2 steps
    agree to 0.1 point at fill 0.3): the 6.6 mm cells come closer to theory than the 10 mm cells."""
    low = [0.1, 0.3]
    coarse, fine = _frequency_errors(SMALL, low), _frequency_errors(SMALL_FINE, low)
    assert np.all(np.abs(fine) < np.abs(coarse)), (coarse, fine)


def test_committed_elliptical_step_hardens_at_half_fill():
    """At half fill the ellipse (depth / width 0.31) hardens with amplitude: on the same 10 mm mesh the paper's
    5 m/s^2 step gives a first-mode frequency more than 1 % (of theory) above the 1 m/s^2 step's; the circle at
    half fill (depth / width 0.5) is below theory instead (tests/test_cfd.py)."""
    (large,), (small,) = _frequency_errors(RAW, [0.5]), _frequency_errors(SMALL, [0.5])
    assert large - small > 0.01, (large, small)


def test_committed_elliptical_harmonic_response_at_forcing_frequency():
    # as for the circle (tests/test_cfd.py): above 2 Hz only the 4 Hz forcing is sustained
    for f in _committed("harmonic"):
        assert largest_line_above(RAW / "harmonic" / f"fill_{f:.3f}.dat") == pytest.approx(4.0, abs=0.2), f


def test_committed_elliptical_surface_conserves_liquid_area():
    tank = _ellipse()
    sec = tank.section
    a, b = tank.width / 2, tank.height / 2
    for f in _committed("step"):
        s = pd.read_csv(RAW / "step" / f"surface_{f:.3f}.csv")
        for t, g in s.groupby("time"):
            y = g["y"].to_numpy()
            bottom = b - b * np.sqrt(1 - (y / a) ** 2)
            area = np.sum(g["elevation"].to_numpy() - bottom) * (2 * a / y.size)
            # midpoint rule over 41 lines, as for the circle (tests/test_cfd.py): 1 %
            assert area == pytest.approx(float(sec.liquid_area(f)), rel=0.01), (f, t)


# --------------------------------------------------------------------------- with blockMesh: the initial state
@needs_blockmesh
@pytest.mark.parametrize("section", SECTIONS)
@pytest.mark.parametrize("tilt", [0.0, 0.3])
def test_initial_liquid_is_the_exact_state(tmp_path, tilt, section):
    """The mesh of the section (the O-grid mapped onto the ellipse or the circle's with its central wall; gmsh's
    of the rounded rectangle and the sump polygon) holds the liquid of `sloshride.section`: the same area and the
    same centroid - level at ``F H`` or, with ``initial_roll``, re-levelled at that area normal to the tilted
    gravity (each chamber at its own area) - to the polygonal wall's deficit plus the bound on the cut cells'
    centroids (measured 2026-12-23: at most 7.4e-5 m against tolerances of 3.8e-4 to 7.6e-4 m)."""
    _needs_gmsh(section)
    from sloshride.cfd.case import mesh_case
    from sloshride.cfd.post import liquid_centroid
    from sloshride.coupling.motion import TankMotion, motion_table
    fill = 0.4
    t = np.linspace(0.0, 1.1, 12)
    zero = np.zeros_like(t)
    table = motion_table(TankMotion(t, np.full_like(t, tilt), zero, zero, zero), case="rest under roll")
    spec = _spec(fill, "motion", {"table": table, "initial_roll": tilt}, section=section, end_time=1.0,
                 monitoring_times=(0.5,))
    case = mesh_case(spec, tmp_path / "case", log=tmp_path / "mesh.log")
    tank = _tank(section)
    got = np.array(liquid_centroid(case, spec, "0"))
    exact = np.array([float(v) for v in tank.tilted_liquid_centroid(fill, -tilt)])
    # the wall's area deficit in centroid terms, and the cut cells' alpha-weighted centroids (`liquid_centroid`)
    tol = 3 * _polygon_error(spec) * tank.section.height + _interface_bound(case, spec)
    shift = np.linalg.norm(exact - [0.0, float(tank.centroid_height(fill))])
    np.testing.assert_allclose(got, exact, rtol=0, atol=tol)
    if tilt:  # the centroid moved along the section's own curve, far more than the tolerance (the walls hold
        # the liquid back: 17 tolerances at 0.3 rad for the circle with its central wall, 88 for the sump polygon)
        assert shift > 15 * tol
    if spec.walls and not spec.gmsh:  # the wall: both sides of the n + 2 m faces on the vertical diameter
        from sloshride.cfd.case import _patch_range
        n, m = spec.settings.mesh_divisions(spec.radius)
        assert _patch_range(case / "constant/polyMesh/boundary", "walls")[1] == 4 * n + 2 * (n + 2 * m)
    if spec.gmsh:  # the patch walls is the meshed outline and both sides of every wall: its length in the plane
        outlines = chamber_outlines(spec.outline_section, spec.settings.cell_size)
        perimeter = sum(np.hypot(*np.diff(np.vstack([o, o[:1]]), axis=0).T).sum() for o in outlines)
        assert _wall_patch_length(case) / spec.similarity.scale == pytest.approx(perimeter, rel=1e-9)


def _interface_bound(case: Path, spec: CaseSpec) -> float:
    """Bound (physical m) on how far `liquid_centroid` (alpha-weighted cell centroids) can be from the centroid of
    the wet parts of the cells at time 0: ``sum alpha A d / sum alpha A`` over the cells the surface cuts, ``d`` the
    largest distance from a cell's centroid to its vertices (the wet part's centroid lies in the convex cell)."""
    from sloshride.cfd.case import cell_polygons, polygon_area, polygon_centroid
    from sloshride.cfd.post import read_alpha
    polys = cell_polygons(case)
    alpha = read_alpha(case, "0")
    area = np.array([polygon_area(p) for p in polys])
    reach = np.array([np.max(np.linalg.norm(p - polygon_centroid(p), axis=1)) for p in polys])
    cut = (alpha > 0) & (alpha < 1)
    return float(np.sum((alpha * area * reach)[cut]) / np.sum(alpha * area)) / spec.similarity.scale


def _wall_faces(case: Path) -> tuple[np.ndarray, np.ndarray]:
    """The faces of the patch ``walls`` (each a quad with two points on x = 0): their in-plane end points
    ``(n, 2, 2)`` and outward unit normals ``(n, 2)`` (the quad's diagonals' cross product), model units."""
    from sloshride.cfd.case import _foam_list, _patch_range
    mesh = case / "constant" / "polyMesh"
    pts = np.array([[float(x) for x in p.strip("()").split()] for p in _foam_list(mesh / "points")])
    faces = _foam_list(mesh / "faces")
    start, count = _patch_range(mesh / "boundary", "walls")
    ends, normals = [], []
    for f in range(start, start + count):
        quad = pts[[int(i) for i in faces[f][faces[f].index("(") + 1:-1].split()]]
        ends.append(quad[np.abs(quad[:, 0]) < 1e-12][:, 1:])
        n = np.cross(quad[2] - quad[0], quad[3] - quad[1])[1:]
        normals.append(n / np.hypot(*n))
    return np.array(ends), np.array(normals)


def _wall_patch_length(case: Path) -> float:
    """Total in-plane length of the faces of the patch ``walls``, model units."""
    ends, _ = _wall_faces(case)
    return float(np.sum(np.hypot(*(ends[:, 1] - ends[:, 0]).T)))


def _face_centre_moment_error(case: Path) -> float:
    """Relative error of the moment about O of a lateral pressure gradient (p = -y) on the wall faces, taken at the
    face centres (as OpenFOAM's forces do) against its exact integral over the same faces (Simpson: p and the
    lever ``y n_z - z n_y`` are linear along a face, their product quadratic)."""
    ends, n = _wall_faces(case)

    def integrand(q: np.ndarray) -> np.ndarray:  # p (y n_z - z n_y) at points q (n, 2), p = -y
        return -q[:, 0] * (q[:, 0] * n[:, 1] - q[:, 1] * n[:, 0])

    mid = ends.mean(axis=1)
    length = np.hypot(*(ends[:, 1] - ends[:, 0]).T)
    centre = np.sum(integrand(mid) * length)
    exact = np.sum(length / 6 * (integrand(ends[:, 0]) + 4 * integrand(mid) + integrand(ends[:, 1])))
    return abs(centre / exact - 1)


# --------------------------------------------------------------------------- with OpenFOAM: exact checks
def _run(spec: CaseSpec, case: Path):
    from sloshride.cfd.case import run_case
    from sloshride.cfd.post import to_physical_forces
    run_case(spec, case, log=case.parent / f"{case.name}.log")
    post = case / "postProcessing/forces/0"
    return (to_physical_forces(read_forces_dat(post / "force.dat"), spec, kind="force"),
            to_physical_forces(read_forces_dat(post / "moment.dat"), spec, kind="moment"))


def _polygon_error(spec: CaseSpec) -> float:
    """Relative area deficit of the mesh's polygonal wall: the O-grid's 2 pi^2 / (3 N^2) for N = 4 n wall faces
    (the circle's, kept by the affine map); gmsh's, that of its chamber outlines (exact, shoelace)."""
    if spec.gmsh:
        from sloshride.cfd.case import polygon_area
        sec = spec.outline_section
        return 1 - sum(polygon_area(o) for o in chamber_outlines(sec, spec.settings.cell_size)) / sec.area
    n, _ = spec.settings.mesh_divisions(spec.radius)
    return 2 * math.pi**2 / (3 * (4 * n) ** 2)


@pytest.mark.slow
@needs_interfoam
@pytest.mark.parametrize("section", SECTIONS)
def test_full_tank_under_step_is_rigid_openfoam(tmp_path, section):
    """Full section (with its walls, whose pressure the forces include), lateral step a: F_y = -m a, F_z = -m g,
    tipping moment -m a z_G (z_G the section's centroid height) during the step, zero after; m from the exact
    area, within the polygonal wall's deficit (the sections are symmetric: y_G = 0)."""
    _needs_gmsh(section)
    spec = _spec(1.0, section=section, cell_size=0.015, end_time=0.3, monitoring_times=(0.3,))
    case = tmp_path / "full"
    force, moment = _run(spec, case)
    sec = spec.outline_section
    m, z_g = DENSITY * LENGTH * sec.area, float(sec.centroid_height(1.0))
    # + the iterative solvers' residual level (the polygon's wall is exact; measured 2.3e-8 in the first two steps
    # after the step's onset, 5e-10 after)
    tol = 1.5 * _polygon_error(spec) + 1e-6
    t = force["time"].to_numpy()
    during, after = (t > 0.005) & (t < 0.095), t > 0.11
    a = STEP["acceleration"]
    np.testing.assert_allclose(force["total_y"].to_numpy()[during], -m * a, rtol=tol)
    np.testing.assert_allclose(force["total_z"].to_numpy(), -m * GRAVITY, rtol=tol)
    # the moment also carries the face-centre quadrature of the lateral pressure gradient on an unsymmetric mesh
    # (the sump polygon's: 2.49e-5, the measured deviation to three digits; about 1e-14 on the others)
    np.testing.assert_allclose(tipping_moment(moment)[during], -m * a * z_g,
                               rtol=tol + _face_centre_moment_error(case))
    assert np.max(np.abs(tipping_moment(moment)[after])) < 1e-6 * m * a * z_g


def _ramp_table(a_max: float, ramp: float, end: float) -> np.ndarray:
    """Lateral acceleration rising to `a_max` by the quintic smoothstep over `ramp` s (continuous to the second
    derivative, so the sloshing it leaves after ``omega ramp ~ 20`` is negligible), then held to `end`."""
    from sloshride.coupling.motion import TankMotion, motion_table
    t = np.linspace(0.0, end + 0.1, int(200 * (end + 0.1)) + 1)
    s = np.clip(t / ramp, 0.0, 1.0)
    zero = np.zeros_like(t)
    motion = TankMotion(t, zero, zero, zero, zero, lateral_acceleration=a_max * s**3 * (10 - 15 * s + 6 * s**2))
    return motion_table(motion, case="slow lateral ramp")


@pytest.mark.slow
@needs_interfoam
@pytest.mark.parametrize(("shape", "fill", "cell"), [
    ("circular", 0.3, 0.015), ("circular", 0.5, 0.015), ("circular", 0.7, 0.015), ("elliptical", 0.5, 0.015),
    # the walled chambers' four contact lines and smaller shift need the default 10 mm: 15 mm gives 2.05 % of the
    # shift, 10 mm 0.90 % (second order: (10/15)^2 = 0.44; measured 2026-12-23, docs/model/cfd.md)
    ("circular_compartments", 0.5, 0.01), ("rounded_rectangle", 0.5, 0.015)])
def test_slow_lateral_ramp_gives_the_exact_liquid_shift_openfoam(tmp_path, shape, fill, cell):
    """Issue 23 item 4: a lateral acceleration ramped slowly to 0.35 g leaves the liquid in the exact tilted
    state (free surface normal to the effective gravity at constant area): its centroid (from the alpha field)
    is `Tank.tilted_liquid_centroid` at ``-atan(a / g)`` - a circle about the axis, the ellipse along its own
    curve - within 1 % of the shift. The ramp leaves a small first-mode sloshing (about 1-1.6 % of the moment
    peak to peak); the fields are written half a first-mode period apart (linear theory), so the mean of the
    last two cancels it."""
    from sloshride.cfd.post import liquid_centroid
    _needs_gmsh(shape)
    tank = tank_from_config(_config(section=None if shape == "circular" else shape))
    a_max, ramp = 0.35 * GRAVITY, 4.0
    omega = section_fem.first_mode(tank.section, fill, gravity=GRAVITY, viscosity=1e-6)["natural_frequency"]
    half_period = math.pi / omega
    end = half_period * math.ceil((ramp + 1.5) / half_period)
    g = geometry_from_tank(tank)
    spec = CaseSpec(**g, length=LENGTH, density=DENSITY, fill=fill,
                    excitation="motion", excitation_params={"table": _ramp_table(a_max, ramp, end)},
                    settings=settings_from_config(cell_size=cell, end_time=end, write_interval=half_period,
                                                  monitoring_times=(end,)))
    case = tmp_path / "ramp"
    _run(spec, case)
    written = sorted((d for d in case.iterdir() if (d / "alpha.water").exists() and d.name != "0"),
                     key=lambda d: float(d.name))
    assert len(written) == 2  # purgeWrite 2: the last two writes, half a period apart
    got = np.mean([liquid_centroid(case, spec, d.name) for d in written], axis=0)
    exact = np.array([float(v) for v in tank.tilted_liquid_centroid(fill, -math.atan(a_max / GRAVITY))])
    level = np.array([0.0, float(tank.centroid_height(fill))])
    shift = np.linalg.norm(exact - level)
    assert np.linalg.norm(got - exact) < 0.01 * shift, (got, exact, shift)


@pytest.mark.slow
@needs_interfoam
@pytest.mark.parametrize("section", SECTIONS)
def test_rest_under_constant_roll_is_tilted_hydrostatic_openfoam(tmp_path, section):
    """Started in the tilted hydrostatic state the liquid stays there: F = m g (-sin, -cos) and the moment
    about O of that weight acting at the exact tilted centroid of the section (sloshride.section; with walls
    each chamber re-levelled at its own area - the sump polygon's two unequal chambers at different levels)."""
    _needs_gmsh(section)
    from sloshride.coupling.motion import TankMotion, motion_table
    theta, fill, end = math.radians(5.0), 0.5, 1.0
    t = np.linspace(0.0, end + 0.1, 12)
    zero = np.zeros_like(t)
    table = motion_table(TankMotion(t, np.full_like(t, theta), zero, zero, zero), case="rest under roll")
    spec = _spec(fill, "motion", {"table": table, "initial_roll": theta}, section=section, cell_size=0.015,
                 end_time=end, monitoring_times=(0.5,))
    case = tmp_path / "tilted"
    force, moment = _run(spec, case)
    sec = _tank(section).section
    m = DENSITY * LENGTH * float(sec.liquid_area(fill))
    y_c, z_c = (float(v) for v in sec.tilted_liquid_centroid(fill, -theta))
    f_y, f_z = -m * GRAVITY * math.sin(theta), -m * GRAVITY * math.cos(theta)
    tol = 5e-3 * m * GRAVITY  # the polygonal wall and the air's weight (1.2 / 1000 of the water's), as for the circle
    np.testing.assert_allclose(force["total_y"].to_numpy(), f_y, atol=tol)
    np.testing.assert_allclose(force["total_z"].to_numpy(), f_z, atol=tol)
    # 1 %, and the weight times the bound on where the VOF state's centroid lies (its cut cells; measured
    # 2026-12-23 on 15 mm cells: deviations 0.07-0.22 N m, m g x 0.05-0.19 mm, for all four sections)
    np.testing.assert_allclose(moment["total_x"].to_numpy(), y_c * f_z - z_c * f_y, rtol=0.01,
                               atol=m * GRAVITY * _interface_bound(case, spec))


def _fill_rows(heading: str, n_cells: int) -> list[list[str]]:
    """The cells of the table rows with `n_cells` columns whose first cell is a fill, in docs/model/cfd.md from
    `heading` to the next heading of level 2 or 3."""
    text = (ROOT / "docs" / "model" / "cfd.md").read_text()
    lines = text[text.index(heading):].splitlines()
    end = next((i for i, line in enumerate(lines[1:], 1) if line.startswith(("## ", "### "))), len(lines))
    rows = [[c.strip() for c in line.strip().strip("|").split("|")] for line in lines[:end]]
    return [cells for cells in rows if len(cells) == n_cells and cells[0].replace(".", "", 1).isdigit()]


def test_docs_frequency_table_is_the_committed_data():
    """docs/model/cfd.md ("Any section") quotes the frequency errors of the three committed sets: each printed
    value is the data's to its printed precision (0.01 point; theory to 1e-4 rad/s)."""
    sets = [(RAW, FILLS), (SMALL, SMALL_FILLS), (SMALL_FINE, SMALL_FILLS)]
    errors = [dict(zip(fills, _frequency_errors(folder, fills), strict=True)) for folder, fills in sets]
    rows = _fill_rows("## Any section", 5)
    for cells in rows:
        fill = float(cells[0])
        assert float(cells[1]) == pytest.approx(_theory_omega(fill), abs=5e-5)
        for cell, err in zip(cells[2:], errors, strict=True):
            if fill in err:
                assert float(cell.rstrip(" %")) == pytest.approx(100 * err[fill], abs=0.005 + 1e-9), (fill, cell)
            else:
                assert cell == ""
    assert len(rows) == len(FILLS)


def test_docs_central_wall_table_is_the_committed_data():
    """docs/model/cfd.md ("The central compartment wall") quotes the walled circle's frequency errors: each row is
    the data's to its printed precision (0.01 point; theory to 1e-4 rad/s), one row per fill of the check."""
    errors = dict(zip(SMALL_FILLS, _frequency_errors(WALLED, SMALL_FILLS, "circular_compartments"), strict=True))
    rows = _fill_rows("### The central compartment wall", 3)
    for fill, omega, error in ((float(c[0]), float(c[1]), float(c[2].rstrip(" %"))) for c in rows):
        assert omega == pytest.approx(_theory_omega(fill, "circular_compartments"), abs=5e-5)
        assert error == pytest.approx(100 * errors[fill], abs=0.005 + 1e-9), (fill, error)
    assert len(rows) == len(SMALL_FILLS)


def test_docs_gmsh_tables_are_the_committed_data():
    """docs/model/cfd.md ("Any other section: the gmsh mesh") quotes the rounded rectangle's and the sump polygon's
    frequency errors: each row is the data's to its printed precision (0.01 point; theory to 1e-4 rad/s)."""
    heading = "### Any other section: the gmsh mesh"
    rounded = dict(zip(SMALL_FILLS, _frequency_errors(ROUNDED, SMALL_FILLS, "rounded_rectangle"), strict=True))
    rows = _fill_rows(heading, 3)
    for fill, omega, error in ((float(c[0]), float(c[1]), float(c[2].rstrip(" %"))) for c in rows):
        assert omega == pytest.approx(_theory_omega(fill, "rounded_rectangle"), abs=5e-5)
        assert error == pytest.approx(100 * rounded[fill], abs=0.005 + 1e-9), (fill, error)
    assert len(rows) == len(SMALL_FILLS)
    sump = dict(zip(SMALL_FILLS, _chamber_frequency_errors(SUMP, SMALL_FILLS, "sump_polygon"), strict=True))
    sec = _tank("sump_polygon").section
    rows = _fill_rows(heading, 5)
    for cells in rows:
        fill = float(cells[0])
        theory = np.sort([math.sqrt(GRAVITY * float(c.kappa[0])) for c, _ in section_fem.section_modes(sec, fill)])
        for k in range(2):
            assert float(cells[1 + 2 * k]) == pytest.approx(theory[k], abs=5e-5)
            assert float(cells[2 + 2 * k].rstrip(" %")) == pytest.approx(100 * sump[fill][k], abs=0.005 + 1e-9)
    assert len(rows) == len(SMALL_FILLS)


@pytest.mark.slow
def test_elliptical_dataset_is_validated_against_the_ellipse_theory(default_workdir):
    """The default run validates each shapes.cfd dataset; the ellipse's against the ellipse's own theory (the
    comparison's scaled section: its frequencies are the shape comparison's), never the circle's or Table 4's,
    and with the free-surface check against the ellipse's own forced linear response."""
    import xarray as xr

    results = default_workdir / "results"
    eq = xr.open_dataset(results / "validation/equivalent_openfoam_elliptical.nc")
    sources = dict(zip(eq.identification.values, eq.method_source.values, strict=True))
    assert sources["theory"] == "results/parameters/theory_elliptical.nc" and "paper_table4" not in sources
    theory = xr.open_dataset(results / "parameters/theory_elliptical.nc").sel(identification="theory")
    shapes = xr.open_dataset(results / "shapes/comparison.nc").sel(shape="elliptical")
    for fill in shapes.fill.values:
        assert float(theory.natural_frequency.sel(fill=fill)) == pytest.approx(
            float(shapes.natural_frequency.sel(fill=fill)), rel=1e-12)
    assert int(theory.usable.sum()) == theory.fill.size  # h0 above the section at low fill is no flag here
    # the ellipse's constrained fit is tied by its section theory's heights, and its file says so
    assert xr.open_dataset(results / "parameters/openfoam_elliptical.nc").attrs["constrained_heights"].startswith(
        "section theory: h1 = a1 - g/omega^2")
    assert xr.open_dataset(results / "parameters/openfoam.nc").attrs["constrained_heights"] == "circular"
    bench = xr.open_dataset(results / "validation/bench_openfoam_elliptical.nc")
    assert bench.attrs["reference_label"].startswith("reference: linear theory")
    assert bench.attrs["tank_height_m"] == pytest.approx(_ellipse().height, rel=1e-12)
    summary = (results / "validation/summary_openfoam_elliptical.md").read_text()
    assert "free-surface correlation" in summary and "compartment walls" not in summary

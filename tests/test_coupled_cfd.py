"""The OpenFOAM case driven by a general planar rigid motion (sloshride.cfd.case ``motion`` excitation).

Without OpenFOAM: today's lateral cases are byte-identical to the files the
generator wrote before the motion extension (SHA-256 pinned below), a motion
table with only the lateral column set writes the same bytes as the lateral
case, the Froude scaling of rates and angular accelerations, bad tables.
With OpenFOAM (skipped without ``blockMesh`` / ``interFoam``; marked slow):
the exact checks of docs/model/coupled.md - a full tank under roll gives the
rigid-body force and moment, a tank at rest under a constant roll angle holds
(or oscillates about) the tilted hydrostatic state, and a pure lateral motion
reproduces the step case.
"""

from __future__ import annotations

import hashlib
import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from sloshride import GRAVITY as G
from sloshride.cfd.case import (
    CaseSpec,
    Similarity,
    cell_polygons,
    clip_below,
    mesh_case,
    motion_rows,
    polygon_area,
    polygon_centroid,
    settings_from_config,
    write_case,
    write_initial_alpha,
)
from sloshride.coupling.loads import rigid_part
from sloshride.coupling.motion import TankMotion, motion_table
from sloshride.tank import Tank
from sloshride.vehicle.halfcar import LiquidParameters

TANK = Tank(radius=0.3, length=1.0, density=1000.0)
STEP = {"acceleration": 5.0, "duration": 0.1}
HARMONIC = {"amplitude": 0.02, "frequency": 4.0}
#: SHA-256 over (relative path, bytes) of every file `write_case` wrote for fill 0.5 and default
#: settings with the generator of commit 75ef27e (before the motion excitation existed).
BEFORE = {"step": "b0894cae3670a2df88c8ef4274dd35f63120f22509d3b7b58ac837e4158d38d2",
          "harmonic": "e4401266b07f0a9bc223c6ef64a42d2a28b76025f36b5e759532c8f4027f799d",
          "rest": "29bfbeb2822371116a2ee4271d14d208933f33ee0137659601f001699101356a"}
needs_blockmesh = pytest.mark.skipif(shutil.which("blockMesh") is None,
                                     reason="blockMesh (OpenFOAM) is not on PATH")
needs_interfoam = pytest.mark.skipif(shutil.which("interFoam") is None,
                                     reason="interFoam (OpenFOAM) is not on PATH; the exact checks need it")


def _spec(excitation: str = "step", fill: float = 0.5, params: dict | None = None, **settings) -> CaseSpec:
    if params is None:
        params = STEP if excitation == "step" else HARMONIC if excitation == "harmonic" else {}
    return CaseSpec(radius=TANK.radius, length=TANK.length, density=TANK.density, fill=fill, excitation=excitation,
                    excitation_params=params, settings=settings_from_config(**settings))


def _files(case: Path) -> dict[str, bytes]:
    return {str(f.relative_to(case)): f.read_bytes() for f in sorted(case.rglob("*")) if f.is_file()}


def _digest(files: dict[str, bytes]) -> str:
    h = hashlib.sha256()
    for name, data in files.items():
        h.update(name.encode())
        h.update(data)
    return h.hexdigest()


def _table_values(data: bytes) -> np.ndarray:
    lines = data.decode().splitlines()
    assert lines[1] == "(" and lines[-1] == ")" and int(lines[0]) == len(lines) - 3
    return np.array([[float(v) for v in ln.replace("(", " ").replace(")", " ").split()] for ln in lines[2:-1]])


def _lateral_motion_spec(spec: CaseSpec, **settings) -> CaseSpec:
    """The lateral case as a ``motion`` case: the same nodes, only the lateral column set."""
    t, a = spec.table()
    zero = np.zeros_like(t)
    motion = TankMotion(t, zero, zero, zero, zero, lateral_acceleration=a)
    return _spec("motion", spec.fill, {"table": motion_table(motion, case="lateral")}, **settings)


# --------------------------------------------------------------------------- without OpenFOAM
@pytest.mark.parametrize("excitation", ["step", "harmonic", "rest"])
def test_lateral_cases_are_byte_identical_to_before(tmp_path, excitation):
    assert _digest(_files(write_case(_spec(excitation), tmp_path / "case"))) == BEFORE[excitation]


@pytest.mark.parametrize("excitation", ["step", "harmonic"])
def test_lateral_motion_table_writes_the_lateral_case(tmp_path, excitation):
    lateral = _files(write_case(_spec(excitation), tmp_path / "lateral"))
    motion = _files(write_case(_lateral_motion_spec(_spec(excitation)), tmp_path / "motion"))
    table = "constant/acceleration.dat"
    # the same numbers (the lateral writer prints a zero acceleration as "-0" where it was -0.0)
    np.testing.assert_array_equal(_table_values(motion.pop(table)), _table_values(lateral.pop(table)))
    assert motion == lateral  # every other file byte for byte


def test_motion_rows_froude_scaling():
    table = np.array([[0.0, 1, 2, 3, 0.5, 0, 0, 2.0, 0, 0], [1.0, 1, 2, 3, 0.5, 0, 0, 2.0, 0, 0]])
    s = 20.0
    rows = motion_rows(table, Similarity(s))
    assert rows[1, 0] == pytest.approx(math.sqrt(s))
    np.testing.assert_array_equal(rows[:, 1:4], table[:, 1:4])
    r_phys = 0.3
    # centrifugal and Euler accelerations of a point at r are scale-invariant
    assert rows[0, 4] ** 2 * (r_phys * s) == pytest.approx(table[0, 4] ** 2 * r_phys, rel=1e-14)
    assert rows[0, 7] * (r_phys * s) == pytest.approx(table[0, 7] * r_phys, rel=1e-14)


def test_motion_case_file_rows(tmp_path):
    t = np.linspace(0.0, 2.1, 22)
    theta = 0.05 * np.sin(3 * t)
    motion = TankMotion(t, theta, 0.15 * np.cos(3 * t), -0.45 * np.sin(3 * t), 0.2 * np.cos(2 * t))
    table = motion_table(motion, case="c")
    case = write_case(_spec("motion", params={"table": table}, end_time=2.0, monitoring_times=(1.0,)), tmp_path / "m")
    values = _table_values((case / "constant/acceleration.dat").read_bytes())
    assert values.shape == (22, 10)
    np.testing.assert_allclose(values, motion_rows(table, Similarity(20.0)), rtol=1e-14, atol=1e-300)


@pytest.mark.parametrize(("table", "match"), [
    (None, r"excitation_params\['table'\] is missing"),
    (np.zeros((5, 7)), r"excitation_params\['table'\] has shape \(5, 7\)"),
    (np.c_[np.linspace(0, 1, 5), np.zeros((5, 9))],
     r"spans \[0, 1\] s; it must start at t <= 0 and end after cfd.end_time = 5 s"),
    (np.c_[[0, 1, 0.5, 6, 7], np.zeros((5, 9))], r"strictly increasing"),
])
def test_bad_motion_tables(table, match):
    params = {} if table is None else {"table": table}
    with pytest.raises(ValueError, match=match):
        _spec("motion", params=params)


def test_lateral_table_writer_rejects_motion():
    from sloshride.cfd.case import acceleration_table
    with pytest.raises(ValueError, match="a 'motion' case carries its own table"):
        acceleration_table("motion", end_time=1.0)


# --------------------------------------------------------------------------- with blockMesh
@needs_blockmesh
def test_tilted_initial_state(tmp_path):
    """initial_roll: the same liquid area, its centroid on the tilted hydrostatic position about the centre."""
    theta, fill = 0.2, 0.4
    flat = _spec("motion", fill, {"table": _const_roll_table(theta, 1.0)}, end_time=1.0, monitoring_times=(0.5,))
    tilted = _spec("motion", fill, {"table": _const_roll_table(theta, 1.0), "initial_roll": theta}, end_time=1.0,
                   monitoring_times=(0.5,))
    case = mesh_case(flat, tmp_path / "case", log=tmp_path / "mesh.log")
    a_flat = write_initial_alpha(flat, case)
    a_tilt = write_initial_alpha(tilted, case)
    assert a_tilt == pytest.approx(a_flat, rel=1e-3)  # the polygonal wall only
    s = Similarity(20.0)
    r_m = float(s.length(TANK.radius))
    level = float(s.length(2 * TANK.radius * fill))
    c, si = math.cos(theta), math.sin(theta)
    rot = np.array([[c, -si], [si, c]])
    centroid = np.zeros(2)
    for p in cell_polygons(case):
        q = clip_below((p - [0, r_m]) @ rot.T + [0, r_m], level)
        if len(q) >= 3:
            cq = polygon_centroid(q)  # centroid of the clipped piece, mapped back to the tank frame
            centroid += polygon_area(q) * ((cq - [0, r_m]) @ rot + [0, r_m])
    centroid /= a_tilt
    d = r_m - float(s.length(TANK.centroid_height(fill)))
    np.testing.assert_allclose(centroid, [-d * si, r_m - d * c], atol=0.01 * r_m)


# --------------------------------------------------------------------------- with OpenFOAM: exact checks
def _const_roll_table(theta: float, end_time: float) -> np.ndarray:
    t = np.linspace(0.0, end_time + 0.1, 12)
    zero = np.zeros_like(t)
    return motion_table(TankMotion(t, np.full_like(t, theta), zero, zero, zero), case="rest under roll")


def _run(spec: CaseSpec, case: Path):
    from sloshride.cfd.case import run_case
    from sloshride.cfd.post import read_forces_dat, to_physical_forces
    run_case(spec, case, log=case.parent / f"{case.name}.log")
    post = case / "postProcessing/forces/0"
    return (to_physical_forces(read_forces_dat(post / "force.dat"), spec, kind="force"),
            to_physical_forces(read_forces_dat(post / "moment.dat"), spec, kind="moment"))


@pytest.mark.slow
@needs_interfoam
def test_full_tank_under_roll_is_rigid_openfoam(tmp_path):
    """Full tank, roll theta = 5 deg sin(2 pi t) about O: F = m (g_eff - a_C); M_O = r_C x F (no spin-up)."""
    end = 1.0
    t = np.linspace(0.0, end + 0.01, 1012)
    w = 2 * np.pi
    th = np.radians(5.0) * np.sin(w * t)
    motion = TankMotion(t, th, np.radians(5.0) * w * np.cos(w * t), -w**2 * th, np.zeros_like(t))
    spec = _spec("motion", 1.0, {"table": motion_table(motion, case="full tank roll")}, cell_size=0.015,
                 end_time=end, monitoring_times=(0.5,))
    force, moment = _run(spec, tmp_path / "full")
    lq = LiquidParameters.from_tank(TANK, 1.0)
    tt = force["time"].to_numpy()
    keep = tt > 0.02
    rigid = rigid_part(TankMotion(tt, *(np.interp(tt, t, v) for v in (th, motion.roll_rate,
                                                                       motion.roll_acceleration)),
                                  np.zeros_like(tt)), lq, linear=False)
    fy, fz = force["total_y"].to_numpy(), force["total_z"].to_numpy()
    peak = np.max(np.abs(rigid.lateral_force))
    np.testing.assert_allclose(fy[keep], rigid.lateral_force[keep], atol=0.01 * peak)
    np.testing.assert_allclose(fz[keep], rigid.vertical_force[keep], atol=0.01 * peak)
    # pressure acts through the circle's centre: M_O = -R F_y; the liquid's own spin inertia
    # m R^2 / 2 is not transmitted (only a viscous spin-up torque, far below J_C alpha)
    mx = moment["total_x"].to_numpy()
    spin = 0.5 * lq.liquid_mass * TANK.radius**2 * np.max(np.abs(motion.roll_acceleration))
    assert np.max(np.abs(mx[keep] + TANK.radius * fy[keep])) < 0.05 * spin


@pytest.mark.slow
@needs_interfoam
def test_rest_under_constant_roll_is_tilted_hydrostatic_openfoam(tmp_path):
    theta, fill, end = np.radians(5.0), 0.5, 2.0
    lq = LiquidParameters.from_tank(TANK, fill)
    target_f = lq.liquid_mass * G * np.array([-np.sin(theta), -np.cos(theta)])
    target_m = lq.liquid_mass * G * TANK.radius * np.sin(theta)  # exact for a circle, any fill
    common = {"cell_size": 0.015, "end_time": end, "monitoring_times": (1.0,)}
    tilted = _spec("motion", fill, {"table": _const_roll_table(theta, end), "initial_roll": theta}, **common)
    force, moment = _run(tilted, tmp_path / "tilted")
    # started in the tilted hydrostatic state it stays there
    np.testing.assert_allclose(force[["total_y", "total_z"]].to_numpy(), np.tile(target_f, (len(force), 1)),
                               atol=5e-3 * lq.liquid_mass * G)
    np.testing.assert_allclose(moment["total_x"].to_numpy(), target_m, rtol=0.01)
    # started flat it oscillates about that state
    flat = _spec("motion", fill, {"table": _const_roll_table(theta, end)}, **common)
    _, moment = _run(flat, tmp_path / "flat")
    mx = moment["total_x"].to_numpy()[moment["time"].to_numpy() > 0.05]
    assert 0.5 * (mx.max() + mx.min()) == pytest.approx(target_m, rel=0.05)


@pytest.mark.slow
@needs_interfoam
def test_pure_lateral_motion_reproduces_the_step_case_openfoam(tmp_path):
    settings = {"cell_size": 0.015, "end_time": 0.5, "monitoring_times": (0.3,)}
    step = _spec("step", **settings)
    _, m_step = _run(step, tmp_path / "step")
    _, m_motion = _run(_lateral_motion_spec(step, **settings), tmp_path / "motion")
    np.testing.assert_array_equal(m_motion.to_numpy(), m_step.to_numpy())

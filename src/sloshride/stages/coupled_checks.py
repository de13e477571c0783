"""Exact checks of the OpenFOAM ``motion`` case (docs/model/coupled.md), as numbers for PROVENANCE.md.

The same three checks as ``tests/test_coupled_cfd.py`` (which assert them
with fixed tolerances at 15 mm), here run at a chosen mesh and reported as
the measured errors:

1. full tank, roll ``theta = 5 deg sin(2 pi t)`` about O, 1 s: the force
   equals the rigid-body force ``m (g_eff - a_C)`` (Eq. C2) and the moment
   about O equals ``-R F_y`` (pressure through the circle's centre);
2. half-full tank at rest under a constant roll of 5 deg, started in the
   tilted hydrostatic state, 2 s: ``F = m g_eff``, ``M_x = m g R sin(theta)``;
3. a pure lateral step as a ``motion`` table and as today's ``step`` case:
   the moment histories are identical.

Errors are relative to the scale named in each entry.
"""

from __future__ import annotations

import time as _time
from dataclasses import replace
from pathlib import Path

import numpy as np

from .. import GRAVITY
from ..cfd.case import CaseSettings, CaseSpec, run_case
from ..cfd.post import read_forces_dat, to_physical_forces
from ..coupling.loads import rigid_part
from ..coupling.motion import TankMotion, motion_table
from ..tank import Tank
from ..vehicle.halfcar import LiquidParameters


def _run(spec: CaseSpec, case: Path, **run_options) -> tuple:
    start = _time.perf_counter()
    run_case(spec, case, log=case.parent / f"{case.name}.log", **run_options)
    wall = _time.perf_counter() - start
    post = case / "postProcessing/forces/0"
    return (to_physical_forces(read_forces_dat(post / "force.dat"), spec, kind="force"),
            to_physical_forces(read_forces_dat(post / "moment.dat"), spec, kind="moment"), wall)


def _spec(tank: Tank, fill: float, excitation: str, params: dict, settings: CaseSettings) -> CaseSpec:
    return CaseSpec(radius=tank.radius, length=tank.length, density=tank.density, fill=fill,
                    excitation=excitation, excitation_params=params, settings=settings)


def full_tank_roll(tank: Tank, work_dir: Path, settings: CaseSettings, **run_options) -> dict:
    """Check 1: max |F - F_rigid| / max |F_rigid,y| and max |M_x + R F_y| / (J_C max |theta''|)."""
    end, w, amp = 1.0, 2 * np.pi, np.radians(5.0)
    t = np.linspace(0.0, end + 0.01, 1012)
    th = amp * np.sin(w * t)
    motion = TankMotion(t, th, amp * w * np.cos(w * t), -w**2 * th, np.zeros_like(t))
    s = replace(settings, end_time=end, monitoring_times=(0.5,))
    force, moment, wall = _run(_spec(tank, 1.0, "motion", {"table": motion_table(motion, case="full tank roll")}, s),
                               work_dir / "full_tank_roll", **run_options)
    lq = LiquidParameters.from_tank(tank, 1.0)
    tt = force["time"].to_numpy()
    keep = tt > 0.02
    rigid = rigid_part(TankMotion(tt, *(np.interp(tt, t, v) for v in (th, motion.roll_rate, motion.roll_acceleration)),
                                  np.zeros_like(tt)), lq, linear=False)
    fy, fz, mx = force["total_y"].to_numpy(), force["total_z"].to_numpy(), moment["total_x"].to_numpy()
    peak = float(np.max(np.abs(rigid.lateral_force)))
    spin = 0.5 * lq.liquid_mass * tank.radius**2 * float(np.max(np.abs(motion.roll_acceleration)))
    return {"check": "full tank under roll (F = 1, 5 deg sin(2 pi t), 1 s)", "wall_time_s": wall,
            "lateral_force_error": float(np.max(np.abs(fy[keep] - rigid.lateral_force[keep]))) / peak,
            "vertical_force_error": float(np.max(np.abs(fz[keep] - rigid.vertical_force[keep]))) / peak,
            "force_error_scale": f"peak rigid lateral force m |g_eff,y - a_C,y|, N: {peak:.6g}",
            "moment_error": float(np.max(np.abs(mx[keep] + tank.radius * fy[keep]))) / spin,
            "moment_error_scale": f"spin inertia moment m R^2 / 2 max|theta''|, N m: {spin:.6g}"}


def tilted_rest(tank: Tank, work_dir: Path, settings: CaseSettings, **run_options) -> dict:
    """Check 2: max |F - m g_eff| / (m g) and max |M_x / (m g R sin theta) - 1| of the tilted start."""
    theta, fill, end = np.radians(5.0), 0.5, 2.0
    t = np.linspace(0.0, end + 0.1, 12)
    zero = np.zeros_like(t)
    table = motion_table(TankMotion(t, np.full_like(t, theta), zero, zero, zero), case="rest under roll")
    s = replace(settings, end_time=end, monitoring_times=(1.0,))
    force, moment, wall = _run(_spec(tank, fill, "motion", {"table": table, "initial_roll": theta}, s),
                               work_dir / "tilted_rest", **run_options)
    lq = LiquidParameters.from_tank(tank, fill)
    weight = lq.liquid_mass * GRAVITY
    target = weight * np.array([-np.sin(theta), -np.cos(theta)])
    f = force[["total_y", "total_z"]].to_numpy()
    target_m = weight * tank.radius * np.sin(theta)
    return {"check": "half-full tank at rest under a constant 5 deg roll, tilted start, 2 s", "wall_time_s": wall,
            "force_error": float(np.max(np.abs(f - target))) / weight, "force_error_scale": "liquid weight m g",
            "moment_error": float(np.max(np.abs(moment["total_x"].to_numpy() / target_m - 1.0))),
            "moment_error_scale": f"m g R sin(theta), N m: {target_m:.6g}"}


def lateral_as_motion(tank: Tank, work_dir: Path, settings: CaseSettings, **run_options) -> dict:
    """Check 3: the ``step`` case and the same table as a ``motion`` case; max |difference| of the moment."""
    s = replace(settings, end_time=0.5, monitoring_times=(0.3,))
    step = _spec(tank, 0.5, "step", {"acceleration": 5.0, "duration": 0.1}, s)
    t, a = step.table()
    zero = np.zeros_like(t)
    table = motion_table(TankMotion(t, zero, zero, zero, zero, lateral_acceleration=a), case="lateral")
    _, m_step, wall1 = _run(step, work_dir / "lateral_step", **run_options)
    _, m_motion, wall2 = _run(_spec(tank, 0.5, "motion", {"table": table}, s), work_dir / "lateral_motion",
                              **run_options)
    same_shape = m_step.shape == m_motion.shape
    diff = float(np.max(np.abs(m_step.to_numpy() - m_motion.to_numpy()))) if same_shape else float("inf")
    return {"check": "pure lateral step (5 m/s^2, 0.1 s, F = 0.5, 0.5 s) as motion vs step case",
            "wall_time_s": wall1 + wall2, "max_moment_difference_Nm": diff, "rows": len(m_step),
            "identical": bool(same_shape and diff == 0.0)}


def run_all(tank: Tank, work_dir: str | Path, settings: CaseSettings, **run_options) -> list[dict]:
    """The three checks, in order, at `settings` (mesh, scale); `run_options` go to `run_case`."""
    work = Path(work_dir)
    work.mkdir(parents=True, exist_ok=True)
    return [f(tank, work, settings, **run_options) for f in (full_tank_roll, tilted_rest, lateral_as_motion)]

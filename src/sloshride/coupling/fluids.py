"""Fluid adapters: tank motion -> total liquid loads on the tank (physical units).

:class:`EquivalentFluid`, the linear equivalent model, is a stand-in with a known coupled solution (the
monolithic slosh-on half-car); :class:`OpenFOAMFluid` runs interFoam, one CFD run per call;
:func:`run_statistics` reads what one such run did (cells, steps, volume drift, acceleration error).
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from .. import lti
from ..cfd.case import CaseSettings, CaseSpec, openfoam_spline, run_case
from ..cfd.post import read_forces_dat, to_physical_forces
from ..tank import segment_area
from ..vehicle.halfcar import DEFAULT_FIXED_LIQUID_INERTIA, LiquidParameters, fixed_part_inertia
from .loads import LiquidLoads, resample_loads
from .motion import MAX_ROLL_ANGLE, TankMotion, motion_table


@dataclass(frozen=True)
class EquivalentFluid:
    """The linear equivalent model as a "fluid": tank motion -> total liquid loads.

    Fixed part: mass ``m0`` at ``h0`` with roll inertia ``J0`` about O
    (`fixed_inertia` in kg m^2, else the half-car's
    :func:`~sloshride.vehicle.halfcar.fixed_part_inertia` of
    `fixed_liquid_inertia`: ``(m0 / m) J`` or ``m0 h0^2``), loads (C3) with these
    values. Sloshing mass ``m1`` at ``h1``:
    ``m1 (y1'' + a1) + c1 y1' + k1 y1 = 0`` with ``a1 = a_y - h1 theta'' + g theta``
    (docs/model/halfcar.md, row 5), started at its static value
    ``-a1(0) m1 / k1``; it adds ``F_y = k1 y1 + c1 y1'`` and
    ``M_x = -h1 (k1 y1 + c1 y1') - m1 g y1``. Exact for the first-order hold of
    ``a1`` (:mod:`sloshride.lti`). A test stand-in for the CFD.
    """

    liquid: LiquidParameters
    fixed_inertia: float | None = None
    fixed_liquid_inertia: str = DEFAULT_FIXED_LIQUID_INERTIA

    def __call__(self, motion: TankMotion) -> LiquidLoads:
        lq, g = self.liquid, motion.g
        m0, h0, m1, h1 = lq.fixed_mass, lq.fixed_height, lq.sloshing_mass, lq.sloshing_height
        j0 = (fixed_part_inertia(lq, self.fixed_liquid_inertia) if self.fixed_inertia is None
              else self.fixed_inertia)
        th, dw, ay = motion.roll_angle, motion.roll_acceleration, motion.a_y
        lateral_g = -g * th - ay
        fy = m0 * (h0 * dw + lateral_g)
        fz = -lq.liquid_mass * (g + motion.heave_acceleration)
        mx = -m0 * h0 * lateral_g - j0 * dw
        if m1 > 0:
            a1 = ay - h1 * dw + g * th
            y1, v1 = self._slosh(motion.time, a1, m1, lq.stiffness, lq.damping)
            spring = lq.stiffness * y1 + lq.damping * v1
            fy, mx = fy + spring, mx - h1 * spring - m1 * g * y1
        return LiquidLoads(motion.time, fy, fz, mx)

    @staticmethod
    def _slosh(time: np.ndarray, a1: np.ndarray, m1: float, k1: float, c1: float) -> tuple[np.ndarray, np.ndarray]:
        a = np.array([[0.0, 1.0], [-k1 / m1, -c1 / m1]])
        b = np.array([[0.0], [-1.0]])
        ad, b0, b1 = lti.discretise(a, b, float(time[1] - time[0]), hold="foh")
        x = lti.simulate(ad, b0, b1, a1[:, None], np.array([-a1[0] * m1 / k1, 0.0]))
        return x[:, 0], x[:, 1]


@dataclass
class OpenFOAMFluid:
    """The interFoam tank as a "fluid": tank motion -> total liquid loads (physical units).

    Each call is one CFD run (`sloshride.cfd.case`, ``motion`` excitation) in
    ``work_dir/iter_<k>``: the motion's table (:func:`motion_table`, one guard
    node appended), ``end_time`` = the motion's last time, the liquid
    starting at rest in the hydrostatic state of the initial effective
    gravity (``initial_roll``). The ``forces`` output (walls, about O) is
    mapped to the physical tank (``cfd_post.to_physical_forces``): lateral
    ``total_y``, vertical ``total_z``, roll moment ``total_x``. The solver
    writes no row at t = 0; there the liquid is at rest and hydrostatic, so
    the loads are ``F = m g_eff(0)``, ``M_x = -R F_y`` (pressure acts through
    the circle's centre). The history is then put on the motion's grid by
    :func:`resample_loads`, which refuses an output missing part of the span.

    `runner` is ``run_case(spec, case_dir, log=...) -> wall time`` (default
    `sloshride.cfd.case.run_case` with `run_options`); ``runs`` records the
    case directory and wall time of every call.
    """

    tank_radius: float
    tank_length: float
    density: float
    fill: float
    settings: CaseSettings
    work_dir: str | Path
    case: str
    max_roll_angle: float = MAX_ROLL_ANGLE
    runner: Callable | None = None
    run_options: Mapping = field(default_factory=dict)
    runs: list = field(default_factory=list)

    def spec(self, motion: TankMotion) -> CaseSpec:
        """The `CaseSpec` of a run under `motion` (checks the roll range and the start at rest)."""
        if abs(motion.roll_rate[0]) > 1e-12 or abs(motion.roll_acceleration[0]) > 1e-12:
            raise ValueError(f"coupled case {self.case!r}: the motion must start with zero roll rate and "
                             f"acceleration (the CFD liquid starts at rest); got {motion.roll_rate[0]!r} rad/s, "
                             f"{motion.roll_acceleration[0]!r} rad/s^2 (use ramped_window)")
        table = motion_table(motion, case=self.case, max_roll_angle=self.max_roll_angle)
        guard = table[-1].copy()
        guard[0] += table[-1, 0] - table[-2, 0]
        gy, gz = motion.effective_gravity()
        settings = replace(self.settings, end_time=float(motion.time[-1]))
        return CaseSpec(radius=self.tank_radius, length=self.tank_length, density=self.density, fill=self.fill,
                        excitation="motion", settings=settings,
                        excitation_params={"table": np.vstack([table, guard]),
                                           "initial_roll": float(np.arctan2(-gy[0], -gz[0]))})

    def __call__(self, motion: TankMotion) -> LiquidLoads:
        spec = self.spec(motion)
        case_dir = Path(self.work_dir) / f"iter_{len(self.runs) + 1:02d}"
        case_dir.parent.mkdir(parents=True, exist_ok=True)
        runner = self.runner or (lambda sp, d, log: run_case(sp, d, log=log, **self.run_options))
        wall = runner(spec, case_dir, log=case_dir.parent / f"{case_dir.name}.log")
        self.runs.append({"case_dir": str(case_dir), "wall_time": float(wall)})
        post = case_dir / "postProcessing" / "forces" / "0"
        for name in ("force.dat", "moment.dat"):
            if not (post / name).is_file():
                raise ValueError(f"coupled case {self.case!r}: the OpenFOAM output {post / name} is missing")
        force = to_physical_forces(read_forces_dat(post / "force.dat"), spec, kind="force")
        moment = to_physical_forces(read_forces_dat(post / "moment.dat"), spec, kind="moment")
        if not np.array_equal(force["time"].to_numpy(), moment["time"].to_numpy()):
            raise ValueError(f"coupled case {self.case!r}: force.dat and moment.dat in {post} have different times")
        mass = self.density * self.tank_length * float(segment_area(self.fill, self.tank_radius))
        gy, gz = motion.effective_gravity()
        later = force["time"].to_numpy() > motion.time[0]
        t = np.concatenate([[motion.time[0]], force["time"].to_numpy()[later]])
        fy = np.concatenate([[mass * gy[0]], force["total_y"].to_numpy()[later]])
        fz = np.concatenate([[mass * gz[0]], force["total_z"].to_numpy()[later]])
        mx = np.concatenate([[-self.tank_radius * mass * gy[0]], moment["total_x"].to_numpy()[later]])
        return resample_loads(LiquidLoads(t, fy, fz, mx), motion.time, case=self.case, source="OpenFOAM")


def read_motion_table(path: str | Path) -> np.ndarray:
    """Rows (n, 10) of a case's ``constant/acceleration.dat`` (model units, as written)."""
    lines = Path(path).read_text().splitlines()
    rows = [[float(v) for v in ln.replace("(", " ").replace(")", " ").split()] for ln in lines[2:-1]]
    if len(rows) != int(lines[0]) or any(len(r) != 10 for r in rows):
        raise ValueError(f"{path}: expected {lines[0]} rows of 10 numbers (t and three vectors)")
    return np.array(rows)


def run_statistics(case_dir: str | Path, log: str | Path, *, scale: float) -> dict:
    """Cells, steps, time steps (physical s), liquid-volume drift and table-vs-log acceleration error of one run.

    ``acceleration_error``: max over steps of |a - a_table| (m/s^2) for the three linear components
    the solver logged against the table through OpenFOAM's spline (:func:`sloshride.cfd.case.openfoam_spline`).
    """
    text = Path(log).read_text()
    cells = re.search(r"nCells:\s*(\d+)", text)
    build = re.search(r"^Build\s*:\s*(.+)$", text, re.MULTILINE)
    dts = np.array([float(v) for v in re.findall(r"^deltaT = (\S+)$", text, re.MULTILINE)])
    pat = re.compile(r"Time = (\S+) accelerations: \(\((\S+) (\S+) (\S+)\)")
    logged = np.array([[float(m[i]) for i in range(1, 5)] for m in pat.finditer(text)])
    table = read_motion_table(Path(case_dir) / "constant" / "acceleration.dat")
    expected = np.stack([openfoam_spline(logged[:, 0], table[:, 0], table[:, k]) for k in (1, 2, 3)], axis=1)
    vol = np.loadtxt(Path(case_dir) / "postProcessing/liquidVolume/0/volFieldValue.dat", comments="#", ndmin=2)
    root = np.sqrt(scale)
    return {"openfoam_build": build[1].strip() if build else "unknown", "cells": int(cells[1]) if cells else -1,
            "steps": int(dts.size), "dt_median": float(np.median(dts) / root), "dt_min": float(dts.min() / root),
            "volume_drift": float(np.max(np.abs(vol[:, 1] / vol[0, 1] - 1.0))),
            "acceleration_error": float(np.max(np.abs(logged[:, 1:] - expected)))}

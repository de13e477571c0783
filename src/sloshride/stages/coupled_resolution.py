"""Mesh and scale check of the coupled CFD reference (issue 17): a case's one-way run at other settings.

The coupled reference is run at one mesh (``cfd.settings.cell_size``) and
one geometric scale (``cfd.settings.scale``). This check runs the one-way
iteration of a committed case (iteration 1: the CFD under the slosh-on
half-car's motion) again with one setting changed, e.g. a finer cell or a
larger scale, under exactly the same motion, and measures how much the
reference moves:

- the sloshing part of the loads (:func:`sloshride.stages.coupled.sloshing_part`;
  under one motion it differs by what the total loads differ):
  NRMSE over the base run's range and peak error relative to its peak
  (:func:`sloshride.stages.coupled.compare_loads`);
- what the ride answer makes of it: r.m.s. roll and peak |LTR| of the
  half-car (liquid rigid, linear tyre) carrying each run's sloshing
  loads, the ``one_way_cfd`` model of :func:`sloshride.stages.coupled_study.ride_models`,
  as relative changes from the base run.

Needs OpenFOAM (:class:`sloshride.stages.coupled.OpenFOAMFluid`); its
numbers go to ``resolution.json`` and PROVENANCE.md.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import replace

import numpy as np
import xarray as xr

from ..cfd.case import CaseSettings
from ..vehicle.halfcar import LiquidParameters, VehicleParameters, build_system
from ..vehicle.metrics import rms
from .coupled import LiquidLoads, compare_loads, simulate_with_loads, sloshing_part
from .coupled_study import cfd_sloshing, external_from, linear_tyre_ltr

#: Settings a variant may change (the rest of ``cfd.settings`` stays the base run's).
VARIANT_KEYS = ("cell_size", "scale")


def variant_settings(base: CaseSettings, variant: Mapping, *, name: str) -> CaseSettings:
    """`base` with the keys of `variant` replaced; a key outside :data:`VARIANT_KEYS` or no change is an error."""
    unknown = sorted(set(variant) - set(VARIANT_KEYS))
    if unknown or not variant:
        raise ValueError(f"coupled.resolution.variants.{name}: {unknown or 'no setting'} given; allowed: one or more "
                         f"of {', '.join(VARIANT_KEYS)}")
    new = replace(base, **{k: float(v) for k, v in variant.items()})
    if new == base:
        raise ValueError(f"coupled.resolution.variants.{name} = {dict(variant)} changes nothing from cfd.settings")
    return new


def ride_summary(case: xr.Dataset, slosh: LiquidLoads, vehicle: VehicleParameters, liquid: LiquidParameters,
                 dt: float, g: float) -> dict[str, float]:
    """r.m.s. roll (rad) and peak |LTR| of the half-car (liquid rigid) carrying sloshing loads `slosh`."""
    road = np.stack([case.road_left.values, case.road_right.values])
    off = build_system(vehicle, liquid, slosh=False, gravity_roll_stiffness=True, g=g)
    run = simulate_with_loads(off, road, dt, external_from(slosh))
    ltr = linear_tyre_ltr(off, run.state, road)
    return {"roll_rms": float(rms(run.motion.roll_angle)), "peak_ltr": float(np.max(np.abs(ltr)))}


def compare_run(case: xr.Dataset, loads: LiquidLoads, vehicle: VehicleParameters, liquid: LiquidParameters, *,
                dt: float, g: float, period: float) -> dict[str, float]:
    """Errors of a variant's one-way `loads` against the case's own iteration 1, in loads and in ride."""
    motion, base = cfd_sloshing(case, 1, liquid, g)
    variant = sloshing_part(loads, motion, liquid)
    comp = compare_loads(motion.time, variant, base, period=period)
    ride_base = ride_summary(case, base, vehicle, liquid, dt, g)
    ride_variant = ride_summary(case, variant, vehicle, liquid, dt, g)
    out = {f"{load}_{stat}": float(comp[load][stat]) for load in ("roll_moment", "lateral_force")
           for stat in ("nrmse", "peak_error")}
    out |= {f"{k}_change": (ride_variant[k] - ride_base[k]) / ride_base[k] for k in ride_base}
    return out


def run_check(case: xr.Dataset, fluid_for: Callable[[str, CaseSettings], Callable], base: CaseSettings,
              variants: Mapping[str, Mapping], vehicle: VehicleParameters, liquid: LiquidParameters, *,
              dt: float, g: float, period: float) -> list[dict]:
    """Every variant's one-way run of `case` and its errors (:func:`compare_run`), one dict per variant.

    ``fluid_for(name, settings)`` returns the fluid (motion -> total loads) of
    a variant, e.g. an :class:`~sloshride.stages.coupled.OpenFOAMFluid` with
    those settings; its ``runs[-1]`` (if any) gives the wall time.
    """
    motion, _ = cfd_sloshing(case, 1, liquid, g)
    rows = []
    for name, variant in variants.items():
        settings = variant_settings(base, variant, name=name)
        fluid = fluid_for(name, settings)
        loads = fluid(motion)
        runs = getattr(fluid, "runs", [])
        rows.append({"case": case.attrs["case"], "variant": name, "cell_size": settings.cell_size,
                     "scale": settings.scale, "wall_time_s": float(runs[-1]["wall_time"]) if runs else float("nan"),
                     **compare_run(case, loads, vehicle, liquid, dt=dt, g=g, period=period)})
    return rows


def markdown_table(rows: list[dict]) -> list[str]:
    """PROVENANCE.md rows of the check (relative numbers as %)."""
    head = ["| case | variant | cell (mm) | scale | moment NRMSE | moment peak error | force NRMSE | "
            "r.m.s. roll change | peak LTR change | wall (s) |", "|---|---|---|---|---|---|---|---|---|---|"]
    return head + [f"| {r['case']} | {r['variant']} | {1000 * r['cell_size']:g} | {r['scale']:g} | "
                   f"{100 * r['roll_moment_nrmse']:.2f} % | {100 * r['roll_moment_peak_error']:+.2f} % | "
                   f"{100 * r['lateral_force_nrmse']:.2f} % | {100 * r['roll_rms_change']:+.2f} % | "
                   f"{100 * r['peak_ltr_change']:+.2f} % | {r['wall_time_s']:.0f} |" for r in rows]


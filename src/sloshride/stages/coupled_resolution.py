"""Mesh and scale check of the coupled CFD reference (issue 17): a case's one-way run at other settings.

The coupled reference is run at one mesh (``cfd.settings.cell_size``) and
one geometric scale (``cfd.settings.scale``). This check runs the one-way
iteration of a committed case (iteration 1: the CFD under the slosh-on
half-car's motion) again with one setting changed, e.g. a finer cell or a
larger scale, under exactly the same motion, and measures how much the
reference moves:

- the sloshing part of the loads (:func:`sloshride.coupling.loads.sloshing_part`;
  under one motion it differs by what the total loads differ):
  NRMSE over the base run's range and peak error relative to its peak
  (:func:`sloshride.stages.coupled_study.compare_loads`);
- what the ride answer makes of it: r.m.s. roll and peak |LTR| of the
  half-car (liquid rigid, linear tyre) carrying each run's sloshing
  loads, the ``one_way_cfd`` model of :func:`sloshride.stages.coupled_study.ride_models`,
  as relative changes from the base run.

Needs OpenFOAM (:class:`sloshride.coupling.fluids.OpenFOAMFluid`); its
numbers go to ``resolution.json`` and PROVENANCE.md.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import replace

import numpy as np
import xarray as xr

from ..cfd.case import CaseSettings
from ..coupling.halfcar import external_from, linear_tyre_ltr, simulate_with_loads
from ..coupling.loads import LiquidLoads, sloshing_part
from ..coupling.motion import TankMotion
from ..vehicle.halfcar import LiquidParameters, VehicleParameters, build_system
from ..vehicle.metrics import rms
from .coupled_study import cfd_sloshing, compare_loads

#: Settings a variant may change (the rest of ``cfd.settings`` stays the base run's).
VARIANT_KEYS = ("cell_size", "scale")
#: Other keys of a variant: the factor on the whole motion (a smoothness probe: a map that is smooth at the
#: coupling's tolerance answers a 1e-4 change of the motion with a change of about 1e-4) and the cases it runs on.
VARIANT_OPTIONS = ("motion_scale", "cases")


def variant_settings(base: CaseSettings, variant: Mapping, *, name: str) -> tuple[CaseSettings, float]:
    """`base` with the settings of `variant` replaced, and the variant's motion factor (default 1).

    A key outside :data:`VARIANT_KEYS` and :data:`VARIANT_OPTIONS`, or a variant that changes nothing, is an error.
    """
    allowed = (*VARIANT_KEYS, *VARIANT_OPTIONS)
    unknown = sorted(set(variant) - set(allowed))
    if unknown or not set(variant) - {"cases"}:
        raise ValueError(f"coupled.resolution.variants.{name}: {unknown or 'no setting'} given; allowed: one or more "
                         f"of {', '.join(allowed)}")
    new = replace(base, **{k: float(v) for k, v in variant.items() if k in VARIANT_KEYS})
    factor = float(variant.get("motion_scale", 1.0))
    if new == base and factor == 1.0:
        raise ValueError(f"coupled.resolution.variants.{name} = {dict(variant)} changes nothing from cfd.settings")
    return new, factor


def scaled_motion(motion: TankMotion, factor: float) -> TankMotion:
    """`motion` with every history (roll angle, rate, acceleration; heave and lateral acceleration) x `factor`."""
    keys = ("roll_angle", "roll_rate", "roll_acceleration", "heave_acceleration", "lateral_acceleration")
    return replace(motion, **{k: None if getattr(motion, k) is None else factor * np.asarray(getattr(motion, k))
                              for k in keys})


def ride_summary(case: xr.Dataset, slosh: LiquidLoads, vehicle: VehicleParameters, liquid: LiquidParameters,
                 dt: float, g: float) -> dict[str, float]:
    """r.m.s. roll (rad) and peak |LTR| of the half-car (liquid rigid) carrying sloshing loads `slosh`."""
    road = np.stack([case.road_left.values, case.road_right.values])
    off = build_system(vehicle, liquid, slosh=False, gravity_roll_stiffness=True, g=g)
    run = simulate_with_loads(off, road, dt, external_from(slosh))
    ltr = linear_tyre_ltr(off, run.state, road)
    return {"roll_rms": float(rms(run.motion.roll_angle)), "peak_ltr": float(np.max(np.abs(ltr)))}


def compare_run(case: xr.Dataset, loads: LiquidLoads, vehicle: VehicleParameters, liquid: LiquidParameters, *,
                dt: float, g: float, period: float, motion_scale: float = 1.0) -> dict[str, float]:
    """Errors of a variant's one-way `loads` against the case's own iteration 1, in loads and in ride.

    `loads` answer iteration 1's motion times `motion_scale`; their sloshing part is taken against that motion.
    """
    motion, base = cfd_sloshing(case, 1, liquid, g)
    variant = sloshing_part(loads, scaled_motion(motion, motion_scale), liquid)
    comp = compare_loads(motion.time, variant, base, period=period)
    ride_base = ride_summary(case, base, vehicle, liquid, dt, g)
    ride_variant = ride_summary(case, variant, vehicle, liquid, dt, g)
    out = {f"{load}_{stat}": float(comp[load][stat]) for load in ("roll_moment", "lateral_force")
           for stat in ("nrmse", "peak_error")}
    out |= {f"{k}_change": (ride_variant[k] - ride_base[k]) / ride_base[k] for k in ride_base}
    return out


def resolution_cases(resolution: Mapping) -> list[str]:
    """Every case the check runs (config ``coupled.resolution``): its ``cases`` and each variant's own ``cases``."""
    names = list(resolution["cases"])
    for variant in resolution["variants"].values():
        names += [c for c in variant.get("cases", []) if c not in names]
    return names


def variants_for(resolution: Mapping, case: str) -> dict[str, Mapping]:
    """The variants run on `case`: those with `case` in their own ``cases``, or (without) in ``resolution.cases``."""
    return {name: v for name, v in resolution["variants"].items() if case in v.get("cases", resolution["cases"])}


def run_check(case: xr.Dataset, fluid_for: Callable[[str, CaseSettings], Callable], base: CaseSettings,
              variants: Mapping[str, Mapping], vehicle: VehicleParameters, liquid: LiquidParameters, *,
              dt: float, g: float, period: float) -> list[dict]:
    """Every variant's one-way run of `case` and its errors (:func:`compare_run`), one dict per variant.

    ``fluid_for(name, settings)`` returns the fluid (motion -> total loads) of
    a variant, e.g. an :class:`~sloshride.coupling.fluids.OpenFOAMFluid` with
    those settings; its ``runs[-1]`` (if any) gives the wall time.
    """
    motion, _ = cfd_sloshing(case, 1, liquid, g)
    rows = []
    for name, variant in variants.items():
        settings, factor = variant_settings(base, variant, name=name)
        fluid = fluid_for(name, settings)
        loads = fluid(scaled_motion(motion, factor) if factor != 1.0 else motion)
        runs = getattr(fluid, "runs", [])
        rows.append({"case": case.attrs["case"], "variant": name, "cell_size": settings.cell_size,
                     "scale": settings.scale, "motion_scale": factor,
                     "wall_time_s": float(runs[-1]["wall_time"]) if runs else float("nan"),
                     **compare_run(case, loads, vehicle, liquid, dt=dt, g=g, period=period, motion_scale=factor)})
    return rows


def markdown_table(rows: list[dict]) -> list[str]:
    """PROVENANCE.md rows of the check (relative numbers as %)."""
    head = ["| case | variant | cell (mm) | scale | motion factor | moment NRMSE | moment peak error | force NRMSE | "
            "r.m.s. roll change | peak LTR change | wall (s) |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    return head + [f"| {r['case']} | {r['variant']} | {1000 * r['cell_size']:g} | {r['scale']:g} | "
                   f"{r.get('motion_scale', 1.0):g} | "
                   f"{100 * r['roll_moment_nrmse']:.2f} % | {100 * r['roll_moment_peak_error']:+.2f} % | "
                   f"{100 * r['lateral_force_nrmse']:.2f} % | {100 * r['roll_rms_change']:+.2f} % | "
                   f"{100 * r['peak_ltr_change']:+.2f} % | {r['wall_time_s']:.0f} |" for r in rows]


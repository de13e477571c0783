"""CFD check of the dynamic rollover answer (issue 23, item 4): a manoeuvre at its rigid threshold amplitude.

A case is (manoeuvre, fill). Its input is the manoeuvre's lateral acceleration ``a_y = A g s(t)`` on a flat,
level road with ``A`` the slosh-off (frozen liquid) dynamic threshold of ``results/rollover/<source>.nc``: the
amplitude at which a wheel of the vehicle with a frozen liquid just lifts. The CFD runs under the slosh-on
equivalent half-car's motion (iteration 1, the one-way check) and, for a two-way case, is iterated with the
half-car to the coupled solution (:func:`sloshride.stages.coupled_study.run_cfd_case`; the lateral half-car,
``a_y`` in the tank motion). The default run reads the committed cases (never OpenFOAM) and compares, on the
same input, the frozen liquid, each source's equivalent model and the CFD (:func:`check_dataset`): the peak
|LTR| of the linear tyre (1: a wheel unloads) and the threshold it implies by linear scaling, ``A / peak|LTR|``
(exact for the linear models, a first-order estimate for the CFD). Method: docs/model/rollover.md,
"CFD check of the dynamic threshold".
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence

import numpy as np
import xarray as xr

from ..coupling.halfcar import external_from, linear_tyre_ltr, simulate_with_loads
from ..results import TIME_ATTRS, fill_coord
from ..vehicle import manoeuvres
from ..vehicle.halfcar import HalfCarSystem, LiquidParameters, VehicleParameters, build_system
from . import coupled_study as cs
from .rollover import manoeuvre_settings

#: The one-way CFD with the linear frozen-liquid reference (C3): what the large-angle kinematics alone add.
LINEAR_REFERENCE_MODEL = "one_way_cfd_linear_reference"
#: Models of the check: :func:`sloshride.stages.coupled_study.ride_models`, then :data:`LINEAR_REFERENCE_MODEL`.
CHECK_ATTRS = {"long_name": "vehicle / liquid model (frozen: slosh off; <source>: equivalent model; one_way_cfd, "
                            "coupled_cfd: the half-car with the CFD's loads minus the exact frozen liquid (C2); "
                            f"{LINEAR_REFERENCE_MODEL}: one-way, minus the linear frozen liquid (C3))"}

#: Frozen liquid subtracted from the CFD's loads (:func:`sloshride.coupling.loads.sloshing_part`): the exact one
#: (C2). Near rollover the tank rolls by 10-26 deg, where the linear (C3) reference would pass the CFD's exact
#: kinematics of the frozen liquid (a tank-frame vertical force up to 22 % of the liquid's weight at fill 0.7)
#: to the linear half-car as if it were sloshing; with C2 every liquid model shares the half-car's kinematics.
SLOSHING_REFERENCE = "exact"

#: What the files of the committed rollover cases hold (their PROVENANCE.md).
FILES_NOTE = ("- Files `<manoeuvre>/fill_<F>.nc`: the manoeuvre's lateral acceleration at the frozen liquid's dynamic "
              "threshold amplitude (attribute `amplitude`, g) on a flat road; per iteration the motion given to the "
              "CFD (roll angle, rate, acceleration, heave acceleration of O; O moves laterally with the vehicle's "
              "lateral acceleration) and the CFD's total liquid loads on the tank (lateral and vertical force, tank "
              "frame, N; moment about O, about +x, N m), resampled linearly from the solver's adaptive steps onto "
              "the rollover stage's grid (`rollover.dt`; stored as float32); the convergence record (roll residual: "
              "r.m.s. change an unrelaxed update makes to the roll / its r.m.s.). Iteration 1 runs under the "
              "slosh-on equivalent half-car's motion (the one-way check). The exact checks below are those of the "
              "coupled machinery on the same solver, mesh and scale (data/raw/coupled/exact_checks.json); the CFD's "
              "quasi-static liquid shift under a slow lateral ramp is checked against the exact circle shift in "
              "tests/test_cfd_sections.py.")


def case_key(manoeuvre: str, fill: float) -> str:
    """Name ``<manoeuvre>/fill_<F:.3f>`` of a case (file names, config ``coupled.rollover.two_way``)."""
    return f"{manoeuvre}/fill_{fill:.3f}"


def check_manoeuvre(name: str, spec: Mapping) -> None:
    """``ValueError`` naming ``manoeuvres.<name>`` unless it is on a flat road without cross-slope.

    The CFD case feels gravity ``g`` along the tank's vertical (constant/g); a cross-slope would need
    ``g cos(slope)`` there, and a road a heave input this check does not carry.
    """
    if spec.get("slope", 0.0) != 0.0 or "road" in spec:
        raise ValueError(f"coupled.rollover.manoeuvre = {name!r}: the CFD check needs a manoeuvre on a flat, level "
                         f"road (manoeuvres.{name} has slope = {spec.get('slope', 0.0)!r}, road = "
                         f"{spec.get('road')!r}); allowed: slope 0 and no road")


def rigid_amplitude(thresholds: xr.Dataset, manoeuvre: str, fill: float) -> float:
    """The frozen liquid's dynamic threshold (g) of `manoeuvre` at `fill` from ``results/rollover/<source>.nc``."""
    if manoeuvre not in thresholds.manoeuvre.values or not np.any(np.isclose(thresholds.fill.values, fill)):
        raise ValueError(f"coupled.rollover: manoeuvre {manoeuvre!r} at fill {fill!r} is not in the rollover "
                         f"results (manoeuvres {list(thresholds.manoeuvre.values)}, fills of rollover.fills); "
                         "allowed: a manoeuvres key and a fill of rollover.fills")
    value = float(thresholds.dynamic_rollover_threshold.sel(manoeuvre=manoeuvre, slosh=0).sel(
        fill=fill, method="nearest"))
    if not np.isfinite(value) or value <= 0:
        raise ValueError(f"coupled.rollover: no finite frozen-liquid threshold of {manoeuvre!r} at fill {fill!r} "
                         f"(got {value!r} g; no wheel lifts below rollover.max_amplitude)")
    return value


def case_input(liquid: LiquidParameters, vehicle: VehicleParameters, spec: Mapping, *, amplitude: float,
               settle: float, dt: float, fixed_liquid_inertia: str) -> tuple[HalfCarSystem, np.ndarray]:
    """Lateral slosh-on half-car of the case and its inputs (3, n): flat road, ``a_y = amplitude g s(t)``."""
    cs.check_roll_axis(vehicle)
    on = build_system(vehicle, liquid, slosh=True, gravity_roll_stiffness=True,
                      fixed_liquid_inertia=fixed_liquid_inertia, lateral=True)
    _, shape = manoeuvre_settings(spec, settle=settle, dt=dt)
    return on, manoeuvres.inputs(shape, np.array([amplitude]), slope=0.0, g=on.g)[0]


# --------------------------------------------------------------------------- default run (reads the data)
def check_dataset(cases: Mapping[float, xr.Dataset], vehicle: VehicleParameters,
                  liquids: Mapping[float, Mapping[str, LiquidParameters]], *, manoeuvre: str, source: str, dt: float,
                  g: float, settings: Mapping, fixed_liquid_inertia: str) -> xr.Dataset:
    """``results/rollover/cfd_check.nc``: every model's roll and LTR on each case's input, and their peaks.

    Models: :func:`sloshride.stages.coupled_study.ride_models` (linear tyre), one per source of `liquids`;
    `source` (attr ``parameter_source``) is the one whose threshold and motion the cases used. Per (model,
    fill): ``peak_ltr`` = max |LTR| and ``implied_threshold`` = ``A / peak_ltr`` with ``A`` the case's amplitude.
    """
    for f, by_source in liquids.items():
        if source not in by_source:
            raise ValueError(f"coupled.rollover.source = {source!r} has no liquid at fill {f!r}; "
                             f"compared sources: {', '.join(by_source)}")
    fills = sorted(cases)
    n_time = max(c.sizes["time"] for c in cases.values())
    results = {f: {**cs.ride_models(cases[f], vehicle, liquids[f], dt, g, fixed_liquid_inertia),
                   LINEAR_REFERENCE_MODEL: _linear_reference(cases[f], vehicle, liquids[f][source], dt, g)}
               for f in fills}
    models = list(results[fills[0]])
    first = cases[fills[0]]
    ds = xr.Dataset(coords={"model": ("model", models, CHECK_ATTRS), "fill": fill_coord(fills),
                            "time": ("time", np.arange(n_time) * dt, TIME_ATTRS)},
                    attrs={"title": f"sloshride CFD check of the dynamic rollover threshold: {manoeuvre}",
                           "stage": "rollover_cfd", "manoeuvre": manoeuvre, "parameter_source": source,
                           "cfd_reference_note": cs.reference_note(first),
                           "data_provenance": first.attrs.get("data_provenance", ""),
                           "fixed_liquid_inertia": fixed_liquid_inertia,
                           "settings": json.dumps(dict(settings), sort_keys=True, default=str)})
    for name in ("roll_angle", "load_transfer_ratio"):
        data = np.full((len(models), len(fills), n_time), np.nan)
        for j, f in enumerate(fills):
            for i, m in enumerate(models):
                data[i, j, :cases[f].sizes["time"]] = results[f][m][name]
        unit, long_name = cs.RIDE_ATTRS[name]
        ds[name] = (("model", "fill", "time"), data, {"units": unit, "long_name": long_name})
    ds["lateral_acceleration"] = (("fill", "time"), _padded([cases[f].lateral_acceleration.values for f in fills],
                                                            n_time),
                                  {"units": "m/s^2", "long_name": "lateral acceleration of the vehicle (case input)"})
    ds["amplitude"] = ("fill", [float(cases[f].attrs["amplitude"]) for f in fills],
                       {"units": "g", "long_name": "the case's amplitude: the frozen liquid's dynamic threshold of "
                                                   "the rollover stage"})
    ds["peak_ltr"] = abs(ds.load_transfer_ratio).max("time", skipna=True).assign_attrs(
        units="1", long_name="peak |LTR| of the linear tyre (>= 1: a wheel unloads)")
    ds["implied_threshold"] = (ds.amplitude / ds.peak_ltr).assign_attrs(
        units="g", long_name="threshold implied by linear scaling, amplitude / peak |LTR| (exact for the linear "
                             "models; first-order for the CFD)")
    ds["cfd_status"] = ("fill", [cases[f].attrs["status"] for f in fills],
                        {"long_name": "one_way (iteration 1 only), converged or not_converged (two-way)"})
    n_iter = max(cases[f].sizes["iteration"] for f in fills)
    ds = ds.assign_coords(iteration=("iteration", np.arange(1, n_iter + 1), {"long_name": "coupling iteration"}))
    ds["convergence"] = (("fill", "iteration"), _padded([cases[f].roll_residual.values for f in fills], n_iter),
                         {"units": "1", "long_name": "roll residual per iteration (criterion < coupled.tolerance)"})
    return ds


def _linear_reference(case: xr.Dataset, vehicle: VehicleParameters, liquid: LiquidParameters, dt: float,
                      g: float) -> dict[str, np.ndarray]:
    """Roll and LTR of the one-way CFD with the linear frozen-liquid reference (C3) instead of the case's."""
    inputs = cs.case_inputs(case)
    off = build_system(vehicle, liquid, slosh=False, gravity_roll_stiffness=True, g=g, lateral=True)
    _, slosh = cs.cfd_sloshing(case, 1, liquid, g, reference="linear")
    run = simulate_with_loads(off, inputs, dt, external_from(slosh))
    return {"roll_angle": run.motion.roll_angle, "load_transfer_ratio": linear_tyre_ltr(off, run.state, inputs)}


def _padded(rows: Sequence[np.ndarray], n: int) -> np.ndarray:
    out = np.full((len(rows), n), np.nan)
    for i, r in enumerate(rows):
        out[i, :r.size] = r
    return out

"""Coupled CFD-vehicle study (issue 17): cases, CFD histories, one-way comparison, ride models.

Method: ``docs/model/coupled.md``. A case is (fill, road). Its road input
is the first ``bump_duration`` s of a ``bump`` road, or, for a random road,
the ``window``-long span containing the largest roll of the slosh-on
half-car (parameters of ``coupled.motion_source``), faded in over ``ramp``
s from a flat start (:func:`ramped_window`). The
half-car of this stage is the linear one of :mod:`sloshride.coupling`
(a tyre that can pull); where a tyre of the unilateral half-car
(``halfcar.tyre_contact: unilateral``) would lift off in the same window
is recorded per case (:func:`lift_off_time`), so a reader knows where the
linear tyre is outside its range.

:func:`run_cfd_case` (needs OpenFOAM) iterates the half-car and
``OpenFOAMFluid`` from the equivalent model's loads on the slosh-on motion
(so iteration 1 is the one-way check) and returns every iteration's motion,
CFD loads and convergence record as a Dataset. :func:`ride_models` and
:func:`load_comparison` read such Datasets (never OpenFOAM).
"""

from __future__ import annotations

import json
import logging
import shutil
import time
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
import xarray as xr

from ..coupling.fluids import EquivalentFluid, OpenFOAMFluid
from ..coupling.halfcar import external_from, linear_tyre_ltr, simulate_with_loads
from ..coupling.loads import LiquidLoads, rigid_part, sloshing_part
from ..coupling.motion import TankMotion
from ..coupling.schemes import CouplingError, couple
from ..results import TIME_ATTRS, fill_coord, write_netcdf
from ..vehicle import simulate
from ..vehicle.halfcar import (
    DEFAULT_FIXED_LIQUID_INERTIA,
    FIXED_LIQUID_INERTIAS,
    HalfCarSystem,
    LiquidParameters,
    VehicleParameters,
    build_system,
)
from .ride import liquid_at, road_tracks, select_parameters
from .validation_equivalent import compare_moments

log = logging.getLogger(__name__)

#: Motion outputs of the half-car that make a :class:`TankMotion`.
MOTION_OUTPUTS = ("roll_angle", "roll_rate", "roll_acceleration", "body_acceleration")
#: Loads compared in the one-way check.
COMPARED = ("lateral_force", "roll_moment")
MOTION_ATTRS = {"roll_angle": ("rad", "body (tank) roll angle"), "roll_rate": ("rad/s", "roll rate"),
                "roll_acceleration": ("rad/s^2", "roll acceleration"),
                "heave_acceleration": ("m/s^2", "vertical acceleration of the roll centre O")}
LOAD_ATTRS = {"lateral_force": ("N", "lateral force of the liquid on the tank, tank frame"),
              "vertical_force": ("N", "vertical force of the liquid on the tank, tank frame"),
              "roll_moment": ("N m", "moment of the liquid on the tank about O, about +x (sense of roll)")}
CFD_NOTE = ("simulation, not measurement: OpenFOAM v1912 interFoam, 2D laminar VOF (one cell across the "
            "tank length), run at geometric scale {scale:g} (Froude-Reynolds similarity), {cell_mm:g} mm cells")


# --------------------------------------------------------------------------- case inputs
def case_road(tracks: np.ndarray, system_on: HalfCarSystem, *, road_type: str, dt: float, window: float,
              ramp: float, bump_duration: float) -> tuple[np.ndarray, float]:
    """Road input (2, n) of a case and its start time in the full record, s.

    ``bump``: the first `bump_duration` s (the vehicle starts at rest on the
    flat road before the bump). Other roads: the `window` around the
    largest |roll| of `system_on` on `tracks` (linear tyre), ramped in.
    """
    if road_type == "bump":
        n = round(bump_duration / dt) + 1
        if n > tracks.shape[1]:
            raise ValueError(f"coupled.bump_duration={bump_duration!r} s is longer than the road record")
        return np.array(tracks[:, :n], dtype=float), 0.0
    roll = simulate.simulate(system_on, tracks[None], dt, outputs=["roll_angle"])["roll_angle"][0]
    span = largest_roll_window(np.arange(tracks.shape[1]) * dt, roll, window=window)
    return ramped_window(tracks, span, dt=dt, ramp=ramp), span.start * dt


def halfcar_motion(system: HalfCarSystem, road: np.ndarray, dt: float) -> tuple[TankMotion, np.ndarray]:
    """Tank motion and load transfer ratio of `system` (linear tyre) on `road` (2, n), or (3, n) with a_y."""
    out = simulate.simulate(system, road[None], dt, outputs=[*MOTION_OUTPUTS, "load_transfer_ratio"])
    time = np.arange(road.shape[1]) * dt
    motion = TankMotion.from_halfcar(time, {k: out[k][0] for k in MOTION_OUTPUTS}, g=system.g,
                                     lateral_acceleration=road[2] if system.lateral else None)
    return motion, out["load_transfer_ratio"][0]


def lift_off_time(system_on: HalfCarSystem, road: np.ndarray, dt: float) -> float:
    """Seconds during which a tyre of the unilateral half-car (`system_on`) is off the ground on `road`."""
    out = simulate.simulate(system_on, road[None], dt, outputs=["tyre_contact_left", "tyre_contact_right"],
                            tyre_contact="unilateral")
    off = (out["tyre_contact_left"][0] < 0.5) | (out["tyre_contact_right"][0] < 0.5)
    return float(np.count_nonzero(off) * dt)


def equivalent_sloshing(motion: TankMotion, liquid: LiquidParameters,
                        fixed_liquid_inertia: str = DEFAULT_FIXED_LIQUID_INERTIA) -> LiquidLoads:
    """Sloshing part (total - C3) of the equivalent model's loads under `motion`.

    With ``point_mass`` it includes the fixed part's inertia defect ``-(m0 h0^2 - (m0/m) J) theta''``
    relative to the frozen liquid's share (C3 carries the frozen liquid's ``J``).
    """
    return sloshing_part(EquivalentFluid(liquid, fixed_liquid_inertia=fixed_liquid_inertia)(motion), motion, liquid)


# --------------------------------------------------------------------------- CFD case (needs OpenFOAM)
class _Recorder:
    """Wraps a fluid; keeps every motion it was given and every load it returned."""

    def __init__(self, fluid, after=None):
        self.fluid, self.motions, self.loads, self.after = fluid, [], [], after

    def __call__(self, motion: TankMotion) -> LiquidLoads:
        self.motions.append(motion)
        loads = self.fluid(motion)
        self.loads.append(loads)
        if self.after is not None:
            self.after(self)
        return loads


def check_roll_axis(vehicle: VehicleParameters) -> None:
    """``ValueError`` naming ``halfcar.vehicle.tank_height`` unless the roll axis is O (``tank_height = 0``).

    The CFD's loads are moments about O and its tank motion is a roll about O
    (:func:`sloshride.coupling.motion.motion_table`); this study has no roll axis below the tank.
    """
    if vehicle.tank_height != 0:
        raise ValueError(f"halfcar.vehicle.tank_height = {vehicle.tank_height!r} m is not supported by the coupled "
                         "CFD-vehicle study, whose tank rolls about its bottom O; allowed: 0 (set it to 0 for "
                         "the coupled stages, or vary it in a sweep: sweep.<name>.vehicle.tank_height)")


def run_cfd_case(fluid: OpenFOAMFluid, system_on: HalfCarSystem, road: np.ndarray, dt: float, *, case: str,
                 max_iterations: int, tolerance: float, relaxation: float, scheme: str, attrs: Mapping,
                 checkpoint: str | Path | None = None, sloshing_reference: str = "linear") -> xr.Dataset:
    """Iterate half-car and CFD from the one-way start; every iteration's record as a Dataset.

    ``max_iterations = 1`` is the one-way check alone (``status = one_way``).
    A case that does not converge within ``max_iterations > 1`` is kept
    with ``status = not_converged`` (its histories and residuals are the
    report), never dropped. With `checkpoint`, the records so far are
    written there after every CFD run (``status = incomplete``; residuals
    of the last run not yet known), so an interrupted case keeps its runs. `sloshing_reference`: the frozen
    liquid subtracted from the CFD's loads (:func:`sloshride.coupling.loads.sloshing_part`), recorded in the
    attrs (the default run's :func:`cfd_sloshing` reads it back).
    """
    check_roll_axis(system_on.vehicle)
    liquid = system_on.liquid
    system_off = build_system(system_on.vehicle, liquid, slosh=False, gravity_roll_stiffness=True, g=system_on.g,
                              lateral=system_on.lateral)
    motion_on, _ = halfcar_motion(system_on, road, dt)
    initial = external_from(equivalent_sloshing(motion_on, liquid, system_on.fixed_liquid_inertia))
    attrs = {**attrs, "case": case, "tolerance": tolerance, "max_iterations": max_iterations,
             "relaxation": relaxation, "scheme": scheme, "sloshing_reference": sloshing_reference}

    def save(rec: _Recorder) -> None:
        write_netcdf(_case_dataset(rec, [], fluid.runs, road, dt, status="incomplete", message="", attrs=attrs),
                     checkpoint)

    recorder = _Recorder(fluid, save if checkpoint is not None else None)
    try:
        result = couple(system_off, road, dt, recorder, case=case, tolerance=tolerance,
                        max_iterations=max_iterations, relaxation=relaxation, scheme=scheme, initial=initial,
                        sloshing_reference=sloshing_reference)
        history, status, message = result.history, "converged", ""
    except CouplingError as err:
        history, message = err.history, str(err)
        status = "one_way" if max_iterations == 1 else "not_converged"
    return _case_dataset(recorder, history, fluid.runs, road, dt, status=status, message=message, attrs=attrs)


def case_fluid(tank, fill: float, *, settings, work_dir: str, case: str, max_roll_angle: float,
               foam_bashrc: str, niceness: int) -> OpenFOAMFluid:
    """The interFoam tank of a coupled case: `tank` at `fill`, CFD `settings`, runs in ``work_dir/case``."""
    return OpenFOAMFluid(tank_radius=tank.radius, tank_length=tank.length, density=tank.density, fill=fill,
                         settings=settings, work_dir=f"{work_dir}/{case}", case=case, max_roll_angle=max_roll_angle,
                         run_options={"foam_bashrc": foam_bashrc, "niceness": niceness})


def run_timed_case(fluid: OpenFOAMFluid, system_on: HalfCarSystem, inputs: np.ndarray, dt: float, *,
                   coupling: Mapping, tolerance: float, attrs: Mapping, sloshing_reference: str = "linear"
                   ) -> xr.Dataset:
    """:func:`run_cfd_case` with a case's `coupling` settings (:func:`case_coupling`), its checkpoint in the
    fluid's work directory and its wall time (attr ``total_wall_time``, s), logged."""
    start = time.perf_counter()
    ds = run_cfd_case(fluid, system_on, inputs, dt, case=fluid.case, max_iterations=coupling["max_iterations"],
                      tolerance=tolerance, relaxation=coupling["relaxation"], scheme=coupling["scheme"], attrs=attrs,
                      checkpoint=Path(fluid.work_dir) / "partial.nc", sloshing_reference=sloshing_reference)
    ds.attrs["total_wall_time"] = time.perf_counter() - start
    log.info("%s: %s after %d iteration(s); residuals %s; wall %.0f s", fluid.case, ds.attrs["status"],
             ds.sizes["iteration"], [round(float(v), 4) for v in ds.roll_residual.values], ds.attrs["total_wall_time"])
    return ds


def _case_dataset(recorder: _Recorder, history: list[dict], runs: list[dict], road: np.ndarray, dt: float, *,
                  status: str, message: str, attrs: Mapping) -> xr.Dataset:
    n = len(recorder.loads)
    time = np.arange(road.shape[1]) * dt
    ds = xr.Dataset(coords={"iteration": ("iteration", np.arange(1, n + 1), {"long_name": "coupling iteration"}),
                            "time": ("time", time, TIME_ATTRS)}, attrs=dict(attrs))
    ds.attrs.update(status=status, message=message)
    ds["road_left"] = ("time", road[0], {"units": "m", "long_name": "left road displacement (case input)"})
    ds["road_right"] = ("time", road[1], {"units": "m", "long_name": "right road displacement (case input)"})
    if road.shape[0] == 3:
        ds["lateral_acceleration"] = ("time", road[2], {"units": "m/s^2", "long_name": (
            "lateral acceleration of the vehicle (case input), the tank's O with it")})
    for name, (unit, long_name) in MOTION_ATTRS.items():
        ds[name] = (("iteration", "time"), np.stack([getattr(m, name) for m in recorder.motions[:n]]),
                    {"units": unit, "long_name": f"{long_name}, the motion given to the CFD"})
    for name, (unit, long_name) in LOAD_ATTRS.items():
        ds[f"cfd_{name}"] = (("iteration", "time"), np.stack([getattr(lo, name) for lo in recorder.loads]),
                             {"units": unit, "long_name": f"{long_name} (CFD, total incl. weight)"})
    for key, unit in (("roll_residual", "1"), ("roll_change", "1"), ("roll_rms", "rad"), ("relaxation", "1")):
        values = [h.get(key, np.nan) for h in history][:n]
        ds[key] = ("iteration", values + [np.nan] * (n - len(values)), {"units": unit})
    ds["wall_time"] = ("iteration", [r["wall_time"] for r in runs][-n:], {"units": "s",
                                                                          "long_name": "CFD wall time of the run"})
    return ds


# --------------------------------------------------------------------------- default run (reads the data)
def cfd_sloshing(case: xr.Dataset, iteration: int, liquid: LiquidParameters, g: float,
                 reference: str | None = None) -> tuple[TankMotion, LiquidLoads]:
    """Motion given to the CFD at `iteration` and the sloshing part of the CFD's loads under it.

    A case of a manoeuvre carries the vehicle's ``lateral_acceleration``, the motion's ``a_y``. The frozen
    liquid subtracted is `reference`, by default the case's attr ``sloshing_reference`` (cases without it,
    the road cases of 2026-12-14, were iterated with ``linear``).
    """
    it = case.sel(iteration=iteration)
    t = case.time.values
    a_y = case["lateral_acceleration"].values if "lateral_acceleration" in case else None
    motion = TankMotion(t, *(it[k].values for k in MOTION_ATTRS), lateral_acceleration=a_y, g=g)
    total = LiquidLoads(t, *(it[f"cfd_{k}"].values for k in LOAD_ATTRS))
    reference = reference or case.attrs.get("sloshing_reference", "linear")
    return motion, sloshing_part(total, motion, liquid, reference=reference)


def load_comparison(case: xr.Dataset, liquids: Mapping[str, LiquidParameters], *, period: float, g: float,
                    fixed_liquid_inertia: str = DEFAULT_FIXED_LIQUID_INERTIA) -> dict[str, dict[str, dict[str, float]]]:
    """One-way check: each source's equivalent sloshing loads vs the CFD's, same motion (iteration 1)."""
    ref_liquid = next(iter(liquids.values()))
    motion, cfd = cfd_sloshing(case, 1, ref_liquid, g)
    return {src: compare_loads(motion.time, equivalent_sloshing(motion, lq, fixed_liquid_inertia), cfd, period=period)
            for src, lq in liquids.items()}


def ride_models(case: xr.Dataset, vehicle: VehicleParameters, liquids: Mapping[str, LiquidParameters],
                dt: float, g: float, fixed_liquid_inertia: str = DEFAULT_FIXED_LIQUID_INERTIA
                ) -> dict[str, dict[str, np.ndarray]]:
    """Roll, LTR and tank loads of every model on the case's road (linear tyre).

    ``frozen``: liquid rigid. One entry per parameter source: the slosh-on
    half-car with that source's equivalent model and the fixed part's inertia
    `fixed_liquid_inertia`; then ``<source>_<option>`` with each other option
    of ``halfcar.FIXED_LIQUID_INERTIAS`` (the comparison of the two). ``one_way_cfd``: the
    half-car with the liquid rigid plus the CFD's sloshing loads of
    iteration 1 (computed under the motion of the slosh-on ``motion_source``
    half-car); its tank loads are those CFD loads. ``coupled_cfd``: the same
    with the last iteration of a converged two-way case (NaN otherwise).
    """
    check_roll_axis(vehicle)
    road = case_inputs(case)
    lateral = road.shape[0] == 3
    ref_liquid = next(iter(liquids.values()))
    off = build_system(vehicle, ref_liquid, slosh=False, gravity_roll_stiffness=True, g=g, lateral=lateral)
    n = road.shape[1]
    out: dict[str, dict[str, np.ndarray]] = {}
    run = simulate_with_loads(off, road, dt, np.zeros((n, 2)))
    out["frozen"] = _entry(off, run, road, rigid_part(run.motion, ref_liquid, linear=True))
    others = [o for o in FIXED_LIQUID_INERTIAS if o != fixed_liquid_inertia]
    for option in (fixed_liquid_inertia, *others):
        for src, lq in liquids.items():
            on = build_system(vehicle, lq, slosh=True, gravity_roll_stiffness=True, g=g, fixed_liquid_inertia=option,
                              lateral=lateral)
            motion, ltr = halfcar_motion(on, road, dt)
            loads = EquivalentFluid(lq, fixed_liquid_inertia=option)(motion)
            out[src if option == fixed_liquid_inertia else f"{src}_{option}"] = {
                "roll_angle": motion.roll_angle, "load_transfer_ratio": ltr,
                "tank_lateral_force": loads.lateral_force, "tank_moment": loads.roll_moment}
    last = int(case.iteration.values[-1])
    for name, it in (("one_way_cfd", 1), ("coupled_cfd", last if case.attrs["status"] == "converged" else None)):
        if it is None:
            out[name] = {k: np.full(n, np.nan) for k in out["frozen"]}
            continue
        motion, slosh = cfd_sloshing(case, it, ref_liquid, g)
        run = simulate_with_loads(off, road, dt, external_from(slosh))
        total = LiquidLoads(motion.time, *(case.sel(iteration=it)[f"cfd_{k}"].values for k in LOAD_ATTRS))
        out[name] = _entry(off, run, road, total)
    return out


def case_inputs(case: xr.Dataset) -> np.ndarray:
    """The half-car inputs of a case, (2, n) road tracks or, for a manoeuvre's case, (3, n) with ``a_y``."""
    names = ["road_left", "road_right"] + (["lateral_acceleration"] if "lateral_acceleration" in case else [])
    return np.stack([case[k].values for k in names])


def _entry(system: HalfCarSystem, run, road: np.ndarray, loads: LiquidLoads) -> dict[str, np.ndarray]:
    return {"roll_angle": run.motion.roll_angle, "load_transfer_ratio": linear_tyre_ltr(system, run.state, road),
            "tank_lateral_force": np.asarray(loads.lateral_force), "tank_moment": np.asarray(loads.roll_moment)}


RIDE_ATTRS = {"roll_angle": ("rad", "body roll angle"),
              "load_transfer_ratio": ("1", "load transfer ratio (F_zR - F_zL) / (F_zR + F_zL), linear tyre"),
              "tank_lateral_force": ("N", "lateral force of the liquid on the tank (tank frame)"),
              "tank_moment": ("N m", "moment of the liquid on the tank about O, about +x")}
REFERENCES = ("coupled_cfd", "one_way_cfd")


def ride_dataset(cases: Mapping[tuple[float, str], xr.Dataset], vehicle: VehicleParameters,
                 liquids: Mapping[float, Mapping[str, LiquidParameters]], *, dt: float, g: float,
                 attrs: Mapping, fixed_liquid_inertia: str = DEFAULT_FIXED_LIQUID_INERTIA) -> xr.Dataset:
    """``ride.nc``: every model's histories over (model, fill, road, time); convergence over iterations.

    Cases of one road share its time axis; a shorter case is padded with NaN.
    """
    fills = sorted({f for f, _ in cases})
    roads = list(dict.fromkeys(r for _, r in cases))
    n_time = max(c.sizes["time"] for c in cases.values())
    n_iter = max(c.sizes["iteration"] for c in cases.values())
    models = None
    data: dict[str, np.ndarray] = {}
    conv = {k: np.full((len(fills), len(roads), n_iter), np.nan) for k in ("roll_residual", "roll_change",
                                                                           "wall_time")}
    status = np.full((len(fills), len(roads)), "", dtype=object)
    lift = np.full((len(fills), len(roads)), np.nan)
    for (fill, road), case in cases.items():
        i, j = fills.index(fill), roads.index(road)
        res = ride_models(case, vehicle, liquids[fill], dt, g, fixed_liquid_inertia)
        if models is None:
            models = list(res)
            data = {k: np.full((len(models), len(fills), len(roads), n_time), np.nan) for k in RIDE_ATTRS}
        for m, entry in enumerate(models):
            for k in RIDE_ATTRS:
                data[k][m, i, j, :case.sizes["time"]] = res[entry][k]
        for k, values in conv.items():
            values[i, j, :case.sizes["iteration"]] = case[k].values
        status[i, j] = case.attrs["status"]
        lift[i, j] = float(case.attrs.get("lift_off_time_unilateral", np.nan))
    ds = xr.Dataset(coords={"model": ("model", models, {"long_name": "vehicle / liquid model"}),
                            "fill": fill_coord(fills), "road": ("road", roads, {"long_name": "road profile"}),
                            "time": ("time", np.arange(n_time) * dt, TIME_ATTRS),
                            "iteration": ("iteration", np.arange(1, n_iter + 1), {"long_name": "coupling iteration"})},
                    attrs=dict(attrs))
    for k, (unit, long_name) in RIDE_ATTRS.items():
        ds[k] = (("model", "fill", "road", "time"), data[k], {"units": unit, "long_name": long_name})
    ds["convergence"] = (("fill", "road", "iteration"), conv["roll_residual"],
                         {"units": "1", "long_name": "roll residual per iteration: r.m.s. change of the roll an "
                          "unrelaxed update makes / its r.m.s. (criterion < coupled.tolerance)"})
    ds["roll_change"] = (("fill", "road", "iteration"), conv["roll_change"],
                         {"units": "1", "long_name": "r.m.s. change of the roll from the previous iteration / r.m.s."})
    ds["cfd_wall_time"] = (("fill", "road", "iteration"), conv["wall_time"], {"units": "s"})
    ds["cfd_status"] = (("fill", "road"), status.astype(str),
                        {"long_name": "one_way (iteration 1 only), converged or not_converged (two-way)"})
    ds["lift_off_time_unilateral"] = (("fill", "road"), lift,
                                      {"units": "s", "long_name": "time a tyre of the unilateral slosh-on half-car "
                                       "(motion source) is off the ground in the case window; the models here "
                                       "use a linear tyre"})
    return ds


def metrics_dataset(ride: xr.Dataset, comparisons: Mapping[tuple[float, str], Mapping], *, attrs: Mapping
                    ) -> xr.Dataset:
    """``ride_metrics.nc``: r.m.s. roll, peak |LTR|, their errors against each CFD reference; one-way load errors."""
    roll, ltr = ride.roll_angle, ride.load_transfer_ratio
    ds = xr.Dataset(attrs=dict(attrs))
    ds["roll_rms"] = np.sqrt((roll**2).mean("time", skipna=True)).assign_attrs(units="rad", long_name="r.m.s. roll")
    ds["peak_ltr"] = abs(ltr).max("time", skipna=True).assign_attrs(units="1", long_name="peak |LTR|")
    ref = xr.DataArray(list(REFERENCES), dims="reference", attrs={"long_name": "CFD reference of the errors"})
    ds = ds.assign_coords(reference=ref)
    rr = ds.roll_rms.sel(model=ref).drop_vars("model")
    ds["roll_rms_error"] = ((ds.roll_rms - rr) / rr).assign_attrs(units="1", long_name="relative error of r.m.s. roll")
    pr = ds.peak_ltr.sel(model=ref).drop_vars("model")
    ds["peak_ltr_error"] = ((ds.peak_ltr - pr) / pr).assign_attrs(units="1", long_name="relative error of peak |LTR|")
    ref_roll = roll.sel(model=ref).drop_vars("model")
    span = ref_roll.max("time") - ref_roll.min("time")
    ds["roll_nrmse"] = (np.sqrt(((roll - ref_roll) ** 2).mean("time", skipna=True)) / span).assign_attrs(
        units="1", long_name="r.m.s. roll difference / range of the reference roll")
    ds["cfd_status"], ds["lift_off_time_unilateral"] = ride.cfd_status, ride.lift_off_time_unilateral
    sources = list(next(iter(comparisons.values())))
    stats = ("nrmse", "peak_error", "lag", "correlation")
    arr = np.full((len(sources), ride.fill.size, ride.road.size, len(COMPARED), len(stats)), np.nan)
    for (fill, road), comp in comparisons.items():
        i, j = list(ride.fill.values).index(fill), list(ride.road.values).index(road)
        for s, src in enumerate(sources):
            for c, load in enumerate(COMPARED):
                for q, stat in enumerate(stats):
                    arr[s, i, j, c, q] = comp[src][load].get(stat, np.nan)
    ds = ds.assign_coords(source=("source", sources, {"long_name": "equivalent-model parameter source"}),
                          load=("load", list(COMPARED)), statistic=("statistic", list(stats)))
    ds["one_way_sloshing_error"] = (("source", "fill", "road", "load", "statistic"), arr,
                                    {"long_name": "one-way check: equivalent sloshing loads vs the CFD's under the "
                                     "same motion (nrmse over the CFD range, peak error relative to the CFD peak, "
                                     "lag in s (model behind CFD > 0), correlation)"})
    return ds


def check_cases(fills: Sequence[float], roads: Sequence[str], *, configured_fills: Sequence[float],
                configured_roads: Sequence[str]) -> list[tuple[float, str]]:
    """Coupled cases fill x road; ``ValueError`` naming the key for a fill or road that is not configured."""
    known = np.asarray(configured_fills, dtype=float)
    for i, f in enumerate(fills):
        if not np.any(np.isclose(known, f, rtol=0, atol=1e-9)):
            raise ValueError(f"coupled.fills[{i}] = {f!r} is not a configured fill (config key `fills`: "
                             f"{[float(x) for x in known]})")
    for i, r in enumerate(roads):
        if r not in configured_roads:
            raise ValueError(f"coupled.roads[{i}] = {r!r} is not a configured road (config key `roads`: "
                             f"{', '.join(configured_roads)})")
    return [(float(f), str(r)) for f in fills for r in roads]


def largest_roll_window(time: np.ndarray, roll: np.ndarray, *, window: float) -> slice:
    """Samples of the `window`-long span centred on the largest ``|roll|`` (shifted to stay in the record)."""
    dt = float(time[1] - time[0])
    n = round(window / dt) + 1
    if n > time.size:
        raise ValueError(f"coupled.window={window!r} s is longer than the record ({time[-1] - time[0]:.6g} s)")
    centre = int(np.argmax(np.abs(roll)))
    start = min(max(centre - n // 2, 0), time.size - n)
    return slice(start, start + n)


def ramped_window(tracks: np.ndarray, window: slice, *, dt: float, ramp: float) -> np.ndarray:
    """Road tracks (2, n) of `window`, their deviations faded in by ``(1 - cos(pi t / ramp)) / 2`` over `ramp` s.

    ``u_w(t) = w(t) u(t0 + t)`` with ``w`` rising from 0 to 1 on ``[0, ramp]``:
    the window starts on a flat road, so the half-car starts at rest in its
    flat-road equilibrium and the CFD with a level liquid at rest, exactly
    the initial state both assume; the same ramped window drives every
    model compared.
    """
    u = np.array(tracks, dtype=float)[:, window]
    n_ramp = round(ramp / dt)
    if not 0 < n_ramp < u.shape[1]:
        raise ValueError(f"coupled.ramp={ramp!r} s must be positive and shorter than the window "
                         f"({(u.shape[1] - 1) * dt:.6g} s)")
    t = np.arange(n_ramp) * dt
    u[:, :n_ramp] *= 0.5 * (1.0 - np.cos(np.pi * t / ramp))
    return u


def compare_loads(time: np.ndarray, model: LiquidLoads, reference: LiquidLoads, *, period: float
                  ) -> dict[str, dict[str, float]]:
    """NRMSE, correlation, peak error and lag of each load of `model` against `reference`.

    Per component :func:`sloshride.stages.validation_equivalent.compare_moments` (NRMSE over
    the reference's range, peak error relative to its peak, lag by
    cross-correlation within half a `period`).
    """
    return {name: compare_moments(time, np.asarray(getattr(model, name)), np.asarray(reference.time),
                                  np.asarray(getattr(reference, name)), period=period)
            for name in ("lateral_force", "roll_moment")}


def case_key(road: str, fill: float) -> str:
    """Name ``<road>/fill_<F:.3f>`` of a case (config ``coupled.two_way``, file names)."""
    return f"{road}/fill_{fill:.3f}"


def case_coupling(coupled: Mapping, case: str) -> dict:
    """Coupling settings of one case from config ``coupled``: iterations, relaxation, scheme.

    A case outside ``coupled.two_way`` is the one-way check alone
    (``max_iterations = 1``); a two-way case takes the block's
    ``max_iterations``, ``relaxation`` and ``scheme``, each replaced by
    ``coupled.case_overrides.<case>`` where given.
    """
    if case not in coupled["two_way"]:
        return {"max_iterations": 1, "relaxation": coupled["relaxation"], "scheme": coupled["scheme"]}
    keys = ("max_iterations", "relaxation", "scheme")
    return {k: coupled.get("case_overrides", {}).get(case, {}).get(k, coupled[k]) for k in keys}




# --------------------------------------------------------------------------- stage entry points
def case_liquid(parameters: xr.Dataset, *, tank, fill: float, method: str, allow_flagged: bool,
                source: str) -> LiquidParameters:
    """LiquidParameters of one source at `fill` (``halfcar.sources.<source>`` semantics)."""
    p = select_parameters(parameters, method=method, fills=[fill], tank=tank, allow_flagged=allow_flagged,
                          source=source)
    return liquid_at(tank, fill, p.sel(fill=fill))


def case_liquids(parameters: Mapping[str, xr.Dataset], halfcar_sources: Mapping[str, Mapping], *, tank,
                 fills: Sequence[float]) -> dict[float, dict[str, LiquidParameters]]:
    """fill -> source -> LiquidParameters of every source in `parameters` (config ``halfcar.sources`` settings)."""
    return {fill: {src: case_liquid(ds, tank=tank, fill=fill, method=halfcar_sources[src]["method"],
                                    allow_flagged=halfcar_sources[src]["allow_flagged"], source=src)
                   for src, ds in parameters.items()} for fill in fills}


def case_input(liquid: LiquidParameters, vehicle: VehicleParameters, *, road: str, road_spec: Mapping, dt: float,
               duration: float, window: float, ramp: float, bump_duration: float,
               fixed_liquid_inertia: str = DEFAULT_FIXED_LIQUID_INERTIA) -> tuple[HalfCarSystem, np.ndarray, float]:
    """Slosh-on half-car of the motion source, the case's road input and its start in the full record."""
    check_roll_axis(vehicle)
    on = build_system(vehicle, liquid, slosh=True, gravity_roll_stiffness=True,
                      fixed_liquid_inertia=fixed_liquid_inertia)
    tracks = road_tracks(road_spec, name=road, speed=vehicle.speed, duration=duration, dt=dt,
                         track_width=vehicle.track_width)
    u, t0 = case_road(tracks, on, road_type=road_spec["type"], dt=dt, window=window, ramp=ramp,
                      bump_duration=bump_duration)
    return on, u, t0


def reference_note(case: xr.Dataset) -> str:
    """Caption text naming what the CFD reference is (from a case file's provenance)."""
    return (f"CFD reference: {case.attrs.get('data_provenance', 'unknown')}; half-car linear tyre; one_way_cfd = "
            "half-car with the CFD's sloshing loads under the slosh-on motion, coupled_cfd = converged two-way")


def motion_inertia(case: xr.Dataset) -> str:
    """Fixed-liquid inertia of the motion-source half-car of a CFD case (its ``settings`` attr).

    Cases run before ``halfcar.fixed_liquid_inertia`` existed (the committed data/raw/coupled of
    2026-12-14) do not record it: their half-car had ``proportional``, the only model then.
    """
    return str(json.loads(case.attrs.get("settings", "{}")).get("fixed_liquid_inertia", "proportional"))


def coupled_stage(cases: Mapping[tuple[float, str], xr.Dataset], vehicle: VehicleParameters,
                  liquids: Mapping[float, Mapping[str, LiquidParameters]], *, dt: float, g: float,
                  settings: Mapping, fixed_liquid_inertia: str = DEFAULT_FIXED_LIQUID_INERTIA
                  ) -> tuple[xr.Dataset, xr.Dataset]:
    """``ride.nc`` and ``ride_metrics.nc`` of the committed CFD cases (lag window: the first source's period).

    The source entries use `fixed_liquid_inertia` (attr ``fixed_liquid_inertia``); the attr
    ``motion_fixed_liquid_inertia`` says which inertia the half-car that gave the one-way motion had.
    """
    first = next(iter(cases.values()))
    attrs = {"title": "sloshride coupled CFD-vehicle reference (issue 17)", "stage": "coupled",
             "cfd_reference_note": reference_note(first), "data_provenance": first.attrs.get("data_provenance", ""),
             "fixed_liquid_inertia": fixed_liquid_inertia,
             "motion_fixed_liquid_inertia": ", ".join(sorted({motion_inertia(c) for c in cases.values()})),
             "settings": json.dumps(dict(settings), sort_keys=True, default=str)}
    ride = ride_dataset(cases, vehicle, liquids, dt=dt, g=g, attrs=attrs, fixed_liquid_inertia=fixed_liquid_inertia)
    comparisons = {}
    for (fill, road), case in cases.items():
        lq = next(iter(liquids[fill].values()))
        period = 2 * np.pi / np.sqrt(lq.stiffness / lq.sloshing_mass)
        comparisons[(fill, road)] = load_comparison(case, liquids[fill], period=period, g=g,
                                                    fixed_liquid_inertia=fixed_liquid_inertia)
    return ride, metrics_dataset(ride, comparisons, attrs=attrs)


def publish(src_dir: str | Path, dst_dir: str | Path, names: list[str],
            extras: Sequence[str] = ("PROVENANCE.md", "exact_checks.json", "resolution.json")) -> list[Path]:
    """Copy the case files `names` (``<road>/fill_<F>``) and the files `extras` (provenance, checks) to `dst_dir`.

    The (iteration, time) histories are stored as float32 with zlib (about 7 significant digits: far below
    the CFD's own noise); done by hand after the checks pass (no rule writes data/raw).
    """
    src, dst = Path(src_dir), Path(dst_dir)
    written = []
    for name in names:
        ds = xr.load_dataset(src / f"{name}.nc")
        enc = {v: {"zlib": True, "complevel": 6, "dtype": "float32"} for v in ds.data_vars
               if ds[v].dims == ("iteration", "time")}
        out = dst / f"{name}.nc"
        out.parent.mkdir(parents=True, exist_ok=True)
        ds.to_netcdf(out, encoding=enc)
        written.append(out)
    for extra in extras:
        shutil.copy(src / extra, dst / extra)
        written.append(dst / extra)
    return written


def close_interrupted(partial: xr.Dataset, liquid: LiquidParameters, vehicle: VehicleParameters, *, dt: float,
                      reason: str) -> xr.Dataset:
    """A checkpointed case whose iteration was stopped (time box): residuals recomputed, ``not_converged``.

    For each stored run k the roll residual is that of :func:`sloshride.coupling.schemes.couple`:
    r.m.s.(theta[S_k] - theta_k) / r.m.s.(theta[S_k]) with theta_k the motion the CFD was given and
    theta[S_k] the half-car (liquid rigid) under the CFD's sloshing loads; ``roll_change`` the change of
    theta_k from the previous run. The relaxation factors are not in a checkpoint (NaN).
    """
    road = case_inputs(partial)
    off = build_system(vehicle, liquid, slosh=False, gravity_roll_stiffness=True, lateral=road.shape[0] == 3)
    ds = partial.copy()
    residual, change, roll_rms = [], [], []
    previous = None
    for k in ds.iteration.values:
        motion, slosh = cfd_sloshing(ds, int(k), liquid, off.g)
        target = simulate_with_loads(off, road, dt, external_from(slosh)).motion.roll_angle
        residual.append(float(np.sqrt(np.mean((target - motion.roll_angle) ** 2) / np.mean(target**2))))
        roll = motion.roll_angle
        change.append(np.nan if previous is None
                      else float(np.sqrt(np.mean((roll - previous) ** 2) / np.mean(roll**2))))
        roll_rms.append(float(np.sqrt(np.mean(roll**2))))
        previous = roll
    ds["roll_residual"] = ("iteration", residual, {"units": "1"})
    ds["roll_change"] = ("iteration", change, {"units": "1"})
    ds["roll_rms"] = ("iteration", roll_rms, {"units": "rad"})
    ds["relaxation"] = ("iteration", np.full(len(residual), np.nan), {"units": "1"})
    steps = ", ".join(f"{r:.3g}" for r in residual)
    ds.attrs["total_wall_time"] = float(ds.wall_time.sum())  # CFD runs only (the half-car runs take seconds)
    ds.attrs.update(status="not_converged", message=f"coupled case {ds.attrs.get('case')!r} stopped after "
                    f"{len(residual)} run(s) ({reason}): roll residual per iteration [{steps}], tolerance "
                    f"{ds.attrs.get('tolerance')}")
    return ds

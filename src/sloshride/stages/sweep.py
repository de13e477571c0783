"""Large ride sweeps: fills x ISO 8608 road classes x speeds x seeds x slosh off/on, metrics only.

A sweep (one entry of config.yaml ``sweep``) is the grid

``fill x road_class x speed x seed x slosh``,  slosh in (0, 1),

of half-car scenarios on two-track ISO 8608 roads
(:func:`sloshride.vehicle.road.two_track_profiles`). The *scenario list* is that grid
in the order ``(road_class, speed, seed, fill, slosh)``: one *road case*
``(road_class, speed, seed)`` is one road realisation, driven by every fill
with slosh off and on. A batch (one workflow job) is a contiguous slice of
the road cases, hence of the scenario list; batches are gathered into one
Dataset over ``(fill, road_class, speed, seed, slosh)``.

Within a batch the scenarios are simulated by :func:`sloshride.vehicle.simulate.simulate`
in chunks of whole road cases; a ``reduce`` callback turns each chunk's time
histories, as plain arrays ``(road case, fill, slosh, time)``, into the
indicators of :func:`sloshride.stages.ride.indicators` (the one implementation
behind :func:`sloshride.stages.ride.metrics_dataset` of the half-car stage), so no
more than one chunk of histories is ever held and no Dataset is built per
chunk.

A sweep may also vary vehicle parameters (``vehicle``: lists of
:data:`DESIGN_PARAMETERS` values): every road case then drives every
*design point* (their product), each fill and slosh state, and every varied
parameter becomes a dimension of the gathered sweep, between ``seed`` and
``slosh``; the scenario order is ``(road_class, speed, seed, *design, fill,
slosh)``. ``source`` is one key of ``halfcar.sources`` or a list of them:
a list adds the dimension ``parameter_source`` (before the vehicle
parameters), every source's equivalent model driving every road case and
design point. A *sweep point* is one (parameter source, design point).

The seed is the road's seed: the same seed gives the same standard normal
draws at every class and speed (common random numbers), so two classes at
one seed and speed differ only by the class's amplitude ``sqrt(Gd(n0))``.
"""

from __future__ import annotations

import dataclasses
import itertools
from collections.abc import Mapping, Sequence

import numpy as np
import xarray as xr

from ..results import fill_coord
from ..tank import Tank
from ..vehicle import halfcar, simulate
from ..vehicle.road import time_grid
from . import ride

#: Slosh states of every scenario: 0 = liquid frozen, 1 = equivalent slosh model.
SLOSH = ride.SLOSH
#: Dimensions of a road case, in scenario-list order (outermost first).
CASE_DIMS = ("road_class", "speed", "seed")
#: Dimensions of the gathered sweep, per-scenario indicators.
DIMS = ("fill", *CASE_DIMS, "slosh")
#: Indicators of :func:`sloshride.stages.ride.metrics_dataset` a sweep leaves out: bump-only, NaN on ISO 8608 roads.
BUMP_ONLY = ("roll_settling_time", "roll_settling_time_slosh_change")
#: Vehicle parameters a sweep may vary (config.yaml ``sweep.<name>.vehicle``), with their coordinate attributes.
#: Each varied parameter becomes a dimension of the gathered sweep, in this order, between ``seed`` and ``slosh``.
DESIGN_PARAMETERS = {
    "suspension_stiffness": {"units": "N/m", "long_name": "suspension stiffness, each side"},
    "suspension_damping": {"units": "N s/m", "long_name": "suspension damping, each side"},
    "track_width": {"units": "m", "long_name": "track width (lateral distance between the tyres)"},
    "tank_height": {"units": "m", "long_name": "height of the tank bottom O above the body's roll axis"},
}
#: Design parameters that may be 0 (the others must be > 0).
NON_NEGATIVE = ("tank_height",)
#: Dimension of a sweep over a list of parameter sources, and its coordinate attributes.
SOURCE_DIM = "parameter_source"
SOURCE_ATTRS = {"long_name": "parameter source of the equivalent slosh model (a key of halfcar.sources)"}
#: Attributes of the road-case coordinates.
COORD_ATTRS = {
    "road_class": {"long_name": "ISO 8608 road class"},
    "speed": {"units": "m/s", "long_name": "travel speed"},
    "seed": {"units": "1",
             "long_name": "seed of the road profile (same seed, same normal draws at every class and speed)"},
}


def road_cases(spec: Mapping) -> list[tuple[str, float, int]]:
    """Road cases ``(road_class, speed, seed)`` of a sweep, in scenario-list order."""
    return list(itertools.product(spec["road_classes"], (float(v) for v in spec["speeds"]),
                                  (int(s) for s in spec["seeds"])))


def parameter_sources(spec: Mapping) -> list[str]:
    """Parameter sources of the sweep `spec`: ``source`` as a list (a single key is a list of one)."""
    return [spec["source"]] if isinstance(spec["source"], str) else list(spec["source"])


def source_dims(spec: Mapping) -> list[str]:
    """``["parameter_source"]`` when ``source`` is a list (each list entry a coordinate value), else ``[]``."""
    return [] if isinstance(spec["source"], str) else [SOURCE_DIM]


def check_sources(spec: Mapping, *, name: str, allowed: Sequence[str]) -> None:
    """``ValueError`` naming ``sweep.<name>.source`` for an empty list, a repeat or a key not in `allowed`."""
    where, sources = f"sweep.{name}.source", spec["source"]
    choices = f"allowed: a key of halfcar.sources ({', '.join(allowed)}) or a non-empty list of them, each once"
    if not isinstance(sources, str | list | tuple) or not sources:
        raise ValueError(f"{where} = {sources!r}: {choices}")
    for key in parameter_sources(spec):
        if key not in allowed:
            raise ValueError(f"{where} = {key!r} is not a key of halfcar.sources; {choices}")
    if len(set(parameter_sources(spec))) != len(parameter_sources(spec)):
        raise ValueError(f"{where} = {list(sources)!r}: a source repeats; {choices}")


def design_dims(spec: Mapping) -> list[str]:
    """Vehicle parameters the sweep `spec` varies, in :data:`DESIGN_PARAMETERS` order."""
    return [name for name in DESIGN_PARAMETERS if name in spec.get("vehicle", {})]


def design_points(spec: Mapping) -> list[dict[str, float]]:
    """Vehicle parameter values of every design point (product of the varied lists, last varying fastest).

    ``[{}]`` (one point, the stage's vehicle) when the sweep varies none.
    """
    dims = design_dims(spec)
    return [dict(zip(dims, values)) for values in
            itertools.product(*(map(float, spec["vehicle"][d]) for d in dims))]


def check_design(spec: Mapping, *, name: str) -> None:
    """``ValueError`` naming ``sweep.<name>.vehicle.<parameter>`` for an unknown, empty, repeated or out-of-range
    entry (> 0; ``tank_height`` >= 0).

    The schema says the same; this check also serves callers that do not validate.
    """
    for key, values in spec.get("vehicle", {}).items():
        where = f"sweep.{name}.vehicle.{key}"
        if key not in DESIGN_PARAMETERS:
            raise ValueError(f"{where}: {key!r} is not a vehicle parameter a sweep can vary; allowed: "
                             f"{', '.join(DESIGN_PARAMETERS)}")
        values = list(values) if isinstance(values, list | tuple) else None
        if not values:
            raise ValueError(f"{where} = {spec['vehicle'][key]!r}: give a non-empty list of values")
        positive = key not in NON_NEGATIVE
        bad = [v for v in values if not isinstance(v, int | float) or not np.isfinite(v)
               or (v <= 0 if positive else v < 0)]
        if bad:
            raise ValueError(f"{where}: {bad[0]!r} is not allowed; allowed: finite values {'>' if positive else '>='}"
                             f" 0 ({DESIGN_PARAMETERS[key]['units']})")
        if len(set(values)) != len(values):
            raise ValueError(f"{where}: values repeat ({values}); give each once")
    if "track_width" in spec.get("vehicle", {}) and isinstance(spec.get("coherence"), str):
        # an isotropic two-track road depends on the track width: each design would need its own road
        raise ValueError(f"sweep.{name}.vehicle.track_width is varied, but sweep.{name}.coherence = "
                         f"{spec['coherence']!r} makes the road itself depend on the track width; allowed: "
                         "a numeric coherence (0 independent .. 1 identical tracks) with a track-width sweep")


def sweep_points(spec: Mapping) -> list[tuple[str, dict[str, float]]]:
    """(parameter source, design point) of every sweep point, in scenario-list order (design fastest)."""
    return list(itertools.product(parameter_sources(spec), design_points(spec)))


def scenarios_per_case(spec: Mapping) -> int:
    """Scenarios driven by one road case: sources x design points x fills x slosh off/on."""
    return len(sweep_points(spec)) * len(spec["fills"]) * len(SLOSH)


def scenario_count(spec: Mapping) -> int:
    """Number of scenarios ``n_source n_design n_fill n_class n_speed n_seed 2`` of a sweep."""
    return scenarios_per_case(spec) * len(road_cases(spec))


def batch_slices(n_cases: int, batches: int) -> list[slice]:
    """`batches` contiguous slices covering ``range(n_cases)``; their sizes differ by at most 1.

    Slice ``b`` is ``[floor(b n / B), floor((b + 1) n / B))``.
    """
    if not isinstance(batches, int | np.integer) or not 1 <= batches <= n_cases:
        raise ValueError(f"batches={batches!r} is not allowed; allowed: an integer from 1 to the number of road "
                         f"cases ({n_cases} = road classes x speeds x seeds)")
    edges = [b * n_cases // batches for b in range(batches + 1)]
    return [slice(lo, hi) for lo, hi in itertools.pairwise(edges)]


def by_source(params: xr.Dataset | Mapping[str, xr.Dataset], spec: Mapping) -> dict[str, xr.Dataset]:
    """Parameters per source of `spec`: a Dataset for a single source, or a mapping with exactly its sources."""
    sources = parameter_sources(spec)
    if isinstance(params, xr.Dataset):
        if len(sources) != 1:
            raise ValueError(f"one parameter Dataset given for the sources {sources}; give a mapping source -> "
                             "Dataset")
        return {sources[0]: params}
    if list(params) != sources:
        raise ValueError(f"parameters given for the sources {list(params)}; expected {sources} (in this order)")
    return dict(params)


def select_sources(paths: Sequence[str], spec: Mapping, *, sources: Mapping[str, Mapping],
                   tank: Tank) -> dict[str, xr.Dataset]:
    """Parameters of each of the sweep's sources at its fills, from results/parameters/<source>.nc `paths`.

    `paths` and `sources` (each ``halfcar.sources`` entry: ``method``,
    ``allow_flagged``) are in the order of :func:`parameter_sources`.
    """
    names = parameter_sources(spec)
    if len(paths) != len(names) or list(sources) != names:
        raise ValueError(f"{len(paths)} parameter files and sources {list(sources)} for the sweep's sources {names}")
    return {src: ride.select_parameters(xr.open_dataset(path), method=sources[src]["method"], fills=spec["fills"],
                                        tank=tank, allow_flagged=sources[src]["allow_flagged"], source=src)
            for src, path in zip(names, paths)}


def cases_per_chunk(n_fills: int, n_designs: int = 1) -> int:
    """Road cases simulated together: :data:`sloshride.vehicle.simulate.CALLABLE_CHUNK` scenarios, at least one case."""
    return max(1, simulate.CALLABLE_CHUNK // (n_designs * n_fills * len(SLOSH)))


def road_spec(road_class: str, seed: int, *, coherence: str | float) -> dict:
    """config.yaml ``roads`` entry of one road case (the form :func:`sloshride.stages.ride.road_tracks` reads)."""
    return {"type": "iso8608", "class": road_class, "seed": int(seed), "coherence": coherence}


def simulate_batch(params: xr.Dataset | Mapping[str, xr.Dataset], spec: Mapping, *, batch: int, tank: Tank,
                   vehicle: halfcar.VehicleParameters, hold: str, gravity_roll_stiffness: bool,
                   settle_band: float, tyre_contact: str, fixed_liquid_inertia: str) -> xr.Dataset:
    """Indicators of the road cases of batch `batch` of the sweep `spec`, over (road_case, fill, slosh).

    Parameters
    ----------
    params : xarray.Dataset or mapping
        Equivalent-model parameters at exactly ``spec["fills"]``, e.g. from
        :func:`sloshride.stages.ride.select_parameters`; with a list of
        sources, a mapping source -> Dataset in the list's order.
    spec : mapping
        One config.yaml ``sweep`` entry: ``fills``, ``road_classes``,
        ``speeds``, ``seeds``, ``coherence``, ``duration``, ``dt``, ``batches``
        and optionally ``vehicle`` (lists of vehicle parameter values).
    batch : int
        Batch index, ``0 <= batch < spec["batches"]``.
    tank, vehicle, hold, gravity_roll_stiffness, settle_band, tyre_contact, fixed_liquid_inertia
        As in the half-car stage (:func:`sloshride.stages.ride.simulate_stage`,
        :func:`sloshride.stages.ride.metrics_dataset`). The vehicle's own speed is
        not used: speed only builds the road, and each road case has its own.

    Returns
    -------
    xarray.Dataset
        Indicators over ``(road_case, design, fill, slosh)`` (slosh changes
        and the roll lag over ``(road_case, design, fill)``); ``road_case``
        is the index into :func:`road_cases`, with ``road_class``, ``speed``,
        ``seed`` as coordinates along it, ``design`` the index into
        :func:`sweep_points`, with the parameter source (for a list) and the
        varied vehicle parameters along it.
    """
    fills = np.asarray(spec["fills"], dtype=float)
    sources = by_source(params, spec)
    for src, p in sources.items():
        if not np.array_equal(p.fill.values, fills):
            raise ValueError(f"params of {src} have fills {list(p.fill.values)}; expected the sweep's fills "
                             f"{list(fills)}")
    cases = road_cases(spec)
    slices = batch_slices(len(cases), spec["batches"])
    if not isinstance(batch, int | np.integer) or not 0 <= batch < len(slices):
        raise ValueError(f"batch={batch!r} is not allowed; allowed: 0 .. {len(slices) - 1}")
    mine = list(range(len(cases)))[slices[batch]]
    duration, dt, coherence = float(spec["duration"]), float(spec["dt"]), spec["coherence"]
    time = time_grid(duration, dt)

    points = sweep_points(spec)
    liquids = {src: [ride.liquid_at(tank, f, p.sel(fill=f)) for f in fills] for src, p in sources.items()}
    per_case = [halfcar.build_system(dataclasses.replace(vehicle, **design), liquid, slosh=bool(s),
                                     gravity_roll_stiffness=gravity_roll_stiffness,
                                     fixed_liquid_inertia=fixed_liquid_inertia)
                for src, design in points for liquid in liquids[src] for s in SLOSH]
    chunk = cases_per_chunk(fills.size, len(points))

    def case_name(k: int) -> str:
        return f"case_{k}"

    def tracks(k: int) -> np.ndarray:
        road_class, speed, seed = cases[k]
        return ride.road_tracks(road_spec(road_class, seed, coherence=coherence), name=case_name(k),
                                speed=speed, duration=duration, dt=dt, track_width=vehicle.track_width)

    def chunk_cases(sl: slice) -> list[int]:  # a chunk holds whole road cases
        return mine[sl.start // len(per_case):sl.stop // len(per_case)]

    def road(sl: slice) -> np.ndarray:
        return np.repeat(np.stack([tracks(k) for k in chunk_cases(sl)]), len(per_case), axis=0)

    attrs: dict[str, dict] = {}

    def reduce(out: Mapping[str, np.ndarray], sl: slice) -> dict[str, np.ndarray]:
        shape = (len(chunk_cases(sl)), len(points), fills.size, len(SLOSH), time.size)  # scenario order
        hist = {name: out[name].reshape(shape) for name in ride.INDICATOR_INPUTS}
        static = out["static_tyre_load_left"].reshape(shape[:4])
        # every road of a sweep is ISO 8608: no bump, no settling time (settle_after=None)
        values = ride.indicators(hist, time, static_tyre_load=static,
                                 free_surface_width=tank.free_surface_width(fills)[None, None, :, None],
                                 settle_after=None, settle_band=settle_band)
        attrs.update({name: {"units": unit, "long_name": long_name} for name, (_, unit, long_name) in values.items()})
        return {name: v for name, (v, _, _) in values.items()}

    values = simulate.simulate(per_case * len(mine), road, dt, hold=hold,
                               outputs=[*ride.INDICATOR_INPUTS, "static_tyre_load_left"],
                               chunk_size=chunk * len(per_case), reduce=reduce, tyre_contact=tyre_contact)
    case_coords = {dim: ("road_case", [cases[k][i] for k in mine], COORD_ATTRS[dim])
                   for i, dim in enumerate(CASE_DIMS)}
    design_coords = {dim: ("design", [d[dim] for _, d in points], DESIGN_PARAMETERS[dim]) for dim in design_dims(spec)}
    design_coords.update({dim: ("design", [src for src, _ in points], SOURCE_ATTRS) for dim in source_dims(spec)})
    ds = xr.Dataset(coords={"road_case": ("road_case", mine, {"long_name": "index of the road case in the sweep"}),
                            **case_coords,
                            "design": ("design", np.arange(len(points)),
                                       {"long_name": "index of the sweep point (parameter source, vehicle design)"}),
                            **design_coords, "fill": fill_coord(fills),
                            "slosh": ("slosh", list(SLOSH), ride.SLOSH_ATTRS)})
    for name, v in values.items():
        ds[name] = (("road_case", "design", "fill", "slosh")[:v.ndim], v, attrs[name])
    return ds


def gather(batches: Sequence[xr.Dataset], spec: Mapping, *, params: xr.Dataset | Mapping[str, xr.Dataset],
           tank: Tank, attrs: Mapping) -> xr.Dataset:
    """The sweep over ``(fill, road_class, speed, seed, [parameter_source,] *vehicle parameters, slosh)``.

    Every road case must appear exactly once across `batches`. The
    equivalent-model parameters used (``params`` at the sweep's fills, per
    source as in :func:`simulate_batch`) and the liquid mass are stored per
    fill (and parameter source), as in the half-car stage.
    """
    cases = road_cases(spec)
    ds = xr.concat(list(batches), dim="road_case").sortby("road_case")
    if not np.array_equal(ds.road_case.values, np.arange(len(cases))):
        raise ValueError(f"batches hold road cases {list(ds.road_case.values)}; expected each of 0 .. "
                         f"{len(cases) - 1} once")
    grid = {"road_class": list(spec["road_classes"]), "speed": [float(v) for v in spec["speeds"]],
            "seed": [int(s) for s in spec["seeds"]]}
    for dim in CASE_DIMS:
        if list(ds[dim].values) != [c[CASE_DIMS.index(dim)] for c in cases]:
            raise ValueError(f"batches' {dim} coordinate does not match the sweep's road cases")
    ddims, points, sources = [*source_dims(spec), *design_dims(spec)], sweep_points(spec), by_source(params, spec)
    expected = {dim: [d[dim] for _, d in points] for dim in design_dims(spec)}
    expected.update({dim: [src for src, _ in points] for dim in source_dims(spec)})
    for dim in ddims:
        if list(ds[dim].values) != expected[dim]:
            raise ValueError(f"batches' {dim} coordinate does not match the sweep's points (source, design)")
    fills = np.asarray(spec["fills"], dtype=float)
    design_grid = {dim: [float(v) for v in spec["vehicle"][dim]] for dim in design_dims(spec)}
    design_grid.update({dim: parameter_sources(spec) for dim in source_dims(spec)})
    design_attrs = {**DESIGN_PARAMETERS, SOURCE_DIM: SOURCE_ATTRS}
    out = xr.Dataset(coords={"fill": fill_coord(fills),
                             **{dim: (dim, grid[dim], COORD_ATTRS[dim]) for dim in CASE_DIMS},
                             **{dim: (dim, design_grid[dim], design_attrs[dim]) for dim in ddims},
                             "slosh": ("slosh", list(SLOSH), ride.SLOSH_ATTRS)}, attrs=dict(attrs))
    dims = ("fill", *CASE_DIMS, *ddims, "slosh")
    head = tuple(len(grid[dim]) for dim in CASE_DIMS) + tuple(len(design_grid[dim]) for dim in ddims)
    for name, var in ds.data_vars.items():
        v = var.values.reshape(head + var.shape[2:])  # (class, speed, seed, *design, fill[, slosh])
        out[name] = (dims[:v.ndim], np.moveaxis(v, len(head), 0), dict(var.attrs))
    for var in ("sloshing_mass", "natural_frequency", "damping_ratio", "interpolated", "flagged_source"):
        values = np.stack([p[var].values for p in sources.values()], axis=-1)  # (fill, source)
        attrs_ = dict(next(iter(sources.values()))[var].attrs)
        out[f"equivalent_{var}"] = (("fill", *source_dims(spec)), values if source_dims(spec) else values[:, 0],
                                    attrs_)
    out["liquid_mass"] = ("fill", tank.liquid_mass(fills), {"units": "kg", "long_name": "liquid mass"})
    out.attrs.update(n_scenarios=scenario_count(spec),
                     scenario_order=f"({', '.join([*CASE_DIMS, *ddims, 'fill', 'slosh'])})")
    return out

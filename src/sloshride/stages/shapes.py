"""Shape comparison: tank cross-sections at the capacity and length of the configured tank, from theory.

For every `shapes.sections` entry (scaled to the tank's cross-section area when ``equal_area``) and fill:
the first-mode linear theory of :func:`sloshride.theory.section_fem.first_mode` (natural frequency, sloshing
mass fraction, heights, laminar damping estimate) and the exact level geometry of :mod:`sloshride.section`;
on the half-car (``halfcar.vehicle``) the quasi-static rollover threshold with the exact liquid shift
(:func:`sloshride.vehicle.rollover.static_rollover_threshold`, the rollover stage's ``exact`` model) and the
expected slosh change of the r.m.s. roll angle on the ISO 8608 road ``shapes.road`` (random-vibration theory,
:mod:`sloshride.vehicle.spectral`, as the expected stage) with each section's first-mode equivalent model.
Derivation and checks: docs/model/sections.md.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence

import numpy as np
import xarray as xr

from sloshride import results, section
from sloshride.slosh.equivalent import PARAMETERS
from sloshride.stages import expected
from sloshride.stages.rollover import or_nan
from sloshride.tank import Tank, tank_with_section
from sloshride.theory import modes, section_fem
from sloshride.vehicle import halfcar, rollover, spectral

#: Variables over (shape, fill): name -> (units, long_name).
VARIABLES = {
    "natural_frequency": ("rad/s", "first sloshing natural frequency (linear theory)"),
    "sloshing_mass_fraction": ("1", "first-mode sloshing mass / liquid mass (linear theory)"),
    "sloshing_height": ("m", "first-mode sloshing-mass height above the tank bottom O (wall pressure)"),
    "fixed_height": ("m", "fixed-mass height above O (quasi-static moment of the other modes)"),
    "damping_ratio_estimate": ("1", "laminar Stokes-layer damping ratio, first mode"),
    "liquid_mass": ("kg", "liquid mass"),
    "centroid_height": ("m", "liquid centroid height above O"),
    "free_surface_width": ("m", "free-surface width, all chambers"),
    "static_rollover_threshold": ("g", "quasi-static rollover threshold, exact liquid shift (steady lateral "
                                       "acceleration at which the inner wheel unloads, halfcar.vehicle)"),
    "roll_angle_rms_slosh_change": ("1", "relative change of the expected r.m.s. roll angle with slosh on "
                                         "(on / off - 1), first-mode equivalent model of this section's theory"),
}


@dataclasses.dataclass(frozen=True)
class HalfCar:
    """The half-car and road of the comparison's vehicle columns: ``halfcar.vehicle``, its two settings and the
    ISO 8608 road ``shapes.road`` (`road`: its name, `road_spec`: its ``roads`` entry), driven at
    ``vehicle.speed``."""

    vehicle: halfcar.VehicleParameters
    road: str
    road_spec: Mapping
    gravity_roll_stiffness: bool
    fixed_liquid_inertia: str

    @property
    def tracks(self) -> spectral.TwoTrackRoad:
        """The two-track road as the expected stage builds it (:func:`sloshride.stages.expected.expected_dataset`)."""
        return spectral.TwoTrackRoad(self.road_spec["class"], self.vehicle.speed,
                                     coherence=self.road_spec["coherence"], track_width=self.vehicle.track_width)

    def describe(self) -> str:
        spec = self.road_spec
        return (f"road {self.road} (ISO 8608 class {spec['class']}, {spec['coherence']} tracks) at "
                f"{self.vehicle.speed:g} m/s")


def config_problems(config: Mapping, source: str) -> list[str]:
    """``shapes.road`` must name an ISO 8608 entry of ``roads``; each ``shapes.cfd`` entry a compared section and a
    dataset of that section (for :func:`sloshride.config_checks.validate`)."""
    name, roads = config["shapes"]["road"], config["roads"]
    iso = [k for k, v in roads.items() if v.get("type") == "iso8608"]
    problems = [] if name in iso else [
        f"{source}: shapes.road = {name!r} is not an ISO 8608 entry (type: iso8608) of roads; allowed: "
        f"{', '.join(iso) or '(none: add one to roads)'}"]
    return problems + [f"{source}: {p}" for p in _cfd_problems(config)]


def _cfd_problems(config: Mapping) -> list[str]:
    cfd = config["shapes"].get("cfd", {})
    if not cfd:
        return []
    sections, datasets = config["shapes"]["sections"], config["datasets"]
    problems = []
    for shape, name in cfd.items():
        key = f"shapes.cfd.{shape}"
        if shape not in sections:
            problems.append(f"{key}: {shape!r} is not a key of shapes.sections; allowed: {', '.join(sections)}")
        elif name not in datasets:
            problems.append(f"{key} = {name!r} is not a key of datasets; allowed: {', '.join(datasets)}")
        else:
            try:
                ours = tank_with_section(config, shape, key=key)
                theirs = tank_with_section(config, datasets[name].get("section"), key=f"datasets.{name}.section")
            except ValueError as err:
                problems.append(str(err))
                continue
            if not same_section(ours, theirs):
                problems.append(f"{key} = {name!r}: the dataset's tank section (datasets.{name}.section = "
                                f"{datasets[name].get('section')!r}) is not the compared section {shape!r}")
    return problems


def same_section(a: Tank, b: Tank) -> bool:
    """True when two tanks have the same cross-section (shape, outline and walls to 1e-9 of the height)."""
    sa, sb = a.section, b.section
    tol = 1e-9 * max(sa.height, sb.height)
    oa, ob = sa.outline(), sb.outline()
    return (sa.shape == sb.shape and oa.shape == ob.shape and np.allclose(oa, ob, rtol=0, atol=tol)
            and len(sa.compartments) == len(sb.compartments)
            and np.allclose(sa.compartments, sb.compartments, rtol=0, atol=tol))


def static_threshold(tank: Tank, fill: float, car: HalfCar) -> float:
    """The rollover stage's quasi-static threshold (g) with the ``exact`` liquid of `tank` at `fill`
    (:func:`sloshride.vehicle.rollover.static_rollover_threshold`); NaN where the body has no answer."""
    liquid = rollover.liquid_model("exact", tank, fill)
    return or_nan(lambda: rollover.static_rollover_threshold(car.vehicle, liquid))


def equivalent_parameters(tank: Tank, fill: float, first: Mapping[str, float]) -> xr.Dataset:
    """The first-mode equivalent model of `tank` at `fill` from its section theory `first`
    (:func:`sloshride.theory.modes.section_parameters`), as a parameter Dataset over (fill,)."""
    return xr.Dataset({k: ("fill", [v], {"units": PARAMETERS[k][0]})
                       for k, v in modes.section_parameters(tank, first).items()}, coords={"fill": [float(fill)]})


def roll_slosh_change(params: xr.Dataset, fill: float, tank: Tank, car: HalfCar) -> float:
    """Expected r.m.s. roll angle with the slosh on over off, minus 1, at `fill` of `params`.

    The expected stage's functions: the half-car systems of :func:`sloshride.stages.expected.systems_at` and
    ``sigma^2 = int G_roll df`` of :func:`sloshride.vehicle.spectral.output_psd` (its ``roll_angle_rms``).
    """
    systems = expected.systems_at(params, fill, tank=tank, vehicle=car.vehicle,
                                  gravity_roll_stiffness=car.gravity_roll_stiffness,
                                  fixed_liquid_inertia=car.fixed_liquid_inertia)
    off, on = (np.sqrt(spectral.output_psd(s, car.tracks).variance("roll_angle")) for s in systems)
    return float(on / off - 1)


def section_tanks(sections: Mapping[str, Mapping], tank: Tank) -> dict[str, Tank]:
    """Each comparison entry as a Tank of the configured length and density (scaled to equal area)."""
    return {name: tank.with_section(entry) for name, entry in sections.items()}


def comparison(sections: Mapping[str, Mapping], tank: Tank, fills: Sequence[float], *, resolution: int,
               gravity: float, viscosity: float, car: HalfCar) -> xr.Dataset:
    """results/shapes/comparison.nc: the variables of :data:`VARIABLES` over (shape, fill) (vehicle columns on
    the half-car `car`)."""
    tanks = section_tanks(sections, tank)
    fills = np.asarray(sorted(fills), dtype=float)
    values = {name: np.zeros((len(tanks), fills.size)) for name in VARIABLES}
    for i, t in enumerate(tanks.values()):
        for j, fill in enumerate(fills):
            p = section_fem.first_mode(t.section, fill, gravity=gravity, viscosity=viscosity, resolution=resolution)
            mass = float(t.liquid_mass(fill))
            row = {"natural_frequency": p["natural_frequency"],
                   "sloshing_mass_fraction": p["sloshing_area"] / p["liquid_area"],
                   "sloshing_height": p["sloshing_height"], "fixed_height": p["fixed_height"],
                   "damping_ratio_estimate": p["damping_ratio"], "liquid_mass": mass,
                   "centroid_height": float(t.centroid_height(fill)),
                   "free_surface_width": float(t.free_surface_width(fill)),
                   "static_rollover_threshold": static_threshold(t, fill, car),
                   "roll_angle_rms_slosh_change": roll_slosh_change(equivalent_parameters(t, fill, p), fill, t, car)}
            for name in VARIABLES:
                values[name][i, j] = row[name]
    names = list(tanks)
    ds = xr.Dataset({name: (("shape", "fill"), values[name], {"units": u, "long_name": long})
                     for name, (u, long) in VARIABLES.items()},
                    coords={"shape": ("shape", names, {"long_name": "cross-section (a shapes.sections key)"}),
                            "fill": results.fill_coord(fills).assign_attrs(
                                long_name="fill level (liquid depth / section height)")})
    ds["section_height"] = ("shape", [t.section.height for t in tanks.values()],
                            {"units": "m", "long_name": "section height"})
    ds["section_width"] = ("shape", [np.subtract(*t.section.extent(0)[::-1]) for t in tanks.values()],
                           {"units": "m", "long_name": "section width"})
    ds["section_area"] = ("shape", [t.section.area for t in tanks.values()],
                          {"units": "m^2", "long_name": "cross-section area"})
    method = section_fem.provenance(section.circular(1.0), resolution=resolution)["method"]
    ds.attrs = results.provenance(
        dataset="theory", stage="shapes", dataset_config={"provenance": "theory", "description": method},
        settings={"resolution": int(resolution), "viscosity": float(viscosity), "fills": [float(f) for f in fills]})
    ds.attrs.update({
        "title": "sloshride shape comparison: tank cross-sections at equal capacity and length", "method": method,
        "sections": results.json_attr({k: section.comparison_block(v, float(ds.section_area[0]))
                                       for k, v in sections.items()}),
        "length_m": tank.length, "density_kg_m3": tank.density, "gravity_m_s2": float(gravity),
        "vehicle": results.json_attr(dataclasses.asdict(car.vehicle)),
        "road": results.json_attr({"name": car.road, **car.road_spec, "speed_m_s": car.vehicle.speed}),
        "halfcar_settings": results.json_attr({"gravity_roll_stiffness": car.gravity_roll_stiffness,
                                               "fixed_liquid_inertia": car.fixed_liquid_inertia})})
    ds["roll_angle_rms_slosh_change"].attrs.update(
        long_name=ds.roll_angle_rms_slosh_change.attrs["long_name"] + f", {car.describe()} (random-vibration theory)",
        conditions=car.describe())
    return ds


#: CFD columns over (shape, fill): name -> (units, long_name).
CFD_VARIABLES = {
    "cfd_natural_frequency": ("rad/s", "first sloshing natural frequency identified from the CFD moments "
                                       "(constrained method)"),
    "cfd_sloshing_mass_fraction": ("1", "sloshing mass / liquid mass identified from the CFD moments "
                                        "(constrained method)"),
}
#: The identification method whose parameters the CFD columns show.
CFD_METHOD = "constrained"


def with_cfd(ds: xr.Dataset, cfd: Mapping[str, xr.Dataset]) -> xr.Dataset:
    """`ds` with the :data:`CFD_VARIABLES` of the parameter datasets `cfd` (shape name -> results/parameters/
    <dataset>.nc): the :data:`CFD_METHOD` values at the comparison's fills the dataset has, where usable; NaN
    elsewhere (no dataset, another fill, a flagged fit). The datasets and their provenance go in ``cfd_datasets``."""
    out = ds.copy()
    values = {name: np.full((ds.shape.size, ds.fill.size), np.nan) for name in CFD_VARIABLES}
    for shape, params in cfd.items():
        p = params.sel(identification=CFD_METHOD)
        i = list(ds.shape.values).index(shape)
        for j, fill in enumerate(ds.fill.values):
            near = np.isclose(p.fill.values, fill, rtol=0, atol=1e-9)
            if near.any() and int(p.usable.values[near][0]):
                q = p.isel(fill=int(np.flatnonzero(near)[0]))
                values["cfd_natural_frequency"][i, j] = float(q.natural_frequency)
                values["cfd_sloshing_mass_fraction"][i, j] = float(q.sloshing_mass / q.liquid_mass)
    for name, (units, long_name) in CFD_VARIABLES.items():
        out[name] = (("shape", "fill"), values[name], {"units": units, "long_name": long_name})
    out.attrs["cfd_datasets"] = results.json_attr({
        shape: {"dataset": params.attrs.get("dataset"), "provenance": params.attrs.get("data_provenance"),
                "method": CFD_METHOD} for shape, params in cfd.items()})
    return out


def outlines(tanks: Mapping[str, Tank], n: int = 96) -> dict[str, tuple[np.ndarray, tuple[float, ...]]]:
    """Closed outline points (2, m) and wall positions of each tank's section, for the figure."""
    return {name: (t.section.outline(n), t.section.compartments) for name, t in tanks.items()}

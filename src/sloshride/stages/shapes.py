"""Shape comparison: tank cross-sections at the capacity and length of the configured tank, from theory.

For every `shapes.sections` entry (scaled to the tank's cross-section area when ``equal_area``) and fill:
the first-mode linear theory of :func:`sloshride.theory.section_fem.first_mode` (natural frequency, sloshing
mass fraction, heights, laminar damping estimate) and the exact level geometry of :mod:`sloshride.section`.
Columns still to come from the parallel stages (expected r.m.s. roll change on ISO 8608 class E, quasi-static
rollover threshold with the exact liquid shift) are not written here: see docs/model/sections.md.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import xarray as xr

from sloshride import results, section
from sloshride.tank import Tank
from sloshride.theory import section_fem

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
}


def section_tanks(sections: Mapping[str, Mapping], tank: Tank) -> dict[str, Tank]:
    """Each comparison entry as a Tank of the configured length and density (scaled to equal area)."""
    area = tank.section.area if not tank.circular else float(np.pi * tank.radius**2)
    out = {}
    for name, entry in sections.items():
        block = section.comparison_block(entry, area)
        out[name] = Tank(block.get("radius", tank.radius), tank.length, tank.density, **{
            k: block.get(k) for k in section.SECTION_KEYS if k != "radius"})
    return out


def comparison(sections: Mapping[str, Mapping], tank: Tank, fills: Sequence[float], *, resolution: int,
               gravity: float, viscosity: float) -> xr.Dataset:
    """results/shapes/comparison.nc: the variables of :data:`VARIABLES` over (shape, fill)."""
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
                   "free_surface_width": float(t.free_surface_width(fill))}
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
        "length_m": tank.length, "density_kg_m3": tank.density, "gravity_m_s2": float(gravity)})
    return ds


def outlines(tanks: Mapping[str, Tank], n: int = 96) -> dict[str, tuple[np.ndarray, tuple[float, ...]]]:
    """Closed outline points (2, m) and wall positions of each tank's section, for the figure."""
    return {name: (t.section.outline(n), t.section.compartments) for name, t in tanks.items()}

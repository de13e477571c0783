"""Expected random-road indicators of the half-car by random-vibration theory (:mod:`sloshride.vehicle.spectral`).

``results/halfcar/<source>_expected.nc`` over (fill, road, slosh) for every ISO 8608 road of ``roads:``, and
spectral maps over (fill, speed, slosh): expected r.m.s. values need no time stepping, so fine grids are cheap.
Every slosh change is ``on / off - 1``, as in :func:`sloshride.stages.ride.indicators`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import xarray as xr

from ..results import fill_coord, json_attr
from ..tank import Tank
from ..vehicle import halfcar, spectral
from . import ride

#: Indicators of which no slosh change is formed (slosh quantities and the lift-off estimates).
NO_SLOSH_CHANGE = ("slosh_displacement_rms", "tyre_lift_off_left", "tyre_lift_off_right", "lift_off_rate",
                   "lift_off")
#: Frequencies of the stored roll PSDs, Hz (the plot's range; the integrals use their own rule).
PSD_FREQUENCIES = np.logspace(-3.0, np.log10(20.0), 800)
SPEED_ATTRS = {"units": "m/s", "long_name": "travel speed"}
METHOD = ("random-vibration theory: sigma^2 = int_0^inf H(f) S(f) H(f)^H df with the two-track ISO 8608 "
          "cross-spectral matrix S (sloshride.vehicle.spectral), linear tyre; composite Gauss-Legendre rule "
          f"({spectral.PANEL_ORDER} nodes per panel, {spectral.PANELS_PER_DECADE} panels per decade, refined at every "
          f"resonance), relative error < {spectral.QUADRATURE_RTOL:g} (tested against the Lyapunov equation)")


def iso_roads(roads: Mapping[str, Mapping]) -> dict[str, Mapping]:
    """The ISO 8608 entries of config.yaml ``roads`` (bumps have no spectrum)."""
    return {name: spec for name, spec in roads.items() if spec.get("type") == "iso8608"}


def systems_at(params: xr.Dataset, fill: float, *, tank: Tank, vehicle: halfcar.VehicleParameters,
               gravity_roll_stiffness: bool, fixed_liquid_inertia: str) -> list[halfcar.HalfCarSystem]:
    """Half-car systems with the slosh off and on (:data:`sloshride.stages.ride.SLOSH` order) at `fill`."""
    liquid = ride.liquid_at(tank, fill, params.sel(fill=fill))
    return [halfcar.build_system(vehicle, liquid, slosh=bool(s), gravity_roll_stiffness=gravity_roll_stiffness,
                                 fixed_liquid_inertia=fixed_liquid_inertia) for s in ride.SLOSH]


def add_slosh_changes(ds: xr.Dataset) -> xr.Dataset:
    """``<name>_slosh_change = on / off - 1`` of every indicator not in :data:`NO_SLOSH_CHANGE`."""
    for name in [n for n in ds.data_vars if "slosh" in ds[n].dims and n not in NO_SLOSH_CHANGE]:
        v = ds[name]
        with np.errstate(divide="ignore", invalid="ignore"):
            change = v.sel(slosh=1, drop=True) / v.sel(slosh=0, drop=True) - 1
        ds[f"{name}_slosh_change"] = change.assign_attrs(
            units="1", long_name=f"relative change of {v.attrs['long_name']} with slosh on (on / off - 1)")
    return ds


def expected_dataset(params: xr.Dataset, *, tank: Tank, vehicle: halfcar.VehicleParameters,
                     roads: Mapping[str, Mapping], duration: float, gravity_roll_stiffness: bool,
                     fixed_liquid_inertia: str, attrs: Mapping) -> xr.Dataset:
    """Expected indicators (:func:`sloshride.vehicle.spectral.expected_indicators`) over (fill, road, slosh).

    `params` are the equivalent-model parameters at the fills (:func:`sloshride.stages.ride.select_parameters`);
    `duration` is the record length of the peak and lift-off estimates (``halfcar.duration``).
    """
    named = iso_roads(roads)
    if not named:
        raise ValueError(f"roads has no ISO 8608 entry (type: iso8608) to take expected values on; roads: "
                         f"{', '.join(roads)}")
    fills = params.fill.values
    values: dict[str, np.ndarray] = {}
    meta: dict[str, tuple[str, str]] = {}
    psd = np.empty((fills.size, len(named), len(ride.SLOSH), PSD_FREQUENCIES.size))
    for i, fill in enumerate(fills):
        systems = systems_at(params, fill, tank=tank, vehicle=vehicle, gravity_roll_stiffness=gravity_roll_stiffness,
                             fixed_liquid_inertia=fixed_liquid_inertia)
        for j, spec in enumerate(named.values()):
            tracks = spectral.TwoTrackRoad(spec["class"], vehicle.speed, coherence=spec["coherence"],
                                           track_width=vehicle.track_width)
            for k, sys_ in enumerate(systems):
                psd[i, j, k] = spectral.psd_at(sys_, tracks, PSD_FREQUENCIES)["roll_angle"]
                for name, (v, unit, long_name) in spectral.expected_indicators(sys_, tracks, duration=duration).items():
                    values.setdefault(name, np.full((fills.size, len(named), len(systems)), np.nan))[i, j, k] = v
                    meta[name] = (unit, long_name)
    dims = ("fill", "road", "slosh")
    ds = xr.Dataset({name: (dims, v, {"units": meta[name][0], "long_name": "expected " + meta[name][1]})
                     for name, v in values.items()},
                    coords={"fill": fill_coord(fills), "road": ("road", list(named), {"long_name": "road profile"}),
                            "slosh": ("slosh", list(ride.SLOSH), ride.SLOSH_ATTRS), "frequency": PSD_FREQUENCIES},
                    attrs=dict(attrs))
    ds["slosh_displacement_rms"][:, :, 0] = 0.0  # no slosh coordinate with the slosh off
    ds = add_slosh_changes(ds)
    ds["roll_angle_psd"] = (("fill", "road", "slosh", "frequency"), psd,
                            {"units": "rad^2/Hz", "long_name": "one-sided PSD of the roll angle"})
    ds["frequency"].attrs.update(units="Hz", long_name="frequency")
    ds["road_class"] = ("road", [spec["class"] for spec in named.values()], {"long_name": "ISO 8608 road class"})
    ds["road_coherence"] = ("road", [str(spec["coherence"]) for spec in named.values()],
                            {"long_name": "left/right track coherence model"})
    _equivalent(ds, params)
    ds.attrs.update(method=METHOD, speed=vehicle.speed, record_duration=duration,
                    lift_off_rate_cutoff=f"{spectral.ISO8608_N_MAX} cycles/m (ISO 8608 upper band limit)",
                    tyre_contact="linear (the spectral theory; lift-off as Gaussian estimates)")
    return ds


def speed_map(params: xr.Dataset, *, tank: Tank, vehicle: halfcar.VehicleParameters, road_class: str,
              coherence: str | float, speeds: Sequence[float], gravity_roll_stiffness: bool,
              fixed_liquid_inertia: str, attrs: Mapping) -> xr.Dataset:
    """Expected r.m.s. indicators and their slosh changes over (fill, speed, slosh) on one ISO 8608 road.

    One frequency response per fill and slosh state serves every speed
    (:func:`sloshride.vehicle.spectral.variances_over_speeds`).
    """
    fills, speeds = params.fill.values, np.asarray(speeds, dtype=float)
    values: dict[str, np.ndarray] = {}
    meta: dict[str, tuple[str, str]] = {}
    for i, fill in enumerate(fills):
        systems = systems_at(params, fill, tank=tank, vehicle=vehicle, gravity_roll_stiffness=gravity_roll_stiffness,
                             fixed_liquid_inertia=fixed_liquid_inertia)
        for k, sys_ in enumerate(systems):
            var = spectral.variances_over_speeds(sys_, road_class, speeds, coherence=coherence,
                                                 track_width=vehicle.track_width)
            for name, (v, unit, long_name) in spectral.rms_indicators(var, sys_.static_tyre_load[0]).items():
                values.setdefault(name, np.full((fills.size, speeds.size, len(systems)), np.nan))[i, :, k] = v
                meta[name] = (unit, long_name)
    dims = ("fill", "speed", "slosh")
    ds = xr.Dataset({name: (dims, v, {"units": meta[name][0], "long_name": "expected " + meta[name][1]})
                     for name, v in values.items()},
                    coords={"fill": fill_coord(fills), "speed": ("speed", speeds, SPEED_ATTRS),
                            "slosh": ("slosh", list(ride.SLOSH), ride.SLOSH_ATTRS)}, attrs=dict(attrs))
    ds["slosh_displacement_rms"][:, :, 0] = 0.0
    ds = add_slosh_changes(ds)
    _equivalent(ds, params)
    ds.attrs.update(method=METHOD, road=json_attr({"class": road_class, "coherence": coherence}))
    return ds


def grid_fills(params: xr.Dataset, *, method: str, fills: Sequence[float], allow_flagged: bool) -> list[float]:
    """The `fills` inside the identified range of `method` whose bracketing identified fills are usable
    (or all of them with `allow_flagged`): the fills a continuous curve may show."""
    p = params.sel({"identification": method})
    known, usable = p.fill.values, p.usable.values.astype(bool)
    out = []
    for f in fills:
        if not known.min() - 1e-9 <= f <= known.max() + 1e-9:
            continue
        hi = int(np.clip(np.searchsorted(known, f - 1e-9), 0, known.size - 1))
        lo = hi if np.isclose(known[hi], f, atol=1e-9) else max(hi - 1, 0)
        if allow_flagged or (usable[lo] and usable[hi]):
            out.append(float(f))
    return out


def _equivalent(ds: xr.Dataset, params: xr.Dataset) -> None:
    """The equivalent-model parameters used, per fill (as in the half-car stage)."""
    for var in ("sloshing_mass", "natural_frequency", "damping_ratio", "interpolated", "flagged_source"):
        ds[f"equivalent_{var}"] = ("fill", params[var].values, dict(params[var].attrs))


def curves_dataset(params: xr.Dataset, *, tank: Tank, vehicle: halfcar.VehicleParameters,
                   roads: Mapping[str, Mapping], speeds: Sequence[float], gravity_roll_stiffness: bool,
                   fixed_liquid_inertia: str, attrs: Mapping) -> xr.Dataset:
    """:func:`speed_map` of every ISO 8608 road of `roads`, over (fill, speed, road, slosh)."""
    named = iso_roads(roads)
    maps = [speed_map(params, tank=tank, vehicle=vehicle, road_class=spec["class"], coherence=spec["coherence"],
                      speeds=speeds, gravity_roll_stiffness=gravity_roll_stiffness,
                      fixed_liquid_inertia=fixed_liquid_inertia, attrs=attrs).drop_attrs(deep=False)
            .expand_dims(road=[name]) for name, spec in named.items()]
    ds = xr.concat(maps, dim="road")
    for name in [n for n in ds.data_vars if n.startswith("equivalent_")]:  # per fill, the same on every road
        ds[name] = ds[name].isel(road=0, drop=True)
    ds["road"].attrs["long_name"] = "road profile"
    ds.attrs.update(dict(attrs), method=METHOD, tyre_contact="linear")
    return ds


def map_fills(params: xr.Dataset, *, method: str, step: float, allow_flagged: bool) -> list[float]:
    """Fills every `step` across the identified range of `method`, those a curve may show (:func:`grid_fills`)."""
    known = params.sel({"identification": method}).fill.values
    fills = np.round(np.arange(known.min(), known.max() + step / 2, step), 6)
    return grid_fills(params, method=method, fills=[float(f) for f in fills if f <= known.max() + 1e-9],
                      allow_flagged=allow_flagged)

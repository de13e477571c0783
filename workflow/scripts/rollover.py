"""Roll stability of one parameter source: quasi-static and dynamic thresholds, histories at threshold."""

import xarray as xr

from sloshride import results, runlog
from sloshride.stages import rollover
from sloshride.tank import Tank
from sloshride.vehicle import halfcar


def main(parameters: str, thresholds: str, histories: str, *, name: str, source: dict, settings: dict,
         manoeuvres: dict, halfcar_settings: dict, static_fills: list, tank: dict, roads: dict) -> None:
    p = xr.open_dataset(parameters)
    attrs = dict(p.attrs)
    attrs.update(stage="rollover", parameter_source=f"{name} ({source['method']})",
                 settings=results.json_attr({"rollover": settings, "manoeuvres": manoeuvres,
                                             "halfcar": halfcar_settings, "roads": roads}))
    ds, h = rollover.rollover_stage(
        p, source=name, method=source["method"], allow_flagged=source["allow_flagged"], tank=Tank(**tank),
        vehicle=halfcar.VehicleParameters.from_config(halfcar_settings["vehicle"]), static_fills=static_fills,
        fills=settings["fills"], slopes=settings["slopes"], specs=manoeuvres, settings=settings,
        gravity_roll_stiffness=halfcar_settings["gravity_roll_stiffness"],
        fixed_liquid_inertia=halfcar_settings["fixed_liquid_inertia"], attrs=attrs, roads=roads)
    results.write_netcdf(ds, thresholds)
    results.write_netcdf(h, histories)


if __name__ == "__main__":
    runlog.configure(snakemake.log[0])  # noqa: F821
    main(snakemake.input.parameters, snakemake.output.thresholds, snakemake.output.histories,  # noqa: F821
         name=snakemake.wildcards.source, source=snakemake.params.source,  # noqa: F821
         settings=snakemake.params.settings, manoeuvres=snakemake.params.manoeuvres,  # noqa: F821
         halfcar_settings={k: getattr(snakemake.params, k)  # noqa: F821
                           for k in ("vehicle", "gravity_roll_stiffness", "fixed_liquid_inertia")},
         static_fills=snakemake.params.static_fills, tank=snakemake.params.tank,  # noqa: F821
         roads=snakemake.params.roads)  # noqa: F821

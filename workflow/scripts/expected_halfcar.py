"""Expected random-road indicators of one parameter source by random-vibration theory; curves over fill; figures."""

import xarray as xr

from sloshride import results, runlog
from sloshride.plotting import spectral as plots
from sloshride.stages import expected, ride
from sloshride.tank import Tank
from sloshride.vehicle import halfcar

#: The halfcar config keys this job reads (rule expected_halfcar passes each as its own param).
SETTINGS = ("fills", "record_duration", "gravity_roll_stiffness", "fixed_liquid_inertia", "vehicle",
            "expected_speeds")


def main(parameters: str, out: dict, *, name: str, source: dict, settings: dict, roads: dict, tank: dict,
         grid_fills: list) -> None:
    tank_ = Tank(**tank)
    params = xr.open_dataset(parameters)
    common = dict(tank=tank_, vehicle=halfcar.VehicleParameters.from_config(settings["vehicle"]),
                  gravity_roll_stiffness=settings["gravity_roll_stiffness"],
                  fixed_liquid_inertia=settings["fixed_liquid_inertia"])
    attrs = dict(params.attrs, stage="halfcar_expected", parameter_source=f"{name} ({source['method']})",
                 settings=results.json_attr({"halfcar": settings, "roads": roads}))

    def select(fills):
        return ride.select_parameters(params, method=source["method"], fills=fills, tank=tank_,
                                      allow_flagged=source["allow_flagged"], source=name)

    ds = expected.expected_dataset(select(settings["fills"]), roads=roads, duration=settings["record_duration"],
                                   attrs=attrs, **common)
    fills = expected.grid_fills(params, method=source["method"], fills=grid_fills,
                                allow_flagged=source["allow_flagged"])
    curves = expected.curves_dataset(select(fills), roads=roads, speeds=settings["expected_speeds"], attrs=attrs,
                                     **common)
    results.write_netcdf(ds, out["expected"])
    results.write_netcdf(curves, out["curves"])
    plots.slosh_change_curves(curves).savefig(out["curves_figure"], dpi=120)
    plots.roll_psd(ds).savefig(out["psd_figure"], dpi=120)


if __name__ == "__main__":
    runlog.configure(snakemake.log[0])  # noqa: F821
    main(snakemake.input.parameters, dict(snakemake.output), name=snakemake.wildcards.source,  # noqa: F821
         source=snakemake.params.source, settings={k: getattr(snakemake.params, k) for k in SETTINGS},  # noqa: F821
         roads=snakemake.params.roads, tank=snakemake.params.tank, grid_fills=snakemake.params.grid_fills)  # noqa: F821

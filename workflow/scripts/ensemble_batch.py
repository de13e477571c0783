"""One batch of a half-car Monte-Carlo ensemble: per-record indicators of a slice of the seeds, every ISO road."""

import xarray as xr

from sloshride import results, runlog
from sloshride.stages import ensemble, ride
from sloshride.tank import Tank
from sloshride.vehicle import halfcar

#: The halfcar config keys this job reads (the rule passes each as its own param).
SETTINGS = ("fills", "vehicle", "hold", "gravity_roll_stiffness", "fixed_liquid_inertia", "tyre_contact",
            "settle_band", "ensemble")


def main(parameters: str, output: str, *, name: str, batch: int, source: dict, settings: dict, roads: dict,
         tank: dict) -> None:
    tank_ = Tank(**tank)
    p = ride.select_parameters(xr.open_dataset(parameters), method=source["method"], fills=settings["fills"],
                               tank=tank_, allow_flagged=source["allow_flagged"], source=name)
    ds = ensemble.simulate_records(p, batch=batch, source=name, tank=tank_,
                                   vehicle=halfcar.VehicleParameters.from_config(settings["vehicle"]), roads=roads,
                                   settings=settings["ensemble"], hold=settings["hold"],
                                   gravity_roll_stiffness=settings["gravity_roll_stiffness"],
                                   settle_band=settings["settle_band"], tyre_contact=settings["tyre_contact"],
                                   fixed_liquid_inertia=settings["fixed_liquid_inertia"])
    ds.attrs.update(stage="halfcar_ensemble_batch", batch=batch, parameter_source=f"{name} ({source['method']})",
                    settings=results.json_attr({"halfcar": settings, "roads": roads}))
    results.write_netcdf(ds, output)


if __name__ == "__main__":
    runlog.configure(snakemake.log[0])  # noqa: F821
    main(snakemake.input.parameters, snakemake.output[0], name=snakemake.wildcards.source,  # noqa: F821
         batch=int(snakemake.wildcards.batch), source=snakemake.params.source,  # noqa: F821
         settings={k: getattr(snakemake.params, k) for k in SETTINGS}, roads=snakemake.params.roads,  # noqa: F821
         tank=snakemake.params.tank)  # noqa: F821

"""One batch of a ride sweep: results/sweep/<name>/batch_<b>.nc, the indicators of a slice of its road cases."""

import json
import logging

from sloshride import results, runlog
from sloshride.stages import sweep
from sloshride.tank import Tank
from sloshride.vehicle import halfcar

log = logging.getLogger(__name__)

#: The halfcar config keys this stage reads (the rule passes each as its own param).
SETTINGS = ("vehicle", "hold", "gravity_roll_stiffness", "fixed_liquid_inertia", "tyre_contact", "settle_band")


def main(parameters: list[str], output: str, *, name: str, batch: int, spec: dict, sources: dict, settings: dict,
         tank: dict) -> None:
    tank_ = Tank(**tank)
    p = sweep.select_sources(parameters, spec, sources=sources, tank=tank_)
    ds = sweep.simulate_batch(p, spec, batch=batch, tank=tank_,
                              vehicle=halfcar.VehicleParameters.from_config(settings["vehicle"]), hold=settings["hold"],
                              gravity_roll_stiffness=settings["gravity_roll_stiffness"],
                              settle_band=settings["settle_band"], tyre_contact=settings["tyre_contact"],
                              fixed_liquid_inertia=settings["fixed_liquid_inertia"])
    ds.attrs.update(title=f"sloshride sweep {name}, batch {batch} of {spec['batches']} (gathered into "
                          f"results/sweep/{name}.nc)", stage="sweep", sweep=name, batch=batch,
                    parameter_source=", ".join(sources),
                    settings=json.dumps({"sweep": spec, "halfcar": settings}, sort_keys=True, default=str))
    log.info("sweep %s batch %d: road cases %d..%d, %d scenarios", name, batch, ds.road_case.values[0],
             ds.road_case.values[-1], ds.road_case.size * ds.design.size * ds.fill.size * ds.slosh.size)
    results.write_netcdf(ds, output)


if __name__ == "__main__":
    runlog.configure(snakemake.log[0])  # noqa: F821
    main(list(snakemake.input.parameters), snakemake.output[0], name=snakemake.wildcards.name,  # noqa: F821
         batch=int(snakemake.wildcards.batch), spec=snakemake.params.spec,  # noqa: F821
         sources=snakemake.params.sources, settings={k: getattr(snakemake.params, k) for k in SETTINGS},  # noqa: F821
         tank=snakemake.params.tank)  # noqa: F821

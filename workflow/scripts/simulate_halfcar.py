"""Simulate every fill x road x slosh scenario of one parameter source; write histories, metrics, figure."""

import logging

import xarray as xr

from sloshride import results, runlog
from sloshride.plotting import halfcar as plots
from sloshride.stages import ride
from sloshride.tank import Tank
from sloshride.vehicle import halfcar

log = logging.getLogger(__name__)

#: The halfcar config keys this stage reads (rule simulate_halfcar passes each as its own param).
SETTINGS = ("fills", "duration", "dt", "hold", "gravity_roll_stiffness", "fixed_liquid_inertia", "tyre_contact",
            "settle_band", "vehicle")


def main(parameters: str, histories: str, metrics: str, figure: str, *, name: str, source: dict, settings: dict,
         roads: dict, tank: dict) -> None:
    tank_ = Tank(**tank)
    p = ride.select_parameters(xr.open_dataset(parameters), method=source["method"], fills=settings["fills"],
                               tank=tank_, allow_flagged=source["allow_flagged"], source=name)
    if p.flagged_source.any():
        log.warning("%s: flagged parameters used at fills %s (allow_flagged)", name,
                    list(p.fill.values[p.flagged_source.values.astype(bool)]))
    attrs = dict(p.attrs)
    attrs.update(stage="halfcar", parameter_source=f"{name} ({source['method']})",
                 settings=results.json_attr({"halfcar": settings, "roads": roads}))
    vehicle = halfcar.VehicleParameters.from_config(settings["vehicle"])
    h = ride.simulate_stage(p, tank=tank_, vehicle=vehicle, roads=roads, duration=settings["duration"],
                            dt=settings["dt"], hold=settings["hold"],
                            gravity_roll_stiffness=settings["gravity_roll_stiffness"], attrs=attrs,
                            tyre_contact=settings["tyre_contact"],
                            fixed_liquid_inertia=settings["fixed_liquid_inertia"])
    m = ride.metrics_dataset(h, roads=roads, speed=vehicle.speed, settle_band=settings["settle_band"])
    results.write_netcdf(h, histories)
    results.write_netcdf(m, metrics)
    plots.metrics_against_fill(m).savefig(figure, dpi=120)


if __name__ == "__main__":
    runlog.configure(snakemake.log[0])  # noqa: F821
    main(snakemake.input.parameters, snakemake.output.histories, snakemake.output.metrics,  # noqa: F821
         snakemake.output.figure, name=snakemake.wildcards.source, source=snakemake.params.source,  # noqa: F821
         settings={k: getattr(snakemake.params, k) for k in SETTINGS}, roads=snakemake.params.roads,  # noqa: F821
         tank=snakemake.params.tank)  # noqa: F821

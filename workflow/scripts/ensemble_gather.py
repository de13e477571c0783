"""Gather a half-car Monte-Carlo ensemble's batches into results/halfcar/<source>_ensemble.nc (means, 95 % CIs)."""

import xarray as xr

from sloshride import results, runlog
from sloshride.stages import ensemble


def main(batches: list[str], parameters: str, output: str, *, name: str, settings: dict, tyre_contact: str) -> None:
    records = ensemble.gather([xr.open_dataset(b) for b in batches], seeds=settings["seeds"])
    attrs = {**xr.open_dataset(parameters).attrs, **records.attrs}
    attrs.update(title=f"sloshride half-car Monte-Carlo ensemble: parameter source {name}", stage="halfcar_ensemble",
                 record_duration=settings["duration"], dt=settings["dt"], unilateral_seeds=settings["unilateral_seeds"],
                 method=(f"paired Monte-Carlo: seeds 1..{settings['seeds']}, records of {settings['duration']:g} s at "
                         f"dt = {settings['dt']:g} s, each driven with the slosh off and on (common random numbers); "
                         f"linear tyre on every record, {tyre_contact} tyre also on {settings['unilateral_seeds']} "
                         "of them (two-level mean, sloshride.stages.ensemble)"))
    attrs.pop("batch", None)
    results.write_netcdf(ensemble.statistics(records, attrs=attrs), output)


if __name__ == "__main__":
    runlog.configure(snakemake.log[0])  # noqa: F821
    main(list(snakemake.input.batches), snakemake.input.parameters, snakemake.output[0],  # noqa: F821
         name=snakemake.wildcards.source,  # noqa: F821
         settings=snakemake.params.ensemble, tyre_contact=snakemake.params.tyre_contact)  # noqa: F821

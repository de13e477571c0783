"""Linear sloshing theory over fill: results/theory/modes.nc (dims fill, mode)."""

from sloshride import results, runlog
from sloshride.tank import Tank
from sloshride.theory import modes as theory

#: The `theory` config keys this stage reads (the rule passes each as its own param).
SETTINGS = ("n_modes", "resolution", "viscosity")


def main(output: str, *, fills: list[float], settings: dict, tank: dict) -> None:
    ds = theory.theory_dataset(fills, Tank(**tank), n_modes=settings["n_modes"], resolution=settings["resolution"],
                               viscosity=settings["viscosity"])
    ds.attrs.update(stage="theory", settings=results.json_attr(settings), data_provenance="theory")
    results.write_netcdf(ds, output)


if __name__ == "__main__":
    runlog.configure(snakemake.log[0])  # noqa: F821
    main(snakemake.output[0], fills=snakemake.params.fills,  # noqa: F821
         settings={k: getattr(snakemake.params, k) for k in SETTINGS},  # noqa: F821
         tank=snakemake.params.tank)  # noqa: F821

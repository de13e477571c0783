"""Linear sloshing theory over fill: results/theory/modes.nc (dims fill, mode)."""

from sloshride import results, runlog
from sloshride.tank import Tank
from sloshride.theory import section_theory

#: The `theory` config keys this stage reads (the rule passes each as its own param), and shapes.resolution
#: (`section_resolution`), used and recorded for a non-circular tank only.
SETTINGS = ("n_modes", "resolution", "viscosity", "section_resolution")


def main(output: str, *, fills: list[float], settings: dict, tank: dict) -> None:
    tank_ = Tank(**tank)
    ds = section_theory.tank_theory_dataset(fills, tank_, **settings)
    used = {k: v for k, v in settings.items() if k != "section_resolution" or not tank_.circular}
    ds.attrs.update(stage="theory", settings=results.json_attr(used), data_provenance="theory")
    results.write_netcdf(ds, output)


if __name__ == "__main__":
    runlog.configure(snakemake.log[0])  # noqa: F821
    main(snakemake.output[0], fills=snakemake.params.fills,  # noqa: F821
         settings={k: getattr(snakemake.params, k) for k in SETTINGS},  # noqa: F821
         tank=snakemake.params.tank)  # noqa: F821

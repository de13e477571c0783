"""First-mode equivalent model from linear theory as a parameter source: results/parameters/theory.nc."""

from sloshride import results, runlog
from sloshride.slosh import equivalent
from sloshride.stages import extraction
from sloshride.tank import Tank
from sloshride.theory import modes as theory

#: The `theory` config keys this stage reads (the rule passes each as its own param).
SETTINGS = ("resolution", "viscosity")


def main(output: str, *, fills: list[float], settings: dict, tank: dict) -> None:
    tank_ = Tank(**tank)
    p = theory.first_mode_parameters(fills, tank_, resolution=settings["resolution"], viscosity=settings["viscosity"])
    rows = []
    for fill in p.fill.values:
        values = {k: float(p[k].sel(fill=fill)) for k in equivalent.PARAMETERS}
        rows.append((values, {}, equivalent.physical_flags(values, float(tank_.liquid_mass(fill)), 2 * tank_.radius)))
    attrs = results.provenance(dataset="theory", stage="parameters", settings=settings, dataset_config={
        "provenance": "theory", "description": f"{p.attrs['title']}: {p.attrs['method']}"})
    results.write_netcdf(extraction.assemble_parameters({"theory": rows}, p.fill.values, tank=tank_, attrs=attrs),
                         output)


if __name__ == "__main__":
    runlog.configure(snakemake.log[0])  # noqa: F821
    main(snakemake.output[0], fills=snakemake.params.fills,  # noqa: F821
         settings={k: getattr(snakemake.params, k) for k in SETTINGS},  # noqa: F821
         tank=snakemake.params.tank)  # noqa: F821

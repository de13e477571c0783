"""First-mode equivalent model from linear theory as a parameter source: results/parameters/theory.nc, or
theory_<section>.nc for the section of a dataset (rule section_theory_parameters)."""

import numpy as np

from sloshride import results, runlog
from sloshride.slosh import equivalent
from sloshride.stages import extraction
from sloshride.tank import Tank
from sloshride.theory import modes as theory

#: The `theory` config keys this stage reads (the rule passes each as its own param), and shapes.resolution
#: (`section_resolution`), used and recorded for a non-circular section only.
SETTINGS = ("resolution", "viscosity", "section_resolution")


def main(output: str, *, fills: list[float], settings: dict, tank: dict) -> None:
    tank_ = Tank(**tank)
    p = theory.first_mode_parameters(fills, tank_, resolution=settings["resolution"], viscosity=settings["viscosity"],
                                     section_resolution=settings["section_resolution"])
    settings = {k: v for k, v in settings.items() if k != "section_resolution" or not tank_.circular}
    # the circle's h0 = R, h1 < R lie in the tank; another section's h0 is the quasi-static moment's equivalent
    # height, above the section at low fill (docs/model/sections.md), so only its sign is checked there
    height_max = tank_.section.height if tank_.circular else np.inf
    rows = []
    for fill in p.fill.values:
        values = {k: float(p[k].sel(fill=fill)) for k in equivalent.PARAMETERS}
        rows.append((values, {}, equivalent.physical_flags(values, float(tank_.liquid_mass(fill)), height_max)))
    name = "theory" if tank_.circular else f"theory of the {tank_.section.shape} section"
    attrs = results.provenance(dataset=name, stage="parameters", settings=settings, dataset_config={
        "provenance": "theory", "description": f"{p.attrs['title']}: {p.attrs['method']}"})
    results.write_netcdf(extraction.assemble_parameters({"theory": rows}, p.fill.values, tank=tank_, attrs=attrs),
                         output)


if __name__ == "__main__":
    runlog.configure(snakemake.log[0])  # noqa: F821
    main(snakemake.output[0], fills=snakemake.params.fills,  # noqa: F821
         settings={k: getattr(snakemake.params, k) for k in SETTINGS},  # noqa: F821
         tank=snakemake.params.tank)  # noqa: F821

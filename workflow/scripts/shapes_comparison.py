"""results/shapes/comparison.nc and its figure: tank cross-sections compared at equal capacity, from theory."""

from sloshride import results, runlog
from sloshride.plotting import shapes as plots
from sloshride.stages import shapes
from sloshride.tank import Tank
from sloshride.theory import modes


def main(output: str, figure: str, *, sections: dict, tank: dict, fills: list[float], resolution: int,
         viscosity: float) -> None:
    tank_ = Tank(**tank)
    ds = shapes.comparison(sections, tank_, fills, resolution=resolution, gravity=modes.GRAVITY, viscosity=viscosity)
    results.write_netcdf(ds, output)
    fig = plots.comparison_figure(ds, shapes.outlines(shapes.section_tanks(sections, tank_)))
    fig.savefig(figure, dpi=150)


if __name__ == "__main__":
    runlog.configure(snakemake.log[0])  # noqa: F821
    main(snakemake.output.data, snakemake.output.figure, **snakemake.params)  # noqa: F821

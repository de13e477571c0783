"""results/shapes/comparison.nc and its figure: tank cross-sections compared at equal capacity, from theory, with
the parameters identified from the CFD datasets of `shapes.cfd` beside it."""

import xarray as xr

from sloshride import results, runlog
from sloshride.plotting import shapes as plots
from sloshride.stages import shapes
from sloshride.tank import Tank
from sloshride.theory import modes
from sloshride.vehicle import halfcar


def main(output: str, figure: str, *, cfd_files: list[str], cfd_shapes: list[str], sections: dict, tank: dict,
         fills: list[float], resolution: int, viscosity: float, vehicle: dict, road: str, road_spec: dict,
         gravity_roll_stiffness: bool, fixed_liquid_inertia: str) -> None:
    tank_ = Tank(**tank)
    car = shapes.HalfCar(halfcar.VehicleParameters.from_config(vehicle), road, road_spec,
                         gravity_roll_stiffness=gravity_roll_stiffness, fixed_liquid_inertia=fixed_liquid_inertia)
    ds = shapes.comparison(sections, tank_, fills, resolution=resolution, gravity=modes.GRAVITY, viscosity=viscosity,
                           car=car)
    ds = shapes.with_cfd(ds, {s: xr.open_dataset(f) for s, f in zip(cfd_shapes, cfd_files, strict=True)})
    results.write_netcdf(ds, output)
    fig = plots.comparison_figure(ds, shapes.outlines(shapes.section_tanks(sections, tank_)))
    fig.savefig(figure, dpi=150)


if __name__ == "__main__":
    runlog.configure(snakemake.log[0])  # noqa: F821
    main(snakemake.output.data, snakemake.output.figure, cfd_files=list(snakemake.input.cfd),  # noqa: F821
         **snakemake.params)  # noqa: F821

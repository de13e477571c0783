"""Design maps of a gathered ride sweep: results/sweep/<name>/map_<indicator>.png."""

import xarray as xr

from sloshride import runlog
from sloshride.plotting import sweep as plots


def main(sweep_nc: str, outputs: dict[str, str], *, name: str) -> None:
    ds = xr.open_dataset(sweep_nc)
    for variable, (stem, *_) in plots.MAPS.items():
        plots.design_map(ds, variable, sweep=name).savefig(outputs[stem], dpi=100)


if __name__ == "__main__":
    runlog.configure(snakemake.log[0])  # noqa: F821
    main(snakemake.input[0], dict(snakemake.output.items()), name=snakemake.wildcards.name)  # noqa: F821

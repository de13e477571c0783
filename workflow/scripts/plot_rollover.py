"""Figures of one source's rollover results: threshold curve, dynamic thresholds, histories at threshold."""

import xarray as xr

from sloshride import runlog
from sloshride.plotting import rollover as plots


def main(thresholds: str, histories: str, static_png: str, dynamic_png: str, histories_png: str) -> None:
    ds, h = xr.open_dataset(thresholds), xr.open_dataset(histories)
    plots.threshold_against_fill(ds).savefig(static_png, dpi=110)
    plots.dynamic_against_fill(ds).savefig(dynamic_png, dpi=110)
    plots.histories_at_threshold(h).savefig(histories_png, dpi=110)


if __name__ == "__main__":
    runlog.configure(snakemake.log[0])  # noqa: F821
    main(snakemake.input.thresholds, snakemake.input.histories, snakemake.output.static,  # noqa: F821
         snakemake.output.dynamic, snakemake.output.histories)  # noqa: F821

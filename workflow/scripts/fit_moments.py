"""Fit Eq. 9 to every fill's free decay: results/fit/<dataset>.nc and the overlay figure."""

import xarray as xr

from sloshride import results, runlog
from sloshride.plotting import fit as fit_plots
from sloshride.stages import extraction

#: The `fit` config keys this stage reads (rule fit_moments passes each as its own param).
FIT_SETTINGS = ("method", "loss", "ftol", "xtol", "max_nfev", "min_r2")


def main(moments: str, fit_out: str, figure: str, *, spec: dict, fit: dict) -> None:
    ds = xr.open_dataset(moments)
    options = {k: fit[k] for k in ("method", "loss", "ftol", "xtol", "max_nfev")}
    fits = extraction.fit_dataset(ds, t0=extraction.fit_origin(ds, spec), options=options, min_r2=fit["min_r2"])
    fits.attrs.update(stage="fit", settings=results.json_attr(fit))
    results.write_netcdf(fits, fit_out)
    fit_plots.overlays(ds, fits).savefig(figure, dpi=120)


if __name__ == "__main__":
    runlog.configure(snakemake.log[0])  # noqa: F821
    main(snakemake.input.moments, snakemake.output.fit, snakemake.output.figure,  # noqa: F821
         spec=snakemake.params.spec, fit={k: getattr(snakemake.params, k) for k in FIT_SETTINGS})  # noqa: F821

"""Equivalent-model parameters by each method, the Table 4 audit and the parameter figure."""

import xarray as xr

from sloshride import results, runlog
from sloshride.plotting import fit as fit_plots
from sloshride.stages import extraction
from sloshride.tank import Tank

#: The `equivalent` config keys this stage reads (rule extract_parameters passes each as its own param).
EQUIVALENT_SETTINGS = ("methods", "loss", "max_nfev", "max_dt", "heights")


def main(moments: str, fit: str, table4: str, table3: str, out: str, audit: str, figure: str, *,
         tank: dict, spec: dict, equivalent: dict, min_r2: float) -> None:
    ds, fits = xr.open_dataset(moments), xr.open_dataset(fit)
    params = extraction.parameters_dataset(
        ds, fits, tank=Tank(**tank), spec=None if extraction.is_free_decay(ds) else spec, methods=equivalent["methods"],
        options={"loss": equivalent["loss"], "max_nfev": equivalent["max_nfev"]}, min_r2=min_r2,
        max_dt=equivalent["max_dt"], heights=equivalent["heights"])
    params.attrs.update(stage="parameters",
                        settings=results.json_attr({"tank": tank, "equivalent": equivalent, "min_r2": min_r2}))
    results.write_netcdf(params, out)
    t4 = extraction.paper_table(table4)
    extraction.audit_table(params, t4).to_csv(audit, index=False, float_format="%.6g")
    fit_plots.parameters(params, t4, extraction.paper_table(table3)).savefig(figure, dpi=120)


if __name__ == "__main__":
    runlog.configure(snakemake.log[0])  # noqa: F821
    main(snakemake.input.moments, snakemake.input.fit, snakemake.input.table4,  # noqa: F821
         snakemake.input.table3, snakemake.output.parameters, snakemake.output.audit,  # noqa: F821
         snakemake.output.figure, tank=snakemake.params.tank, spec=snakemake.params.spec,  # noqa: F821
         equivalent={k: getattr(snakemake.params, k) for k in EQUIVALENT_SETTINGS},  # noqa: F821
         min_r2=snakemake.params.min_r2)  # noqa: F821

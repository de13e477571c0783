"""One-page validation summary of a dataset: every check, pass/fail, the data used, what could not run."""

from pathlib import Path

import xarray as xr

from sloshride import runlog
from sloshride.stages import validation_bench, validation_equivalent, validation_summary


def main(equivalent: str, bench: list[str], output: str, *, name: str, dataset: dict, thresholds: dict,
         specs: dict) -> None:
    eq = xr.open_dataset(equivalent)
    checks, notes, not_run = [], [], []
    if bench:
        surface = xr.open_dataset(bench[0])
        checks += validation_bench.bench_checks(surface, thresholds["bench"])
        notes += validation_bench.linear_theory_notes(surface)
    elif "surfaces" in dataset or "bench" in dataset:  # has_surface_check: a tank with compartment walls
        not_run.append(("free-surface correlation (bench test, Eq. 13, Table 6)",
                        f"the tank of dataset `{name}` has compartment walls: the free-surface reference (the forced "
                        "linear response) is built for a section of one chamber only in this version; the "
                        "dataset's free surfaces are kept, not compared."))
    else:
        not_run.append(("free-surface correlation (bench test, Eq. 13, Table 6)",
                        f"dataset `{name}` has neither `surfaces` (CFD free-surface CSVs) nor `bench` (measured "
                        "traces) in config.yaml. The paper's bench traces are not public, so its Table 6 "
                        "(data/paper/table6_correlation.csv) is not recomputed here."))
    checks += validation_equivalent.equivalent_checks(eq, thresholds["equivalent"])
    notes += validation_equivalent.equivalent_notes(eq, specs)
    for exc in eq.excitation.values:
        if not int(eq.data_available.sel(excitation=exc)):
            not_run.append((f"equivalent model vs moments, {exc}",
                            f"dataset `{name}` has no {exc} moment files (datasets.{name}.excitations = "
                            f"{list(dataset['excitations'])}); results/validation/{name}/equivalent_{exc}.png "
                            "shows the models' predictions without data."))
    Path(output).write_text(validation_summary.summary_markdown(dataset=name, dataset_config=dataset, checks=checks,
                                                                not_run=not_run, thresholds=thresholds,
                                                                notes=notes))


if __name__ == "__main__":
    runlog.configure(snakemake.log[0])  # noqa: F821
    p = snakemake.params  # noqa: F821
    main(snakemake.input.equivalent, list(snakemake.input.bench), snakemake.output[0],  # noqa: F821
         name=snakemake.wildcards.dataset, dataset=p.dataset, thresholds=p.thresholds,  # noqa: F821
         specs=p.specs)

"""The paper's Table 4 as a parameter file, results/parameters/paper_table4.nc (values as printed, flagged)."""

from sloshride import results, runlog
from sloshride.stages import extraction
from sloshride.tank import Tank


def main(table4: str, output: str, *, tank: dict) -> None:
    attrs = results.provenance(
        dataset="paper_table4", stage="parameters", settings={"tank": tank},
        dataset_config={"provenance": "paper", "description": "the paper's Table 4, copied as printed"})
    ds = extraction.table4_parameters(extraction.paper_table(table4), tank=Tank(**tank), attrs=attrs)
    results.write_netcdf(ds, output)


if __name__ == "__main__":
    runlog.configure(snakemake.log[0])  # noqa: F821
    main(snakemake.input.table4, snakemake.output[0], tank=snakemake.params.tank)  # noqa: F821

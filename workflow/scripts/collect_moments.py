"""Read the raw moment files of one dataset into results/moments/<dataset>.nc (dims fill, time)."""

from sloshride import results, runlog
from sloshride.stages import extraction


def main(paths: list[str], output: str, *, name: str, fills: list[float], dataset: dict, excitation: str,
         axis_height: float) -> None:
    attrs = results.provenance(dataset=name, dataset_config=dataset, stage="moments",
                               settings={"excitation": excitation, "fills": fills})
    options = extraction.reading_options(dataset, excitation=excitation, fills=fills, axis_height=axis_height)
    ds = extraction.collect_moments(paths, fills, attrs=attrs, resample_dt=dataset["resample_dt"], **options)
    ds.attrs["excitation"] = excitation
    results.write_netcdf(ds, output)


if __name__ == "__main__":
    runlog.configure(snakemake.log[0])  # noqa: F821
    main(list(snakemake.input), snakemake.output[0], name=snakemake.wildcards.dataset,  # noqa: F821
         fills=snakemake.params.fills, dataset=snakemake.params.dataset,  # noqa: F821
         excitation=snakemake.params.excitation, axis_height=snakemake.params.axis_height)  # noqa: F821

"""Free-surface check (the paper's bench test): results/validation/bench_<dataset>.nc and its two figures."""

from sloshride import results, runlog
from sloshride.io import surfaces as bench_traces
from sloshride.plotting import validation as plots
from sloshride.stages import extraction, validation_bench
from sloshride.stages.validation_summary import PROVENANCE_LABELS
from sloshride.tank import Tank

#: The validation.bench and theory config keys this stage reads (rule validation_bench passes each as a param).
SETTINGS = ("grid_points", "min_coverage", "min_correlation", "figure_fills")
THEORY_SETTINGS = ("n_modes", "resolution", "viscosity", "section_resolution")


def main(table6: str, output: str, table_figure: str, curves_figure: str, *, name: str, dataset: dict,
         fills: list[float], excitation: str, spec: dict, settings: dict, monitor_times: list[float],
         theory: dict, tank: dict) -> None:
    tank_ = Tank(**tank)
    read = {"tank": tank_, "monitor_times": monitor_times, "min_coverage": settings["min_coverage"],
            "excitation": excitation, "fills": fills}
    if "surfaces" not in dataset and "bench" not in dataset:
        raise ValueError(f"dataset {name!r} has neither `surfaces` nor `bench`: no free-surface check")
    theory_curves = None
    if "surfaces" not in dataset or "bench" not in dataset:
        theory_curves = validation_bench.linear_theory_curves(
            fills, tank_, spec, monitor_times=monitor_times, n_points=settings["grid_points"], **theory)
    theory_label = (f"{validation_bench.LINEAR_THEORY} (forced linear response, {theory['n_modes']} modes, "
                    "Stokes-layer damping)")
    if "surfaces" in dataset:
        simulated = bench_traces.read_pattern(dataset["surfaces"], **read)
        kind = PROVENANCE_LABELS.get(dataset["provenance"], dataset["provenance"])
        simulated_label = f"{kind} surfaces of dataset {name}"
    else:
        simulated, simulated_label = theory_curves, theory_label
    if "bench" in dataset:
        reference = bench_traces.read_pattern(dataset["bench"], **read)
        reference_label = f"reference: bench traces ({dataset['bench']})"
    else:
        reference, reference_label = theory_curves, f"reference: {theory_label}"
    attrs = results.provenance(dataset=name, dataset_config=dataset, stage="validation (free surface)",
                               settings={"bench": settings, "monitoring_times": monitor_times, "spec": spec})
    ds = validation_bench.bench_dataset(simulated, reference, tank=tank_, n_points=settings["grid_points"],
                                        simulated_label=simulated_label, reference_label=reference_label,
                                        excitation_name=excitation, attrs=attrs)
    results.write_netcdf(ds, output)
    paper = extraction.paper_table(table6)
    plots.correlation_tables(ds, paper, threshold=settings["min_correlation"]).savefig(table_figure, dpi=120)
    shown = [f for f in settings["figure_fills"] if f in ds.fill.values] or list(ds.fill.values)
    plots.surface_overlays(ds, fills=shown).savefig(curves_figure, dpi=110)


if __name__ == "__main__":
    runlog.configure(snakemake.log[0])  # noqa: F821
    p = snakemake.params  # noqa: F821
    main(snakemake.input.table6, snakemake.output.result, snakemake.output.table,  # noqa: F821
         snakemake.output.curves, name=snakemake.wildcards.dataset, dataset=p.dataset, fills=p.fills,  # noqa: F821
         excitation=p.excitation, spec=p.spec, settings={k: getattr(p, k) for k in SETTINGS},
         monitor_times=p.monitor_times, theory={k: getattr(p, k) for k in THEORY_SETTINGS}, tank=p.tank)

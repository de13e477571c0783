"""Theory against every identified parameter set: frequency and sloshing-mass ratio against fill, mode shapes."""

import numpy as np
import xarray as xr

from sloshride import runlog
from sloshride.plotting import theory as plots
from sloshride.stages import extraction


def overlays(parameter_files: list[str], table3: list[str]) -> tuple[dict, dict]:
    """Legend label -> (fills, values) of natural frequency and m1/m from each parameter file and Table 3 (the
    paper's circular tank: `table3` is empty for another)."""
    freq, mass = {}, {}
    for path in table3:
        t3 = extraction.paper_table(path)
        freq["paper Table 3 (sqrt(B^2 + C^2))"] = (t3.fill.values, np.hypot(t3.B, t3.C).values)
    for path in parameter_files:
        p = xr.open_dataset(path)
        for method in p.identification.values:
            q = p.sel({"identification": method})
            label = (f"sloshride fit of dataset {p.attrs.get('dataset')} ({p.attrs.get('data_provenance')}), "
                     f"method {method}" + (" (flagged)" if not q.usable.all() else ""))
            if p.attrs.get("dataset") == "paper_table4":
                label = "paper Table 4 (sqrt(k1/m1))"
            freq[label] = (q.fill.values, q.natural_frequency.values)
            mass[label.replace("sqrt(k1/m1)", "m1/m")] = (q.fill.values, (q.sloshing_mass / q.liquid_mass).values)
    return freq, mass


def main(modes: str, parameter_files: list[str], table3: list[str], out_freq: str, out_mass: str,
         out_shapes: str) -> None:
    theory = xr.open_dataset(modes)
    freq, mass = overlays(parameter_files, table3)
    plots.plot_frequency_vs_fill(theory, modes=(1, 2), overlays=freq).savefig(out_freq, dpi=120)
    plots.plot_mass_ratio_vs_fill(theory, overlays=mass).savefig(out_mass, dpi=120)
    fill = float(theory.fill.values[np.argmin(np.abs(theory.fill.values - 0.5))])
    plots.plot_surface_shapes(theory, fill=fill).savefig(out_shapes, dpi=120)


if __name__ == "__main__":
    runlog.configure(snakemake.log[0])  # noqa: F821
    main(snakemake.input.modes, list(snakemake.input.parameters), list(snakemake.input.table3),  # noqa: F821
         snakemake.output.frequency, snakemake.output.mass, snakemake.output.shapes)  # noqa: F821

"""Write one SYNTHETIC moment file (Fluent report format) reconstructed from the paper's Table 3.

Input: the Table 3 CSV. Output: results/synthetic/<dataset>/<excitation>/fill_<fill>.out.
"""

import logging

from sloshride import runlog
from sloshride.io import write_fluent_out
from sloshride.slosh import synthetic
from sloshride.stages import extraction

log = logging.getLogger(__name__)


def main(table: str, output: str, *, fill: float, spec: dict, synthetic_settings: dict, description: str) -> None:
    rows = extraction.paper_table(table)
    match = rows[(rows.fill - fill).abs() < 1e-9]
    if match.empty:
        raise ValueError(f"{table}: no row for fill {fill}; the table has fills {list(rows.fill)}. "
                         "A synthetic dataset can only have the fills its table gives.")
    coeffs = match.iloc[0][["A", "B", "C", "D"]].astype(float).to_dict()
    time, moment, phi0 = synthetic.reconstruct_moment(
        coeffs, fill=fill, spec=spec, dt=synthetic_settings["dt"], end_time=synthetic_settings["end_time"],
        noise_fraction=synthetic_settings["noise_fraction"], seed=synthetic_settings["seed"])
    title = (f"SYNTHETIC (not CFD, not measured): reconstructed from {table}, fill {fill:.3f}, Eq. 9 with "
             f"t0 = {time[0]:g} s, phi0 = {phi0:.6f} rad, noise {synthetic_settings['noise_fraction']:g} x peak, "
             f"seed {synthetic_settings['seed']}")
    write_fluent_out(output, time, moment, title=title)
    log.info("wrote %s (%d samples, phi0 = %.4f rad)", output, time.size, phi0)


if __name__ == "__main__":
    runlog.configure(snakemake.log[0])  # noqa: F821
    main(snakemake.input.table, snakemake.output[0], fill=snakemake.params.fill,  # noqa: F821
         spec=snakemake.params.spec, synthetic_settings=snakemake.params.synthetic,  # noqa: F821
         description=snakemake.params.description)  # noqa: F821

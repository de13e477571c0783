# Config overlay that regenerates this linear check (needs OpenFOAM): snakemake -j2 cfd --configfile <this file>,
# then copy results/cfd/openfoam_circular_compartments_small here. docs/model/cfd.md, "Any section".
fills: [0.1, 0.3, 0.5, 0.7, 0.9]  # coupled.fills (0.1, 0.5, 0.9) must stay among them
excitations:
  step: {type: step, acceleration: 1.0, duration: 0.1}
cfd:
  section: circular_compartments
  output_dir: results/cfd/openfoam_circular_compartments_small
  work_dir: results/cfd_cases_compartments
  excitations: [step]

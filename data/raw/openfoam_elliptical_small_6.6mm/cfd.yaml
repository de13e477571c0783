# Config overlay that regenerates this linear check (needs OpenFOAM): snakemake -j2 cfd --configfile <this file>,
# then copy results/cfd/openfoam_elliptical_small_6.6mm here. docs/model/cfd.md, "Any section".
fills: [0.1, 0.3, 0.5, 0.7, 0.9]  # coupled.fills (0.1, 0.5, 0.9) must stay among them
excitations:
  step: {type: step, acceleration: 1.0, duration: 0.1}
cfd:
  section: elliptical
  output_dir: results/cfd/openfoam_elliptical_small_6.6mm
  work_dir: results/cfd_cases_fine
  excitations: [step]
  settings:
    cell_size: 0.0066

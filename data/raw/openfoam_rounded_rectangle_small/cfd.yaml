# Config overlay that regenerates this linear check (needs OpenFOAM and gmsh): snakemake -j2 cfd --configfile <this
# file>, then copy results/cfd/openfoam_rounded_rectangle_small here. docs/model/cfd.md, "Any section".
fills: [0.1, 0.3, 0.5, 0.7, 0.9]
excitations:
  step: {type: step, acceleration: 1.0, duration: 0.1}
cfd:
  section: rounded_rectangle
  output_dir: results/cfd/openfoam_rounded_rectangle_small
  work_dir: results/cfd_cases_rounded_rectangle
  excitations: [step]

# Config overlay that regenerates this dataset (needs OpenFOAM): snakemake -j2 cfd --configfile <this file>,
# then copy results/cfd/openfoam_elliptical here. docs/model/cfd.md, "Any section".
cfd:
  section: elliptical
  output_dir: results/cfd/openfoam_elliptical
  work_dir: results/cfd_cases_elliptical

# Config overlay that regenerates this linear check (needs OpenFOAM and gmsh): snakemake -j2 cfd --configfile <this
# file>, then copy results/cfd/openfoam_sump_polygon_small here. docs/model/cfd.md, "Any section".
# The section: a user's polygon with a sump (not convex) and an off-centre compartment wall, scaled like every
# shapes.sections entry to the cross-section area of `tank` (the paper's tank: pi 0.3^2 m^2).
fills: [0.1, 0.3, 0.5, 0.7, 0.9]
excitations:
  step: {type: step, acceleration: 1.0, duration: 0.1}
shapes:
  sections:  # an overlay replaces the whole mapping: the four default entries are repeated (shapes.cfd names two)
    circular: {shape: circular}
    elliptical: {shape: elliptical, width: 1.6, height: 1.0}
    rounded_rectangle: {shape: rounded_rectangle, width: 1.6, height: 1.0, corner_radius: 0.25}
    circular_compartments: {shape: circular, compartments: [0.0]}
    sump_polygon:
      shape: polygon
      vertices: [[-0.8, 0.3], [-0.4, 0.3], [-0.4, 0.0], [0.4, 0.0], [0.4, 0.3], [0.8, 0.3], [0.8, 1.0], [-0.8, 1.0]]
      compartments: [0.15]
cfd:
  section: sump_polygon
  output_dir: results/cfd/openfoam_sump_polygon_small
  work_dir: results/cfd_cases_sump_polygon
  excitations: [step]

# An elliptical tank through the whole pipeline (tests/test_pipeline_section.py): tests/config/test.yaml with each
# top-level block below replacing its own (conftest.config_with). The tank is the ellipse of shapes.sections
# (width / height 1.6) at the capacity of the paper's tank (a b = 0.3^2 m^2), the section of the committed CFD
# dataset openfoam_elliptical; the paper's circular-tank sources (paper_table4, the synthetic `paper` dataset) and
# the coupled CFD reference do not apply to it (sloshride.config_checks refuses them).
dataset: openfoam_elliptical
datasets:
  openfoam_elliptical:
    description: >-
      OpenFOAM v1912 interFoam 2D simulations of the elliptical section (width / height 1.6, the paper tank's
      capacity) made by this pipeline's `snakemake cfd`; see data/raw/openfoam_elliptical/PROVENANCE.md.
    provenance: cfd
    section: elliptical
    moments: data/raw/openfoam_elliptical/{excitation}/fill_{fill}.dat
    surfaces: data/raw/openfoam_elliptical/{excitation}/surface_{fill}.csv
    format: openfoam
    time_column: time
    moment_column: total_x
    moment_sign: -1.0
    resample_dt: 0.005
    excitations: [step, harmonic]
tank: {shape: elliptical, width: 0.7589466384404111, height: 0.4743416490252569, length: 1.0, density: 1000.0}
halfcar:
  sources:
    theory: {method: theory}
    openfoam_elliptical: {method: constrained}
  fills: [0.1, 0.5]
  duration: 4.0
  dt: 0.002
  hold: foh
  gravity_roll_stiffness: true
  settle_band: 0.05
  figure_fill: 0.5
  ensemble: {seeds: 3, duration: 4.0, dt: 0.004, batches: 1}
  expected: {speeds: [1.4, 2.8], map: {fill_step: 0.1, speed_count: 4}}
drain:
  source: theory
  window: 2.0
  segment: 0.5
  output_dt: 0.01
  scenarios:
    short: {initial_fill: 0.5, final_fill: 0.4, flow_rate: 300.0, road: iso_E, speed: 1.4}
validation: {equivalent: {sources: [theory]}}
sweep:
  tiny:
    source: theory
    fills: [0.1, 0.5]
    road_classes: [E]
    speeds: [1.4]
    seeds: [1]
    coherence: isotropic
    duration: 2.0
    dt: 0.004
    batches: 1
shapes: {fills: [0.25, 0.5], cfd: {elliptical: openfoam_elliptical}}

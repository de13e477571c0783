# Small configuration for the pipeline test and CI: two fills, the synthetic paper dataset.
dataset: paper
datasets:
  paper:
    description: SYNTHETIC reconstruction of the paper's moments from its Table 3 (test configuration).
    provenance: synthetic
    moments: results/synthetic/paper/{excitation}/fill_{fill}.out
    format: fluent-out
    excitations: [step]
    synthetic: {table: data/paper/table3_coefficients.csv, dt: 0.01, end_time: 3.0, noise_fraction: 0.02, seed: 1}
tank: {radius: 0.3, length: 1.0, density: 1000.0}
fills: [0.1, 0.5]
excitations:
  step: {type: step, acceleration: 5.0, duration: 0.1}
  harmonic: {type: harmonic, amplitude: 0.02, frequency: 4.0}
fit: {excitation: step, method: least_squares, loss: soft_l1, ftol: 1.0e-6, xtol: 1.0e-6, max_nfev: 600, min_r2: 0.95}
equivalent: {methods: [paper, constrained], loss: linear, max_nfev: 2000, max_dt: 0.001, heights: circular}
halfcar:
  sources:
    paper_table4: {method: paper_table4, allow_flagged: true}
    theory: {method: theory}
  fills: [0.1, 0.5]
  duration: 4.0
  dt: 0.002
  hold: foh
  gravity_roll_stiffness: true
  settle_band: 0.05
  figure_fill: 0.5
  ensemble: {seeds: 3, duration: 4.0, dt: 0.004, batches: 1}   # a few short records: the machinery, not the numbers
  expected: {speeds: [1.4, 2.8], map: {fill_step: 0.1, speed_count: 4}}   # a coarse spectral map
roads:
  bump: {type: bump, shape: cosine, height: 0.05, length: 0.5, left_start: 0.5, right_start: 1.0}
  iso_E: {type: iso8608, class: E, seed: 1, coherence: isotropic}
drain:
  source: paper_table4
  window: 2.0
  segment: 0.5
  output_dt: 0.01
  scenarios:
    short: {initial_fill: 0.5, final_fill: 0.4, flow_rate: 300.0, road: iso_E, speed: 1.4}
theory:
  n_modes: 2
  resolution: 4
  viscosity: 1.0e-6
  grid: {start: 0.1, stop: 0.5, step: 0.2}
# A tiny ride sweep (seconds; run by the pipeline fixture, tests/conftest.py) whose design maps the report test
# checks: two parameter sources (a list: the dimension parameter_source), 2 fills x 2 classes x 2 speeds x 2 seeds.
sweep:
  tiny:
    source: [paper_table4, theory]
    fills: [0.1, 0.5]
    road_classes: [C, E]
    speeds: [1.4, 2.8]
    seeds: [1, 2]
    coherence: isotropic
    duration: 2.0
    dt: 0.004
    batches: 1
# Roll stability (cheap): the dynamic thresholds at one fill, three manoeuvres, a coarse step and tolerance.
rollover: {fills: [0.5], slopes: [10.0], dt: 0.01, settle: 2.0, tolerance: 0.005}
manoeuvres:
  steady_ramp: {type: steady_ramp, duration: 10.0}
  path_change: {type: path_change}
  headland_turn: {type: headland_turn}

# the shape comparison at two fills only (the default compares eleven)
shapes: {fills: [0.25, 0.5]}

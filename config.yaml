# sloshride configuration. Every key is described (with its allowed values and default) in
# workflow/schemas/config.schema.yaml; unknown keys are errors. Fills are fractions: liquid depth / tank height.

# Dataset the default run (`snakemake -j2`) uses; a key of `datasets` below.
dataset: openfoam

datasets:
  paper:
    description: >-
      SYNTHETIC reconstruction of the paper's Fluent moment histories from its Table 3 (Eq. 9 free decay
      after the 0.1 s step, origin t0 = 0.1 s, phi0 from the step's end state, 0.01 s step to 5 s, seeded noise).
      Not CFD output and not measured.
    provenance: synthetic
    moments: results/synthetic/paper/{excitation}/fill_{fill}.out
    format: fluent-out
    time_column: flow-time
    moment_column: moment-1
    moment_sign: 1.0
    excitations: [step]
    synthetic:
      table: data/paper/table3_coefficients.csv
      dt: 0.01
      end_time: 5.0
      noise_fraction: 0.02
      seed: 20240607

  openfoam:
    description: >-
      OpenFOAM v1912 interFoam (VOF, laminar) 2D simulations of the tank cross-section made by this pipeline's
      `snakemake cfd` stage: geometric scale 20 (dynamic similarity), 10 mm cells (3456), 5 s, step (Eq. 14)
      and 4 Hz harmonic (Eq. 15) excitations; see data/raw/openfoam/PROVENANCE.md and docs/model/cfd.md.
    provenance: cfd
    moments: data/raw/openfoam/{excitation}/fill_{fill}.dat
    surfaces: data/raw/openfoam/{excitation}/surface_{fill}.csv
    format: openfoam
    time_column: time
    moment_column: total_x
    moment_sign: -1.0       # OpenFOAM M_x = -h F_y; sloshride's tipping moment is -total_x
    resample_dt: 0.005      # s; adaptive solver steps interpolated onto a grid that holds the step's end (0.1 s)
    excitations: [step, harmonic]

  openfoam_elliptical:
    description: >-
      OpenFOAM v1912 interFoam (VOF, laminar) 2D simulations of the elliptical section of shapes.sections
      (width / height 1.6, the capacity and length of `tank`) made by `snakemake cfd` with cfd.section = elliptical:
      the circle's O-grid mapped onto the ellipse (transformPoints), scale 20, 3456 cells, 5 s, step (Eq. 14) and
      4 Hz harmonic (Eq. 15); see data/raw/openfoam_elliptical/PROVENANCE.md and docs/model/cfd.md.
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

tank:
  radius: 0.3      # m, Table 1
  length: 1.0      # m, Table 1
  density: 1000.0  # kg/m^3, water

fills: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]

excitations:
  step:            # Eq. 14 / Table 1
    type: step
    acceleration: 5.0   # m/s^2
    duration: 0.1       # s
  harmonic:        # Eq. 15: v = 0.16 pi cos(8 pi t) -> 0.02 m at 4 Hz. Table 1 says 2 Hz; Eq. 12 agrees with 8 pi t.
    type: harmonic
    amplitude: 0.02     # m
    frequency: 4.0      # Hz

# Eq. 9 fit: the paper's Table 2 (MATLAB Curve Fitting) mapped onto lmfit / scipy least_squares.
fit:
  excitation: step        # the free decay after this excitation is fitted
  method: least_squares   # Table 2 "Trust-Region" -> scipy least_squares (trf)
  loss: soft_l1           # Table 2 "Robust: LAR" -> smooth L1 loss
  ftol: 1.0e-6            # TolFun
  xtol: 1.0e-6            # TolX
  max_nfev: 600           # MaxFunEvals
  min_r2: 0.95            # below this a fit is flagged poor and not used

equivalent:
  methods: [paper, constrained]
  loss: linear            # the constrained fit's loss (plain least squares)
  max_nfev: 2000
  max_dt: 0.001           # s, simulation step of the constrained fit
  heights: circular       # constrained fit: h0 = R, h1 = R - g/omega^2 (circular wall); `free` fits both heights

# Validation (paper Section 3). Free surface (Eq. 13, Table 6): only for datasets with `surfaces` (CFD free-surface
# CSVs) or `bench` (measured traces, data/raw/bench/README.md); against linear theory where one of them is missing.
# Equivalent model vs moments (Figs. 11-12): every dataset, where it has moments of the excitation.
validation:
  monitoring_times: [0.3, 0.6, 0.9, 1.2, 1.5, 1.8]   # s, Table 6
  bench:
    excitation: harmonic     # the paper's bench was driven harmonically (Eq. 12)
    grid_points: 201         # common grid over the overlap of two curves (finer than 41 CFD lines or a digitised trace)
    min_coverage: 0.6        # a curve must span 60 % of the still free-surface width
    min_correlation: 0.85    # the paper's criterion
    max_peak_error: 0.2      # |peak-height error| <= 0.2 x reference wave height
    min_wave_height: 0.002   # m; flatter reference curves are not assessed (about 4 camera pixels over 0.6 m)
    figure_fills: [0.1, 0.5, 0.9]   # the paper's Fig. 9
  equivalent:
    excitations: [step, harmonic]   # Eqs. 14 and 15
    sources: [theory, paper_table4] # compared besides the dataset's own methods
    dt: 0.001                # s, the paper's Simulink step
    end_time: 5.0            # s, the paper's 5000 steps
    max_nrmse: 0.1           # on a sinusoid: R^2 = 0.92, a 28 % amplitude or 16 deg phase error alone
    min_correlation: 0.85    # the paper's criterion, applied to the moments
    max_peak_error: 0.2      # |relative peak |M| error|
    max_lag_fraction: 0.05   # |lag| <= 1/20 period (18 deg: alone NRMSE ~ 0.11, the NRMSE limit)

# Half-car ride stage (paper Section 4). One run per parameter source: results/halfcar/<source>.nc.
halfcar:
  sources:                 # results/parameters/<source>.nc and the method in it
    theory:                # linear potential-flow theory (physically consistent, independent of any fit)
      method: theory
      allow_flagged: false
    openfoam:              # identified from this pipeline's OpenFOAM moments (constrained fit, circular-wall heights)
      method: constrained
      allow_flagged: false
    paper_table4:          # the paper's own Table 4, as printed (flagged: h1 outside the tank at 10-20 %, xi > 1 at 90 %)
      method: paper_table4
      allow_flagged: true
  fills: [0.1, 0.5, 0.9]   # between identified fills the parameters are interpolated (PCHIP) and flagged
  duration: 20.0           # s
  dt: 0.001                # s, the paper's step
  hold: foh                # road held linearly between samples (exact for the discretised road)
  gravity_roll_stiffness: true   # weight of the raised masses destabilises roll; false = the paper's Eqs. 16-21
  fixed_liquid_inertia: point_mass   # fixed mass m0 as a point at h0 (m0 R^2: what the CFD shows); proportional = (m0/m) J
  tyre_contact: unilateral # tyres carry load only in compression (wheel lift-off); linear = a tyre that can pull
  settle_band: 0.05        # roll settling band after the bump, fraction of the peak
  figure_fill: 0.9         # fill of the slosh on/off figures (Figs. 18-19)
  # vehicle: the paper's Table 7 (units corrected) by default. Its defaults, units and meanings are written once,
  # in the schema's halfcar.vehicle block (workflow/schemas/config.schema.yaml); print them as YAML with
  # `sloshride defaults halfcar.vehicle`. Set here only what differs, e.g.
  #   vehicle:
  #     sprung_mass: 150.0           # kg, the frame's share (sprung_mass_mode: frame_plus_liquid)
  #     suspension_damping: 800.0    # N s/m, each side

roads:
  bump:                    # Fig. 17 gives no numbers: 5 cm cosine bump, 0.5 m long, left at 1.0 s, right at 1.5 s
    type: bump
    shape: cosine
    height: 0.05
    length: 0.5
    left_start: 1.0
    right_start: 1.5
  iso_E:                   # ISO 8608 class E (the paper's "E-level road"), corrected Eq. 25
    type: iso8608
    class: E
    seed: 8608
    coherence: isotropic   # tracks of an isotropic road surface (the paper's reading is `independent`)
  iso_E_independent:       # the same road class and seed with the paper's independent tracks (Fig. 16)
    type: iso8608
    class: E
    seed: 8608
    coherence: independent

# Roll stability (docs/model/rollover.md): quasi-static rollover thresholds per fill and liquid model, and the dynamic
# thresholds of lateral manoeuvres; results/rollover/<source>.nc for every halfcar source. The blocks `rollover:` and
# `manoeuvres:` (steady_ramp, path_change, lane_change, headland_turn) take their defaults from the schema (print
# them: `sloshride defaults rollover`, `sloshride defaults`); set here only what differs. A `manoeuvres:` block
# replaces the default four: here they are named again (with the schema's settings) and a fifth is added, the
# issue's optional class-E road on a side slope (the headland turn on `iso_E` across a 5 deg slope).
manoeuvres:
  steady_ramp: {type: steady_ramp}
  path_change: {type: path_change}
  lane_change: {type: lane_change}
  headland_turn: {type: headland_turn}
  headland_turn_iso_E_slope: {type: headland_turn, road: iso_E, slope: 5.0}

# A sprayer that empties while it drives (time-varying liquid mass). One run per scenario: results/drain/<name>.nc.
drain:
  source: theory           # a key of halfcar.sources: where the equivalent-model parameters come from
  window: 10.0             # s, window of the indicators along the pass
  segment: 1.0             # s, parameters held constant over each segment (exact simulation within it)
  output_dt: 0.01          # s, sampling of the stored time histories (indicators use every step)
  scenarios:
    field_pass:            # a full 10-minute pass, 90 % -> 10 % at 25 L/min on a class-E road
      initial_fill: 0.9
      final_fill: 0.1
      flow_rate: 25.0      # L/min
      road: iso_E
      speed: 1.4           # m/s
    fast_dump:             # the same drop in about 1 min (250 L/min): the frozen-fill approximation tested hard
      initial_fill: 0.9
      final_fill: 0.1
      flow_rate: 250.0
      road: iso_E
      speed: 1.4

# Shape comparison (results/shapes/comparison.nc; its sections, fills and road are the schema's defaults:
# `sloshride defaults shapes`). `cfd`: the committed CFD dataset of a compared section, identified beside theory.
shapes:
  cfd:
    circular: openfoam
    elliptical: openfoam_elliptical

# Linear potential-flow sloshing theory (independent reference and the `theory` parameter source).
theory:
  n_modes: 4
  resolution: 8            # finite-element refinement; accuracy measured in docs/model/theory.md
  viscosity: 1.0e-6        # m^2/s, water, for the laminar boundary-layer damping estimate
  grid: {start: 0.05, stop: 0.95, step: 0.05}   # fills for the plots (and the theory parameter source)

# Ride sweeps (optional; `snakemake -j2 sweep`, not part of the default run): every fill x ISO 8608 road class x
# speed x seed, slosh off and on, metrics only, gathered into results/sweep/<name>.nc. Each sweep runs as `batches`
# jobs, each a contiguous slice of its road cases (class x speed x seed).
sweep:
  field:                   # 5 x 5 x 4 x 5 x 2 = 1,000 scenarios
    source: theory         # a key of halfcar.sources, or a list: [theory, openfoam] (dimension parameter_source)
    fills: [0.1, 0.3, 0.5, 0.7, 0.9]
    road_classes: [A, B, C, D, E]
    speeds: [1.0, 1.4, 2.0, 3.0]   # m/s
    seeds: [1, 2, 3, 4, 5]
    coherence: isotropic   # tracks of an isotropic road surface (the paper's reading is `independent`)
    duration: 20.0         # s
    dt: 0.001              # s
    batches: 4
    # vehicle:               # optional design sweep: lists replacing halfcar.vehicle values; one NetCDF dimension each
    #   suspension_stiffness: [12000.0, 16000.0, 24000.0]   # N/m (also suspension_damping, N s/m; track_width, m)
    #   tank_height: [0.0, 0.5]    # m, the tank bottom above the roll axis

# Open CFD stage (`snakemake -j2 cfd`, needs OpenFOAM: apt-get install openfoam): regenerates the openfoam dataset
# in `output_dir`; data/raw/openfoam is the committed copy (point datasets.openfoam.moments/surfaces at output_dir
# to use a fresh run). The default run never needs OpenFOAM. docs/model/cfd.md has the mesh-convergence study.
cfd:
  output_dir: results/cfd/openfoam   # where `snakemake cfd` writes the dataset files (never data/raw)
  work_dir: results/cfd_cases        # scratch case directories (fields, logs)
  foam_bashrc: /usr/share/openfoam/etc/bashrc
  niceness: 10
  n_procs: 1                         # MPI ranks per case (1: serial interFoam; >1: decomposePar + mpirun); = rule threads
  runtime_min: 20                    # resources.runtime per case, min
  mem_mb: 1000                       # resources.mem_mb per case
  settings:
    scale: 20.0                      # geometric scale of the run (this build is unstable at lab scale)
    cell_size: 0.01                  # physical cell edge, m (convergence study: 10 / 6.6 / 4.5 mm within 0.3 % in omega1)
    end_time: 5.0                    # s
    write_interval: 0.1              # s
    max_courant: 1.0
    max_alpha_courant: 0.5
    max_delta_t: 0.01                # s, physical
    n_correctors: 3
    n_non_orth_correctors: 1
    n_alpha_subcycles: 2
    c_alpha: 1.0
    water_viscosity: 1.0e-6          # m^2/s
    air_density: 1.2                 # kg/m^3
    air_viscosity: 1.48e-5           # m^2/s
    monitoring_times: [0.3, 0.6, 0.9, 1.2, 1.5, 1.8]   # s, free-surface output (Table 6)
    surface_lines: 41
    surface_points: 200
    step_spacing: 1.0e-4             # s, acceleration-table spacing around the step
    points_per_period: 200           # acceleration-table nodes per harmonic period

# Coupled CFD-vehicle reference (issue 17, docs/model/coupled.md). `snakemake -j2 coupled` (needs OpenFOAM) writes
# the CFD histories to `output_dir`; data/raw/coupled is the committed copy the default run reads (never OpenFOAM).
coupled:
  fills: [0.1, 0.5, 0.9]
  roads: [bump, iso_E]
  motion_source: theory      # half-car source of the one-way motion and of the iso_E window's largest roll
  sources: [theory, openfoam, paper_table4]   # equivalent models compared with the CFD
  bump_duration: 8.0         # s, first part of a bump road (the roll has decayed by ~6 s)
  window: 10.0               # s, window of a random road around its largest roll
  ramp: 1.0                  # s, fade-in of a window's road from a flat start
  two_way: [bump/fill_0.100, bump/fill_0.500, bump/fill_0.900, iso_E/fill_0.100, iso_E/fill_0.500, iso_E/fill_0.900]   # iterated to the coupled solution
  tolerance: 0.01            # roll residual (r.m.s. change / r.m.s.) at convergence
  max_iterations: 8          # the stand-in 0.6 J fluid needs 7 at F = 0.5 on the bump (relaxation 1)
  relaxation: 1.0            # first (Aitken) relaxation factor (1: with the stand-in 0.6 J fluid at F = 0.9, 4 iterations against 5 at 0.5)
  scheme: aitken
  case_overrides:            # F = 0.5: Aitken stalled at 3.7 % on the bump (docs/model/coupled.md, "Convergence at half fill")
    bump/fill_0.500: {scheme: iqn_ils, relaxation: 0.4}
    iso_E/fill_0.500: {scheme: constant, relaxation: 0.4}
    path_change/fill_0.500: {scheme: iqn_ils, relaxation: 0.4}
  resolution:                # mesh/scale check of the reference: the one-way run of each case again, one setting changed
    cases: [bump/fill_0.100, bump/fill_0.900, iso_E/fill_0.100, iso_E/fill_0.900]
    variants:
      cell_6.6mm: {cell_size: 0.0066}   # m (cfd.settings.cell_size is 10 mm)
      scale_40: {scale: 40.0}           # cfd.settings.scale is 20
      motion_x1.0001: {motion_scale: 1.0001, cases: [bump/fill_0.500]}   # smoothness probe of the half-fill bump case
  max_roll_angle: 30.0       # deg, admissible roll of a tank motion
  output_dir: results/coupled_cfd   # where `snakemake coupled` writes (never data/raw)
  work_dir: results/coupled_cases   # scratch OpenFOAM cases
  data_dir: data/raw/coupled        # committed copy read by the default run
  runtime_min: 30            # resources.runtime per case
  rollover:                  # CFD check of the dynamic rollover threshold (`snakemake coupled_rollover`); the rest: schema defaults
    two_way: [path_change/fill_0.300, path_change/fill_0.500, path_change/fill_0.700]
  agreement_roll_rms: 0.05   # findings: "good enough" = |r.m.s. roll error| against coupled_cfd <= 5 % ...
  agreement_peak_ltr: 0.10   # ... and |peak |LTR| error| <= 10 %

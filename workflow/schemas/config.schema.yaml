$schema: "https://json-schema.org/draft/2020-12/schema"
description: sloshride configuration (config.yaml). Fills are fractions of the tank height (liquid depth / 2R for the circular tank).
type: object
additionalProperties: false
required: [datasets, tank, excitations, fit, equivalent, halfcar, roads, drain, theory]
$defs:
  fill:
    type: number
    exclusiveMinimum: 0
    exclusiveMaximum: 1
    description: fill level as a fraction, liquid depth / tank height (a circular tank's diameter), strictly between 0 and 1
  section_shape:
    enum: [circular, elliptical, rounded_rectangle, polygon]
    default: circular
    description: >-
      tank cross-section (docs/model/sections.md): circular (radius), elliptical (width, height: the axes,
      semi-axes width/2 and height/2), rounded_rectangle (width, height, corner_radius) or polygon (vertices)
  section_width:
    anyOf: [{$ref: "#/$defs/positive"}, {type: "null"}]
    default: null
    description: "section width (lateral), m; elliptical and rounded_rectangle (null: not used by the shape)"
  section_height:
    anyOf: [{$ref: "#/$defs/positive"}, {type: "null"}]
    default: null
    description: "section height, m; elliptical and rounded_rectangle (null: not used by the shape)"
  section_corner_radius:
    anyOf: [{type: number, minimum: 0}, {type: "null"}]
    default: null
    description: "corner radius of a rounded_rectangle, m, at most min(width, height)/2 (null: not used)"
  section_vertices:
    anyOf:
      - {type: array, minItems: 3, items: {type: array, items: {type: number}, minItems: 2, maxItems: 2}}
      - {type: "null"}
    default: null
    description: >-
      polygon section: vertices [y, z] in m in the tank frame (y lateral from the vertical through the bottom
      centre O, z up; the lowest vertex at z = 0), either orientation, not self-intersecting (null: not used)
  section_compartments:
    type: array
    items: {type: number}
    uniqueItems: true
    default: []
    description: >-
      lateral positions y (m, increasing) of vertical longitudinal walls splitting the section into chambers
      filled to the same depth, each sloshing on its own; every wall inside the section
  positive:
    type: number
    exclusiveMinimum: 0
  coherence:
    anyOf:
      - {enum: [isotropic, independent]}
      - {type: number, minimum: 0, maximum: 1}
    default: isotropic
    description: >-
      left/right wheel-track model, one of: isotropic (tracks halfcar.vehicle.track_width apart on an isotropic
      road surface, coherence x K1(x), docs/model/road-metrics.md), independent (the paper's Fig. 16 reading), or a
      number in [0, 1] (the same correlation at every wavelength; 1 identical tracks)
properties:
  dataset:
    type: string
    description: name of the dataset (a key of `datasets`) that the default run uses
    default: paper
  datasets:
    type: object
    description: raw moment datasets, by name
    minProperties: 1
    additionalProperties:
      type: object
      additionalProperties: false
      required: [description, moments]
      properties:
        description:
          type: string
          description: what the data are and where they come from; copied into every result's attributes
        provenance:
          enum: [synthetic, cfd, measured]
          description: synthetic (reconstructed, not real), cfd (a simulation), or measured
          default: cfd
        moments:
          type: string
          pattern: "\\{excitation\\}.*\\{fill\\}|\\{fill\\}.*\\{excitation\\}"
          description: >-
            path pattern of the raw moment files, with {excitation} (a key of `excitations`) and {fill}
            (formatted with three decimals, e.g. 0.500)
        format:
          enum: [auto, fluent-out, fluent-monitor, fluent-xy, table, openfoam]
          default: auto
          description: >-
            file format of the raw moment files (auto: from the name and first line; openfoam covers every
            forces generation and postProcessing/<name> directories)
        fills:
          type: [array, string]
          pattern: "^auto$"
          items: {$ref: "#/$defs/fill"}
          minItems: 1
          uniqueItems: true
          description: >-
            fills the dataset has files for (default: the top-level `fills`); auto = every fill whose file the
            `moments` pattern names exists (for the fit excitation)
        series:
          type: [string, "null"]
          default: null
          description: label of the series to read from a Fluent XY file with several (xy/key/label ...) series
        run:
          type: [string, integer, "null"]
          pattern: "^(last|first)$"
          minimum: 0
          default: null
          description: >-
            which run to keep where a file holds several runs appended (time jumps back to the first step):
            last, first or a 0-based index; null makes such a file an error
        section:
          type: string
          description: >-
            a key of `shapes.sections`: the dataset's tank has that cross-section at the capacity, length and
            density of `tank` (sloshride.tank.Tank.with_section), for its extraction and validation; default the
            section of `tank`
        moment_about:
          type: [string, array]
          pattern: "^(bottom_centre|axis)$"
          items: {type: number}
          minItems: 2
          maxItems: 2
          default: bottom_centre
          description: >-
            point the file's moments are taken about: bottom_centre, axis (the tank axis) or [y, z] in m in the
            tank frame (origin the bottom centre, z up); other than bottom_centre the moment is moved to the
            bottom centre with the force history (M_O = M_C + (C - O) x F)
        forces:
          type: string
          description: >-
            path pattern of the force files (like `moments`, e.g. .../{excitation}/fill_{fill}/force.dat) for
            moment_about; default the moment file itself (OpenFOAM forces.dat) or the force.dat beside moment.dat
        force_columns:
          type: array
          items: {type: string}
          minItems: 2
          maxItems: 2
          description: >-
            names of the lateral (y) and vertical (z) force columns for moment_about; default the OpenFOAM
            force_<part>_y, force_<part>_z of the moment column's part
        time_column:
          type: [string, "null"]
          default: null
          description: name of the time column; null picks the first column named like flow-time/time
        moment_column:
          type: [string, "null"]
          default: null
          description: name of the moment column; null picks the first column named like moment/torque
        moment_sign:
          enum: [1.0, -1.0, 1, -1]
          default: 1.0
          description: multiplies the file's moment to give sloshride's convention (tips the tank towards +y)
        resample_dt:
          type: [number, "null"]
          exclusiveMinimum: 0
          default: null
          description: >-
            step (s) of the uniform grid the moments are interpolated onto; null = the first file's median
            step. Choose one that divides the step excitation's duration (e.g. 0.005 for adaptive CFD output)
        excitations:
          type: array
          items: {type: string}
          minItems: 1
          default: [step]
          description: >-
            excitations for which the dataset has moment files (keys of `excitations`), or free_decay for files
            that hold only a free decay (no recorded excitation): fitted from their first time on
        surfaces:
          type: string
          description: >-
            path pattern of the dataset's free-surface CSVs (columns time,y,elevation; data/raw/bench/README.md):
            with {fill} (three decimals) one file per fill, without it one file with a fill column; optionally
            {excitation}. Enables the free-surface check
        bench:
          type: string
          description: >-
            path pattern of measured bench traces (data/raw/bench/README.md): with {fill} one file per fill,
            without it one file with a fill column; optionally {excitation}. Without it the free-surface
            reference is linear theory's forced response
        synthetic:
          type: object
          additionalProperties: false
          required: [table]
          description: reconstruct the moment files from the paper's Table 3 (synthetic datasets only)
          properties:
            table: {type: string, description: "CSV of Eq. 9 coefficients per fill (the paper's Table 3)"}
            dt: {$ref: "#/$defs/positive", description: "time step of the reconstruction, s", default: 0.01}
            end_time: {$ref: "#/$defs/positive", description: "last time of the reconstruction, s", default: 5.0}
            noise_fraction: {type: number, minimum: 0, maximum: 0.5, default: 0.02,
                             description: "standard deviation of the added white noise, as a fraction of the peak |moment|"}
            seed: {type: integer, minimum: 0, default: 20240607, description: "seed of the noise"}
  tank:
    type: object
    additionalProperties: false
    properties:
      radius: {$ref: "#/$defs/positive", description: "tank cross-section radius R, m", default: 0.3}
      length: {$ref: "#/$defs/positive", description: "tank length L, m", default: 1.0}
      density: {$ref: "#/$defs/positive", description: "liquid density, kg/m^3", default: 1000.0}
      shape: {$ref: "#/$defs/section_shape"}
      width: {$ref: "#/$defs/section_width"}
      height: {$ref: "#/$defs/section_height"}
      corner_radius: {$ref: "#/$defs/section_corner_radius"}
      vertices: {$ref: "#/$defs/section_vertices"}
      compartments: {$ref: "#/$defs/section_compartments"}
  fills:
    type: array
    description: fill levels simulated and identified, fractions in (0, 1)
    items: {$ref: "#/$defs/fill"}
    minItems: 1
    uniqueItems: true
    default: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]
  excitations:
    type: object
    description: lateral tank excitations, by name
    additionalProperties:
      oneOf:
        - type: object
          additionalProperties: false
          required: [type, acceleration, duration]
          properties:
            type: {const: step}
            acceleration: {type: number, description: "step acceleration, m/s^2 (Eq. 14: 5)"}
            duration: {$ref: "#/$defs/positive", description: "step duration, s (Eq. 14: 0.1)"}
        - type: object
          additionalProperties: false
          required: [type, amplitude, frequency]
          properties:
            type: {const: harmonic}
            amplitude: {$ref: "#/$defs/positive", description: "displacement amplitude, m (Eq. 15: 0.02)"}
            frequency: {$ref: "#/$defs/positive", description: "frequency, Hz (Eq. 15: 4; Table 1 says 2)"}
  fit:
    type: object
    additionalProperties: false
    properties:
      excitation: {type: string, default: step, description: "excitation whose free decay is fitted with Eq. 9"}
      method: {enum: [least_squares], default: least_squares, description: "lmfit method (trust-region reflective)"}
      loss: {enum: [linear, soft_l1, huber, cauchy, arctan], default: soft_l1,
             description: "least_squares loss; soft_l1 is the analogue of MATLAB's robust LAR"}
      ftol: {$ref: "#/$defs/positive", default: 1.0e-6, description: "tolerance on the cost (TolFun)"}
      xtol: {$ref: "#/$defs/positive", default: 1.0e-6, description: "tolerance on the parameters (TolX)"}
      max_nfev: {type: integer, minimum: 10, default: 600, description: "maximum function evaluations (MaxFunEvals)"}
      min_r2: {type: number, minimum: 0, maximum: 1, default: 0.95, description: "R^2 below which a fit is flagged poor"}
  equivalent:
    type: object
    additionalProperties: false
    properties:
      methods:
        type: array
        items: {enum: [paper, constrained]}
        minItems: 1
        uniqueItems: true
        default: [paper, constrained]
        description: parameter identification methods, side by side
      loss: {enum: [linear, soft_l1, huber, cauchy, arctan], default: linear, description: "loss of the constrained fit"}
      max_nfev: {type: integer, minimum: 10, default: 2000, description: "maximum evaluations of the constrained fit"}
      max_dt: {$ref: "#/$defs/positive", default: 0.001, description: "simulation step of the constrained fit, s"}
      heights: {enum: [circular, free], default: circular,
                description: "constrained fit: circular ties h0 = R and h1 = R - g/omega^2 (the circular wall); free fits both"}
  validation:
    type: object
    additionalProperties: false
    description: >-
      validation stage (optional; absent = every default below): free-surface correlation (Eq. 13, Table 6) for
      datasets with `surfaces` or `bench`, equivalent model vs moments (Figs. 11-12) for every dataset
    properties:
      monitoring_times:
        type: array
        items: {type: number, exclusiveMinimum: 0}
        minItems: 1
        uniqueItems: true
        default: [0.3, 0.6, 0.9, 1.2, 1.5, 1.8]
        description: free-surface monitoring times, s from the start of the excitation (paper Table 6)
      bench:
        type: object
        additionalProperties: false
        description: free-surface check (the paper's bench test)
        properties:
          excitation: {type: string, default: harmonic,
                       description: "a key of excitations: the excitation of the bench (the paper's was harmonic)"}
          grid_points: {type: integer, minimum: 11, default: 201,
                        description: "points of the common grid over the overlap of two curves (and of the linear-theory curve)"}
          min_coverage: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.6,
                         description: "smallest span of a curve as a fraction of the still free-surface width"}
          min_correlation: {type: number, minimum: -1, maximum: 1, default: 0.85,
                            description: "pass threshold of Eq. 13 (the paper's 0.85)"}
          max_peak_error: {type: number, exclusiveMinimum: 0, default: 0.2,
                           description: "pass threshold of |peak-height error| / reference wave height"}
          min_wave_height: {type: number, minimum: 0, default: 0.002,
                            description: "m; flatter reference curves are not assessed (Eq. 13 of a flat curve measures noise)"}
          figure_fills:
            type: array
            items: {$ref: "#/$defs/fill"}
            default: [0.1, 0.5, 0.9]
            description: fills of the curve-overlay figure (the paper's Fig. 9); those not validated are skipped
      equivalent:
        type: object
        additionalProperties: false
        description: equivalent model vs the dataset's moments (the paper's Figs. 11-12)
        properties:
          excitations:
            type: array
            items: {type: string}
            minItems: 1
            uniqueItems: true
            default: [step, harmonic]
            description: keys of excitations simulated; compared where the dataset has moments of them
          sources:
            type: array
            items: {type: string}
            uniqueItems: true
            default: [theory, paper_table4]
            description: parameter sources compared besides the dataset's own methods (theory, paper_table4 or a dataset)
          dt: {$ref: "#/$defs/positive", default: 0.001, description: "simulation step, s (the paper's Simulink step)"}
          end_time: {$ref: "#/$defs/positive", default: 5.0, description: "simulated time, s (the paper's 5000 steps)"}
          max_nrmse: {type: number, exclusiveMinimum: 0, default: 0.1,
                      description: "pass threshold of r.m.s.(model - data) / (max - min of data)"}
          min_correlation: {type: number, minimum: -1, maximum: 1, default: 0.85,
                            description: "pass threshold of the moments' correlation coefficient"}
          max_peak_error: {type: number, exclusiveMinimum: 0, default: 0.2,
                           description: "pass threshold of |max |model| - max |data|| / max |data|"}
          max_lag_fraction: {type: number, exclusiveMinimum: 0, maximum: 0.5, default: 0.05,
                             description: "pass threshold of |lag| / period (forcing period, or the model's natural period for a step)"}
  halfcar:
    type: object
    additionalProperties: false
    required: [sources]
    properties:
      sources:
        type: object
        minProperties: 1
        description: parameter sources (results/parameters/<name>.nc; theory, paper_table4 or a dataset name)
        additionalProperties:
          type: object
          additionalProperties: false
          required: [method]
          properties:
            method: {type: string, description: "method coordinate to use (theory, paper_table4, paper, constrained)"}
            allow_flagged: {type: boolean, default: false, description: "use flagged (unphysical or poorly fitted) parameters"}
      fills:
        type: array
        items: {$ref: "#/$defs/fill"}
        minItems: 1
        uniqueItems: true
        default: [0.1, 0.5, 0.9]
        description: fills simulated; interpolated (PCHIP, flagged) between identified fills, never extrapolated
      duration: {$ref: "#/$defs/positive", default: 20.0, description: "simulated time, s"}
      dt: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.005, default: 0.001,
           description: "time step, s (below 5 ms: the ISO 2631 weighting filters need their 100 Hz band limit below Nyquist)"}
      hold: {enum: [zoh, foh, cubic], default: foh, description: "road input hold between samples"}
      tyre_contact: {enum: [linear, unilateral], default: unilateral,
                     description: "tyre law: unilateral carries load only in compression (wheel lift-off, holds zoh and foh); linear is a spring that can pull the ground"}
      gravity_roll_stiffness: {type: boolean, default: true, description: "include the destabilising weight of raised masses"}
      fixed_liquid_inertia: {enum: [proportional, point_mass], default: point_mass,
                             description: "roll inertia of the equivalent model's fixed mass (slosh on): point_mass m0 h0^2 (m0 R^2 with the circular-wall heights: the wall does not spin the liquid), proportional (m0/m) J of the frozen liquid's J"}
      settle_band: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.05,
                    description: "roll settling band after the bump, fraction of the peak"}
      figure_fill: {$ref: "#/$defs/fill", default: 0.9, description: "fill shown in the slosh on/off figures"}
      expected:
        type: object
        additionalProperties: false
        default: {}
        description: >-
          expected random-road values by random-vibration theory (linear tyre, exact up to the stated quadrature
          error): results/halfcar/<source>_expected.nc over (fill, road, slosh) for every ISO 8608 road, and
          continuous curves over the theory grid of fills (docs/model/spectral.md)
        properties:
          speeds:
            type: array
            items: {$ref: "#/$defs/positive"}
            minItems: 1
            uniqueItems: true
            default: [1.0, 1.4, 2.0, 3.0]
            description: "speeds, m/s, of the curves against fill (results/halfcar/<source>_expected_curves.nc)"
          map:
            type: object
            additionalProperties: false
            default: {}
            description: >-
              the spectral fill x speed map of the first ISO 8608 road of `roads:` (results/halfcar/<source>_expected_map.nc,
              expected_map.png): fills every `fill_step` over the identified range, `speed_count` speeds
            properties:
              fill_step: {type: number, exclusiveMinimum: 0, maximum: 0.5, default: 0.01, description: "fill spacing (fraction)"}
              speed_start: {$ref: "#/$defs/positive", default: 0.5, description: "lowest speed, m/s"}
              speed_stop: {$ref: "#/$defs/positive", default: 5.0, description: "highest speed, m/s"}
              speed_count: {type: integer, minimum: 2, default: 46, description: "speeds, evenly spaced"}
      ensemble:
        type: object
        additionalProperties: false
        default: {}
        description: >-
          Monte-Carlo ensembles (results/halfcar/<source>_ensemble.nc): `seeds` road records of `duration` s per ISO
          8608 road, each driven with the slosh off and on (common random numbers), the stage's tyre law
        properties:
          seeds: {type: integer, minimum: 2, default: 160,
                  description: "road records (seeds 1 .. N) per road; with duration 300 s the 95 % interval of the slosh change of r.m.s. roll is within +-1 pp at every default fill on iso_E (docs/model/spectral.md)"}
          duration: {type: number, minimum: 2, default: 300.0, description: "length of each record, s"}
          dt: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.005, default: 0.002,
               description: "time step of the ensemble's records, s (below 5 ms: the ISO 2631 weightings' band limit)"}
          unilateral_seeds: {type: integer, minimum: 2, default: 20,
                             description: "records (spread over the seeds) also driven with halfcar.tyre_contact; the others with the linear tyre (two-level Monte-Carlo, docs/model/spectral.md)"}
          batches: {type: integer, minimum: 1, default: 2, description: "jobs per source, each a contiguous slice of the seeds"}
      vehicle:
        type: object
        additionalProperties: false
        default: {}
        description: >-
          half-car vehicle; each key defaults to the paper's Table 7 (units corrected), the one place these defaults
          are written (print them: sloshride defaults halfcar.vehicle); VehicleParameters.from_config fills them in
        properties:
          sprung_mass: {$ref: "#/$defs/positive", default: 103.7, description: "half-car sprung mass m_b, kg (Table 7)"}
          sprung_roll_inertia: {$ref: "#/$defs/positive", default: 89.7, description: "roll inertia I_b about the roll centre, kg m^2"}
          sprung_mass_mode: {enum: [frame_plus_liquid, total], default: frame_plus_liquid,
                             description: "frame_plus_liquid: m_b and I_b are the frame's, the liquid is added; total: they include the liquid"}
          unsprung_mass: {$ref: "#/$defs/positive", default: 15.8, description: "unsprung mass per side, kg"}
          suspension_stiffness: {$ref: "#/$defs/positive", default: 16000.0, description: "suspension stiffness per side, N/m"}
          suspension_damping: {type: number, minimum: 0, default: 500.0, description: "suspension damping per side, N s/m"}
          tyre_stiffness: {$ref: "#/$defs/positive", default: 20000.0, description: "tyre stiffness per side, N/m"}
          track_width: {$ref: "#/$defs/positive", default: 0.75, description: "track width B, m"}
          speed: {$ref: "#/$defs/positive", default: 1.4, description: "travel speed, m/s"}
          frame_cog_height: {type: number, default: 0.0, description: "frame centre-of-mass height above the roll centre, m"}
          tank_height: {type: number, minimum: 0, default: 0.0,
                        description: "height of the tank bottom O above the body's roll axis, m (0: the roll centre is O)"}
          roll_centre_height: {type: number, minimum: 0, default: 1.0,
                               description: "height of the body's roll axis above the ground, m (not in Table 7: an assumption for a high-clearance sprayer of the paper's size, docs/model/rollover.md); used by the lateral loading (rollover stage) only"}
          unsprung_mass_height: {type: number, minimum: 0, default: 0.4,
                                 description: "height of the unsprung masses (wheel centres) above the ground, m (not in Table 7: an assumption, the rolling radius of a 0.8 m tyre); used by the lateral loading only"}
  roads:
    type: object
    minProperties: 1
    description: road profiles by name (letters, digits, _ and -)
    propertyNames: {pattern: "^[A-Za-z0-9_-]+$"}
    additionalProperties:
      oneOf:
        - type: object
          additionalProperties: false
          required: [type, shape, height, length, left_start, right_start]
          properties:
            type: {const: bump}
            shape: {enum: [cosine, trapezoid, rectangle], description: "bump shape"}
            height: {$ref: "#/$defs/positive", description: "bump height, m"}
            length: {$ref: "#/$defs/positive", description: "bump length along the road, m"}
            left_start: {type: number, minimum: 0, description: "time the left wheel reaches the bump, s"}
            right_start: {type: number, minimum: 0, description: "time the right wheel reaches the bump, s"}
        - type: object
          additionalProperties: false
          required: [type, class, seed]
          properties:
            type: {const: iso8608}
            class: {enum: [A, B, C, D, E, F, G, H], description: "ISO 8608 road class"}
            seed: {type: integer, minimum: 0, description: "random seed of the profile"}
            coherence: {$ref: "#/$defs/coherence"}
  drain:
    type: object
    additionalProperties: false
    required: [scenarios]
    properties:
      source: {type: string, default: theory, description: "a key of halfcar.sources: the equivalent-model parameters used"}
      window: {$ref: "#/$defs/positive", default: 10.0, description: "window of the indicators along a pass, s"}
      segment: {$ref: "#/$defs/positive", default: 1.0,
                description: "parameters are held constant over segments of this length, s"}
      output_dt: {$ref: "#/$defs/positive", default: 0.01, description: "sampling of the stored time histories, s"}
      scenarios:
        type: object
        description: draining passes by name (letters, digits, _ and -)
        propertyNames: {pattern: "^[A-Za-z0-9_-]+$"}
        additionalProperties:
          type: object
          additionalProperties: false
          required: [initial_fill, flow_rate, road, speed]
          properties:
            initial_fill: {$ref: "#/$defs/fill", description: "fill at the start of the pass"}
            final_fill: {$ref: "#/$defs/fill", description: "fill at the end (give this or duration)"}
            duration: {$ref: "#/$defs/positive", description: "length of the pass, s (give this or final_fill)"}
            flow_rate: {type: number, minimum: 0, description: "spray flow rate, L/min (0 = frozen fill)"}
            road: {type: string, description: "a key of roads"}
            speed: {$ref: "#/$defs/positive", description: "travel speed, m/s"}
            seed: {type: integer, minimum: 0, description: "overrides the road's seed"}
  shapes:
    type: object
    additionalProperties: false
    default: {}
    description: >-
      shape comparison (results/shapes/comparison.nc): tank cross-sections compared at the capacity and length
      of `tank`, from linear theory (sloshride.theory.section_fem) and the exact geometry (sloshride.section)
    properties:
      fills:
        type: array
        items: {$ref: "#/$defs/fill"}
        minItems: 1
        uniqueItems: true
        default: [0.1, 0.2, 0.25, 0.3, 0.4, 0.5, 0.6, 0.7, 0.75, 0.8, 0.9]
        description: fills compared (liquid depth / section height)
      road:
        type: string
        default: iso_E
        description: >-
          a key of `roads` of type iso8608: the road of the comparison's expected slosh change of the r.m.s. roll
          angle (its class and coherence, at halfcar.vehicle.speed; random-vibration theory as the expected stage)
      resolution:
        type: integer
        minimum: 32
        maximum: 96
        default: 48
        description: >-
          finite elements per section height of the liquid mesh before the refinement toward the contact
          points (docs/model/sections.md, accuracy table); below 32 the mesh of a thin sliver of liquid can
          degenerate
      sections:
        type: object
        description: >-
          sections compared, by name; each takes the section keys of `tank` (shape, radius, width, height,
          corner_radius, vertices, compartments; circular without radius: radius 1) and equal_area
        propertyNames: {pattern: "^[A-Za-z0-9_]+$"}
        minProperties: 1
        default:
          circular: {shape: circular}
          elliptical: {shape: elliptical, width: 1.6, height: 1.0}
          rounded_rectangle: {shape: rounded_rectangle, width: 1.6, height: 1.0, corner_radius: 0.25}
          circular_compartments: {shape: circular, compartments: [0.0]}
        additionalProperties:
          type: object
          additionalProperties: false
          properties:
            shape: {$ref: "#/$defs/section_shape"}
            radius: {$ref: "#/$defs/positive", description: "circle radius, m (or a proportion with equal_area)"}
            width: {$ref: "#/$defs/section_width"}
            height: {$ref: "#/$defs/section_height"}
            corner_radius: {$ref: "#/$defs/section_corner_radius"}
            vertices: {$ref: "#/$defs/section_vertices"}
            compartments: {$ref: "#/$defs/section_compartments"}
            equal_area:
              type: boolean
              default: true
              description: >-
                scale the section (its lengths and wall positions, about O) to the cross-section area of `tank`:
                the dimensions then give only the proportions
      cfd:
        type: object
        default: {}
        description: >-
          CFD beside theory: a `sections` key -> a key of `datasets` whose tank has that section (its own
          `section` key, or none for the section of `tank`); the comparison adds the first natural frequency
          and sloshing mass fraction identified from the dataset's moments (results/parameters/<dataset>.nc,
          constrained method)
        propertyNames: {pattern: "^[A-Za-z0-9_]+$"}
        additionalProperties: {type: string}
  theory:
    type: object
    additionalProperties: false
    required: [grid]
    properties:
      n_modes: {type: integer, minimum: 1, maximum: 12, default: 4, description: "sloshing modes computed per symmetry"}
      resolution: {type: integer, minimum: 2, maximum: 32, default: 8, description: "finite-element refinement level"}
      viscosity: {$ref: "#/$defs/positive", default: 1.0e-6, description: "kinematic viscosity of the liquid, m^2/s"}
      grid:
        type: object
        additionalProperties: false
        description: regular fill grid added to `fills` for the theory plots and parameter source
        properties:
          start: {$ref: "#/$defs/fill", default: 0.05, description: "first fill"}
          stop: {$ref: "#/$defs/fill", default: 0.95, description: "last fill"}
          step: {type: number, exclusiveMinimum: 0, maximum: 0.5, default: 0.05, description: "fill step"}
  rollover:
    type: object
    additionalProperties: false
    default: {}
    description: >-
      roll-stability stage (results/rollover/<source>.nc, docs/model/rollover.md): quasi-static thresholds over the
      theory grid and `fills`, dynamic thresholds of every `manoeuvres` entry at rollover.fills
    properties:
      fills:
        type: array
        items: {$ref: "#/$defs/fill"}
        minItems: 1
        uniqueItems: true
        default: [0.1, 0.3, 0.5, 0.7, 0.9]
        description: "fills of the dynamic thresholds and histories (each source must span them, no extrapolation)"
      slopes:
        type: array
        items: {type: number, minimum: 0, exclusiveMaximum: 45}
        default: [5.0, 10.0, 15.0]
        description: road cross-slopes of the slope limit, deg (the right side up)
      tolerance: {type: number, exclusiveMinimum: 0, maximum: 0.05, default: 0.001,
                  description: "bisection tolerance of the dynamic thresholds, g (the threshold lies within it below the reported amplitude)"}
      max_amplitude: {$ref: "#/$defs/positive", default: 1.0,
                      description: "upper end of the bisection, g (NaN where no wheel lifts at it)"}
      dt: {type: number, exclusiveMinimum: 0, maximum: 0.01, default: 0.005,
           description: "time step of the manoeuvre simulations, s (exact discretisation; the lateral acceleration is held linearly between samples)"}
      settle: {type: number, minimum: 0, default: 4.0,
               description: "time simulated after each manoeuvre's end, s (the slosh and roll overshoot after it)"}
      equivalent_tolerance: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.02,
                             description: "findings: the linear equivalent is good enough where its static threshold is within this fraction of the exact liquid's"}
  manoeuvres:
    type: object
    minProperties: 1
    description: >-
      lateral manoeuvres of the rollover stage by name (letters, digits, _ and -): a_y(t) = A s(t), A the amplitude
      bisected for the dynamic threshold (sloshride.vehicle.manoeuvres)
    propertyNames: {pattern: "^[A-Za-z0-9_-]+$"}
    default:
      steady_ramp: {type: steady_ramp}
      path_change: {type: path_change}
      lane_change: {type: lane_change}
      headland_turn: {type: headland_turn}
    additionalProperties:
      oneOf:
        - type: object
          additionalProperties: false
          required: [type]
          properties:
            type: {const: steady_ramp, description: "a_y rising slowly (smooth ramp x - sin(2 pi x)/(2 pi)), then held: the quasi-static threshold"}
            duration: {$ref: "#/$defs/positive", default: 20.0, description: "ramp time from 0 to the amplitude, s"}
            direction: {enum: [right, left], default: right, description: "right: a_y towards +y (the right wheel inside)"}
            slope: {type: number, minimum: 0, exclusiveMaximum: 45, default: 0.0, description: "road cross-slope, deg, the right side up"}
            road: {type: string, description: "optional: a key of roads (e.g. the class-E iso_E) driven during the manoeuvre at halfcar.vehicle.speed, on the cross-slope; absent: a flat road"}
        - type: object
          additionalProperties: false
          required: [type]
          properties:
            type: {const: path_change, description: "one sine period of a_y (ISO 14791 single lane change)"}
            period: {$ref: "#/$defs/positive", default: 2.5, description: "period of the sine, s (0.4 Hz)"}
            direction: {enum: [right, left], default: right, description: "right: a_y towards +y first"}
            slope: {type: number, minimum: 0, exclusiveMaximum: 45, default: 0.0, description: "road cross-slope, deg, the right side up"}
            road: {type: string, description: "optional: a key of roads (e.g. the class-E iso_E) driven during the manoeuvre at halfcar.vehicle.speed, on the cross-slope; absent: a flat road"}
        - type: object
          additionalProperties: false
          required: [type]
          properties:
            type: {const: lane_change, description: "two opposite sine periods of a_y (a double lane change)"}
            period: {$ref: "#/$defs/positive", default: 2.5, description: "period of each sine, s"}
            gap: {type: number, minimum: 0, default: 1.0, description: "straight run between the two periods, s"}
            direction: {enum: [right, left], default: right, description: "right: a_y towards +y first"}
            slope: {type: number, minimum: 0, exclusiveMaximum: 45, default: 0.0, description: "road cross-slope, deg, the right side up"}
            road: {type: string, description: "optional: a key of roads (e.g. the class-E iso_E) driven during the manoeuvre at halfcar.vehicle.speed, on the cross-slope; absent: a flat road"}
        - type: object
          additionalProperties: false
          required: [type]
          properties:
            type: {const: headland_turn, description: "smooth ramp to the steady u^2 / R, hold, ramp out"}
            radius: {$ref: "#/$defs/positive", default: 6.0, description: "turn radius R, m (the threshold speed is sqrt(a R))"}
            ramp: {$ref: "#/$defs/positive", default: 1.5, description: "time to reach (and to leave) the steady u^2 / R, s"}
            hold: {type: number, minimum: 0, default: 4.0, description: "time held at u^2 / R, s"}
            direction: {enum: [right, left], default: right, description: "right: a turn towards +y"}
            slope: {type: number, minimum: 0, exclusiveMaximum: 45, default: 0.0, description: "road cross-slope, deg, the right side up"}
            road: {type: string, description: "optional: a key of roads (e.g. the class-E iso_E) driven during the manoeuvre at halfcar.vehicle.speed, on the cross-slope; absent: a flat road"}
  sweep:
    type: object
    description: >-
      ride sweeps by name (optional; `snakemake sweep` runs them into results/sweep/<name>.nc): every fill x
      ISO 8608 road class x speed x seed, slosh off and on, metrics only
    propertyNames: {pattern: "^[A-Za-z0-9_-]+$"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [source, fills, road_classes, speeds, seeds, duration, dt, batches]
      properties:
        source:
          type: [string, array]
          items: {type: string}
          description: >-
            a key of halfcar.sources (where the equivalent-model parameters come from), or a non-empty list of
            them, each once: the list becomes the dimension parameter_source of the sweep's NetCDF
        fills:
          type: array
          items: {$ref: "#/$defs/fill"}
          minItems: 1
          uniqueItems: true
          description: fills simulated; interpolated (PCHIP, flagged) between the source's identified fills
        road_classes:
          type: array
          items: {enum: [A, B, C, D, E, F, G, H]}
          minItems: 1
          uniqueItems: true
          description: ISO 8608 road classes
        speeds:
          type: array
          items: {$ref: "#/$defs/positive"}
          minItems: 1
          uniqueItems: true
          description: travel speeds, m/s
        seeds:
          type: array
          items: {type: integer, minimum: 0}
          minItems: 1
          uniqueItems: true
          description: road seeds; one seed gives the same normal draws at every class and speed
        coherence: {$ref: "#/$defs/coherence"}
        duration: {type: number, minimum: 2, description: "simulated time, s (at least 2: the roll lag searches +-1 s)"}
        dt: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.005,
             description: "time step, s (below 5 ms: the ISO 2631 weighting filters need their 100 Hz band limit below Nyquist)"}
        batches: {type: integer, minimum: 1,
                  description: "jobs per sweep, each a contiguous slice of the road cases; at most classes x speeds x seeds"}
        vehicle:
          type: object
          additionalProperties: false
          description: >-
            vehicle parameters to vary (optional): each a list of values replacing halfcar.vehicle's; every
            combination is simulated and each varied parameter is a dimension of the sweep's NetCDF
          properties:
            suspension_stiffness: {type: array, items: {$ref: "#/$defs/positive"}, minItems: 1, uniqueItems: true,
                                   description: "suspension stiffness, each side, N/m"}
            suspension_damping: {type: array, items: {$ref: "#/$defs/positive"}, minItems: 1, uniqueItems: true,
                                 description: "suspension damping, each side, N s/m"}
            track_width: {type: array, items: {$ref: "#/$defs/positive"}, minItems: 1, uniqueItems: true,
                          description: "track width, m"}
            tank_height: {type: array, items: {type: number, minimum: 0}, minItems: 1, uniqueItems: true,
                          description: "height of the tank bottom O above the roll axis, m (>= 0)"}
  coupled:
    type: object
    additionalProperties: false
    description: coupled CFD-vehicle reference (issue 17); `snakemake coupled` needs OpenFOAM, the default run reads data_dir
    properties:
      fills: {type: array, items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}, minItems: 1,
              default: [0.1, 0.5, 0.9], description: "fills of the coupled cases (each a configured fill)"}
      roads: {type: array, items: {type: string}, minItems: 1, default: [bump, iso_E],
              description: "roads of the coupled cases (keys of roads)"}
      motion_source: {type: string, default: theory, description: "halfcar.sources key of the one-way motion"}
      sources: {type: array, items: {type: string}, minItems: 1, default: [theory, openfoam, paper_table4],
                description: "halfcar.sources keys of the equivalent models compared"}
      bump_duration: {$ref: "#/$defs/positive", default: 8.0, description: "s, span of a bump road"}
      window: {$ref: "#/$defs/positive", default: 10.0, description: "s, window of a random road"}
      ramp: {$ref: "#/$defs/positive", default: 1.0, description: "s, fade-in of a window"}
      two_way: {type: array, items: {type: string, pattern: "^[A-Za-z0-9_]+/fill_0\\.\\d{3}$"}, default: [],
                description: "cases <road>/fill_<F> iterated to the coupled solution; others one-way only"}
      tolerance: {$ref: "#/$defs/positive", default: 0.01, description: "roll residual at convergence"}
      max_iterations: {type: integer, minimum: 1, default: 5, description: "iterations of a two-way case"}
      relaxation: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.5, description: "first relaxation"}
      scheme: {enum: [aitken, constant, iqn_ils], default: aitken, description: "relaxation scheme"}
      case_overrides:
        type: object
        default: {}
        description: "per-case coupling settings <road>/fill_<F>: {relaxation, scheme, max_iterations} over the block's"
        propertyNames: {pattern: "^[A-Za-z0-9_]+/fill_0\\.\\d{3}$"}
        additionalProperties:
          type: object
          additionalProperties: false
          minProperties: 1
          properties:
            relaxation: {type: number, exclusiveMinimum: 0, maximum: 1}
            scheme: {enum: [aitken, constant, iqn_ils]}
            max_iterations: {type: integer, minimum: 1}
      resolution:
        type: object
        additionalProperties: false
        description: "mesh/scale check of `snakemake coupled`: one-way runs of `cases` again with each variant"
        default: {cases: [], variants: {}}
        properties:
          cases: {type: array, items: {type: string, pattern: "^[A-Za-z0-9_]+/fill_0\\.\\d{3}$"}, default: [],
                  description: "coupled cases <road>/fill_<F> to run again"}
          variants:
            type: object
            default: {}
            description: "name: the cfd.settings changed (cell_size, m; scale)"
            additionalProperties:
              type: object
              additionalProperties: false
              minProperties: 1
              properties:
                cell_size: {$ref: "#/$defs/positive"}
                scale: {$ref: "#/$defs/positive"}
                motion_scale: {$ref: "#/$defs/positive", description: "factor on the whole motion (smoothness probe)"}
                cases: {type: array, minItems: 1, items: {type: string}, description: "cases of this variant"}
      max_roll_angle: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 90, default: 30.0,
                       description: "deg, admissible roll of a tank motion"}
      output_dir: {type: string, pattern: "^(?!data/raw)", default: results/coupled_cfd,
                   description: "where the coupled target writes (not under data/raw)"}
      work_dir: {type: string, default: results/coupled_cases, description: "scratch OpenFOAM cases"}
      data_dir: {type: string, default: data/raw/coupled, description: "committed CFD histories the default run reads"}
      runtime_min: {type: integer, minimum: 1, default: 30, description: "resources.runtime per case, min"}
      rollover:
        type: object
        additionalProperties: false
        description: >-
          CFD check of the dynamic rollover threshold (`snakemake coupled_rollover` needs OpenFOAM; the default run
          reads data_dir): the manoeuvre at the frozen liquid's dynamic threshold amplitude, CFD under the slosh-on
          equivalent half-car's motion (one-way), two_way cases iterated to the coupled solution with the block's
          coupling settings (sloshride.stages.rollover_cfd)
        default: {}
        properties:
          manoeuvre: {type: string, default: path_change,
                      description: "a manoeuvres key on a flat, level road (no slope, no road)"}
          fills: {type: array, items: {$ref: "#/$defs/fill"}, minItems: 1, uniqueItems: true, default: [0.3, 0.5, 0.7],
                  description: "fills of the cases (each in rollover.fills)"}
          source: {type: string, default: openfoam,
                   description: "halfcar.sources key: its rollover results give the amplitude, its half-car the one-way motion"}
          two_way: {type: array, items: {type: string, pattern: "^[A-Za-z0-9_-]+/fill_0\\.\\d{3}$"}, default: [],
                    description: "cases <manoeuvre>/fill_<F> iterated to the coupled solution; others one-way only"}
          data_dir: {type: string, default: data/raw/coupled_rollover,
                     description: "committed CFD histories the default run reads"}
      agreement_roll_rms: {type: number, exclusiveMinimum: 0, default: 0.05,
                           description: "findings: an equivalent model is good enough where |r.m.s. roll error| against coupled_cfd is at most this (fraction)"}
      agreement_peak_ltr: {type: number, exclusiveMinimum: 0, default: 0.10,
                           description: "findings: ... and |peak |LTR| error| against coupled_cfd at most this (fraction)"}
  cfd:
    type: object
    additionalProperties: false
    required: [settings]
    description: the OpenFOAM stage (`snakemake cfd`); optional, the default run does not use it
    properties:
      output_dir: {type: string, pattern: "^(?!data/raw)", default: results/cfd/openfoam,
                   description: "where the cfd target writes the dataset files; not under data/raw"}
      work_dir: {type: string, default: results/cfd_cases, description: "scratch case directories"}
      excitations:
        type: [array, "null"]
        items: {type: string, enum: [step, harmonic]}
        minItems: 1
        uniqueItems: true
        default: null
        description: >-
          the excitations (keys of `excitations`) the cfd target runs; null: every key of `excitations`
      section:
        type: [string, "null"]
        default: null
        description: >-
          the cross-section of the cfd target: null for `tank` (circular), or a key of `shapes.sections` whose
          section (at the capacity of `tank` when equal_area) is circular or elliptical without compartments
          (sloshride.cfd.case.geometry_from_config); give it a matching output_dir, e.g.
          results/cfd/openfoam_elliptical
      foam_bashrc: {type: string, default: /usr/share/openfoam/etc/bashrc, description: "OpenFOAM environment script"}
      niceness: {type: integer, minimum: 0, maximum: 19, default: 10, description: "nice level of the solver"}
      n_procs: {type: integer, minimum: 1, default: 1,
                description: "MPI ranks per case: 1 runs interFoam serially, more decompose the case (the cfd_run rule's threads)"}
      runtime_min: {type: integer, minimum: 1, default: 20, description: "resources.runtime per case, min"}
      mem_mb: {type: integer, minimum: 100, default: 1000, description: "resources.mem_mb per case"}
      settings:
        type: object
        additionalProperties: false
        description: sloshride.cfd.case.CaseSettings, physical units
        properties:
          scale: {$ref: "#/$defs/positive", default: 20.0, description: "geometric scale of the run"}
          cell_size: {$ref: "#/$defs/positive", default: 0.01, description: "physical cell edge, m"}
          end_time: {$ref: "#/$defs/positive", default: 5.0, description: "simulated physical time, s"}
          write_interval: {$ref: "#/$defs/positive", default: 0.1, description: "write interval, s"}
          max_courant: {$ref: "#/$defs/positive", default: 1.0, description: "maxCo"}
          max_alpha_courant: {$ref: "#/$defs/positive", default: 0.5, description: "maxAlphaCo"}
          max_delta_t: {$ref: "#/$defs/positive", default: 0.01, description: "largest physical time step, s"}
          n_correctors: {type: integer, minimum: 1, default: 3, description: "PIMPLE pressure correctors"}
          n_non_orth_correctors: {type: integer, minimum: 0, default: 1, description: "non-orthogonal correctors"}
          n_alpha_subcycles: {type: integer, minimum: 1, default: 2, description: "MULES sub-cycles"}
          c_alpha: {type: number, minimum: 0, default: 1.0, description: "interface compression"}
          water_viscosity: {$ref: "#/$defs/positive", default: 1.0e-6, description: "water kinematic viscosity, m^2/s"}
          air_density: {$ref: "#/$defs/positive", default: 1.2, description: "air density, kg/m^3"}
          air_viscosity: {$ref: "#/$defs/positive", default: 1.48e-5, description: "air kinematic viscosity, m^2/s"}
          monitoring_times: {type: array, items: {$ref: "#/$defs/positive"}, default: [0.3, 0.6, 0.9, 1.2, 1.5, 1.8],
                             description: "free-surface output times, s"}
          surface_lines: {type: integer, minimum: 3, default: 41, description: "vertical sampling lines"}
          surface_points: {type: integer, minimum: 10, default: 200, description: "samples per line"}
          step_spacing: {$ref: "#/$defs/positive", default: 1.0e-4, description: "acceleration-table spacing at the step, s"}
          points_per_period: {type: integer, minimum: 8, default: 200, description: "table nodes per harmonic period"}

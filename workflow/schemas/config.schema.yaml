$schema: "https://json-schema.org/draft/2020-12/schema"
description: Configuration of the PDN reproduction study. Angles in degrees, times in s, torques in N m.
type: object
additionalProperties: false
required: [seed, reports_dir, draws, simulation, plant, controllers, metrics, workspace, calibration, rbf, regulation,
           montecarlo, disturbance, tracking, statistics, definitions, sensitivity, readings]
$defs:
  pos: {type: number, exclusiveMinimum: 0}
  pair: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
  pospair: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 2, maxItems: 2}
  rho: {type: array, items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}, minItems: 2, maxItems: 2,
        description: "rho_i of eq. (7), each in (0, 1)"}
  angle_pair: {type: array, items: {type: number, minimum: -180, maximum: 180}, description: "(q1, q2) in degrees"}
  bounds: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 2, maxItems: 2,
           description: "[low, high] gain bounds, > 0"}
  grid: {type: array, items: {type: integer, minimum: 2, maximum: 200}, minItems: 2, maxItems: 2}
properties:
  seed: {type: integer, minimum: 0, description: "the one seed; all streams are split from it"}
  draws: {type: integer, minimum: 1, maximum: 100, description: "independent Monte Carlo draws of the default (draw 0: the study's); the audit's stability"}
  reports_dir: {type: string, minLength: 1, description: "folder of the tables, figures and README.md (reports for the default config)"}
  simulation:
    type: object
    additionalProperties: false
    required: [sample_period_s, rk4_substeps, saturate_torque, initial_q_deg, initial_qdot_dps]
    properties:
      sample_period_s: {type: number, exclusiveMinimum: 0, maximum: 0.1, description: "control sample period h (s); paper 2.5 ms"}
      rk4_substeps: {type: integer, minimum: 1, maximum: 100, description: "RK4 steps per sample"}
      saturate_torque: {type: boolean}
      initial_q_deg: {$ref: "#/$defs/pair", description: "q(0) in degrees"}
      initial_qdot_dps: {$ref: "#/$defs/pair", description: "qdot(0) in deg/s"}
  plant:
    type: object
    additionalProperties: false
    required: [l_m, tau_max_Nm, kg_Nm, gravity_mps2, coefficients, physical]
    properties:
      l_m: {$ref: "#/$defs/pospair", description: "link lengths (m)"}
      tau_max_Nm: {$ref: "#/$defs/pospair", description: "actuator limits (N m)"}
      kg_Nm: {$ref: "#/$defs/pospair", description: "gravity torque bounds of eq. (6) (N m)"}
      gravity_mps2: {type: number, exclusiveMinimum: 0}
      coefficients:
        type: object
        additionalProperties: false
        description: Table 1 lumped coefficients
        required: [m11_const, m11_cos, m12_const, m12_cos, m22, c11, c12, c21, g1, g2, b1, b2]
        properties:
          m11_const: {$ref: "#/$defs/pos"}
          m11_cos: {type: number}
          m12_const: {type: number}
          m12_cos: {type: number}
          m22: {$ref: "#/$defs/pos"}
          c11: {type: number}
          c12: {type: number}
          c21: {type: number}
          g1: {type: number}
          g2: {type: number}
          b1: {type: number, minimum: 0}
          b2: {type: number, minimum: 0}
      physical:
        type: object
        additionalProperties: false
        description: docs/interpretations.md §7 link parameters (kg, m, kg m^2)
        required: [m1_kg, lc1_m, I1_kgm2, m2_kg, lc2_m, I2_kgm2]
        properties:
          m1_kg: {$ref: "#/$defs/pos"}
          lc1_m: {$ref: "#/$defs/pos"}
          I1_kgm2: {$ref: "#/$defs/pos"}
          m2_kg: {$ref: "#/$defs/pos"}
          lc2_m: {$ref: "#/$defs/pos"}
          I2_kgm2: {$ref: "#/$defs/pos"}
  controllers:
    type: object
    additionalProperties: false
    required: [pd, tanh, pdn]
    properties:
      pd:
        type: object
        additionalProperties: false
        required: [kp, rho]
        properties: {kp: {$ref: "#/$defs/pospair", description: "k_p > 0"}, rho: {$ref: "#/$defs/rho"}}
      tanh:
        type: object
        additionalProperties: false
        required: [kp, rho, velocity]
        properties:
          kp: {$ref: "#/$defs/pospair", description: "k_p > 0"}
          rho: {$ref: "#/$defs/rho"}
          velocity: {enum: [saturated, linear], description: "the velocity term of (18): -Kv tanh(q_dot) or -Kv q_dot"}
      pdn:
        type: object
        additionalProperties: false
        required: [rho]
        properties: {rho: {$ref: "#/$defs/rho"}}
  metrics:
    type: object
    additionalProperties: false
    required: [settling_band, settling_min_step_deg]
    properties:
      settling_band: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, description: "fraction of |q~_i(0)|, in (0, 1)"}
      settling_min_step_deg: {type: number, exclusiveMinimum: 0, description: "band reference for joints not commanded to move"}
  workspace:
    type: object
    additionalProperties: false
    required: [q1_range_deg, q2_range_deg, grid, split, layout]
    properties:
      q1_range_deg: {$ref: "#/$defs/pair"}
      q2_range_deg: {$ref: "#/$defs/pair"}
      grid: {$ref: "#/$defs/grid", description: "points per joint axis"}
      split: {enum: [checkerboard, random], description: "training half: checkerboard of the grid cells, or a seeded random half"}
      layout: {enum: [grid, scatter], description: "grid nodes, or one seeded uniform point per grid cell"}
  calibration:
    type: object
    additionalProperties: false
    required: [horizon_s, kp1_bounds, kp2_bounds, coarse_grid, refine_grid, limits, chunks, objective, settling_bank,
               initial_state]
    properties:
      horizon_s: {type: number, exclusiveMinimum: 0, maximum: 60}
      kp1_bounds: {$ref: "#/$defs/bounds"}
      kp2_bounds: {$ref: "#/$defs/bounds"}
      coarse_grid: {$ref: "#/$defs/grid"}
      refine_grid: {$ref: "#/$defs/grid"}
      chunks: {type: integer, minimum: 1, maximum: 1000, description: "Snakemake jobs"}
      objective: {enum: [min_L2, max_gain, min_gain, min_settling], description: "which feasible gain pair is chosen"}
      initial_state: {enum: [hanging, previous_point], description: "where each point's runs start: at rest hanging (simulation.initial_q_deg), or at rest on the previous point of the workspace list"}
      settling_bank:
        type: object
        additionalProperties: false
        required: [bands, min_step_deg]
        description: "settling definitions (metrics.settling_band x metrics.settling_min_step_deg) the calibration sweep keeps; the selection needs the configured one among them"
        properties:
          bands: {type: array, items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}, minItems: 1, uniqueItems: true}
          min_step_deg: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 1, uniqueItems: true}
      limits:
        type: object
        additionalProperties: false
        required: [overshoot_pct, settling_s, tau_Nm, qdot_dps]
        properties:
          overshoot_pct: {$ref: "#/$defs/pos"}
          settling_s: {$ref: "#/$defs/pos"}
          tau_Nm: {$ref: "#/$defs/pospair"}
          qdot_dps: {$ref: "#/$defs/pospair"}
  rbf:
    type: object
    additionalProperties: false
    required: [sigma_deg, sigma_rule, strict_condition11, kp_floor, max_condition_number, positivity_grid]
    properties:
      sigma_deg: {$ref: "#/$defs/pospair", description: "Gaussian widths (deg); paper 7.8, 13.8"}
      sigma_rule: {enum: [fixed, rule11]}
      strict_condition11: {type: boolean}
      kp_floor: {$ref: "#/$defs/pospair", description: "positivity floor of k_p(q_d), > 0"}
      max_condition_number: {type: number, exclusiveMinimum: 1}
      positivity_grid: {type: integer, minimum: 5, maximum: 1000}
  regulation:
    type: object
    additionalProperties: false
    required: [setpoint_deg, horizon_s, lyapunov_tolerance_rel, continuous]
    properties:
      setpoint_deg: {$ref: "#/$defs/angle_pair"}
      horizon_s: {type: number, exclusiveMinimum: 0, maximum: 600}
      lyapunov_tolerance_rel: {type: number, minimum: 0, description: "allowed relative increase of V between samples"}
      continuous:
        type: object
        additionalProperties: false
        description: "the variable-step solver reading the regulation's torques in continuous time (pdnstudy.dynamics.continuous)"
        required: [method, rtol, atol]
        properties:
          method: {enum: [RK45, RK23, DOP853, LSODA, BDF, Radau]}
          rtol: {type: number, exclusiveMinimum: 0, maximum: 1}
          atol: {type: number, exclusiveMinimum: 0}
  montecarlo:
    type: object
    additionalProperties: false
    required: [trials, setpoints_deg, rel_sd, rel_bound, mode, horizon_s, chunk_size, distribution, perturb,
               controller_gravity, replicate, stepinfo_threshold, final_window_s]
    properties:
      trials: {type: integer, minimum: 2, maximum: 10000000, description: "trials per set-point, >= 2"}
      setpoints_deg: {type: array, minItems: 1, items: {$ref: "#/$defs/angle_pair"}}
      rel_sd: {type: number, exclusiveMinimum: 0, maximum: 1, description: "sd of the relative perturbation"}
      rel_bound: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, description: "truncation bound, in (0, 1)"}
      mode: {enum: [coefficients, physical]}
      distribution: {enum: [truncnorm, uniform], description: "relative perturbation: truncated Gaussian or uniform on +-rel_bound"}
      perturb: {enum: [all, inertial, payload], description: "which parameters of the mode are perturbed"}
      controller_gravity: {enum: [nominal, plant], description: "gravity model inside the controllers"}
      horizon_s: {type: number, exclusiveMinimum: 0, maximum: 600}
      chunk_size: {type: integer, minimum: 1, description: "trials per Snakemake job"}
      replicate: {type: integer, minimum: 0, description: "seed replicate: 0 the study, r > 0 an independent draw"}
      stepinfo_threshold: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, description: "stepinfo settling threshold"}
      final_window_s: {type: number, exclusiveMinimum: 0, description: "the final window of the bank's window error"}
  disturbance:
    type: object
    additionalProperties: false
    required: [setpoint_deg, joint, torque_Nm, start_s, duration_s, horizon_s, recovery_band_deg, window, initial_state]
    properties:
      setpoint_deg: {$ref: "#/$defs/angle_pair"}
      joint: {enum: [1, 2]}
      torque_Nm: {type: number}
      start_s: {type: number, minimum: 0}
      duration_s: {$ref: "#/$defs/pos"}
      horizon_s: {$ref: "#/$defs/pos"}
      recovery_band_deg: {$ref: "#/$defs/pos"}
      window: {enum: [held_sample, exact], description: "pulse rounded to the sample grid, or averaged exactly over each sample"}
      initial_state: {enum: [hanging, setpoint], description: "at rest at simulation.initial_q_deg, or at rest on the set-point"}
  tracking:
    type: object
    additionalProperties: false
    required: [n_points, duration_s, owl_center_m, owl_height_m, initial_state, reference]
    properties:
      n_points: {type: integer, minimum: 20, maximum: 5000}
      duration_s: {$ref: "#/$defs/pos"}
      owl_center_m: {$ref: "#/$defs/pair"}
      owl_height_m: {$ref: "#/$defs/pos"}
      initial_state: {enum: [first_point, hanging], description: "at rest on the first owl point, or at simulation.initial_q_deg"}
      reference: {enum: [steps, interpolated], description: "set-point held per point, or interpolated linearly between points"}
  statistics:
    type: object
    additionalProperties: false
    required: [alpha, ci_level, bootstrap_resamples, ci_method]
    properties:
      alpha: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      ci_level: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      bootstrap_resamples: {type: integer, minimum: 100}
      ci_method: {enum: [percentile, BCa]}
  definitions:
    type: object
    additionalProperties: false
    description: "which definition of a metric the audit reads (pdnstudy.dynamics.metric_bank.DEFINITIONS)"
    required: [settling, e_final, torque_instant, regulation_L2, tracking_L2, tracking_error, energy, ranking, pooled, percent_of,
               calibrated]
    properties:
      settling: {enum: [last_exit, stepinfo, stepinfo_peak]}
      e_final: {enum: [abs_at_T, signed_at_T, final_window, at_settling]}
      torque_instant: {enum: [first_sample, after_first_step, continuous_step]}
      regulation_L2: {enum: [rms, mean_square, joint1, joint2]}
      tracking_L2: {enum: [rms, mean_square]}
      tracking_error: {enum: [held_step, path, cartesian]}
      energy: {enum: [eq20, no_gravity, net_work]}
      ranking: {enum: [paired, medians]}
      pooled: {enum: [concatenated, stratified, normalised]}
      percent_of: {enum: [worse, better]}
      calibrated: {enum: [all_points, training_points]}
  readings:
    type: object
    additionalProperties: false
    description: "the reading space (data/readings.yaml): robustness threshold, refutations, posterior"
    required: [run, axes, robust_fraction, refute_level, posterior]
    properties:
      run: {type: boolean, description: "run the reading space with the default (false: the default reading alone)"}
      axes: {type: array, items: {type: string}, uniqueItems: true, description: "axes of data/readings.yaml to vary; empty: every axis"}
      robust_fraction: {type: number, exclusiveMinimum: 0, maximum: 1}
      refute_level: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1,
                     description: "two-sided level of a check's Student's t critical value"}
      posterior:
        type: object
        additionalProperties: false
        required: [identified_mass, credible, misfit_top, sbc_papers]
        properties:
          identified_mass: {type: number, exclusiveMinimum: 0, maximum: 1,
                            description: "an axis is identified when one value holds this much of the posterior"}
          credible: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, description: "level of the credible sets and intervals"}
          misfit_top: {type: integer, minimum: 1, maximum: 100, description: "worst-fitting numbers listed per factor's most likely cell"}
          sbc_papers: {type: integer, minimum: 0, maximum: 10000, description: "synthetic papers of the calibration check"}
  sensitivity:
    type: object
    additionalProperties: false
    required: [variants, run]
    properties:
      run:
        type: array
        uniqueItems: true
        items: {type: string}
        description: "the variants to run (names defined under variants); a list, so another config file replaces it"
      variants:
        type: object
        description: "name -> partial config merged over the default"
        propertyNames: {pattern: "^[a-z][a-z0-9_]*$", not: {const: default}}
        additionalProperties: {type: object}

# Default configuration: every number the paper fixes, with the paper's value.
# Angles in degrees unless a key says otherwise; dynamics run in radians.
seed: 20251005                    # the one seed; every random stream is split from it (SeedSequence)
reports_dir: reports              # where the tables, figures and README.md go (another config: another folder)
draws: 10                         # the default's Monte Carlo under this many independent draws (draw 0: the study's);
                                  # each claim's stability is the share of draws giving its verdict

simulation:
  sample_period_s: 0.0025         # Section 4.3: 2.5 ms
  rk4_substeps: 1                 # fixed RK4 steps per sample (zero-order-hold torque)
  saturate_torque: false          # clip torques at tau_max_Nm (off: the paper's laws are unsaturated)
  initial_q_deg: [0.0, 0.0]       # docs/interpretations.md §3: start hanging at rest
  initial_qdot_dps: [0.0, 0.0]

plant:                            # Table 1
  l_m: [0.45, 0.45]
  tau_max_Nm: [150.0, 15.0]
  kg_Nm: [40.28, 1.81]
  gravity_mps2: 9.81
  coefficients: {m11_const: 2.351, m11_cos: 0.167, m12_const: 0.102, m12_cos: 0.083, m22: 0.102,
                 c11: 0.167, c12: 0.083, c21: 0.084, g1: 3.92, g2: 0.186, b1: 2.288, b2: 0.175}
  physical: {m1_kg: 23.902, lc1_m: 0.091, I1_kgm2: 1.266, m2_kg: 3.880, lc2_m: 0.048, I2_kgm2: 0.093}

controllers:                      # Section 4.1
  pd:   {kp: [157.0, 6.3], rho: [0.3, 0.45]}
  tanh: {kp: [100.0, 6.3], rho: [0.65, 0.65], velocity: saturated}  # velocity: saturated tanh(q_dot) (18) | linear
  pdn:  {rho: [0.3, 0.45]}

metrics:
  settling_band: 0.05             # docs/interpretations.md §8: fraction of |q~_i(0)|
  settling_min_step_deg: 1.0      # band reference for a joint not commanded to move (|q~_i(0)| < this)

workspace:                        # Fig. 1b stand-in: a joint-space grid below the shoulder
  q1_range_deg: [-70.0, 10.0]
  q2_range_deg: [50.0, 150.0]
  grid: [10, 10]                  # 100 desired positions
  split: checkerboard             # 50 training / 50 held-out: checkerboard | random (seeded)
  layout: grid                    # grid | scatter (one seeded point per grid cell, like Fig. 1b)

calibration:                      # Section 4.1 criteria for the 100 gains
  horizon_s: 5.0
  kp1_bounds: [20.0, 400.0]
  kp2_bounds: [1.0, 30.0]
  coarse_grid: [16, 16]           # candidate gain pairs per point, log-spaced
  refine_grid: [9, 9]             # second pass around the best candidate
  limits: {overshoot_pct: 1.0, settling_s: 2.5, tau_Nm: [150.0, 15.0], qdot_dps: [135.0, 270.0]}
  chunks: 1                       # jobs per calibration (the results do not depend on it; more for a cluster)
  objective: min_L2               # min_L2 | max_gain | min_gain | min_settling among the feasible gains
  initial_state: hanging          # hanging (at rest at simulation.initial_q_deg) | previous_point (at rest on the previous point)
  settling_bank: {bands: [0.02, 0.05], min_step_deg: [0.1, 1.0, 20.0]}  # settling definitions the sweep keeps

rbf:                              # eq. (9), (11), (12)
  sigma_deg: [7.8, 13.8]
  sigma_rule: fixed               # fixed | rule11 (largest sigma with every off-diagonal activation < 0.5)
  strict_condition11: false       # true: refuse a sigma that violates (11)
  kp_floor: [1.0, 0.1]            # positivity floor of the gain maps (Section 3.2 needs k_p > 0)
  max_condition_number: 1.0e+12
  positivity_grid: 81             # points per axis of the dense check grid

regulation:                       # Fig. 3-4
  setpoint_deg: [-40.0, 120.0]
  horizon_s: 5.0
  lyapunov_tolerance_rel: 1.0e-6  # largest allowed sample-to-sample increase of V (13), relative to max(V(0), V at metrics.settling_min_step_deg)
  continuous: {method: RK45, rtol: 1.0e-3, atol: 1.0e-6}  # the torques read in continuous time
                                  # (definitions.torque_instant: continuous_step): MATLAB ode45's default tolerances

montecarlo:                       # Fig. 5-6 and Section 4.2 statistics
  trials: 200
  setpoints_deg: [[-40.0, 120.0], [0.0, 90.0], [-20.0, 140.0]]
  rel_sd: 0.05                    # docs/interpretations.md §9: sd of the relative perturbation
  rel_bound: 0.15                 # truncation at +-15 %
  mode: coefficients              # coefficients | physical
  distribution: truncnorm         # truncnorm (sd rel_sd, cut at rel_bound) | uniform (+-rel_bound)
  perturb: all                    # all | inertial | payload: which parameters of the mode move
  controller_gravity: nominal     # nominal | plant: the controllers' g(q) model
  horizon_s: 3.0
  chunk_size: 200                 # trials per Snakemake job (one job per set-point at 200 trials)
  stepinfo_threshold: 0.02        # the metric bank's stepinfo settling times: MATLAB's default 2 %
  final_window_s: 0.3             # the bank's final-window error: the mean |e| over the last 0.3 s (10 % of T)
  replicate: 0                    # seed replicate: 0 is the study; r > 0 an independent draw (pdnstudy.config.study_entropy)

disturbance:                      # Fig. 7
  setpoint_deg: [-40.0, 120.0]
  joint: 2
  torque_Nm: 6.0
  start_s: 3.0
  duration_s: 0.15
  horizon_s: 6.0
  recovery_band_deg: 1.0
  window: held_sample             # held_sample (pulse rounded to the sample grid) | exact (its overlap with each sample)
  initial_state: hanging          # hanging (at simulation.initial_q_deg, as Fig. 3) | setpoint (at rest on the set-point)

tracking:                         # Fig. 8, Section 4.3
  n_points: 200
  duration_s: 25.0
  owl_center_m: [0.20, -0.51]   # bounding-box centre of our owl (Fig. 8a is not published)
  owl_height_m: 0.25
  initial_state: first_point      # first_point (at rest on owl point 1) | hanging (simulation.initial_q_deg)
  reference: steps                # steps (each point held duration/n) | interpolated (linear between points)

statistics:
  alpha: 0.05
  ci_level: 0.95
  bootstrap_resamples: 2000
  ci_method: percentile           # percentile | BCa

definitions:                      # which measured definition the audit reads (pdnstudy.dynamics.metric_bank; docs/reading_space.md)
  settling: last_exit             # last_exit (band of the initial error) | stepinfo | stepinfo_peak (MATLAB's)
  e_final: abs_at_T               # abs_at_T |q~(T)| | signed_at_T | final_window (mean |q~| over the last final_window_s) |
                                  # at_settling (|q~| at the joint's settling time)
  torque_instant: first_sample    # first_sample (tau at t = 0) | after_first_step (the first sample after t = 0) |
                                  # continuous_step (a variable-step solver's first step)
  regulation_L2: rms              # the regulation's L2 (Fig. 3b): rms, eq. (19) | mean_square (its square) | joint1 | joint2 (one joint's)
  tracking_L2: rms                # the tracking's L2 (Fig. 8e): rms, eq. (19) | mean_square (its square, as Fig. 6's "L2 - i.e. ||e||^2")
  tracking_error: held_step       # held_step (against the commanded point) | path (against the owl path between points) |
                                  # cartesian (the end effector's distance to the owl path, mm)
  energy: eq20                    # eq20 |tau . q_dot| | no_gravity (tau - g(q)) | net_work (signed tau . q_dot)
  ranking: paired                 # paired (median of paired differences and its CI) | medians (the marginal medians)
  pooled: concatenated            # the pooled Kruskal-Wallis: concatenated (one test over the three set-points) |
                                  # stratified (per set-point, H summed) | normalised (each set-point / its median |x|)
  percent_of: worse               # "x % better than" in % of the worse controller's median | better (of the better one's)
  calibrated: all_points          # the calibration's claims over all_points (100) | training_points (the 50 the networks fit)

readings:                         # the reading space of data/readings.yaml (pdnstudy.readings)
  # On in the default run: the design's readings and the posterior (docs/reading_space.md; its cost is what
  # benchmarks/bench_study.py measures); config/default_only.yaml turns it off.
  run: true                       # run the design and the posterior with the default (false: the default alone)
  axes: []                        # the axes of data/readings.yaml to vary (empty: every axis)
  robust_fraction: 0.9            # a claim is robust when this share of admissible readings gives the default's verdict
  refute_level: 0.99              # a check refutes beyond Student's t at this two-sided level (df: seed draws - 1)
  posterior:                      # the factorised posterior over the grid (pdnstudy.readings.posterior)
    identified_mass: 0.9          # an axis is identified when one value holds this share of the posterior
    credible: 0.9                 # level of the credible sets (axes) and intervals (latents)
    misfit_top: 3                 # posterior_misfit.csv: the worst-fitting numbers of each factor's most likely cell
    sbc_papers: 20                # synthetic papers of the calibration check (sbc.csv)

sensitivity:                      # variants of the same rules: only overrides are listed
  run: [band_2pct, sd_10pct, physical, horizon_5s, bca]
  variants:
    band_2pct: {metrics: {settling_band: 0.02}}
    sd_10pct: {montecarlo: {rel_sd: 0.10}}
    physical: {montecarlo: {mode: physical}}
    horizon_5s: {montecarlo: {horizon_s: 5.0}}
    bca: {statistics: {ci_method: BCa}}   # the CIs decide Monte Carlo verdicts

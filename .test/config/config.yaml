# Tiny end-to-end configuration for CI and the pipeline tests:
#   snakemake --cores 2 --configfile .test/config/config.yaml
# Every key of config/config.yaml is here (the schema requires them all); only the costs are shrunk:
# 6 Monte Carlo trials in 2 chunks per set-point, a 5x5 + 3x3 gain search per workspace point,
# 200 bootstrap resamples, 3 s regulation/disturbance runs and a 40-point owl tracked in 5 s.
# The workspace keeps its 10x10 grid (the 100 points are cheap). The numbers are NOT the paper's:
# the audit verdicts of this run are a smoke test, not a reproduction.
seed: 20251005
reports_dir: .test/reports        # never the committed reports/ (git-ignored)
draws: 2                          # the default's Monte Carlo under 2 draws (the audit's stability)

simulation:
  sample_period_s: 0.0025
  rk4_substeps: 1
  saturate_torque: false
  initial_q_deg: [0.0, 0.0]
  initial_qdot_dps: [0.0, 0.0]

plant:
  l_m: [0.45, 0.45]
  tau_max_Nm: [150.0, 15.0]
  kg_Nm: [40.28, 1.81]
  gravity_mps2: 9.81
  coefficients: {m11_const: 2.351, m11_cos: 0.167, m12_const: 0.102, m12_cos: 0.083, m22: 0.102,
                 c11: 0.167, c12: 0.083, c21: 0.084, g1: 3.92, g2: 0.186, b1: 2.288, b2: 0.175}
  physical: {m1_kg: 23.902, lc1_m: 0.091, I1_kgm2: 1.266, m2_kg: 3.880, lc2_m: 0.048, I2_kgm2: 0.093}

controllers:
  pd:   {kp: [157.0, 6.3], rho: [0.3, 0.45]}
  tanh: {kp: [100.0, 6.3], rho: [0.65, 0.65], velocity: saturated}
  pdn:  {rho: [0.3, 0.45]}

metrics:
  settling_band: 0.05
  settling_min_step_deg: 1.0

workspace:
  q1_range_deg: [-70.0, 10.0]
  q2_range_deg: [50.0, 150.0]
  grid: [10, 10]                  # the 100 points: cheap, and the RBF fit needs them
  split: checkerboard
  layout: grid

calibration:
  horizon_s: 3.0                  # longer than limits.settling_s, so settling can be judged
  kp1_bounds: [20.0, 400.0]
  kp2_bounds: [1.0, 30.0]
  coarse_grid: [5, 5]
  refine_grid: [3, 3]
  limits: {overshoot_pct: 1.0, settling_s: 2.5, tau_Nm: [150.0, 15.0], qdot_dps: [135.0, 270.0]}
  chunks: 2
  objective: min_L2
  initial_state: hanging
  settling_bank: {bands: [0.02, 0.05], min_step_deg: [0.1, 1.0, 20.0]}  # settling definitions the sweep keeps

rbf:
  sigma_deg: [7.8, 13.8]
  sigma_rule: fixed
  strict_condition11: false
  kp_floor: [1.0, 0.1]
  max_condition_number: 1.0e+12
  positivity_grid: 41

regulation:
  setpoint_deg: [-40.0, 120.0]
  horizon_s: 3.0
  lyapunov_tolerance_rel: 1.0e-6
  continuous: {method: RK45, rtol: 1.0e-3, atol: 1.0e-6}

montecarlo:
  trials: 6
  setpoints_deg: [[-40.0, 120.0], [0.0, 90.0], [-20.0, 140.0]]
  rel_sd: 0.05
  rel_bound: 0.15
  mode: coefficients
  distribution: truncnorm
  perturb: all
  controller_gravity: nominal
  horizon_s: 3.0                  # the paper's T = 3 s (ISE/T = its boxplot "L2")
  chunk_size: 6                   # 1 job per set-point (a test reruns with 2 to show chunking changes nothing)
  stepinfo_threshold: 0.02        # the metric bank's stepinfo settling times: MATLAB's default 2 %
  final_window_s: 0.3             # the bank's final-window error: the mean |e| over the last 0.3 s (10 % of T)
  replicate: 0                    # seed replicate: 0 is the study; r > 0 an independent draw (pdnstudy.config.study_entropy)

disturbance:
  setpoint_deg: [-40.0, 120.0]
  joint: 2
  torque_Nm: 6.0
  start_s: 2.0
  duration_s: 0.15
  horizon_s: 3.0
  recovery_band_deg: 1.0
  window: held_sample
  initial_state: hanging

tracking:
  n_points: 40                    # 5 s / 2.5 ms = 2000 samples, 50 per owl point
  duration_s: 5.0
  owl_center_m: [0.20, -0.51]
  owl_height_m: 0.25
  initial_state: first_point
  reference: steps

statistics:
  alpha: 0.05
  ci_level: 0.95
  bootstrap_resamples: 200
  ci_method: percentile

definitions:                      # which measured definition the audit reads (pdnstudy.dynamics.metric_bank; docs/reading_space.md)
  settling: last_exit             # last_exit (band of the initial error) | stepinfo | stepinfo_peak (MATLAB's)
  e_final: abs_at_T               # abs_at_T |q~(T)| | signed_at_T | final_window (mean |q~| over the last final_window_s)
  torque_instant: first_sample
  regulation_L2: rms
  tracking_L2: rms
  tracking_error: held_step
  energy: eq20
  ranking: paired
  pooled: concatenated
  percent_of: worse
  calibrated: all_points

readings:
  run: true
  axes: [mc_sd, ci_method, tracking_start]   # three cheap axes: a small design
  robust_fraction: 0.9
  refute_level: 0.99
  posterior:                      # the factorised posterior over the grid (pdnstudy.readings.posterior)
    identified_mass: 0.9          # an axis is identified when one value holds this share of the posterior
    credible: 0.9                 # level of the credible sets (axes) and intervals (latents)
    misfit_top: 3                 # posterior_misfit.csv: the worst-fitting numbers of each factor's most likely cell
    sbc_papers: 4                 # synthetic papers of the calibration check (sbc.csv)

sensitivity:                      # two variants: one reruns the Monte Carlo, one reuses the default's
  run: [band_2pct, bca]
  variants:
    band_2pct: {metrics: {settling_band: 0.02}}
    bca: {statistics: {ci_method: BCa}}

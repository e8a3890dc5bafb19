# The reading space: every place where the paper leaves a choice unpublished or ambiguous, with
# the readings of it. Validated by workflow/schemas/readings.schema.yaml and
# pdnstudy.readings.validate_readings (which also checks that every axis's first value is today's
# default config and that every value's override gives a valid config).
#
# An axis: `id`, `what` (the choice), `paper` (where the paper says or fails to say it: section,
# a short quote, and `says`: states | ambiguous | silent), and `values`. The first value is the
# default reading (what config/config.yaml does today); each value has an `id`, `text` (what the
# axis's quote does with it: `states` it, `allows` it, or `contradicts` it), a one-line `reason`
# and `set`, a partial config merged over the default (the config keys it sets). A `contradicts`
# value is a misreport hypothesis (the paper did this but wrote otherwise): it runs one at a time,
# in its own table, and never counts as a plausible reading. A value may list `moot` axes, which
# have no effect under it (set back to their default, so readings that differ only there are one
# reading). A reading picks one value per axis; two axes never set the same key.
#
# `checks`: numbers the paper reports that some readings cannot produce (pdnstudy.readings.refutations).
# The reproduced quantity (a width hi - lo or a ratio num / den of two audited claims' reproduced
# values) is held against the paper's own (the same of the claims' paper values): the reading is
# refuted when they differ beyond Student's t at readings.refute_level in standard errors, the error
# combining the quantity's spread over the default's seed replicates (ours and, as a draw of the same
# kind, the paper's) and the paper's printed precision. A check may say which axis value the paper's
# number pins analytically (`implies`: axis, value, why); the readings page compares the fit with it.
version: 2
axes:
  # ----------------------------------------------------------------- Monte Carlo (Section 4.2)
  - id: mc_sd
    what: standard deviation of the relative plant perturbation
    paper: {section: "4.2", says: silent,
            quote: "truncated Gaussian perturbations ($\\pm 15\\%$) applied to all the Tab. 1 coefficients"}
    values:
      - {id: sd5, text: allows, reason: "truncation at 3 sd, the usual reading of a +-15 % truncated Gaussian",
         set: {montecarlo: {rel_sd: 0.05}}}
      - {id: sd2p5, text: allows, reason: "truncation at 6 sd: +-15 % as a hard safety bound that is almost never reached",
         set: {montecarlo: {rel_sd: 0.025}}}
      - {id: sd7p5, text: allows, reason: "truncation at 2 sd: a wide spread clipped at the stated bound",
         set: {montecarlo: {rel_sd: 0.075}}}
  - id: mc_distribution
    what: shape of the relative perturbation
    paper: {section: "4.2", says: ambiguous,
            quote: "truncated Gaussian perturbations ($\\pm 15\\%$)"}
    values:
      - {id: truncnorm, text: states, reason: "the words: a Gaussian truncated at +-15 %",
         set: {montecarlo: {distribution: truncnorm}}}
      - {id: uniform, text: contradicts, reason: "+-15 % as the range of a uniform draw (rel_sd unused), a common Monte Carlo default; the text says Gaussian",
         set: {montecarlo: {distribution: uniform}}, moot: [mc_sd]}
  - id: mc_perturbed
    what: which plant parameters are perturbed
    paper: {section: "4.2", says: ambiguous,
            quote: "for example, payload-driven changes in link-2 mass and center of mass ... applied to all the Tab. 1 coefficients"}
    values:
      - {id: coef_all, text: states, reason: "the words: every Table 1 coefficient on its own",
         set: {montecarlo: {mode: coefficients, perturb: all}}}
      - {id: coef_inertial, text: contradicts, reason: "only M(q) and C(q, qdot) uncertain, gravity and friction identified; the text says all the coefficients",
         set: {montecarlo: {mode: coefficients, perturb: inertial}}}
      - {id: phys_all, text: allows, reason: "the link masses, lengths and inertias behind Table 1, so every plant is a physical arm",
         set: {montecarlo: {mode: physical, perturb: all}}}
      - {id: phys_payload, text: contradicts, reason: "the paper's own example, link-2 mass and centre of mass only; the text applies it to all the coefficients",
         set: {montecarlo: {mode: physical, perturb: payload}}}
  - id: mc_controller_gravity
    what: gravity model inside the controllers during the Monte Carlo
    paper: {section: "3", says: silent,
            quote: "even when the parameters of the dynamic model (1) are not available"}
    values:
      - {id: nominal, text: states, reason: "the controllers know only the nominal Table 1 model (the point of a robustness study)",
         set: {montecarlo: {controller_gravity: nominal}}}
      - {id: plant, text: contradicts, reason: "one parameter set shared by the plant and g(q) in (5), (8), (18); the text says the model is not available",
         set: {montecarlo: {controller_gravity: plant}}}
  - id: mc_horizon
    what: length of each Monte Carlo run (T of ISE, L2 and e(t_s))
    paper: {section: "4.2", says: silent,
            quote: "Steady-state error at final time, $e_1(t_s)$"}
    values:
      - {id: T3s, text: allows, reason: "the paper's ISE / L2 medians have ratio 3.0 (3573/1191), i.e. L2 = ISE/T with T = 3 s",
         set: {montecarlo: {horizon_s: 3.0}}}
      - {id: T5s, text: allows, reason: "the 5 s horizon of the regulation runs of Fig. 3",
         set: {montecarlo: {horizon_s: 5.0}}}
  # ----------------------------------------------------------------- metric definitions
  - id: settling_band
    what: settling band of T_s, as a fraction of the joint's initial error
    paper: {section: "4.2", says: silent,
            quote: "PDN attains the smallest median $T_s(q_1) = 0.773$ s"}
    values:
      - {id: band5, text: allows, reason: "the paper's nominal settling times are consistent with 5 %",
         set: {metrics: {settling_band: 0.05}}}
      - {id: band2, text: allows, reason: "2 % is the other textbook band",
         set: {metrics: {settling_band: 0.02}}}
  - id: settling_reference
    what: band reference (deg) of a joint not commanded to move, e.g. q1 at the set-point (0, 90) deg
    paper: {section: "4.2", says: silent,
            quote: "we pooled the Monte Carlo data across the three set-points $(-40^\\circ, 120^\\circ)$, $(0^\\circ, 90^\\circ)$"}
    values:
      - {id: ref1deg, text: allows, reason: "a 1 deg floor: the band of an unmoved joint is band x 1 deg",
         set: {metrics: {settling_min_step_deg: 1.0}}}
      - {id: ref0p1deg, text: allows, reason: "a near-absolute band: any residual tremor of the unmoved joint counts",
         set: {metrics: {settling_min_step_deg: 0.1}}}
      - {id: ref20deg, text: allows, reason: "the band of the smallest commanded step in the study (20 deg at (-20, 140))",
         set: {metrics: {settling_min_step_deg: 20.0}}}
  - id: settling_algorithm
    what: how T_s is computed from a run (the metric bank measures every one in the same simulation)
    paper: {section: "4.2", says: silent,
            quote: "PDN attains the smallest median $T_s(q_1) = 0.773$ s"}
    values:
      - {id: last_exit, text: allows, reason: "the last exit from a band of the joint's initial error, around the set-point",
         set: {definitions: {settling: last_exit}}}
      - {id: stepinfo, text: allows, reason: "MATLAB's stepinfo (the paper ran MATLAB): 2 % of |y_final - y_init| around the last sample",
         set: {definitions: {settling: stepinfo}}}
      - {id: stepinfo_peak, text: allows, reason: "stepinfo as documented before R2021a: 2 % of the peak deviation from the last sample",
         set: {definitions: {settling: stepinfo_peak}}}
  - id: e_final_summary
    what: what the steady-state error e_i(t_s) of a Monte Carlo run is
    paper: {section: "4.2", says: ambiguous,
            quote: "Steady-state error at final time, $e_1(t_s)$"}
    values:
      - {id: abs_at_T, text: states, reason: "the magnitude of the error at the final sample",
         set: {definitions: {e_final: abs_at_T}}}
      - {id: signed_at_T, text: allows, reason: "the error at the final sample with its sign (medians of signed errors)",
         set: {definitions: {e_final: signed_at_T}}}
      - {id: final_window, text: contradicts, reason: "the mean |error| over the last 0.3 s, a steady-state estimate; the text says at final time",
         set: {definitions: {e_final: final_window}}}
      - {id: at_settling, text: contradicts, reason: "t_s read as the settling time, as the notation e_i(t_s) has it: |error| when the joint settles; the text says at final time",
         set: {definitions: {e_final: at_settling}}}
  - id: recovery_band
    what: band (deg) within which q2 counts as recovered after the disturbance pulse
    paper: {section: "4.2", says: silent,
            quote: "PD shows the smallest excursion and the fastest recovery"}
    values:
      - {id: rec1deg, text: allows, reason: "1 deg, the visual resolution of Fig. 7",
         set: {disturbance: {recovery_band_deg: 1.0}}}
      - {id: rec0p5deg, text: allows, reason: "a stricter recovery",
         set: {disturbance: {recovery_band_deg: 0.5}}}
      - {id: rec2deg, text: allows, reason: "a looser recovery (about 10 % of the excursion)",
         set: {disturbance: {recovery_band_deg: 2.0}}}
  - id: ci_method
    what: bootstrap interval method for the medians
    paper: {section: "4.2", says: silent,
            quote: "complemented it with bootstrap 95% confidence intervals for the medians"}
    values:
      - {id: percentile, text: allows, reason: "the default of most tools and the simplest bootstrap interval",
         set: {statistics: {ci_method: percentile}}}
      - {id: bca, text: allows, reason: "MATLAB's bootci default is BCa (the paper ran MATLAB)",
         set: {statistics: {ci_method: BCa}}}
  - id: torque_instant
    what: the instant at which the "initial" and "peak" torques of Fig. 4 are read (the regulation stage writes both)
    paper: {section: "4.2", says: silent,
            quote: "torque τ_1 shows a sharp negative peak at the start (-107.46 Nm and -102.48 Nm, respectively)"}
    values:
      - {id: first_sample, text: allows, reason: "the control sample at t = 0, the torque the law applies to the initial error",
         set: {definitions: {torque_instant: first_sample}}}
      - {id: after_first_step, text: allows, reason: "the torque one sample period (2.5 ms) after t = 0, the first one a plot of the sampled loop's output would mark after the initial state",
         set: {definitions: {torque_instant: after_first_step}}}
      - {id: continuous_step, text: allows, reason: "a continuous-time loop (\"Matlab simulations\") by a variable-step solver with ode45's default tolerances, read at its first step",
         set: {definitions: {torque_instant: continuous_step}}}
  - id: ranking_rule
    what: how a Monte Carlo ranking between controllers is decided
    paper: {section: "4.2", says: states,
            quote: "PDN attains the smallest median $T_s(q_1) = 0.773$ s"}
    values:
      - {id: paired, text: allows, reason: "the median of the paired differences (same plant) and its bootstrap CI, against the equivalence margin",
         set: {definitions: {ranking: paired}}}
      - {id: medians, text: states, reason: "the marginal medians against the equivalence margin, as the paper ranks (the smallest median)",
         set: {definitions: {ranking: medians}}}
  - id: regulation_L2
    what: the L2 norm of Fig. 3b's comparison (the regulation stage writes each)
    paper: {section: "4.2", says: states,
            quote: "Fig. 3 shows the error responses and $\\mathcal{L}_2(\\tilde{q})$ norms (root-mean-square RMS error)"}
    values:
      - {id: rms, text: states, reason: "eq. (19), the RMS of the error norm over the run",
         set: {definitions: {regulation_L2: rms}}}
      - {id: mean_square, text: contradicts, reason: "its square, as Fig. 6's caption writes \"L2 - i.e., ||e||^2\"; the text says RMS",
         set: {definitions: {regulation_L2: mean_square}}}
      - {id: joint1, text: contradicts, reason: "eq. (19) of joint 1's error alone; eq. (19) takes the norm over both joints",
         set: {definitions: {regulation_L2: joint1}}}
      - {id: joint2, text: contradicts, reason: "eq. (19) of joint 2's error alone; eq. (19) takes the norm over both joints",
         set: {definitions: {regulation_L2: joint2}}}
  - id: pooled_test
    what: what the pooled Kruskal-Wallis test over the three set-points is (the statistics stage writes all three)
    paper: {section: "4.2", says: ambiguous,
            quote: "we pooled the Monte Carlo data across the three set-points ... and applied a Kruskal–Wallis test"}
    values:
      - {id: concatenated, text: states, reason: "one test over the three set-points' trials put together, as the words say",
         set: {definitions: {pooled: concatenated}}}
      - {id: stratified, text: contradicts, reason: "a test per set-point, H summed on the summed degrees of freedom: pooled evidence without the set-points' offsets; the text applies one test to the pooled data",
         set: {definitions: {pooled: stratified}}}
      - {id: normalised, text: allows, reason: "each set-point's values divided by their median |x| before one test, so no set-point dominates by its scale",
         set: {definitions: {pooled: normalised}}}
  - id: percent_comparator
    what: of whose median a Monte Carlo "x % better" is (the statistics stage writes both)
    paper: {section: "4.2", says: states,
            quote: "a 32.8% reduction relative to Tanh"}
    values:
      - {id: worse, text: states, reason: "in % of the worse controller's median, the one improved over",
         set: {definitions: {percent_of: worse}}}
      - {id: better, text: contradicts, reason: "the difference in % of the better controller's own median; the text says relative to the worse one",
         set: {definitions: {percent_of: better}}}
  - id: regulation_horizon
    what: T of the regulation runs (Fig. 3-4), hence of the L2 percentages of Fig. 3b
    paper: {section: "4.2", says: silent,
            quote: "the position errors decrease, reaching a steady state in around 2.5 seconds"}
    values:
      - {id: T5s, text: allows, reason: "twice the 2.5 s settling, long enough to show the steady state",
         set: {regulation: {horizon_s: 5.0}}}
      - {id: T10s, text: allows, reason: "a long plot window; L2 is diluted by the steady state",
         set: {regulation: {horizon_s: 10.0}}}
  # ----------------------------------------------------------------- calibration and RBF (Section 3.1, 4.1)
  - id: calibration_objective
    what: which of the gain pairs that meet the criteria is chosen at a workspace point
    paper: {section: "4.1", says: ambiguous,
            quote: "The tuning process aimed to optimize the 100 gains to meet the following criteria"}
    values:
      - {id: min_L2, text: allows, reason: "optimize = least error (eq. 19) within the limits",
         set: {calibration: {objective: min_L2}}}
      - {id: max_gain, text: allows, reason: "the largest gains the limits allow, the spirit of the bound (6)",
         set: {calibration: {objective: max_gain}}}
      - {id: min_gain, text: allows, reason: "the smallest gains that still meet the criteria (least effort)",
         set: {calibration: {objective: min_gain}}}
      - {id: min_settling, text: allows, reason: "optimize the stated response time",
         set: {calibration: {objective: min_settling}}}
  - id: calibration_horizon
    what: length of each calibration run (the horizon of the L2 that is optimized)
    paper: {section: "4.1", says: silent, quote: "a response time under 2.5 second"}
    values:
      - {id: T5s, text: allows, reason: "the regulation horizon, twice the response-time limit",
         set: {calibration: {horizon_s: 5.0}}}
      - {id: T3s, text: allows, reason: "the Monte Carlo horizon",
         set: {calibration: {horizon_s: 3.0}}}
  - id: calibration_start
    what: where each calibration run starts
    paper: {section: "1", says: ambiguous,
            quote: "the manipulator can trace a series of consecutive points in space (where the previous point serves as the initial condition)"}
    values:
      - {id: hanging, text: allows, reason: "at rest hanging, as every experiment of Section 4 starts (docs/interpretations.md §3)",
         set: {calibration: {initial_state: hanging}}}
      - {id: previous_point, text: allows, reason: "at rest on the previous workspace point, the first from hanging: Section 1's sequence of set-points",
         set: {calibration: {initial_state: previous_point}}}
  - id: hundred_gains
    what: which points "the 100 gains" are (the calibration stage calibrates all 100; the audit reads either)
    paper: {section: "4.1", says: ambiguous,
            quote: "selecting 50 of the 100 desired positions shown in Fig. 1b. The tuning process aimed to optimize the 100 gains"}
    values:
      - {id: all_points, text: allows, reason: "a gain pair at each of the 100 desired positions, 50 of which then train the networks",
         set: {definitions: {calibrated: all_points}}}
      - {id: training_points, text: allows, reason: "50 points x 2 joints: only the 50 training points are calibrated, so the criteria's claims are about those",
         set: {definitions: {calibrated: training_points}}}
  - id: workspace_layout
    what: layout of the 100 desired positions of Fig. 1b (not published)
    paper: {section: "4.1", says: silent,
            quote: "selecting 50 of the 100 desired positions shown in Fig. 1b"}
    values:
      - {id: grid, text: allows, reason: "an even joint-space grid, the simplest deterministic cover",
         set: {workspace: {layout: grid}}}
      - {id: scatter, text: allows, reason: "Fig. 1b looks scattered: one seeded point per grid cell",
         set: {workspace: {layout: scatter}}}
  - id: workspace_region
    what: joint-space region the desired positions cover
    paper: {section: "3.1", says: silent,
            quote: "Select m desired positions distributed within the manipulator's workspace (see Fig. 1b)"}
    values:
      - {id: box70, text: allows, reason: "q1 in [-70, 10], q2 in [50, 150] deg: all set-points and the owl inside, below the shoulder",
         set: {workspace: {q1_range_deg: [-70.0, 10.0], q2_range_deg: [50.0, 150.0]}}}
      - {id: box60, text: allows, reason: "a tighter box around the set-points and the owl, denser training points",
         set: {workspace: {q1_range_deg: [-60.0, 10.0], q2_range_deg: [60.0, 150.0]}}}
      - {id: box80, text: allows, reason: "a wider box, closer to the whole lower workspace",
         set: {workspace: {q1_range_deg: [-80.0, 10.0], q2_range_deg: [40.0, 150.0]}}}
  - id: training_split
    what: which 50 of the 100 points train the networks
    paper: {section: "4.1", says: silent,
            quote: "selecting 50 of the 100 desired positions"}
    values:
      - {id: checkerboard, text: allows, reason: "every other point, evenly spread, the rest held out for validation",
         set: {workspace: {split: checkerboard}}}
      - {id: random, text: allows, reason: "a seeded random half",
         set: {workspace: {split: random}}}
  - id: rbf_sigma
    what: Gaussian widths of the networks (eq. 9, 11)
    paper: {section: "4.1", says: ambiguous,
            quote: "The condition in (11) is satisfied with $\\sigma_1 = 7.8$ and $\\sigma_2 = 13.8$"}
    values:
      - {id: paper, text: states, reason: "the paper's widths, whatever our centres",
         set: {rbf: {sigma_rule: fixed}}}
      - {id: rule11, text: allows, reason: "the widths that satisfy (11) on our centres, which is what the paper's sentence asks",
         set: {rbf: {sigma_rule: rule11}}}
  # ----------------------------------------------------------------- experiments
  - id: torque_saturation
    what: whether the simulated actuators clip the torques at tau_max
    paper: {section: "4.1", says: ambiguous,
            quote: "These torque and joint velocity limits were set to prevent actuator saturation"}
    values:
      - {id: unclipped, text: allows, reason: "the laws (5), (8), (18) as written; the limits are design criteria",
         set: {simulation: {saturate_torque: false}}}
      - {id: clipped, text: allows, reason: "a simulated actuator that saturates at 150 / 15 N m",
         set: {simulation: {saturate_torque: true}}}
  - id: owl_geometry
    what: scale and placement of the owl in the workspace (Fig. 8a, not published)
    paper: {section: "4.3", says: silent,
            quote: "the ideal trajectory ... in the shape of an owl interpolated from 200 points"}
    values:
      - {id: owl25cm, text: allows, reason: "a 0.25 m owl in the middle of the training region",
         set: {tracking: {owl_center_m: [0.20, -0.51], owl_height_m: 0.25}}}
      - {id: owl40cm, text: allows, reason: "a large owl filling the training region: bigger steps, higher speeds ('near the saturation limits')",
         set: {tracking: {owl_center_m: [0.20, -0.51], owl_height_m: 0.40}}}
      - {id: owl15cm, text: allows, reason: "a small owl: small steps, the regime where set-point-dependent gains matter least",
         set: {tracking: {owl_center_m: [0.20, -0.51], owl_height_m: 0.15}}}
      - {id: owl30cm_low, text: allows, reason: "a 0.30 m owl placed lower and nearer the shoulder's vertical",
         set: {tracking: {owl_center_m: [0.10, -0.60], owl_height_m: 0.30}}}
  - id: tanh_velocity
    what: the velocity term of the Tanh law (18)
    paper: {section: "4.1", says: states,
            quote: "\\tau = \\text{diag}\\{\\tanh(k_{pi})\\} \\tilde{q} - \\text{diag}\\{\\tanh(k_{vi})\\} \\dot{q} + g(q)"}
    values:
      - {id: saturated, text: states, reason: "both actions bounded, -Kv tanh(qdot) (docs/interpretations.md §2; 'soft-limits the proportional and derivative actions')",
         set: {controllers: {tanh: {velocity: saturated}}}}
      - {id: linear, text: contradicts, reason: "the printed (18) leaves qdot outside the tanh: a saturated proportional action and a linear damping; the text bounds both actions",
         set: {controllers: {tanh: {velocity: linear}}}}
  - id: disturbance_setpoint
    what: the set-point of the disturbance experiment (Fig. 7)
    paper: {section: "4.2", says: silent,
            quote: "an external disturbance was applied at joint 2: a 6 Nm torque starting at $t = 3$ s and lasting 0.15 s"}
    values:
      - {id: sp_m40_120, text: allows, reason: "the regulation set-point of Fig. 3-6",
         set: {disturbance: {setpoint_deg: [-40.0, 120.0]}}}
      - {id: sp_0_90, text: allows, reason: "the Monte Carlo's second set-point",
         set: {disturbance: {setpoint_deg: [0.0, 90.0]}}}
      - {id: sp_m20_140, text: allows, reason: "the Monte Carlo's third set-point",
         set: {disturbance: {setpoint_deg: [-20.0, 140.0]}}}
  - id: disturbance_start
    what: the initial state of the disturbance run
    paper: {section: "4.2", says: silent,
            quote: "Disturbance Rejection to a 6 Nm, 0.15 s Torque Pulse at Joint 2 ($t = 3$ s)"}
    values:
      - {id: hanging, text: allows, reason: "at rest hanging, as the regulation runs, settled well before the pulse at 3 s",
         set: {disturbance: {initial_state: hanging}}}
      - {id: at_setpoint, text: allows, reason: "at rest on the set-point, the usual start of a disturbance-rejection test",
         set: {disturbance: {initial_state: setpoint}}}
  - id: tracking_start
    what: initial state of the tracking run
    paper: {section: "1", says: ambiguous,
            quote: "the manipulator can trace a series of consecutive points in space (where the previous point serves as the initial condition)"}
    values:
      - {id: first_point, text: states, reason: "at rest on the first owl point, the previous point as initial condition",
         set: {tracking: {initial_state: first_point}}}
      - {id: hanging, text: allows, reason: "at rest hanging, q(0) = 0, as in the regulation runs: a large first transient",
         set: {tracking: {initial_state: hanging}}}
  - id: tracking_reference
    what: the set-point signal between owl points
    paper: {section: "4.3", says: ambiguous,
            quote: "interpolated from 200 points and completed in 25 seconds ... with a sampling period of 2.5 ms, corresponding to 10,000 samples"}
    values:
      - {id: steps, text: allows, reason: "point-to-point: each point held 25 s / 200, the paper's framing (Section 1, 4.3 title)",
         set: {tracking: {reference: steps}}}
      - {id: interpolated, text: allows, reason: "the set-point moves linearly between points at every sample",
         set: {tracking: {reference: interpolated}}}
  - id: tracking_L2
    what: which L2 the tracking percentages of Fig. 8e compare
    paper: {section: "4.3", says: ambiguous,
            quote: "the PDN controller shows the best performance in terms of accumulated position error, with the lowest \\mathcal{L}_2 norm (73.48%)"}
    values:
      - {id: rms, text: allows, reason: "eq. (19), the RMS error the regulation section names",
         set: {definitions: {tracking_L2: rms}}}
      - {id: mean_square, text: allows, reason: "its square, as Fig. 6 uses 'L2 - i.e., ||e||^2' for the time-normalised error",
         set: {definitions: {tracking_L2: mean_square}}}
  - id: tracking_error
    what: the error the tracking L2 accumulates
    paper: {section: "4.3", says: silent,
            quote: "Fig. 8a shows the ideal trajectory that the robot should follow"}
    values:
      - {id: held_step, text: allows, reason: "q_d - q with q_d the owl point the controller is given, held for 25 s / 200",
         set: {definitions: {tracking_error: held_step}}}
      - {id: path, text: allows, reason: "against the ideal trajectory of Fig. 8a, the owl path interpolated between the points",
         set: {definitions: {tracking_error: path}}}
      - {id: cartesian, text: allows, reason: "the end effector's distance to that trajectory in the plane of Fig. 8a (mm), the owl being a Cartesian shape",
         set: {definitions: {tracking_error: cartesian}}}
  - id: tracking_energy
    what: the energy of Fig. 8f
    paper: {section: "4.3", says: states,
            quote: "E(\\tau, \\dot{q}) = \\int_0^T |\\tau_1(t)\\dot{q}_1(t) + \\tau_2(t)\\dot{q}_2(t)| dt"}
    values:
      - {id: eq20, text: states, reason: "eq. (20) with the whole applied torque",
         set: {definitions: {energy: eq20}}}
      - {id: no_gravity, text: contradicts, reason: "eq. (20) with the feedback torque only, tau - g(q), as if the gravity compensation (the same for every law) were not counted; (20) takes the applied tau",
         set: {definitions: {energy: no_gravity}}}
      - {id: net_work, text: contradicts, reason: "the net mechanical work, the integral without the absolute value; (20) takes |.|",
         set: {definitions: {energy: net_work}}}
checks:
  - id: ci_Ts1_PDN_width
    what: "width of the 95 % CI of PDN's median Ts(q1), single set-point (paper [0.768, 0.779])"
    kind: width
    claims: [mc1_Ts1_PDN_ci_low, mc1_Ts1_PDN_ci_high]
  - id: ci_Ts2_Tanh_width
    what: "width of the 95 % CI of Tanh's median Ts(q2), single set-point (paper [1.068, 1.150])"
    kind: width
    claims: [mc1_Ts2_Tanh_ci_low, mc1_Ts2_Tanh_ci_high]
  - id: ci_e2_PD_width
    what: "width of the 95 % CI of PD's median e2(t_s), single set-point (paper [0.068, 0.260])"
    kind: width
    claims: [mc1_e2_PD_ci_low, mc1_e2_PD_ci_high]
  - id: ise_over_l2_single
    what: "ratio of the Tanh ISE and L2 medians, single set-point (paper 3573 / 1191 = 3.0, the horizon if L2 = ISE/T)"
    kind: ratio
    claims: [mc1_ISE_Tanh_median, mc1_L2_Tanh_median]
    implies: {axis: mc_horizon, value: T3s,
              why: "L2 = ISE / T makes the ratio of the medians the horizon: 3573 / 1191 = 3.0 s"}

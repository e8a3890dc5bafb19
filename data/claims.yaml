# Claims of Muñiz-Montero, Sánchez-Gaspariano & Lemus-López (2025), one claim per number.
# This file is the ONLY place where the paper's numbers live. They are compared against the
# pipeline's tables by the audit package (src/pdnstudy/audit/) and never feed a reproduced value.
#
# Format: a list of mappings with id, section, quote (exact, short), kind, check, unit, value,
# rule, quantity (table checks: {table, where, column, by?, reduce?, key?, threshold?, ci?, per?,
# label?}; a plain string for formula / not_checkable), inputs (formula), optional caveat
# (appended to the note) and optional paper_text (how the paper's value is printed, which sets
# its precision). A value claim's `value` may be {expr, inputs}: a number the paper implies
# (e.g. a worst median from "best median + % improvement"); its precision follows from the
# printed precision of the inputs.
#
# kind: result (decided by what the pipeline simulated), consistency (the paper's own numbers
#       against each other or physics), setup (a value the study is configured with).
# A result claim also names its family (one quantity or statement of the paper; default its id),
# its role in it (primary | bound | implied | twin | probe; default primary), stand_in (owl |
# points) when its outcome rests on an input the paper does not publish, and, on a primary of a
# family that is not reproduced, its cause ("<one of the fixed causes>: <why>"). The family rule,
# the roles and the causes are in docs/verdict_rules.md ("Families", "Causes").
# check: value | bound | ranking | significance | formula | not_checkable.
#
# The verdict rules (families mc / mc_bound / deterministic, limits, rankings by paired evidence,
# censoring, margins and their reasons) are stated once, in docs/verdict_rules.md, and
# implemented in src/pdnstudy/audit/verdicts.py. No claim carries its own tolerance; a value rule says
# only which family it belongs to and, where the paper states them, its own CI (paper_ci), an
# interval ("about -20 to -25": half_width) or the reference of a "% of" number (reference).

- id: tune_kp1_rule
  section: '2'
  quote: 'can be theoretically approximated according to the tuning rule [11]'
  kind: setup
  check: value
  unit: Nm/rad
  value: {expr: (tau_max - kg) / radians(err_deg), inputs: {tau_max: 150, kg: 40.28, err_deg: 40}}
  quantity: {table: tuning_rule, where: {joint: 1}, column: kp_rule, label: rule (6) bound on k_p1}
  rule: {}
  caveat: initial error 40 deg from rest at q(0) = 0 (docs/interpretations.md §3)

- id: tune_kp2_rule
  section: '2'
  quote: 'can be theoretically approximated according to the tuning rule [11]'
  kind: setup
  check: value
  unit: Nm/rad
  value: {expr: (tau_max - kg) / radians(err_deg), inputs: {tau_max: 15, kg: 1.81, err_deg: 120}}
  quantity: {table: tuning_rule, where: {joint: 2}, column: kp_rule, label: rule (6) bound on k_p2}
  rule: {}
  caveat: initial error 120 deg from rest at q(0) = 0 (docs/interpretations.md §3)

- id: tune_kp1_consistency
  section: '4.1'
  quote: '$k_{p1} = 157$'
  kind: consistency
  check: formula
  unit: Nm/rad
  value: 157
  quantity: rule (6) with Table 1 (tau1_max, k_g1) and q~1(0) = 40 deg vs the PD gain k_p1
  inputs: {tau_max: 150, kg: 40.28, err_deg: 40}
  rule: {expr: (tau_max - kg) / radians(err_deg), expect: 157, tol: 0.5}
  caveat: (6) is an upper bound; 157 < 157.16 satisfies it

- id: tune_kp2_consistency
  section: '4.1'
  quote: '$k_{p2} = 6.3$'
  kind: consistency
  check: formula
  unit: Nm/rad
  value: 6.3
  quantity: rule (6) with Table 1 (tau2_max, k_g2) and q~2(0) = 120 deg vs the PD gain k_p2
  inputs: {tau_max: 15, kg: 1.81, err_deg: 120}
  rule: {expr: (tau_max - kg) / radians(err_deg), expect: 6.3, tol: 0.05}
  caveat: strictly, 6.3 exceeds the bound 6.298 of (6) by 0.002 (rounding)

- id: cfg_PD_kp1
  section: '4.1'
  quote: '$k_{p1} = 157$'
  kind: setup
  check: value
  unit: Nm/rad
  value: 157
  quantity: {table: regulation, where: {controller: PD}, column: kp1, label: PD gain k_p1 used}
  rule: {}

- id: cfg_PD_kp2
  section: '4.1'
  quote: '$k_{p2} = 6.3$'
  kind: setup
  check: value
  unit: Nm/rad
  value: 6.3
  quantity: {table: regulation, where: {controller: PD}, column: kp2, label: PD gain k_p2 used}
  rule: {}

- id: cfg_PD_kv1
  section: '4.1'
  quote: '$k_{v1} = 0.3k_{p1}$'
  kind: setup
  check: value
  unit: Nm s/rad
  value: {expr: rho * kp, inputs: {rho: 0.3, kp: 157}}
  quantity: {table: regulation, where: {controller: PD}, column: kv1, label: PD gain k_v1 used}
  rule: {}

- id: cfg_PD_kv2
  section: '4.1'
  quote: '$k_{v2} = 0.45k_{p2}$'
  kind: setup
  check: value
  unit: Nm s/rad
  value: {expr: rho * kp, inputs: {rho: 0.45, kp: 6.3}}
  quantity: {table: regulation, where: {controller: PD}, column: kv2, label: PD gain k_v2 used}
  rule: {}

- id: cfg_Tanh_kp1
  section: '4.1'
  quote: 'with $k_{p1} = 100$'
  kind: setup
  check: value
  unit: Nm
  value: 100
  quantity: {table: regulation, where: {controller: Tanh}, column: kp1, label: Tanh gain k_p1 used}
  rule: {}

- id: cfg_Tanh_kp2
  section: '4.1'
  quote: '$k_{p2} = 6.3$'
  kind: setup
  check: value
  unit: Nm
  value: 6.3
  quantity: {table: regulation, where: {controller: Tanh}, column: kp2, label: Tanh gain k_p2 used}
  rule: {}

- id: cfg_Tanh_kv1
  section: '4.1'
  quote: '$k_{v1} = 0.65k_{p1}$'
  kind: setup
  check: value
  unit: Nm
  value: {expr: rho * kp, inputs: {rho: 0.65, kp: 100}}
  quantity: {table: regulation, where: {controller: Tanh}, column: kv1, label: Tanh gain k_v1 used}
  rule: {}

- id: cfg_Tanh_kv2
  section: '4.1'
  quote: '$k_{v2} = 0.65k_{p2}$'
  kind: setup
  check: value
  unit: Nm
  value: {expr: rho * kp, inputs: {rho: 0.65, kp: 6.3}}
  quantity: {table: regulation, where: {controller: Tanh}, column: kv2, label: Tanh gain k_v2 used}
  rule: {}

- id: rbf_sigma1
  section: '4.1'
  quote: '$\sigma_1 = 7.8$'
  kind: setup
  check: value
  unit: deg
  value: 7.8
  quantity: {table: rbf_fit, where: {joint: 1}, column: sigma_deg, label: RBF width sigma_1}
  rule: {}

- id: rbf_sigma2
  section: '4.1'
  quote: '$\sigma_2 = 13.8$'
  kind: setup
  check: value
  unit: deg
  value: 13.8
  quantity: {table: rbf_fit, where: {joint: 2}, column: sigma_deg, label: RBF width sigma_2}
  rule: {}

- id: rbf_cond11_joint1
  section: '4.1'
  quote: 'The condition in (11) is satisfied with $\sigma_1 = 7.8$'
  kind: result
  stand_in: points
  family: rbf_cond11
  check: bound
  unit: '-'
  value: < 0.5
  quantity: {table: rbf_fit, where: {joint: 1}, column: max_offdiag_activation, label: 'largest off-diagonal Gaussian activation, network 1'}
  rule: {op: <, limit: 0.5}

- id: rbf_cond11_joint2
  section: '4.1'
  quote: '$\sigma_2 = 13.8$'
  kind: result
  stand_in: points
  family: rbf_cond11
  check: bound
  unit: '-'
  value: < 0.5
  quantity: {table: rbf_fit, where: {joint: 2}, column: max_offdiag_activation, label: 'largest off-diagonal Gaussian activation, network 2'}
  rule: {op: <, limit: 0.5}

- id: rbf_kp1_positive
  section: '4.1'
  quote: 'the obtained functions $k_{p1}(q_d) > 0$'
  kind: result
  stand_in: points
  family: rbf_kp_positive
  check: bound
  unit: Nm/rad
  value: '> 0'
  quantity: {table: rbf_fit, where: {joint: 1}, column: kp_min_workspace, label: minimum of k_p1(q_d) over the workspace}
  rule: {op: '>', limit: 0}
  caveat: our maps carry a positivity floor (config rbf.kp_floor); rbf_fit.floor_fraction says how much of the workspace needs it

- id: rbf_kp2_positive
  section: '4.1'
  quote: '$k_{p2}(q_d) > 0$'
  kind: result
  stand_in: points
  family: rbf_kp_positive
  check: bound
  unit: Nm/rad
  value: '> 0'
  quantity: {table: rbf_fit, where: {joint: 2}, column: kp_min_workspace, label: minimum of k_p2(q_d) over the workspace}
  rule: {op: '>', limit: 0}
  caveat: our maps carry a positivity floor (config rbf.kp_floor); rbf_fit.floor_fraction says how much of the workspace needs it

- id: rbf_n_train
  section: '4.1'
  quote: 'selecting 50 of the 100 desired positions'
  kind: setup
  check: value
  unit: points
  value: 50
  quantity: {table: rbf_fit, where: {joint: 1}, column: n_train, label: training points per network}
  rule: {}

- id: fig1b_points
  section: '3.1'
  quote: 'Desired positions in the workspace for RBF training'
  kind: setup
  check: not_checkable
  unit: '-'
  value: 100 points of Fig. 1b
  quantity: workspace training / held-out points
  reason: the 100 workspace points of Fig. 1b are not published; ours are a deterministic grid from the config (docs/interpretations.md §10)

- id: calib_gains
  section: '4.1'
  quote: 'The tuning process aimed to optimize the 100 gains'
  kind: setup
  check: not_checkable
  unit: Nm/rad
  value: 100 calibrated gain pairs
  quantity: calibrated k_p1, k_p2 at the 100 points
  reason: the paper publishes neither the 100 calibrated gain pairs nor their achieved overshoot / settling, so the calibration can be re-run but not compared

- id: reg_overshoot1_PDN
  section: '4.1'
  quote: 'less than 1% overshoot'
  kind: result
  family: reg_overshoot_PDN
  check: bound
  unit: '%'
  value: < 1
  quantity: {table: regulation, where: {controller: PDN}, column: overshoot1_pct, label: PDN overshoot of q1}
  rule: {op: <, limit: 1.0}
  caveat: criterion stated for the calibrated training points; checked at the regulation set-point, where PDN's gains are interpolated

- id: reg_overshoot2_PDN
  section: '4.1'
  quote: 'less than 1% overshoot'
  kind: result
  family: reg_overshoot_PDN
  check: bound
  unit: '%'
  value: < 1
  quantity: {table: regulation, where: {controller: PDN}, column: overshoot2_pct, label: PDN overshoot of q2}
  rule: {op: <, limit: 1.0}
  caveat: criterion stated for the calibrated training points; checked at the regulation set-point, where PDN's gains are interpolated

- id: stab_lyapunov
  section: '3.2'
  quote: 'Thus, global stability of the equilibrium point'
  kind: result
  family: stab_lyapunov
  check: bound
  unit: '-'
  value: V-dot <= 0
  quantity: {table: stability, column: passes, reduce: all, label: Lyapunov function (13) non-increasing along the PD and PDN trajectories}
  rule: {op: '>=', limit: 1}
  caveat: numerical check with the tolerance for Table 1's rounded C (docs/interpretations.md §6)

- id: reg_L2_PD_pct
  section: '4.2'
  quote: 'with values of 99.62% and 96.1%'
  kind: result
  family: reg_L2_PD_pct
  cause: 'stand-in input: PDN''s gains at the set-point are interpolated from gains calibrated on our stand-in workspace points (the paper''s 100 points are not published, docs/interpretations.md §10, §19)'
  check: value
  unit: '% of PDN'
  value: 99.62
  quantity: {table: regulation, where: {controller: PD}, column: L2_pct_of_PDN, label: 'L2 of PD, % of PDN'}
  rule: {reference: 100}

- id: reg_L2_Tanh_pct
  section: '4.2'
  quote: 'with values of 99.62% and 96.1%'
  kind: result
  family: reg_L2_Tanh_pct
  cause: 'stand-in input: PDN''s gains at the set-point are interpolated from gains calibrated on our stand-in workspace points (the paper''s 100 points are not published, docs/interpretations.md §10, §19)'
  check: value
  unit: '% of PDN'
  value: 96.1
  quantity: {table: regulation, where: {controller: Tanh}, column: L2_pct_of_PDN, label: 'L2 of Tanh, % of PDN'}
  rule: {reference: 100}

- id: reg_L2_ranking
  section: '4.2'
  quote: 'the Tanh controller offers a slight advantage by minimizing the \mathcal{L}_2 norm'
  kind: result
  family: reg_L2_ranking
  check: ranking
  unit: deg
  value: [Tanh, PD, PDN]
  quantity: {table: regulation, by: controller, column: L2_deg, label: regulation L2 (RMS) ranking}
  rule: {evidence: numerical, lower_is_better: true}

- id: reg_Ts1_max
  section: '4.2'
  quote: 'reaching a steady state in around 2.5 seconds'
  kind: result
  family: reg_Ts1_max
  check: value
  unit: s
  value: 2.5
  paper_text: around 2.5
  quantity: {table: regulation, column: Ts1_s, reduce: max, label: 'settling time of q1, slowest controller'}
  rule: {half_width: 0.5}
  caveat: '''around 2.5 seconds'' read two-sided, 2.0 to 3.0 s (the nearest values one would call ''around 2'' or ''around 3'' are excluded); a faster response does not pass'

- id: reg_Ts2_max
  section: '4.2'
  quote: 'reaching a steady state also around 2.5 seconds'
  kind: result
  family: reg_Ts2_max
  cause: 'interpretation: the settling band is not stated; ours is 5 % of the initial error (docs/interpretations.md §8)'
  check: value
  unit: s
  value: 2.5
  paper_text: around 2.5
  quantity: {table: regulation, column: Ts2_s, reduce: max, label: 'settling time of q2, slowest controller'}
  rule: {half_width: 0.5}
  caveat: '''around 2.5 seconds'' read two-sided, 2.0 to 3.0 s (the nearest values one would call ''around 2'' or ''around 3'' are excluded); a faster response does not pass'

- id: reg_tau1_peak_PD
  section: '4.2'
  quote: '(-107.46 Nm and -102.48 Nm, respectively)'
  kind: result
  family: reg_tau1_peak_PD
  check: value
  unit: Nm
  value: -107.46
  quantity: {table: regulation, where: {controller: PD}, column: tau1_peak_Nm, label: PD peak tau1}
  rule: {}

- id: reg_tau1_peak_PDN
  section: '4.2'
  quote: '(-107.46 Nm and -102.48 Nm, respectively)'
  kind: result
  family: reg_tau1_peak_PDN
  check: value
  unit: Nm
  value: -102.48
  quantity: {table: regulation, where: {controller: PDN}, column: tau1_peak_Nm, label: PDN peak tau1}
  rule: {}

- id: reg_tau2_peak_PD
  section: '4.2'
  quote: '(12.69 Nm in the PD and 11.51 Nm in the PDN'
  kind: result
  family: reg_tau2_peak_PD
  check: value
  unit: Nm
  value: 12.69
  quantity: {table: regulation, where: {controller: PD}, column: tau2_peak_Nm, label: PD peak tau2}
  rule: {}

- id: reg_tau2_peak_PDN
  section: '4.2'
  quote: '(12.69 Nm in the PD and 11.51 Nm in the PDN'
  kind: result
  family: reg_tau2_peak_PDN
  check: value
  unit: Nm
  value: 11.51
  quantity: {table: regulation, where: {controller: PDN}, column: tau2_peak_Nm, label: PDN peak tau2}
  rule: {}

- id: reg_tau1_limit
  section: '4.2'
  quote: 'still within actuator limit of 150 Nm'
  kind: result
  family: reg_tau1_limit
  check: bound
  unit: Nm
  value: < 150
  quantity: {table: regulation, column: tau1_peak_Nm, key: abs, reduce: max, label: largest |tau1| of any controller}
  rule: {op: <, limit: 150}

- id: reg_tau2_limit
  section: '4.2'
  quote: 'still within actuator limit of 15 Nm'
  kind: result
  family: reg_tau2_peak_PDN
  cause: 'stand-in input: PDN''s gains at the set-point are interpolated from gains calibrated on our stand-in workspace points (the paper''s 100 points are not published, docs/interpretations.md §10, §19); the 15.21 Nm peak is PDN''s'
  check: bound
  unit: Nm
  value: < 15
  quantity: {table: regulation, column: tau2_peak_Nm, key: abs, reduce: max, label: largest |tau2| of any controller}
  rule: {op: <, limit: 15}

- id: reg_tau1_initial_Tanh
  section: '4.2'
  quote: 'initial of -58.74 Nm'
  kind: result
  family: reg_tau1_initial_Tanh
  check: value
  unit: Nm
  value: -58.74
  quantity: {table: regulation, where: {controller: Tanh}, column: tau1_initial_Nm, label: Tanh initial tau1}
  rule: {}

- id: reg_tau2_initial_Tanh
  section: '4.2'
  quote: 'initial of 5.75 Nm'
  kind: result
  family: reg_tau2_initial_Tanh
  cause: 'interpretation: Tanh''s torque at t = 0 follows from eq. (18) as read and the initial state at rest, q(0) = 0 (docs/interpretations.md §2, §3)'
  check: value
  unit: Nm
  value: 5.75
  quantity: {table: regulation, where: {controller: Tanh}, column: tau2_initial_Nm, label: Tanh initial tau2}
  rule: {}

- id: reg_tau1_lower_Tanh
  section: '4.2'
  quote: 'The Tanh regulator generates lower torques than the PD and PDN controllers'
  kind: result
  family: reg_tau1_lower_Tanh
  check: ranking
  unit: Nm
  value: {best: Tanh}
  quantity: {table: regulation, by: controller, column: tau1_peak_Nm, key: abs, label: peak |tau1| ranking}
  rule: {evidence: numerical, lower_is_better: true}

- id: reg_tau2_lower_Tanh
  section: '4.2'
  quote: 'The Tanh regulator generates lower torques than the PD and PDN controllers'
  kind: result
  family: reg_tau2_lower_Tanh
  check: ranking
  unit: Nm
  value: {best: Tanh}
  quantity: {table: regulation, by: controller, column: tau2_peak_Nm, key: abs, label: peak |tau2| ranking}
  rule: {evidence: numerical, lower_is_better: true}

- id: reg_tau1_final_PD_PDN
  section: '4.2'
  quote: 'stabilizing near to $\tau_1 = -2.9$ Nm'
  kind: result
  family: reg_tau1_final_PD_PDN
  cause: 'inconsistent in paper: -2.9 Nm contradicts the paper''s own Table 1 gravity term (consistency claim reg_tau1_final_vs_gravity)'
  check: value
  unit: Nm
  value: -2.9
  quantity: {table: regulation, where: {controller: [PD, PDN]}, column: tau1_final_Nm, label: PD and PDN steady tau1, reduce: each, by: controller}
  rule: {}
  caveat: one result for both controllers; the paper's -2.9 Nm contradicts its own Table 1 (consistency claim reg_tau1_final_vs_gravity)

- id: reg_tau1_final_Tanh
  section: '4.2'
  quote: 'stabilizes more slowly to $\tau_1 = -22.9$ Nm'
  kind: result
  family: reg_tau1_final_Tanh
  check: value
  unit: Nm
  value: -22.9
  quantity: {table: regulation, where: {controller: Tanh}, column: tau1_final_Nm, label: Tanh steady tau1}
  rule: {}

- id: reg_tau2_final_PD
  section: '4.2'
  quote: 'stabilizes to $\tau_2 = 1.79$ Nm'
  kind: result
  family: reg_tau2_final
  check: value
  unit: Nm
  value: 1.79
  quantity: {table: regulation, where: {controller: PD}, column: tau2_final_Nm, label: PD steady tau2}
  rule: {}

- id: reg_tau2_final_PDN
  section: '4.2'
  quote: 'stabilizes to $\tau_2 = 1.79$ Nm'
  kind: result
  family: reg_tau2_final
  check: value
  unit: Nm
  value: 1.79
  quantity: {table: regulation, where: {controller: PDN}, column: tau2_final_Nm, label: PDN steady tau2}
  rule: {}

- id: reg_tau2_final_Tanh
  section: '4.2'
  quote: 'stabilizes to $\tau_2 = 1.79$ Nm'
  kind: result
  family: reg_tau2_final
  check: value
  unit: Nm
  value: 1.79
  quantity: {table: regulation, where: {controller: Tanh}, column: tau2_final_Nm, label: Tanh steady tau2}
  rule: {}

- id: reg_tau1_final_vs_gravity
  section: '4.2'
  quote: 'stabilizing near to $\tau_1 = -2.9$ Nm'
  kind: consistency
  check: formula
  unit: Nm
  value: -2.9
  quantity: steady tau1 = g1(q_d) of Table 1 at (-40, 120) deg vs the stated -2.9 Nm
  inputs: {g: 9.81, a1: 3.92, a2: 0.186, q1: -40, q2: 120}
  rule: {expr: g * (a1 * sin(radians(q1)) + a2 * sin(radians(q1 + q2))), expect: -2.9, tol: 0.1}

- id: reg_tau1_final_Tanh_vs_gravity
  section: '4.2'
  quote: 'stabilizes more slowly to $\tau_1 = -22.9$ Nm'
  kind: consistency
  check: formula
  unit: Nm
  value: -22.9
  quantity: steady tau1 = g1(q_d) of Table 1 at (-40, 120) deg vs the stated -22.9 Nm
  inputs: {g: 9.81, a1: 3.92, a2: 0.186, q1: -40, q2: 120}
  rule: {expr: g * (a1 * sin(radians(q1)) + a2 * sin(radians(q1 + q2))), expect: -22.9, tol: 0.1}

- id: reg_tau2_final_vs_gravity
  section: '4.2'
  quote: 'stabilizes to $\tau_2 = 1.79$ Nm'
  kind: consistency
  check: formula
  unit: Nm
  value: 1.79
  quantity: steady tau2 = g2(q_d) of Table 1 at (-40, 120) deg vs the stated 1.79 Nm
  inputs: {g: 9.81, a2: 0.186, q1: -40, q2: 120}
  rule: {expr: g * a2 * sin(radians(q1 + q2)), expect: 1.79, tol: 0.01}
  caveat: g2(q_d) = 1.797 rounds to 1.80; 1.79 is within the rounding of Table 1's 0.186

- id: reg_qdot1_limit
  section: '4.2'
  quote: 'the angular velocities remain within the maximum limits'
  kind: result
  family: reg_qdot1_limit
  check: bound
  unit: deg/s
  value: < 135
  quantity: {table: regulation, column: qdot1_max_dps, key: abs, reduce: max, label: largest |qdot1| of any controller}
  rule: {op: <, limit: 135}

- id: reg_qdot2_limit
  section: '4.2'
  quote: 'the angular velocities remain within the maximum limits'
  kind: result
  family: reg_qdot2_limit
  check: bound
  unit: deg/s
  value: < 270
  quantity: {table: regulation, column: qdot2_max_dps, key: abs, reduce: max, label: largest |qdot2| of any controller}
  rule: {op: <, limit: 270}

- id: mc1_n_trials
  section: '4.2'
  quote: 'we ran a 200-trial Monte Carlo'
  kind: setup
  check: value
  unit: trials
  value: 200
  quantity: {table: robustness, where: {scenario: single, controller: PDN}, column: n_trials, label: Monte Carlo trials}
  rule: {}

- id: mc1_all_settled
  section: '5'
  quote: 'the proposed control law explicitly evaluates performance under parametric uncertainties and external perturbations, confirming its reliability in realistic operating conditions'
  kind: result
  family: all_settled
  check: bound
  unit: '-'
  value: 'reliable in realistic operating conditions (read: the proposed law, PDN, settles in every trial)'
  quantity: {table: robustness, where: {scenario: single, controller: PDN}, column: fraction_settled, reduce: min, label: 'fraction of trials with both joints settled by the horizon, PDN (the proposed law)'}
  rule: {op: '>=', limit: 1}
  caveat: 'the reliability claimed is the proposed control law''s (PDN), not every controller''s (audit v2 read it as every trial of every controller); settled = both joints inside the settling band by the Monte Carlo horizon'

- id: mcp_all_settled
  section: '5'
  quote: 'the proposed control law explicitly evaluates performance under parametric uncertainties and external perturbations, confirming its reliability in realistic operating conditions'
  kind: result
  family: all_settled
  check: bound
  unit: '-'
  value: 'reliable in realistic operating conditions (read: the proposed law, PDN, settles in every trial)'
  quantity: {table: robustness, where: {scenario: pooled, controller: PDN}, column: fraction_settled, reduce: min, label: 'fraction of pooled trials (three set-points) settled by the horizon, PDN (the proposed law)'}
  rule: {op: '>=', limit: 1}
  caveat: 'the reliability claimed is the proposed control law''s (PDN), not every controller''s (audit v2 read it as every trial of every controller); settled = both joints inside the settling band by the Monte Carlo horizon'

- id: mc1_normality
  section: '4.2'
  quote: 'normality rejected by a Lilliefors/Kolmogorov-Smirnov test'
  kind: result
  family: mc1_normality
  cause: 'interpretation: the perturbation''s standard deviation is not stated (docs/interpretations.md §9); how non-normal the metrics are depends on it'
  check: bound
  unit: cells
  value: normality rejected
  quantity: {table: lilliefors, column: p, reduce: fraction_below, threshold: 0.05, where: {scenario: single, metric: [Ts1_s, Ts2_s, e1_final_deg, e2_final_deg, ISE_deg2s, ISE_over_T_deg2]}, label: 'share of (metric, controller) cells with Lilliefors p < 0.05'}
  rule: {op: '>=', limit: 1}
  caveat: holds only if normality is rejected in every cell of the paper's six metrics

- id: mc1_q1_dispersion_PD
  section: '4.2'
  quote: 'PD exhibits the tightest dispersion'
  kind: result
  family: mc1_q1_dispersion_PD
  check: ranking
  unit: deg
  value: {best: PD}
  quantity: {table: robustness, where: {scenario: single}, by: controller, column: q1_band_sd_mean_deg, label: Fig. 5 band width of q1 (mean across-trial sd)}
  rule: {evidence: dispersion, lower_is_better: true, alpha: 0.05}

- id: mc1_q1_quickest_PD
  section: '4.2'
  quote: 'quickest convergence in the q_1 error'
  kind: result
  family: mc1_Ts1_ranking
  cause: 'inconsistent in paper: the same section names PDN fastest in Ts(q1) (mc1_Ts1_ranking, reproduced); both cannot hold'
  check: ranking
  unit: s
  value: {best: PD}
  quantity: {table: pairwise, where: {scenario: single, metric: Ts1_s}, column: p_holm, label: 'median, paired tests: Ts(q1) ranking'}
  rule: {evidence: paired, lower_is_better: true, alpha: 0.05}
  caveat: the same section names PDN fastest in Ts(q1) (mc1_Ts1_ranking); both cannot hold

- id: mc1_q2_spread_Tanh
  section: '4.2'
  quote: 'Tanh is visibly poorer and with larger spread'
  kind: result
  family: mc1_q2_spread_Tanh
  check: ranking
  unit: deg
  value: {worst: Tanh}
  quantity: {table: robustness, where: {scenario: single}, by: controller, column: q2_band_sd_mean_deg, label: Fig. 5 band width of q2 (mean across-trial sd)}
  rule: {evidence: dispersion, lower_is_better: true, alpha: 0.05}

- id: mc1_q2_poorer_Tanh
  section: '4.2'
  quote: 'For q_2 , all controllers decay rapidly, but Tanh is visibly poorer'
  kind: result
  family: mc1_e2_ranking
  check: ranking
  unit: deg
  value: {worst: Tanh}
  quantity: {table: pairwise, where: {scenario: single, metric: e2_final_deg}, column: p_holm, label: 'median, paired differences: e2(t_s) ranking (Tanh worst)'}
  rule: {evidence: paired, lower_is_better: true, alpha: 0.05}
  caveat: '''visibly poorer'' in Fig. 5 read as the largest final error of q2; the figure''s curves are not published, and Tanh is the fastest in Ts(q2) (mc1_Ts2_ranking)'

- id: mc1_Ts1_kw
  section: '4.2'
  quote: 'settling time $T_s(q_1)$ (significance $p < 0.05$)'
  kind: result
  family: mc1_Ts1_kw
  check: significance
  unit: '-'
  value: p < 0.05
  quantity: {table: kruskal_wallis, where: {scenario: single, metric: Ts1_s}, column: p, label: 'Kruskal-Wallis p, Ts(q1)'}
  rule: {alpha: 0.05}

- id: mc1_Ts1_PDN_median
  section: '4.2'
  quote: 'PDN attains the smallest median $T_s(q_1) = 0.773$ s'
  kind: result
  family: mc1_Ts1
  check: value
  unit: s
  value: 0.773
  quantity: {table: montecarlo_summary, where: {scenario: single, metric: Ts1_s, controller: PDN}, column: median, label: PDN median Ts(q1), ci: [ci_low, ci_high]}
  rule: {family: mc, paper_ci: [0.768, 0.779]}

- id: mc1_Ts1_PDN_ci_low
  section: '4.2'
  quote: 'confidence interval $[0.768, 0.779]$'
  kind: result
  family: mc1_Ts1
  role: bound
  check: value
  unit: s
  value: 0.768
  quantity: {table: montecarlo_summary, where: {scenario: single, metric: Ts1_s, controller: PDN}, column: ci_low, label: 'PDN Ts(q1) median, 95 % CI low', ci: [ci_low, ci_high]}
  rule: {family: mc_bound}

- id: mc1_Ts1_PDN_ci_high
  section: '4.2'
  quote: 'confidence interval $[0.768, 0.779]$'
  kind: result
  family: mc1_Ts1
  role: bound
  check: value
  unit: s
  value: 0.779
  quantity: {table: montecarlo_summary, where: {scenario: single, metric: Ts1_s, controller: PDN}, column: ci_high, label: 'PDN Ts(q1) median, 95 % CI high', ci: [ci_low, ci_high]}
  rule: {family: mc_bound}

- id: mc1_Ts1_ci_contains
  section: '4.2'
  quote: 'confidence interval $[0.768, 0.779]$'
  kind: consistency
  check: formula
  unit: s
  value: 0.773 in [0.768, 0.779]
  quantity: median minus its clamp to the CI (0 if the CI contains the median)
  inputs: {m: 0.773, lo: 0.768, hi: 0.779}
  rule: {expr: 'min(max(m, lo), hi) - m', expect: 0, tol: 0}

- id: mc1_Ts1_pct
  section: '4.2'
  quote: 'a 56.1% improvement over the worst case (Tanh)'
  kind: result
  family: mc1_Ts1
  check: value
  unit: '%'
  value: 56.1
  quantity: {table: pairwise, where: {scenario: single, metric: Ts1_s, a: PDN, b: Tanh}, column: pct, ci: [pct_ci_low, pct_ci_high], label: 'Ts(q1): PDN better than Tanh, % of Tanh''s median'}
  rule: {family: mc}

- id: mc1_Ts1_ranking
  section: '4.2'
  quote: 'PDN attains the smallest median $T_s(q_1) = 0.773$ s'
  kind: result
  family: mc1_Ts1_ranking
  check: ranking
  unit: s
  value: {best: PDN, worst: Tanh}
  quantity: {table: pairwise, where: {scenario: single, metric: Ts1_s}, column: p_holm, label: 'median, paired tests: Ts(q1) ranking'}
  rule: {evidence: paired, lower_is_better: true, alpha: 0.05}

- id: mc1_Ts1_Tanh_median_implied
  section: '4.2'
  quote: 'a 56.1% improvement over the worst case (Tanh)'
  kind: result
  family: mc1_Ts1
  role: implied
  check: value
  unit: s
  value: {expr: best / (1 - pct / 100), inputs: {best: 0.773, pct: 56.1}}
  quantity: {table: montecarlo_summary, where: {scenario: single, metric: Ts1_s, controller: Tanh}, column: median, label: Tanh median Ts(q1), ci: [ci_low, ci_high]}
  rule: {family: mc}

- id: mc1_Ts2_kw
  section: '4.2'
  quote: 'For $T_s(q_2)$ ($p < 0.05$)'
  kind: result
  family: mc1_Ts2_kw
  check: significance
  unit: '-'
  value: p < 0.05
  quantity: {table: kruskal_wallis, where: {scenario: single, metric: Ts2_s}, column: p, label: 'Kruskal-Wallis p, Ts(q2)'}
  rule: {alpha: 0.05}

- id: mc1_Ts2_Tanh_median
  section: '4.2'
  quote: 'Tanh is fastest with median 1.117 s [1.068, 1.150]'
  kind: result
  family: mc1_Ts2
  check: value
  unit: s
  value: 1.117
  quantity: {table: montecarlo_summary, where: {scenario: single, metric: Ts2_s, controller: Tanh}, column: median, label: Tanh median Ts(q2), ci: [ci_low, ci_high]}
  rule: {family: mc, paper_ci: [1.068, 1.15]}

- id: mc1_Ts2_Tanh_ci_low
  section: '4.2'
  quote: 'Tanh is fastest with median 1.117 s [1.068, 1.150]'
  kind: result
  family: mc1_Ts2
  role: bound
  check: value
  unit: s
  value: 1.068
  quantity: {table: montecarlo_summary, where: {scenario: single, metric: Ts2_s, controller: Tanh}, column: ci_low, label: 'Tanh Ts(q2) median, 95 % CI low', ci: [ci_low, ci_high]}
  rule: {family: mc_bound}

- id: mc1_Ts2_Tanh_ci_high
  section: '4.2'
  quote: 'Tanh is fastest with median 1.117 s [1.068, 1.150]'
  kind: result
  family: mc1_Ts2
  role: bound
  check: value
  unit: s
  value: 1.15
  paper_text: '1.150'
  quantity: {table: montecarlo_summary, where: {scenario: single, metric: Ts2_s, controller: Tanh}, column: ci_high, label: 'Tanh Ts(q2) median, 95 % CI high', ci: [ci_low, ci_high]}
  rule: {family: mc_bound}

- id: mc1_Ts2_ci_contains
  section: '4.2'
  quote: 'Tanh is fastest with median 1.117 s [1.068, 1.150]'
  kind: consistency
  check: formula
  unit: s
  value: 1.117 in [1.068, 1.150]
  quantity: median minus its clamp to the CI (0 if the CI contains the median)
  inputs: {m: 1.117, lo: 1.068, hi: 1.15}
  rule: {expr: 'min(max(m, lo), hi) - m', expect: 0, tol: 0}

- id: mc1_Ts2_pct
  section: '4.2'
  quote: '19.0% better than the worst (PDN)'
  kind: result
  family: mc1_Ts2
  check: value
  unit: '%'
  value: 19.0
  paper_text: '19.0'
  quantity: {table: pairwise, where: {scenario: single, metric: Ts2_s, a: Tanh, b: PDN}, column: pct, ci: [pct_ci_low, pct_ci_high], label: 'Ts(q2): Tanh better than PDN, % of PDN''s median'}
  rule: {family: mc}

- id: mc1_Ts2_ranking
  section: '4.2'
  quote: 'Tanh is fastest with median 1.117 s'
  kind: result
  family: mc1_Ts2_ranking
  cause: 'stand-in input: PDN''s gains at the set-point are interpolated from gains calibrated on our stand-in workspace points (the paper''s 100 points are not published, docs/interpretations.md §10, §19); PD and PDN differ by two samples'
  check: ranking
  unit: s
  value: {best: Tanh, worst: PDN}
  quantity: {table: pairwise, where: {scenario: single, metric: Ts2_s}, column: p_holm, label: 'median, paired tests: Ts(q2) ranking'}
  rule: {evidence: paired, lower_is_better: true, alpha: 0.05}

- id: mc1_Ts2_PDN_median_implied
  section: '4.2'
  quote: '19.0% better than the worst (PDN)'
  kind: result
  family: mc1_Ts2
  role: implied
  check: value
  unit: s
  value: {expr: best / (1 - pct / 100), inputs: {best: 1.117, pct: 19.0}}
  quantity: {table: montecarlo_summary, where: {scenario: single, metric: Ts2_s, controller: PDN}, column: median, label: PDN median Ts(q2), ci: [ci_low, ci_high]}
  rule: {family: mc}

- id: mc1_e1_kw
  section: '4.2'
  quote: 'shows no significant differences ($p = 0.068$)'
  kind: result
  family: mc1_e1_kw
  cause: 'interpretation: e(t_s) is the error at the end of a 3 s run (docs/interpretations.md §18) under an unstated perturbation sd (§9); even the paper''s Kruskal-Wallis is significant on our data'
  check: significance
  unit: '-'
  value: 0.068
  quantity: {table: kruskal_wallis, where: {scenario: single, metric: e1_final_deg}, column: p, label: 'Kruskal-Wallis p, e1(ts)'}
  rule: {alpha: 0.05}

- id: mc1_e2_kw
  section: '4.2'
  quote: 'whereas $e_2(t_s)$ does ($p < 0.05$)'
  kind: result
  family: mc1_e2_kw
  check: significance
  unit: '-'
  value: p < 0.05
  quantity: {table: kruskal_wallis, where: {scenario: single, metric: e2_final_deg}, column: p, label: 'Kruskal-Wallis p, e2(ts)'}
  rule: {alpha: 0.05}

- id: mc1_e2_PD_median
  section: '4.2'
  quote: 'PD yields the lowest median $e_2(t_s) = 0.185$ deg [0.068, 0.260]'
  kind: result
  family: mc1_e2
  cause: 'interpretation: e(t_s) is the error at the end of a 3 s run (docs/interpretations.md §18) under an unstated perturbation sd (§9)'
  check: value
  unit: deg
  value: 0.185
  quantity: {table: montecarlo_summary, where: {scenario: single, metric: e2_final_deg, controller: PD}, column: median, label: PD median e2(ts), ci: [ci_low, ci_high]}
  rule: {family: mc, paper_ci: [0.068, 0.26]}

- id: mc1_e2_PD_ci_low
  section: '4.2'
  quote: 'PD yields the lowest median $e_2(t_s) = 0.185$ deg [0.068, 0.260]'
  kind: result
  family: mc1_e2
  role: bound
  check: value
  unit: deg
  value: 0.068
  quantity: {table: montecarlo_summary, where: {scenario: single, metric: e2_final_deg, controller: PD}, column: ci_low, label: 'PD e2(ts) median, 95 % CI low', ci: [ci_low, ci_high]}
  rule: {family: mc_bound}

- id: mc1_e2_PD_ci_high
  section: '4.2'
  quote: 'PD yields the lowest median $e_2(t_s) = 0.185$ deg [0.068, 0.260]'
  kind: result
  family: mc1_e2
  role: bound
  check: value
  unit: deg
  value: 0.26
  paper_text: '0.260'
  quantity: {table: montecarlo_summary, where: {scenario: single, metric: e2_final_deg, controller: PD}, column: ci_high, label: 'PD e2(ts) median, 95 % CI high', ci: [ci_low, ci_high]}
  rule: {family: mc_bound}

- id: mc1_e2_ci_contains
  section: '4.2'
  quote: 'PD yields the lowest median $e_2(t_s) = 0.185$ deg [0.068, 0.260]'
  kind: consistency
  check: formula
  unit: deg
  value: 0.185 in [0.068, 0.260]
  quantity: median minus its clamp to the CI (0 if the CI contains the median)
  inputs: {m: 0.185, lo: 0.068, hi: 0.26}
  rule: {expr: 'min(max(m, lo), hi) - m', expect: 0, tol: 0}

- id: mc1_e2_pct
  section: '4.2'
  quote: 'a 32.8% reduction relative to Tanh'
  kind: result
  family: mc1_e2
  check: value
  unit: '%'
  value: 32.8
  quantity: {table: pairwise, where: {scenario: single, metric: e2_final_deg, a: PD, b: Tanh}, column: pct, ci: [pct_ci_low, pct_ci_high], label: 'e2(ts): PD better than Tanh, % of Tanh''s median'}
  rule: {family: mc}

- id: mc1_e2_ranking
  section: '4.2'
  quote: 'PD yields the lowest median $e_2(t_s) = 0.185$ deg'
  kind: result
  family: mc1_e2_ranking
  check: ranking
  unit: deg
  value: {best: PD}
  quantity: {table: pairwise, where: {scenario: single, metric: e2_final_deg}, column: p_holm, label: 'median, paired tests: e2(ts) ranking'}
  rule: {evidence: paired, lower_is_better: true, alpha: 0.05}

- id: mc1_e2_Tanh_median_implied
  section: '4.2'
  quote: 'a 32.8% reduction relative to Tanh'
  kind: result
  family: mc1_e2
  role: implied
  check: value
  unit: deg
  value: {expr: best / (1 - pct / 100), inputs: {best: 0.185, pct: 32.8}}
  quantity: {table: montecarlo_summary, where: {scenario: single, metric: e2_final_deg, controller: Tanh}, column: median, label: Tanh median e2(ts), ci: [ci_low, ci_high]}
  rule: {family: mc}

- id: mc1_ISE_kw
  section: '4.2'
  quote: 'Integrated error measures also differ markedly ($p < 0.05$)'
  kind: result
  family: mc1_ISE_kw
  check: significance
  unit: '-'
  value: p < 0.05
  quantity: {table: kruskal_wallis, where: {scenario: single, metric: ISE_deg2s}, column: p, label: 'Kruskal-Wallis p, ISE'}
  rule: {alpha: 0.05}

- id: mc1_ISE_Tanh_median
  section: '4.2'
  quote: 'Tanh achieves the smallest ISE (median 3573)'
  kind: result
  family: mc1_ISE
  cause: 'interpretation: the perturbation''s standard deviation is not stated (docs/interpretations.md §9); Tanh''s ISE median is 1.7 % below the paper''s'
  check: value
  unit: deg^2 s
  value: 3573
  quantity: {table: montecarlo_summary, where: {scenario: single, metric: ISE_deg2s, controller: Tanh}, column: median, label: Tanh median ISE, ci: [ci_low, ci_high]}
  rule: {family: mc}

- id: mc1_ISE_ranking
  section: '4.2'
  quote: 'Tanh achieves the smallest ISE (median 3573)'
  kind: result
  family: mc1_ISE_ranking
  check: ranking
  unit: deg^2 s
  value: {best: Tanh}
  quantity: {table: pairwise, where: {scenario: single, metric: ISE_deg2s}, column: p_holm, label: 'median, paired tests: ISE ranking'}
  rule: {evidence: paired, lower_is_better: true, alpha: 0.05}

- id: mc1_L2_kw
  section: '4.2'
  quote: 'Integrated error measures also differ markedly ($p < 0.05$)'
  kind: result
  family: mc1_ISE_kw
  role: twin
  check: significance
  unit: '-'
  value: p < 0.05
  quantity: {table: kruskal_wallis, where: {scenario: single, metric: ISE_over_T_deg2}, column: p, label: 'Kruskal-Wallis p, paper''s L2 (= ISE/T)'}
  rule: {alpha: 0.05}

- id: mc1_L2_Tanh_median
  section: '4.2'
  quote: 'the lowest time-normalized error \mathcal{L}_2 (median 1191)'
  kind: result
  family: mc1_ISE
  role: twin
  check: value
  unit: deg^2
  value: 1191
  quantity: {table: montecarlo_summary, where: {scenario: single, metric: ISE_over_T_deg2, controller: Tanh}, column: median, label: 'Tanh median of the paper''s L2, read as ISE/T', ci: [ci_low, ci_high]}
  rule: {family: mc}
  caveat: the paper's Monte Carlo L2 is ISE/T in deg^2 (docs/interpretations.md §9), not the RMS of eq. (19)

- id: mc1_L2_Tanh_median_rms
  section: '4.2'
  quote: 'the lowest time-normalized error \mathcal{L}_2 (median 1191)'
  kind: result
  family: mc1_ISE
  role: probe
  check: value
  unit: deg
  value: 1191
  quantity: {table: montecarlo_summary, where: {scenario: single, metric: L2_deg, controller: Tanh}, column: median, label: Tanh median L2 as defined by eq. (19) (RMS), ci: [ci_low, ci_high]}
  rule: {family: mc}
  caveat: 'expected not reproduced: shows that the paper''s Monte Carlo L2 is not the RMS of eq. (19)'

- id: mc1_L2_pct
  section: '4.2'
  quote: 'about 8.2% better than PDN'
  kind: result
  family: mc1_ISE
  role: twin
  check: value
  unit: '%'
  value: 8.2
  quantity: {table: pairwise, where: {scenario: single, metric: ISE_over_T_deg2, a: Tanh, b: PDN}, column: pct, ci: [pct_ci_low, pct_ci_high], label: 'L2 (= ISE/T): Tanh better than PDN, % of PDN''s median'}
  rule: {family: mc}

- id: mc1_L2_ranking
  section: '4.2'
  quote: 'about 8.2% better than PDN'
  kind: result
  family: mc1_ISE_ranking
  check: ranking
  unit: deg^2
  value: {best: Tanh, worst: PDN}
  quantity: {table: pairwise, where: {scenario: single, metric: ISE_over_T_deg2}, column: p_holm, label: 'median, paired tests: L2 (= ISE/T) ranking'}
  rule: {evidence: paired, lower_is_better: true, alpha: 0.05}

- id: mc1_L2_PDN_median_implied
  section: '4.2'
  quote: 'about 8.2% better than PDN'
  kind: result
  family: mc1_ISE
  role: implied
  check: value
  unit: deg^2
  value: {expr: best / (1 - pct / 100), inputs: {best: 1191, pct: 8.2}}
  quantity: {table: montecarlo_summary, where: {scenario: single, metric: ISE_over_T_deg2, controller: PDN}, column: median, label: 'PDN median of the paper''s L2, read as ISE/T', ci: [ci_low, ci_high]}
  rule: {family: mc}

- id: mc1_ISE_L2_ratio
  section: '4.2'
  quote: 'the lowest time-normalized error \mathcal{L}_2 (median 1191)'
  kind: consistency
  check: formula
  unit: s
  value: 3573 / 1191
  quantity: implied horizon T = ISE / L2 of the Tanh medians, if the paper's L2 is ISE/T
  inputs: {ISE: 3573, L2: 1191}
  rule: {expr: ISE / L2, expect: 3.0, tol: 0.01}
  caveat: T = 3 s is the Monte Carlo horizon; an RMS L2 could not be 1/3 of ISE in deg^2 s

- id: mcp_Ts1_kw
  section: '4.2'
  quote: 'For settling time $T_s(q_1)$, groups differ ($p < 0.05$)'
  kind: result
  family: mcp_Ts1_kw
  check: significance
  unit: '-'
  value: p < 0.05
  quantity: {table: kruskal_wallis, where: {scenario: pooled, metric: Ts1_s}, column: p, label: 'Kruskal-Wallis p, pooled Ts(q1)'}
  rule: {alpha: 0.05}

- id: mcp_Ts1_PDN_median
  section: '4.2'
  quote: 'PDN attains the lowest median 0.7725 s'
  kind: result
  family: mcp_Ts1
  cause: 'interpretation: at (0°, 90°) joint 1 is not commanded to move and its settling band is 5 % of the 1° floor (docs/interpretations.md §17)'
  check: value
  unit: s
  value: 0.7725
  quantity: {table: montecarlo_summary, where: {scenario: pooled, metric: Ts1_s, controller: PDN}, column: median, label: PDN pooled median Ts(q1), ci: [ci_low, ci_high]}
  rule: {family: mc}

- id: mcp_Ts1_pct
  section: '4.2'
  quote: 'improving by 56.2% over the worst (Tanh)'
  kind: result
  family: mcp_Ts1
  check: value
  unit: '%'
  value: 56.2
  quantity: {table: pairwise, where: {scenario: pooled, metric: Ts1_s, a: PDN, b: Tanh}, column: pct, ci: [pct_ci_low, pct_ci_high], label: 'pooled Ts(q1): PDN better than Tanh, % of Tanh''s median'}
  rule: {family: mc}

- id: mcp_Ts1_ranking
  section: '4.2'
  quote: 'improving by 56.2% over the worst (Tanh)'
  kind: result
  family: mcp_Ts1_ranking
  check: ranking
  unit: s
  value: {best: PDN, worst: Tanh}
  quantity: {table: pairwise, where: {scenario: pooled, metric: Ts1_s}, column: p_holm, label: 'pooled median, paired tests: Ts(q1) ranking'}
  rule: {evidence: paired, lower_is_better: true, alpha: 0.05}

- id: mcp_Ts1_Tanh_median_implied
  section: '4.2'
  quote: 'improving by 56.2% over the worst (Tanh)'
  kind: result
  family: mcp_Ts1
  role: implied
  check: value
  unit: s
  value: {expr: best / (1 - pct / 100), inputs: {best: 0.7725, pct: 56.2}}
  quantity: {table: montecarlo_summary, where: {scenario: pooled, metric: Ts1_s, controller: Tanh}, column: median, label: Tanh pooled median Ts(q1), ci: [ci_low, ci_high]}
  rule: {family: mc}

- id: mcp_Ts2_kw
  section: '4.2'
  quote: 'For $T_s(q_2)$, groups differ ($p < 0.05$)'
  kind: result
  family: mcp_Ts2_kw
  check: significance
  unit: '-'
  value: p < 0.05
  quantity: {table: kruskal_wallis, where: {scenario: pooled, metric: Ts2_s}, column: p, label: 'Kruskal-Wallis p, pooled Ts(q2)'}
  rule: {alpha: 0.05}

- id: mcp_Ts2_Tanh_median
  section: '4.2'
  quote: 'Tanh is best with median 1.100 s'
  kind: result
  family: mcp_Ts2
  cause: 'interpretation: the settling band is not stated; ours is 5 % of the initial error (docs/interpretations.md §8)'
  check: value
  unit: s
  value: 1.1
  paper_text: '1.100'
  quantity: {table: montecarlo_summary, where: {scenario: pooled, metric: Ts2_s, controller: Tanh}, column: median, label: Tanh pooled median Ts(q2), ci: [ci_low, ci_high]}
  rule: {family: mc}

- id: mcp_Ts2_pct
  section: '4.2'
  quote: 'a 19.1% improvement over the worst (PDN)'
  kind: result
  family: mcp_Ts2
  check: value
  unit: '%'
  value: 19.1
  quantity: {table: pairwise, where: {scenario: pooled, metric: Ts2_s, a: Tanh, b: PDN}, column: pct, ci: [pct_ci_low, pct_ci_high], label: 'pooled Ts(q2): Tanh better than PDN, % of PDN''s median'}
  rule: {family: mc}

- id: mcp_Ts2_ranking
  section: '4.2'
  quote: 'a 19.1% improvement over the worst (PDN)'
  kind: result
  family: mcp_Ts2_ranking
  check: ranking
  unit: s
  value: {best: Tanh, worst: PDN}
  quantity: {table: pairwise, where: {scenario: pooled, metric: Ts2_s}, column: p_holm, label: 'pooled median, paired tests: Ts(q2) ranking'}
  rule: {evidence: paired, lower_is_better: true, alpha: 0.05}

- id: mcp_Ts2_PDN_median_implied
  section: '4.2'
  quote: 'a 19.1% improvement over the worst (PDN)'
  kind: result
  family: mcp_Ts2
  role: implied
  check: value
  unit: s
  value: {expr: best / (1 - pct / 100), inputs: {best: '1.100', pct: 19.1}}
  quantity: {table: montecarlo_summary, where: {scenario: pooled, metric: Ts2_s, controller: PDN}, column: median, label: PDN pooled median Ts(q2), ci: [ci_low, ci_high]}
  rule: {family: mc}

- id: mcp_e1_kw
  section: '4.2'
  quote: 'differences are not significant ($p \geq 0.05$)'
  kind: result
  family: mcp_e1_kw
  cause: 'interpretation: e(t_s) is the error at the end of a 3 s run (docs/interpretations.md §18) under an unstated perturbation sd (§9)'
  check: significance
  unit: '-'
  value: p >= 0.05
  quantity: {table: kruskal_wallis, where: {scenario: pooled, metric: e1_final_deg}, column: p, label: 'Kruskal-Wallis p, pooled e1(ts)'}
  rule: {alpha: 0.05}

- id: mcp_e2_kw
  section: '4.2'
  quote: 'For $e_2(t_s)$, groups differ ($p < 0.05$)'
  kind: result
  family: mcp_e2_kw
  check: significance
  unit: '-'
  value: p < 0.05
  quantity: {table: kruskal_wallis, where: {scenario: pooled, metric: e2_final_deg}, column: p, label: 'Kruskal-Wallis p, pooled e2(ts)'}
  rule: {alpha: 0.05}

- id: mcp_e2_PDN_median
  section: '4.2'
  quote: 'PDN is best with median 0.1163 deg'
  kind: result
  family: mcp_e2
  cause: 'interpretation: e(t_s) is the error at the end of a 3 s run (docs/interpretations.md §18) under an unstated perturbation sd (§9)'
  check: value
  unit: deg
  value: 0.1163
  quantity: {table: montecarlo_summary, where: {scenario: pooled, metric: e2_final_deg, controller: PDN}, column: median, label: PDN pooled median e2(ts), ci: [ci_low, ci_high]}
  rule: {family: mc}

- id: mcp_e2_pct
  section: '4.2'
  quote: 'a 55.9% reduction relative to the worst (Tanh)'
  kind: result
  family: mcp_e2
  check: value
  unit: '%'
  value: 55.9
  quantity: {table: pairwise, where: {scenario: pooled, metric: e2_final_deg, a: PDN, b: Tanh}, column: pct, ci: [pct_ci_low, pct_ci_high], label: 'pooled e2(ts): PDN better than Tanh, % of Tanh''s median'}
  rule: {family: mc}

- id: mcp_e2_ranking
  section: '4.2'
  quote: 'a 55.9% reduction relative to the worst (Tanh)'
  kind: result
  family: mcp_e2_ranking
  check: ranking
  unit: deg
  value: {best: PDN, worst: Tanh}
  quantity: {table: pairwise, where: {scenario: pooled, metric: e2_final_deg}, column: p_holm, label: 'pooled median, paired tests: e2(ts) ranking'}
  rule: {evidence: paired, lower_is_better: true, alpha: 0.05}

- id: mcp_e2_Tanh_median_implied
  section: '4.2'
  quote: 'a 55.9% reduction relative to the worst (Tanh)'
  kind: result
  family: mcp_e2
  role: implied
  check: value
  unit: deg
  value: {expr: best / (1 - pct / 100), inputs: {best: 0.1163, pct: 55.9}}
  quantity: {table: montecarlo_summary, where: {scenario: pooled, metric: e2_final_deg, controller: Tanh}, column: median, label: Tanh pooled median e2(ts), ci: [ci_low, ci_high]}
  rule: {family: mc}

- id: mcp_ISE_kw
  section: '4.2'
  quote: 'For the integral metrics, ISE and \mathcal{L}_2 , groups differ ($p < 0.05$)'
  kind: result
  family: mcp_ISE_kw
  check: significance
  unit: '-'
  value: p < 0.05
  quantity: {table: kruskal_wallis, where: {scenario: pooled, metric: ISE_deg2s}, column: p, label: 'Kruskal-Wallis p, pooled ISE'}
  rule: {alpha: 0.05}

- id: mcp_L2_kw
  section: '4.2'
  quote: 'For the integral metrics, ISE and \mathcal{L}_2 , groups differ ($p < 0.05$)'
  kind: result
  family: mcp_ISE_kw
  role: twin
  check: significance
  unit: '-'
  value: p < 0.05
  quantity: {table: kruskal_wallis, where: {scenario: pooled, metric: ISE_over_T_deg2}, column: p, label: 'Kruskal-Wallis p, pooled paper''s L2 (= ISE/T)'}
  rule: {alpha: 0.05}

- id: mcp_ISE_Tanh_median
  section: '4.2'
  quote: '(ISE = 3529, $\mathcal{L}_2 = 1176$)'
  kind: result
  family: mcp_ISE
  check: value
  unit: deg^2 s
  value: 3529
  quantity: {table: montecarlo_summary, where: {scenario: pooled, metric: ISE_deg2s, controller: Tanh}, column: median, label: Tanh pooled median ISE, ci: [ci_low, ci_high]}
  rule: {family: mc}

- id: mcp_L2_Tanh_median
  section: '4.2'
  quote: '(ISE = 3529, $\mathcal{L}_2 = 1176$)'
  kind: result
  family: mcp_ISE
  role: twin
  check: value
  unit: deg^2
  value: 1176
  quantity: {table: montecarlo_summary, where: {scenario: pooled, metric: ISE_over_T_deg2, controller: Tanh}, column: median, label: 'Tanh pooled median of the paper''s L2, read as ISE/T', ci: [ci_low, ci_high]}
  rule: {family: mc}
  caveat: the paper's Monte Carlo L2 is ISE/T in deg^2 (docs/interpretations.md §9), not the RMS of eq. (19)

- id: mcp_L2_Tanh_median_rms
  section: '4.2'
  quote: '(ISE = 3529, $\mathcal{L}_2 = 1176$)'
  kind: result
  family: mcp_ISE
  role: probe
  check: value
  unit: deg
  value: 1176
  quantity: {table: montecarlo_summary, where: {scenario: pooled, metric: L2_deg, controller: Tanh}, column: median, label: Tanh pooled median L2 as defined by eq. (19) (RMS), ci: [ci_low, ci_high]}
  rule: {family: mc}
  caveat: 'expected not reproduced: shows that the paper''s Monte Carlo L2 is not the RMS of eq. (19)'

- id: mcp_ISE_pct
  section: '4.2'
  quote: 'each 9.3% better than the worst (PDN)'
  kind: result
  family: mcp_ISE
  check: value
  unit: '%'
  value: 9.3
  quantity: {table: pairwise, where: {scenario: pooled, metric: ISE_deg2s, a: Tanh, b: PDN}, column: pct, ci: [pct_ci_low, pct_ci_high], label: 'pooled ISE: Tanh better than PDN, % of PDN''s median'}
  rule: {family: mc}

- id: mcp_L2_pct
  section: '4.2'
  quote: 'each 9.3% better than the worst (PDN)'
  kind: result
  family: mcp_ISE
  role: twin
  check: value
  unit: '%'
  value: 9.3
  quantity: {table: pairwise, where: {scenario: pooled, metric: ISE_over_T_deg2, a: Tanh, b: PDN}, column: pct, ci: [pct_ci_low, pct_ci_high], label: 'pooled L2 (= ISE/T): Tanh better than PDN, % of PDN''s median'}
  rule: {family: mc}

- id: mcp_ISE_ranking
  section: '4.2'
  quote: 'Tanh achieves the lowest medians'
  kind: result
  family: mcp_ISE_ranking
  check: ranking
  unit: deg^2 s
  value: {best: Tanh, worst: PDN}
  quantity: {table: pairwise, where: {scenario: pooled, metric: ISE_deg2s}, column: p_holm, label: 'pooled median, paired tests: ISE ranking'}
  rule: {evidence: paired, lower_is_better: true, alpha: 0.05}

- id: mcp_L2_ranking
  section: '4.2'
  quote: 'Tanh achieves the lowest medians'
  kind: result
  family: mcp_ISE_ranking
  role: twin
  check: ranking
  unit: deg^2
  value: {best: Tanh, worst: PDN}
  quantity: {table: pairwise, where: {scenario: pooled, metric: ISE_over_T_deg2}, column: p_holm, label: 'pooled median, paired tests: L2 (= ISE/T) ranking'}
  rule: {evidence: paired, lower_is_better: true, alpha: 0.05}

- id: mcp_ISE_PDN_median_implied
  section: '4.2'
  quote: 'each 9.3% better than the worst (PDN)'
  kind: result
  family: mcp_ISE
  role: implied
  check: value
  unit: deg^2 s
  value: {expr: best / (1 - pct / 100), inputs: {best: 3529, pct: 9.3}}
  quantity: {table: montecarlo_summary, where: {scenario: pooled, metric: ISE_deg2s, controller: PDN}, column: median, label: PDN pooled median ISE, ci: [ci_low, ci_high]}
  rule: {family: mc}

- id: mcp_L2_PDN_median_implied
  section: '4.2'
  quote: 'each 9.3% better than the worst (PDN)'
  kind: result
  family: mcp_ISE
  role: implied
  check: value
  unit: deg^2
  value: {expr: best / (1 - pct / 100), inputs: {best: 1176, pct: 9.3}}
  quantity: {table: montecarlo_summary, where: {scenario: pooled, metric: ISE_over_T_deg2, controller: PDN}, column: median, label: 'PDN pooled median of the paper''s L2, read as ISE/T', ci: [ci_low, ci_high]}
  rule: {family: mc}

- id: mcp_ISE_L2_ratio
  section: '4.2'
  quote: '(ISE = 3529, $\mathcal{L}_2 = 1176$)'
  kind: consistency
  check: formula
  unit: s
  value: 3529 / 1176
  quantity: implied horizon T = ISE / L2 of the pooled Tanh medians, if the paper's L2 is ISE/T
  inputs: {ISE: 3529, L2: 1176}
  rule: {expr: ISE / L2, expect: 3.0, tol: 0.01}

- id: mcp_each_pct_consistency
  section: '4.2'
  quote: 'each 9.3% better than the worst (PDN)'
  kind: consistency
  check: formula
  unit: '%'
  value: 9.3
  quantity: L2 improvement implied by the ISE medians and 9.3 % with T = 3573/1191
  inputs: {ISE_single: 3573, L2_single: 1191, ISE_tanh: 3529, L2_tanh: 1176, pct_ISE: 9.3}
  rule: {expr: 100 * (1 - (ISE_single / L2_single) * L2_tanh * (1 - pct_ISE / 100) / ISE_tanh), expect: 9.3, tol: 0.05}

- id: dist_q2_min_PD
  section: '4.2'
  quote: '(about -20 to -25 degrees)'
  kind: result
  family: dist_q2_min
  cause: 'unexplained: all three controllers dip 12-17 deg against the paper''s 20-25 deg under the same 6 Nm, 0.15 s pulse'
  check: value
  unit: deg
  value: -22.5
  paper_text: about -20 to -25
  quantity: {table: disturbance, where: {controller: PD}, column: q2_min_deg, label: PD most negative q~2 after the pulse}
  rule: {half_width: 2.5}

- id: dist_q2_min_PDN
  section: '4.2'
  quote: '(about -20 to -25 degrees)'
  kind: result
  family: dist_q2_min
  check: value
  unit: deg
  value: -22.5
  paper_text: about -20 to -25
  quantity: {table: disturbance, where: {controller: PDN}, column: q2_min_deg, label: PDN most negative q~2 after the pulse}
  rule: {half_width: 2.5}

- id: dist_q2_min_Tanh
  section: '4.2'
  quote: '(about -20 to -25 degrees)'
  kind: result
  family: dist_q2_min
  check: value
  unit: deg
  value: -22.5
  paper_text: about -20 to -25
  quantity: {table: disturbance, where: {controller: Tanh}, column: q2_min_deg, label: Tanh most negative q~2 after the pulse}
  rule: {half_width: 2.5}

- id: dist_excursion_ranking
  section: '4.2'
  quote: 'PD shows the smallest excursion and the fastest recovery'
  kind: result
  family: dist_excursion_ranking
  cause: 'stand-in input: PDN''s gains at the set-point are interpolated from gains calibrated on our stand-in workspace points (the paper''s 100 points are not published, docs/interpretations.md §10, §19)'
  check: ranking
  unit: deg
  value: [PD, PDN, Tanh]
  quantity: {table: disturbance, by: controller, column: q2_min_deg, key: abs, label: q2 dip depth ranking}
  rule: {evidence: numerical, lower_is_better: true}

- id: dist_recovery_ranking
  section: '4.2'
  quote: 'PD shows the smallest excursion and the fastest recovery'
  kind: result
  family: dist_recovery_ranking
  cause: 'stand-in input: PDN''s gains at the set-point are interpolated from gains calibrated on our stand-in workspace points (the paper''s 100 points are not published, docs/interpretations.md §10, §19)'
  check: ranking
  unit: s
  value: [PD, PDN, Tanh]
  quantity: {table: disturbance, by: controller, column: recovery_s, label: recovery time ranking}
  rule: {evidence: numerical, lower_is_better: true}

- id: trk_L2_PDN_pct
  section: '4.3'
  quote: 'with the lowest \mathcal{L}_2 norm (73.48%)'
  kind: result
  family: trk_L2_PDN_pct
  stand_in: owl
  check: value
  unit: '% of PD'
  value: 73.48
  quantity: {table: tracking, where: {controller: PDN}, column: L2_pct_of_PD, label: 'tracking L2 of PDN, % of PD'}
  rule: {reference: 100}
  caveat: owl points are not published; checked against our owl

- id: trk_L2_Tanh_pct
  section: '4.3'
  quote: 'followed by the Tanh controller (74.12%)'
  kind: result
  family: trk_L2_Tanh_pct
  stand_in: owl
  check: value
  unit: '% of PD'
  value: 74.12
  quantity: {table: tracking, where: {controller: Tanh}, column: L2_pct_of_PD, label: 'tracking L2 of Tanh, % of PD'}
  rule: {reference: 100}
  caveat: owl points are not published; checked against our owl

- id: trk_L2_PD_pct
  section: '4.3'
  quote: 'then the PD (taken as the 100% reference)'
  kind: setup
  check: value
  unit: '% of PD'
  value: 100
  quantity: {table: tracking, where: {controller: PD}, column: L2_pct_of_PD, label: 'tracking L2 of PD, % of PD (reference)'}
  rule: {}

- id: trk_L2_ranking
  section: '4.3'
  quote: 'the PDN controller shows the best performance in terms of accumulated position error'
  kind: result
  family: trk_L2_ranking
  stand_in: owl
  check: ranking
  unit: deg
  value: [PDN, Tanh, PD]
  quantity: {table: tracking, by: controller, column: L2_deg, label: tracking L2 ranking}
  rule: {evidence: numerical, lower_is_better: true}
  caveat: owl points are not published; checked against our owl

- id: trk_energy_PDN_pct
  section: '4.3'
  quote: 'the PDN controller also stands out with the best performance (80.58%)'
  kind: result
  family: trk_energy_PDN_pct
  stand_in: owl
  check: value
  unit: '% of Tanh'
  value: 80.58
  quantity: {table: tracking, where: {controller: PDN}, column: energy_pct_of_Tanh, label: 'tracking energy of PDN, % of Tanh'}
  rule: {reference: 100}
  caveat: owl points are not published; checked against our owl

- id: trk_energy_PD_pct
  section: '4.3'
  quote: 'followed by the PD (83.98%)'
  kind: result
  family: trk_energy_PD_pct
  stand_in: owl
  check: value
  unit: '% of Tanh'
  value: 83.98
  quantity: {table: tracking, where: {controller: PD}, column: energy_pct_of_Tanh, label: 'tracking energy of PD, % of Tanh'}
  rule: {reference: 100}
  caveat: owl points are not published; checked against our owl

- id: trk_energy_Tanh_pct
  section: '4.3'
  quote: 'the Tanh (100%, taken as the reference)'
  kind: setup
  check: value
  unit: '% of Tanh'
  value: 100
  quantity: {table: tracking, where: {controller: Tanh}, column: energy_pct_of_Tanh, label: 'tracking energy of Tanh, % of Tanh (reference)'}
  rule: {}

- id: trk_energy_ranking
  section: '4.3'
  quote: 'the PDN controller also stands out with the best performance (80.58%)'
  kind: result
  family: trk_energy_ranking
  stand_in: owl
  check: ranking
  unit: J
  value: [PDN, PD, Tanh]
  quantity: {table: tracking, by: controller, column: energy_J, label: tracking energy (20) ranking}
  rule: {evidence: numerical, lower_is_better: true}
  caveat: owl points are not published; checked against our owl

- id: trk_samples
  section: '4.3'
  quote: 'corresponding to 10,000 samples'
  kind: consistency
  check: formula
  unit: samples
  value: 10000
  quantity: 25 s at a 2.5 ms sampling period
  inputs: {duration_s: 25, period_s: 0.0025}
  rule: {expr: duration_s / period_s, expect: 10000, tol: 0.5}

- id: trk_owl_shape
  section: '4.3'
  quote: 'represented in the shape of an owl interpolated from 200 points'
  kind: setup
  check: not_checkable
  unit: '-'
  value: owl of Fig. 8a
  quantity: owl trajectory points
  reason: the 200 owl points of Fig. 8a are not published; ours are generated from the config (docs/interpretations.md §10)

- id: trk_speeds_near_limits_q1
  section: '4.3'
  quote: 'the velocities of joints q_1 and q_2 remain near the saturation limits'
  kind: result
  family: trk_speeds_near_limits
  stand_in: owl
  check: bound
  unit: deg/s
  value: near 135
  quantity: {table: tracking, where: {controller: [Tanh, PDN]}, column: qdot1_max_dps, label: peak |qdot1| of Tanh and PDN (the smaller) while tracking, reduce: min}
  rule: {op: '>=', limit: 108}
  caveat: '''near'' read as at least 80 % of the 135 deg/s limit; owl points are not published; checked against our owl; ''in both cases'': Tanh and PDN'

- id: trk_speeds_near_limits_q2
  section: '4.3'
  quote: 'the velocities of joints q_1 and q_2 remain near the saturation limits'
  kind: result
  family: trk_speeds_near_limits
  stand_in: owl
  check: bound
  unit: deg/s
  value: near 270
  quantity: {table: tracking, where: {controller: [Tanh, PDN]}, column: qdot2_max_dps, label: peak |qdot2| of Tanh and PDN (the smaller) while tracking, reduce: min}
  rule: {op: '>=', limit: 216}
  caveat: '''near'' read as at least 80 % of the 270 deg/s limit; owl points are not published; checked against our owl; ''in both cases'': Tanh and PDN'

- id: trk_Tanh_stabilizes_quicker
  section: '4.3'
  quote: 'However, the Tanh controller achieves higher velocity values, although it stabilizes more quickly'
  kind: result
  family: trk_Tanh_stabilizes_quicker
  stand_in: owl
  check: not_checkable
  unit: s
  value: Tanh stabilizes more quickly
  quantity: time for the tracking velocities to stabilize, Tanh vs PDN
  reason: the tracking table has no stabilization time (the owl reference moves for the whole 25 s, so there is no settling to time), and the owl points are not published

- id: mc_perturbation
  section: '4.2'
  quote: 'we ran a 200-trial Monte Carlo with truncated Gaussian perturbations ($\pm 15\%$) applied to all the Tab. 1 coefficients'
  kind: setup
  check: not_checkable
  unit: '-'
  value: truncated Gaussian, +-15 %, sd not stated
  quantity: distribution of the relative perturbation of the Table 1 coefficients
  reason: the paper states the truncation (+-15 %, config montecarlo.rel_bound 0.15) but not the standard deviation; ours is montecarlo.rel_sd (0.05, truncation at 3 sd; 10 % is the sd_10pct variant), docs/interpretations.md §9

- id: pdn_rho1
  section: '4.1'
  quote: 'The resulting regulator with $\rho_1 = 0.3$ and $\rho_2 = 0.45$ in (8)'
  kind: setup
  check: value
  unit: '-'
  value: 0.3
  quantity: {table: regulation, where: {controller: PDN}, column: kv1, per: kp1, label: PDN rho_1 = k_v1 / k_p1 used}
  rule: {}

- id: pdn_rho2
  section: '4.1'
  quote: 'The resulting regulator with $\rho_1 = 0.3$ and $\rho_2 = 0.45$ in (8)'
  kind: setup
  check: value
  unit: '-'
  value: 0.45
  quantity: {table: regulation, where: {controller: PDN}, column: kv2, per: kp2, label: PDN rho_2 = k_v2 / k_p2 used}
  rule: {}

- id: calib_overshoot
  section: '4.1'
  quote: 'The tuning process aimed to optimize the 100 gains to meet the following criteria: less than 1% overshoot'
  kind: result
  family: calib_overshoot
  stand_in: points
  check: bound
  unit: points
  value: all 100 points
  quantity: {table: calibration, column: [margin_overshoot1_pct, margin_overshoot2_pct], reduce: fraction_above, threshold: 0, label: calibrated points with overshoot < 1 % in both joints (margin > 0)}
  rule: {op: '>=', limit: 1}

- id: calib_response
  section: '4.1'
  quote: 'a response time under 2.5 second'
  kind: result
  family: calib_response
  stand_in: points
  check: bound
  unit: points
  value: all 100 points
  quantity: {table: calibration, column: [margin_settling1_s, margin_settling2_s], reduce: fraction_above, threshold: 0, label: calibrated points settling within 2.5 s in both joints (margin > 0)}
  rule: {op: '>=', limit: 1}

- id: calib_torque
  section: '4.1'
  quote: '$\tau_1 < 150 \text{ Nm}$, $\tau_2 < 15 \text{ Nm}$'
  kind: result
  family: calib_torque
  stand_in: points
  check: bound
  unit: points
  value: all 100 points
  quantity: {table: calibration, column: [margin_tau1_Nm, margin_tau2_Nm], reduce: fraction_above, threshold: 0, label: calibrated points within both torque limits (margin > 0)}
  rule: {op: '>=', limit: 1}

- id: calib_speed
  section: '4.1'
  quote: '$\dot{q}_1 < 135 \text{ degrees/s}$, and $\dot{q}_2 < 270 \text{ degrees/s}$'
  kind: result
  family: calib_speed
  stand_in: points
  check: bound
  unit: points
  value: all 100 points
  quantity: {table: calibration, column: [margin_qdot1_dps, margin_qdot2_dps], reduce: fraction_above, threshold: 0, label: calibrated points within both speed limits (margin > 0)}
  rule: {op: '>=', limit: 1}

- id: reg_Tanh_damped_q1
  section: '4.2'
  quote: 'The Tanh controller results in a more damped response, especially for q_1'
  kind: result
  family: reg_Tanh_damped_q1
  check: ranking
  unit: deg/s
  value: {best: Tanh}
  quantity: {table: regulation, by: controller, column: qdot1_max_dps, key: abs, label: peak |qdot1| ranking (lower = more damped)}
  rule: {evidence: numerical, lower_is_better: true}
  caveat: '''more damped'' read as the lowest peak joint speed of q1'

- id: reg_tau1_Tanh_slower
  section: '4.2'
  quote: 'the torque τ_1 in Tanh stabilizes more slowly'
  kind: result
  family: reg_tau1_Tanh_slower
  check: ranking
  unit: s
  value: {worst: Tanh}
  quantity: {table: regulation, by: controller, column: tau1_settle_s, label: settling time of tau1 ranking}
  rule: {evidence: numerical, lower_is_better: true}
  caveat: tau1 settled = inside the settling band (fraction of its excursion from the final value) for good

- id: dist_q1_minor
  section: '4.2'
  quote: 'In q_1 the impact is minor and short-lived'
  kind: result
  family: dist_q1_minor
  check: bound
  unit: deg
  value: minor
  quantity: {table: disturbance, column: q1_max_abs_deg, reduce: max, label: 'largest |q~1| after the pulse, any controller'}
  rule: {op: <, limit: 1.0}
  caveat: '''minor'' read as below 1 deg, the recovery band of Fig. 7 (config disturbance.recovery_band_deg)'

- id: trk_Tanh_higher_speed_q1
  section: '4.3'
  quote: 'However, the Tanh controller achieves higher velocity values'
  kind: result
  family: trk_Tanh_higher_speed
  stand_in: owl
  check: ranking
  unit: deg/s
  value: [Tanh, PDN]
  quantity: {table: tracking, by: controller, column: qdot1_max_dps, label: 'peak |qdot1| while tracking, Tanh vs PDN'}
  rule: {evidence: numerical, lower_is_better: false}
  caveat: owl points are not published; checked against our owl

- id: trk_Tanh_higher_speed_q2
  section: '4.3'
  quote: 'However, the Tanh controller achieves higher velocity values'
  kind: result
  family: trk_Tanh_higher_speed
  stand_in: owl
  check: ranking
  unit: deg/s
  value: [Tanh, PDN]
  quantity: {table: tracking, by: controller, column: qdot2_max_dps, label: 'peak |qdot2| while tracking, Tanh vs PDN'}
  rule: {evidence: numerical, lower_is_better: false}
  caveat: owl points are not published; checked against our owl

- id: mcp_normality
  section: '4.2'
  quote: 'normality rejected by a Lilliefors/Kolmogorov-Smirnov test'
  kind: result
  family: mcp_normality
  check: bound
  unit: cells
  value: normality rejected
  quantity: {table: lilliefors, column: p, reduce: fraction_below, threshold: 0.05, where: {scenario: pooled, metric: [Ts1_s, Ts2_s, e1_final_deg, e2_final_deg, ISE_deg2s, ISE_over_T_deg2]}, label: 'share of pooled (metric, controller) cells with Lilliefors p < 0.05'}
  rule: {op: '>=', limit: 1}
  caveat: holds only if normality is rejected in every cell of the paper's six metrics; settled trials only for Ts

- id: mc1_ISE_pct
  section: '4.2'
  quote: 'about 8.2% better than PDN'
  kind: result
  family: mc1_ISE
  check: value
  unit: '%'
  value: 8.2
  quantity: {table: pairwise, where: {scenario: single, metric: ISE_deg2s, a: Tanh, b: PDN}, column: pct, ci: [pct_ci_low, pct_ci_high], label: 'ISE: Tanh better than PDN, % of PDN''s median'}
  rule: {family: mc}

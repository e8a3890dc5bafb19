# The likelihood of the paper's printed numbers under a reading (docs/reading_space.md, "The posterior";
# pdnstudy.readings.likelihood). Checked by pdnstudy.readings.likelihood.parse_discrepancy and
# pdnstudy_workflow.readings.load_likelihood. No entry below cites what this study computed.
#
# discrepancy: the model discrepancy of each quantity type (pdnstudy.audit.margins.TYPES), as a fraction of
# the paper's value: what no reading of data/readings.yaml expresses but still separates the paper's model
# from ours. It is added in quadrature to our and the paper's sampling errors and the sample grid's rounding.
discrepancy:
  amplitude:
    rel: 0.001
    reason: >-
      Table 1 prints the model coefficients to 3-4 significant digits: a coefficient is uncertain by up to
      half a unit of its last digit, about 0.1 % of it, and a torque, speed or percentage computed from the
      model moves in proportion.
  time:
    rel: 0.001
    reason: >-
      A time of the response moves with the loop's time constants, which the coefficients' 0.1 % rounding
      moves by as much; the rounding of a time to the 2.5 ms sample grid is added separately (h / sqrt(12)).
  integral_error:
    rel: 0.001
    reason: >-
      An integral of the error scales with the amplitudes and times it integrates, each uncertain by the
      coefficients' 0.1 % rounding.
  final_error:
    rel: 0.05
    reason: >-
      A final error is the tail of a decaying response, e(T) ~ e(0) exp(-T / tau): a 0.1 % change of a time
      constant tau changes it by 0.1 % x T / tau, which is several per cent for a response that settles
      within a tenth of the horizon (T / tau of 10 to 50).
# latents: quantities on a continuum the paper's numbers pin (pdnstudy.readings.latents), each with the
# printed numbers that pin it and its grid.
latents:
  torque_instant:      # the instant in [0, h] the torques of Fig. 4 are read at; claim: [controller, joint]
    claims: {reg_tau1_peak_PD: [PD, 1], reg_tau2_peak_PD: [PD, 2], reg_tau1_initial_Tanh: [Tanh, 1],
             reg_tau2_initial_Tanh: [Tanh, 2]}
    points: 101
  settling_band:       # the settling band (% of the initial error) of the regulation's "around 2.5 s"; claim: joint
    claims: {reg_Ts1_max: 1, reg_Ts2_max: 2}
    lo_pct: 0.5
    hi_pct: 10.0
    points: 96
  pdn_gains:           # PDN's gains at the regulation set-point from its printed torques (joint 1, joint 2)
    claims: [reg_tau1_peak_PDN, reg_tau2_peak_PDN]
# checks: PDN's printed numbers that did not pin its gains, predicted by the regulation with the pinned gains
# (a column of the regulation table, for one controller's row).
checks:
  reg_L2_PD_pct: {controller: PD, column: L2_pct_of_PDN}
  reg_L2_Tanh_pct: {controller: Tanh, column: L2_pct_of_PDN}

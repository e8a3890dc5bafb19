# Relevance margins of the claims audit (docs/verdict_rules.md, "One rule, margins as data").
#
# A difference between our number and the paper's smaller than its quantity type's margin is not a
# relevant difference: the claim is `reproduced` when the whole uncertainty of the difference lies within
# the margin, `not reproduced` when it lies beyond, `partly` when it straddles it. One margin per quantity
# type, the same for Monte Carlo and deterministic claims and for the orders (rankings) between
# controllers. Every margin is relative (the quantities have a scale: the paper's value, or for an order
# the mean of the two values compared); no reason below cites what this study computed. A margin of a
# time is moved to the middle of the sample-grid cell it falls in, so that no decision boundary lies on a
# value a settling time can take (pdnstudy.audit.margins.margin_of).
#
# Checked by pdnstudy.audit.margins.parse_margins: every type below present, kind `rel`, 0 < size < 1,
# a reason. The audit's margin curve (reports/tables/margin_curve.csv) re-counts the verdicts with every
# size scaled by each factor of `curve_factors`.
margins:
  time:
    kind: rel
    size: 0.05
    columns: "settling times, peak times (every *_s column)"
    reason: >-
      The paper prints settling times to 2-3 significant digits and leaves the settling band unstated;
      a settling time is a threshold crossing, which moves in proportion to the time constant of the
      loop. A 5 % change of a time constant is below what the paper's model parameters, printed to 2-4
      significant digits, pin down, and below the smallest difference between controllers the paper
      calls an improvement (its Tables give differences from 6 % up).
  final_error:
    kind: rel
    size: 0.05
    columns: "final errors e1, e2 (deg)"
    reason: >-
      A final error is an amplitude of the residual of the loop; it is held to the same relative
      precision as the other amplitudes (5 %), the paper's printed values having 2-3 significant digits.
  integral_error:
    kind: rel
    size: 0.05
    columns: "ISE, ISE/T, L2 (deg^2 s, deg^2, deg)"
    reason: >-
      An integral of the error over the response: it scales with the amplitudes and times it integrates,
      each held to 5 %; the controller differences the paper reports for it are 6-9 %, so a smaller
      difference would not change one of its statements.
  amplitude:
    kind: rel
    size: 0.05
    columns: "torques, speeds, excursions, energy, gains, percentages"
    reason: >-
      The paper leaves the integrator, the settling band, the initial state and the workspace and owl
      points unstated and prints its model to 2-4 significant digits; a 5 % difference in an amplitude is
      within what those leave open, and below the smallest controller difference the paper reports.
curve_factors: [0.5, 1.0, 2.0]

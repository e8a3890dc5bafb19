"""What a row is, for every table the reports publish (``reports/tables/<name>.csv``): the HTML report labels each
table with it (``workflow/rules/report.smk``, ``workflow/rules/readings.smk``). One entry per table; a test checks
that every published table has one."""

TABLE_ROWS = {
    # the paper's tables and the model
    "table1_parameters": "one coefficient of the paper's Table 1 (M, C, g, friction) and its value",
    "table2_literature": "one study of the paper's Table 2 (literature comparison), as the paper prints it",
    "tuning_rule": "one joint: rule (6)'s proportional gain bound and what it rests on",
    "stability": "one controller: the Lyapunov function's checks along the regulation run",
    # calibration, networks, the deterministic experiments
    "calibration": "one workspace point: its calibrated PD gains and the Section 4.1 criteria's margins",
    "rbf_fit": "one joint's RBF network (eq. 9-12): its fit, held-out error and the gain floor",
    "rbf_validation": "one held-out workspace point: the calibrated gains against the network's",
    "regulation": "one controller at the regulation set-point: L2, ISE, energy, peaks, settling (Fig. 3-4)",
    "disturbance": "one controller under the torque pulse: the dip, recovery and error (Fig. 7)",
    "tracking": "one controller on the owl path: L2 and energy, also as % of PD / Tanh (Fig. 8)",
    # the Monte Carlo statistics
    "montecarlo_summary": "one scenario (set-point or pooled) x metric x controller: the median and its bootstrap CI",
    "lilliefors": "one scenario x metric x controller: the Lilliefors normality test",
    "kruskal_wallis": "one scenario x metric: the Kruskal-Wallis test across controllers (Holm-adjusted)",
    "dunn": "one scenario x metric x pair of controllers: Dunn's post-hoc test (Holm)",
    "paired": "one scenario x metric: the paired Friedman test across controllers (same plants)",
    "pairwise": "one scenario x metric x pair of controllers: the paired difference, its CI and Wilcoxon's p",
    "improvement": "one scenario x metric: each controller's improvement over the worst",
    "robustness": "one scenario x controller: the share of trials that settle and the Fig. 5 band's width",
    # the audit around the default
    "sensitivity": "one claim: its verdict under the default and under each sensitivity variant",
    "draws": "one result claim x Monte Carlo draw: its verdict in that draw",
    "draw_counts": "one family verdict: its count in the report, and its range over the draws",
    "margin_curve": "one margin scale factor x family verdict: the number of result families",
    # the reading space
    "readings": "one reading of the design: its value of every axis, its role, admissibility and verdict counts",
    "refutations": "one reading x check: the paper's number against the reading's, and whether it refutes it",
    "claim_robustness": "one claim: the share of (admissible) readings that reproduce it",
    "family_robustness": "one result family: its default verdict, its share reproduced over admissible readings, "
                         "the axis that flips it",
    "axis_reach": "one axis value one step from the default: how many claims it flips and whether it is refuted",
    "axis_influence": "one family x axis: the share of the family's verdict variance the axis explains (eta²)",
    "joint_inconsistency": "one pair of claims that no single reading reproduces together",
    "seed_replicates": "one claim x seed: its verdict in that Monte Carlo replicate",
    "posterior_axes": "one axis value: its posterior and prior mass, given the paper's printed numbers",
    "posterior_latent": "one latent quantity (torque instant, band, PDN gains): its pinned value and credible interval",
    "posterior_claims": "one claim: its probability of being reproduced under the posterior without its own family",
    "posterior_checks": "one predictive check: the range the posterior predicts against the paper's number",
    "posterior_misfit": "one factor's most likely cell x claim: how many standard deviations the number lies off",
    "sbc": "one synthetic paper x axis: the truth, the posterior mode, whether the credible set covers the truth",
}

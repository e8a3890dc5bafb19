"""Stage `statistics`: the Monte Carlo tests of Section 4.2.

One statistics job at a time per process (``_ONE_AT_A_TIME``): the bootstrap records the warnings
scipy raises to decide the BCa fallback (``pdnstudy.stats.bootstrap``), and ``warnings.catch_warnings`` is
process-global, so two such jobs in threads could record each other's warnings.
"""

from __future__ import annotations

import threading

from pdnstudy.config import study_entropy
from pdnstudy.io import read_csv, write_csv
from pdnstudy.stats.analysis import analyze, robustness
from pdnstudy_workflow.verify import finish_job, load_npz, start_job

#: The stage's registry entry (pdnstudy_workflow.registry reads it from this file, without importing it).
STAGE = {
    "rank": 90,
    "config": ("seed", "statistics", "montecarlo.horizon_s", "montecarlo.replicate"),
    "inputs": ("montecarlo",),
    "files": {"summary": "summary.csv", "lilliefors": "lilliefors.csv", "kruskal_wallis": "kruskal_wallis.csv",
              "dunn": "dunn.csv", "paired": "paired.csv", "improvement": "improvement.csv",
              "robustness": "robustness.csv", "pairwise": "pairwise.csv"},
    "rule": "statistics",
    "tables": {"montecarlo_summary": {"file": "summary", "rank": 20},
               "lilliefors": {"file": "lilliefors", "rank": 21},
               "kruskal_wallis": {"file": "kruskal_wallis", "rank": 22},
               "dunn": {"file": "dunn", "rank": 23}, "paired": {"file": "paired", "rank": 24},
               "improvement": {"file": "improvement", "rank": 25}, "robustness": {"file": "robustness", "rank": 26},
               "pairwise": {"file": "pairwise", "rank": 27}},
}

_ONE_AT_A_TIME = threading.Lock()


def run(job) -> None:
    with _ONE_AT_A_TIME:
        _run(job)


def _run(job) -> None:
    cfg, log = start_job(job)
    out = job.output
    s = cfg["statistics"]
    trials = read_csv(job.input.trials)
    log.info("%d trial rows; alpha %g, %d bootstrap resamples (%s)", len(trials), s["alpha"],
             s["bootstrap_resamples"], s["ci_method"])
    tables = analyze(trials, seed=study_entropy(cfg), alpha=s["alpha"], ci_level=s["ci_level"],
                     n_resamples=s["bootstrap_resamples"], ci_method=s["ci_method"])
    tables["robustness"] = robustness(trials, load_npz(job.input.bands, "montecarlo"),
                                      cfg["montecarlo"]["horizon_s"])
    for name, df in tables.items():
        write_csv(df, out[name])
    finish_job(job, {"trial_rows": len(trials)})
    imp = tables["improvement"]
    log.info("improvement over the worst:\n%s", imp.to_string(index=False))

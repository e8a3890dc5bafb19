"""Bootstrap error is not a verdict: the audit's verdicts over many bootstrap seeds.

Run on demand (not collected by pytest), after a run of the default config:

    PYTHONPATH=src python benchmarks/bench_bootstrap_seeds.py [--seeds 20] [--resamples 2000] \
        [--configfile config/default_only.yaml]

Workload: the default run's Monte Carlo trial table (``results/montecarlo/<key>/trials.csv``, the
key of the default variant), its statistics recomputed by ``pdnstudy.stats.analysis.analyze`` with
``--seeds`` different seeds (the config's seed, then seed + 1, ...) and ``--resamples`` bootstrap
resamples; every other table is the run's own. For each seed the whole audit
(``data/claims.yaml``) is run; a claim whose verdict is not the same under every seed sits within
the bootstrap error of a decision boundary. The bootstrap only moves CIs, so only claims reading a
CI (Monte Carlo values, paired rankings) can move.

``--without-error-rule`` measures the verdicts without the "within bootstrap error" rule of
docs/verdict_rules.md (how many would move by the seed alone).

Printed: one line per claim (and per family) whose verdict moves, with the share of seeds giving each
verdict, then a machine-readable last line
``RESULT seeds=<n> resamples=<B> moving_claims=<k> moving_families=<f>``.
"""

from __future__ import annotations

import argparse
import time
from collections import Counter
from pathlib import Path

from pdnstudy.audit import load_claims, load_margins, run_audit
from pdnstudy.config import variant_config
from pdnstudy.io import read_csv
from pdnstudy.stats.analysis import analyze
from pdnstudy_workflow.keys import stage_keys
from pdnstudy_workflow.layout import audit_table_paths

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--resamples", type=int, default=None, help="default: config statistics.bootstrap_resamples")
    ap.add_argument("--configfile", default="config/default_only.yaml")
    ap.add_argument("--without-error-rule", action="store_true",
                    help="drop montecarlo_summary.n_resamples, so the 'within bootstrap error' rule is off")
    args = ap.parse_args()
    from pdnstudy_workflow.cli import checked_config

    cfg = checked_config(ROOT / "config/config.yaml", args.configfile)
    keys = stage_keys(variant_config(cfg, "default"))
    paths = {k: ROOT / v for k, v in audit_table_paths(keys).items()}
    if missing := [str(p) for p in paths.values() if not p.is_file()]:
        raise SystemExit(f"run the default config first: {missing[0]} is missing")
    tables = {k: read_csv(p) for k, p in paths.items()}
    trials_path = ROOT / "results" / "montecarlo" / keys["montecarlo"] / "trials.csv"
    trials = read_csv(trials_path)
    s = cfg["statistics"]
    n_res = args.resamples or s["bootstrap_resamples"]
    claims = load_claims(ROOT / "data" / "claims.yaml")
    margins = load_margins(ROOT / "data" / "margins.yaml")
    verdicts: dict[str, list[str]] = {}
    fam_verdicts: dict[str, list[str]] = {}
    t0 = time.perf_counter()
    for i in range(args.seeds):
        st = analyze(trials, seed=cfg["seed"] + i, alpha=s["alpha"], ci_level=s["ci_level"], n_resamples=n_res,
                     ci_method=s["ci_method"])
        st["montecarlo_summary"] = st.pop("summary")
        if args.without_error_rule:
            st["montecarlo_summary"] = st["montecarlo_summary"].drop(columns=["n_resamples"])
        assert {"montecarlo_summary", "pairwise", "paired"} <= set(st) and set(st) <= set(tables)
        audit = run_audit(claims, {**tables, **st}, margins)
        for r in audit.itertuples():
            verdicts.setdefault(r.claim_id, []).append(r.verdict)
        fams = audit[audit["kind"] == "result"].drop_duplicates("family")
        for fam, v in zip(fams["family"], fams["family_verdict"]):
            fam_verdicts.setdefault(fam, []).append(v)
    for what, d in (("claim", verdicts), ("family", fam_verdicts)):
        for k, v in d.items():
            c = Counter(v)
            if len(c) > 1:
                print(f"{what} {k}: " + ", ".join(f"{x} {n / len(v):.0%}" for x, n in c.most_common()))
    moving = sum(len(set(v)) > 1 for v in verdicts.values())
    moving_f = sum(len(set(v)) > 1 for v in fam_verdicts.values())
    print(f"{args.seeds} seeds x {n_res} resamples in {time.perf_counter() - t0:.0f} s")
    print(f"RESULT seeds={args.seeds} resamples={n_res} moving_claims={moving} moving_families={moving_f}")


if __name__ == "__main__":
    main()

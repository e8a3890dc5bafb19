"""Claims audit: hold each number the paper states against a table the pipeline made.

``load_claims`` reads and validates ``data/claims.yaml``; ``run_audit`` compares every claim with
the reproduced tables (``name -> DataFrame``, columns as in :data:`TABLE_COLUMNS`);
``verdict_counts`` and ``audit_markdown`` summarise. Pure functions, no file paths. The paper's
numbers are only compared against, never used to compute a reproduced value. The verdict rules
themselves live in :mod:`pdnstudy.audit.verdicts` and docs/verdict_rules.md.

Every claim has a ``kind`` (what is being checked) and a ``check`` (how):

* kind ``result``: decided by what the pipeline simulated (``reproduced`` / ``partly`` /
  ``not reproduced``); ``consistency``: the paper's numbers against each other or physics
  (``consistent`` / ``inconsistent in paper``); ``setup``: a value the study is configured with
  (``as configured`` / ``differs``). Any kind may be ``not checkable``.
* check ``value``, ``bound``, ``ranking``, ``significance`` (read a table), ``formula`` (the
  paper's own numbers through the small safe evaluator :func:`safe_eval`), ``not_checkable``.

A result claim belongs to a ``family`` (one quantity or statement of the paper) with a ``role``;
:func:`family_table` derives one verdict per family (:func:`verdicts.family_verdict`), the headline
(:func:`counts_line`) counts families first, and :func:`why_markdown` groups the families not
reproduced by ``cause``. Rankings are decided by paired differences against equivalence margins,
significance by the paired Friedman test (docs/verdict_rules.md).

The package's modules, in the order a claim goes through them: :mod:`.claims` (schema, safe
evaluator, loading), :mod:`.lookup` (the rows a claim reads, its printed numbers), :mod:`.evaluators`
(one per check), :mod:`.evaluate` (every claim, families, counts), :mod:`.markdown`. The boundary
probes of the "every result claim can fail" tests are in ``tests/helpers_probes.py``.
"""

from pdnstudy.audit.claims import (
    CHECKS,
    COLUMNS,
    CONTRACT_COLUMNS,
    FAMILY_COLUMNS,
    KIND_VERDICTS,
    KINDS,
    TABLE_COLUMNS,
    VERDICTS,
    load_claims,
    safe_eval,
    validate_claim,
)
from pdnstudy.audit.evaluate import audit_claim, family_counts, family_table, margin_curve, run_audit, verdict_counts
from pdnstudy.audit.margins import load_margins, parse_margins
from pdnstudy.audit.markdown import audit_markdown, counts_line, why_markdown

__all__ = ["TABLE_COLUMNS", "CONTRACT_COLUMNS", "COLUMNS", "FAMILY_COLUMNS", "VERDICTS", "KIND_VERDICTS", "KINDS",
           "CHECKS", "safe_eval", "validate_claim", "load_claims", "audit_claim", "run_audit", "family_table",
           "margin_curve", "load_margins", "parse_margins",
           "family_counts", "verdict_counts", "counts_line", "why_markdown", "audit_markdown"]

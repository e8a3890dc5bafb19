"""The reading space: every verdict across every plausible reading of the paper.

The paper leaves much unpublished or ambiguous (the workspace points, the calibration objective,
the owl, the Monte Carlo spread, how some metrics are defined). ``data/readings.yaml`` declares
each ambiguity as an *axis* of plausible *values*, the first being the default reading
(``config/config.yaml`` as it is). A *reading* picks one value per axis; it is a partial config
merged over the default, so it runs through the same pipeline (a multiverse / specification-curve
analysis, Steegen et al. 2016, Simonsohn et al. 2020, applied to what a paper leaves open).

Pure functions, no file paths and no simulation (the audits are read by the workflow's
``pdnstudy_workflow.readings``):

* :func:`validate_readings`: the axis file against its schema, and what a
  schema cannot say (unique ids, no key set by two axes, the first value equal to the default,
  every value giving a valid config);
* :func:`reading_overrides`, :func:`reading_config`, :func:`reading_id`: a reading
  (``{axis id: value index}``, missing axes at their default) as a partial and a full config, and
  a stable id that depends only on the reading's non-default choices;
* :func:`design`: the default, every axis one at a time around it (the values the text contradicts
  as misreport hypotheses), and the posterior's factor grid (each experiment's product of plausible values);
* :mod:`.fit`: the noise baseline (seed replicates), refutations and admissibility;
* :mod:`.likelihood` and :mod:`.posterior`: the likelihood of the paper's printed numbers and the factorised
  posterior over the grid, with every verdict as a probability; :mod:`.latents`: the quantities the paper's
  numbers pin on a continuum (the torque's read instant, PDN's gains) and the predictive checks;
* :func:`readings_table`, :func:`claim_robustness`, :func:`family_table`, :func:`joint_inconsistency`:
  the report tables.

The method, the axes and the tables are described in ``docs/reading_space.md``.

Audits are DataFrames with columns ``claim_id``, ``verdict`` and ``kind`` (``result``,
``consistency``, ``setup``); a missing ``kind`` column or value counts as ``result``. Only
``result`` claims are counted and scored.

The package's modules: :mod:`.space` (the axis file, readings, ids), :mod:`.audits` (an audit's result claims
and counts), :mod:`.design`, :mod:`.fit`, :mod:`.likelihood`, :mod:`.posterior`, :mod:`.latents`, :mod:`.tables`
(the report tables) and :mod:`.page` (its report page); the
readings' stage records among the workflow's, and their audits read back, are ``pdnstudy_workflow.readings``.
"""

from pdnstudy.config import deep_merge  # the merge a reading's config is made with (tests compare with it)
from pdnstudy.readings.audits import result_claims, result_counts
from pdnstudy.readings.design import design, design_table
from pdnstudy.readings.fit import (
    admissible,
    contradicted,
    printed_number,
    refutations,
    refuted_by,
    seed_flips,
    seed_replicates,
    seed_spread,
)
from pdnstudy.readings.space import (
    DEFAULT_READING_ID,
    DEPENDS,
    RESULT_VERDICTS,
    ROBUST,
    VERDICT_RANK,
    ReadingsError,
    axes_touching,
    axis_ids,
    canonical_reading,
    changed_keys,
    full_reading,
    leaf_paths,
    reading_config,
    reading_id,
    reading_label,
    reading_overrides,
    validate_readings,
)
from pdnstudy.readings.tables import (
    claim_robustness,
    family_table,
    joint_inconsistency,
    readings_table,
    report_tables,
    verdict_matrix,
)

__all__ = [
    "DEFAULT_READING_ID", "DEPENDS", "RESULT_VERDICTS", "ROBUST", "VERDICT_RANK", "admissible",
    "axes_touching", "design", "design_table", "axis_ids", "canonical_reading", "changed_keys", "claim_robustness",
    "contradicted", "deep_merge", "family_table", "full_reading", "joint_inconsistency", "leaf_paths",
    "printed_number", "reading_config", "reading_id", "reading_label", "reading_overrides", "readings_table",
    "ReadingsError", "refutations", "refuted_by", "report_tables", "result_claims", "result_counts", "seed_flips",
    "seed_replicates", "seed_spread", "validate_readings", "verdict_matrix",
]

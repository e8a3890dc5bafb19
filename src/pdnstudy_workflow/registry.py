"""The pipeline's stages and the tables they publish, in one place (docs/architecture.md, "A new stage").

Each keyed stage writes under ``results/<stage>/<key>/``. Its entry says what its key covers (the
config entries it reads, as dotted paths, and the stages whose outputs it reads: ``pdnstudy_workflow.keys``),
the files it writes there (``pdnstudy_workflow.layout``), the rule that writes its manifest (what to
``--forcerun`` when one of its files is damaged: ``pdnstudy_workflow.verify``) and the tables it publishes
(the report's tables and the audit's inputs). The rules name the same files in their ``.smk``
(readable on their own); ``tests/workflow/test_registry.py`` checks that every file of every entry is the output
of exactly one rule, the manifest's of the entry's rule.

Order: a stage comes after the stages it reads.
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType

STAT_TABLES = ("summary", "lilliefors", "kruskal_wallis", "dunn", "paired", "improvement", "robustness",
               "pairwise")


@dataclass(frozen=True)
class Stage:
    """One keyed stage: ``config`` (dotted config entries its key covers), ``inputs`` (stages it reads),
    ``files`` (name -> file under its folder; chunk files are not listed), ``rule`` (writes the manifest)."""

    config: tuple[str, ...]
    inputs: tuple[str, ...]
    files: MappingProxyType
    rule: str
    chunks: str = ""  # the chunk files' pattern under the folder, if the stage has chunk jobs


def _stage(config, inputs, files, rule, chunks=""):
    return Stage(tuple(config), tuple(inputs), MappingProxyType(dict(files)), rule, chunks)


STAGES: dict[str, Stage] = {
    "workspace": _stage(("seed", "workspace", "plant.l_m"), (), {"points": "points.csv"}, "workspace"),
    # the calibration's simulations (pdnstudy.method.calibration_sweep.sweep): what changes a trajectory, the
    # candidates and the selections whose refine blocks it simulates (criteria and settling bank)
    "calibration_sweep": _stage(("simulation", "calibration.horizon_s", "calibration.kp1_bounds",
                                 "calibration.kp2_bounds", "calibration.coarse_grid", "calibration.refine_grid",
                                 "calibration.limits", "calibration.settling_bank", "calibration.chunks",
                                 "calibration.initial_state",
                                 "plant.coefficients", "plant.gravity_mps2", "plant.tau_max_Nm",
                                 "controllers.pdn.rho"),
                                ("workspace",), {"sweep": "sweep.npz"}, "calibration_sweep",
                                chunks="chunks/{chunk}.npz"),
    # the choice among the swept candidates (pdnstudy.method.calibration_sweep.select): no simulation
    "calibration": _stage(("metrics", "calibration.objective", "calibration.limits"),
                          ("workspace", "calibration_sweep"), {"gains": "gains.csv"}, "calibration"),
    "rbf": _stage(("rbf", "workspace", "controllers.pdn.rho"), ("calibration",),
                  {"network": "network.json", "validation": "validation.csv", "fit": "rbf_fit.csv"}, "rbf"),
    "regulation": _stage(("simulation", "plant", "controllers", "metrics", "regulation"), ("rbf",),
                         {"series": "timeseries.npz", "table": "regulation.csv", "stability": "stability.csv",
                          "tuning": "tuning_rule.csv"}, "regulation"),
    "montecarlo": _stage(("seed", "simulation", "plant", "controllers", "metrics", "montecarlo"), ("rbf",),
                         {"trials": "trials.csv", "bands": "bands.npz"}, "montecarlo",
                         chunks="sp{sp}/chunk{chunk}.npz"),
    "disturbance": _stage(("simulation", "plant", "controllers", "metrics", "disturbance"), ("rbf",),
                          {"series": "timeseries.npz", "table": "disturbance.csv"}, "disturbance"),
    "tracking": _stage(("simulation", "plant", "controllers", "metrics", "tracking"), ("rbf",),
                       {"owl": "owl.csv", "series": "timeseries.npz", "table": "tracking.csv"}, "tracking"),
    "statistics": _stage(("seed", "statistics", "montecarlo.horizon_s", "montecarlo.replicate"), ("montecarlo",),
                         {t: f"{t}.csv" for t in STAT_TABLES}, "statistics"),
    # the definitions of the metrics it reads (pdnstudy.dynamics.metric_bank): a definition reading is a new audit only
    "audit": _stage(("definitions",), ("statistics", "regulation", "disturbance", "tracking", "rbf", "calibration"),
                    {"audit": "audit.csv"}, "audit"),
}

# The result tables of one reading, in the report's order: table name -> (stage, file name in the stage's
# entry). The tables rule publishes each (reports/tables/<name>.csv); the audit reads those of AUDITED.
TABLES: dict[str, tuple[str, str]] = {
    "regulation": ("regulation", "table"),
    "montecarlo_summary": ("statistics", "summary"),
    **{t: ("statistics", t) for t in STAT_TABLES if t != "summary"},
    "disturbance": ("disturbance", "table"),
    "tracking": ("tracking", "table"),
    "calibration": ("calibration", "gains"),
    "rbf_fit": ("rbf", "fit"),
    "rbf_validation": ("rbf", "validation"),
    "tuning_rule": ("regulation", "tuning"),
    "stability": ("regulation", "stability"),
}
# The tables the audit reads (pdnstudy.audit.TABLE_COLUMNS names their columns): all but the RBF's
# validation on held-out points, which no claim of the paper is about.
AUDITED = tuple(t for t in TABLES if t != "rbf_validation")


def chunk_count(stage: str, config: dict) -> int:
    """Chunk jobs per set-point (Monte Carlo: ``ceil(trials / chunk_size)``) or per sweep (``chunks``) of a
    stage's record config (``keys.stage_record``)."""
    if stage == "montecarlo":
        mc = config["montecarlo"]
        return -(-mc["trials"] // mc["chunk_size"])
    if stage == "calibration_sweep":
        return config["calibration"]["chunks"]
    raise ValueError(f"stage {stage!r} has no chunk jobs")

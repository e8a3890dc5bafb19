# Shared helpers of the rules: stage keys of every variant, library inputs, config snapshots.
# Every stage writes under results/<stage>/<key>/ (pdnstudy_workflow.keys); a rule's {key} wildcard picks the
# record (config entries read + input keys) from BY_KEY, so one job serves every variant with that key.
import functools
import json

from pdnstudy.config import config_hash, load_yaml, sections
from pdnstudy_workflow.deps import script_deps
from pdnstudy.plots.figures import FIGURE_NAMES, FIGURE_STAGE, FIGURES
from pdnstudy_workflow.keys import select, variant_records
from pdnstudy_workflow.layout import audit_table_paths, chunk_path, stage_path, table_paths
from pdnstudy_workflow.registry import STAGES, chunk_count
from pdnstudy_workflow.readings import READING_PREFIX
from pdnstudy.report.pages import PAGES as REPORT_PAGES

RECORDS = variant_records(config)  # {variant: {stage: record}}
VARIANTS = list(RECORDS)
BY_KEY = {stage: {} for stage in STAGES}
for _recs in RECORDS.values():
    for _stage, _rec in _recs.items():
        BY_KEY[_stage].setdefault(_rec["key"], _rec)
KEY = {stage: rec["key"] for stage, rec in RECORDS["default"].items()}  # the default's keys


def add_records(recs):
    """Let the rules find these stage records by key (a key already there is shared, not added)."""
    for _stage, _rec in recs.items():
        BY_KEY[_stage].setdefault(_rec["key"], _rec)


# The default's independent Monte Carlo draws (config `draws`; draw 0 is the default itself): the same stages
# under montecarlo.replicate r, so they share the calibration, networks and deterministic experiments.
from pdnstudy.config import deep_merge as _deep_merge
from pdnstudy_workflow.keys import stage_records as _stage_records

DRAW_RECORDS = [RECORDS["default"]] + [_stage_records(_deep_merge(config, {"montecarlo": {"replicate": r}}))
                                       for r in range(1, config["draws"])]
for _recs in DRAW_RECORDS[1:]:
    add_records(_recs)
DRAW_AUDITS = [stage_path("audit", recs["audit"]["key"], "audit") for recs in DRAW_RECORDS]
DRAWS_KEY = config_hash([recs["audit"]["key"] for recs in DRAW_RECORDS])


# The reading space (docs/reading_space.md): each reading of the design is a variant whose stage records
# join BY_KEY, so a stage two readings (or a reading and the default) share is one job.
READINGS_ON = bool(config["readings"]["run"])
if READINGS_ON:
    from pdnstudy.checks import load_schema as _load_schema
    from pdnstudy.readings import validate_readings
    from pdnstudy_workflow.readings import design_key, design_rows, load_space, reading_records

    _schema = _load_schema()
    READING_SPACE_FILE = "data/readings.yaml"
    try:
        # only the axes varied are checked against this config (another config may differ on the others)
        SPACE = load_space(ROOT / READING_SPACE_FILE, config["readings"]["axes"])
        validate_readings(SPACE, config, load_yaml((ROOT / "workflow/schemas/readings.schema.yaml").read_text()),
                          _schema)
    except ValueError as _exc:
        sys.exit(f"pdnstudy: {READING_SPACE_FILE}: {_exc}")
    # the design: the default, one axis at a time, the posterior's factor grid, the seed replicates
    READING_ROWS = design_rows(config, SPACE, _schema)
    READING_RECORDS = reading_records(config, SPACE, READING_ROWS)
    for _recs in READING_RECORDS.values():
        add_records(_recs)
    READINGS_KEY = design_key(config, READING_ROWS, READING_RECORDS)
else:  # the rules of workflow/rules/readings.smk exist but no target asks for them
    READING_ROWS, READING_RECORDS, SPACE, READINGS_KEY = [], {}, {"axes": []}, "off"
REPORTS = config["reports_dir"]
CONFIG_HASH = config_hash(config)
try:  # a bad PDNSTUDY_WORKERS stops the run here, before any job (each job reads it again)
    from pdnstudy_workflow.workers import worker_count as _worker_count

    _worker_count(1, False)  # the variable's value alone (--report, --unlock, a cluster run: no cores to read here)
except ValueError as _exc:
    sys.exit(f"pdnstudy: {_exc}")


wildcard_constraints:
    key=r"[0-9a-f]{12}",
    chunk=r"\d+",
    sp=r"\d+",


def lib(script):
    """Library files the script imports, transitively (pdnstudy_workflow.deps): editing one reruns the rule."""
    return script_deps(f"workflow/scripts/{script}.py", root=ROOT)


def record(stage):
    """The rule's params: what the key covers (one value per key, so never a 'params changed' rerun)."""
    return lambda w: BY_KEY[stage][w.key]


def upstream(stage, source, name):
    """A file of stage `source` that the job of `stage` with wildcard key reads."""
    return lambda w: stage_path(source, BY_KEY[stage][w.key]["inputs"][source], name)


def upstream_manifests(stage):
    return lambda w: [stage_path(s, k, "manifest") for s, k in BY_KEY[stage][w.key]["inputs"].items()]


def default_file(stage, name):
    return stage_path(stage, KEY[stage], name)


# Config snapshots for the rules with fixed outputs (tables, report): the entries travel in a file whose
# name is their hash, so a change shows as a new input, not as a params dump in `reason:`.
SNAPSHOTS = {}


def snapshot(*paths):
    data = select(config, paths) if paths else config
    h = config_hash(data)
    SNAPSHOTS[h] = data
    return f"results/config/{h}.json"


def write_variant_table():
    """logs/variants.tsv: each variant's key per stage (a job's log names its key)."""
    path = Path("logs/variants.tsv")
    path.parent.mkdir(parents=True, exist_ok=True)
    stages = list(STAGES)
    rows = ["variant\t" + "\t".join(stages)]
    rows += ["\t".join([v, *(RECORDS[v][s]["key"] for s in stages)]) for v in VARIANTS]
    rows += ["\t".join([f"{READING_PREFIX}{r}", *(recs[s]["key"] for s in stages)])
             for r, recs in READING_RECORDS.items()]
    path.write_text("\n".join(rows) + "\n")
    return path


def sweep_chunks(wildcards):
    """The sweep's chunk files (pdnstudy_workflow.registry: the count and the pattern)."""
    n = chunk_count("calibration_sweep", BY_KEY["calibration_sweep"][wildcards.key]["config"])
    return [chunk_path("calibration_sweep", wildcards.key, chunk=c) for c in range(n)]


def mc_chunk_files(wildcards):
    """The Monte Carlo's chunk files, every set-point's (pdnstudy_workflow.registry: the count and the pattern)."""
    cfg = BY_KEY["montecarlo"][wildcards.key]["config"]
    n = chunk_count("montecarlo", cfg)
    return [chunk_path("montecarlo", wildcards.key, sp=sp, chunk=c)
            for sp in range(len(cfg["montecarlo"]["setpoints_deg"])) for c in range(n)]


def audit_tables(wildcards):
    """The result tables the audit with this key reads."""
    return audit_table_paths(BY_KEY["audit"][wildcards.key]["inputs"])


# --- figures (the registry pdnstudy.plots.figures says what each one reads; the files are named here) ---

# The files behind each input name of the figure registry (pdnstudy.plots.figures.INPUT_KINDS): the default's.
FIGURE_INPUT_PATHS = {
    "points": default_file("workspace", "points"),
    "network": default_file("rbf", "network"),
    "regulation_series": default_file("regulation", "series"),
    "regulation_table": default_file("regulation", "table"),
    "bands": default_file("montecarlo", "bands"),
    "trials": default_file("montecarlo", "trials"),
    "disturbance_series": default_file("disturbance", "series"),
    "tracking_series": default_file("tracking", "series"),
    "tracking_table": default_file("tracking", "table"),
    "owl": default_file("tracking", "owl"),
    "claims": "data/claims.yaml",
    "audit": default_file("audit", "audit"),
    "margin_curve": f"results/audit_draws/{DRAWS_KEY}/margin_curve.csv",
    "draw_counts": f"results/audit_draws/{DRAWS_KEY}/count_range.csv",
    "montecarlo_summary": default_file("statistics", "summary"),
    # the reading space's (an optional input: without the reading space the dashboard draws without it)
    "claim_robustness": f"results/readings/{READINGS_KEY}/tables/claim_robustness.csv" if READINGS_ON else None,
    "seed_replicates": f"results/readings/{READINGS_KEY}/tables/seed_replicates.csv" if READINGS_ON else None,
}
# Each figure's config entries travel in a snapshot file (a change shows as a new input, not a params dump).
FIGURE_CONFIG = {name: snapshot(*spec.config) for name, spec in FIGURES.items()}


def figure_inputs(wildcards):
    """What one figure reads (its registry entry's inputs), its config entries, its style, and its code
    (the figure script's imports and those of its own family, which the script imports by name; the
    package imports no family, so editing one family reruns its figures only)."""
    spec = FIGURES[wildcards.figure]
    own = f"src/pdnstudy/plots/{spec.module}.py"
    code = {*lib("figures"), own, *script_deps(own, root=ROOT)}
    return {**{k: FIGURE_INPUT_PATHS[k] for k in spec.inputs if FIGURE_INPUT_PATHS[k] is not None},
            "cfg": FIGURE_CONFIG[wildcards.figure],
            "style": "workflow/report/pdnstudy.mplstyle",
            "lib": sorted(code)}


def figure_caption(wildcards):
    """The figure's caption (workflow/report/<figure>.rst), passed to the report through ../report/figure.rst."""
    return Path(ROOT, "workflow/report", f"{wildcards.figure}.rst").read_text()


@functools.cache
def _audit_for_labels():
    from pdnstudy.io import read_csv

    path = Path(REPORTS, "claims_audit.csv")
    return read_csv(path) if path.is_file() else None


def figure_report_labels(wildcards):
    """The figure's labels in the HTML report: its headline claim, the paper's number and ours, its
    claims' verdicts (pdnstudy.report.pages.figure_labels), read from the claims audit when the report is built."""
    from pdnstudy.report.pages import figure_labels

    return figure_labels(_audit_for_labels(), wildcards.figure)


# --- the keyed stage jobs: the stage function pdnstudy_workflow.stages.<name>.run, called from the run block ---

STAGE_LIB_ROOT = "src/pdnstudy_workflow/stages"


def stage_lib(name):
    """The code a stage job runs: its module pdnstudy_workflow.stages.<name>, the job runner, and the library files
    they import (pdnstudy_workflow.deps, transitively): editing one reruns the rule."""
    files = [f"{STAGE_LIB_ROOT}/{name}.py", "src/pdnstudy_workflow/job.py", f"{STAGE_LIB_ROOT}/__init__.py",
             "src/pdnstudy_workflow/__init__.py"]
    deps = {d for f in files[:2] for d in script_deps(f, root=ROOT)}
    return sorted(deps | set(files))


def run_stage(name, input, output, params, wildcards, log, rule, conda_env=None, conda_base_path=None):
    """A `run:` block's job: pdnstudy_workflow.stages.<name>.run, in one of `--cores` warm worker processes when
    this is a local run on more than one core (a thread of Snakemake's otherwise: cluster jobs, --cores 1), or in
    a process of its own in the rule's conda environment under `--sdm conda` (``conda_env``, a local of every
    `run:` block); its log for its duration, its failure in one line (pdnstudy_workflow.workers.run_stage)."""
    from pdnstudy_workflow.workers import run_stage as run, worker_count

    workers = worker_count(workflow.cores, workflow.is_main_process and workflow.local_exec)
    run(name, input, output, params, wildcards, log, rule, workers, conda_env, conda_base_path)


def plan_line():
    """The run's opening line: what the study holds (its stages' keys, fixed at parse time: the step total never
    grows during a run) and how long it took from nothing on this machine (benchmarks/measured.json, when it was
    measured for this config)."""
    from pdnstudy_workflow.measured import measured_seconds

    hit = measured_seconds(Path(ROOT, "benchmarks/measured.json"), config, READINGS_ON)
    when = (f"from nothing it took {hit[0] / 60:.0f} min on {hit[1]['cores']} cores (benchmarks/measured.json, "
            f"{hit[1]['date']}); a rerun redoes only what changed" if hit
            else "no time measured for this config (benchmarks/bench_study.py)")
    readings = f" and {len(READING_ROWS)} readings of the reading space" if READINGS_ON else " alone"
    return (f"pdnstudy: the default reading{readings}: {len(BY_KEY['calibration_sweep'])} calibration sweeps, "
            f"{len(BY_KEY['montecarlo'])} Monte Carlo runs, {len(BY_KEY['statistics'])} statistics, "
            f"{len(BY_KEY['audit'])} audits in {len(SINGLE_AUDITS) + len(AUDIT_BATCHES)} jobs (audit.smk); {when}")

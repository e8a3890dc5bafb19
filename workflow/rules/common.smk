# Shared helpers of the rules: stage keys of every variant, library inputs, config snapshots.
# Every stage writes under results/<stage>/<key>/ (pdnstudy.keys); a rule's {key} wildcard picks the
# record (config entries read + input keys) from BY_KEY, so one job serves every variant with that key.
import json

from pdnstudy.batch import ownership, plan_batches
from pdnstudy.config import config_hash, load_yaml, sections
from pdnstudy.deps import script_deps
from pdnstudy.figures import FIGURE_NAMES, FIGURE_STAGE, FIGURES
from pdnstudy.keys import STAGES, select, variant_records
from pdnstudy.layout import STAGE_FILES, STAT_TABLES, audit_table_paths, stage_outputs, stage_path
from pdnstudy.readings_dag import READING_PREFIX
from pdnstudy.report import PAGES as REPORT_PAGES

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


# The reading space (docs/reading_space.md): each reading of the design is a variant whose stage records
# join BY_KEY, so a stage two readings (or a reading and the default) share is one job.
READINGS_ON = bool(config["readings"]["run"])
if READINGS_ON:
    from pdnstudy.checks import load_schema as _load_schema
    from pdnstudy.readings import validate_readings
    from pdnstudy.readings_dag import design_key, design_rows, load_space, reading_records

    _schema = _load_schema()
    READING_SPACE_FILE = "data/readings.yaml"
    try:
        # only the axes varied are checked against this config (another config may differ on the others)
        SPACE = load_space(ROOT / READING_SPACE_FILE, config["readings"]["axes"])
        validate_readings(SPACE, config, load_yaml((ROOT / "workflow/schemas/readings.schema.yaml").read_text()),
                          _schema)
    except ValueError as _exc:
        sys.exit(f"pdnstudy: {READING_SPACE_FILE}: {_exc}")
    READING_ROWS = design_rows(config, SPACE, _schema)
    READING_RECORDS = reading_records(config, SPACE, READING_ROWS)
    for _recs in READING_RECORDS.values():
        add_records(_recs)
    READINGS_KEY = design_key(config, READING_ROWS, READING_RECORDS)
else:  # the rules of workflow/rules/readings.smk exist but no target asks for them
    READING_ROWS, READING_RECORDS, SPACE, READINGS_KEY = [], {}, {"axes": []}, "off"
REPORTS = config["reports_dir"]
CONFIG_HASH = config_hash(config)


wildcard_constraints:
    key=r"[0-9a-f]{12}",
    chunk=r"\d+",
    sp=r"\d+",


def lib(script):
    """Library files the script imports, transitively (pdnstudy.deps): editing one reruns the rule."""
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


def calibration_chunks(wildcards):
    n = BY_KEY["calibration"][wildcards.key]["config"]["calibration"]["chunks"]
    return [f"results/calibration/{wildcards.key}/chunks/{c}.csv" for c in range(n)]


def mc_chunk_files(wildcards):
    mc = BY_KEY["montecarlo"][wildcards.key]["config"]["montecarlo"]
    n = -(-mc["trials"] // mc["chunk_size"])
    return [f"results/montecarlo/{wildcards.key}/sp{sp}/chunk{c}.npz"
            for sp in range(len(mc["setpoints_deg"])) for c in range(n)]


def audit_tables(wildcards):
    """The result tables the audit with this key reads."""
    return audit_table_paths(BY_KEY["audit"][wildcards.key]["inputs"])


# --- figures (the registry pdnstudy.figures says what each one reads; the files are named here) ---

# The files behind each input name of the figure registry (pdnstudy.figures.INPUT_KINDS): the default's.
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
}
# Each figure's config entries travel in a snapshot file (a change shows as a new input, not a params dump).
FIGURE_CONFIG = {name: snapshot(*spec.config) for name, spec in FIGURES.items()}


# The figure script imports every figure family of pdnstudy.plots; a figure depends on its own family only.
FAMILY_FILES = {f"src/pdnstudy/plots/{spec.module}.py" for spec in FIGURES.values()}


def figure_inputs(wildcards):
    """What one figure reads (its registry entry's inputs), its config entries, its style, and its code
    (the figure script's imports, less the other figure families: editing one family reruns its figures)."""
    spec = FIGURES[wildcards.figure]
    others = FAMILY_FILES - {f"src/pdnstudy/plots/{spec.module}.py"}
    return {**{k: FIGURE_INPUT_PATHS[k] for k in spec.inputs}, "cfg": FIGURE_CONFIG[wildcards.figure],
            "style": "workflow/report/pdnstudy.mplstyle",
            "lib": [f for f in lib("figures") if f not in others]}


def figure_caption(wildcards):
    """The figure's caption (workflow/report/<figure>.rst), passed to the report through ../report/figure.rst."""
    return Path(ROOT, "workflow/report", f"{wildcards.figure}.rst").read_text()


# --- the keyed stage jobs: one spec per rule, read by the rule and by the reading-space batches ---
# input: name -> a path, a list of paths, or a function of the wildcards; "*" -> a function giving a dict.
JOBS = {
    "workspace": {"stage": "workspace", "script": "workspace", "log": "logs/workspace/{key}.log",
                  "input": {"lib": lib("workspace")}, "output": stage_outputs("workspace")},
    "calibrate_chunk": {"stage": "calibration", "script": "calibrate_chunk",
                        "log": "logs/calibrate_chunk/{key}/chunk{chunk}.log",
                        "input": {"points": upstream("calibration", "workspace", "points"),
                                  "manifests": upstream_manifests("calibration"), "lib": lib("calibrate_chunk")},
                        "output": {"gains": "results/calibration/{key}/chunks/{chunk}.csv"}},
    "gather_calibration": {"stage": "calibration", "script": "gather_calibration",
                           "log": "logs/gather_calibration/{key}.log",
                           "input": {"chunks": calibration_chunks,
                                     "points": upstream("calibration", "workspace", "points"),
                                     "manifests": upstream_manifests("calibration"),
                                     "lib": lib("gather_calibration")},
                           "output": stage_outputs("calibration")},
    "fit_rbf": {"stage": "rbf", "script": "fit_rbf", "log": "logs/fit_rbf/{key}.log",
                "input": {"gains": upstream("rbf", "calibration", "gains"), "manifests": upstream_manifests("rbf"),
                          "lib": lib("fit_rbf")},
                "output": stage_outputs("rbf")},
    **{name: {"stage": name, "script": name, "log": f"logs/{name}/{{key}}.log",
              "input": {"network": upstream(name, "rbf", "network"), "manifests": upstream_manifests(name),
                        "lib": lib(name)},
              "output": stage_outputs(name)} for name in ("regulation", "disturbance", "tracking")},
    "montecarlo_chunk": {"stage": "montecarlo", "script": "montecarlo_chunk",
                         "log": "logs/montecarlo_chunk/{key}/sp{sp}_chunk{chunk}.log",
                         "input": {"network": upstream("montecarlo", "rbf", "network"),
                                   "manifests": upstream_manifests("montecarlo"), "lib": lib("montecarlo_chunk")},
                         "output": {"chunk": "results/montecarlo/{key}/sp{sp}/chunk{chunk}.npz"}},
    "montecarlo_gather": {"stage": "montecarlo", "script": "montecarlo_gather",
                          "log": "logs/montecarlo_gather/{key}.log",
                          "input": {"chunks": mc_chunk_files, "lib": lib("montecarlo_gather")},
                          "output": stage_outputs("montecarlo")},
    "statistics": {"stage": "statistics", "script": "statistics", "log": "logs/statistics/{key}.log",
                   "input": {"trials": upstream("statistics", "montecarlo", "trials"),
                             "bands": upstream("statistics", "montecarlo", "bands"),
                             "manifests": upstream_manifests("statistics"), "lib": lib("statistics")},
                   "output": stage_outputs("statistics")},
    "audit": {"stage": "audit", "script": "audit", "log": "logs/audit/{key}.log",
              "input": {"*": audit_tables, "manifests": upstream_manifests("audit"), "claims": "data/claims.yaml",
                        "lib": lib("audit")},
              "output": stage_outputs("audit")},
}


def job_input(rule):
    """The rule's input as a function of its wildcards (for `input: unpack(job_input(rule))`)."""
    def inputs(wildcards):
        out = {}
        for name, value in JOBS[rule]["input"].items():
            if name == "*":
                out.update(value(wildcards))
            else:
                out[name] = value(wildcards) if callable(value) else value
        return out
    return inputs


def job_script(rule):
    return f"../scripts/{JOBS[rule]['script']}.py"


def stage_jobs(stage, key):
    """The concrete jobs (input, output, params, log, wildcards) the rules run for one stage key, in order."""
    from types import SimpleNamespace

    rec = BY_KEY[stage][key]
    if stage == "calibration":
        cuts = [("calibrate_chunk", {"chunk": str(c)}) for c in range(rec["config"]["calibration"]["chunks"])]
        rules = [*cuts, ("gather_calibration", {})]
    elif stage == "montecarlo":
        mc = rec["config"]["montecarlo"]
        rules = [("montecarlo_chunk", {"sp": str(sp), "chunk": str(c)}) for sp in range(len(mc["setpoints_deg"]))
                 for c in range(-(-mc["trials"] // mc["chunk_size"]))] + [("montecarlo_gather", {})]
    else:
        rules = [({"rbf": "fit_rbf"}.get(stage, stage), {})]
    jobs = []
    for rule, extra in rules:
        wc = {"key": key, **extra}
        spec = JOBS[rule]
        jobs.append({"rule": rule, "script": f"workflow/scripts/{spec['script']}.py",
                     "input": job_input(rule)(SimpleNamespace(**wc)),
                     "output": {n: p.format(**wc) for n, p in spec["output"].items()},
                     "params": {"record": rec}, "wildcards": wc, "log": spec["log"].format(**wc)})
    return jobs

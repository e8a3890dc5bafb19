# Helpers of the reading-space rules (workflow/rules/readings.smk): the batches, the search plan and the inputs.
# The reading space (docs/reading_space.md): the design's readings are variants in BY_KEY (common.smk), so
# their stages have the ordinary keys; their workspace, calibration and network run as the ordinary keyed
# jobs, their other new keys in batches (readings_batch). Here: the batches, the search for the best-fitting
# reading (a checkpoint per step of the search, pdnstudy.readings.search_frontier) and the inputs of the
# tables and figures of every reading's audit.
SEARCH_STEP = f"results/readings/{READINGS_KEY}/search/step{{n}}.json"
# The search can take at most this many batches (coordinate: one per axis and round; steepest: one per round).
MAX_SEARCH_STEPS = config["readings"]["search_max_rounds"] * (len(SPACE["axes"]) + 1) + 1


# The batches (pdnstudy.batch): the small stages of many readings run in one job each. The workspace,
# calibration and network stay ordinary jobs (few, long, and their chunks use both cores).
BATCHED_STAGES = ("regulation", "montecarlo", "disturbance", "tracking", "statistics", "audit")
BATCH_MARKER = "results/readings/batches/{batch}.json"
BATCHES = {}  # batch id -> {"id", "readings", "keys", "needs"}
OWNER = {}  # (stage, key) -> the batch that runs it


def ordinary_pairs():
    """The (stage, key) pairs the ordinary rules run: every stage of the default and the variants, and the
    readings' stages that are not batched."""
    pairs = {(s, rec["key"]) for recs in RECORDS.values() for s, rec in recs.items()}
    return pairs | {(s, rec["key"]) for recs in READING_RECORDS.values() for s, rec in recs.items()
                    if s not in BATCHED_STAGES}


def add_batches(rows, prefix=""):
    for b in plan_batches(rows, READING_RECORDS, ordinary_pairs(), config["readings"]["batch_size"], OWNER, prefix):
        BATCHES[b["id"]] = b
        OWNER.update(ownership([b]))


add_batches(READING_ROWS)


def read_plan(path):
    """A search step's plan; the readings it runs become variants (their records join BY_KEY) in batches
    of their own (named after the step)."""
    plan = json.loads(Path(path).read_text())
    new = [r for r in plan["to_run"] if r["reading_id"] not in READING_RECORDS]
    READING_RECORDS.update(reading_records(config, SPACE, new))
    for r in new:
        add_records(READING_RECORDS[r["reading_id"]])
    add_batches(new, prefix=f"s{plan['step']}-")
    return plan


# A job run in its own Snakemake process (cluster profile) parses this file again: the readings of the
# plans already written must be known then too.
for _n in range(MAX_SEARCH_STEPS if READINGS_ON else 0):
    if not Path(SEARCH_STEP.format(n=_n)).exists():
        break
    read_plan(SEARCH_STEP.format(n=_n))


def batch_inputs(wildcards):
    """What a batch reads: the files of ordinary stages its jobs read, the markers of the earlier batches
    whose stages they read, and the code of every script it runs."""
    batch = BATCHES[wildcards.batch]
    mine = {tuple(p) for p in batch["keys"]}
    files, needs = set(), set(batch["needs"])
    for stage, key in batch["keys"]:
        for job in stage_jobs(stage, key):
            for value in job["input"].values():
                for f in value if isinstance(value, list) else [value]:
                    parts = Path(f).parts
                    pair = tuple(parts[1:3]) if len(parts) > 3 and parts[0] == "results" else None
                    if pair in mine:
                        continue
                    if pair in OWNER:
                        needs.add(OWNER[pair])
                    else:
                        files.add(f)
    return {"files": sorted(files), "batches": [BATCH_MARKER.format(batch=b) for b in sorted(needs)]}


def batch_stages(wildcards):
    return [{"stage": s, "key": k, "jobs": stage_jobs(s, k)} for s, k in BATCHES[wildcards.batch]["keys"]]


def reading_audit(rid):
    return stage_path("audit", READING_RECORDS[rid]["audit"]["key"], "audit")


def audit_source(rid):
    """The file a reading's audit comes from for Snakemake: the audit itself, or the marker of its batch."""
    pair = ("audit", READING_RECORDS[rid]["audit"]["key"])
    return BATCH_MARKER.format(batch=OWNER[pair]) if pair in OWNER else reading_audit(rid)


def searched_rows(upto):
    """The rows the search ran in its steps before ``upto`` (each step waits for the one before it)."""
    rows = []
    for n in range(upto):
        rows += read_plan(checkpoints.readings_search_step.get(n=n).output.plan)["to_run"]
    return rows


def row_audits(rows):
    """The audits of the readings ``rows`` as inputs (the script reads them from the rows' audit keys)."""
    return {"audits": sorted({audit_source(r["reading_id"]) for r in rows})}


# The config a search step checks its candidates against (without the variants: a reading's own validity),
# registered at parse time like every snapshot (a job in its own process parses the workflow again).
SEARCH_CONFIG = snapshot(*(k for k in config if k != "sensitivity"))


def search_step_inputs(wildcards):
    return {**row_audits(READING_ROWS + searched_rows(int(wildcards.n))), "space": READING_SPACE_FILE,
            "cfg": SEARCH_CONFIG, "lib": lib("readings_search")}


def final_search_step():
    """The last step of the search: the first plan that says it is done."""
    for n in range(MAX_SEARCH_STEPS):
        path = checkpoints.readings_search_step.get(n=n).output.plan
        if read_plan(path)["done"]:
            return n
    raise ValueError(f"the search for the best-fitting reading did not end within {MAX_SEARCH_STEPS} steps")


def readings_inputs(wildcards):
    n = final_search_step()
    rows = READING_ROWS + searched_rows(n + 1)
    return {**row_audits(rows), "plan": SEARCH_STEP.format(n=n), "space": READING_SPACE_FILE,
            "style": "workflow/report/pdnstudy.mplstyle",
            # pdnstudy.plots.output pulls in the package, whose figure families these figures do not use
            "lib": [f for f in lib("readings") if f not in FAMILY_FILES]}


def row_params(rows):
    return [{"reading_id": r["reading_id"], "role": r["role"], "reading": r["reading"],
             "audit_key": READING_RECORDS[r["reading_id"]]["audit"]["key"]} for r in rows]

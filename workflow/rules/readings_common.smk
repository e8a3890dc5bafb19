# Helpers of the reading-space rules (workflow/rules/readings.smk): the search plan and the inputs.
# The reading space (docs/reading_space.md): the design's readings are variants in BY_KEY (common.smk), so
# their stages have the ordinary keys and run as the ordinary keyed jobs of the ordinary rules. Here: the
# search for the best-fitting reading (a checkpoint per step of the search, pdnstudy.readings.search_frontier)
# and the inputs of the tables and figures of every reading's audit.
SEARCH_STEP = f"results/readings/{READINGS_KEY}/search/step{{n}}.json"
SAMPLE_PLAN = f"results/readings/{READINGS_KEY}/sample.json"
# The search can take at most this many steps (coordinate: one per axis and round; steepest: one per round).
MAX_SEARCH_STEPS = config["readings"]["search_max_rounds"] * (len(SPACE["axes"]) + 1) + 1


def read_plan(path):
    """A search step's plan; the readings it runs become variants (their records join BY_KEY)."""
    plan = json.loads(Path(path).read_text())
    new = [r for r in plan["to_run"] if r["reading_id"] not in READING_RECORDS]
    READING_RECORDS.update(reading_records(config, SPACE, new))
    for r in new:
        add_records(READING_RECORDS[r["reading_id"]])
    return plan


# A job run in its own Snakemake process (cluster profile) parses this file again: the readings of the
# plans already written must be known then too.
if READINGS_ON and Path(SAMPLE_PLAN).exists():
    read_plan(SAMPLE_PLAN)
for _n in range(MAX_SEARCH_STEPS if READINGS_ON else 0):
    if not Path(SEARCH_STEP.format(n=_n)).exists():
        break
    read_plan(SEARCH_STEP.format(n=_n))


def reading_audit(rid):
    return stage_path("audit", READING_RECORDS[rid]["audit"]["key"], "audit")


def sampled_rows():
    """The design's balanced sample (its second stage: drawn once the first stage's readings are audited)."""
    return read_plan(checkpoints.readings_sample.get().output.plan)["to_run"]


def design_rows_all():
    """Every reading of the design: the first stage (known at parse time) and the sample."""
    return READING_ROWS + sampled_rows()


def searched_rows(upto):
    """The rows the search ran in its steps before ``upto`` (each step waits for the one before it)."""
    rows = []
    for n in range(upto):
        rows += read_plan(checkpoints.readings_search_step.get(n=n).output.plan)["to_run"]
    return rows


def row_audits(rows):
    """The audits of the readings ``rows`` as inputs (the script reads them from the rows' audit keys)."""
    return {"audits": sorted({reading_audit(r["reading_id"]) for r in rows})}


# The config a search step checks its candidates against (without the variants: a reading's own validity),
# registered at parse time like every snapshot (a job in its own process parses the workflow again).
SEARCH_CONFIG = snapshot(*(k for k in config if k != "sensitivity"))


def sample_inputs(wildcards):
    return {**row_audits(READING_ROWS), "space": READING_SPACE_FILE, "cfg": SEARCH_CONFIG,
            "lib": lib("readings_sample")}


def search_step_inputs(wildcards):
    n = int(wildcards.n)
    design = design_rows_all()  # the sample's checkpoint first: the params read it too
    # the plans of the steps before it: read through the checkpoint, and inputs too, so that every step's
    # plan is a file of the DAG (`--summary`, `--forcerun readings_search_step` see them all)
    return {**row_audits(design + searched_rows(n)), "sample": SAMPLE_PLAN,
            "plans": [SEARCH_STEP.format(n=k) for k in range(n)],
            "space": READING_SPACE_FILE, "cfg": SEARCH_CONFIG, "lib": lib("readings_search")}


def final_search_step():
    """The last step of the search: the first plan that says it is done."""
    for n in range(MAX_SEARCH_STEPS):
        path = checkpoints.readings_search_step.get(n=n).output.plan
        if read_plan(path)["done"]:
            return n
    raise ValueError(f"the search for the best-fitting reading did not end within {MAX_SEARCH_STEPS} steps")


def readings_inputs(wildcards):
    design = design_rows_all()  # the sample's checkpoint first: the params below read it too
    n = final_search_step()
    rows = design + searched_rows(n + 1)
    return {**row_audits(rows), "plan": SEARCH_STEP.format(n=n), "sample": SAMPLE_PLAN, "space": READING_SPACE_FILE,
            "style": "workflow/report/pdnstudy.mplstyle",
            "lib": lib("readings")}


def row_params(rows):
    return [{"reading_id": r["reading_id"], "role": r["role"], "reading": r["reading"],
             "overrides": r.get("overrides", {}), "audit_key": READING_RECORDS[r["reading_id"]]["audit"]["key"]}
            for r in rows]

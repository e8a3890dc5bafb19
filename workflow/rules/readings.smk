# The reading space: the best-fit search checkpoint, the tables and figures (helpers: readings_common.smk).
localrules:
    readings_sample,  # light (reads the audits, writes a plan): as the search steps
    readings_search_step,  # light (reads the audits, writes a plan); on a cluster each step would wait in the queue


checkpoint readings_sample:
    """The design's second stage: the balanced sample, without the values the first stage's audits refute."""
    input:
        unpack(sample_inputs),
    output:
        plan=SAMPLE_PLAN,
    params:
        rows=lambda w: row_params(READING_ROWS),
        settings=config["readings"],
    conda:
        "../envs/pdnstudy.yaml"
    log:
        f"logs/readings_sample/{READINGS_KEY}.log",
    script:
        "../scripts/readings_sample.py"


checkpoint readings_search_step:
    """One step of the search for the best-fitting reading: the readings it needs next, or its result."""
    input:
        unpack(search_step_inputs),
    output:
        plan=SEARCH_STEP,
    params:
        rows=lambda w: row_params(design_rows_all() + searched_rows(int(w.n))),
        settings=config["readings"],
    wildcard_constraints:
        n=r"\d+",
    conda:
        "../envs/pdnstudy.yaml"
    log:
        f"logs/readings_search/{READINGS_KEY}/step{{n}}.log",
    script:
        "../scripts/readings_search.py"


import shutil

from pdnstudy.plots.figures import READING_FIGURE_NAMES as READING_FIGURES
from pdnstudy.readings.tables import PUBLISHED_TABLES as READING_TABLES


READINGS_OUT = f"results/readings/{READINGS_KEY}"
READING_FILES = {**{t: f"tables/{t}.csv" for t in READING_TABLES}, **{f: f"figures/{f}.png" for f in READING_FIGURES},
                 **{f"{f}_pdf": f"figures/{f}.pdf" for f in READING_FIGURES}}


rule readings_tables:
    """The reading space's tables and figures from every reading's audit (the design and the search), under
    the reading space's key: a new design or setting is a missing output, so the search is asked again."""
    input:
        unpack(readings_inputs),
    output:
        **{name: f"{READINGS_OUT}/{path}" for name, path in READING_FILES.items()},
    params:
        rows=lambda w: row_params(design_rows_all() + searched_rows(final_search_step() + 1)),
        settings=config["readings"],
    conda:
        "../envs/pdnstudy.yaml"
    log:
        f"logs/readings/{READINGS_KEY}.log",
    script:
        "../scripts/readings.py"


localrules:
    readings,


rule readings:
    """The reading space's tables and figures in the reports folder (copies of the keyed ones)."""
    input:
        **{name: f"{READINGS_OUT}/{path}" for name, path in READING_FILES.items()},
    output:
        **{name: f"{REPORTS}/{path}" for name, path in READING_FILES.items()},
    log:
        "logs/readings.log",
    run:
        for name in READING_FILES:
            shutil.copyfile(input[name], output[name])


rule default:
    """The paper's default reading alone, as without the reading space (its tables, figures and report)."""
    input:
        f"{REPORTS}/claims_audit.md",
        f"{REPORTS}/tables/sensitivity.csv",
        expand(f"{REPORTS}/figures/{{f}}.png", f=FIGURE_NAMES),

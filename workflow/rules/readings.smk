# The reading space: its tables and figures (helpers: readings_common.smk).
import shutil

from pdnstudy.plots.figures import READING_FIGURE_NAMES as READING_FIGURES
from pdnstudy.readings.tables import PUBLISHED_TABLES as READING_TABLES
from pdnstudy.report.table_rows import TABLE_ROWS


READINGS_OUT = f"results/readings/{READINGS_KEY}"
READING_FILES = {**{t: f"tables/{t}.csv" for t in READING_TABLES}, **{f: f"figures/{f}.png" for f in READING_FIGURES},
                 **{f"{f}_pdf": f"figures/{f}.pdf" for f in READING_FIGURES}}


rule readings_tables:
    """The reading space's tables, posterior and figures from every reading's audit, under the reading space's
    key: a new design or setting is a missing output."""
    input:
        unpack(readings_inputs),
    output:
        **{name: f"{READINGS_OUT}/{path}" for name, path in READING_FILES.items()},
    params:
        rows=row_params(READING_ROWS),
        settings=config["readings"],
    conda:
        "../envs/pdnstudy.yaml"
    log:
        f"logs/readings_tables/{READINGS_KEY}.log",
    script:
        "../scripts/readings.py"


localrules:
    readings,


rule readings:
    """The reading space's tables and figures in the reports folder (copies of the keyed ones)."""
    input:
        **{name: f"{READINGS_OUT}/{path}" for name, path in READING_FILES.items()},
    output:
        # in the HTML report's "Reading space" category: each table labelled with what a row is, each figure captioned
        **{name: report(f"{REPORTS}/{path}", category="Reading space", caption="../report/table.rst",
                        labels={"table": name, "a row": TABLE_ROWS.get(name, "see docs/reading_space.md")})
           for name, path in READING_FILES.items() if name in READING_TABLES},
        **{name: report(f"{REPORTS}/{path}", category="Reading space", caption=f"../report/{name}.rst",
                        labels={"reading-space figure": name})
           for name, path in READING_FILES.items() if name in READING_FIGURES},
        **{name: f"{REPORTS}/{path}" for name, path in READING_FILES.items() if name.endswith("_pdf")},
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

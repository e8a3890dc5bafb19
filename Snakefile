# PDN reproduction study: `snakemake --cores 2` regenerates reports/ from the config and the code.
# The stages, their keys and the data between them: docs/architecture.md.
import os
import subprocess
import sys
from pathlib import Path

from snakemake.utils import min_version

min_version("9.0")

ROOT = Path(workflow.basedir)
SRC = str(ROOT / "src")
sys.path.insert(0, SRC)
# Jobs (scripts, cluster jobs) import this checkout's library even if another pdnstudy is installed.
os.environ.update(PYTHONPATH=os.pathsep.join(p for p in (SRC, os.environ.get("PYTHONPATH")) if p))

from pdnstudy.checks import check_config  # noqa: E402
from pdnstudy.config import ConfigError  # noqa: E402


configfile: "config/config.yaml"


try:  # the whole check, every variant included, before any job (one message, no traceback)
    check_config(config)
except ConfigError as _exc:
    sys.exit(f"pdnstudy: {_exc}")

_locks = Path(".snakemake/locks")
if workflow.is_main_process and _locks.is_dir() and any(_locks.iterdir()):
    print("pdnstudy: this folder is locked by another Snakemake run. If none is running (an earlier run was "
          "killed), run `snakemake --unlock` once, then your command again.", file=sys.stderr)


include: "workflow/rules/common.smk"
include: "workflow/rules/config.smk"
# one file per keyed stage of the registry (pdnstudy_workflow.registry.STAGES), named after it
for _stage in STAGES:
    include: f"workflow/rules/{_stage}.smk"
include: "workflow/rules/audit_draws.smk"
include: "workflow/rules/sensitivity.smk"
include: "workflow/rules/readings_common.smk"
include: "workflow/rules/readings.smk"
include: "workflow/rules/report.smk"


report: "workflow/report/workflow.rst"


onstart:
    # The exact code version goes to Snakemake's own log (.snakemake/log/), not to the committed report.
    _git = lambda *a: subprocess.run(["git", *a], cwd=ROOT, capture_output=True, text=True).stdout.strip()
    _dirty = " (with uncommitted changes)" if _git("status", "--porcelain", "--untracked-files=no") else ""
    logger.info(f"pdnstudy: code commit {_git('rev-parse', 'HEAD') or 'unknown'}{_dirty}; "
                f"config hash {CONFIG_HASH}; variant -> stage keys in {write_variant_table()}")
    logger.info(plan_line())


rule all:
    """Everything under the reports folder: tables, figures, the claims audit and the report."""
    input:
        f"{REPORTS}/README.md",
        f"{REPORTS}/claims_audit.md",
        [f"{REPORTS}/tables/{t}.csv" for t in READING_TABLES] if READINGS_ON else [],
    default_target: True

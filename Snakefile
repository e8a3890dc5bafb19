# PDN reproduction study: `snakemake --cores 2` regenerates reports/ from the config and the code.
import os
import sys
from pathlib import Path

import yaml
from snakemake.utils import min_version, validate

min_version("9.0")

SRC = str(Path(workflow.basedir) / "src")
sys.path.insert(0, SRC)
# Jobs (scripts, cluster jobs) import this checkout's library even if another pdnstudy is installed.
os.environ.update(PYTHONPATH=os.pathsep.join(p for p in (SRC, os.environ.get("PYTHONPATH")) if p))

from pdnstudy.config import ConfigError, check_config  # noqa: E402


configfile: "config/config.yaml"


with open(Path(workflow.basedir) / "workflow/schemas/config.schema.yaml") as _fh:
    try:
        check_config(config, yaml.safe_load(_fh))
    except ConfigError as _exc:
        sys.exit(f"pdnstudy: {_exc}")
validate(config, "workflow/schemas/config.schema.yaml")


include: "workflow/rules/common.smk"
include: "workflow/rules/workspace.smk"
include: "workflow/rules/calibration.smk"
include: "workflow/rules/rbf.smk"
include: "workflow/rules/experiments.smk"
include: "workflow/rules/statistics.smk"
include: "workflow/rules/audit.smk"
include: "workflow/rules/report.smk"


report: "workflow/report/workflow.rst"


rule all:
    """Everything under reports/: tables, figures, the claims audit and the report."""
    input:
        "reports/README.md",
        "reports/claims_audit.md",
    default_target: True

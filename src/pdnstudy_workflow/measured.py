"""What ``benchmarks/measured.json`` says this machine measured (``benchmarks/bench_study.py --record``), read
safely for the run's opening line (``workflow/rules/common.smk``: ``plan_line``).

A measurement holds for a config by its *study hash*: the config's hash without ``reports_dir`` (where the reports
go changes no job) and without ``readings.run`` (the full study and the default alone are both measured, as
``full_s`` and ``default_s``), so ``config/default_only.yaml`` finds the default's time.
"""

from __future__ import annotations

import copy
import json
from pathlib import Path

from pdnstudy.config import config_hash


def study_hash(cfg: dict) -> str:
    """The hash of ``cfg`` a measurement is recorded for (no ``reports_dir``, no ``readings.run``)."""
    rest = copy.deepcopy(cfg)
    rest.pop("reports_dir", None)
    rest.get("readings", {}).pop("run", None)
    return config_hash(rest)


def measured_seconds(path, cfg: dict, readings_on: bool) -> tuple[float, dict] | None:
    """(seconds from nothing, the whole record) for ``cfg`` (the full study or the default alone), or None when the
    file is missing, unreadable, malformed or measured for another config."""
    try:
        m = json.loads(Path(path).read_text())
        took = m["full_s" if readings_on else "default_s"]
        if m["study_hash"] != study_hash(cfg) or not isinstance(took, (int, float)) or took <= 0:
            return None
        int(m["cores"]), str(m["date"])
    except (OSError, ValueError, KeyError, TypeError):
        return None
    return float(took), m

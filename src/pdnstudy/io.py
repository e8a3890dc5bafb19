"""Small I/O helpers for the workflow scripts: atomic writes, stable CSVs, logging.

Every writer goes through a temporary file in the target's folder and
``os.replace``, so a failed job never leaves a half-written output behind.
CSV floats use one fixed format so the same numbers give the same bytes.
"""

from __future__ import annotations

import contextlib
import json
import logging
import os
import sys
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd

FLOAT_FORMAT = "%.10g"
_UMASK = os.umask(0)
os.umask(_UMASK)


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary path beside ``path``; move it into place only on success."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        yield Path(tmp)
        os.chmod(tmp, 0o666 & ~_UMASK)  # mkstemp makes 0600; give the usual permissions
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def write_csv(df: pd.DataFrame, path) -> None:
    with atomic_path(path) as tmp:
        df.to_csv(tmp, index=False, float_format=FLOAT_FORMAT, lineterminator="\n")


def read_csv(path) -> pd.DataFrame:
    return pd.read_csv(path)


def _jsonable(x):
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, (np.floating, np.integer, np.bool_)):
        return x.item()
    raise TypeError(f"not JSON serializable: {type(x)}")


def write_json(obj, path) -> None:
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(obj, indent=2, sort_keys=True, default=_jsonable) + "\n")


def write_npz(path, **arrays) -> None:
    with atomic_path(path) as tmp, open(tmp, "wb") as fh:
        np.savez_compressed(fh, **arrays)


def write_text(text: str, path) -> None:
    with atomic_path(path) as tmp:
        tmp.write_text(text)


def markdown_table(df: pd.DataFrame, floatfmt: str = "{:.4g}") -> str:
    """A GitHub-flavoured Markdown table (no extra dependency)."""
    def cell(v):
        if isinstance(v, (float, np.floating)):
            return "" if np.isnan(v) else floatfmt.format(v)
        return str(v).replace("|", "\\|")
    head = "| " + " | ".join(map(str, df.columns)) + " |"
    sep = "| " + " | ".join("---" for _ in df.columns) + " |"
    rows = ["| " + " | ".join(cell(v) for v in row) + " |" for row in df.itertuples(index=False)]
    return "\n".join([head, sep, *rows]) + "\n"


def job_label(log_path) -> str:
    """The job a rule log belongs to, from its path: ``logs/montecarlo_chunk/<key>/sp0_chunk1.log`` ->
    ``montecarlo_chunk <key> sp0_chunk1``."""
    parts = list(Path(log_path).with_suffix("").parts)
    if "logs" in parts:
        parts = parts[parts.index("logs") + 1:]
    return " ".join(parts)


def script_logger(log_path) -> logging.Logger:
    """The logger of a bare stage script, one that does not run through
    ``pdnstudy.stages.job.run_script`` (the calibration's ``calibrate_chunk.py`` and
    ``gather_calibration.py``): its rule log, and for an uncaught exception the traceback there and
    one line on stderr (``stages.job.failure_line``). It lives as long as the script's process, whose
    only job it is; every other job logs through ``stages.job.job_log``, which touches nothing global.
    """
    from .stages.job import failure_line

    label = job_label(log_path)
    logger = logging.Logger(f"pdnstudy.script [{label}]", logging.INFO)
    to_file = logging.FileHandler(log_path, mode="w")
    to_file.setFormatter(logging.Formatter(f"%(asctime)s %(levelname)s [{label}] %(message)s"))
    logger.addHandler(to_file)

    def log_uncaught(exc_type, exc, tb):
        logger.error("job failed", exc_info=(exc_type, exc, tb))
        to_file.close()
        print(failure_line(label, exc, log_path), file=sys.stderr)

    sys.excepthook = log_uncaught  # this process runs this one script only
    return logger

"""Many stage jobs in one process: the reading space's batches (``docs/reading_space.md``).

A reading adds a handful of small stage jobs (its Monte Carlo, statistics, audit, …). Run as
Snakemake jobs, each would pay a fresh interpreter and its imports, which cost more than the work.
A batch runs the jobs of many readings' stage keys one after the other in one process, through the
very scripts the rules run (``workflow/scripts/``), each with the inputs, outputs, params and log the
rule would give it (the job specs of ``workflow/rules/common.smk``). So a stage key computed in a
batch is byte-for-byte what its rule writes, under the same ``results/<stage>/<key>/`` with the same
manifest; every input is checked against its manifest by the script as usual.

Pure planning (``plan_batches``) and a small runner (``run_jobs``); the rule is ``readings_batch``.
"""

from __future__ import annotations

import json
import os
import runpy
import sys
import time
import traceback
from collections.abc import Mapping, Sequence
from pathlib import Path

from .config import config_hash
from .io import QUIET_CONSOLE_ENV
from .keys import STAGES
from .layout import MANIFEST
from .verify import sha256_of

STAGE_ORDER = list(STAGES)  # a stage comes after the stages it reads


class BatchJobError(RuntimeError):
    """A job of a batch failed (a one-line message naming the job and its log)."""

    one_line = True


def plan_batches(rows: Sequence[Mapping], records: Mapping[str, Mapping[str, Mapping]], base: set,
                 size: int, owned: Mapping[tuple, str] | None = None, prefix: str = "") -> list[dict]:
    """Group the stage keys that ``rows``' readings need into batches of ``size`` readings.

    ``records``: ``{reading_id: {stage: record}}`` (``pdnstudy.keys.stage_records``); ``base``: the
    ``(stage, key)`` pairs the ordinary rules produce (the default's and the variants', and the
    stages that are not batched); ``owned``:
    pairs already assigned to earlier batches (``{(stage, key): batch_id}``). Each pair is assigned to
    exactly one batch, the first whose readings need it, so a stage shared by readings runs once.

    Returns a list of ``{"id", "readings", "keys", "needs"}``: the batch id (``prefix`` + a hash of its
    keys), its reading ids, its ``[stage, key]`` pairs in stage order (a stage after its inputs) and
    the ids of the earlier batches whose keys it reads.
    """
    if size < 1:
        raise ValueError(f"batch size must be >= 1, got {size}")
    owned = dict(owned or {})
    by_pair = {(s, rec["key"]): rec for recs in records.values() for s, rec in recs.items()}
    batches = []
    for i in range(0, len(rows), size):
        group = [r["reading_id"] for r in rows[i:i + size]]
        keys: list[tuple[str, str]] = []
        for rid in group:
            for stage, rec in records[rid].items():
                pair = (stage, rec["key"])
                if pair not in base and pair not in owned and pair not in keys:
                    keys.append(pair)
        if not keys:
            continue
        keys.sort(key=lambda p: STAGE_ORDER.index(p[0]))
        bid = prefix + config_hash([list(p) for p in keys])
        needs = sorted({owned[(s, k)] for pair in keys for s, k in by_pair[pair]["inputs"].items()
                        if (s, k) in owned})
        for pair in keys:
            owned[pair] = bid
        batches.append({"id": bid, "readings": group, "keys": [list(p) for p in keys], "needs": needs})
    return batches


def ownership(batches: Sequence[Mapping]) -> dict[tuple, str]:
    """``{(stage, key): batch_id}`` of planned batches."""
    return {tuple(p): b["id"] for b in batches for p in b["keys"]}


class Files(dict):
    """A rule's named files as a script sees them (``snakemake.input.name``, ``.items()``, ``[0]``)."""

    def __getattr__(self, name):
        try:
            return self[name]
        except KeyError:
            raise AttributeError(name) from None

    def __getitem__(self, item):
        if isinstance(item, int):
            flat = [x for v in self.values() for x in (v if isinstance(v, list) else [v])]
            return flat[item]
        return super().__getitem__(item)


class JobContext:
    """The ``snakemake`` object a script reads: input, output, params, wildcards, log and rule name.

    ``rule`` is the rule the job runs in, which the stage's manifest records as its writer (what to
    ``--forcerun`` when one of its files is damaged): the batch's, not the stage's own rule.
    """

    def __init__(self, job: Mapping, rule: str):
        self.rule = rule
        self.input = Files(job["input"])
        self.output = Files(job["output"])
        self.params = Files(job["params"])
        self.wildcards = Files(job["wildcards"])
        self.log = Files({"log": job["log"]})


def stage_complete(folder, inputs: Sequence[str]) -> bool:
    """Whether a stage folder already holds a whole result newer than every input of its jobs: its
    manifest lists files that exist with the sizes and sha256 it gives, and it is newer than every
    input (Snakemake's modification-time trigger)."""
    manifest = Path(folder) / MANIFEST
    if not manifest.is_file():
        return False
    try:
        files = json.loads(manifest.read_text())["files"]
        for name, entry in files.items():
            p = Path(folder) / name
            if not p.is_file() or p.stat().st_size != entry["bytes"] or sha256_of(p) != entry["sha256"]:
                return False
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return False
    newest = max((Path(f).stat().st_mtime for f in inputs if Path(f).exists()), default=0.0)
    return manifest.stat().st_mtime >= newest


def run_jobs(stages: Sequence[Mapping], log, root: str | os.PathLike = ".", rule: str = "readings_batch") -> dict:
    """Run each stage's jobs (``{"stage", "key", "jobs": [job, ...]}``) in order, in this process.

    A job is ``{"rule", "script", "input", "output", "params", "wildcards", "log"}`` with concrete
    paths; ``rule`` is the rule the batch runs in (its manifests' writer). A stage already complete
    (``stage_complete``) is skipped. A failing job leaves none of its outputs behind and raises
    ``BatchJobError`` naming it and its log. Returns ``{"ran": [...], "reused": [...]}`` of
    ``"stage key"`` labels.
    """
    os.environ[QUIET_CONSOLE_ENV] = "1"  # a job's progress lines go to its log only
    done = {"ran": [], "reused": []}
    for n, st in enumerate(stages, 1):
        label = f"{st['stage']} {st['key']}"
        folder = Path(root, "results", st["stage"], st["key"])
        inputs = sorted({f for job in st["jobs"] for v in job["input"].values()
                         for f in (v if isinstance(v, list) else [v])})
        if stage_complete(folder, inputs):
            done["reused"].append(label)
            log.info("%d/%d %s: complete, reused", n, len(stages), label)
            continue
        t0 = time.perf_counter()
        for job in st["jobs"]:
            _run_job(job, root, rule)
        done["ran"].append(label)
        log.info("%d/%d %s: %d job(s) in %.2f s", n, len(stages), label, len(st["jobs"]),
                 time.perf_counter() - t0)
    return done


def _outputs(job) -> list[Path]:
    return [Path(p) for p in job["output"].values()]


def _run_job(job: Mapping, root, rule: str) -> None:
    for p in [*_outputs(job), Path(job["log"])]:
        p.parent.mkdir(parents=True, exist_ok=True)
    for p in _outputs(job):
        p.unlink(missing_ok=True)  # as Snakemake does before a job: no stale file can pass for its output
    hook = sys.excepthook  # a script's logger sets its own; the batch keeps the batch's
    try:
        runpy.run_path(str(Path(root, job["script"])), init_globals={"snakemake": JobContext(job, rule)},
                       run_name="__main__")
        missing = [str(p) for p in _outputs(job) if not p.is_file()]
        if missing:
            raise RuntimeError(f"the job did not write {missing}")
    except BaseException as exc:
        for p in _outputs(job):
            p.unlink(missing_ok=True)
        with open(job["log"], "a") as fh:
            fh.write(traceback.format_exc())
        if isinstance(exc, KeyboardInterrupt):
            raise
        wc = " ".join(f"{k}={v}" for k, v in job["wildcards"].items())
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise BatchJobError(f"job {job['rule']} ({wc}) failed: {first} (traceback in {job['log']})") from exc
    finally:
        sys.excepthook = hook

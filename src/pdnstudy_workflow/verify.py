"""What a stage reads is whole and is what it expects, or the run stops with one line.

Each stage's last job writes ``manifest.json`` beside its files: the stage, its key,
the config entries and input keys the key covers (``pdnstudy_workflow.keys``), the rule
that wrote it, and for every file its size, sha256 and counts (rows and columns of
a CSV, array shapes of an npz, top-level keys of a JSON). A stage that reads
another's files first checks them against that manifest (``check_inputs``): the
manifest must carry the key the reader expects and each file must be the one the
manifest describes. Any mismatch raises ``StageInputError``, whose message is one
line: the file, what was expected, what was found, and how to recover.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np
import pandas as pd

from pdnstudy.io import write_json
from pdnstudy_workflow.layout import MANIFEST


class StageInputError(Exception):
    """An input of a stage is damaged or not the one expected (a one-line message)."""

    one_line = True


def recovery(path, rule: str | None) -> str:
    how = f"delete {path} or rerun with `--forcerun {rule}`" if rule else f"delete {path} and rerun"
    return f"to recover: {how}"


def fail(path, expected: str, found: str, rule: str | None) -> StageInputError:
    return StageInputError(f"{path}: expected {expected}, found {found}; {recovery(path, rule)}")


def sha256_of(path) -> str:
    """The hex SHA-256 of a file's bytes."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def describe(path) -> dict:
    """Size, sha256 and counts of a file (raises on an unreadable CSV/npz/JSON)."""
    path = Path(path)
    out = {"bytes": path.stat().st_size, "sha256": sha256_of(path)}
    if path.suffix == ".csv":
        df = pd.read_csv(path)
        out.update(rows=len(df), columns=list(map(str, df.columns)))
    elif path.suffix == ".npz":
        with np.load(path) as z:
            out["arrays"] = {k: list(z[k].shape) for k in z.files}
    elif path.suffix == ".json":
        obj = json.loads(path.read_text())
        out["keys"] = sorted(obj) if isinstance(obj, dict) else len(obj)
    return out


def _counts_text(d: dict) -> str:
    if "rows" in d:
        return f"{d['rows']} rows x {len(d['columns'])} columns, {d['bytes']} bytes"
    if "arrays" in d:
        return f"{len(d['arrays'])} arrays, {d['bytes']} bytes"
    return f"{d['bytes']} bytes"


def _found_text(path) -> str:
    try:
        d = describe(path)
    except Exception as exc:  # noqa: BLE001 - any parse error is what we report
        kind = Path(path).suffix.lstrip(".").upper() or "file"
        first = str(exc).splitlines()[0] if str(exc) else ""
        return f"an unreadable {kind} ({type(exc).__name__}: {first}), {Path(path).stat().st_size} bytes"
    return f"{_counts_text(d)} with another sha256"


def write_manifest(path, record: dict, rule: str, files: dict, counts: dict | None = None) -> dict:
    """Write a stage's manifest: ``record`` (``pdnstudy_workflow.keys.stage_record`` + key), the rule, and each
    file's description; ``counts``: what the writer checked it wrote (e.g. rows per set-point)."""
    manifest = {**record, "written_by": rule,
                "files": {Path(p).name: describe(p) for p in files.values()}, "counts": counts or {}}
    write_json(manifest, path)
    return manifest


def read_manifest(path, stage: str, key: str, rule: str | None) -> dict:
    """A manifest, checked to be the one of ``stage`` with ``key``."""
    try:
        manifest = json.loads(Path(path).read_text())
    except (OSError, ValueError) as exc:
        raise fail(path, f"the manifest of stage {stage} key {key}", f"an unreadable JSON ({exc})", rule) from None
    got = (manifest.get("stage"), manifest.get("key")) if isinstance(manifest, dict) else (None, None)
    if got != (stage, key):
        raise fail(path, f"the manifest of stage {stage} key {key}", f"stage {got[0]} key {got[1]}", rule)
    return manifest


def check_file(path, manifest: dict, manifest_path) -> None:
    """``path`` is the file ``manifest`` describes (size and sha256), or ``StageInputError``."""
    entry = manifest["files"].get(Path(path).name)
    rule = manifest.get("written_by")
    if entry is None:
        raise fail(path, f"a file listed in {manifest_path}", "a file the manifest does not list", rule)
    p = Path(path)
    if not p.is_file():
        raise fail(path, _counts_text(entry), "no file", rule)
    if p.stat().st_size != entry["bytes"] or sha256_of(p) != entry["sha256"]:
        raise fail(path, f"{_counts_text(entry)} as written by {rule}", _found_text(p), rule)


def check_inputs(inputs, expect: dict[str, str]) -> dict[str, dict]:
    """Check every input file that lies in a stage folder of ``expect`` (``{stage: key}``).

    ``inputs``: the rule's input (a mapping or list of paths, e.g. ``snakemake.input``); the stage
    manifests are found beside the files. Returns ``{stage: manifest}``.
    """
    from pdnstudy_workflow.registry import STAGES

    paths = [str(p) for p in (inputs.values() if hasattr(inputs, "values") else inputs)]
    flat = []
    for p in paths:
        flat.extend(p if isinstance(p, list) else [p])
    manifests = {}
    for stage, key in expect.items():
        folder = Path("results") / stage / key
        manifest_path = folder / MANIFEST
        manifests[stage] = read_manifest(manifest_path, stage, key, STAGES[stage].rule if stage in STAGES else None)
        for p in flat:
            if Path(p).parent == folder and Path(p).name != MANIFEST:
                check_file(p, manifests[stage], manifest_path)
    return manifests


def stage_keys_of(paths) -> dict[str, str]:
    """``{stage: key}`` of the stage folders ``results/<stage>/<key>/`` that ``paths`` lie in (other
    paths are left out): what ``check_inputs`` expects of a rule that reads fixed stage files."""
    from pdnstudy_workflow.registry import STAGES

    paths = paths.values() if hasattr(paths, "values") else paths  # a mapping, or Snakemake's flat input list
    flat = [x for p in paths for x in (p if isinstance(p, list) else [p])]
    parts = [Path(p).parts for p in flat]
    return {q[1]: q[2] for q in parts if len(q) == 4 and q[0] == "results" and q[1] in STAGES}


def require_table(df: pd.DataFrame, path, rule: str | None, *, rows: int | None = None, columns=(),
                  no_nan=(), dtypes: dict | None = None) -> pd.DataFrame:
    """Structural checks of a table just read (chunks, which have no manifest of their own)."""
    missing = [c for c in columns if c not in df.columns]
    if missing:
        raise fail(path, f"columns {list(columns)}", f"no column(s) {missing}", rule)
    if rows is not None and len(df) != rows:
        raise fail(path, f"{rows} rows", f"{len(df)} rows", rule)
    for col, kind in (dtypes or {}).items():
        if df[col].dtype.kind not in kind:
            raise fail(path, f"column {col} of dtype kind {kind!r}", f"dtype {df[col].dtype}", rule)
    nan = [c for c in no_nan if df[c].isna().any()]
    if nan:
        raise fail(path, f"no missing values in {list(no_nan)}", f"missing values in {nan}", rule)
    return df


def load_npz(path, rule: str | None, keys=()) -> dict:
    """The arrays of an npz, with one-line errors for a damaged file or missing arrays."""
    try:
        with np.load(path) as z:
            data = {k: z[k] for k in z.files}
    except Exception as exc:  # noqa: BLE001
        raise fail(path, "an npz archive", f"an unreadable npz ({type(exc).__name__}: {exc})", rule) from None
    missing = [k for k in keys if k not in data]
    if missing:
        raise fail(path, f"arrays {list(keys)}", f"no array(s) {missing}", rule)
    return data


def start_job(sm, log=None):
    """The start of a stage: its logger, its config entries (the key's record) and its inputs checked
    against their manifests. ``sm``: the job (``pdnstudy_workflow.job.job_namespace``, whose ``logger`` is
    the job's own), or a script job's ``snakemake`` object with its logger ``log``
    (``pdnstudy_workflow.job.run_script``)."""
    log = log if log is not None else sm.logger
    rec = sm.params.record
    check_inputs(sm.input, rec["inputs"])
    log.info("stage %s key %s reads %s; serves variant(s) %s", rec["stage"], rec["key"],
             ", ".join(f"{s} {k}" for s, k in rec["inputs"].items()) or "the config only",
             ", ".join(variants_of(rec["stage"], rec["key"])) or "(see logs/variants.tsv)")
    return rec["config"], log


def variants_of(stage: str, key: str, table="logs/variants.tsv") -> list[str]:
    """The variants of the current run whose ``stage`` has ``key`` (from the table the run writes at its
    start; for the log only, never for a result)."""
    try:
        head, *rows = (line.split("\t") for line in Path(table).read_text().splitlines())
    except (OSError, ValueError):
        return []
    if stage not in head:
        return []
    col = head.index(stage)
    return [r[0] for r in rows if len(r) > col and r[col] == key]


def finish_job(sm, counts: dict | None = None) -> dict:
    """The end of a stage's last job: its manifest, describing every other named output."""
    files = {name: path for name, path in sm.output.items() if name != "manifest"}
    return write_manifest(sm.output.manifest, sm.params.record, sm.rule, files, counts)

"""The pipeline's stages and the tables they publish (docs/architecture.md, "A new stage").

Each keyed stage is one module, ``pdnstudy_workflow.stages.<stage>``, whose ``STAGE`` literal is its entry here:
what its key covers (the config entries it reads, as dotted paths, and the stages whose outputs it reads:
``pdnstudy_workflow.keys``), the files it writes under ``results/<stage>/<key>/`` (``pdnstudy_workflow.layout``),
the rule that writes its manifest (what to ``--forcerun`` when one of its files is damaged:
``pdnstudy_workflow.verify``), its chunk files, and the tables it publishes (the report's tables; the audit reads
those it audits). Its rule(s) are ``workflow/rules/<stage>.smk``, which the Snakefile includes for every stage
here. The entries are read from the modules' source (``ast.literal_eval``), not imported: a stage module
imports the science it runs, and the code inputs of every job (``pdnstudy_workflow.deps``, the import graph)
must stay that stage's own. ``tests/workflow/test_registry.py`` checks that every file of every entry is the
output of exactly one rule, the manifest's of the entry's rule.

Order: by ``rank``; a stage comes after the stages it reads (checked here).
"""

from __future__ import annotations

import ast
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType

STAGE_DIR = Path(__file__).resolve().parent / "stages"


@dataclass(frozen=True)
class Table:
    """A table a stage publishes (``reports/tables/<name>.csv``): its ``file`` (a name of the stage's
    ``files``), its ``rank`` in the report's order, and whether the audit reads it."""

    stage: str
    file: str
    rank: int
    audited: bool = True


@dataclass(frozen=True)
class Stage:
    """One keyed stage: ``config`` (dotted config entries its key covers), ``inputs`` (stages it reads),
    ``files`` (name -> file under its folder; chunk files are not listed), ``rule`` (writes the manifest),
    ``chunks`` (the chunk files' pattern under the folder, if the stage has chunk jobs), ``rank`` (its
    place in the order), ``tables`` (name -> :class:`Table`, what it publishes) and ``batch`` (keys per job of
    its batch rules, 0 if it has none)."""

    config: tuple[str, ...]
    inputs: tuple[str, ...]
    files: MappingProxyType
    rule: str
    chunks: str = ""
    rank: int = 0
    tables: MappingProxyType = field(default_factory=lambda: MappingProxyType({}))
    batch: int = 0


def stage_entry(path: Path) -> dict | None:
    """The ``STAGE = {...}`` literal of a stage module's source, or None if it has none (a chunk job's)."""
    for node in ast.parse(path.read_text(), filename=str(path)).body:
        if isinstance(node, ast.Assign) and [getattr(t, "id", None) for t in node.targets] == ["STAGE"]:
            return ast.literal_eval(node.value)
    return None


def _stage(name: str, entry: dict) -> Stage:
    tables = {t: Table(name, spec["file"], spec["rank"], spec.get("audited", True))
              for t, spec in entry.get("tables", {}).items()}
    unknown = [t.file for t in tables.values() if t.file not in entry["files"]]
    if unknown:
        raise ValueError(f"stage {name}: its tables name files it does not write: {unknown}")
    return Stage(tuple(entry["config"]), tuple(entry["inputs"]), MappingProxyType(dict(entry["files"])),
                 entry["rule"], entry.get("chunks", ""), int(entry["rank"]), MappingProxyType(tables),
                 int(entry.get("batch", 0)))


def load_stages(folder: Path = STAGE_DIR) -> dict[str, Stage]:
    """Every stage of ``folder`` (its modules with a ``STAGE`` entry), by rank; a stage reading a stage that
    does not exist or does not come before it is an error."""
    found = {p.stem: e for p in sorted(folder.glob("*.py")) if (e := stage_entry(p)) is not None}
    stages = {n: _stage(n, e) for n, e in sorted(found.items(), key=lambda kv: (kv[1]["rank"], kv[0]))}
    for name, stage in stages.items():
        late = [s for s in stage.inputs if s not in stages or stages[s].rank >= stage.rank]
        if late:
            raise ValueError(f"stage {name} reads {late}, which are not stages ranked before it")
    return stages


STAGES: dict[str, Stage] = load_stages()

# The result tables of one reading, in the report's order: table name -> (stage, file name in the stage's
# entry). The tables rule publishes each (reports/tables/<name>.csv); the audit reads those of AUDITED.
_PUBLISHED = sorted((t for s in STAGES.values() for t in s.tables.items()), key=lambda kv: kv[1].rank)
TABLES: dict[str, tuple[str, str]] = {name: (t.stage, t.file) for name, t in _PUBLISHED}
# The tables the audit reads (pdnstudy.audit.TABLE_COLUMNS names their columns).
AUDITED = tuple(name for name, t in _PUBLISHED if t.audited)
# The statistics stage's tables (one CSV each).
STAT_TABLES = tuple(STAGES["statistics"].files)


def chunk_count(stage: str, config: dict) -> int:
    """Chunk jobs per set-point (Monte Carlo: ``ceil(trials / chunk_size)``) or per sweep (``chunks``) of a
    stage's record config (``keys.stage_record``)."""
    if stage == "montecarlo":
        mc = config["montecarlo"]
        return -(-mc["trials"] // mc["chunk_size"])
    if stage == "calibration_sweep":
        return config["calibration"]["chunks"]
    raise ValueError(f"stage {stage!r} has no chunk jobs")

"""Stage keys, library inputs from the import graph, and the checks of what a stage reads (no Snakemake)."""

from __future__ import annotations

import copy
import json

import numpy as np
import pandas as pd
import pytest

from helpers_pipeline import REPO, load_test_config
from pdnstudy.config import deep_merge
from pdnstudy.io import write_csv, write_npz
from pdnstudy_workflow.deps import module_deps, script_deps
from pdnstudy_workflow.keys import stage_keys, stage_records, variant_records
from pdnstudy_workflow.registry import STAGES
from pdnstudy_workflow.verify import StageInputError, check_inputs, describe, require_table, write_manifest

BEFORE_RBF = {"workspace", "calibration_sweep", "calibration"}


@pytest.fixture(scope="module")
def cfg():
    from pdnstudy.config import load_config

    return load_config(REPO / "config/config.yaml", REPO / ".test/config/config.yaml")


def changed(cfg, override):
    a, b = stage_keys(cfg), stage_keys(deep_merge(cfg, override))
    return {s for s in STAGES if a[s] != b[s]}


# --- keys -----------------------------------------------------------------------------------------

def test_sigma_changes_the_rbf_and_everything_after_it_not_before(cfg):
    assert changed(cfg, {"rbf": {"sigma_deg": [9.0, 13.8]}}) == set(STAGES) - BEFORE_RBF


def test_pdn_rho_changes_the_calibration(cfg):
    assert changed(cfg, {"controllers": {"pdn": {"rho": [0.35, 0.45]}}}) == set(STAGES) - {"workspace"}


def test_pd_gain_does_not_touch_calibration_or_network(cfg):
    assert changed(cfg, {"controllers": {"pd": {"kp": [150.0, 6.3]}}}) == {
        "regulation", "montecarlo", "disturbance", "tracking", "statistics", "audit"}


def test_statistics_choice_changes_only_statistics_and_audit(cfg):
    assert changed(cfg, {"statistics": {"test": "friedman"}}) == {"statistics", "audit"}


def test_keys_do_not_depend_on_where_reports_go_or_on_the_variant_list(cfg):
    assert changed(cfg, {"reports_dir": "elsewhere", "sensitivity": {"run": []}}) == set()


def test_identical_effective_variants_share_keys(cfg):
    cfg = copy.deepcopy(cfg)
    cfg["sensitivity"]["variants"].update(a={"statistics": {"alpha": 0.01}}, b={"statistics": {"alpha": 0.01}},
                                          same={"tracking": {"n_points": cfg["tracking"]["n_points"]}})
    cfg["sensitivity"]["run"] += ["a", "b", "same"]
    recs = variant_records(cfg)
    assert recs["a"]["statistics"]["key"] == recs["b"]["statistics"]["key"] != recs["default"]["statistics"]["key"]
    assert recs["a"]["montecarlo"]["key"] == recs["default"]["montecarlo"]["key"]
    assert {s: r["key"] for s, r in recs["same"].items()} == {s: r["key"] for s, r in recs["default"].items()}


def test_a_record_holds_exactly_the_entries_the_stage_reads(cfg):
    recs, keys = stage_records(cfg), stage_keys(cfg)
    rec = recs["calibration_sweep"]
    assert set(rec["config"]) == {"simulation", "calibration", "plant", "controllers"}
    assert set(rec["config"]["plant"]) == {"coefficients", "gravity_mps2", "tau_max_Nm"}
    assert rec["config"]["controllers"] == {"pdn": {"rho": cfg["controllers"]["pdn"]["rho"]}}
    assert "objective" not in rec["config"]["calibration"]
    assert rec["inputs"] == {"workspace": keys["workspace"]}
    rec = recs["calibration"]
    assert set(rec["config"]) == {"metrics", "calibration"}
    assert set(rec["config"]["calibration"]) == {"objective", "limits"}
    assert rec["inputs"] == {"workspace": keys["workspace"], "calibration_sweep": keys["calibration_sweep"]}


# --- library inputs from the import graph ---------------------------------------------------------

def _names(files):
    return {f.rsplit("/", 1)[-1] for f in files}


def test_statistics_depends_on_analysis_and_stats_transitively_not_on_calibration():
    files = script_deps("src/pdnstudy_workflow/stages/statistics.py", root=REPO)
    deps = _names(files)
    assert {"analysis.py", "tests.py", "bootstrap.py", "__init__.py", "io.py", "verify.py"} <= deps  # via analysis
    assert deps.isdisjoint({"calibration.py", "owl.py"})
    assert not [f for f in files if f.startswith(("src/pdnstudy/audit/", "src/pdnstudy/plots/"))]


def test_calibration_module_reaches_only_the_calibration_script():
    """No other script or stage function imports the calibration (editing it reruns its jobs alone)."""
    code = [*(REPO / "workflow/scripts").glob("*.py"), *(REPO / "src/pdnstudy_workflow/stages").glob("*.py")]
    users = {s.name for s in code if "calibration.py" in _names(script_deps(s.relative_to(REPO), root=REPO))}
    assert users == {"calibration_sweep_chunk.py", "calibration_sweep.py", "calibration.py"}


def test_import_graph_follows_relative_imports_and_packages(tmp_path):
    src = tmp_path / "src"
    pkg = src / "pdnstudy"
    (pkg / "plots").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "a.py").write_text("from .b import f\n")
    (pkg / "b.py").write_text("def f():\n    from . import c\n")
    (pkg / "c.py").write_text("import numpy\n")
    (pkg / "plots" / "__init__.py").write_text("from .style import x\n")
    (pkg / "plots" / "style.py").write_text("from ..a import f\n")
    (pkg / "unused.py").write_text("")
    script = tmp_path / "s.py"
    script.write_text("from pdnstudy import plots\n")
    found = {str(p).split("src/")[1] for p in module_deps(str(src), str(script))}
    assert found == {"pdnstudy/__init__.py", "pdnstudy/plots/__init__.py", "pdnstudy/plots/style.py",
                     "pdnstudy/a.py", "pdnstudy/b.py", "pdnstudy/c.py"}


# --- inputs checked against manifests -------------------------------------------------------------

@pytest.fixture
def stage_folder(tmp_path, monkeypatch):
    """A stage folder results/montecarlo/<key>/ with a CSV, an npz, a JSON and their manifest."""
    monkeypatch.chdir(tmp_path)
    key = "0123456789ab"
    folder = tmp_path / "results/montecarlo" / key
    table = pd.DataFrame({"trial": np.arange(40), "x": np.linspace(0, 1, 40)})
    write_csv(table, folder / "trials.csv")
    write_npz(folder / "bands.npz", a=np.arange(1000.0))
    (folder / "net.json").write_text(json.dumps({"k": list(range(200))}))
    files = {n: f"results/montecarlo/{key}/{n}" for n in ("trials.csv", "bands.npz", "net.json")}
    write_manifest(folder / "manifest.json", {"stage": "montecarlo", "key": key, "config": {}, "inputs": {}},
                   "montecarlo", files)
    return key, files


def _one_line_error(files, key, expect_key=None):
    with pytest.raises(StageInputError) as err:
        check_inputs(list(files.values()), {"montecarlo": expect_key or key})
    msg = str(err.value)
    assert "\n" not in msg
    return msg


def test_whole_inputs_pass(stage_folder):
    key, files = stage_folder
    assert check_inputs(list(files.values()), {"montecarlo": key})["montecarlo"]["files"]["trials.csv"]["rows"] == 40


@pytest.mark.parametrize("name, cut, found", [
    ("trials.csv", lambda b: b[: b.index(b"\n", len(b) // 2) + 1], "rows"),  # at a line boundary
    ("trials.csv", lambda b: b[: len(b) // 2 + 3], "rows"),                   # inside a line
    ("bands.npz", lambda b: b[: len(b) // 2], "unreadable NPZ"),
    ("net.json", lambda b: b[: len(b) // 2], "unreadable JSON"),
], ids=["csv-line", "csv-byte", "npz", "json"])
def test_a_truncated_file_is_named_with_expected_found_and_recovery(stage_folder, name, cut, found):
    key, files = stage_folder
    path = files[name]
    with open(path, "rb") as fh:
        data = fh.read()
    with open(path, "wb") as fh:
        fh.write(cut(data))
    msg = _one_line_error(files, key)
    assert msg.startswith(path + ": expected ") and found in msg
    assert "--forcerun montecarlo" in msg and f"delete {path}" in msg


def test_a_manifest_of_another_key_is_refused(stage_folder):
    key, files = stage_folder
    import shutil

    shutil.copytree(f"results/montecarlo/{key}", "results/montecarlo/ba9876543210")
    other = {n: p.replace(key, "ba9876543210") for n, p in files.items()}
    msg = _one_line_error(other, key, expect_key="ba9876543210")
    assert f"key {key}" in msg and "expected the manifest of stage montecarlo key ba9876543210" in msg


def test_structural_checks_name_rows_dtypes_and_missing_values(tmp_path):
    path = tmp_path / "chunk.csv"
    pd.DataFrame({"point_id": [0, 1], "feasible": ["True", "x"], "kp1": [1.0, np.nan]}).to_csv(path, index=False)
    df = pd.read_csv(path)
    with pytest.raises(StageInputError, match="expected 3 rows, found 2 rows"):
        require_table(df, path, "calibration_sweep_chunk", rows=3)
    with pytest.raises(StageInputError, match="column feasible of dtype kind 'b'"):
        require_table(df, path, "calibration_sweep_chunk", dtypes={"feasible": "b"})
    with pytest.raises(StageInputError, match=r"missing values in \['kp1'\]"):
        require_table(df, path, "calibration_sweep_chunk", no_nan=["point_id", "kp1"])
    assert require_table(df, path, "calibration_sweep_chunk", rows=2, no_nan=["point_id"]) is df
    assert describe(path)["rows"] == 2


def test_every_stage_of_the_test_config_has_a_record():
    recs = stage_records(deep_merge(load_test_config(), {}))
    assert list(recs) == list(STAGES) and all(len(r["key"]) == 12 for r in recs.values())


def test_a_job_log_names_the_variants_its_key_serves(tmp_path):
    from pdnstudy_workflow.verify import variants_of

    table = tmp_path / "variants.tsv"
    table.write_text("variant\tworkspace\tstatistics\ndefault\taaa\tbbb\nfriedman\taaa\tccc\n")
    assert variants_of("workspace", "aaa", table) == ["default", "friedman"]
    assert variants_of("statistics", "ccc", table) == ["friedman"]
    assert variants_of("statistics", "zzz", table) == [] and variants_of("x", "aaa", tmp_path / "none") == []



"""tools/drift.py: the newest versions' tables against the committed ones, cell by cell."""

import numpy as np
import pandas as pd
import pytest

import drift


def _table():
    return pd.DataFrame({"controller": ["PD", "Tanh", "PDN"], "median": [0.5, 1.25, np.nan], "n": [200, 200, 200],
                         "b": ["PD", np.nan, np.nan]})


def test_identical_tables():
    row = drift.table_drift(_table(), _table())
    assert row["status"] == "identical" and row["max_abs_diff"] == 0 and row["other_cells_differing"] == 0
    assert row["numeric_cells"] == 6  # two missing text cells are equal, not "differing"


def test_numeric_drift_measured_against_the_committed_value():
    new = _table()
    new.loc[1, "median"] = 1.25 * (1 + 1e-9)
    row = drift.table_drift(_table(), new)
    assert row["status"] == "numeric drift"
    assert row["max_rel_diff"] == pytest.approx(1e-9, rel=1e-6)
    assert row["max_abs_diff"] == pytest.approx(1.25e-9, rel=1e-6)


def test_a_value_that_appears_is_infinite_drift_and_text_cells_are_counted():
    new = _table()
    new.loc[2, "median"] = 0.1
    new.loc[0, "controller"] = "PD2"
    row = drift.table_drift(_table(), new)
    assert row["status"] == "differs" and row["other_cells_differing"] == 1
    assert np.isinf(row["max_abs_diff"])


def test_shape_change_and_missing_table(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    _table().to_csv(tmp_path / "a" / "x.csv", index=False)
    _table().to_csv(tmp_path / "a" / "y.csv", index=False)
    _table().iloc[:2].to_csv(tmp_path / "b" / "x.csv", index=False)
    report = drift.folder_drift(tmp_path / "a", tmp_path / "b")
    assert report.set_index("table")["status"].to_dict() == {"x.csv": "shape differs", "y.csv": "missing in new"}


def test_main_prints_a_summary_and_refuses_a_missing_folder(tmp_path, capsys):
    (tmp_path / "a").mkdir()
    _table().to_csv(tmp_path / "a" / "x.csv", index=False)
    assert drift.main(["--committed", str(tmp_path / "a"), "--new", str(tmp_path / "a")]) == 0
    assert "drift: 1 of 1 tables identical" in capsys.readouterr().out
    assert drift.main(["--committed", str(tmp_path / "a"), "--new", str(tmp_path / "nope")]) == 2
    assert "nope: no such folder" in capsys.readouterr().err


def test_equal_infinities_are_no_drift_and_a_sign_flip_is():
    """inf in both tables (a CI bound of a degenerate paired difference) is the same value; -inf against inf is not."""
    committed = pd.DataFrame({"x": [np.inf, -np.inf, 1.0]})
    assert drift.table_drift(committed, committed.copy())["status"] == "identical"
    flipped = pd.DataFrame({"x": [np.inf, np.inf, 1.0]})
    assert drift.table_drift(committed, flipped)["max_abs_diff"] == np.inf

"""The relevance margins as data (data/margins.yaml): the file's schema, the grid rule of a time's margin,
the margin curve, and the one rule on synthetic draws whose truth is known."""
import copy
import math

import numpy as np
import pandas as pd
import pytest

from helpers_probes import MARGINS, ROOT
from pdnstudy import audit as A
from pdnstudy.audit import margins as M
from pdnstudy.audit import verdicts as V
from pdnstudy.config import load_yaml
from pdnstudy.stats.bootstrap import bootstrap_median_ci

DOC = load_yaml((ROOT / "data" / "margins.yaml").read_text())


def test_the_study_margins_file_is_whole():
    got = M.parse_margins(DOC)
    assert set(got["margins"]) == set(M.TYPES) and 1.0 in got["curve_factors"]
    assert all(0 < e["size"] < 1 and e["kind"] == "rel" and len(e["reason"]) > 40 for e in got["margins"].values())


@pytest.mark.parametrize("edit, message", [
    (lambda d: d["margins"].pop("time"), "one entry per quantity type"),
    (lambda d: d["margins"]["amplitude"].update(size=1.5), "amplitude.size"),
    (lambda d: d["margins"]["amplitude"].update(size=True), "amplitude.size"),
    (lambda d: d["margins"]["time"].update(kind="abs"), "time.kind"),
    (lambda d: d["margins"]["final_error"].update(reason=" "), "final_error.reason"),
    (lambda d: d["margins"]["time"].pop("reason"), "margins.time: expected the keys"),
    (lambda d: d.update(curve_factors=[0.5, 2.0]), "curve_factors"),
    (lambda d: d.pop("curve_factors"), "expected the keys"),
])
def test_a_bad_margins_file_is_refused_naming_the_entry(edit, message):
    doc = copy.deepcopy(DOC)
    edit(doc)
    with pytest.raises(ValueError, match=message) as err:
        M.parse_margins(doc, "data/margins.yaml")
    assert str(err.value).startswith("data/margins.yaml: ")


def test_a_time_margin_is_never_on_a_value_the_data_take():
    """Whatever the scale, a time's margin lies in the middle of a half-sample cell: what is held against it
    (a difference of settling times, a median of an even number of them, a Walsh average of differences: a
    multiple of h / 2) is never within a quarter step of it."""
    h = 0.0025
    for scale in np.linspace(0.0, 3.0, 1201):
        m, source = M.margin_of("time", scale, MARGINS, h)
        k = m / (h / 2) - 0.5
        assert abs(k - round(k)) < 1e-9 and m > 0 and "half-sample cell" in source
        assert abs(m - 0.05 * scale) <= 0.25 * h + 1e-12   # the nearest mid-cell to 5 %
        walsh = np.arange(0, 4000) * (h / 2)
        assert np.min(np.abs(walsh - m)) >= 0.25 * h - 1e-12
    assert M.margin_of("amplitude", -110.0, MARGINS)[0] == pytest.approx(5.5)
    assert M.scaled(MARGINS, 2.0)["margins"]["amplitude"]["size"] == pytest.approx(0.1)
    assert MARGINS["margins"]["amplitude"]["size"] == pytest.approx(0.05)   # scaled copies, not edits
    assert [M.quantity_type(c) for c in ("Ts1_s", "e2_final_deg", "ISE_deg2s", "L2_deg", "tau1_peak_Nm", "pct")] \
        == ["time", "final_error", "integral_error", "integral_error", "amplitude", "amplitude"]


def _mc_claim(paper):
    return {"id": "c1", "section": "4.2", "quote": "q", "kind": "result", "check": "value", "unit": "s",
            "value": paper, "rule": {"family": "mc"},
            "quantity": {"table": "montecarlo_summary", "column": "median", "ci": ["ci_low", "ci_high"],
                         "where": {"scenario": "single", "metric": "Ts1_s", "controller": "PD"}}}


def _tables(median, lo, hi):
    mc = pd.DataFrame({"scenario": ["single"], "metric": ["Ts1_s"], "controller": ["PD"], "median": [median],
                       "ci_low": [lo], "ci_high": [hi], "n": [200], "n_censored": [0]})
    return {"montecarlo_summary": mc, "regulation": pd.DataFrame({"sample_period_s": [0.0025]})}


def test_the_margin_curve_counts_every_factor():
    """One claim 20 ms from the paper, u = 4.7 ms: undecided at x0.5 (margin 18.75 ms within 20 -+ 4.7 ms),
    reproduced at x1 (38.75 ms) and x2."""
    curve = A.margin_curve([_mc_claim(0.773)], _tables(0.793, 0.790, 0.796), MARGINS)
    got = curve[curve["n_families"] > 0].set_index("factor")["family_verdict"].to_dict()
    assert got == {0.5: "partly", 1.0: "reproduced", 2.0: "reproduced"}
    assert (curve.groupby("factor")["n_families"].sum() == 1).all()


def test_a_paper_sized_draw_of_the_same_process_is_reproduced_at_the_stated_rate():
    """The truth is known: the paper's median and ours are two 200-trial draws of one process (a settling
    time, median 0.8 s, 10 % spread). The rule's combined 95 % uncertainty makes ~95 % of them reproduced
    and none not reproduced; a process 12 % slower is never reproduced and mostly not reproduced."""
    rng = np.random.default_rng(5)

    def draw(scale=1.0):
        return 0.8 * scale * np.exp(rng.normal(0.0, 0.1, 200))

    def verdict(paper_sample, ours):
        paper = float(f"{np.median(paper_sample):.3f}")
        ci = bootstrap_median_ci(ours, n_resamples=1000, seed=int(rng.integers(1 << 31)))
        return A.audit_claim(_mc_claim(paper), _tables(float(np.median(ours)), ci["ci_low"], ci["ci_high"]),
                             MARGINS)["verdict"]
    same = pd.Series([verdict(draw(), draw()) for _ in range(80)]).value_counts(normalize=True)
    assert same.get(V.REPRODUCED, 0) >= 0.85 and same.get(V.NOT, 0) == 0, same
    slower = pd.Series([verdict(draw(), draw(1.12)) for _ in range(40)]).value_counts(normalize=True)
    assert slower.get(V.REPRODUCED, 0) == 0 and slower.get(V.NOT, 0) >= 0.5, slower
    assert math.isclose(sum(same), 1.0)

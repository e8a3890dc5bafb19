"""The audit over the default's Monte Carlo draws (pdnstudy.audit.draws), by hand."""
import pandas as pd
import pytest

from pdnstudy.audit.draws import count_range, draw_table, stability, with_pooled


def _audit(verdicts, fams):
    """An audit of three result claims (two in family f) and one setup claim."""
    return pd.DataFrame({"claim_id": ["a", "b", "c", "s"], "kind": ["result"] * 3 + ["setup"],
                         "verdict": [*verdicts, "as configured"], "family": ["f", "f", "g", "s"],
                         "family_verdict": [*fams, "as configured"], "reproduced_value": ["1", "2", "3", "4"],
                         "rel_diff": [0.01, 0.2, -0.5, 0.0], "margin": [0.05] * 4, "role": ["primary"] * 4})


def test_stability_is_the_share_of_draws_giving_the_studys_verdict():
    audits = [_audit(["reproduced", "partly", "not reproduced"], ["partly", "partly", "not reproduced"]),
              _audit(["reproduced", "reproduced", "not reproduced"], ["reproduced", "reproduced", "not reproduced"]),
              _audit(["reproduced", "partly", "partly"], ["partly", "partly", "partly"]),
              _audit(["partly", "partly", "not reproduced"], ["partly", "partly", "not reproduced"])]
    draws = draw_table(audits)
    assert len(draws) == 12 and set(draws["claim_id"]) == {"a", "b", "c"}   # results only
    st = stability(draws).set_index("claim_id")
    assert st.loc["a", "stability"] == 0.75 and st.loc["b", "stability"] == 0.75 and st.loc["c", "stability"] == 0.75
    assert st.loc["a", "family_stability"] == 0.75 and (st["n_draws"] == 4).all()
    assert st.loc["a", "verdicts"] == "partly 1; reproduced 3"
    rng = count_range(draws).set_index("family_verdict")
    # family f: partly, reproduced, partly, partly; g: not, not, partly, not
    assert rng.loc["partly"].tolist() == [1, 0, 2] and rng.loc["reproduced"].tolist() == [0, 0, 1]
    assert rng.loc["not reproduced"].tolist() == [1, 0, 1]
    out = with_pooled(audits[0], draws, [])   # no claim it could pool: the study's draw's verdicts stay
    assert out.loc[0, "stability"] == 0.75 and pd.isna(out.loc[3, "stability"]) and out.loc[0, "n_draws"] == 4
    assert (out["verdict"] == audits[0]["verdict"]).all()


def test_draws_of_other_claims_or_a_missing_stability_are_refused():
    a = _audit(["reproduced"] * 3, ["reproduced"] * 3)
    with pytest.raises(ValueError, match="draw 1: its audit holds other claims"):
        draw_table([a, a.iloc[::-1]])
    with pytest.raises(ValueError, match="no draws"):
        draw_table([])
    with pytest.raises(ValueError, match="the draws hold no verdict of 1 result claim"):
        with_pooled(a, draw_table([a]).iloc[:2], [])


def _mc(cid, paper, fam="mc", **rule):
    return {"id": cid, "kind": "result", "check": "value", "value": float(paper), "paper_text": paper,
            "rule": {"family": fam, **rule}}


def test_a_verdict_that_moves_between_draws_is_decided_on_the_pooled_evidence():
    """Draws of one Monte Carlo median around 1.03 x the paper's 1.00 (margin 0.05): single draws fall either
    side of the boundary; their mean (1.03, sd 0.0055) against a paper-sized draw (t_9 sd sqrt(1 + 1/10)) is
    reproduced (0.03 + 0.0131 + 0.0005 <= 0.05)."""
    rel = [0.03, 0.04, 0.02, 0.03, 0.025, 0.035, 0.03, 0.03, 0.028, 0.032]
    verdicts = ["partly" if r > 0.035 else "reproduced" for r in rel]
    audits = []
    for v, r in zip(verdicts, rel):
        a = _audit([v, "reproduced", "reproduced"], [v, v, "reproduced"]).assign(rel_diff=[r, 0.0, 0.0, 0.0],
                                                                                 margin=0.05)
        a["reproduced_value"] = [f"{1 + r:.4g}", "2", "3", "4"]
        audits.append(a.assign(note="n", cause=""))
    audits[0].loc[0, "verdict"] = audits[0].loc[0, "family_verdict"] = "partly"   # the study's draw: partly
    draws = draw_table(audits)
    claims = [_mc("a", "1.000"), _mc("b", "2.0", fam="deterministic"), _mc("c", "3.0")]
    out = with_pooled(audits[0], draws, claims).set_index("claim_id")
    assert out.loc["a", "verdict"] == "reproduced" and out.loc["a", "verdict_draw0"] == "partly"
    assert "decided on the pooled over 10 draws" in out.loc["a", "note"]
    assert out.loc["a", "family_verdict"] == "reproduced"            # its family follows
    assert out.loc["a", "stability"] == pytest.approx(0.8)           # of the verdict stated
    # fewer than MIN_POOLED_DRAWS draws: no pooled decision, the study's draw's verdict stays
    assert with_pooled(audits[0], draw_table(audits[:3]), claims).set_index("claim_id").loc["a", "verdict"] \
        == "partly"
    assert out.loc["b", "verdict"] == "reproduced"                   # stable: the study's draw's verdict
    # far from the paper in every draw: a pooled draw cannot rescue it
    far = [a.assign(rel_diff=[0.3, 0.0, 0.0, 0.0]) for a in audits]
    for a in far:
        a.loc[0, "verdict"] = a.loc[0, "family_verdict"] = "not reproduced"
    far[1].loc[0, "verdict"] = "partly"
    out = with_pooled(far[0], draw_table(far), claims).set_index("claim_id")
    assert out.loc["a", "verdict"] == "not reproduced"

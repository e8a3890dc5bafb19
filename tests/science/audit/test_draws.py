"""The audit over the default's Monte Carlo draws (pdnstudy.audit.draws), by hand."""
import pandas as pd
import pytest

from pdnstudy.audit.draws import count_range, draw_table, stability, with_stability


def _audit(verdicts, fams):
    """An audit of three result claims (two in family f) and one setup claim."""
    return pd.DataFrame({"claim_id": ["a", "b", "c", "s"], "kind": ["result"] * 3 + ["setup"],
                         "verdict": [*verdicts, "as configured"], "family": ["f", "f", "g", "s"],
                         "family_verdict": [*fams, "as configured"], "reproduced_value": ["1", "2", "3", "4"],
                         "rel_diff": [0.01, 0.2, -0.5, 0.0], "role": ["primary"] * 4})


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
    out = with_stability(audits[0], stability(draws))
    assert out.loc[0, "stability"] == 0.75 and pd.isna(out.loc[3, "stability"]) and out.loc[0, "n_draws"] == 4


def test_draws_of_other_claims_or_a_missing_stability_are_refused():
    a = _audit(["reproduced"] * 3, ["reproduced"] * 3)
    with pytest.raises(ValueError, match="draw 1: its audit holds other claims"):
        draw_table([a, a.iloc[::-1]])
    with pytest.raises(ValueError, match="no draws"):
        draw_table([])
    with pytest.raises(ValueError, match="stability.csv: no stability for 1 result claim"):
        with_stability(a, stability(draw_table([a])).iloc[:2], "stability.csv")

"""The committed headline's findings against the committed audit (no run): every finding ends with its family's
evidence (pdnstudy.report.pages.evidence_suffix), and that evidence is the family's row in claims_audit.csv."""
import re
from pathlib import Path

import pandas as pd

from pdnstudy.report.pages import EVIDENCE_SUFFIX

REPORTS = Path(__file__).resolve().parents[3] / "reports"


def _findings() -> list[str]:
    text = (REPORTS / "README.md").read_text()
    block = text.split("## Findings that matter", 1)[1].split("\n## ", 1)[0]
    # a finding is "N. sentence ([details](page))"
    return [re.sub(r" \(\[details\]\([\w.#-]+\)\)$", "", line.split(". ", 1)[1])
            for line in block.splitlines() if re.match(r"\d+\. ", line)]


def test_every_finding_states_its_familys_verdict_stability_and_difference():
    audit = pd.read_csv(REPORTS / "claims_audit.csv")
    res = audit[audit["kind"] == "result"]
    found = _findings()
    assert len(found) >= 5
    for sentence in found:
        m = EVIDENCE_SUFFIX.search(sentence)
        assert m, sentence
        fam = res[res["family"] == m["family"]]
        assert len(fam), m["family"]
        assert m["verdict"] == fam["family_verdict"].iloc[0], (m["family"], m["verdict"])
        if m["draws"]:
            assert int(m["draws"]) == int(fam["n_draws"].iloc[0])
            assert int(m["same"]) == round(fam["family_stability"].iloc[0] * fam["n_draws"].iloc[0])
        if m["rel"]:
            rel = float(m["rel"].replace("−", "-"))
            assert any(abs(100 * r - rel) < 0.051 for r in fam["rel_diff"].dropna()), (m["family"], rel)

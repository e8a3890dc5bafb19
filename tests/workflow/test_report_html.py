"""The report of a completed .test run as a reviewer opens it: every link of its Markdown pages resolves;
Snakemake's HTML report builds, lists every registered figure with its caption, and in a real headless
Chromium its first view and the verdict dashboard's entry render (not blank) without a JavaScript error.

Without Chromium the browser test skips with the reason; under CI=true it is an error (.ci/run installs
Debian's chromium and chromium-driver)."""

from __future__ import annotations

import html
import json
import re
from pathlib import Path

import pytest

import helpers_browser as hb
import helpers_pipeline as hp
from pdnstudy.plots.figures import FIGURE_NAMES, FIGURES

CAPTIONS = hp.REPO / "workflow" / "report"
DASHBOARD = "dashboard_verdicts"


@pytest.fixture(scope="module")
def html_report(completed_run, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("html") / "report.html"
    hp.check(hp.snakemake(completed_run, "--configfile", hp.TEST_CONFIG, "--report", str(out),
                          "--report-stylesheet", "workflow/report/report.css"),  # as the README builds it
             "snakemake --report on the .test run")
    return out


def _first_sentence(rst: str) -> str:
    """The caption's first words as the report renders them (reST markup and substitutions stripped)."""
    text = re.sub(r"[`*]|\{\{.*?\}\}", "", rst).split(".")[0]
    return " ".join(text.split()[:6])


def test_every_registered_figure_is_in_the_report_with_its_caption(html_report):
    page = html.unescape(html_report.read_text())
    for name in FIGURE_NAMES:
        assert f"{name}.png" in page, f"{name} is not in the HTML report"
        caption = (CAPTIONS / f"{name}.rst").read_text().strip()
        assert caption, f"workflow/report/{name}.rst is empty"
        assert _first_sentence(caption) in page, f"the caption of {name} is not in the report"


def test_each_figure_is_labelled_with_the_paper_s_number_ours_and_the_verdicts(html_report, completed_run):
    """The report's labels of each figure are its audit's (pdnstudy.report.pages.figure_labels): a reviewer sees
    the paper's number beside ours in the list of results, before opening a figure."""
    from pdnstudy.io import read_csv
    from pdnstudy.report.pages import NO_LABEL, figure_labels

    audit = read_csv(completed_run / hp.TEST_REPORTS / "claims_audit.csv")
    shown = [json.loads(m) for m in re.findall(r'"labels": (\{[^{}]*\})', html_report.read_text())]
    by_figure = {d["figure"]: d for d in shown if "figure" in d}  # the tables' labels name a table instead
    for name in FIGURE_NAMES:
        assert by_figure.get(name) == figure_labels(audit, name), name
    numbered = [d for d in by_figure.values() if d["paper"] != NO_LABEL and d["ours"] != NO_LABEL]
    assert len(numbered) >= 5, f"too few figures carry the paper's number and ours: {numbered}"


def test_the_dashboard_comes_first():
    """The dashboard's category sorts before every other category of the report."""
    categories = sorted({spec.category for spec in FIGURES.values()})
    assert categories[0] == FIGURES[DASHBOARD].category


@pytest.fixture(scope="module")
def browser(subprocesses):
    why = hb.browser_missing()
    if why:
        if hb.in_ci():
            pytest.fail(f"CI=true but the browser check cannot run: {why}")
        pytest.skip(why)


def test_the_report_renders_in_a_browser_without_errors(browser, html_report, tmp_path):
    spec = FIGURES[DASHBOARD]
    view = hb.view_page(html_report, clicks=["Results", spec.category], show=DASHBOARD)  # listed by its label
    for name, png in view.screenshots.items():
        (tmp_path / f"{name}.png").write_bytes(png)
        assert hb.blank_fraction(png) < 0.97, f"the {name} screenshot is blank ({tmp_path / name}.png)"
    assert set(view.screenshots) == {"first", "clicked"}
    assert not view.errors(), f"the page's JavaScript reported errors: {view.errors()}"
    assert any(w > 100 for w in view.images), f"the dashboard's image did not load: {view.images}"
    assert "Results" in view.text and spec.category in view.text


def test_the_landing_page_answers_and_a_figure_is_shown_readable(browser, html_report, completed_run, tmp_path):
    """At 1400 px, the report's first view carries the headline's three sentences and its verdict table (the same
    counts as reports/README.md), and a figure opened from its category is shown at least 600 px wide."""
    from pdnstudy.io import read_csv
    from pdnstudy.report.headline import verdict_rows

    figure = "fig03_regulation"  # a landscape figure (the dashboard is tall: its height bounds it)
    view = hb.view_page(html_report, clicks=["Results", FIGURES[figure].category], show=figure)
    for name, png in view.screenshots.items():
        (tmp_path / f"{name}.png").write_bytes(png)
    first = hb.first_text(html_report)
    for start in ("What was re-run.", "What holds.", "What does not, and why."):
        assert start in first, f"{start!r} is not on the landing page ({tmp_path}/first.png)"
    rows = verdict_rows(read_csv(completed_run / hp.TEST_REPORTS / "claims_audit.csv"))
    assert " ".join(rows[0]) in " ".join(first.split()), "the verdict table's header is not on the landing page"
    assert " ".join(rows[-1]) in " ".join(first.split()), "the verdict table's total row is not on the landing page"
    assert max(view.shown, default=0) >= 600, f"{figure} is shown at {view.shown} px ({tmp_path}/clicked.png)"


def test_every_link_of_every_report_page_resolves_to_a_file_the_run_wrote(completed_run):
    from test_docs import LINK

    from pdnstudy.report.pages import PAGES

    reports = completed_run / hp.TEST_REPORTS
    for page in PAGES:
        text = (reports / page).read_text()
        targets = [t for t in LINK.findall(text) if "://" not in t]
        assert targets or page != "README.md", "the headline links to nothing"
        missing = [t for t in targets if not (reports / t).exists()]
        assert not missing, f"{page} links to files the run did not write: {missing}"

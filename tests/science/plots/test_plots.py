"""Tests for pdnstudy.plots: every figure builds from small synthetic inputs, labels carry units,
the paper's values appear when given, and ``save`` is deterministic."""

import re
import struct
from pathlib import Path

import matplotlib
import matplotlib.style
import numpy as np
import pandas as pd
import pytest
from matplotlib.figure import Figure

from pdnstudy import plots
from pdnstudy.experiments.runs import CONTROLLERS
from pdnstudy.method.rbf import fit_network
from pdnstudy.plots import figures as FIG
from pdnstudy_workflow.keys import select

STYLE = Path(__file__).resolve().parents[3] / "workflow" / "report" / "pdnstudy.mplstyle"
UNIT = re.compile(r"\[[^\]]+\]")  # the convention: units in square brackets, "t [s]"
L_M = (0.45, 0.45)
K = 120


@pytest.fixture(autouse=True)
def _style():
    with matplotlib.style.context(str(STYLE)):
        yield


def _t(T=3.0):
    return np.linspace(0.0, T, K + 1)


def _err(t):
    """Decaying errors from (−40°, 120°), one rate per controller, shape (K+1, 3, 2)."""
    rates = np.array([3.0, 1.5, 2.9])[None, :, None]
    return np.array([-40.0, 120.0])[None, None, :] * np.exp(-rates * t[:, None, None])


def _main_axes(fig):
    """The figure's axes without colorbars (insets are child axes, not in ``fig.axes``)."""
    return [ax for ax in fig.axes if ax.get_label() != "<colorbar>"]


def _insets(fig):
    return [child for ax in fig.axes for child in ax.child_axes]


def _paper_artists(fig):
    """Every artist tagged as a paper value, in the axes and in their insets."""
    found = []
    for ax in fig.axes + _insets(fig):
        found += [a for a in ax.get_children() if a.get_gid() == plots.PAPER_GID]
    return found


def _assert_units(axes, x=True, y=True):
    for ax in axes:
        if y:
            assert UNIT.search(ax.get_ylabel()), f"y label without unit: {ax.get_ylabel()!r}"
        if x:
            assert UNIT.search(ax.get_xlabel()), f"x label without unit: {ax.get_xlabel()!r}"


@pytest.fixture(scope="module")
def net():
    """A tiny real GainNetwork on a 3 x 3 grid."""
    g1, g2 = np.meshgrid(np.linspace(-70, 10, 3), np.linspace(50, 150, 3))
    centers = np.stack([g1.ravel(), g2.ravel()], -1)
    kp = np.stack([np.linspace(20, 200, 9), np.linspace(1, 15, 9)], -1)
    network, _ = fit_network(centers, kp, [30.0, 40.0], [1.0, 0.1])
    return network


@pytest.fixture(scope="module")
def trials():
    rng = np.random.default_rng(0)
    rows = []
    for c in CONTROLLERS:
        for i in range(20):
            rows.append({"setpoint_index": 0, "controller": c, "trial": i, "Ts1_s": 0.8 + 0.05 * rng.standard_normal(),
                         "Ts2_s": 1.4 + 0.05 * rng.standard_normal(), "e1_final_deg": abs(rng.standard_normal()),
                         "e2_final_deg": abs(rng.standard_normal()), "ISE_deg2s": 3700 + 30 * rng.standard_normal(),
                         "ISE_over_T_deg2": 1230 + 10 * rng.standard_normal()})
    return pd.DataFrame(rows)


def test_fig01a_arm():
    fig = plots.fig01a_arm([-40.0, 120.0], L_M)
    assert isinstance(fig, Figure)
    assert len(fig.axes) == 1
    _assert_units(fig.axes)
    texts = " ".join(t.get_text() for t in fig.axes[0].texts)
    assert "$q_1$" in texts and "$q_2$" in texts and "$g$" in texts


def test_fig01b_workspace():
    pts = pd.DataFrame({"x_m": [0.1, 0.2, 0.3, 0.4], "y_m": [-0.5, -0.6, -0.4, -0.3],
                        "split": ["train", "heldout", "train", "heldout"]})
    owl = np.array([[0.2, -0.5], [0.25, -0.45], [0.15, -0.45]])
    fig = plots.fig01b_workspace(pts, owl, L_M, [[-40, 120], [0, 90]])
    assert len(fig.axes) == 1
    _assert_units(fig.axes)
    ax = fig.axes[0]
    assert ax.get_aspect() == 1.0
    markers = {ln.get_label(): (ln.get_marker(), ln.get_color()) for ln in ax.get_lines()}
    train = next(v for k, v in markers.items() if k.startswith("training"))
    held = next(v for k, v in markers.items() if k.startswith("held-out"))
    assert train[0] != held[0] and train[1] != held[1]


def test_fig02_gains(net):
    fig = plots.fig02_gains(net, (-70, 10), (50, 150), net.centers_deg, net.floor, n=31)
    assert len(_main_axes(fig)) == 2
    cbars = [ax for ax in fig.axes if ax.get_label() == "<colorbar>"]
    assert len(cbars) == 2 and all("N m/rad" in cb.get_ylabel() for cb in cbars)
    _assert_units(_main_axes(fig))
    labels = [tx.get_text() for tx in fig.legends[0].get_texts()]
    assert any("above the floor" in x for x in labels)
    high = plots.fig02_gains(net, (-70, 10), (50, 150), net.centers_deg, [100.0, 5.0], n=31)
    assert any("below the floor" in tx.get_text() for tx in high.legends[0].get_texts())


def test_fig03_regulation_paper_bars():
    t = _t(5.0)
    table = pd.DataFrame({"controller": list(CONTROLLERS), "L2_pct_of_PDN": [100.4, 96.8, 100.0]})
    fig = plots.fig03_regulation(t, _err(t), table, {"PD": 99.62, "Tanh": 96.1}, setpoint_deg=[-40, 120])
    assert len(fig.axes) == 3
    _assert_units([a for a in fig.axes if a.get_xlabel()], x=True)
    _assert_units(fig.axes, x=False)
    # the paper's two values plus its reference (PDN = 100 %)
    assert len(_paper_artists(fig)) == 3
    fig = plots.fig03_regulation(t, _err(t), table, {})
    assert _paper_artists(fig) == []


def test_fig04_torques_speeds():
    t = _t(5.0)
    err = _err(t)
    fig = plots.fig04_torques_speeds(t, err, 2 * err, [150, 15], [135, 270],
                                     paper_peaks={"tau1": {"PD": -107.46}, "tau2": {"PD": 12.69, "PDN": 11.51}})
    assert len(fig.axes) == 4
    _assert_units(fig.axes, x=False)
    _assert_units([a for a in fig.axes if a.get_xlabel()])
    assert len(_paper_artists(fig)) == 3
    assert len(plots.fig04_torques_speeds(t, err, err, [150, 15], [135, 270]).axes) == 4


def test_fig05_montecarlo_bands():
    t = _t()
    nom = _err(t)
    fig = plots.fig05_montecarlo_bands(t, nom, nom + 0.1, np.full_like(nom, 0.5), n_trials=200)
    assert len(_main_axes(fig)) == 6
    assert len(_insets(fig)) == 6  # one zoom inset per panel
    _assert_units([a for a in _main_axes(fig) if a.get_ylabel()], x=False)
    _assert_units([a for a in _main_axes(fig) if a.get_xlabel()], y=False)


def test_fig05_shape_check():
    t = _t()
    with pytest.raises(ValueError, match="shape"):
        plots.fig05_montecarlo_bands(t, _err(t)[:-1], _err(t), _err(t))


def test_fig06_boxplots(trials):
    paper = {"Ts1_s": {"PDN": 0.773}, "ISE_over_T_deg2": {"Tanh": 1191.0}, "e1_final_deg": {}}
    fig = plots.fig06_boxplots(trials, paper)
    assert len(fig.axes) == 6
    _assert_units(fig.axes, x=False)
    assert len(_paper_artists(fig)) == 2
    titles = [ax.get_title(loc) for ax in fig.axes for loc in ("left", "center", "right")]
    assert any("ISE/T — the paper's 'L2'" in tt for tt in titles)
    assert _paper_artists(plots.fig06_boxplots(trials, {})) == []


def test_fig07_disturbance():
    t = _t(6.0)
    fig = plots.fig07_disturbance(t, _err(t), 3.0, 3.15, paper_q2_range_deg=(-25, -20))
    assert len(_main_axes(fig)) == 2
    _assert_units([a for a in _main_axes(fig)], x=False)
    _assert_units([_main_axes(fig)[1]], y=False)
    assert len(_paper_artists(fig)) == 2  # the paper's q2 dip, in the panel and its inset


def test_fig08_tracking():
    t = _t(25.0)
    th = np.linspace(0, 2 * np.pi, 40, endpoint=False)
    owl = np.stack([0.2 + 0.05 * np.cos(th), -0.5 + 0.05 * np.sin(th)], -1)
    trk = np.stack([0.2 + 0.045 * np.cos(2 * np.pi * t / 25), -0.5 + 0.045 * np.sin(2 * np.pi * t / 25)], -1)
    q_des = np.stack([100 * np.sin(t), 200 * np.cos(t)], -1)
    table = pd.DataFrame({"controller": list(CONTROLLERS), "L2_pct_of_PD": [100, 131, 98.7],
                          "energy_pct_of_Tanh": [131, 100, 130]})
    fig = plots.fig08_tracking(owl, trk, t, q_des, 0.5 * q_des, [135, 270], table,
                               {"PDN": 73.48, "Tanh": 74.12}, {"PDN": 80.58, "PD": 83.98})
    assert len(fig.axes) == 6
    _assert_units(fig.axes[:4])
    _assert_units(fig.axes[4:], x=False)
    assert len(_paper_artists(fig)) == 6  # 2 + 2 values, each with its reference bar at 100 %
    # speeds far below the limits: drawn to the data's scale with the limits stated
    small = plots.fig08_tracking(owl, trk, t, 0.05 * q_des, 0.05 * q_des, [135, 270], table, {}, {})
    assert _paper_artists(small) == []
    assert "off scale" in " ".join(tx.get_text() for tx in small.axes[2].texts)


def test_save_writes_png_and_pdf_deterministically(tmp_path):
    fig = plots.fig01a_arm([-40.0, 120.0], L_M)
    png1, pdf1 = plots.save(fig, tmp_path / "a" / "fig")
    png2, pdf2 = plots.save(fig, tmp_path / "b" / "fig")
    assert png1.name == "fig.png" and pdf1.name == "fig.pdf"
    assert png1.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and pdf1.read_bytes()[:5] == b"%PDF-"
    assert png1.read_bytes() == png2.read_bytes()
    assert pdf1.read_bytes() == pdf2.read_bytes()
    assert b"CreationDate" not in pdf1.read_bytes()
    assert not list(tmp_path.rglob("*.tmp"))  # atomic writes leave no temporary files
    # dpi >= 150: the PNG is at least 150 px per inch of figure width
    width = struct.unpack(">I", png1.read_bytes()[16:20])[0]
    assert width >= 150 * fig.get_size_inches()[0] - 1


def test_style_file_settings():
    rc = matplotlib.rc_params_from_file(str(STYLE), use_default_template=False)
    assert rc["savefig.dpi"] >= 150
    assert not rc["axes.spines.top"] and not rc["axes.spines.right"]
    colors = [("#" + c.lstrip("#")).lower() for c in rc["axes.prop_cycle"].by_key()["color"]]
    assert colors[:3] == [plots.CONTROLLER_STYLE[c]["color"].lower() for c in CONTROLLERS]
    assert len({plots.CONTROLLER_STYLE[c]["linestyle"] for c in CONTROLLERS}) == 3


# --- the figure registry and building from loaded inputs ------------------------------------------

REPO = Path(__file__).resolve().parents[3]


def _rules_dict_keys(name, smk="common.smk"):
    """The keys of a dict constant of workflow/rules/<smk> (Snakemake, not Python; values may be calls)."""
    import ast

    text = (REPO / "workflow/rules" / smk).read_text()
    m = re.search(rf"^{name}\s*=\s*(\{{.*?^\}})", text, flags=re.DOTALL | re.MULTILINE)
    assert m, f"{name} not found in {smk}"
    return {k.value for k in ast.parse(m.group(1), mode="eval").body.keys}


def test_registry_figures_have_captions_builders_and_known_config_keys():
    import yaml

    cfg = yaml.safe_load((REPO / "config/config.yaml").read_text())
    assert len(FIG.PAPER_FIGURE_NAMES) == 9 and len(set(FIG.FIGURE_NAMES)) == len(FIG.FIGURE_NAMES)
    assert set(FIG.FIGURE_NAMES) - set(FIG.PAPER_FIGURE_NAMES) == {"dashboard_verdicts", "forest_montecarlo_medians",
                                                                 "verdict_spread"}
    for name, spec in FIG.FIGURES.items():
        caption = REPO / "workflow/report" / f"{name}.rst"
        assert caption.is_file() and caption.read_text().strip(), f"no caption {caption}"
        assert callable(plots.builder(name)), name
        sub = select(cfg, spec.config)  # every key exists (else KeyError) ...
        assert set(sub) < set(cfg), name  # ... and is a part of the config, not all of it
        assert spec.title.startswith("Fig. ") == (spec.kind == "paper") and spec.category[0].isdigit(), name
    # the rule's one caption template hands each figure its own caption
    assert "snakemake.params.caption" in (REPO / "workflow/report/figure.rst").read_text()
    with pytest.raises(ValueError, match="unknown figure"):
        plots.builder("fig99_none")


def test_registry_claim_ids_exist_in_claims_yaml():
    from pdnstudy.audit import load_claims

    claims = {c["id"]: c for c in load_claims(REPO / "data/claims.yaml")}
    for name, spec in FIG.FIGURES.items():
        for cid in spec.paper_ids():  # drawn as markers: must exist and be a number
            assert cid in claims, f"{name}: claim {cid} not in data/claims.yaml"
            assert isinstance(claims[cid]["value"], (int, float)), f"{name}: claim {cid} has no numeric value"
        for prefix in spec.claims:  # rows shown beside the figure in the report
            assert any(c.startswith(prefix) for c in claims), f"{name}: no claim id starts with {prefix!r}"


def test_registry_inputs_are_all_mapped_to_files_by_the_rule():
    assert _rules_dict_keys("FIGURE_INPUT_PATHS") == set(FIG.INPUT_KINDS)
    used = {i for spec in FIG.FIGURES.values() for i in spec.inputs}
    assert used == set(FIG.INPUT_KINDS)  # no input kind nobody reads
    with pytest.raises(ValueError, match="unknown input"):
        FIG.FigureSpec("figX", "Fig. X", "9 X", "arm", inputs=("nothing",))
    with pytest.raises(ValueError, match="does not read the claims"):
        FIG.FigureSpec("figX", "Fig. X", "9 X", "arm", paper={"a": "reg_L2_PD_pct"})


def test_figure_rule_makes_exactly_the_registry_figures(project_copy):
    import helpers_pipeline as hp

    proj = project_copy
    targets = [f"{hp.TEST_REPORTS}/figures/{n}.{ext}" for n in FIG.FIGURE_NAMES for ext in ("png", "pdf")]
    plan = hp.dry_run(proj, *targets, "--configfile", hp.TEST_CONFIG)  # --configfile takes several values
    assert plan.jobs.get("figure") == len(FIG.FIGURE_NAMES)
    bogus = f"{hp.TEST_REPORTS}/figures/fig99_none.png"
    proc = hp.snakemake(proj, "-n", "--cores", "1", bogus, "--configfile", hp.TEST_CONFIG)
    assert proc.returncode != 0 and f"No rule to produce {bogus}" in hp.output(proc)


def test_paper_values_and_range_from_claims():
    claims = [{"id": "a", "value": 1.5}, {"id": "b", "value": "n/a"}, {"id": "c", "value": -22.5,
                                                                      "rule": {"abs_tol": 2.5}}]
    assert FIG.paper_values(claims, {"x": "a", "y": "b", "z": "missing", "n": {"PD": "c"}}) == {
        "x": 1.5, "n": {"PD": -22.5}}
    assert FIG.paper_range(claims, "c") == (-25.0, -20.0)
    assert FIG.paper_range(claims, "b") is None


def _series(t, err_deg, controllers):
    """A SimResult whose errors are ``err_deg`` (K+1, C, 2) from a fixed set-point."""
    from pdnstudy.dynamics.simulate import SimResult

    q_des = np.broadcast_to(np.deg2rad([-40.0, 120.0]), err_deg.shape).copy()
    q = q_des - np.deg2rad(err_deg)
    n = err_deg.shape[1]
    return SimResult(metrics={}, saturated_samples=np.zeros(n, int), t_s=t, q_rad=q,
                     qdot_rad_s=-np.gradient(q, t, axis=0),
                     tau_Nm=10 * np.deg2rad(err_deg), q_des_rad=q_des, controllers=tuple(controllers))


@pytest.fixture(scope="module")
def loaded(net, trials):
    """Every registry input, in memory, as the figure script hands it to ``plots.build``."""
    import yaml

    cfg = yaml.safe_load((REPO / "config/config.yaml").read_text())
    h = 0.05
    t = np.arange(0.0, cfg["regulation"]["horizon_s"] + h / 2, h)
    k_mc = int(np.sum(t <= cfg["montecarlo"]["horizon_s"] + 1e-9))
    stored = ("PDN", "PD", "Tanh")  # not CONTROLLERS' order: the builders must select by name
    err = _err(t)[:, [CONTROLLERS.index(c) for c in stored]]
    th = np.linspace(0, 2 * np.pi, 40, endpoint=False)
    owl = pd.DataFrame({"x_m": 0.2 + 0.05 * np.cos(th), "y_m": -0.5 + 0.05 * np.sin(th)})
    t_trk = np.arange(0.0, 2.0 + h / 2, h)
    data = {
        "points": pd.DataFrame({"x_m": [0.1, 0.3], "y_m": [-0.5, -0.4], "split": ["train", "heldout"]}),
        "owl": owl,
        "network": net,
        "regulation_series": _series(t, err, stored),
        "regulation_table": pd.DataFrame({"controller": list(CONTROLLERS), "L2_pct_of_PDN": [100.4, 96.8, 100.0]}),
        "bands": {"sp0_mean_deg": _err(t)[:k_mc], "sp0_sd_deg": np.full((k_mc, 3, 2), 0.5), "sp0_n": np.array(20)},
        "trials": trials,
        "disturbance_series": _series(t, err, stored),
        "tracking_series": _series(t_trk, _err(t_trk)[:, [CONTROLLERS.index(c) for c in stored]], stored),
        "tracking_table": pd.DataFrame({"controller": list(CONTROLLERS), "L2_pct_of_PD": [100, 131, 98.7],
                                        "energy_pct_of_Tanh": [131, 100, 130]}),
        "claims": [{"id": "reg_L2_PD_pct", "value": 99.62}, {"id": "reg_L2_Tanh_pct", "value": 96.1},
                   {"id": "reg_tau1_peak_PD", "value": -107.46}, {"id": "mc1_Ts1_PDN_median", "value": 0.773},
                   {"id": "dist_q2_min_PD", "value": -22.5, "rule": {"abs_tol": 2.5}},
                   {"id": "trk_L2_PDN_pct", "value": 73.48}],
    }
    return data, cfg


@pytest.mark.parametrize("name, n_paper", [
    ("fig01a_arm", 0), ("fig01b_workspace", 0), ("fig02_gains", 0), ("fig03_regulation", 3),
    ("fig04_torques_speeds", 1), ("fig05_montecarlo_bands", 0), ("fig06_boxplots", 1), ("fig07_disturbance", 2),
    ("fig08_tracking", 2)])
def test_build_every_registry_figure_from_loaded_inputs(loaded, name, n_paper):
    data, cfg = loaded
    spec = FIG.FIGURES[name]
    fig = plots.build(name, {k: data[k] for k in spec.inputs}, cfg)
    assert isinstance(fig, Figure)
    assert len(_paper_artists(fig)) == n_paper  # exactly the registry's claims present in ``claims``
    if spec.inputs:
        with pytest.raises(ValueError, match=rf"{name} needs the inputs \['{spec.inputs[0]}'"):
            plots.build(name, {k: data[k] for k in spec.inputs[1:]}, cfg)


def test_build_selects_the_series_by_controller_name(loaded):
    data, cfg = loaded
    fig = plots.build("fig03_regulation", data, cfg)
    ax = fig.axes[0]  # (a) q̃1
    got = {ln.get_label(): ln.get_ydata() for ln in ax.get_lines()}
    t = data["regulation_series"].t_s
    for i, c in enumerate(CONTROLLERS):
        np.testing.assert_allclose(got[c], _err(t)[:, i, 0], rtol=0, atol=1e-9)


def _figure_jobs(plan):
    return sorted(re.findall(r"wildcards: figure=(\w+)", plan.text))


@pytest.mark.pipeline
def test_a_changed_figure_reruns_alone(completed_run, tmp_path):
    import helpers_pipeline as hp

    completed = completed_run
    # more Monte Carlo trials: of the paper's figures only the two Monte Carlo ones are redrawn (Fig. 1b reads
    # only the set-points), and the summary figures, which show the audit
    override = hp.write_yaml(tmp_path / "trials.yaml", {"montecarlo": {"trials": 8}})
    plan = hp.dry_run(completed, "--configfile", hp.TEST_CONFIG, str(override))
    assert _figure_jobs(plan) == sorted(["fig05_montecarlo_bands", "fig06_boxplots",
                                         "dashboard_verdicts", "forest_montecarlo_medians", "verdict_spread"])
    # an edit of one figure family's module redraws that figure and nothing upstream
    run = hp.copy_run(completed, tmp_path / "run")
    with open(run / "src/pdnstudy/plots/tracking.py", "a") as fh:
        fh.write("\n# edited by tests/science/plots/test_plots.py\n")
    plan = hp.dry_run(run, "--configfile", hp.TEST_CONFIG)
    assert _figure_jobs(plan) == ["fig08_tracking"]
    assert plan.rules <= {"figure", "report_readme", "all"}, plan.jobs
    # the summary figures' family, imported by name (not by the figure script), is their input too
    summary = hp.copy_run(completed, tmp_path / "summary")
    with open(summary / "src/pdnstudy/plots/summary.py", "a") as fh:
        fh.write("\n# edited by tests/science/plots/test_plots.py\n")
    assert _figure_jobs(hp.dry_run(summary, "--configfile", hp.TEST_CONFIG)) == [
        "dashboard_verdicts", "forest_montecarlo_medians", "verdict_spread"]


def test_the_package_imports_no_figure_family():
    """pdnstudy.plots imports its families on first use only, so a figure's code inputs (pdnstudy_workflow.deps, the
    figure rule's `lib`) name its own family and no other; the lazy names still resolve."""
    from pdnstudy.plots.figures import FIGURES
    from pdnstudy_workflow.deps import script_deps

    root = Path(__file__).resolve().parents[3]
    families = {f"src/pdnstudy/plots/{spec.module}.py" for spec in FIGURES.values()}
    assert not families & set(script_deps("src/pdnstudy/plots/__init__.py", root=root))
    import pdnstudy.plots as P

    assert P.fig07_disturbance.__module__ == "pdnstudy.plots.disturbance"
    with pytest.raises(AttributeError, match="fig99"):
        P.fig99_missing  # noqa: B018

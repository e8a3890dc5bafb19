"""Command-line tool for work outside the DAG.

``pdnstudy simulate --controller pdn --setpoint -40 120 [--plot out.png]``
prints the metrics of one regulation run; ``pdnstudy audit`` prints the
verdict table from the results an earlier ``snakemake`` run left behind (or, in a fresh clone, from the
committed ``reports/claims_audit.csv``); ``--claim ID`` prints one claim in full.
User mistakes give one line on stderr and exit status 2, never a traceback.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from pdnstudy.config import ConfigError, load_config

CONTROLLER_NAMES = {"pd": "PD", "tanh": "Tanh", "pdn": "PDN"}
DEFAULT_CONFIG = "config/config.yaml"


class UserError(Exception):
    """A mistake in the command line or missing inputs; shown as one line."""


def checked_config(path: str, *overrides: str) -> dict:
    """``path`` with the ``overrides`` merged over it (as Snakemake's ``--configfile``), fully checked
    against the schema shipped in the package."""
    from pdnstudy.checks import check_config

    for p in (path, *overrides):
        if not Path(p).is_file():
            raise UserError(f"config file not found: {p}")
    cfg = load_config(path, *overrides)
    try:
        check_config(cfg)
    except ConfigError as exc:
        raise UserError(str(exc).replace("\n", " ")) from None
    return cfg


def _stage_file(cfg: dict, variant: str, stage: str, name: str, root: Path = Path(".")) -> Path:
    """A result file of ``variant``, where the pipeline writes it (``pdnstudy_workflow.keys``)."""
    from pdnstudy.config import variant_config
    from pdnstudy_workflow.keys import stage_keys
    from pdnstudy_workflow.layout import stage_path

    try:
        keys = stage_keys(variant_config(cfg, variant))
    except ConfigError as exc:
        raise UserError(str(exc)) from None
    return root / stage_path(stage, keys[stage], name)


def _cmd_simulate(args) -> int:
    from pdnstudy.dynamics.metrics import per_joint_columns
    from pdnstudy.experiments.runs import CONTROLLERS, regulation
    from pdnstudy.method.rbf import GainNetwork

    cfg = checked_config(args.config, *args.configfile)
    lo = [cfg["workspace"]["q1_range_deg"][0], cfg["workspace"]["q2_range_deg"][0]]
    hi = [cfg["workspace"]["q1_range_deg"][1], cfg["workspace"]["q2_range_deg"][1]]
    if any(not (a <= q <= b) for q, a, b in zip(args.setpoint, lo, hi)):
        raise UserError(f"set-point {args.setpoint} deg is outside the studied joint range q1 {lo[0]}..{hi[0]}, "
                        f"q2 {lo[1]}..{hi[1]} deg")
    net_path = Path(args.network) if args.network else _stage_file(cfg, "default", "rbf", "network")
    if not net_path.is_file():
        raise UserError(f"gain network not found: {net_path} (run `snakemake --cores 2` with this config first, "
                        "or pass --network)")
    net = GainNetwork.from_json(net_path)
    horizon = args.horizon if args.horizon is not None else cfg["regulation"]["horizon_s"]
    try:
        res, gains = regulation(cfg, net, setpoint_deg=args.setpoint, horizon_s=horizon)
    except ValueError as exc:
        raise UserError(str(exc)) from None
    i = CONTROLLERS.index(CONTROLLER_NAMES[args.controller])
    name = CONTROLLERS[i]
    cols = per_joint_columns({k: v[i:i + 1] for k, v in res.metrics.items()})
    print(f"{name} at q_d = ({args.setpoint[0]:g}, {args.setpoint[1]:g}) deg, {horizon:g} s, nominal plant")
    print(f"  gains: kp = ({gains[name][0][0]:.4g}, {gains[name][0][1]:.4g}), "
          f"kv = ({gains[name][1][0]:.4g}, {gains[name][1][1]:.4g})")
    for k, v in cols.items():
        print(f"  {k:>18s} = {float(v[0]):.6g}")
    if args.plot:
        _plot(res, i, name, args.plot)
        print(f"  plot written to {args.plot}")
    return 0


def _plot(res, i, name, path):
    from matplotlib.figure import Figure

    fig = Figure(figsize=(7, 4), layout="constrained")
    ax = fig.add_subplot()
    err = res.err_deg[:, i]
    ax.plot(res.t_s, err[:, 0], label="q̃1")
    ax.plot(res.t_s, err[:, 1], "--", label="q̃2")
    ax.set(xlabel="t [s]", ylabel="position error [deg]", title=f"{name} regulation")
    ax.legend()
    fig.savefig(path, dpi=150)


COMMITTED_AUDIT = "reports/claims_audit.csv"


def _computed_audit(args, root: Path):
    """The audit of ``args.variant`` from this folder's results, as the audit stage computes it
    (``pdnstudy_workflow.stages.audit.audit_of``), or (None, the missing tables) when the results are not there."""
    from pdnstudy.audit import load_claims, load_margins
    from pdnstudy.config import variant_config
    from pdnstudy.io import read_csv
    from pdnstudy_workflow.keys import stage_keys
    from pdnstudy_workflow.layout import audit_table_paths
    from pdnstudy_workflow.stages.audit import audit_of

    cfg = checked_config(root / args.config, *args.configfile)
    try:
        variant = variant_config(cfg, args.variant)
        keys = stage_keys(variant)
    except ConfigError as exc:
        raise UserError(str(exc)) from None
    missing = [str(root / p) for p in audit_table_paths(keys).values() if not (root / p).is_file()]
    if missing:
        return None, missing
    claims_path = root / args.claims
    if not claims_path.is_file():
        raise UserError(f"claims file not found: {claims_path}")
    margins_path = root / args.margins
    if not margins_path.is_file():
        raise UserError(f"margins file not found: {margins_path}")
    try:
        margins = load_margins(margins_path)
    except ValueError as exc:
        raise UserError(str(exc)) from None
    record = {"inputs": keys, "config": {"definitions": variant["definitions"]}}
    return audit_of(record, lambda p: read_csv(root / p), load_claims(claims_path), margins), []


def _audit_table(args):
    """(audit, where it comes from): this folder's results, else (the default reading, no config overrides) the
    committed ``reports/claims_audit.csv``, else a one-line error."""
    from pdnstudy.io import read_csv

    root = Path(args.root)
    audit, missing = _computed_audit(args, root)
    if audit is not None:
        return audit, f"computed from the results under {root / 'results'}"
    committed = root / COMMITTED_AUDIT
    asked_default = (args.variant == "default" and not args.configfile and args.config == DEFAULT_CONFIG
                     and args.claims == "data/claims.yaml" and args.margins == "data/margins.yaml")
    if asked_default and committed.is_file():  # the committed audit is the default config's, with its claims
        return read_csv(committed), f"read from the committed {COMMITTED_AUDIT} (no results in this folder)"
    raise UserError(f"no results to audit ({len(missing)} table(s) missing, e.g. {missing[0]}); "
                    "run `snakemake --cores 2` with this config first")


def _one_of(value: str, allowed, what: str) -> str:
    if value not in allowed:
        import difflib

        near = difflib.get_close_matches(value, list(allowed), n=5)
        hint = f"; did you mean {', '.join(near)}?" if near else f"; one of {', '.join(sorted(allowed))}"
        raise UserError(f"unknown {what} {value!r}{hint}")
    return value


def _cmd_audit(args) -> int:
    from pdnstudy.audit import KINDS, VERDICTS, counts_line
    from pdnstudy.audit.verdicts import FAMILY_VERDICTS

    audit, source = _audit_table(args)
    rows = audit
    if args.claim:
        _one_of(args.claim, set(audit["claim_id"]), "claim")
        r = audit[audit["claim_id"] == args.claim].iloc[0]
        print(f"{r['claim_id']}, {source}")
        for label, col in (("section", "section"), ("quantity", "quantity"), ("paper", "paper_value"),
                           ("ours", "reproduced_value"), ("unit", "unit"), ("relative difference", "rel_diff"),
                           ("margin", "margin"), ("verdict", "verdict"), ("family", "family"),
                           ("family verdict", "family_verdict"), ("role", "role"), ("cause", "cause"),
                           ("note", "note"), ("quote", "quote")):
            value = r.get(col, "")
            if isinstance(value, float) and value != value:  # NaN: nothing to show
                value = ""
            elif col == "rel_diff":
                value = f"{100 * float(value):+.3g} % of the paper's number"
            elif col == "margin":
                value = f"{float(value):.4g} {r.get('unit', '')}".rstrip()
            print(f"  {label:>19}: {value}")
        return 0
    if args.family:
        rows = rows[rows["family"] == _one_of(args.family, set(audit["family"]), "family")]
    if args.verdict:
        allowed = set(VERDICTS) | set(FAMILY_VERDICTS)
        v = _one_of(args.verdict, allowed, "verdict")
        rows = rows[(rows["verdict"] == v) | (rows.get("family_verdict", rows["verdict"]) == v)]
    width = {"claim_id": 28, "verdict": 22}
    print(f"claims audit, {source}; one claim in full: --claim ID")
    print(f"{'claim':<{width['claim_id']}} {'verdict':<{width['verdict']}} paper -> ours [unit]")
    for r in rows.itertuples():
        unit = f" [{r.unit}]" if isinstance(r.unit, str) and r.unit else ""
        print(f"{r.claim_id:<{width['claim_id']}} {r.verdict:<{width['verdict']}} "
              f"{r.paper_value} -> {r.reproduced_value}{unit}")
    if len(rows) == len(audit):
        print("\n".join(f"counts: {counts_line(audit, k)}" for k in KINDS))  # results, then each other kind
    else:
        print(f"{len(rows)} of {len(audit)} claims shown")
    return 0


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors (``pdnstudy: error: ...``), exit status 2."""

    def __init__(self, *args, **kwargs):
        kwargs.setdefault("allow_abbrev", False)  # `--claim` is never read as `--claims`
        super().__init__(*args, **kwargs)

    def error(self, message):
        self.exit(2, f"pdnstudy: error: {message} (see '{self.prog} --help')\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="pdnstudy", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    sim = sub.add_parser("simulate", help="simulate one regulation run and print its metrics")
    sim.add_argument("--controller", required=True, type=str.lower, choices=sorted(CONTROLLER_NAMES),
                     help="pd, tanh or pdn (any case: PD, Tanh, PDN as the pages write them)")
    sim.add_argument("--setpoint", required=True, nargs=2, type=float, metavar=("Q1", "Q2"), help="degrees")
    sim.add_argument("--config", default=DEFAULT_CONFIG)
    sim.add_argument("--configfile", action="append", default=[], help="merged over --config (repeatable)")
    sim.add_argument("--network", help="fitted gains (default: where the pipeline writes them for this config)")
    sim.add_argument("--horizon", type=float, help="seconds (default: regulation.horizon_s)")
    sim.add_argument("--plot", help="write a PNG of the errors here")
    sim.set_defaults(func=_cmd_simulate)
    aud = sub.add_parser("audit", help="print the claims verdicts from existing results (or the committed "
                                       "reports/claims_audit.csv)")
    aud.add_argument("--root", default=".", help="the project folder holding results/ and data/")
    aud.add_argument("--config", default=DEFAULT_CONFIG, help="relative to --root")
    aud.add_argument("--configfile", action="append", default=[], help="merged over --config (repeatable)")
    aud.add_argument("--variant", default="default")
    aud.add_argument("--claim", help="print this one claim in full: its numbers, unit, note and cause")
    aud.add_argument("--family", help="only this family's claims")
    aud.add_argument("--verdict", help="only claims with this verdict or family verdict (e.g. 'not reproduced')")
    aud.add_argument("--claims", default="data/claims.yaml", help="the claims file (data/claims.yaml)")
    aud.add_argument("--margins", default="data/margins.yaml", help="the relevance margins (data/margins.yaml)")
    aud.set_defaults(func=_cmd_audit)
    return parser


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except UserError as exc:
        print(f"pdnstudy: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())

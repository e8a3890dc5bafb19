"""Command-line tool for work outside the DAG.

``pdnstudy simulate --controller pdn --setpoint -40 120 [--plot out.png]``
prints the metrics of one regulation run; ``pdnstudy audit`` prints the
verdict table from the results an earlier ``snakemake`` run left behind.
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


def _cmd_audit(args) -> int:
    from pdnstudy.audit import KINDS, counts_line, load_claims, load_margins, run_audit
    from pdnstudy.audit.definitions import apply_definitions, claims_under
    from pdnstudy.config import variant_config
    from pdnstudy.io import read_csv
    from pdnstudy_workflow.keys import stage_keys
    from pdnstudy_workflow.layout import audit_table_paths

    root = Path(args.root)
    cfg = checked_config(root / args.config, *args.configfile)
    try:
        variant = variant_config(cfg, args.variant)
        keys = stage_keys(variant)
    except ConfigError as exc:
        raise UserError(str(exc)) from None
    paths = {k: root / v for k, v in audit_table_paths(keys).items()}
    missing = [str(p) for p in paths.values() if not p.is_file()]
    if missing:
        raise UserError(f"no results to audit ({len(missing)} table(s) missing, e.g. {missing[0]}); "
                        "run `snakemake --cores 2` with this config first")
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
    # the metric definitions the config names, as the audit stage reads them (pdnstudy.audit.definitions)
    tables = apply_definitions({k: read_csv(p) for k, p in paths.items()}, variant["definitions"])
    audit = run_audit(claims_under(load_claims(claims_path), variant["definitions"]), tables, margins)
    width = {"claim_id": 28, "verdict": 22}
    print(f"{'claim':<{width['claim_id']}} {'verdict':<{width['verdict']}} paper -> ours")
    for r in audit.itertuples():
        print(f"{r.claim_id:<{width['claim_id']}} {r.verdict:<{width['verdict']}} "
              f"{r.paper_value} -> {r.reproduced_value}")
    print("\n".join(f"counts: {counts_line(audit, k)}" for k in KINDS))  # results, then each other kind
    return 0


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors (``pdnstudy: error: ...``), exit status 2."""

    def error(self, message):
        self.exit(2, f"pdnstudy: error: {message} (see '{self.prog} --help')\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="pdnstudy", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    sim = sub.add_parser("simulate", help="simulate one regulation run and print its metrics")
    sim.add_argument("--controller", required=True, choices=sorted(CONTROLLER_NAMES))
    sim.add_argument("--setpoint", required=True, nargs=2, type=float, metavar=("Q1", "Q2"), help="degrees")
    sim.add_argument("--config", default=DEFAULT_CONFIG)
    sim.add_argument("--configfile", action="append", default=[], help="merged over --config (repeatable)")
    sim.add_argument("--network", help="fitted gains (default: where the pipeline writes them for this config)")
    sim.add_argument("--horizon", type=float, help="seconds (default: regulation.horizon_s)")
    sim.add_argument("--plot", help="write a PNG of the errors here")
    sim.set_defaults(func=_cmd_simulate)
    aud = sub.add_parser("audit", help="print the claims verdicts from existing results")
    aud.add_argument("--root", default=".", help="the project folder holding results/ and data/")
    aud.add_argument("--config", default=DEFAULT_CONFIG, help="relative to --root")
    aud.add_argument("--configfile", action="append", default=[], help="merged over --config (repeatable)")
    aud.add_argument("--variant", default="default")
    aud.add_argument("--claims", default="data/claims.yaml")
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

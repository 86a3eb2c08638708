"""``wavepilot experiment NAME``: run a registered experiment, print JSON or a table."""

from __future__ import annotations

import argparse

from tools.cli.common import add_output_args, emit
from tools.experiments.registry import load_all

__all__ = ["register"]


def register(sub: argparse._SubParsersAction) -> None:
    experiments = load_all()
    p = sub.add_parser("experiment", help="run one of the seed's experiments",
                       description="Experiments: " + ", ".join(
                           f"{n} ({e.help})" for n, e in sorted(experiments.items())))
    p.add_argument("name", choices=sorted(experiments), metavar="NAME",
                   help="one of: " + ", ".join(sorted(experiments)))
    add_output_args(p)
    p.set_defaults(func=run)


def _table(result) -> str:
    lines = [f"experiment {result.experiment}"]
    for r in result.runs:
        shown = ", ".join(f"{k}={_fmt(v)}" for k, v in r.metrics.items())
        lines.append(f"  {r.name}: {shown}")
    for k, v in result.notes.items():
        lines.append(f"  note {k}: {v}")
    return "\n".join(lines)


def _fmt(v) -> str:
    return f"{v:.4g}" if isinstance(v, float) else str(v)


def run(args: argparse.Namespace) -> int:
    exp = load_all()[args.name]
    result = exp.run()
    emit(args, result.as_dict(), _table(result))
    if args.plot:
        if exp.plot is None:
            raise ValueError(f"experiment {args.name} has no plot")
        exp.plot(result, args.plot)
    return 0

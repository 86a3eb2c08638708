"""Arguments shared by the S175 commands: ``--model``, ``--config``, limit overrides."""

from __future__ import annotations

import argparse
from pathlib import Path

from hal.params import replace_checked
from sim_bridge.s175.params import DEFAULT_CONFIG, S175Params, load_s175_params

__all__ = ["add_s175_args", "s175_params_from"]


def add_s175_args(parser: argparse.ArgumentParser,
                  models: tuple[str, ...] = ("s175",)) -> None:
    parser.add_argument("--model", choices=list(models), default="s175", help="ship model")
    parser.add_argument("--config", type=Path, default=DEFAULT_CONFIG,
                        help="S175 parameter file (default: config/s175.toml)")
    parser.add_argument("--delta-max-deg", type=float, default=None,
                        help="override the rudder saturation [deg]")
    parser.add_argument("--delta-rate-max-degps", type=float, default=None,
                        help="override the rudder rate limit [deg/s]")


def s175_params_from(args: argparse.Namespace) -> S175Params:
    params = load_s175_params(args.config)
    overrides = {}
    if args.delta_max_deg is not None:
        overrides["delta_max_deg"] = args.delta_max_deg
    if args.delta_rate_max_degps is not None:
        overrides["delta_rate_max_degps"] = args.delta_rate_max_degps
    return replace_checked(params, "command line", **overrides) if overrides else params

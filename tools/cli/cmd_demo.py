"""``wavepilot demo``: the S175 calm-water demo (20 deg turning circle and 10/10 zigzag)."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from sim_bridge.s175.params import load_s175_params
from tools.cli.cmd_maneuver import plot_turn, plot_zigzag
from tools.cli.common import emit
from tools.maneuvers import turning_circle, zigzag

__all__ = ["register"]


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("demo", help="S175 demo: 20 deg turning circle and 10/10 zigzag")
    p.add_argument("--out", type=Path, default=Path("out"), help="folder for the PNG plots")
    p.add_argument("--json", action="store_true", help="print machine-readable JSON")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    params = load_s175_params()
    n = 66.8523
    turn = turning_circle(params, u0_mps=7.0, n_rpm=n, rudder_rad=math.radians(20.0))
    zz = zigzag(params, u0_mps=7.0, n_rpm=n, rudder_rad=math.radians(10.0),
                heading_rad=math.radians(10.0))
    args.out.mkdir(parents=True, exist_ok=True)
    turn_png, zz_png = args.out / "s175_turn20.png", args.out / "s175_zigzag10.png"
    plot_turn([(20.0, turn)], turn_png)
    plot_zigzag(zz, 10.0, 10.0, zz_png)
    m = turn.metrics()
    text = (
        "S175 in calm water, 7 m/s approach, shaft 66.85 rpm\n"
        f"  20 deg turn: advance {m['advance_m']:.0f} m, transfer {m['transfer_m']:.0f} m, "
        f"tactical diameter {m['tactical_diameter_m']:.0f} m, steady u {m['steady_u_mps']:.2f} "
        f"m/s, r {m['steady_r_radps']:.4f} rad/s, heel {m['steady_phi_deg']:.2f} deg "
        f"(max {m['max_phi_deg']:.2f})\n"
        f"  10/10 zigzag: first overshoots {', '.join(f'{o:.2f}' for o in zz.overshoot_deg[:2])}"
        " deg\n"
        f"  plots: {turn_png}, {zz_png}")
    emit(args, {"turn": m, "zigzag": zz.metrics(), "plots": [str(turn_png), str(zz_png)]}, text)
    return 0

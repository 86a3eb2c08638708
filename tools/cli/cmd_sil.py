"""``wavepilot sil``: the onboard loop against the simulated boat (lock-step or real time)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from firmware_py.config import DEFAULT_ONBOARD_CONFIG
from sim_bridge.boat.params import DEFAULT_SIM_CONFIG
from tools.cli.common import emit
from tools.telemetry.scenarios import DEFAULT_SCENARIOS, load_scenario, scenario_names

__all__ = ["register"]


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("sil", help="software in the loop: onboard loop + simulated boat",
                       description="Run the onboard loop (1 kHz inner loops, path follower, "
                                   "modes, failsafes, telemetry) against the sim HAL.")
    p.add_argument("--scenario", default="line",
                   help=f"scenario name ({', '.join(scenario_names())})")
    p.add_argument("--duration", type=float, default=None,
                   help="boat seconds to run (default: the scenario's)")
    p.add_argument("--log", type=Path, default=None, help="write the onboard log (.wplog)")
    p.add_argument("--realtime", action="store_true",
                   help="wall-clock mode: SCHED_FIFO etc. where permitted, log writer and "
                        "follower in their own processes")
    p.add_argument("--no-rt-setup", action="store_true",
                   help="with --realtime: skip SCHED_FIFO/mlockall/gc.freeze")
    p.add_argument("--scenarios", type=Path, default=DEFAULT_SCENARIOS, help="scenario file")
    p.add_argument("--onboard-config", type=Path, default=DEFAULT_ONBOARD_CONFIG)
    p.add_argument("--sim-config", type=Path, default=DEFAULT_SIM_CONFIG)
    p.add_argument("--follower", default=None,
                   help="path follower to run (firmware_py.main.FOLLOWERS: fdbs, mpc); "
                        "default: the onboard config's")
    p.add_argument("--json", action="store_true", help="print machine-readable JSON")
    p.set_defaults(func=run)


def _text(s: dict) -> str:
    def num(v, fmt):
        return "n/a" if v is None else format(v, fmt)

    lines = [f"SIL {s['scenario']}: {s['duration_s']:g} s boat time, {s['ticks']} ticks, "
             f"{s['overruns']} overruns, {num(s['speed_x_realtime'], '.1f')}x real time",
             f"  cross-track (truth): t_con {num(s['t_con_s'], '.2f')} s, "
             f"rms {num(s['xte_rms_m'], '.4f')} m, final {num(s['xte_final_m'], '.4f')} m; "
             f"largest rudder {s['rudder_max_deg']:.1f} deg; final mode {s['final_mode']}"]
    lines += [f"  {m['t_s']:8.3f} s  mode {m['from']} -> {m['to']}: {m['reason']}"
              for m in s["modes"]]
    lines += [f"  {f['t_s']:8.3f} s  failsafe {f['kind']}: {f['action']}"
              for f in s["failsafes"]]
    lines += [f"  {r['t_s']:8.3f} s  {r['reason']}" for r in s["refusals"]]
    if s["log"]:
        lines.append(f"  log: {s['log']}")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    from tools.telemetry.sil import run_sil

    scenario = load_scenario(args.scenario, args.scenarios, args.onboard_config)
    if args.duration is not None and not args.duration > 0:
        raise ValueError(f"--duration must be positive, got {args.duration}")
    res = run_sil(scenario, duration_s=args.duration, log_path=args.log,
                  realtime=args.realtime, onboard_config=args.onboard_config,
                  sim_config=args.sim_config, rt_setup=not args.no_rt_setup,
                  follower=args.follower)
    for w in res.summary["warnings"]:
        print(f"wavepilot sil: warning: {w}", file=sys.stderr)
    emit(args, res.summary, _text(res.summary))
    return 0

"""``wavepilot analyze steady-state``: the mean offset of FDBS in waves, (3.53)-(3.55).

Prints the analysis beside the offset measured in the wave simulation and the seed's
(3.56)-(3.58). ``--heading-deg`` is the wave heading beta as everywhere in this project
(docs/waves.md: 90 deg = beam sea from port, pushing to starboard); the seed's Sec. 3.6 case
drifts to port, i.e. beta = 270 deg here, so at 90 deg the signs are the seed's mirrored.
"""

from __future__ import annotations

import argparse
import math

from firmware_py.control.laws import FdbsGainParams, check_speed_condition
from tools.cli.common import add_output_args, emit

__all__ = ["register"]

KEYS = ("e0_m", "psi_tilde0_deg", "v0_mps")


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("analyze", help="analyses of the path followers")
    kinds = p.add_subparsers(dest="analysis", required=True, metavar="ANALYSIS")
    s = kinds.add_parser("steady-state", help="mean FDBS offset in waves, (3.53)-(3.55)",
                         description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    s.add_argument("--gains", required=True, metavar="C1,C2,C3,P2",
                   help="FDBS gains, e.g. 0.0033,0.1,0.1,1e11 (gain set 1)")
    s.add_argument("--heading-deg", type=float, default=90.0,
                   help="wave heading beta relative to the path [deg] (default 90)")
    s.add_argument("--speed", type=float, default=10.0, help="surge speed u [m/s]")
    s.add_argument("--model", choices=("4dof", "2dof", "seed-2dof"), default="4dof",
                   help="4dof: with the roll row and heel (default); 2dof: (3.53)-(3.55) as "
                        "printed; seed-2dof: with the 7 m/s coefficients like the seed")
    s.add_argument("--duration", type=float, default=2000.0,
                   help="wave simulation length [s]; means over t >= 1000 s (0: no simulation)")
    s.add_argument("--seed", type=int, default=1, help="wave realisation seed")
    add_output_args(s, plot=False)
    s.set_defaults(func=run)


def _gains(text: str) -> FdbsGainParams:
    try:
        vals = [float(v) for v in text.split(",")]
    except ValueError:
        raise ValueError(f"--gains: expected four numbers c1,c2,c3,p2, got {text!r}") from None
    if len(vals) != 4 or not all(math.isfinite(v) and v > 0 for v in vals):
        raise ValueError(f"--gains: expected four positive numbers c1,c2,c3,p2, got {text!r}")
    return FdbsGainParams(*vals)


def _pick(d: dict) -> dict:
    return {k: d[k] for k in KEYS}


def _relative_error(a: dict, b: dict) -> dict:
    return {k: abs(a[k] - b[k]) / abs(b[k]) if b[k] else None for k in KEYS}


def run(args: argparse.Namespace) -> int:
    from tools.experiments.exp_fdbs_waves import (
        MODELS,
        SEED_OFFSET,
        simulate_offset,
        steady_state_offset,
    )

    gains = _gains(args.gains)
    if not 1.0 <= args.speed <= 12.0:
        raise ValueError(f"--speed {args.speed} m/s is outside [1, 12] m/s")
    if not (math.isfinite(args.duration) and 0.0 <= args.duration <= 2e4):
        raise ValueError(f"--duration {args.duration} s is outside [0, 20000] s")
    check_speed_condition("--gains", gains, args.speed)
    beta = math.radians(args.heading_deg)
    by_model = {m: steady_state_offset(gains, beta, u_mps=args.speed, model=m).as_dict()
                for m in MODELS}
    main = by_model[args.model]
    payload = {**_pick(main), "phi0_deg": main["phi0_deg"], "delta0_deg": main["delta0_deg"],
               "model": args.model, "heading_deg": args.heading_deg, "speed_mps": args.speed,
               "gains": {"c1": gains.c1_1pm, "c2": gains.c2_1ps, "c3": gains.c3_1ps,
                         "p2": gains.p2_m2s2},
               "by_model": {m: _pick(v) for m, v in by_model.items()},
               "seed": {**SEED_OFFSET, "note": "the seed's beam sea drifts to port: "
                        "beta = 270 deg here"}}
    if args.duration > 0:
        if args.speed != 10.0:
            raise ValueError("the wave simulation runs at 10 m/s (use --duration 0 otherwise)")
        sim = simulate_offset(gains, beta, duration_s=args.duration, seed=args.seed).as_dict()
        payload["simulated"] = {**_pick(sim), "phi0_deg": sim["phi0_deg"],
                                "duration_s": args.duration, "seed": args.seed}
        payload["relative_error_vs_simulated"] = _relative_error(main, sim)
    emit(args, payload, _text(payload))
    return 0


def _text(p: dict) -> str:
    rows = [("analysis (" + p["model"] + ")", p)]
    rows += [(f"  {m}", v) for m, v in p["by_model"].items() if m != p["model"]]
    if "simulated" in p:
        rows.append(("simulated", p["simulated"]))
    rows.append(("seed (3.56)-(3.58)", p["seed"]))
    lines = [f"FDBS steady state in waves, beta = {p['heading_deg']:g} deg, "
             f"u = {p['speed_mps']:g} m/s",
             f"{'':<22}{'e0 [m]':>10}{'psi0 [deg]':>12}{'v0 [m/s]':>10}"]
    for name, v in rows:
        lines.append(f"{name:<22}{v['e0_m']:>10.2f}{v['psi_tilde0_deg']:>12.2f}"
                     f"{v['v0_mps']:>10.3f}")
    if "relative_error_vs_simulated" in p:
        err = ", ".join(f"{k} {100 * v:.1f} %" for k, v in
                        p["relative_error_vs_simulated"].items() if v is not None)
        lines.append(f"analysis vs simulation: {err}")
    lines.append(f"note: {p['seed']['note']}" + (
        "" if p["heading_deg"] % 360.0 == 270.0 else
        f"; this run has beta = {p['heading_deg']:g} deg: compare magnitudes, not signs"))
    return "\n".join(lines)

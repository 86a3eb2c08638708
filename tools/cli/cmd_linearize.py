"""``wavepilot linearize``: equilibrium and linear models (2.25)-(2.29), (4.1)-(4.3)."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from tools.cli.common import add_output_args, emit
from tools.cli.s175_args import add_s175_args, s175_params_from
from tools.linearize import find_equilibrium, linearize

__all__ = ["register"]


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("linearize", help="equilibrium and linear model of the S175",
                       description="Find a straight-run or steady-turn equilibrium and print "
                                   "the linear models (2.25)-(2.29) and (4.1)-(4.3).")
    add_s175_args(p, models=("s175", "model-boat"))
    p.add_argument("--u", type=float, default=7.0, help="approach speed u [m/s] (with --trim)")
    p.add_argument("--delta-deg", type=float, default=0.0, help="rudder angle [deg]; non-zero "
                   "gives the steady turn")
    shaft = p.add_mutually_exclusive_group()
    shaft.add_argument("--trim", action="store_true",
                       help="shaft speed that keeps u steady straight ahead (default)")
    shaft.add_argument("--n-rpm", type=float, default=None, help="fix the shaft speed [rpm]")
    p.add_argument("--no-sway-in-e", action="store_true",
                   help="drop v from e_dot in A6, as the printed (4.3) does")
    p.add_argument("--write-config", type=Path, default=None, metavar="FILE",
                   help="write the MPC's linear models M1/M2/M3 (Table 4.2: delta_0 = 0, "
                        "+15, -15 deg) and r_c (4.15) at this shaft speed as TOML table "
                        "speed_<u>mps in FILE (other speeds' tables are kept)")
    add_output_args(p, plot=False)
    p.set_defaults(func=run)


def _fmt(mat: np.ndarray) -> str:
    return "\n".join("  " + " ".join(f"{v: .5g}".rjust(12) for v in row) for row in mat)


def _write_config(args: argparse.Namespace, params) -> int:
    from tools.codegen.model_config import model_set, model_set_table, write_model_config

    models = model_set(params, args.u, sway_in_e=not args.no_sway_in_e, n_rpm=args.n_rpm)
    table = model_set_table(models.u_ref_mps if args.n_rpm else args.u)
    header = ("S175 linear models for the MPC (Table 4.2), one table per approach speed, "
              "written by\n  wavepilot linearize --u <speed> --write-config <this file>\n"
              "States (e, psi_tilde, v, r, p, phi), inputs (delta [rad], n [rpm]), SI; "
              "declared in\nfirmware_py/control/mpc/params.py (ModelSetParams).")
    write_model_config(args.write_config, table, models, header)
    text = (f"wrote [{table}] (M1, M2, M3; n = {models.n_ref_rpm:.4f} rpm, "
            f"r_c = {models.r_c_radps:.5f} rad/s) to {args.write_config}")
    emit(args, {"file": str(args.write_config), "table": table,
                "n_ref_rpm": models.n_ref_rpm, "r_c_radps": models.r_c_radps}, text)
    return 0


def _run_boat(args: argparse.Namespace) -> int:
    from sim_bridge.model_boat.params import load_model_boat_params
    from tools.boat_linear import boat_model_set
    from tools.codegen.model_config import model_set_table, write_model_config

    config = None if args.config.name == "s175.toml" else args.config
    params = load_model_boat_params(config) if config else load_model_boat_params()
    models = boat_model_set(params, args.u)
    lin = models.m1
    if args.write_config is not None:
        table = model_set_table(args.u)
        header = ("Model-boat linear model for the MPC ((2.23)-(2.24) in the form (4.3); no roll),"
                  " written by\n  wavepilot linearize --model model-boat --u <speed> "
                  "--write-config <this file>\nDeclared in firmware_py/control/mpc/params.py "
                  "(ModelSetParams).")
        write_model_config(args.write_config, table, models, header)
        emit(args, {"file": str(args.write_config), "table": table,
                    "n_ref_rpm": models.n_ref_rpm}, f"wrote [{table}] to {args.write_config}")
        return 0
    a = np.array(lin.a6)[2:4, 2:4]
    b = np.array(lin.b6)[2:4, :1]
    payload = {"equilibrium": {"u_mps": lin.u_mps, "v_mps": 0.0, "r_radps": 0.0,
                               "phi_rad": 0.0, "n_rpm": lin.n_rpm, "delta_rad": 0.0},
               "states": ["v", "r"], "inputs": ["delta"], "A": a.tolist(), "B": b.tolist(),
               "A6": [list(r) for r in lin.a6], "B6": [list(r) for r in lin.b6]}
    text = (f"model boat at u={lin.u_mps:.3f} m/s, propellers {lin.n_rpm:.1f} rpm\n"
            f"A (v, r):\n{_fmt(a)}\nB (delta [rad], both rudders):\n{_fmt(b)}")
    emit(args, payload, text)
    return 0


def run(args: argparse.Namespace) -> int:
    if args.model == "model-boat":
        return _run_boat(args)
    params = s175_params_from(args)
    if args.write_config is not None:
        return _write_config(args, params)
    delta = math.radians(args.delta_deg)
    eq = find_equilibrium(params, delta_rad=delta, u_mps=None if args.n_rpm else args.u,
                          n_rpm=args.n_rpm)
    lin = linearize(params, eq, sway_in_e=not args.no_sway_in_e)
    e = eq
    text = (f"equilibrium: u={e.u_mps:.4f} m/s v={e.v_mps:.4f} m/s r={e.r_radps:.5f} rad/s "
            f"phi={math.degrees(e.phi_rad):.3f} deg n={e.n_rpm:.4f} rpm "
            f"delta={math.degrees(e.delta_rad):.2f} deg\n"
            f"A (v, r, p, phi):\n{_fmt(lin.A)}\nB (delta [rad], n [rpm]):\n{_fmt(lin.B)}")
    emit(args, lin.as_dict(), text)
    return 0

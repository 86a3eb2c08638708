"""``wavepilot maneuver turn|zigzag``: standard manoeuvres on the S175 in calm water."""

from __future__ import annotations

import argparse
import math

from sim_bridge.s175.params import S175Params
from tools.cli.common import add_output_args, emit, new_figure, save_figure
from tools.cli.s175_args import add_s175_args, s175_params_from
from tools.maneuvers import turning_circle, zigzag

__all__ = ["register", "zigzag_title"]


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("maneuver", help="turning circle and zigzag on the S175")
    kinds = p.add_subparsers(dest="kind", required=True, metavar="KIND")
    for kind in ("turn", "zigzag"):
        k = kinds.add_parser(kind, help=f"{kind} manoeuvre")
        add_s175_args(k)
        k.add_argument("--u0", type=float, default=7.0, help="approach speed [m/s]")
        k.add_argument("--n-rpm", type=float, default=66.8523, help="shaft speed held [rpm]")
        k.add_argument("--rudder-deg", type=float, default=20.0 if kind == "turn" else 10.0,
                       help="rudder angle [deg]")
        if kind == "zigzag":
            k.add_argument("--heading-deg", type=float, default=10.0,
                           help="check heading for the rudder switch [deg]")
        k.add_argument("--duration", type=float, default=600.0, help="simulated time [s]")
        k.add_argument("--dt", type=float, default=0.1, help="RK4 step [s]")
        add_output_args(k)
        k.set_defaults(func=run_turn if kind == "turn" else run_zigzag)


def _check(args: argparse.Namespace) -> S175Params:
    """Validate the run arguments; return the S175 parameters (limits overridden)."""
    if not (args.duration > 0 and args.dt > 0 and args.dt <= args.duration):
        raise ValueError(f"need 0 < dt <= duration, got dt={args.dt}, duration={args.duration}")
    params = s175_params_from(args)
    limit = math.degrees(params.delta_max_rad)
    if not abs(args.rudder_deg) <= limit + 1e-9:
        raise ValueError(f"--rudder-deg {args.rudder_deg:g} exceeds delta_max {limit:g} deg "
                         f"(from {args.config} or --delta-max-deg); the steering gear would "
                         "saturate it")
    return params


def run_turn(args: argparse.Namespace) -> int:
    params = _check(args)
    res = turning_circle(params, u0_mps=args.u0, n_rpm=args.n_rpm,
                         rudder_rad=math.radians(args.rudder_deg), duration_s=args.duration,
                         dt=args.dt)
    m = res.metrics()
    text = (f"turning circle, rudder {args.rudder_deg:g} deg from {args.u0:g} m/s:\n"
            f"  advance {m['advance_m']:.1f} m, transfer {m['transfer_m']:.1f} m, "
            f"tactical diameter {m['tactical_diameter_m']:.1f} m\n"
            f"  steady u {m['steady_u_mps']:.3f} m/s, r {m['steady_r_radps']:.5f} rad/s, "
            f"heel {m['steady_phi_deg']:.2f} deg (largest transient {m['max_phi_deg']:.2f} deg)")
    if not m["steady"]:
        text += ("\n  WARNING: not steady in the last 100 s (yaw rate varies by >= 2 % of its "
                 "mean or the heading turned <= 360 deg): the steady_* values are transients; "
                 "run longer (--duration)")
    emit(args, {"maneuver": "turn", "rudder_deg": args.rudder_deg, **m}, text)
    if args.plot:
        plot_turn([(args.rudder_deg, res)], args.plot)
    return 0


def run_zigzag(args: argparse.Namespace) -> int:
    params = _check(args)
    res = zigzag(params, u0_mps=args.u0, n_rpm=args.n_rpm,
                 rudder_rad=math.radians(args.rudder_deg),
                 heading_rad=math.radians(args.heading_deg), duration_s=args.duration, dt=args.dt)
    text = (f"zigzag {args.rudder_deg:g}/{args.heading_deg:g}: overshoots "
            + ", ".join(f"{o:.2f}" for o in res.overshoot_deg) + " deg; switches at "
            + ", ".join(f"{t:.1f}" for t in res.switch_times_s) + " s")
    emit(args, {"maneuver": "zigzag", "rudder_deg": args.rudder_deg,
                "heading_deg": args.heading_deg, **res.metrics()}, text)
    if args.plot:
        plot_zigzag(res, args.rudder_deg, args.heading_deg, args.plot)
    return 0


def zigzag_title(rudder_deg: float, heading_deg: float) -> str:
    """ "zigzag 20/10": rudder angle / check heading, ITTC style."""
    return f"zigzag {rudder_deg:g}/{heading_deg:g}"


def plot_turn(runs, path) -> None:
    fig, ax = new_figure(2, 2, size=(10, 7))
    for deg, res in runs:
        tr = res.trajectory
        ax[0][0].plot(tr.x[:, 4], tr.x[:, 3], label=f"{deg:g} deg")
        ax[0][1].plot(tr.t, tr.x[:, 0])
        ax[1][0].plot(tr.t, tr.x[:, 2])
        ax[1][1].plot(tr.t, [math.degrees(v) for v in tr.x[:, 7]])
    ax[0][0].set(xlabel="y [m]", ylabel="x [m]", title="track", aspect="equal")
    ax[0][0].legend(fontsize=8)
    ax[0][1].set(xlabel="t [s]", ylabel="u [m/s]", title="surge speed")
    ax[1][0].set(xlabel="t [s]", ylabel="r [rad/s]", title="yaw rate")
    ax[1][1].set(xlabel="t [s]", ylabel="phi [deg]", title="roll")
    save_figure(fig, path)


def plot_zigzag(res, rudder_deg: float, heading_deg: float, path) -> None:
    fig, ax = new_figure(1, 1, size=(9, 4))
    tr = res.trajectory
    ax[0][0].plot(tr.t, [math.degrees(v) for v in tr.x[:, 5]], label="heading psi")
    ax[0][0].plot(tr.t, [math.degrees(v) for v in tr.x[:, 8]], label="rudder delta")
    ax[0][0].set(xlabel="t [s]", ylabel="[deg]", title=zigzag_title(rudder_deg, heading_deg))
    ax[0][0].legend()
    save_figure(fig, path)

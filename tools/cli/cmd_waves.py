"""``wavepilot waves loads|roll``: wave loads on the S175 and its free roll (Figs 2.4, 5.4)."""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys
from pathlib import Path

from hal.params import replace_checked
from sim_bridge.waves.field import WaveField
from sim_bridge.waves.free_roll import free_roll
from sim_bridge.waves.params import DEFAULT_CONFIG, WaveParams, load_wave_params
from sim_bridge.waves.rao import DOFS, load_force_raos
from sim_bridge.waves.series import expected_statistics, load_series, load_statistics
from tools.cli.common import add_output_args, emit, new_figure, save_figure

__all__ = ["register"]

_UNITS = {"surge": "N", "sway": "N", "roll": "N m", "yaw": "N m"}


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("waves", help="irregular-sea loads and free roll of the S175")
    kinds = p.add_subparsers(dest="kind", required=True, metavar="KIND")
    loads = kinds.add_parser("loads", help="statistics of the wave loads on a straight run")
    roll = kinds.add_parser("roll", help="free roll with the rudder at zero (Figure 5.4)")
    for k, duration in ((loads, 600.0), (roll, 1000.0)):
        _add_sea_args(k, duration)
        add_output_args(k)
    roll.add_argument("--drift", action="store_true",
                      help="include the mean drift (the unsteered ship then turns away)")
    loads.set_defaults(func=run_loads)
    roll.set_defaults(func=run_roll)


def _add_sea_args(p: argparse.ArgumentParser, duration: float) -> None:
    p.add_argument("--config", type=Path, default=DEFAULT_CONFIG,
                   help="wave parameter file (default: config/waves.toml)")
    p.add_argument("--heading-deg", type=float, default=90.0,
                   help="relative wave heading beta: 0 following, 90 beam, 180 head [deg]")
    p.add_argument("--speed", type=float, default=10.0, help="ship surge speed [m/s]")
    p.add_argument("--duration", type=float, default=duration, help="simulated time [s]")
    p.add_argument("--dt", type=float, default=0.1, help="sample / RK4 step [s]")
    p.add_argument("--hs", type=float, default=None, help="significant wave height [m]")
    p.add_argument("--tp", type=float, default=None, help="peak period [s]")
    p.add_argument("--gamma", type=float, default=None, help="JONSWAP peak factor")
    p.add_argument("--spreading", default=None,
                   help="long-crested | cos-n | cos-2s (exponents from the config)")
    p.add_argument("--components", type=int, default=None, help="number of wave components")
    p.add_argument("--seed", type=int, default=None, help="random seed of the sea")


def _wave_params(args: argparse.Namespace) -> WaveParams:
    params = load_wave_params(args.config)
    flags = {"hs_m": args.hs, "tp_s": args.tp, "gamma": args.gamma,
             "spreading": args.spreading, "components": args.components, "seed": args.seed,
             "heading_deg": args.heading_deg}  # ship heading 0: theta_wave = beta
    overrides = {k: v for k, v in flags.items() if v is not None}
    sea = replace_checked(params.sea, "command line", **overrides)
    if not (args.duration > 0 and 0 < args.dt <= args.duration):
        raise ValueError(f"need 0 < dt <= duration, got dt={args.dt}, duration={args.duration}")
    if not args.speed > 0:
        raise ValueError(f"--speed must be positive, got {args.speed}")
    return dataclasses.replace(params, sea=sea)


def _rao_speed(args: argparse.Namespace, params: WaveParams) -> float:
    """The speed the RAOs (and the drift fit) are evaluated at; warns on stderr if clamped."""
    lp = params.loads
    grid = load_force_raos(lp.roll_arm_m, lp.yaw_arm_m).speed_mps
    lo, hi = float(grid[0]), float(grid[-1])
    used = min(max(args.speed, lo), hi)
    if used != args.speed and lp.speed_outside_grid == "clamp":
        sys.stderr.write(f"wavepilot waves: warning: --speed {args.speed:g} m/s is outside the "
                         f"RAO speed grid [{lo:g}, {hi:.5g}] m/s; the wave loads use "
                         f"{used:.5g} m/s (rao_speed_mps)\n")
    return used


def run_loads(args: argparse.Namespace) -> int:
    params = _wave_params(args)
    rao_speed = _rao_speed(args, params)
    # no dynamics here, so no ramp-in: the statistics cover the whole record
    field = WaveField(dataclasses.replace(params, loads=dataclasses.replace(params.loads,
                                                                             ramp_s=0.0)))
    series = load_series(field, args.speed, 0.0, args.duration, args.dt)
    stats = load_statistics(series)
    expected = expected_statistics(field, args.speed, 0.0)
    lines = [f"wave loads, beta {args.heading_deg:g} deg, {args.speed:g} m/s, "
             f"{args.duration:g} s ({params.sea.spreading}, Hs {params.sea.hs_m:g} m, "
             f"Tp {params.sea.tp_s:g} s, {params.sea.components} components, seed "
             f"{params.sea.seed}):"]
    for name in DOFS:
        s, e = stats[name], expected[name]
        lines.append(f"  {name:<5} mean {s.mean:11.4g}  std {s.std:10.4g} (expected "
                     f"{e.std:10.4g})  max|f| {s.max:10.4g} {_UNITS[name]:<4} "
                     f"omega_e {s.encounter_freq_radps:.3f} rad/s (expected "
                     f"{e.encounter_freq_radps:.3f})")
    if rao_speed != args.speed:
        lines.insert(1, f"  (RAOs and drift evaluated at {rao_speed:.5g} m/s, the grid's edge)")
    emit(args, {**{name: stats[name].as_dict() for name in DOFS}, "speed_mps": args.speed,
                "rao_speed_mps": rao_speed}, "\n".join(lines))
    if args.plot:
        _plot_loads(series, args.heading_deg, args.plot)
    return 0


def run_roll(args: argparse.Namespace) -> int:
    params = _wave_params(args)
    rao_speed = _rao_speed(args, params)
    res = free_roll(params, speed_mps=args.speed, beta_rad=params.sea.heading_rad,
                    duration_s=args.duration, dt_s=args.dt, include_drift=args.drift)
    payload = {
        "roll_max_deg": math.degrees(res.roll_max_rad),
        "roll_std_deg": math.degrees(res.roll_std_rad),
        "roll_mean_deg": math.degrees(res.roll_mean_rad),
        "heading_change_deg": math.degrees(res.heading_change_rad),
        "beta_deg": args.heading_deg, "speed_mps": args.speed, "rao_speed_mps": rao_speed,
        "n_rpm": res.n_rpm,
        "drift": bool(args.drift), "duration_s": args.duration,
    }
    text = (f"free roll, rudder 0, beta {args.heading_deg:g} deg, {args.speed:g} m/s "
            f"({res.n_rpm:.2f} rpm), {args.duration:g} s, drift "
            f"{'on' if args.drift else 'off'}:\n"
            f"  max |phi| {payload['roll_max_deg']:.2f} deg, std "
            f"{payload['roll_std_deg']:.2f} deg, mean {payload['roll_mean_deg']:.2f} deg; "
            f"heading wandered up to {payload['heading_change_deg']:.1f} deg")
    emit(args, payload, text)
    if args.plot:
        fig, ax = new_figure(2, 1, size=(10, 6))
        ax[0][0].plot(res.t_s, [math.degrees(v) for v in res.phi_rad], lw=0.7)
        ax[0][0].set(xlabel="t [s]", ylabel="phi [deg]",
                     title=f"free roll, beta {args.heading_deg:g} deg (Figure 5.4)")
        ax[1][0].plot(res.t_s, [math.degrees(v) for v in res.psi_rad], lw=0.7)
        ax[1][0].set(xlabel="t [s]", ylabel="psi [deg]", title="heading")
        save_figure(fig, args.plot)
    return 0


def _plot_loads(series, heading_deg: float, path: Path) -> None:
    fig, ax = new_figure(5, 1, size=(10, 11))
    ax[0][0].plot(series.t_s, series.elevation_m, lw=0.6)
    ax[0][0].set(ylabel="eta [m]", title=f"wave loads, beta {heading_deg:g} deg (Figure 2.4)")
    for j, name in enumerate(DOFS):
        ax[j + 1][0].plot(series.t_s, series.loads[:, j], lw=0.6)
        ax[j + 1][0].set(ylabel=f"{name} [{_UNITS[name]}]")
    ax[4][0].set(xlabel="t [s]")
    save_figure(fig, path)

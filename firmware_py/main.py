"""The single composition root of the onboard software.

``open_onboard`` reads ``config/onboard.toml``, opens the HAL backend *by name* through
``hal.registry`` (so firmware never imports the simulator), builds the path, the follower
(by name from ``FOLLOWERS``), its runner, the telemetry sink and the loop. ``main`` is the
boat's entry point (``python -m firmware_py.main``, the systemd unit in docs/deploy/): it
starts the child processes, then takes the real-time settings, then runs until SIGTERM.
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import math
import signal
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path as FsPath
from typing import Any

from firmware_py.config import (
    DEFAULT_ONBOARD_CONFIG,
    MissionParams,
    OnboardParams,
    load_mission,
    load_onboard_params,
)
from firmware_py.control.base import PathFollower
from firmware_py.control.fdbs import FdbsFollower, FdbsParams
from firmware_py.follower_runner import InlineRunner, ProcessRunner
from firmware_py.guidance.base import Path
from firmware_py.guidance.straight import StraightLine
from firmware_py.guidance.waypoints import WaypointPath
from firmware_py.loop import OnboardLoop
from firmware_py.rt import RtReport, setup_realtime, undo_realtime
from firmware_py.telemetry.record import SAMPLE_FIELDS, VERSION
from firmware_py.telemetry.sink import TelemetrySink
from hal.base import Hal, HalError
from hal.params import load_toml, param, to_mapping
from hal.registry import open_hal
from hal.types import ActuatorCmd

__all__ = ["FOLLOWERS", "MpcFollowerRef", "Onboard", "build_follower", "build_path",
           "log_header", "main", "open_onboard"]


@dataclass(frozen=True, slots=True)
class MpcFollowerRef:
    """``[mpc_follower]`` of the onboard config: which MPC profile the boat runs."""

    profile: str = param("mpc_model_boat.toml", "-", None,
                         "MPC profile file (relative to the onboard config), e.g. "
                         "config/mpc_model_boat.toml")


def _fdbs(config_path: str | FsPath) -> PathFollower:
    return FdbsFollower(load_toml(FdbsParams, config_path, "fdbs"))


def _mpc(config_path: str | FsPath) -> PathFollower:
    """The MPC of ``[mpc_follower] profile``, with the ``[fdbs]`` follower as its fallback."""
    from firmware_py.control.mpc.follower import MpcPathFollower  # scipy/osqp: only if used
    from firmware_py.control.mpc.params import load_mpc_config

    ref = load_toml(MpcFollowerRef, config_path, "mpc_follower")
    profile = FsPath(ref.profile)
    if not profile.is_absolute():
        profile = FsPath(config_path).parent / profile
    config = load_mpc_config(profile)
    fdbs = load_toml(FdbsParams, config_path, "fdbs")
    fallback = FdbsFollower(dataclasses.replace(fdbs, period_s=config.params.ts_s))
    return MpcPathFollower(config, fallback=fallback)


# follower name -> builder(onboard config path); each reads its own tables of that file
FOLLOWERS: dict[str, Callable[[str | FsPath], PathFollower]] = {"fdbs": _fdbs, "mpc": _mpc}


def build_follower(name: str, config_path: str | FsPath) -> PathFollower:
    """The follower ``name``, built from its tables of the onboard config."""
    if name not in FOLLOWERS:
        raise ValueError(f"unknown follower {name!r} (known: {', '.join(sorted(FOLLOWERS))})")
    return FOLLOWERS[name](config_path)


def build_path(m: MissionParams) -> Path:
    if m.path == "line":
        return StraightLine(m.line_x0_m, m.line_y0_m, m.line_chi_rad)
    return WaypointPath(m.waypoints_m, m.acceptance_radius_m)


def path_geometry(m: MissionParams) -> dict[str, Any]:
    if m.path == "line":
        return {"kind": "line", "x0_m": m.line_x0_m, "y0_m": m.line_y0_m,
                "chi_deg": math.degrees(m.line_chi_rad)}
    return {"kind": "waypoints", "points_m": [list(p) for p in m.waypoints_m],
            "acceptance_radius_m": m.acceptance_radius_m}


def log_header(params: OnboardParams, mission: MissionParams, follower: PathFollower,
               extra: dict[str, Any] | None = None) -> dict[str, Any]:
    """The log's header record: format, sample layout, configuration, path."""
    return {"format": "wavepilot-log", "version": VERSION,
            "created_unix_s": time.time(),
            "fields": [{"name": n, "code": c, "unit": u} for n, c, u in SAMPLE_FIELDS],
            "tick_s": params.loop.tick_s, "onboard": to_mapping(params),
            "mission": to_mapping(mission), "path": path_geometry(mission),
            "follower": {"name": follower.name, "period_s": follower.period_s},
            **(extra or {})}


@dataclass
class Onboard:
    """The assembled system; ``close()`` releases everything in the right order."""

    loop: OnboardLoop
    hal: Hal
    runner: Any
    sink: TelemetrySink
    rt: RtReport | None = None

    def close(self) -> None:
        """Motors to 0 V first (not only the drivers' watchdog), then the rest in order."""
        # if the HAL is already gone, the drivers' own watchdog stops the motors
        with contextlib.suppress(HalError, OSError, ValueError):
            self.hal.write_actuators(ActuatorCmd(self.hal.clock.now()))
        if self.rt is not None:
            undo_realtime(self.rt)
            self.rt = None
        self.runner.close()
        self.sink.close()
        self.hal.close()


def open_onboard(config_path: str | FsPath = DEFAULT_ONBOARD_CONFIG, *,
                 hal_options: dict[str, Any] | None = None, hal: Hal | None = None,
                 mission: MissionParams | None = None, log_path: str | FsPath | None = None,
                 realtime: bool = False, params: OnboardParams | None = None,
                 header_extra: dict[str, Any] | None = None) -> Onboard:
    """Build the onboard system (without real-time settings: see ``main``)."""
    params = params or load_onboard_params(config_path)
    mission = mission or load_mission(config_path)
    follower = build_follower(params.follower, config_path)
    path = build_path(mission)
    hal = hal or open_hal(params.hal_backend, realtime=realtime, **(hal_options or {}))
    kind = params.follower_runner
    if kind == "process" or (kind == "auto" and realtime):
        runner: Any = ProcessRunner(follower, lockstep=not realtime)
    else:
        runner = InlineRunner(follower)
    header = log_header(params, mission, follower, header_extra)
    lp = params.loop
    if log_path is not None and realtime:
        sink = TelemetrySink.with_writer_process(lp.telemetry_slots, log_path, header,
                                                 lp.fsync_interval_s)
    else:
        sink = TelemetrySink.in_process(lp.telemetry_slots, log_path, header,
                                        lp.fsync_interval_s)
    loop = OnboardLoop(hal, params, path, runner, sink, mission.auto_prop_rpm)
    return Onboard(loop, hal, runner, sink)


def main(argv: list[str] | None = None) -> int:
    """The boat's entry point: run until SIGTERM/SIGINT (or ``--duration``)."""
    ap = argparse.ArgumentParser(prog="python -m firmware_py.main",
                                 description="Wavepilot onboard real-time loop")
    ap.add_argument("--config", type=FsPath, default=DEFAULT_ONBOARD_CONFIG)
    ap.add_argument("--log", type=FsPath, required=True, help="onboard log (.wplog)")
    ap.add_argument("--duration", type=float, default=0.0, help="seconds (0: until SIGTERM)")
    args = ap.parse_args(argv)
    onboard = open_onboard(args.config, log_path=args.log, realtime=True)
    loop = onboard.loop
    signal.signal(signal.SIGTERM, lambda *_: loop.stop())
    signal.signal(signal.SIGINT, lambda *_: loop.stop())
    onboard.rt = setup_realtime(onboard.loop.p.rt)
    for w in onboard.rt.warnings:
        print(f"wavepilot onboard: warning: {w}", file=sys.stderr)
    ticks = math.inf if args.duration <= 0 else round(args.duration / loop.tick_s)
    try:
        while loop.ticks < ticks and not loop.stopped:
            loop.run_ticks(int(min(1000, ticks - loop.ticks)))
    finally:
        onboard.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())

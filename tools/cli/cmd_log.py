"""``wavepilot log summary|export``: read an onboard log (.wplog), summarise or export it."""

from __future__ import annotations

import argparse
from pathlib import Path

from tools.cli.common import emit

__all__ = ["register"]


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("log", help="onboard logs: summary, export to rerun (.rrd)")
    kinds = p.add_subparsers(dest="action", required=True, metavar="ACTION")
    s = kinds.add_parser("summary", help="integrity, modes, failsafes, timing of a log")
    s.add_argument("file", type=Path, help="the .wplog file")
    s.add_argument("--json", action="store_true", help="print machine-readable JSON")
    s.set_defaults(func=run_summary)
    e = kinds.add_parser("export", help="write a rerun recording (.rrd)")
    e.add_argument("file", type=Path, help="the .wplog file")
    e.add_argument("--rrd", type=Path, required=True, help="output .rrd file")
    e.add_argument("--every", type=int, default=10,
                   help="keep every N-th tick (default 10: 100 Hz)")
    e.add_argument("--json", action="store_true", help="print machine-readable JSON")
    e.set_defaults(func=run_export)


def _read(path: Path):
    from firmware_py.telemetry.logfile import read_log

    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such log file")
    return read_log(path)


def run_summary(args: argparse.Namespace) -> int:
    from tools.telemetry.summary import summarize

    s = summarize(_read(args.file))
    lines = [f"{s['file']}: {s['records']} records ({s['samples']} samples, {s['events']} "
             f"events), ticks {s['first_tick']}..{s['last_tick']}, {s['missing_ticks']} "
             f"missing, {s['corrupt_records']} corrupt, torn tail {s['torn_tail_bytes']} B"]
    if s["samples"]:
        lat = s["lateness"]
        lines.append(f"  {s['duration_s']:.3f} s; time in mode "
                     + ", ".join(f"{k} {v:.1f} s" for k, v in s["time_in_mode_s"].items())
                     + f"; overruns {s['overruns']}, missed ticks {s['missed_ticks']}; "
                     f"lateness p99 {lat['p99_us']:.1f} us, max {lat['max_us']:.1f} us")
    lines += [f"  {m['t_s']:8.3f} s  mode {m['from']} -> {m['to']}: {m['reason']}"
              for m in s["modes"]]
    lines += [f"  {f['t_s']:8.3f} s  failsafe {f['kind']}: {f['action']}"
              for f in s["failsafes"]]
    emit(args, s, "\n".join(lines))
    return 0


def run_export(args: argparse.Namespace) -> int:
    try:
        import rerun  # noqa: F401
    except ImportError:
        raise ValueError("rerun-sdk is not installed: pip install 'wavepilot[viewer]' "
                         "(or pip install rerun-sdk)") from None
    from tools.telemetry.export_rrd import export_rrd

    info = export_rrd(_read(args.file), args.rrd, args.every)
    emit(args, info, f"wrote {info['rrd']}: {info['samples']} samples (every "
                     f"{info['every']} ticks), {info['series']} series, {info['events']} "
                     f"events, {info['bytes']} bytes")
    return 0

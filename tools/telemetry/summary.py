"""``wavepilot log summary``: what an onboard log holds, its integrity, and the run in brief."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from firmware_py.control.base import FALLBACK_LEVELS
from firmware_py.telemetry.logfile import LogContents
from hal.types import Mode

__all__ = ["summarize"]


def _percentiles_us(x: np.ndarray) -> dict[str, float | None]:
    if x.size == 0:
        return {"p50_us": None, "p99_us": None, "p999_us": None, "max_us": None}
    q = np.percentile(x, [50.0, 99.0, 99.9]) * 1e6
    return {"p50_us": float(q[0]), "p99_us": float(q[1]), "p999_us": float(q[2]),
            "max_us": float(x.max() * 1e6)}


def _integrity(log: LogContents) -> dict[str, Any]:
    ticks = log.sample_ticks.astype(np.int64)
    gaps = int(np.sum(np.diff(ticks) - 1)) if ticks.size > 1 else 0
    return {"records": log.records, "samples": int(ticks.size), "events": len(log.events),
            "first_tick": int(ticks[0]) if ticks.size else None,
            "last_tick": int(ticks[-1]) if ticks.size else None,
            "missing_ticks": gaps,
            "out_of_order": int(np.sum(np.diff(ticks) <= 0)) if ticks.size > 1 else 0,
            "corrupt_records": log.corrupt_records, "skipped_bytes": log.skipped_bytes,
            "torn_tail_bytes": log.torn_tail_bytes}


def _mode_times(s: np.ndarray, tick_s: float) -> dict[str, float]:
    return {m.name: float(np.sum(s["mode"] == int(m)) * tick_s) for m in Mode}


def _commands(s: np.ndarray, header: dict[str, Any]) -> dict[str, Any]:
    out = header.get("onboard", {}).get("output", {})
    rv, lo, hi = out.get("rudder_v_max", math.inf), out.get("prop_v_min", -math.inf), \
        out.get("prop_v_max", math.inf)
    cols = ("v_rudder_port", "v_rudder_stbd", "v_prop_port", "v_prop_stbd")
    finite = all(bool(np.all(np.isfinite(s[c]))) for c in cols)
    within = bool(np.all(np.abs(s["v_rudder_port"]) <= rv + 1e-9)
                  and np.all(np.abs(s["v_rudder_stbd"]) <= rv + 1e-9)
                  and np.all((s["v_prop_port"] >= lo - 1e-9) & (s["v_prop_port"] <= hi + 1e-9))
                  and np.all((s["v_prop_stbd"] >= lo - 1e-9) & (s["v_prop_stbd"] <= hi + 1e-9)))
    return {"finite": finite, "within_limits": within,
            "rudder_v_abs_max": float(max(np.abs(s["v_rudder_port"]).max(),
                                          np.abs(s["v_rudder_stbd"]).max())),
            "prop_v_max": float(max(s["v_prop_port"].max(), s["v_prop_stbd"].max()))}


def _follower(s: np.ndarray, tick_s: float) -> dict[str, Any]:
    """Which stage made the follower's commands, in AUTO: time per level and the switches."""
    level = s["follower_level"][s["mode"] == int(Mode.AUTO)]
    return {"time_in_level_s": {name: float(np.sum(level == k) * tick_s)
                                for k, name in enumerate(FALLBACK_LEVELS)},
            "level_changes": int(np.count_nonzero(np.diff(level.astype(np.int16))))
            if level.size > 1 else 0,
            "exec": _percentiles_us(s["follower_exec_s"][s["follower_exec_s"] > 0])}


def summarize(log: LogContents) -> dict[str, Any]:
    """A JSON-ready summary (SI; ``*_deg`` keys in degrees)."""
    s, header = log.samples, log.header
    tick_s = float(header.get("tick_s", 0.001))
    out: dict[str, Any] = {"file": str(log.path), "format": header.get("format"),
                           "version": header.get("version"),
                           "scenario": header.get("scenario"),
                           "follower": header.get("follower"), "path": header.get("path"),
                           **_integrity(log)}
    ev = log.events
    out["modes"] = [{k: e.get(k) for k in ("t_s", "from", "to", "reason")}
                    for e in ev if e.get("type") == "mode"]
    out["failsafes"] = [{k: e.get(k) for k in ("t_s", "kind", "action", "detail")}
                        for e in ev if e.get("type") == "failsafe"]
    out["refusals"] = [{k: e.get(k) for k in ("t_s", "reason")}
                       for e in ev if e.get("type") == "refusal"]
    if s.size == 0:
        return out
    auto = s["mode"] == int(Mode.AUTO)
    e = s["e_m"][auto & np.isfinite(s["e_m"])]
    rud = np.maximum(np.abs(s["rudder_port_rad"]), np.abs(s["rudder_stbd_rad"]))
    out.update({
        "t_start_s": float(s["t_s"][0]), "t_end_s": float(s["t_s"][-1]),
        "duration_s": float(s["t_s"][-1] - s["t_s"][0] + tick_s),
        "time_in_mode_s": _mode_times(s, tick_s),
        "e_onboard_rms_auto_m": float(np.sqrt(np.mean(e**2))) if e.size else None,
        "rudder_measured_max_deg": math.degrees(float(rud.max())),
        "commands": _commands(s, header),
        "overruns": int(s["overruns"][-1]), "missed_ticks": int(s["missed_ticks"][-1]),
        "sanitised": int(s["sanitised"][-1]), "follower_late": int(s["follower_late"][-1]),
        "lateness": _percentiles_us(s["lateness_s"]),
        "exec": _percentiles_us(s["exec_s"]),
        "follower_fallbacks": _follower(s, tick_s),
    })
    return out

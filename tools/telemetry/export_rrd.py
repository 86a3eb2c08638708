"""``wavepilot log export FILE --rrd OUT.rrd``: an onboard log as a rerun recording.

Runs in its own process (the CLI), never in the 1 kHz loop: rerun-sdk is large and slow to
import. Timeline ``boat_time`` (seconds). Entities (2-D tank view: x north to the right,
y east downwards, i.e. seen from above in NED):

    tank/path, tank/track (static line strips), tank/boat (camera fix over time)
    rudder/{setpoint,follower,port,stbd}_deg, prop/{setpoint,port,stbd}_rpm,
    motor/{rudder_port,rudder_stbd,prop_port,prop_stbd}_v, errors/{e_m,psi_tilde_deg},
    mode/{mode,failsafes}, timing/{lateness_us,exec_us}, events (text log)
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from firmware_py.telemetry.logfile import LogContents

__all__ = ["export_rrd", "path_polyline"]


def path_polyline(path: dict[str, Any] | None, x_span: tuple[float, float]) -> np.ndarray:
    """Points of the path for drawing: way-points, or the line across the run's x span."""
    if not path:
        return np.empty((0, 2))
    if path.get("kind") == "waypoints":
        return np.asarray(path["points_m"], float)
    chi = math.radians(path.get("chi_deg", 0.0))
    x0, y0 = path.get("x0_m", 0.0), path.get("y0_m", 0.0)
    c, s = math.cos(chi), math.sin(chi)
    a, b = x_span[0] - 5.0, x_span[1] + 5.0
    return np.array([[x0 + a * c, y0 + a * s], [x0 + b * c, y0 + b * s]])


def _scalars(rr: Any, rec: Any, times: Any, s: np.ndarray, entity: str,
             values: np.ndarray) -> None:
    rr.send_columns(entity, indexes=[times], columns=rr.Scalars.columns(scalars=values),
                    recording=rec)


def _series(s: np.ndarray) -> dict[str, np.ndarray]:
    deg = np.degrees
    return {
        "rudder/setpoint_deg": deg(s["rudder_sp_rad"]),
        "rudder/follower_deg": deg(s["follower_delta_rad"]),
        "rudder/port_deg": deg(s["rudder_port_rad"]),
        "rudder/stbd_deg": deg(s["rudder_stbd_rad"]),
        "prop/setpoint_rpm": s["prop_sp_rpm"], "prop/port_rpm": s["prop_port_rpm"],
        "prop/stbd_rpm": s["prop_stbd_rpm"],
        "motor/rudder_port_v": s["v_rudder_port"], "motor/rudder_stbd_v": s["v_rudder_stbd"],
        "motor/prop_port_v": s["v_prop_port"], "motor/prop_stbd_v": s["v_prop_stbd"],
        "errors/e_m": s["e_m"], "errors/psi_tilde_deg": deg(s["psi_tilde_rad"]),
        "mode/mode": s["mode"].astype(float), "mode/failsafes": s["failsafes"].astype(float),
        "timing/lateness_us": s["lateness_s"] * 1e6, "timing/exec_us": s["exec_s"] * 1e6,
        "follower/fallback_level": s["follower_level"].astype(float),
        "follower/exec_us": s["follower_exec_s"] * 1e6,
    }


def export_rrd(log: LogContents, out: str | Path, every: int = 10) -> dict[str, Any]:
    """Write ``out``; samples decimated to every ``every``-th tick (events all kept)."""
    import rerun as rr

    if every < 1:
        raise ValueError(f"--every must be >= 1, got {every}")
    s = log.samples[::every]
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    rec = rr.RecordingStream("wavepilot_onboard_log")
    rec.save(out)
    fixes = log.samples[np.isfinite(log.samples["fix_x_m"])]
    track = np.column_stack([fixes["fix_x_m"], fixes["fix_y_m"]])
    span = (float(track[:, 0].min()), float(track[:, 0].max())) if len(track) else (0.0, 1.0)
    rec.log("tank/path", rr.LineStrips2D([path_polyline(log.header.get("path"), span)],
                                         colors=[[80, 160, 255]]), static=True)
    if len(track):
        rec.log("tank/track", rr.LineStrips2D([track[::20]], colors=[[255, 140, 0]]),
                static=True)
    n = 0
    if s.size:
        times = rr.TimeColumn("boat_time", duration=s["t_s"])
        ok = np.isfinite(s["fix_x_m"])
        if ok.any():
            rr.send_columns("tank/boat", indexes=[rr.TimeColumn("boat_time",
                                                                duration=s["t_s"][ok])],
                            columns=rr.Points2D.columns(
                                positions=np.column_stack([s["fix_x_m"][ok],
                                                           s["fix_y_m"][ok]])),
                            recording=rec)
        for entity, values in _series(s).items():
            _scalars(rr, rec, times, s, entity, np.asarray(values, float))
            n += 1
    for ev in log.events:
        rec.set_time("boat_time", duration=float(ev.get("t_s", 0.0)))
        text = " ".join(f"{k}={v}" for k, v in ev.items() if k not in ("t_s", "tick"))
        level = "WARN" if ev.get("type") == "failsafe" and ev.get("action") != "cleared" \
            else "INFO"
        rec.log("events", rr.TextLog(text, level=level))
    rec.flush()
    return {"rrd": str(out), "samples": int(s.size), "every": every, "series": n,
            "events": len(log.events), "bytes": out.stat().st_size if out.exists() else None}

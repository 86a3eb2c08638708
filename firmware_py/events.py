"""Mode transitions, refusals and failsafe edges: kept for the summary, logged as events.

Called by the loop only in ticks where something changed, so the allocations of building a
record never happen on an ordinary tick.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from firmware_py.failsafes import (
    ENC_PORT,
    ENC_STBD,
    FIX_LOST,
    FIX_STALE,
    HARDWARE,
    NAMES,
    OPERATOR,
    RF_LOST,
    RF_STALE,
    TACH_PORT,
    TACH_STBD,
)
from firmware_py.modes import ModeManager
from firmware_py.telemetry.sink import TelemetrySink
from hal.types import Mode

__all__ = ["EventLog", "FailsafeEvent"]

_CHANNEL = {ENC_PORT: "port rudder motor", ENC_STBD: "starboard rudder motor",
            TACH_PORT: "port propeller motor", TACH_STBD: "starboard propeller motor"}


@dataclass(frozen=True, slots=True)
class FailsafeEvent:
    """A failsafe edge: ``action`` says what the boat did (or "cleared")."""

    t_s: float
    kind: str
    action: str
    detail: str


def _action(bit: int, prev_mode: int, mode: int) -> str:
    parts = []
    if bit & HARDWARE:
        parts.append(f"{_CHANNEL[bit]} de-energised")
    if prev_mode != mode:
        parts.append(f"{Mode(prev_mode).name} -> {Mode(mode).name}")
    else:
        kept = f"{Mode(mode).name} kept"
        parts.append(kept + " (operator switch wins)" if mode == int(Mode.MANUAL) else kept)
    return "; ".join(parts)


def _detail(loop: Any, bit: int) -> str:
    """Why a condition bit rose (the monitor records details only for trips)."""
    if bit & (FIX_STALE | FIX_LOST):
        return f"camera fix age {loop.fix_age:.3f} s"
    if bit & (RF_STALE | RF_LOST):
        link = "up" if loop.frame.rf_link_ok else "down"
        return f"carriage speed age {loop.car_age:.3f} s, RF link {link}"
    if bit & OPERATOR:
        link = "up" if loop.frame.op_link_ok else "down"
        return f"operator frame age {loop.frame.op_age_s:.3f} s, link {link}"
    return loop.monitor.detail.get(bit, "")


class EventLog:
    """Turns state changes into records (summary lists + telemetry events)."""

    def __init__(self, sink: TelemetrySink) -> None:
        self.sink = sink
        self.failsafes: list[FailsafeEvent] = []
        self._n_transitions = 0
        self._n_refusals = 0

    def pending(self, modes: ModeManager) -> bool:
        return (len(modes.transitions) != self._n_transitions
                or len(modes.refusals) != self._n_refusals)

    def _emit(self, tick: int, data: dict[str, Any]) -> None:
        self.sink.event(tick, data)

    def record(self, loop: Any, t: float, prev_active: int, active: int,
               prev_mode: int) -> None:
        modes, tick = loop.modes, loop.k
        for tr in modes.transitions[self._n_transitions:]:
            self._emit(tick, {"type": "mode", "t_s": tr.t_s, "from": tr.from_mode,
                              "to": tr.to_mode, "reason": tr.reason})
        self._n_transitions = len(modes.transitions)
        for ref in modes.refusals[self._n_refusals:]:
            self._emit(tick, {"type": "refusal", "t_s": ref.t_s, "reason": ref.reason})
        self._n_refusals = len(modes.refusals)
        rising, falling = active & ~prev_active, prev_active & ~active
        for bit, name in NAMES.items():
            if rising & bit:
                ev = FailsafeEvent(t, name, _action(bit, prev_mode, loop.mode),
                                   _detail(loop, bit))
            elif falling & bit:
                ev = FailsafeEvent(t, name, "cleared", "")
            else:
                continue
            self.failsafes.append(ev)
            self._emit(tick, {"type": "failsafe", "t_s": t, "kind": name,
                              "action": ev.action, "detail": ev.detail})

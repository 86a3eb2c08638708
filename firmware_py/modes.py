"""The mode manager: MANUAL, AUTO, HOLD; the operator's switch always wins.

Rules (docs/onboard.md, "Modes"):

* the boat starts in MANUAL, not armed: a switch left in AUTO at power-up does nothing until
  it has been moved out of AUTO and back;
* switch MANUAL -> MANUAL, switch HOLD -> HOLD, whatever the failsafes say (the operator has
  the boat; failsafes are still logged and faulty channels stay de-energised);
* no operator frames -> HOLD from any mode; AUTO needs a re-arm afterwards;
* switch AUTO: the first tick in AUTO after the switch was in MANUAL/HOLD (an armed edge) is
  one attempt: AUTO is entered with a valid path and no active failsafe (so a fresh fix and a
  live carriage link), otherwise refused with the reason, once;
* in AUTO any failsafe -> HOLD. Recoverable ones (stale fix, stale carriage speed) suspend
  AUTO: it resumes when they clear (after their recovery time). Any other failsafe, or the
  path's end, disarms: the operator must cycle the switch.

Every transition is recorded as ``ModeTransition(t_s, from, to, reason)``; refusals too.
"""

from __future__ import annotations

from dataclasses import dataclass

from firmware_py.failsafes import OPERATOR, RECOVERABLE, bit_names
from hal.types import Mode

__all__ = ["ModeManager", "ModeTransition", "Refusal"]

_MANUAL, _AUTO, _HOLD = int(Mode.MANUAL), int(Mode.AUTO), int(Mode.HOLD)


@dataclass(frozen=True, slots=True)
class ModeTransition:
    t_s: float
    from_mode: str
    to_mode: str
    reason: str


@dataclass(frozen=True, slots=True)
class Refusal:
    t_s: float
    reason: str


class ModeManager:
    """Pure state machine, called once per tick."""

    def __init__(self) -> None:
        self.mode = _MANUAL
        self.armed = False
        self.suspended = False      # AUTO interrupted by a recoverable failsafe
        self.transitions: list[ModeTransition] = []
        self.refusals: list[Refusal] = []
        self.rearmed = False        # set for one tick when the switch re-arms AUTO
        self._refused = False       # a refusal was logged for the current switch edge

    def _go(self, t: float, mode: int, reason: str) -> None:
        if mode != self.mode:
            self.transitions.append(ModeTransition(t, Mode(self.mode).name, Mode(mode).name,
                                                   reason))
            self.mode = mode

    def _refuse(self, t: float, reason: str) -> None:
        if not self._refused:
            self.refusals.append(Refusal(t, reason))
            self._refused = True

    def update(self, t: float, switch: int, active: int, path_ok: bool,
               path_finished: bool) -> int:
        """``switch`` is a sanitised ``Mode`` code; ``active`` the failsafe mask."""
        self.rearmed = False
        if active & OPERATOR:
            self.armed = self.suspended = False
            self._go(t, _HOLD, "failsafe: operator_lost")
            return self.mode
        if switch != _AUTO:
            if not self.armed:
                self.rearmed = True
            self.armed, self.suspended, self._refused = True, False, False
            self._go(t, switch, "operator switch")
            return self.mode
        if self.mode == _AUTO:
            self._in_auto(t, active, path_finished)
        elif self.suspended:
            self._suspended(t, active)
        elif self.armed:
            self.armed = False
            if not path_ok:
                self._refuse(t, "AUTO refused: no valid path (none, or finished)")
            elif active:
                self._refuse(t, "AUTO refused: failsafe " + ", ".join(bit_names(active)))
            else:
                self._go(t, _AUTO, "operator switch")
        else:
            self._refuse(t, "AUTO refused: move the switch out of AUTO and back to arm")
        return self.mode

    def _in_auto(self, t: float, active: int, path_finished: bool) -> None:
        if active:
            recoverable = not (active & ~RECOVERABLE)
            self.suspended = recoverable
            self.armed = False
            self._refused = True  # the transition's reason says it; no extra refusal
            self._go(t, _HOLD, "failsafe: " + ", ".join(bit_names(active)))
        elif path_finished:
            self.armed = False
            self._refused = True
            self._go(t, _HOLD, "path finished")

    def _suspended(self, t: float, active: int) -> None:
        if active & ~RECOVERABLE:  # escalated (outage, fault): the operator must re-arm
            self.suspended = False
            self._refused = False
            self._refuse(t, "AUTO not resumed: failsafe " + ", ".join(bit_names(active)))
        elif not active:
            self.suspended = False
            self._go(t, _AUTO, "resumed: failsafe cleared")

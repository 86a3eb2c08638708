"""Failsafe conditions, one bit each, evaluated every tick from sanitised inputs.

Classes of failsafe (what clears them):

* recoverable (``FIX_STALE``, ``RF_STALE``): clear with hysteresis, after the source has been
  fresh again for its ``*_recover_s``; AUTO then resumes by itself if the switch stayed in AUTO.
* outage (``FIX_LOST``, ``RF_LOST``) and event latches (``CONTROLLER``, ``WATCHDOG``,
  ``NONFINITE``): the operator must re-arm (switch out of AUTO and back); the outage bits clear
  with their stale bit, the event latches on re-arm.
* ``OPERATOR``: no operator frames; clears when they return.
* hardware (``ENC_*``, ``TACH_*``): latched until restart (``reset_hardware``); the channel is
  de-energised, AUTO is refused, MANUAL still works with the other channels.

The monitor only sets bits; what a bit does to the mode is the mode manager's business.
"""

from __future__ import annotations

import math

from firmware_py.config import FailsafeParams

__all__ = ["CONTROLLER", "ENC_PORT", "ENC_STBD", "EVENT_LATCHED", "FIX_LOST", "FIX_STALE",
           "HARDWARE", "NAMES", "NONFINITE", "OPERATOR", "OUTAGE", "RECOVERABLE", "RF_LOST",
           "RF_STALE", "TACH_PORT", "TACH_STBD", "WATCHDOG", "FailsafeMonitor", "bit_names"]

FIX_STALE, FIX_LOST, RF_STALE, RF_LOST, OPERATOR = 1, 2, 4, 8, 16
ENC_PORT, ENC_STBD, TACH_PORT, TACH_STBD = 32, 64, 128, 256
CONTROLLER, WATCHDOG, NONFINITE = 512, 1024, 2048
NAMES = {FIX_STALE: "fix_stale", FIX_LOST: "fix_lost", RF_STALE: "rf_stale",
         RF_LOST: "rf_lost", OPERATOR: "operator_lost", ENC_PORT: "encoder_port",
         ENC_STBD: "encoder_stbd", TACH_PORT: "tach_port", TACH_STBD: "tach_stbd",
         CONTROLLER: "controller", WATCHDOG: "watchdog", NONFINITE: "nonfinite"}
RECOVERABLE = FIX_STALE | RF_STALE
OUTAGE = FIX_LOST | RF_LOST
EVENT_LATCHED = CONTROLLER | WATCHDOG | NONFINITE
HARDWARE = ENC_PORT | ENC_STBD | TACH_PORT | TACH_STBD


def bit_names(mask: int) -> list[str]:
    return [name for bit, name in NAMES.items() if mask & bit]


class _Freshness:
    """Stale/lost bits of one asynchronous source, with recovery hysteresis."""

    __slots__ = ("fresh_since", "lost_bit", "lost_s", "recover_s", "stale_bit", "stale_s")

    def __init__(self, stale_bit: int, lost_bit: int, stale_s: float, lost_s: float,
                 recover_s: float) -> None:
        self.stale_bit, self.lost_bit = stale_bit, lost_bit
        self.stale_s, self.lost_s, self.recover_s = stale_s, lost_s, recover_s
        self.fresh_since = -math.inf

    def update(self, active: int, t: float, age: float, link_ok: bool) -> int:
        stale_bit = self.stale_bit
        if age > self.stale_s or not link_ok:
            self.fresh_since = math.inf
            active |= stale_bit
            if self.lost_s < age < math.inf:  # inf: nothing received yet (start-up)
                active |= self.lost_bit
        elif active & stale_bit:
            if self.fresh_since == math.inf:
                self.fresh_since = t
            if t - self.fresh_since >= self.recover_s:
                active &= ~(stale_bit | self.lost_bit)
        return active


class FailsafeMonitor:
    """Sets failsafe bits; ``detail[bit]`` says why (written only at a rising edge)."""

    def __init__(self, p: FailsafeParams) -> None:
        self.p = p
        self.active = FIX_STALE | RF_STALE  # at start-up nothing has been received yet
        self.detail: dict[int, str] = {}
        self._fix = _Freshness(FIX_STALE, FIX_LOST, p.fix_stale_s, p.fix_lost_s,
                               p.fix_recover_s)
        self._rf = _Freshness(RF_STALE, RF_LOST, p.rf_stale_s, p.rf_lost_s, p.rf_recover_s)
        self._enc_bad = [0, 0]
        self._enc_last = [math.nan, math.nan]
        self._enc_since = [0.0, 0.0]
        self._tach_bad = [0, 0]
        self._window_t = 0.0
        self._window_missed = 0

    def trip(self, bit: int, detail: str) -> None:
        """Set a bit from outside (controller exception, non-finite command, watchdog)."""
        if not self.active & bit:
            self.detail[bit] = detail
            self.active |= bit

    def rearm(self) -> None:
        """The operator re-armed AUTO: event latches clear."""
        self.active &= ~EVENT_LATCHED

    def reset_hardware(self) -> None:
        """After repair (host command or restart): hardware latches clear."""
        self.active &= ~HARDWARE
        self._enc_bad[:] = [0, 0]
        self._tach_bad[:] = [0, 0]

    def update(self, t: float, fix_age: float, rf_age: float, rf_ok: bool, op_age: float,
               op_ok: bool, enc_port: float, enc_stbd: float, v_port: float, v_stbd: float,
               tach_port: float, tach_stbd: float, lateness_s: float,
               missed_ticks: int = 0) -> int:
        """One tick; returns the active mask."""
        p = self.p
        active = self._fix.update(self.active, t, fix_age, True)
        active = self._rf.update(active, t, rf_age, rf_ok)
        if op_age > p.operator_stale_s or not op_ok:
            active |= OPERATOR
        else:
            active &= ~OPERATOR
        self.active = active
        self._encoder(0, ENC_PORT, t, enc_port, v_port)
        self._encoder(1, ENC_STBD, t, enc_stbd, v_stbd)
        self._tach(0, TACH_PORT, tach_port)
        self._tach(1, TACH_STBD, tach_stbd)
        if lateness_s > p.watchdog_late_s:
            self.trip(WATCHDOG, f"tick {lateness_s * 1e3:.1f} ms late "
                                f"(limit {p.watchdog_late_s * 1e3:.1f} ms)")
        if t - self._window_t >= 1.0:
            missed = missed_ticks - self._window_missed
            if missed > p.watchdog_missed_per_s:
                self.trip(WATCHDOG, f"{missed} ticks missed in 1 s "
                                    f"(limit {p.watchdog_missed_per_s})")
            self._window_t, self._window_missed = t, missed_ticks
        return self.active

    def _encoder(self, k: int, bit: int, t: float, reading: float, volts: float) -> None:
        p = self.p
        if self.active & bit:
            return
        if not (reading == reading and abs(reading) <= p.encoder_range_rad):
            self._enc_bad[k] += 1
            if self._enc_bad[k] >= p.encoder_bad_ticks:
                self.trip(bit, f"reading {math.degrees(reading):.1f} deg outside +/-"
                               f"{math.degrees(p.encoder_range_rad):.1f} deg")
            return
        self._enc_bad[k] = 0
        if (reading != self._enc_last[k] or abs(volts) < p.encoder_frozen_v
                or abs(reading) >= p.frozen_check_max_rad):
            self._enc_last[k] = reading
            self._enc_since[k] = t
        elif t - self._enc_since[k] >= p.encoder_frozen_s:
            self.trip(bit, f"frozen at {math.degrees(reading):.2f} deg while driven "
                           f"(|V| >= {p.encoder_frozen_v:g} V for {p.encoder_frozen_s:g} s)")

    def _tach(self, k: int, bit: int, rpm: float) -> None:
        p = self.p
        if self.active & bit:
            return
        if rpm == rpm and abs(rpm) <= p.tach_max_rpm:
            self._tach_bad[k] = 0
            return
        self._tach_bad[k] += 1
        if self._tach_bad[k] >= p.encoder_bad_ticks:
            self.trip(bit, f"tachometer {rpm:.0f} rpm outside +/-{p.tach_max_rpm:g} rpm")

"""The one controller interface shared by FDBS, LQR, MPC and the onboard loop (DESIGN.md #4).

A path follower is a pure unit: frozen ``Params``, explicit state, ``step(inp) -> out`` at its
own period, ``reset()``, and ``status()`` returning a small frozen record for logging. It never
reads a clock: time arrives in ``FollowerInput.t_s``.

Sign conventions (NED, x north, y east, psi clockwise from north):
``e`` > 0 when the vessel is to starboard of the path (right, looking along it);
``psi_tilde = psi - psi_SF`` wrapped to (-pi, pi]; positive rudder turns to starboard (r > 0).
Then (1.2) reads ``e_dot = u sin(psi_tilde) + v cos(psi_tilde)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

__all__ = ["FALLBACK_LEVELS", "FollowerInput", "FollowerOutput", "PathFollower", "fallback_level"]


@dataclass(frozen=True, slots=True)
class FollowerInput:
    """What a path follower sees at one sample (SI units; NaN where not measured)."""

    t_s: float
    e_m: float
    psi_tilde_rad: float
    u_mps: float
    r_radps: float
    v_mps: float = 0.0
    p_radps: float = 0.0
    phi_rad: float = 0.0
    kappa_1pm: float = 0.0
    delta_rad: float = 0.0      # rudder angle now (measured), for the rate constraint
    n_rpm: float = math.nan     # shaft/propeller speed now, where measured


@dataclass(frozen=True, slots=True)
class FollowerOutput:
    """A follower's command: rudder angle, and a propeller speed where it controls one."""

    delta_c_rad: float
    n_c_rpm: float | None = None  # None: keep the set propeller speed


# What produced a command, for logging: 0 the follower's own law; 1.. its fallback stages
# (the MPC's chain: roll rows relaxed, shifted plan, fallback follower, safe command).
FALLBACK_LEVELS = ("nominal", "relaxed", "shifted-plan", "fallback-follower", "safe-command")


def fallback_level(status: object) -> int:
    """``status.fallback_level`` where a follower reports one (the MPC), else 0 (nominal)."""
    level = getattr(status, "fallback_level", 0)
    return level if isinstance(level, int) and 0 <= level < len(FALLBACK_LEVELS) else 0


@runtime_checkable
class PathFollower(Protocol):
    """Anything the onboard loop and the test-bed can run as a path follower."""

    name: str
    period_s: float

    def reset(self) -> None: ...

    def step(self, inp: FollowerInput) -> FollowerOutput: ...

    def status(self) -> object: ...

"""The simulated world of one scenario: where the boat starts, what the operator does, faults.

Loaded strictly from a scenario table (``config/scenarios.toml``, table ``<name>.world``)::

    seed = 1
    [start]  x_m, y_m, psi_deg, u_mps, prop_rpm
    [[operator]]  t_s, switch ("MANUAL" | "AUTO" | "HOLD"), rudder (-1..1, default 0),
                  throttle (0..1, default 0)
    [[faults]]    kind, t_s, duration_s (0 = to the end), channel, value_deg

Fault kinds: ``camera_outage`` (no fixes: occlusion or a dead camera modem),
``rf_outage`` (carriage-speed modem down: no speed messages, link flag false),
``operator_outage`` (no operator frames), ``encoder_freeze`` (the ``channel`` encoder keeps its
last reading), ``encoder_value`` (it reads ``value_deg``; 1e9 stands for NaN).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Literal

from hal.params import ConfigError, from_mapping, param
from hal.types import Mode

__all__ = ["FaultParams", "OperatorStepParams", "StartParams", "WorldScript", "world_from_mapping"]

FaultKind = Literal["camera_outage", "rf_outage", "operator_outage", "encoder_freeze",
                    "encoder_value"]
NAN_SENTINEL_DEG = 1e9


@dataclass(frozen=True, slots=True)
class StartParams:
    """The boat's state when the scenario starts (running straight)."""

    x_m: float = param(0.0, "m", (-100.0, 200.0), "start position along the tank (north)")
    y_m: float = param(0.0, "m", (-20.0, 20.0), "start position across the tank (east)")
    psi_rad: float = param(0.0, "rad", (-math.pi, math.pi), "start heading", edge="deg")
    u_mps: float = param(0.8, "m/s", (0.05, 2.0), "start surge speed")
    prop_rpm: float = param(850.0, "rpm", (0.0, 3000.0), "start propeller speed (both)")


@dataclass(frozen=True, slots=True)
class OperatorStepParams:
    """From ``t_s`` on, the operator holds this switch position and these sticks."""

    t_s: float = param(0.0, "s", (0.0, 1e5), "when the operator sets this")
    switch: Literal["MANUAL", "AUTO", "HOLD"] = param("MANUAL", "-", None,
                                                      "mode switch position")
    rudder: float = param(0.0, "-", (-1.0, 1.0), "rudder stick, -1 port .. +1 starboard")
    throttle: float = param(0.0, "-", (0.0, 1.0), "throttle stick, 0 stop .. 1 full")

    @property
    def switch_code(self) -> int:
        return int(Mode[self.switch])


@dataclass(frozen=True, slots=True)
class FaultParams:
    """One injected fault."""

    kind: FaultKind = param("camera_outage", "-", None,  # noqa: RUF009 (a field, not a call)
                            "what fails (see module docstring)")
    t_s: float = param(0.0, "s", (0.0, 1e5), "when it starts")
    duration_s: float = param(0.0, "s", (0.0, 1e5), "how long; 0 = until the end")
    channel: Literal["none", "port", "stbd"] = param("none", "-", None,
                                                     "which encoder (encoder faults only)")
    value_rad: float = param(0.0, "rad", (-1e9, 1e9),
                             "reading of an encoder_value fault (1e9 deg = NaN)", edge="deg")

    @property
    def t_end_s(self) -> float:
        return math.inf if self.duration_s == 0.0 else self.t_s + self.duration_s

    def active(self, t_s: float) -> bool:
        return self.t_s <= t_s < self.t_end_s


@dataclass(frozen=True, slots=True)
class WorldScript:
    """Start state, operator script (sorted by time) and faults of one scenario."""

    seed: int = 0
    start: StartParams = StartParams()
    operator: tuple[OperatorStepParams, ...] = (OperatorStepParams(),)
    faults: tuple[FaultParams, ...] = ()

    def operator_at(self, t_s: float) -> OperatorStepParams:
        current = self.operator[0]
        for step in self.operator:
            if step.t_s <= t_s:
                current = step
        return current

    def outages(self, kind: str) -> tuple[tuple[float, float], ...]:
        return tuple((f.t_s, f.t_end_s) for f in self.faults if f.kind == kind)


def _items(data: Mapping[str, Any], key: str, source: str, prefix: str) -> list[Any]:
    value = data.get(key, [])
    if not isinstance(value, list):
        raise ConfigError(source, prefix + key, value, "expected an array of tables")
    return value


def world_from_mapping(data: Mapping[str, Any], source: str, prefix: str = "") -> WorldScript:
    """Build a ``WorldScript`` strictly; errors name the file, the key and the value."""
    known = {"seed", "start", "operator", "faults"}
    unknown = sorted(set(data) - known)
    if unknown:
        raise ConfigError(source, prefix + unknown[0], data[unknown[0]],
                          f"unknown key (known: {', '.join(sorted(known))})")
    seed = data.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ConfigError(source, prefix + "seed", seed, "expected a non-negative integer")
    if "start" not in data:
        raise ConfigError(source, prefix + "start", None, "missing")
    start = from_mapping(StartParams, data["start"], source, prefix + "start.")
    ops = []
    for k, item in enumerate(_items(data, "operator", source, prefix)):
        where = f"{prefix}operator[{k}]."
        for required in ("t_s", "switch"):
            if isinstance(item, Mapping) and required not in item:
                raise ConfigError(source, where + required, None, "missing")
        ops.append(from_mapping(OperatorStepParams, item, source, where, partial=True))
    if not ops:
        ops = [OperatorStepParams()]
    times = [o.t_s for o in ops]
    if times != sorted(times):
        raise ConfigError(source, prefix + "operator", times, "steps must be in time order")
    faults = []
    for k, item in enumerate(_items(data, "faults", source, prefix)):
        fault = from_mapping(FaultParams, item, source, f"{prefix}faults[{k}].", partial=True)
        if fault.kind.startswith("encoder") and fault.channel == "none":
            raise ConfigError(source, f"{prefix}faults[{k}].channel", "none",
                              "encoder faults need channel = \"port\" or \"stbd\"")
        faults.append(fault)
    return WorldScript(seed, start, tuple(ops), tuple(faults))

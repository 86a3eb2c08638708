"""SIL scenarios (``config/scenarios.toml``): duration, mission overrides and the sim world.

A scenario table holds ``description``, ``duration_s``, ``converge_m``, a ``mission`` table
(keys of ``firmware_py.config.MissionParams``, merged over ``config/onboard.toml``) and a
``world`` table (``sim_bridge.boat.world``). Loading is strict: errors name file, key, value.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from firmware_py.config import DEFAULT_ONBOARD_CONFIG, MissionParams, load_mission
from hal.params import ConfigError, from_mapping, read_toml, to_mapping
from sim_bridge.boat.world import WorldScript, world_from_mapping

__all__ = ["DEFAULT_SCENARIOS", "Scenario", "load_scenario", "scenario_names"]

DEFAULT_SCENARIOS = Path(__file__).resolve().parents[2] / "config" / "scenarios.toml"
_KEYS = {"description", "duration_s", "converge_m", "mission", "world"}


@dataclass(frozen=True)
class Scenario:
    """One SIL scenario, ready to run."""

    name: str
    description: str
    duration_s: float
    converge_m: float
    mission: MissionParams
    world: WorldScript


def scenario_names(path: str | Path = DEFAULT_SCENARIOS) -> list[str]:
    return sorted(read_toml(path))


def _number(source: str, key: str, value: Any, lo: float, hi: float) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not lo <= value <= hi:
        raise ConfigError(source, key, value, f"expected a number in [{lo:g}, {hi:g}]")
    return float(value)


def load_scenario(name: str, path: str | Path = DEFAULT_SCENARIOS,
                  onboard_config: str | Path = DEFAULT_ONBOARD_CONFIG) -> Scenario:
    """The scenario ``name``; unknown names list the known ones."""
    source = str(path)
    data = read_toml(path)
    if name not in data:
        raise ConfigError(source, name, None,
                          f"unknown scenario (known: {', '.join(sorted(data))})")
    table = data[name]
    unknown = sorted(set(table) - _KEYS)
    if unknown:
        raise ConfigError(source, f"{name}.{unknown[0]}", table[unknown[0]],
                          f"unknown key (known: {', '.join(sorted(_KEYS))})")
    for key in ("duration_s", "world"):
        if key not in table:
            raise ConfigError(source, f"{name}.{key}", None, "missing")
    duration = _number(source, f"{name}.duration_s", table["duration_s"], 0.001, 3600.0)
    converge = _number(source, f"{name}.converge_m", table.get("converge_m", 0.1), 1e-4, 100.0)
    merged = to_mapping(load_mission(onboard_config))
    overrides = table.get("mission", {})
    if not isinstance(overrides, dict):
        raise ConfigError(source, f"{name}.mission", overrides, "expected a table")
    merged.update(overrides)
    mission = from_mapping(MissionParams, merged, source, f"{name}.mission.")
    if mission.path == "waypoints" and len(mission.waypoints_m) < 2:
        raise ConfigError(source, f"{name}.mission.waypoints_m", mission.waypoints_m,
                          "a way-point path needs at least two points")
    world = world_from_mapping(table["world"], source, f"{name}.world.")
    return Scenario(name, str(table.get("description", "")), duration, converge, mission,
                    world)

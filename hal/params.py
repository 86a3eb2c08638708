"""Declared parameters and strict TOML loading.

Every parameter is declared once, next to its owner, as a field of a frozen dataclass:

    @dataclass(frozen=True, slots=True)
    class RudderParams:
        delta_max_rad: float = param(math.radians(35), "rad", (0.0, 1.0),
                                     "rudder saturation |delta| <= delta_max", edge="deg")

Config files hold values only. ``load_toml(Params, path)`` builds the dataclass from a TOML
table and rejects unknown keys, missing keys, wrong types and out-of-range values with a
``ConfigError`` naming the file, the key and the value. Fields declared with ``edge="deg"``
are written in degrees in the file (key ``<stem>_deg`` / ``<stem>_degps`` for a field
``<stem>_rad`` / ``<stem>_radps``) and stored in SI inside.

This module lives in ``hal`` because ``hal`` is the one package every layer may import.
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
import types
import typing
from collections.abc import Mapping
from pathlib import Path
from typing import Any, TypeVar

__all__ = [
    "ConfigError",
    "ParamSpec",
    "check_ranges",
    "from_mapping",
    "load_toml",
    "param",
    "param_specs",
    "read_toml",
    "replace_checked",
    "to_mapping",
]

T = TypeVar("T")

_EDGE_SUFFIX = {"_rad": "_deg", "_radps": "_degps"}


class ConfigError(ValueError):
    """A configuration value is unknown, missing, mistyped or out of range."""

    def __init__(self, source: str, key: str, value: Any, problem: str) -> None:
        self.source, self.key, self.value, self.problem = source, key, value, problem
        super().__init__(f"{source}: key '{key}' = {value!r}: {problem}")


@dataclasses.dataclass(frozen=True, slots=True)
class ParamSpec:
    """What a parameter is: units, allowed range, description and how it appears at the edge."""

    units: str
    range: tuple[float, float] | None
    doc: str
    edge: str | None = None  # "deg": written in degrees in config files


def param(
    default: Any,
    units: str,
    range: tuple[float, float] | None,
    doc: str,
    *,
    edge: str | None = None,
) -> Any:
    """A dataclass field carrying its ``ParamSpec`` (units, range, description)."""
    if not doc:
        raise ValueError("every parameter needs a description")
    bounds = None if range is None else (float(range[0]), float(range[1]))
    spec = ParamSpec(units, bounds, doc, edge)
    if isinstance(default, (list, dict, set)):
        return dataclasses.field(default_factory=lambda: default, metadata={"spec": spec})
    return dataclasses.field(default=default, metadata={"spec": spec})


def param_specs(cls: type) -> dict[str, ParamSpec]:
    """The declared specs of a Params dataclass (nested dataclass fields excluded)."""
    return {
        f.name: f.metadata["spec"] for f in dataclasses.fields(cls) if "spec" in f.metadata
    }


def _edge_key(name: str, spec: ParamSpec | None) -> str:
    if spec is None or spec.edge != "deg":
        return name
    for si, edge in _EDGE_SUFFIX.items():
        if name.endswith(si):
            return name[: -len(si)] + edge
    raise ValueError(f"parameter '{name}' has edge='deg' but no _rad/_radps suffix")


def _resolved_types(cls: type) -> dict[str, Any]:
    return typing.get_type_hints(cls)


def _is_dataclass_type(tp: Any) -> bool:
    return isinstance(tp, type) and dataclasses.is_dataclass(tp)


def _check_scalar(source: str, key: str, value: Any, tp: Any, spec: ParamSpec | None) -> Any:
    origin = typing.get_origin(tp)
    if tp is bool:
        if not isinstance(value, bool):
            raise ConfigError(source, key, value, "expected true or false")
        return value
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(source, key, value, "expected a number")
        value = float(value)
        if not math.isfinite(value):
            raise ConfigError(source, key, value, "must be finite")
    elif tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(source, key, value, "expected an integer")
    elif tp is str:
        if not isinstance(value, str):
            raise ConfigError(source, key, value, "expected a string")
    elif origin is tuple:
        if not isinstance(value, (list, tuple)):
            raise ConfigError(source, key, value, "expected an array")
        args = typing.get_args(tp)
        item_tp = args[0] if args else float
        value = tuple(_check_scalar(source, key, v, item_tp, None) for v in value)
        if spec is not None and spec.range is not None:
            for v in value:
                _check_range(source, key, v, spec)
        return value
    elif origin in (typing.Literal,):
        if value not in typing.get_args(tp):
            raise ConfigError(source, key, value, f"expected one of {typing.get_args(tp)}")
        return value
    elif origin in (typing.Union, types.UnionType):
        errors = []
        for alt in typing.get_args(tp):
            if alt is type(None):
                continue
            try:
                return _check_scalar(source, key, value, alt, spec)
            except ConfigError as exc:
                errors.append(exc.problem)
        raise ConfigError(source, key, value, " or ".join(errors))
    else:
        raise TypeError(f"unsupported parameter type {tp!r} for '{key}'")
    if spec is not None and spec.range is not None and isinstance(value, (int, float)):
        _check_range(source, key, value, spec)
    return value


def _check_range(source: str, key: str, value: float, spec: ParamSpec) -> None:
    lo, hi = spec.range  # type: ignore[misc]
    shown_lo, shown_hi, shown = lo, hi, value
    if spec.edge == "deg":
        shown_lo, shown_hi, shown = (math.degrees(x) for x in (lo, hi, value))
    if not lo <= value <= hi:
        unit = spec.units if spec.edge is None else spec.edge
        raise ConfigError(source, key, round(shown, 12),
                          f"out of range [{shown_lo:g}, {shown_hi:g}] {unit}")


def _numbers(value: Any) -> tuple[float, ...] | None:
    """The numeric value(s) of a field, or None for non-numeric fields (bool, str, ...)."""
    items = value if isinstance(value, tuple) else (value,)
    if not items or any(isinstance(v, bool) or not isinstance(v, (int, float)) for v in items):
        return None
    return tuple(float(v) for v in items)


def check_ranges(obj: Any) -> None:
    """Check every declared numeric field of ``obj`` against its ParamSpec range.

    For direct construction (``Params(...)`` skips the loader's checks); call it from
    ``__post_init__``. Raises ValueError naming the class, field, value and range, in the
    field's edge unit (degrees for ``edge="deg"``). Non-finite values are out of range.
    """
    for f in dataclasses.fields(obj):
        spec = f.metadata.get("spec")
        if spec is None or spec.range is None:
            continue
        values = _numbers(getattr(obj, f.name))
        if values is None:
            continue
        lo, hi = spec.range
        for v in values:
            if math.isfinite(v) and lo <= v <= hi:
                continue
            unit, shown = spec.units, (v, lo, hi)
            if spec.edge == "deg":
                unit, shown = spec.edge, tuple(math.degrees(x) for x in shown)
            key = _edge_key(f.name, spec)
            alias = "" if key == f.name else f" (config key '{key}')"
            raise ValueError(f"{type(obj).__name__}: field '{f.name}' = {shown[0]:g} {unit}"
                             f"{alias}: out of range [{shown[1]:g}, {shown[2]:g}] {unit}")


def from_mapping(cls: type[T], data: Mapping[str, Any], source: str = "<mapping>",
                 prefix: str = "", *, partial: bool = False) -> T:
    """Build ``cls`` from a mapping in edge units, strictly; nested dataclasses are tables.

    With ``partial=True`` missing keys take the declared defaults (for overrides).
    """
    if not isinstance(data, Mapping):
        raise ConfigError(source, prefix.rstrip(".") or "<root>", data, "expected a table")
    hints = _resolved_types(cls)
    kwargs: dict[str, Any] = {}
    known: set[str] = set()
    for f in dataclasses.fields(cls):  # type: ignore[arg-type]
        spec = f.metadata.get("spec")
        tp = hints[f.name]
        key = _edge_key(f.name, spec)
        known.add(key)
        full = f"{prefix}{key}"
        if key not in data:
            if partial:
                continue
            raise ConfigError(source, full, None, "missing")
        value = data[key]
        if _is_dataclass_type(tp):
            kwargs[f.name] = from_mapping(tp, value, source, full + ".", partial=partial)
            continue
        if spec is not None and spec.edge == "deg":
            checked = _check_scalar(source, full, value, tp, None)
            value = tuple(math.radians(v) for v in checked) if isinstance(checked, tuple) \
                else math.radians(checked)
            if spec.range is not None:
                for v in value if isinstance(value, tuple) else (value,):
                    _check_range(source, full, v, spec)
            kwargs[f.name] = value
        else:
            kwargs[f.name] = _check_scalar(source, full, value, tp, spec)
    unknown = sorted(set(data) - known)
    if unknown:
        raise ConfigError(source, f"{prefix}{unknown[0]}", data[unknown[0]],
                          f"unknown key (known: {', '.join(sorted(known))})")
    try:
        return cls(**kwargs)
    except (ValueError, TypeError) as exc:  # cross-field checks in __post_init__
        raise ConfigError(source, prefix.rstrip(".") or "<root>", dict(data), str(exc)) from exc


def read_toml(path: str | Path) -> dict[str, Any]:
    """Parse a TOML file; syntax errors name the file."""
    path = Path(path)
    try:
        with path.open("rb") as fh:
            return tomllib.load(fh)
    except FileNotFoundError:
        raise ConfigError(str(path), "<file>", None, "file not found") from None
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(str(path), "<file>", None, f"invalid TOML: {exc}") from None


def load_toml(cls: type[T], path: str | Path, table: str | None = None) -> T:
    """Load ``cls`` from ``path`` (optionally from one top-level ``table``), strictly."""
    data = read_toml(path)
    if table is not None:
        if table not in data:
            raise ConfigError(str(path), table, None, "missing table")
        data = data[table]
        return from_mapping(cls, data, str(path), table + ".")
    return from_mapping(cls, data, str(path))


def to_mapping(obj: Any) -> dict[str, Any]:
    """The inverse of ``from_mapping``: edge units, nested tables (for writing config)."""
    out: dict[str, Any] = {}
    for f in dataclasses.fields(obj):
        spec = f.metadata.get("spec")
        value = getattr(obj, f.name)
        if dataclasses.is_dataclass(value):
            out[f.name] = to_mapping(value)
            continue
        if spec is not None and spec.edge == "deg":
            value = tuple(math.degrees(v) for v in value) if isinstance(value, tuple) \
                else math.degrees(value)
        out[_edge_key(f.name, spec)] = value
    return out


def replace_checked(obj: T, source: str = "<override>", **edge_values: Any) -> T:
    """``dataclasses.replace`` with edge-unit keys, validated like a config file."""
    merged = to_mapping(obj)
    for key, value in edge_values.items():
        if key not in merged:
            known = ", ".join(sorted(merged))
            raise ConfigError(source, key, value, f"unknown key (known: {known})")
        merged[key] = value
    return from_mapping(type(obj), merged, source)

"""Backends by name, imported lazily (python-can's ``BACKENDS`` pattern, DESIGN.md #1).

The onboard composition root picks a backend by the name in its config; a backend whose
device libraries are missing fails here with a clear message, and never breaks the others.
Entries are ``name -> (module, class)`` strings, so ``hal`` imports nothing of ours at import
time (the simulator lives in ``sim_bridge`` and is only imported when ``sim`` is asked for).
"""

from __future__ import annotations

import importlib
from typing import Any

from hal.base import Hal, HalError

__all__ = ["BACKENDS", "backend_class", "open_hal"]

BACKENDS: dict[str, tuple[str, str]] = {
    "sim": ("sim_bridge.boat.hal", "SimHal"),
    "hw": ("hal.hw", "HwHal"),
    "replay": ("hal.replay", "ReplayHal"),
}


def backend_class(name: str) -> type[Hal]:
    """The backend class registered as ``name`` (imports its module now)."""
    if name not in BACKENDS:
        raise HalError(f"unknown HAL backend {name!r} (known: {', '.join(sorted(BACKENDS))})")
    module, cls_name = BACKENDS[name]
    try:
        mod = importlib.import_module(module)
    except ImportError as exc:
        raise HalError(f"HAL backend {name!r}: cannot import {module}: {exc}") from exc
    cls = getattr(mod, cls_name, None)
    if not (isinstance(cls, type) and issubclass(cls, Hal)):
        raise HalError(f"HAL backend {name!r}: {module}.{cls_name} is not a Hal")
    return cls


def open_hal(name: str, **options: Any) -> Hal:
    """Open the backend ``name``; ``options`` go to its ``open(**options)`` constructor."""
    cls = backend_class(name)
    opener = getattr(cls, "open", None)
    return opener(**options) if callable(opener) else cls(**options)

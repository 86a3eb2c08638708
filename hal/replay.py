"""The replay backend (seam): feeds a recorded onboard log back as sensor frames.

Not implemented in this release; the registry entry exists so a config naming ``replay``
fails with this message. It will read ``.wplog`` files (firmware_py.telemetry.logfile).
"""

from __future__ import annotations

from typing import Any, NoReturn

from hal.base import Hal, HalError

__all__ = ["ReplayHal"]


class ReplayHal(Hal):
    """Placeholder until log replay lands; opening it raises ``HalError``."""

    name = "replay"

    @classmethod
    def open(cls, **options: Any) -> NoReturn:
        raise HalError("HAL backend 'replay' (recorded .wplog as sensor input) is not "
                       "implemented yet; use backend = \"sim\" (see docs/onboard.md)")

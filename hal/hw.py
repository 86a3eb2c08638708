"""The hardware backend (seam): camera/RF serial links, CAN motor drivers, encoders, RC input.

Not implemented in this release; the registry entry exists so that a config naming ``hw``
fails with this message instead of an import error, and so the contract suite has a place to
run it. The drivers will use pyserial (COBS frames with CRC) and python-can (DESIGN.md).
"""

from __future__ import annotations

from typing import Any, NoReturn

from hal.base import Hal, HalError

__all__ = ["HwHal"]


class HwHal(Hal):
    """Placeholder until the hardware drivers land; opening it raises ``HalError``."""

    name = "hw"

    @classmethod
    def open(cls, **options: Any) -> NoReturn:
        raise HalError("HAL backend 'hw' (serial camera/RF links, CAN motor drivers) is not "
                       "implemented yet; use backend = \"sim\" (see docs/onboard.md)")

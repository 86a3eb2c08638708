"""Real-time process set-up for the 1 kHz loop: SCHED_FIFO, CPU pinning, mlockall, gc.freeze.

Each step is attempted only if configured and reported; where the OS refuses (no
CAP_SYS_NICE / RLIMIT_RTPRIO, RLIMIT_MEMLOCK too small, not Linux) the step is skipped with a
clear warning and the loop still runs. Call it *after* every child process (log writer,
follower worker) has been started, since children inherit the scheduling policy, and after
all set-up allocations, so ``gc.freeze()`` moves them out of the collector's reach.

The no-threads rule: the 1 kHz process must hold no CPU-bound Python thread (the GIL would
add up to ``sys.getswitchinterval()`` = 5 ms to a tick); ``setup_realtime`` warns if any
Python thread besides the main one is alive.
"""

from __future__ import annotations

import contextlib
import ctypes
import ctypes.util
import gc
import os
import threading
from dataclasses import dataclass

from firmware_py.config import RtParams

__all__ = ["RtReport", "setup_realtime", "undo_realtime"]

_MCL_CURRENT, _MCL_FUTURE = 1, 2


@dataclass(frozen=True, slots=True)
class RtReport:
    """What was applied; ``warnings`` say what was not and why."""

    sched_fifo: bool
    priority: int
    cpu: int
    mlockall: bool
    gc_frozen: bool
    warnings: tuple[str, ...]


def _libc() -> ctypes.CDLL | None:
    name = ctypes.util.find_library("c")
    try:
        return ctypes.CDLL(name, use_errno=True) if name else ctypes.CDLL(None, use_errno=True)
    except OSError:
        return None


def _sched(p: RtParams, warnings: list[str]) -> bool:
    if not p.sched_fifo:
        return False
    if not hasattr(os, "sched_setscheduler"):
        warnings.append("SCHED_FIFO not available on this OS; running at normal priority")
        return False
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(p.priority))
        return True
    except PermissionError:
        warnings.append(f"SCHED_FIFO priority {p.priority} not permitted (needs "
                        "CAP_SYS_NICE or RLIMIT_RTPRIO, see docs/deploy/README.md); "
                        "running at normal priority: expect ms-scale wake-up jitter")
    except OSError as exc:
        warnings.append(f"SCHED_FIFO failed: {exc}; running at normal priority")
    return False


def _pin(p: RtParams, warnings: list[str]) -> int:
    if p.cpu < 0:
        return -1
    try:
        os.sched_setaffinity(0, {p.cpu})
        return p.cpu
    except (OSError, AttributeError) as exc:
        warnings.append(f"cannot pin to CPU {p.cpu}: {exc}")
        return -1


def _mlock(p: RtParams, warnings: list[str]) -> bool:
    if not p.mlockall:
        return False
    libc = _libc()
    if libc is None or not hasattr(libc, "mlockall"):
        warnings.append("mlockall not available; pages may fault in during the run")
        return False
    if libc.mlockall(_MCL_CURRENT | _MCL_FUTURE) != 0:
        err = ctypes.get_errno()
        warnings.append(f"mlockall failed ({os.strerror(err)}; raise RLIMIT_MEMLOCK, "
                        "LimitMEMLOCK=infinity in the systemd unit); pages may fault in")
        return False
    return True


def setup_realtime(p: RtParams) -> RtReport:
    """Apply ``p`` to the current process; never raises for a refused permission."""
    warnings: list[str] = []
    extra = [t.name for t in threading.enumerate() if t is not threading.main_thread()]
    if extra:
        warnings.append(f"Python threads alive in the loop process: {extra} (the GIL will "
                        "add switch-interval delays to ticks)")
    fifo = _sched(p, warnings)
    cpu = _pin(p, warnings)
    locked = _mlock(p, warnings)
    frozen = False
    if p.gc_freeze:
        gc.collect()
        gc.freeze()
        frozen = True
    return RtReport(fifo, p.priority if fifo else 0, cpu, locked, frozen, tuple(warnings))


def undo_realtime(report: RtReport) -> None:
    """Back to normal scheduling and paging (tests, or a SIL run inside a larger process)."""
    if report.sched_fifo:
        with contextlib.suppress(OSError):
            os.sched_setscheduler(0, os.SCHED_OTHER, os.sched_param(0))
    if report.mlockall:
        libc = _libc()
        if libc is not None:
            libc.munlockall()
    if report.gc_frozen:
        gc.unfreeze()

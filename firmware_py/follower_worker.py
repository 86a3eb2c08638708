"""The follower worker process: ``python -m firmware_py.follower_worker SHM_PATH LOOP_PID``.

Reads the pickled follower from stdin, maps the shared page of ``ProcessRunner``, sets the
ready word, then polls the input sequence number every ``POLL_S``. For each new input: apply
a pending reset, step, publish ``(delta_c, n_c or NaN, error flag, compute time)`` and the
input's sequence number. It exits when the loop asks it to (state word) or is gone, and
never takes down the loop: an exception is published as an error text.
"""

from __future__ import annotations

import math
import mmap
import os
import pickle
import sys
import time
from pathlib import Path

from firmware_py.control.base import FollowerInput, fallback_level
from firmware_py.follower_runner import (
    D_IN,
    D_LEVEL,
    D_OUT,
    ERR_BYTES,
    ERR_OFFSET,
    IN_FIELDS,
    POLL_S,
    Q_IN,
    Q_OUT,
    Q_READY,
    Q_RESET,
    SHM_SIZE,
    STOP,
)

__all__ = ["main"]


def main(argv: list[str]) -> int:
    path, loop_pid = argv[0], int(argv[1])
    follower = pickle.loads(sys.stdin.buffer.read())
    fd = os.open(path, os.O_RDWR)
    mm = mmap.mmap(fd, SHM_SIZE)
    os.close(fd)
    q = memoryview(mm)[: 8 * 24].cast("Q")
    d = memoryview(mm)[: 8 * 24].cast("d")
    resets, done = q[Q_RESET], q[Q_IN]
    q[Q_READY] = 1
    checks = 0
    while q[Q_READY] != STOP:
        seq = q[Q_IN]
        if seq == done:
            time.sleep(POLL_S)
            checks += 1
            if checks % 2000 == 0 and os.getppid() != loop_pid:
                Path(path).unlink(missing_ok=True)  # the loop is gone and cannot clean up
                return 0
            continue
        done = seq
        if q[Q_RESET] != resets:
            resets = q[Q_RESET]
            follower.reset()
        _step(follower, mm, d)
        q[Q_OUT] = seq
    return 0


def _step(follower: object, mm: mmap.mmap, d: memoryview) -> None:
    t0 = time.perf_counter()
    try:
        out = follower.step(  # type: ignore[attr-defined]
            FollowerInput(*(d[D_IN + k] for k in range(len(IN_FIELDS)))))
        d[D_OUT] = out.delta_c_rad
        d[D_OUT + 1] = math.nan if out.n_c_rpm is None else out.n_c_rpm
        d[D_OUT + 2] = 0.0
        d[D_LEVEL] = fallback_level(follower.status())  # type: ignore[attr-defined]
    except Exception as exc:  # reported to the loop, which trips its failsafe
        text = f"{type(exc).__name__}: {exc}".encode(errors="replace")[:ERR_BYTES]
        mm[ERR_OFFSET:ERR_OFFSET + ERR_BYTES] = text.ljust(ERR_BYTES, b"\0")
        d[D_OUT + 2] = 1.0
    d[D_OUT + 3] = time.perf_counter() - t0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

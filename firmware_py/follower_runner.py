"""How the loop runs a path follower without letting it delay the 1 kHz tasks.

``InlineRunner``: ``follower.step`` inside the follower task of the tick (deterministic; for
lock-step SIL and for followers far cheaper than a tick, such as FDBS at ~20 us).

``ProcessRunner``: the follower lives in its own process (``firmware_py.follower_worker``).
At its period the loop writes the ``FollowerInput`` into a shared page and bumps a sequence
number (no system call); the worker polls that number every ``POLL_S`` (0.5 ms), steps, and
publishes the output with the input's sequence number; the loop checks it every tick (an
8-byte read) and uses the result as soon as it is there. A slow follower (the MPC) therefore
delays only its own output, never a tick: the inner loops keep the last rudder command,
samples posted while a step is still running are skipped and counted (``late``), and a
result missing for ``follower_timeout_s`` trips the controller failsafe. The worker is started
before the loop process takes SCHED_FIFO, so it runs at normal priority on the other core.
In lock-step mode the runner waits for each result (simulated time stands still meanwhile),
which keeps SIL runs deterministic.
"""

from __future__ import annotations

import math
import os
import pickle
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Protocol

from firmware_py.control.base import FollowerInput, FollowerOutput, PathFollower, fallback_level

__all__ = [
    "D_IN",
    "D_LEVEL",
    "D_OUT",
    "ERR_BYTES",
    "ERR_OFFSET",
    "IN_FIELDS",
    "POLL_S",
    "Q_IN",
    "Q_OUT",
    "Q_READY",
    "Q_RESET",
    "SHM_SIZE",
    "STOP",
    "FollowerRunner",
    "InlineRunner",
    "ProcessRunner",
]

IN_FIELDS = ("t_s", "e_m", "psi_tilde_rad", "u_mps", "r_radps", "v_mps", "p_radps",
             "phi_rad", "kappa_1pm", "delta_rad", "n_rpm")
# shared page: uint64 [in_seq, out_seq, reset_count, state]; float64 [12 inputs][fallback
# level][3 spare][4 outputs]; then 512 bytes of error text. state: 0 starting, 1 ready, 2 stop
Q_IN, Q_OUT, Q_RESET, Q_READY = 0, 1, 2, 3
STOP = 2
POLL_S = 0.0005
D_IN, D_LEVEL, D_OUT = 4, 16, 20  # float64 indices (after the 4 uint64 words)
ERR_OFFSET, ERR_BYTES = 8 * 24, 512
SHM_SIZE = ERR_OFFSET + ERR_BYTES


class FollowerRunner(Protocol):
    """What the loop needs from a runner: submit at the period, poll every tick."""

    name: str
    period_s: float
    error: str | None
    late: int
    level: int       # fallback level of the last result (control.base.FALLBACK_LEVELS)
    exec_s: float    # compute time of the last step

    def reset(self) -> None: ...

    def submit(self, inp: FollowerInput) -> None: ...

    def poll(self) -> FollowerOutput | None: ...

    def close(self) -> None: ...


class InlineRunner:
    """Steps the follower in the calling tick; exceptions are caught and reported."""

    def __init__(self, follower: PathFollower) -> None:
        self.follower = follower
        self.name, self.period_s = follower.name, follower.period_s
        self.error: str | None = None
        self.late = 0
        self.level, self.exec_s = 0, 0.0
        self._out: FollowerOutput | None = None

    def reset(self) -> None:
        self.follower.reset()
        self._out, self.error = None, None

    def submit(self, inp: FollowerInput) -> None:
        t0 = time.perf_counter()
        try:
            self._out = self.follower.step(inp)
            self.level = fallback_level(self.follower.status())
        except Exception as exc:  # the loop must never crash on a controller
            self.error = f"{type(exc).__name__}: {exc}"[:ERR_BYTES]
        self.exec_s = time.perf_counter() - t0

    def poll(self) -> FollowerOutput | None:
        out, self._out = self._out, None
        return out

    def status(self) -> object:
        return self.follower.status()

    def close(self) -> None:
        """Nothing to release."""


class ProcessRunner:
    """The follower in a worker process; see the module docstring."""

    def __init__(self, follower: PathFollower, *, lockstep: bool, timeout_s: float = 5.0,
                 shm_dir: str | None = None) -> None:
        import mmap

        self.name, self.period_s = follower.name, follower.period_s
        self.lockstep, self.timeout_s = lockstep, timeout_s
        self.error: str | None = None
        self.late = 0
        self.level, self.exec_s = 0, 0.0
        fd, name = tempfile.mkstemp(prefix="wavepilot-follower-", dir=shm_dir or _shm_dir())
        self._path = Path(name)
        os.ftruncate(fd, SHM_SIZE)
        self._mm = mmap.mmap(fd, SHM_SIZE)
        os.close(fd)
        self._q = memoryview(self._mm)[: 8 * 24].cast("Q")
        self._d = memoryview(self._mm)[: 8 * 24].cast("d")
        self._proc = subprocess.Popen(
            [sys.executable, "-m", "firmware_py.follower_worker", str(self._path),
             str(os.getpid())], stdin=subprocess.PIPE, close_fds=True)
        assert self._proc.stdin is not None
        self._proc.stdin.write(pickle.dumps(follower))
        self._proc.stdin.close()
        self._seen = 0
        self._stale = -1  # sequence number of a result computed before the last reset
        self._pending = False
        self._open = True
        self._wait_ready()

    def _wait_ready(self) -> None:
        t_end = time.monotonic() + 30.0
        while not self._q[Q_READY]:
            if self._proc.poll() is not None:
                raise RuntimeError(f"follower worker exited with {self._proc.returncode} "
                                   f"before it was ready")
            if time.monotonic() > t_end:
                raise RuntimeError("follower worker not ready after 30 s")
            time.sleep(0.005)

    def reset(self) -> None:
        self._q[Q_RESET] += 1
        self.error = None
        if self._pending:  # the step in flight predates the reset: drop its result
            self._stale = self._q[Q_IN]

    def submit(self, inp: FollowerInput) -> None:
        if self._pending:
            self.late += 1  # the previous step has not finished: skip this sample
            return
        d = self._d
        for k, name in enumerate(IN_FIELDS):
            d[D_IN + k] = getattr(inp, name)
        self._q[Q_IN] += 1
        self._pending = True

    def poll(self) -> FollowerOutput | None:
        q = self._q
        if self.lockstep and self._pending:
            t_end = time.monotonic() + self.timeout_s
            while q[Q_OUT] != q[Q_IN] and time.monotonic() < t_end and self._alive():
                time.sleep(0)
        seq = q[Q_OUT]
        if seq == self._seen:
            if self._pending and not self._alive():
                self._pending = False
                self.error = f"follower worker exited with status {self._proc.returncode}"
            return None
        self._seen = seq
        self._pending = seq != q[Q_IN]
        if seq == self._stale:
            return None
        d = self._d
        self.exec_s = d[D_OUT + 3]
        if d[D_OUT + 2] != 0.0:
            raw = bytes(self._mm[ERR_OFFSET:ERR_OFFSET + ERR_BYTES]).rstrip(b"\0")
            self.error = raw.decode(errors="replace") or "follower worker error"
            return None
        n_c = d[D_OUT + 1]
        self.level = int(d[D_LEVEL])
        return FollowerOutput(d[D_OUT], None if math.isnan(n_c) else n_c)

    def status(self) -> object:
        return None

    def _alive(self) -> bool:
        return self._proc.poll() is None

    def close(self) -> None:
        if self._open:
            self._open = False
            self._q[Q_READY] = STOP
            try:
                self._proc.wait(timeout=5.0)
            except subprocess.TimeoutExpired:
                self._proc.kill()
                self._proc.wait()
            self._q.release()
            self._d.release()
            self._mm.close()
            self._path.unlink(missing_ok=True)


def _shm_dir() -> str | None:
    return "/dev/shm" if os.path.isdir("/dev/shm") and os.access("/dev/shm", os.W_OK) else None

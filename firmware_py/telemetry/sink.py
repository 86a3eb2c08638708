"""Where the loop's telemetry goes: a ring, drained in-process (lock-step) or by a writer
process (real time), or discarded when no log was asked for.

The loop packs one sample per tick straight into the ring (``ring``) and calls ``event`` for
the rare mode/failsafe records. ``flush`` is the lock-step drain (a task every
``log_flush_ticks``); with a writer process the loop never touches the file.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from firmware_py.telemetry.logfile import LogFile, drain_ring
from firmware_py.telemetry.record import KIND_EVENT, SAMPLE_SIZE
from firmware_py.telemetry.ring import TelemetryRing

__all__ = ["TelemetrySink", "event_payload"]


def event_payload(data: dict[str, Any]) -> bytes:
    """JSON padded with spaces to the slot payload size; long texts are shortened to fit."""
    raw = json.dumps(data).encode()
    while len(raw) > SAMPLE_SIZE:
        key = max((k for k, v in data.items() if isinstance(v, str)),
                  key=lambda k: len(data[k]), default=None)
        if key is None or len(data[key]) < 4:
            raw = json.dumps({"type": data.get("type", "event"), "truncated": True}).encode()
            break
        data = {**data, key: data[key][: len(data[key]) - (len(raw) - SAMPLE_SIZE) - 4] + "..."}
        raw = json.dumps(data).encode()
    return raw.ljust(SAMPLE_SIZE, b" ")


class TelemetrySink:
    """Owns the ring and, depending on the mode, the log file or the writer process."""

    def __init__(self, ring: TelemetryRing, log: LogFile | None = None,
                 writer: subprocess.Popen | None = None, log_path: Path | None = None) -> None:
        self.ring, self.log, self.writer = ring, log, writer
        self.log_path = log_path
        self.dropped_events = 0

    @classmethod
    def in_process(cls, slots: int, log_path: str | Path | None, header: dict[str, Any],
                   fsync_interval_s: float = 0.5) -> TelemetrySink:
        ring = TelemetryRing.create(slots)
        log = None if log_path is None else LogFile.create(log_path, header, fsync_interval_s)
        return cls(ring, log, None, None if log_path is None else Path(log_path))

    @classmethod
    def with_writer_process(cls, slots: int, log_path: str | Path, header: dict[str, Any],
                            fsync_interval_s: float = 0.5) -> TelemetrySink:
        """Shared ring in /dev/shm and a writer process appending to ``log_path``."""
        LogFile.create(log_path, header, fsync_interval_s).close()
        shm = "/dev/shm" if os.access("/dev/shm", os.W_OK) else None
        fd, name = tempfile.mkstemp(prefix="wavepilot-ring-", dir=shm)
        os.close(fd)
        ring = TelemetryRing.create(slots, name)
        writer = subprocess.Popen(
            [sys.executable, "-m", "firmware_py.telemetry.writer_proc", name, str(log_path),
             str(fsync_interval_s), str(os.getpid())], close_fds=True)
        return cls(ring, None, writer, Path(log_path))

    def event(self, tick: int, data: dict[str, Any]) -> None:
        if not self.ring.put_payload(event_payload(data), KIND_EVENT, tick):
            self.dropped_events += 1

    def flush(self) -> None:
        """Lock-step drain; discards when there is neither a log nor a writer."""
        if self.log is not None:
            drain_ring(self.ring, self.log)
        elif self.writer is None:
            self.ring.tail = self.ring.head

    def close(self, timeout_s: float = 10.0) -> None:
        if self.ring.view is None:
            return
        self.flush()
        self.ring.mark_closed()
        if self.writer is not None:
            try:
                self.writer.wait(timeout=timeout_s)
            except subprocess.TimeoutExpired:
                self.writer.kill()
                self.writer.wait()
        if self.log is not None:
            self.log.close()
        self.ring.close()

    @property
    def overflow(self) -> int:
        return self.ring.overflow if self.ring.view is not None else 0

    def wait_drained(self, timeout_s: float = 5.0) -> bool:
        """Real time: wait until the writer has consumed everything so far."""
        t_end = time.monotonic() + timeout_s
        while self.ring.tail < self.ring.head and time.monotonic() < t_end:
            time.sleep(0.005)
        return self.ring.tail >= self.ring.head

"""The log writer process: ``python -m firmware_py.telemetry.writer_proc RING LOG FSYNC PID``.

Attaches to the loop's shared ring, appends every complete slot to the log every 20 ms,
fsyncs every ``FSYNC`` seconds, and exits after a final drain when the loop marks the ring
closed or when the loop process is gone (kill -9: what was in the ring still reaches the file).
It runs at normal priority: file-system stalls never reach the 1 kHz process.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

from firmware_py.telemetry.logfile import LogFile, drain_ring
from firmware_py.telemetry.ring import TelemetryRing

__all__ = ["main"]

POLL_S = 0.02


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return os.getppid() == pid


def main(argv: list[str]) -> int:
    ring_path, log_path, fsync_s, parent = argv[0], argv[1], float(argv[2]), int(argv[3])
    ring = TelemetryRing.attach(ring_path)
    log = LogFile.append(log_path, fsync_s)
    try:
        while True:
            drain_ring(ring, log)
            if ring.closed or not _alive(parent):
                drain_ring(ring, log)
                return 0
            time.sleep(POLL_S)
    finally:
        log.close()
        ring.close()
        if not _alive(parent):  # the owner cannot remove its shared ring any more
            Path(ring_path).unlink(missing_ok=True)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

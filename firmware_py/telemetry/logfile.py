"""The durable onboard log (``.wplog``): append-only records, CRC-checked, batched writes.

Writing: ``LogFile.create(path, header)`` writes the header record (JSON: format, the sample
layout, units, configuration) and fsyncs; ``drain_ring(ring, log)`` moves every complete ring
slot to the file in as few ``os.write`` calls as possible (contiguous slots are written straight
from the ring's memory), then fsyncs at most every ``fsync_interval_s``. The file is opened
``O_APPEND`` and never rewritten.

Reading: ``read_log(path)`` walks the records, accepts only complete ones (magic, both seq
copies and the CRC agree), resynchronises on the magic after a corrupt record and reports a
torn tail (an interrupted last write) instead of failing. So after kill -9 everything that
reached the page cache is readable; after a power loss, everything up to the last fsync.
"""

from __future__ import annotations

import json
import os
import struct
import time
import zlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from firmware_py.telemetry.record import (
    HEADER,
    KIND_EVENT,
    KIND_HEADER,
    KIND_SAMPLE,
    MAGIC,
    SAMPLE_FIELDS,
    SAMPLE_SIZE,
    SLOT_SIZE,
    TRAILER,
    VERSION,
)
from firmware_py.telemetry.ring import TelemetryRing

__all__ = ["LogContents", "LogFile", "drain_ring", "frame_record", "read_log",
           "sample_dtype"]

_MAX_PAYLOAD = 1 << 20


def frame_record(kind: int, seq: int, payload: bytes) -> bytes:
    """One complete record (header, payload, seq, CRC)."""
    head = HEADER.pack(MAGIC, kind, VERSION, len(payload), seq)
    body = head + payload + struct.pack("<Q", seq)
    return body + struct.pack("<I", zlib.crc32(body[2:]))


class LogFile:
    """Append-only log file with batched fsync."""

    def __init__(self, fd: int, path: Path, fsync_interval_s: float) -> None:
        self.fd, self.path, self.fsync_interval_s = fd, path, fsync_interval_s
        self._last_sync = time.monotonic()
        self.bytes_written = 0
        self.records_written = 0

    @classmethod
    def create(cls, path: str | Path, header: dict[str, Any],
               fsync_interval_s: float = 0.5) -> LogFile:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC | os.O_APPEND, 0o644)
        log = cls(fd, path, fsync_interval_s)
        log.write(frame_record(KIND_HEADER, 0, json.dumps(header).encode()))
        os.fsync(fd)
        return log

    @classmethod
    def append(cls, path: str | Path, fsync_interval_s: float = 0.5) -> LogFile:
        """Open an existing log (written by another process) for appending."""
        path = Path(path)
        return cls(os.open(path, os.O_WRONLY | os.O_APPEND), path, fsync_interval_s)

    def write(self, data: bytes | memoryview) -> None:
        view = memoryview(data)
        while view:
            n = os.write(self.fd, view)
            self.bytes_written += n
            view = view[n:]

    def maybe_fsync(self, force: bool = False) -> None:
        now = time.monotonic()
        if force or now - self._last_sync >= self.fsync_interval_s:
            os.fsync(self.fd)
            self._last_sync = now

    def close(self) -> None:
        if self.fd >= 0:
            os.fsync(self.fd)
            os.close(self.fd)
            self.fd = -1


def drain_ring(ring: TelemetryRing, log: LogFile) -> int:
    """Move all complete slots from ``ring`` to ``log``; returns the number of records."""
    view, slots = ring.view, ring.slots
    tail, head = ring.tail, ring.head
    done = 0
    seq_at, end_at, crc_at = 8, HEADER.size + SAMPLE_SIZE, HEADER.size + SAMPLE_SIZE + 8
    while tail < head:
        run = min(head - tail, slots - tail % slots)
        start = ring.slot_offset(tail)
        ok = 0
        for k in range(run):
            off = start + k * SLOT_SIZE
            seq = struct.unpack_from("<Q", view, off + seq_at)[0]
            if struct.unpack_from("<Q", view, off + end_at)[0] != seq:
                break  # the producer is still writing this slot (weak memory order)
            struct.pack_into("<I", view, off + crc_at, zlib.crc32(view[off + 2:off + crc_at]))
            ok += 1
        if ok:
            log.write(view[start:start + ok * SLOT_SIZE])
            tail += ok
            done += ok
            ring.tail = tail
        if ok < run:
            break
    log.records_written += done
    if done:
        log.maybe_fsync()
    return done


def sample_dtype() -> np.dtype:
    """numpy dtype of one sample payload (packed, little-endian)."""
    return np.dtype([(name, "<" + code.replace("d", "f8").replace("B", "u1")
                      .replace("I", "u4")) for name, code, _ in SAMPLE_FIELDS])


@dataclass
class LogContents:
    """What ``read_log`` found: header, samples (structured array), events, integrity."""

    path: Path
    header: dict[str, Any]
    samples: np.ndarray
    sample_ticks: np.ndarray
    events: list[dict[str, Any]] = field(default_factory=list)
    records: int = 0
    corrupt_records: int = 0
    skipped_bytes: int = 0
    torn_tail_bytes: int = 0


_SHORT = -1  # a record header that runs past the end of the data (torn tail)


def _parse(data: bytes, pos: int) -> tuple[int, int, int, bytes] | int | None:
    """(kind, seq, next_pos, payload) of a valid record at ``pos``; ``_SHORT`` if it is cut
    off by the end of the data; None if invalid."""
    n = len(data)
    if data[pos:pos + 2] != MAGIC[: n - pos]:
        return None
    if n - pos < HEADER.size:
        return _SHORT
    _magic, kind, version, length, seq = HEADER.unpack_from(data, pos)
    if version != VERSION or length > _MAX_PAYLOAD:
        return None
    end = pos + HEADER.size + length
    if end + TRAILER.size > n:
        return _SHORT
    seq2, crc = TRAILER.unpack_from(data, end)
    if seq2 != seq or crc != zlib.crc32(data[pos + 2:end + 8]):
        return None
    return kind, seq, end + TRAILER.size, data[pos + HEADER.size:end]


def read_log(path: str | Path) -> LogContents:
    """Read every complete record of a ``.wplog``; raise ``ValueError`` if it has no header."""
    path = Path(path)
    data = path.read_bytes()
    first = _parse(data, 0)
    if not isinstance(first, tuple) or first[0] != KIND_HEADER:
        raise ValueError(f"{path}: not a wavepilot log (no valid header record)")
    header = json.loads(first[3])
    out = LogContents(path, header, np.empty(0, sample_dtype()), np.empty(0, np.uint64))
    payloads, ticks = bytearray(), []
    pos, out.records = first[2], 1
    while pos < len(data):
        rec = _parse(data, pos)
        if rec == _SHORT and not _valid_record_after(data, pos):
            out.torn_tail_bytes = len(data) - pos
            break
        if not isinstance(rec, tuple):
            nxt = data.find(MAGIC, pos + 1)
            nxt = len(data) if nxt < 0 else nxt
            out.corrupt_records += 1
            out.skipped_bytes += nxt - pos
            pos = nxt
            continue
        kind, seq, pos, payload = rec
        out.records += 1
        if kind == KIND_SAMPLE and len(payload) == SAMPLE_SIZE:
            payloads += payload
            ticks.append(seq)
        elif kind == KIND_EVENT:
            out.events.append({"tick": seq, **json.loads(payload)})
    out.samples = np.frombuffer(bytes(payloads), sample_dtype())
    out.sample_ticks = np.asarray(ticks, np.uint64)
    return out


def _valid_record_after(data: bytes, pos: int) -> bool:
    """Is there any complete record after ``pos``? (a bad length, not a torn tail)"""
    nxt = data.find(MAGIC, pos + 1)
    while nxt >= 0:
        if isinstance(_parse(data, nxt), tuple):
            return True
        nxt = data.find(MAGIC, nxt + 1)
    return False

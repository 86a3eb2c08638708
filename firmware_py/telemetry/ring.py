"""The telemetry ring: preallocated record slots between the 1 kHz loop and the log writer.

Single producer (the loop), single consumer (the drainer: in-process in lock-step, the writer
process on the boat). Each slot holds one complete log record (firmware_py.telemetry.record)
except its CRC, which the consumer fills in before it writes the slot to disk, so the loop
packs one struct per tick and nothing else. The ring lives in a ``bytearray`` or in a
shared ``mmap`` file (``/dev/shm``) that another process attaches to.

Ring header (8 x uint64): magic, slots, slot size, head (records written), tail (records
consumed), closed flag, overflow count, producer pid. The producer never overwrites an unread
slot: when the ring is full the new record is dropped and counted (``overflow``); with 16 s of
slots and a writer draining every 20 ms that means the writer is dead.
"""

from __future__ import annotations

import mmap
import os
import struct
from pathlib import Path

from firmware_py.telemetry.record import (
    HEADER,
    KIND_SAMPLE,
    MAGIC,
    SAMPLE_SIZE,
    SLOT_SIZE,
    TRAILER,
    VERSION,
)

__all__ = ["TelemetryRing"]

_RING_MAGIC = int.from_bytes(b"WPRING01", "little")
_HDR_BYTES = 64
_HEAD, _TAIL, _CLOSED, _OVERFLOW = 3, 4, 5, 6


class TelemetryRing:
    """Use ``create`` (producer side) or ``attach`` (consumer in another process)."""

    def __init__(self, buf: bytearray | mmap.mmap, path: Path | None, owner: bool) -> None:
        self.buf = buf
        self.path, self.owner = path, owner
        self.view = memoryview(buf)
        self.hv = self.view[:_HDR_BYTES].cast("Q")
        if self.hv[0] != _RING_MAGIC or self.hv[2] != SLOT_SIZE:
            self.close()
            raise ValueError(f"telemetry ring {path}: not a ring of this format "
                             f"(slot size {SLOT_SIZE})")
        self.slots = int(self.hv[1])
        self._pack_header = HEADER.pack_into
        self._pack_trailer = TRAILER.pack_into

    @classmethod
    def create(cls, slots: int, path: str | Path | None = None) -> TelemetryRing:
        """A new ring; with ``path`` it is a shared file (created, truncated)."""
        if slots < 2:
            raise ValueError(f"telemetry ring needs at least 2 slots, got {slots}")
        size = _HDR_BYTES + slots * SLOT_SIZE
        buf: bytearray | mmap.mmap
        if path is None:
            buf = bytearray(size)
        else:
            path = Path(path)
            fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_TRUNC, 0o600)
            try:
                os.ftruncate(fd, size)
                buf = mmap.mmap(fd, size)
            finally:
                os.close(fd)
        struct.pack_into("<8Q", buf, 0, _RING_MAGIC, slots, SLOT_SIZE, 0, 0, 0, 0, os.getpid())
        return cls(buf, None if path is None else Path(path), True)

    @classmethod
    def attach(cls, path: str | Path) -> TelemetryRing:
        path = Path(path)
        fd = os.open(path, os.O_RDWR)
        try:
            buf = mmap.mmap(fd, os.fstat(fd).st_size)
        finally:
            os.close(fd)
        return cls(buf, path, False)

    # -- producer -----------------------------------------------------------------------
    def next_payload_offset(self) -> int:
        """Where to pack the next payload; -1 when the ring is full (record dropped)."""
        hv = self.hv
        head = hv[_HEAD]
        if head - hv[_TAIL] >= self.slots:
            hv[_OVERFLOW] += 1
            return -1
        return _HDR_BYTES + (head % self.slots) * SLOT_SIZE + HEADER.size

    def commit(self, payload_offset: int, kind: int, seq: int) -> None:
        """Frame the payload packed at ``payload_offset`` and publish it."""
        start = payload_offset - HEADER.size
        self._pack_header(self.buf, start, MAGIC, kind, VERSION, SAMPLE_SIZE, seq)
        self._pack_trailer(self.buf, payload_offset + SAMPLE_SIZE, seq, 0)
        self.hv[_HEAD] += 1

    def put_payload(self, payload: bytes, kind: int, seq: int) -> bool:
        """Copy a ready payload (events; padded to the sample size) into the next slot."""
        if len(payload) != SAMPLE_SIZE:
            raise ValueError(f"ring payload must be {SAMPLE_SIZE} bytes, got {len(payload)}")
        off = self.next_payload_offset()
        if off < 0:
            return False
        self.buf[off:off + SAMPLE_SIZE] = payload
        self.commit(off, kind, seq)
        return True

    def put_sample_bytes(self, payload: bytes, seq: int) -> bool:
        return self.put_payload(payload, KIND_SAMPLE, seq)

    # -- state ---------------------------------------------------------------------------
    @property
    def head(self) -> int:
        return int(self.hv[_HEAD])

    @property
    def tail(self) -> int:
        return int(self.hv[_TAIL])

    @tail.setter
    def tail(self, value: int) -> None:
        self.hv[_TAIL] = value

    @property
    def overflow(self) -> int:
        return int(self.hv[_OVERFLOW])

    @property
    def closed(self) -> bool:
        return bool(self.hv[_CLOSED])

    def mark_closed(self) -> None:
        """The producer is done: the consumer drains what is left and stops."""
        self.hv[_CLOSED] = 1

    def slot_offset(self, index: int) -> int:
        return _HDR_BYTES + (index % self.slots) * SLOT_SIZE

    def close(self) -> None:
        """Release the views and the mapping; the owner removes a shared file."""
        for name in ("hv", "view"):
            v = getattr(self, name, None)
            if v is not None:
                v.release()
                setattr(self, name, None)
        if isinstance(self.buf, mmap.mmap) and not self.buf.closed:
            self.buf.close()
        if self.owner and self.path is not None:
            self.path.unlink(missing_ok=True)

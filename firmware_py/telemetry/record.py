"""The onboard log's record format: framing, the per-tick sample layout, event records.

Every record, on disk and in the shared ring, is::

    offset  size  field
    0       2     magic b"WP"
    2       1     kind (1 header JSON, 2 sample, 3 event JSON)
    3       1     format version (2)
    4       4     payload length P (uint32, little-endian)
    8       8     seq (uint64): the loop tick for samples and events, 0 for the header
    16      P     payload
    16+P    8     seq again (torn-write check)
    24+P    4     CRC-32 (zlib) of bytes [2, 24+P)

A reader accepts a record only if magic, both seq copies and the CRC agree; after a kill -9
or power loss the file is readable up to the last complete record (firmware_py.telemetry.
logfile). Samples are fixed size; event payloads are JSON padded with spaces to the sample
size so that every ring slot has the same size.
"""

from __future__ import annotations

import struct

__all__ = ["CRC_OFFSET", "HEADER", "KIND_EVENT", "KIND_HEADER", "KIND_SAMPLE", "MAGIC",
           "RECORD_OVERHEAD", "SAMPLE", "SAMPLE_FIELDS", "SAMPLE_SIZE", "SLOT_SIZE", "TRAILER",
           "VERSION", "record_size"]

MAGIC = b"WP"
VERSION = 2  # 2: follower_level and follower_exec_s added
KIND_HEADER, KIND_SAMPLE, KIND_EVENT = 1, 2, 3
HEADER = struct.Struct("<2sBBIQ")   # magic, kind, version, length, seq
TRAILER = struct.Struct("<QI")      # seq, crc
RECORD_OVERHEAD = HEADER.size + TRAILER.size  # 28 bytes

# (name, struct code, unit). The order is the order of the values in ``SAMPLE.pack``.
SAMPLE_FIELDS: tuple[tuple[str, str, str], ...] = (
    ("t_s", "d", "s"),
    ("mode", "B", "Mode code"),
    ("switch", "B", "Mode code"),
    ("failsafes", "I", "bit mask"),
    ("fix_x_m", "d", "m"),
    ("fix_y_m", "d", "m"),
    ("fix_psi_rad", "d", "rad"),
    ("fix_age_s", "d", "s"),
    ("carriage_mps", "d", "m/s"),
    ("carriage_age_s", "d", "s"),
    ("est_x_m", "d", "m"),
    ("est_y_m", "d", "m"),
    ("est_psi_rad", "d", "rad"),
    ("u_mps", "d", "m/s"),
    ("v_mps", "d", "m/s"),
    ("r_radps", "d", "rad/s"),
    ("e_m", "d", "m"),
    ("psi_tilde_rad", "d", "rad"),
    ("s_m", "d", "m"),
    ("follower_delta_rad", "d", "rad"),
    ("rudder_sp_rad", "d", "rad"),
    ("prop_sp_rpm", "d", "rpm"),
    ("rudder_port_rad", "d", "rad"),
    ("rudder_stbd_rad", "d", "rad"),
    ("prop_port_rpm", "d", "rpm"),
    ("prop_stbd_rpm", "d", "rpm"),
    ("op_rudder", "d", "-"),
    ("op_throttle", "d", "-"),
    ("v_rudder_port", "d", "V"),
    ("v_rudder_stbd", "d", "V"),
    ("v_prop_port", "d", "V"),
    ("v_prop_stbd", "d", "V"),
    ("lateness_s", "d", "s"),
    ("exec_s", "d", "s"),
    ("overruns", "I", "count"),
    ("missed_ticks", "I", "count"),
    ("sanitised", "I", "count"),
    ("follower_late", "I", "count"),
    ("follower_level", "B", "FALLBACK_LEVELS index"),
    ("follower_exec_s", "d", "s"),
)
SAMPLE = struct.Struct("<" + "".join(code for _, code, _ in SAMPLE_FIELDS))
SAMPLE_SIZE = SAMPLE.size
SLOT_SIZE = SAMPLE_SIZE + RECORD_OVERHEAD
CRC_OFFSET = HEADER.size + SAMPLE_SIZE + 8  # where the CRC sits in a ring slot


def record_size(payload_len: int) -> int:
    return payload_len + RECORD_OVERHEAD

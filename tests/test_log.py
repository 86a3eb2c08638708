"""The durable onboard log: round trip, CRC and torn-tail handling, kill -9, the CLI."""

import contextlib
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from firmware_py.main import open_onboard
from firmware_py.telemetry.logfile import LogFile, drain_ring, read_log
from firmware_py.telemetry.record import (
    HEADER,
    KIND_SAMPLE,
    SAMPLE_SIZE,
    SLOT_SIZE,
)
from firmware_py.telemetry.ring import TelemetryRing
from sim_bridge.boat.world import OperatorStepParams, StartParams, WorldScript
from tools.cli.main import main as cli

ROOT = Path(__file__).resolve().parents[1]
WP = [sys.executable, "-m", "tools.cli.main"]
WORLD = WorldScript(1, StartParams(0.0, 1.0, 0.0, 1.0, 1047.0),
                    (OperatorStepParams(0.0, "MANUAL", 0.0, 0.698),
                     OperatorStepParams(1.5, "AUTO", 0.0, 0.698)))


@pytest.fixture(scope="module")
def short_log(tmp_path_factory):
    path = tmp_path_factory.mktemp("log") / "run.wplog"
    ob = open_onboard(hal_options={"world": WORLD}, log_path=path)
    ob.loop.run_ticks(3000)
    modes = list(ob.loop.modes.transitions)
    ob.close()
    return path, modes


def test_every_tick_is_in_the_log_with_its_events(short_log):
    path, modes = short_log
    log = read_log(path)
    assert len(log.samples) == 3000 and log.records == 1 + 3000 + len(log.events)
    np.testing.assert_array_equal(log.sample_ticks, np.arange(3000))
    assert (log.corrupt_records, log.torn_tail_bytes) == (0, 0)
    assert log.samples["t_s"][-1] == pytest.approx(2.999)
    mode_events = [e for e in log.events if e["type"] == "mode"]
    assert [(e["from"], e["to"], e["t_s"]) for e in mode_events] == [
        (m.from_mode, m.to_mode, m.t_s) for m in modes] == [("MANUAL", "AUTO", 1.5)]
    assert log.header["format"] == "wavepilot-log" and log.header["path"]["kind"] == "line"
    assert log.samples["mode"][1499] == 0 and log.samples["mode"][1500] == 1


def test_a_corrupt_record_is_skipped_and_the_rest_read(short_log, tmp_path):
    path, _ = short_log
    data = bytearray(path.read_bytes())
    first = len(data) - 3000 * SLOT_SIZE - 10 * SLOT_SIZE  # somewhere in the samples
    start = data.find(b"WP", first)
    data[start + HEADER.size + 40] ^= 0xFF  # flip bits inside one sample's payload
    bad = tmp_path / "bad.wplog"
    bad.write_bytes(bytes(data))
    log = read_log(bad)
    assert log.corrupt_records == 1 and len(log.samples) == 2999
    assert log.skipped_bytes == SLOT_SIZE  # exactly one record lost, resynchronised after it


def test_a_torn_tail_is_reported_not_fatal(short_log, tmp_path):
    path, _ = short_log
    data = path.read_bytes()
    cut = tmp_path / "cut.wplog"
    cut.write_bytes(data[: len(data) - 100])  # the last record cut in the middle
    log = read_log(cut)
    assert 0 < log.torn_tail_bytes < SLOT_SIZE and log.corrupt_records == 0
    assert len(log.samples) == 2999  # all but the cut record (the last sample)


def test_ring_overflow_is_counted_and_a_half_written_slot_waits(tmp_path):
    ring = TelemetryRing.create(4)
    payload = bytes(SAMPLE_SIZE)
    assert all(ring.put_payload(payload, KIND_SAMPLE, k) for k in range(4))
    assert not ring.put_payload(payload, KIND_SAMPLE, 4) and ring.overflow == 1
    log = LogFile.create(tmp_path / "r.wplog", {"format": "wavepilot-log"})
    off = ring.slot_offset(1)
    ring.buf[off + HEADER.size + SAMPLE_SIZE] ^= 1  # the trailing seq copy of slot 1 is off
    assert drain_ring(ring, log) == 1  # slot 0 written, slot 1 waits for its producer
    ring.buf[off + HEADER.size + SAMPLE_SIZE] ^= 1
    assert drain_ring(ring, log) == 3
    log.close()
    assert len(read_log(tmp_path / "r.wplog").samples) == 4
    ring.close()


def _start(args, tmp_path):
    return subprocess.Popen(WP + args, cwd=ROOT, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, start_new_session=True)


def _wait_for(path: Path, size: int, proc, timeout=30.0):
    t_end = time.monotonic() + timeout
    while not (path.exists() and path.stat().st_size >= size):
        assert proc.poll() is None, proc.stderr.read().decode()
        assert time.monotonic() < t_end, "the run did not write its log"
        time.sleep(0.05)


def test_kill_9_lockstep_leaves_every_complete_record_readable(tmp_path):
    path = tmp_path / "killed.wplog"
    proc = _start(["sil", "--scenario", "line", "--duration", "600", "--log", str(path)],
                  tmp_path)
    _wait_for(path, 2000 * SLOT_SIZE, proc)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    log = read_log(path)
    n = len(log.samples)
    assert n >= 2000 and log.corrupt_records == 0 and log.torn_tail_bytes < SLOT_SIZE
    np.testing.assert_array_equal(log.sample_ticks, np.arange(n))  # no gap up to the end


def test_kill_9_realtime_writer_drains_what_the_loop_produced(tmp_path):
    path = tmp_path / "rt_killed.wplog"
    proc = _start(["sil", "--scenario", "line", "--duration", "60", "--realtime",
                   "--no-rt-setup", "--log", str(path)], tmp_path)
    _wait_for(path, 1000 * SLOT_SIZE, proc)
    time.sleep(0.5)
    os.kill(proc.pid, signal.SIGKILL)  # the loop process only; its writer survives it
    proc.wait()
    time.sleep(1.0)  # the writer notices, drains the ring, exits
    log = read_log(path)
    n = len(log.samples)
    # >= 1000 on disk when the wait ended + ~500 ticks in the 0.5 s before the kill (real
    # time; 1499 was seen once: the wait ends a tick or two after the 1000th record)
    assert n >= 1450 and log.corrupt_records == 0
    ticks = log.sample_ticks.astype(np.int64)
    assert ticks[0] == 0 and np.all(np.diff(ticks) >= 1)  # in order; real-time gaps counted
    assert int(np.sum(np.diff(ticks) - 1)) == int(log.samples["missed_ticks"][-1])
    with contextlib.suppress(ProcessLookupError, PermissionError):
        os.killpg(proc.pid, signal.SIGKILL)  # a writer that did not exit, if any


def test_cli_summary_and_export(short_log, tmp_path, capsys):
    path, _ = short_log
    assert cli(["log", "summary", str(path), "--json"]) == 0
    s = json.loads(capsys.readouterr().out)
    assert (s["samples"], s["missing_ticks"], s["corrupt_records"]) == (3000, 0, 0)
    assert s["modes"] == [{"t_s": 1.5, "from": "MANUAL", "to": "AUTO",
                           "reason": "operator switch"}]
    assert s["time_in_mode_s"]["AUTO"] == pytest.approx(1.5)
    assert s["commands"]["finite"] and s["commands"]["within_limits"]
    pytest.importorskip("rerun")
    out = tmp_path / "run.rrd"
    assert cli(["log", "export", str(path), "--rrd", str(out), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["samples"] == 300 and out.stat().st_size > 10000  # every 10th tick
    chunk = pytest.importorskip("rerun.chunk")
    entities = {c.entity_path for c in chunk.RrdReader(out).stream()}
    assert {"/tank/path", "/tank/track", "/tank/boat", "/rudder/setpoint_deg",
            "/prop/port_rpm", "/errors/e_m", "/mode/mode", "/timing/lateness_us",
            "/events"} <= entities


def test_cli_rejects_what_is_not_a_log(tmp_path, capsys):
    junk = tmp_path / "junk.wplog"
    junk.write_bytes(b"not a log at all")
    assert cli(["log", "summary", str(junk)]) == 2
    assert "not a wavepilot log" in capsys.readouterr().err
    assert cli(["log", "summary", str(tmp_path / "missing.wplog")]) == 2

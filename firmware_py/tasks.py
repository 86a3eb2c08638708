"""The declarative task table: (name, function, period in ticks, offset, time budget).

Each tick the scheduler runs every due task in table order and times it with
``time.perf_counter`` (a measurement, not control time: controllers never see it). Per task:
runs, budget overruns, worst and total execution time. Allocation-free per tick.

``LatenessHistogram`` keeps the wake-up lateness of every tick in 1 us bins (0-20 ms, the
last bin collects everything later), so percentiles are exact to a microsecond without
storing a sample per tick.
"""

from __future__ import annotations

import time
from array import array
from collections.abc import Callable
from dataclasses import dataclass

__all__ = ["LatenessHistogram", "Task", "TaskStats", "TaskTable"]


class Task:
    """One row of the table plus its counters."""

    __slots__ = ("budget_s", "exec_max_s", "exec_sum_s", "fn", "name", "offset", "overruns",
                 "period", "runs")

    def __init__(self, name: str, fn: Callable[[], None], period_ticks: int,
                 offset_ticks: int, budget_s: float) -> None:
        if period_ticks < 1 or not 0 <= offset_ticks < period_ticks or budget_s <= 0.0:
            raise ValueError(f"task {name!r}: need period >= 1, 0 <= offset < period and "
                             f"budget > 0; got {period_ticks}, {offset_ticks}, {budget_s}")
        self.name, self.fn = name, fn
        self.period, self.offset, self.budget_s = period_ticks, offset_ticks, budget_s
        self.runs = self.overruns = 0
        self.exec_max_s = self.exec_sum_s = 0.0


@dataclass(frozen=True, slots=True)
class TaskStats:
    """A task's counters, for the summary and the benchmark."""

    name: str
    period_ticks: int
    budget_us: float
    runs: int
    overruns: int
    exec_max_us: float
    exec_mean_us: float


class TaskTable:
    """Runs the due tasks of tick ``k``."""

    def __init__(self, tasks: list[Task]) -> None:
        names = [t.name for t in tasks]
        if len(set(names)) != len(names):
            raise ValueError(f"task names must be unique: {names}")
        self.tasks = tasks

    def run_tick(self, k: int) -> None:
        perf = time.perf_counter
        for task in self.tasks:
            if k % task.period == task.offset:
                t0 = perf()
                task.fn()
                dt = perf() - t0
                task.runs += 1
                task.exec_sum_s += dt
                if dt > task.exec_max_s:
                    task.exec_max_s = dt
                if dt > task.budget_s:
                    task.overruns += 1

    def stats(self) -> list[TaskStats]:
        return [TaskStats(t.name, t.period, t.budget_s * 1e6, t.runs, t.overruns,
                          t.exec_max_s * 1e6, t.exec_sum_s / t.runs * 1e6 if t.runs else 0.0)
                for t in self.tasks]


class LatenessHistogram:
    """1 us bins from 0 to ``max_us``; negative lateness counts as 0."""

    __slots__ = ("bins", "count", "max_s", "max_us")

    def __init__(self, max_us: int = 20000) -> None:
        self.max_us = max_us
        self.bins = array("q", bytes(8 * (max_us + 1)))
        self.count = 0
        self.max_s = 0.0

    def add(self, lateness_s: float) -> None:
        k = int(lateness_s * 1e6)
        if k < 0:
            k = 0
        elif k > self.max_us:
            k = self.max_us
        self.bins[k] += 1
        self.count += 1
        if lateness_s > self.max_s:
            self.max_s = lateness_s

    def percentile_us(self, q: float) -> float:
        """The ``q``-th percentile (0-100) in us: the upper edge of its bin, never above the
        largest lateness seen (so p50 <= max also when every tick was on time)."""
        if self.count == 0:
            return 0.0
        target = q / 100.0 * self.count
        acc = 0
        for k, n in enumerate(self.bins):
            acc += n
            if acc >= target and n:
                return self._capped(float(min(k + 1, self.max_us)))
        return self._capped(float(self.max_us))

    def _capped(self, edge_us: float) -> float:
        top = self.max_s * 1e6
        return top if edge_us > top + 1e-6 else edge_us

    def summary(self) -> dict[str, float]:
        return {"p50_us": self.percentile_us(50.0), "p99_us": self.percentile_us(99.0),
                "p999_us": self.percentile_us(99.9), "max_us": self.max_s * 1e6,
                "ticks": float(self.count)}

"""Benchmark plumbing: timing helpers and the one result line format."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

__all__ = ["Result", "best_of", "per_call_us"]


@dataclass(frozen=True, slots=True)
class Result:
    """A figure and the baseline measured in the same run; ``ratio = baseline / figure``."""

    name: str
    figure: float
    baseline: float
    unit: str
    baseline_name: str
    target: str = ""
    met: bool | None = None
    higher_is_better: bool = False

    @property
    def ratio(self) -> float:
        """How many times better the figure is than the baseline."""
        num, den = (self.figure, self.baseline) if self.higher_is_better \
            else (self.baseline, self.figure)
        return num / den if den else float("inf")

    def line(self) -> str:
        verdict = "" if self.met is None else ("  [met]" if self.met else "  [NOT MET]")
        target = f"  target: {self.target}" if self.target else ""
        return (f"{self.name:<44} {self.figure:12.4g} {self.unit:<6} | {self.baseline_name}: "
                f"{self.baseline:.4g} {self.unit}  (x{self.ratio:.1f}){target}{verdict}")


def best_of(fn: Callable[[], object], repeat: int = 5) -> float:
    """Best wall time of ``repeat`` calls [s] (the least disturbed one)."""
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def per_call_us(fn: Callable[[], object], calls: int, repeat: int = 5) -> float:
    """Best-of-``repeat`` mean cost of ``fn`` over ``calls`` calls [us]."""

    def loop() -> None:
        for _ in range(calls):
            fn()

    return best_of(loop, repeat) / calls * 1e6

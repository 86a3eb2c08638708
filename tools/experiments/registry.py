"""Experiment registry and result records (one JSON shape for FDBS and MPC experiments)."""

from __future__ import annotations

import importlib
import pkgutil
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["EXPERIMENTS", "Experiment", "ExperimentResult", "RunRecord", "experiment", "load_all"]


@dataclass(frozen=True)
class RunRecord:
    """One simulated run: its name, the parameters that define it, its metrics.

    ``series`` holds time histories for plots (``t`` plus named arrays); it is not in the JSON.
    """

    name: str
    params: dict[str, Any]
    metrics: dict[str, Any]
    series: dict[str, np.ndarray] = field(default_factory=dict, repr=False)

    def as_dict(self) -> dict[str, Any]:
        return {"name": self.name, "params": self.params, "metrics": self.metrics}


@dataclass(frozen=True)
class ExperimentResult:
    experiment: str
    runs: list[RunRecord]
    notes: dict[str, Any] = field(default_factory=dict)  # e.g. the seed's figures beside ours

    def as_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"experiment": self.experiment,
                               "runs": [r.as_dict() for r in self.runs]}
        if self.notes:
            out["notes"] = self.notes
        return out

    def run(self, name: str) -> RunRecord:
        for r in self.runs:
            if r.name == name:
                return r
        raise KeyError(f"{self.experiment}: no run named {name!r} "
                       f"(have {[r.name for r in self.runs]})")


@dataclass(frozen=True)
class Experiment:
    name: str
    help: str
    run: Callable[[], ExperimentResult]
    plot: Callable[[ExperimentResult, Path], None] | None = None


EXPERIMENTS: dict[str, Experiment] = {}


def experiment(name: str, help: str, plot: Callable[[ExperimentResult, Path], None] | None = None
               ) -> Callable[[Callable[[], ExperimentResult]], Callable[[], ExperimentResult]]:
    """Register ``fn() -> ExperimentResult`` as experiment ``name``."""

    def deco(fn: Callable[[], ExperimentResult]) -> Callable[[], ExperimentResult]:
        if name in EXPERIMENTS:
            raise ValueError(f"experiment {name!r} registered twice")
        EXPERIMENTS[name] = Experiment(name, help, fn, plot)
        return fn

    return deco


def load_all() -> dict[str, Experiment]:
    """Import every ``tools/experiments/exp_*.py`` so their experiments register."""
    import tools.experiments as pkg

    for info in pkgutil.iter_modules(pkg.__path__):
        if info.name.startswith("exp_"):
            importlib.import_module(f"tools.experiments.{info.name}")
    return EXPERIMENTS

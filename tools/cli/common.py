"""Shared CLI plumbing: JSON/text output, plot files, numbers for humans."""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any

__all__ = ["add_output_args", "emit", "finite_or_none", "new_figure", "save_figure"]


def add_output_args(parser: argparse.ArgumentParser, *, plot: bool = True) -> None:
    parser.add_argument("--json", action="store_true", help="print machine-readable JSON")
    if plot:
        parser.add_argument("--plot", metavar="FILE.png", type=Path, default=None,
                            help="write a PNG plot")


def finite_or_none(obj: Any) -> Any:
    """JSON has no NaN/inf: map them to null, recursively (numpy scalars become floats)."""
    if isinstance(obj, dict):
        return {k: finite_or_none(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [finite_or_none(v) for v in obj]
    if hasattr(obj, "tolist") and not isinstance(obj, (str, bytes)):
        return finite_or_none(obj.tolist())
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def emit(args: argparse.Namespace, payload: dict[str, Any], text: str) -> None:
    """JSON with ``--json``, else the human summary."""
    if getattr(args, "json", False):
        json.dump(finite_or_none(payload), sys.stdout, indent=2)
        sys.stdout.write("\n")
    else:
        sys.stdout.write(text.rstrip() + "\n")


def new_figure(rows: int, cols: int = 1, *, size: tuple[float, float] = (9.0, 7.0)):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(rows, cols, figsize=size, squeeze=False)
    return fig, axes


def save_figure(fig, path: Path) -> None:
    import matplotlib.pyplot as plt

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)

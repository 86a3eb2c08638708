"""Run the benchmarks: ``python -m tools.bench [NAME ...]`` (NAME filters ``bench_NAME``).

Exit status 1 when any target is not met, 0 otherwise.
"""

from __future__ import annotations

import importlib
import pkgutil
import sys

import tools.bench as pkg

__all__ = ["main"]


def main(argv: list[str]) -> int:
    wanted = set(argv)
    names = sorted(m.name for m in pkgutil.iter_modules(pkg.__path__)
                   if m.name.startswith("bench_"))
    unmet = 0
    for name in names:
        if wanted and name.removeprefix("bench_") not in wanted:
            continue
        print(f"== {name}", flush=True)
        for result in importlib.import_module(f"tools.bench.{name}").run():
            print(result.line(), flush=True)
            unmet += result.met is False
    print(f"== {unmet} target(s) not met" if unmet else "== all targets met")
    return 1 if unmet else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

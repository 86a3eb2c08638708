"""``wavepilot``: one console script; subcommands are discovered from ``tools/cli/cmd_*.py``.

Each command module defines ``register(subparsers) -> None`` and sets ``func(args) -> int`` on
its parser. Expected failures (bad config, bad input, model domain) print one clear line and
exit with status 2; nothing else is caught.
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys

from hal.params import ConfigError

__all__ = ["build_parser", "main"]


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="wavepilot",
        description="Path following with roll constraints for marine surface vessels: "
                    "S175 test-bed, FDBS and MPC path followers, onboard loop and SIL.")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    import tools.cli as pkg

    for info in sorted(pkgutil.iter_modules(pkg.__path__), key=lambda m: m.name):
        if info.name.startswith("cmd_"):
            importlib.import_module(f"tools.cli.{info.name}").register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except (ConfigError, ValueError, FileNotFoundError) as exc:
        print(f"wavepilot {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        return 0


if __name__ == "__main__":
    sys.exit(main())

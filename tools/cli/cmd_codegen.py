"""``wavepilot codegen mpc``: OSQP C code for the configured MPC, built as extension modules."""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from tools.cli.common import add_output_args, emit

__all__ = ["register"]


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("codegen", help="generate embedded solver code",
                       description="Generate OSQP C code for an MPC profile's QPs and build "
                                   "it as Python extension modules (backend 'osqp-codegen').")
    kinds = p.add_subparsers(dest="kind", required=True, metavar="KIND")
    m = kinds.add_parser("mpc", help="the one- or two-input MPC of an MPC config file")
    m.add_argument("--config", type=Path, required=True, help="MPC profile (config/mpc*.toml)")
    m.add_argument("--out", type=Path, required=True,
                   help="build directory (e.g. codegen_build/mpc; not committed)")
    m.add_argument("--no-build", action="store_true",
                   help="only write the C sources and the manifest")
    add_output_args(m, plot=False)
    m.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from tools.codegen.mpc_codegen import generate_mpc

    t0 = time.perf_counter()
    result = generate_mpc(args.config, args.out, build=not args.no_build)
    seconds = time.perf_counter() - t0
    lines = [f"generated {len(result.manifest['qps'])} OSQP solver(s) for {args.config} "
             f"in {result.out_dir} ({seconds:.1f} s, {'built' if result.built else 'not built'})"]
    for name, entry in result.manifest["qps"].items():
        lines.append(f"  {name}: {entry['n_var']} variables, {entry['n_con']} constraints, "
                     f"module {entry['module_file'] or '(not built)'}")
    lines.append(f"select it with [mpc.solver] backend = \"osqp-codegen\", codegen_dir = "
                 f"\"{result.out_dir}\"")
    emit(args, {**result.manifest, "out_dir": str(result.out_dir), "seconds": seconds},
         "\n".join(lines))
    return 0

"""``wavepilot codegen mpc``: the MPC's QPs as generated OSQP C code, built as extension modules.

For each linear model of the profile (one, or M1/M2/M3 for the switched two-input MPC) the QP
the onboard follower builds is handed to OSQP 1.x ``codegen`` in "matrices" mode (the
"vectors" mode has no rho adaptation: 2-19x more iterations here, divergence at Np = 160), and
our own small pybind11 binding (solve, vector update,
warm start: the bundled wrapper has no warm start and fetches pybind11 from the internet during
its CMake build). Sources are compiled offline with gcc/g++ -O2 against the pybind11 headers
installed from PyPI. Profiling stays off: OSQP 1.1.3's generated workspace initialiser does
not fill the profiling fields (timer, flags), so with profiling the workspace is corrupt; hence
the generated solver has an iteration limit but no time limit. ``manifest.json`` names each
module and the fingerprint of its QP; the ``osqp-codegen`` backend refuses a module built for
another configuration.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import sysconfig
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from firmware_py.control.mpc.backends import BIG, osqp_settings, qp_fingerprint
from firmware_py.control.mpc.params import load_mpc_config
from firmware_py.control.mpc.problem import build_qps
from firmware_py.control.mpc.qp import QpStructure
from tools.codegen.bindings import BINDINGS_CPP

__all__ = ["CodegenResult", "generate_mpc"]


@dataclass(frozen=True)
class CodegenResult:
    out_dir: Path
    manifest: dict
    built: bool


def _compilers() -> tuple[str, str]:
    cc, cxx = shutil.which("gcc") or shutil.which("cc"), shutil.which("g++") or shutil.which("c++")
    if cc is None or cxx is None:
        raise FileNotFoundError("codegen: needs a C and a C++ compiler (gcc, g++) on PATH")
    return cc, cxx


def _pybind11_include() -> str:
    try:
        import pybind11
    except ImportError:
        raise FileNotFoundError("codegen: pybind11 is not installed (pip install pybind11; "
                                "the project's 'codegen' extra)") from None
    return pybind11.get_include()


def _generate_sources(qp: QpStructure, settings: dict, folder: Path, prefix: str) -> None:
    import osqp

    solver = osqp.OSQP()
    q, lo, hi = qp.vectors(np.zeros(qp.layout.size))
    # finite bounds only: the generated update functions take them as given (inf -> no
    # convergence); 1e30 is what OSQP treats as infinity
    solver.setup(qp.P, q, qp.A, np.clip(lo, -BIG, BIG), np.clip(hi, -BIG, BIG), **settings)
    solver.codegen(str(folder), parameters="matrices", extension_name=None, prefix=prefix,
                   profiling_enable=False, force_rewrite=True)
    (folder / "emosqp.c").unlink(missing_ok=True)  # the example main() of the generator


def _run(cmd: list[str], cwd: Path) -> None:
    res = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if res.returncode != 0:
        raise RuntimeError(f"codegen: compile failed in {cwd}:\n{' '.join(cmd)}\n"
                           f"{res.stderr[-4000:]}")


def _build(folder: Path, prefix: str, module: str) -> Path:
    """Compile the generated C sources and the binding into ``folder/<module><EXT_SUFFIX>``."""
    cc, cxx = _compilers()
    includes = ["-I", str(folder), "-I", str(folder / "inc" / "public"),
                "-I", str(folder / "inc" / "private")]
    py_inc = ["-I", sysconfig.get_paths()["include"], "-I", _pybind11_include()]
    (folder / "bindings.cpp").write_text(BINDINGS_CPP.format(prefix=prefix, module=module))
    sources = [*sorted((folder / "src").glob("*.c")), folder / f"{prefix}workspace.c"]
    objects = [folder / "obj" / (s.stem + ".o") for s in sources]
    (folder / "obj").mkdir(exist_ok=True)
    jobs = [[cc, "-O2", "-fPIC", "-c", str(s), "-o", str(o), *includes]
            for s, o in zip(sources, objects, strict=True)]
    bind_obj = folder / "obj" / "bindings.o"
    jobs.append([cxx, "-O2", "-fPIC", "-std=c++17", "-fvisibility=hidden", "-c",
                 str(folder / "bindings.cpp"), "-o", str(bind_obj), *includes, *py_inc])
    with ThreadPoolExecutor(max_workers=2) as pool:  # this machine has 2 cores
        list(pool.map(lambda cmd: _run(cmd, folder), jobs))
    target = folder / (module + sysconfig.get_config_var("EXT_SUFFIX"))
    _run([cxx, "-shared", "-O2", "-o", str(target), *map(str, objects), str(bind_obj)],
         folder)
    return target


def generate_mpc(config_path: str | Path, out_dir: str | Path, *, build: bool = True
                 ) -> CodegenResult:
    """Generate (and build) the OSQP C solvers of the MPC profile ``config_path``."""
    config = load_mpc_config(config_path)
    out = Path(out_dir).resolve()
    out.mkdir(parents=True, exist_ok=True)
    settings = osqp_settings(config.params.solver)
    qps = build_qps(config)
    entries = {}
    for name, qp in qps.items():
        # the QP's fingerprint in the module name: CPython keeps one module object per
        # extension name, so two different QPs must never share one
        fingerprint = qp_fingerprint(qp)
        prefix, module = f"{name}_", f"wavepilot_mpc_{name}_{fingerprint}"
        folder = out / name
        if folder.exists():
            shutil.rmtree(folder)
        _generate_sources(qp, settings, folder, prefix)
        target = _build(folder, prefix, module) if build else None
        entries[name] = {"module": module, "fingerprint": fingerprint,
                         "module_file": str(target.relative_to(out)) if target else None,
                         "n_var": qp.n_var, "n_con": qp.n_con,
                         "nnz_P": int(qp.P.nnz), "nnz_A": int(qp.A.nnz)}
    import osqp

    manifest = {"config": str(Path(config_path).resolve()), "osqp_version": osqp.__version__,
                "python": sys.version.split()[0], "parameters": "matrices",
                "formulation": config.params.solver.formulation, "settings": settings,
                "qps": entries}
    (out / "manifest.json").write_text(json.dumps(manifest, indent=2) + "\n")
    return CodegenResult(out, manifest, build)

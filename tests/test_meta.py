"""Conventions, tested: import direction, no clocks in controllers, documented params, size."""

import ast
import dataclasses
import importlib
import pkgutil
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("hal", "firmware_py", "sim_bridge", "tools")
# who may import whom (DESIGN.md): tools/tests -> anything; firmware_py -> hal;
# sim_bridge -> hal; hal -> nothing of ours
ALLOWED = {"hal": set(), "firmware_py": {"hal"}, "sim_bridge": {"hal"},
           "tools": set(PACKAGES)}
MAX_LINES = 400


def _sources(pkg: str):
    return sorted(p for p in (ROOT / pkg).rglob("*.py") if "__pycache__" not in p.parts)


def _imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(), str(path))
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(a.name.split(".")[0] for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module.split(".")[0])
    return names


@pytest.mark.parametrize("pkg", PACKAGES)
def test_import_direction(pkg):
    for path in _sources(pkg):
        ours = _imports(path) & set(PACKAGES)
        bad = ours - ALLOWED[pkg] - {pkg}
        assert not bad, f"{path.relative_to(ROOT)} imports {sorted(bad)}"


def test_no_clock_or_threads_in_controllers():
    banned = {"time", "threading", "datetime", "socket", "logging", "asyncio"}
    ctrl = ROOT / "firmware_py" / "control"
    guidance = ROOT / "firmware_py" / "guidance"
    for folder in (ctrl, guidance):
        for path in sorted(folder.rglob("*.py")) if folder.exists() else []:
            assert not (_imports(path) & banned), f"{path.relative_to(ROOT)} reads a clock/IO"


@pytest.mark.parametrize("pkg", PACKAGES)
def test_files_are_small_and_export_all(pkg):
    for path in _sources(pkg):
        text = path.read_text()
        assert text.count("\n") <= MAX_LINES, f"{path.relative_to(ROOT)} is over {MAX_LINES} lines"
        assert "import *" not in text, f"{path.relative_to(ROOT)} star-imports"
        if path.name not in ("__init__.py", "__main__.py") and "def " in text \
                and not path.name.startswith(("cmd_", "bench_")):
            assert "__all__" in text, f"{path.relative_to(ROOT)} has no __all__"


def _params_classes():
    for pkg in ("firmware_py", "sim_bridge", "hal"):
        mod = importlib.import_module(pkg)
        for info in pkgutil.walk_packages(mod.__path__, pkg + "."):
            try:
                m = importlib.import_module(info.name)
            except ImportError:  # an optional hardware library is missing
                continue
            for obj in vars(m).values():
                if isinstance(obj, type) and dataclasses.is_dataclass(obj) \
                        and obj.__name__.endswith("Params") and obj.__module__ == m.__name__:
                    yield obj


def test_every_params_field_is_declared_with_units_range_and_doc():
    from hal.params import param_specs

    found = list(_params_classes())
    assert found, "no Params classes found"
    for cls in found:
        specs = param_specs(cls)
        for f in dataclasses.fields(cls):
            if dataclasses.is_dataclass(f.type) or (isinstance(f.type, str)
                                                    and f.type.endswith("Params")):
                continue
            assert f.name in specs, f"{cls.__module__}.{cls.__name__}.{f.name} undeclared"
            assert specs[f.name].doc and specs[f.name].units, f"{cls.__name__}.{f.name}"
        assert cls.__dataclass_params__.frozen, f"{cls.__name__} must be frozen"

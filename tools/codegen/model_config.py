"""Write the MPC's linear models (Table 4.2 M1/M2/M3) as config data for the firmware.

``wavepilot linearize --u 7 --write-config config/s175_linear_models.toml`` linearises the S175
at the straight run (M1) and the steady turns at delta_0 = +15 deg (M2, r > 0) and -15 deg
(M3) with the shaft trimmed for ``u`` straight ahead, finds r_c = |r(delta = -10 deg)| for
(4.15), and writes table ``speed_<u>mps``; tables of other speeds already in the file are kept.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from firmware_py.control.mpc.params import LinearModelParams, ModelSetParams
from hal.params import from_mapping, read_toml, to_mapping
from sim_bridge.s175.params import S175Params
from tools.linearize import find_equilibrium, linearize, trim_shaft_rpm

__all__ = ["model_set", "model_set_table", "write_model_config"]

MODEL_RUDDER_DEG = {"m1": 0.0, "m2": 15.0, "m3": -15.0}  # Table 4.2
R_C_RUDDER_DEG = -10.0                                     # (4.15)


def model_set_table(u_mps: float) -> str:
    """Table name for a model set made at ``u`` (7 -> speed_7mps, 9.5 -> speed_9p5mps)."""
    return f"speed_{u_mps:g}mps".replace(".", "p")


def model_set(params: S175Params, u_mps: float, *, sway_in_e: bool = True,
              n_rpm: float | None = None) -> ModelSetParams:
    """M1/M2/M3 and r_c at the shaft speed trimmed for ``u`` (or ``n_rpm``)."""
    n = trim_shaft_rpm(params, u_mps) if n_rpm is None else n_rpm
    models = {}
    for name, deg in MODEL_RUDDER_DEG.items():
        eq = find_equilibrium(params, delta_rad=math.radians(deg), n_rpm=n)
        lin = linearize(params, eq, sway_in_e=sway_in_e)
        models[name] = LinearModelParams(
            u_mps=eq.u_mps, v_mps=eq.v_mps, r_radps=eq.r_radps, phi_rad=eq.phi_rad,
            delta_rad=eq.delta_rad, n_rpm=eq.n_rpm,
            a6=tuple(tuple(float(v) for v in row) for row in lin.A6),
            b6=tuple(tuple(float(v) for v in row) for row in lin.B6))
    r_c = find_equilibrium(params, delta_rad=math.radians(R_C_RUDDER_DEG), n_rpm=n).r_radps
    straight = find_equilibrium(params, delta_rad=0.0, n_rpm=n)
    return ModelSetParams(u_ref_mps=straight.u_mps, n_ref_rpm=n, r_c_radps=abs(r_c),
                          sway_in_e=sway_in_e, **models)


def _value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, (tuple, list)):
        if v and isinstance(v[0], (tuple, list)):
            inner = ",\n".join(f"    {_value(row)}" for row in v)
            return f"[\n{inner},\n]"
        return "[" + ", ".join(_value(x) for x in v) + "]"
    return str(v) if isinstance(v, int) else f'"{v}"'


def _table(name: str, data: dict[str, Any], lines: list[str]) -> None:
    lines.append(f"[{name}]")
    subtables = {k: v for k, v in data.items() if isinstance(v, dict)}
    for key, value in data.items():
        if key not in subtables:
            lines.append(f"{key} = {_value(value)}")
    lines.append("")
    for key, value in subtables.items():
        _table(f"{name}.{key}", value, lines)


def write_model_config(path: Path, table: str, models: ModelSetParams, header: str) -> None:
    """Write ``models`` as ``[table]`` into ``path``, keeping the file's other model sets."""
    path = Path(path)
    kept: dict[str, Any] = {}
    if path.exists():
        kept = {k: v for k, v in read_toml(path).items() if k != table}
        for name, data in kept.items():  # refuse to carry over anything we cannot read back
            from_mapping(ModelSetParams, data, str(path), name + ".")
    lines = [f"# {line}" for line in header.splitlines()] + [""]
    for name in sorted({**kept, table: None}):
        _table(name, to_mapping(models) if name == table else kept[name], lines)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines).rstrip() + "\n")

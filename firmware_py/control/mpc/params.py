"""Declared parameters of the MPC path followers (Ch. 4-5) and the linear-model data they use.

The linear models come from config data (``config/s175_linear_models.toml``, written by
``wavepilot linearize --write-config``), never from the plant code: firmware does not import
the simulator. ``load_mpc_config(path)`` reads ``[mpc]`` from an MPC profile and the model set
it names from the linear-model file (a path relative to the profile).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

from hal.params import ConfigError, from_mapping, load_toml, param, read_toml

__all__ = [
    "LinearModelParams",
    "ModelSetParams",
    "MpcConfig",
    "MpcParams",
    "SolverParams",
    "load_model_set",
    "load_mpc_config",
]

_ZERO6 = tuple((0.0,) * 6 for _ in range(6))
_ZERO62 = tuple((0.0, 0.0) for _ in range(6))


def _check_matrix(name: str, mat: tuple, rows: int, cols: int) -> None:
    if len(mat) != rows or any(len(row) != cols for row in mat):
        raise ValueError(f"{name} must be {rows}x{cols}, got {len(mat)} rows")
    if not all(math.isfinite(v) for row in mat for v in row):
        raise ValueError(f"{name} has a non-finite entry")


@dataclass(frozen=True, slots=True)
class LinearModelParams:
    """One linear model (4.12)-(4.13): x_dot = A6 (x - x_eq) + B6 (u - u_eq), SI units.

    States (e, psi_tilde, v, r, p, phi), inputs (delta [rad], n [rpm]). The equilibrium is the
    straight run (M1) or the steady turn (M2, M3) it was linearised at (Table 4.2).
    """

    u_mps: float = param(7.0, "m/s", (0.1, 30.0), "surge speed at the equilibrium")
    v_mps: float = param(0.0, "m/s", (-10.0, 10.0), "sway speed at the equilibrium")
    r_radps: float = param(0.0, "rad/s", (-1.0, 1.0), "yaw rate at the equilibrium")
    phi_rad: float = param(0.0, "rad", (-1.0, 1.0), "heel at the equilibrium", edge="deg")
    delta_rad: float = param(0.0, "rad", (-1.0, 1.0), "rudder angle delta_0 of the equilibrium",
                             edge="deg")
    n_rpm: float = param(66.85, "rpm", (0.0, 5000.0), "shaft speed at the equilibrium")
    a6: tuple[tuple[float, ...], ...] = param(_ZERO6, "SI", None,
                                              "A-bar (4.3), rows e, psi_tilde, v, r, p, phi")
    b6: tuple[tuple[float, ...], ...] = param(_ZERO62, "SI", None,
                                              "B-bar' (4.13), columns delta [rad], n [rpm]")

    def __post_init__(self) -> None:
        _check_matrix("a6", self.a6, 6, 6)
        _check_matrix("b6", self.b6, 6, 2)


@dataclass(frozen=True, slots=True)
class ModelSetParams:
    """M1/M2/M3 of Table 4.2 at one approach speed, and the switching threshold r_c (4.15)."""

    u_ref_mps: float = param(7.0, "m/s", (0.1, 30.0), "straight-run speed the set was made at")
    n_ref_rpm: float = param(66.85, "rpm", (0.0, 5000.0), "shaft speed of that straight run")
    r_c_radps: float = param(0.0078, "rad/s", (1e-6, 1.0),
                             "|r| of the steady turn at delta = -10 deg (4.15)")
    sway_in_e: bool = param(True, "-", None, "A6 keeps v in e_dot = u psi_tilde + v")
    m1: LinearModelParams = field(default_factory=LinearModelParams)
    m2: LinearModelParams = field(default_factory=LinearModelParams)
    m3: LinearModelParams = field(default_factory=LinearModelParams)


@dataclass(frozen=True, slots=True)
class SolverParams:
    """QP form, backend and its limits (the accuracy section of the issue)."""

    backend: Literal["osqp", "daqp", "osqp-codegen"] = param(
        "osqp", "-", None, "QP solver: OSQP (python), DAQP (active set), generated OSQP C code")
    formulation: Literal["condensed", "sparse"] = param(
        "condensed", "-", None, "QP form: inputs only (4.5)-(4.7) or states and inputs")
    eps_abs: float = param(1e-5, "-", (1e-10, 1e-1), "OSQP absolute tolerance")
    eps_rel: float = param(1e-5, "-", (1e-10, 1e-1), "OSQP relative tolerance")
    max_iter: int = param(4000, "-", (1, 1_000_000), "hard iteration limit per solve")
    time_limit_s: float = param(0.05, "s", (0.0, 10.0),
                                "hard solve-time limit (0 = none; not in generated code)")
    polish: bool = param(False, "-", None, "OSQP solution polishing")
    warm_start: Literal["shifted", "previous", "none"] = param(
        "shifted", "-", None, "start from the shifted plan, the last solution, or cold")
    regularization: float = param(1e-8, "-", (0.0, 1e-2),
                                  "added to R's diagonal so the QP stays strictly convex")
    codegen_dir: str = param("../codegen_build/mpc", "-", None,
                             "where `wavepilot codegen mpc` built the extension (relative to "
                             "the MPC config file)")


@dataclass(frozen=True, slots=True)
class MpcParams:
    """One- or two-input MPC path follower (4.8)-(4.11), (4.14)-(4.20), (5.1)-(5.2)."""

    inputs: Literal["rudder", "rudder+propeller"] = param(
        "rudder", "-", None, "one-input (Sec. 4.2) or two-input (Sec. 4.3) MPC")
    model: Literal["m1", "m2", "m3", "switched"] = param(
        "m1", "-", None, "linear model, or switched by the yaw-rate rule (4.15)")
    model_rule: Literal["consistent", "printed"] = param(
        "consistent", "-", None, "(4.15) pairing: turn sign matched (consistent) or as printed")
    linear_models_file: str = param("s175_linear_models.toml", "-", None,
                                    "linear-model file, relative to the MPC config file")
    model_set: str = param("speed_7mps", "-", None, "table of that file (one approach speed)")
    ts_s: float = param(2.0, "s", (0.05, 20.0), "sampling time T_s")
    horizon: int = param(60, "-", (1, 500), "prediction horizon N_p")
    rudder_lag_s: float = param(1.0, "s", (0.0, 20.0),
                                "steering-gear lag T_delta (2.17) in the prediction model "
                                "(0: the seed's (4.1), rudder angle = command)")
    q_e: float = param(1e-4, "1/m^2", (0.0, 1e3), "weight on e^2 (Q11 in (4.8))")
    c1: float = param(8.0, "1/rad^2", (0.0, 1e6), "weight on psi_tilde^2 (Table 4.1)")
    c2: float = param(1.0, "1/rad^2", (0.0, 1e6), "weight on delta^2 (Table 4.1)")
    c3: float = param(0.0, "1/rpm^2", (0.0, 1e6),
                      "weight on (n - n_ref)^2, two-input R' = diag(c2, c3)")
    delta_max_rad: float = param(math.radians(35.0), "rad", (0.0, math.radians(45.0)),
                                 "rudder saturation (4.9)", edge="deg")
    delta_rate_max_radps: float = param(math.radians(5.0), "rad/s", (1e-4, 5.0),
                                        "rudder rate limit; (4.10) uses it times T_s", edge="deg")
    n_min_rpm: float = param(0.0, "rpm", (0.0, 5000.0), "propeller speed lower bound (4.18)")
    n_max_rpm: float = param(160.0, "rpm", (0.0, 5000.0), "propeller speed upper bound (4.18)")
    n_ref_rpm: float = param(66.8523, "rpm", (0.0, 5000.0),
                             "nominal shaft speed (held by one-input, penalised around by c3)")
    roll_constraint: Literal["none", "hard", "soft"] = param(
        "none", "-", None, "roll bound (4.11) hard, softened (5.1)-(5.2), or absent")
    roll_max_rad: float = param(math.radians(5.0), "rad", (1e-4, 1.0),
                                "roll limit |phi| <= phi_max (4.11)", edge="deg")
    roll_tightening_rad: float = param(0.0, "rad", (0.0, 1.0),
                                       "estimated wave-induced roll subtracted (Sec. 5.2.2)",
                                       edge="deg")
    soft_weight: float = param(10.0, "1/rad^2", (0.0, 1e9), "slack weight P (5.1)")
    relax_infeasible: bool = param(True, "-", None,
                                   "Remark 5.1: drop roll rows when the hard QP fails")
    relax_first_steps: tuple[int, ...] = param(
        (1, 3, 5), "steps", (1, 500), "Remark 5.1: roll rows of the first k steps dropped, "
        "each k in turn (k >= N_p: all rows, the seed's literal remedy)")
    shifted_plan_max_steps: int = param(3, "-", (0, 500),
                                        "failed steps served from the shifted plan before FDBS")
    solver: SolverParams = field(default_factory=SolverParams)

    def __post_init__(self) -> None:
        if self.n_min_rpm > self.n_max_rpm:
            raise ValueError(f"n_min_rpm {self.n_min_rpm} > n_max_rpm {self.n_max_rpm}")
        if not self.n_min_rpm <= self.n_ref_rpm <= self.n_max_rpm:
            raise ValueError(f"n_ref_rpm {self.n_ref_rpm} outside [n_min_rpm, n_max_rpm]")
        if self.roll_constraint != "none" and self.roll_tightening_rad >= self.roll_max_rad:
            raise ValueError("roll_tightening_deg must be smaller than roll_max_deg")
        if self.solver.backend == "daqp" and self.solver.formulation != "condensed":
            raise ValueError("backend 'daqp' is a dense solver: needs formulation 'condensed'")

    @property
    def n_inputs(self) -> int:
        return 1 if self.inputs == "rudder" else 2

    @property
    def roll_bound_rad(self) -> float:
        """The bound the QP enforces: the goal minus the tightening (Sec. 5.2.2)."""
        return self.roll_max_rad - self.roll_tightening_rad


@dataclass(frozen=True, slots=True)
class MpcConfig:
    """An MPC profile: its parameters, its linear models, and where it was read from."""

    params: MpcParams
    models: ModelSetParams
    source: str = "<defaults>"
    base_dir: str = "."

    def resolve(self, relative: str) -> Path:
        """A path from the profile, relative to the profile's directory."""
        path = Path(relative)
        return path if path.is_absolute() else Path(self.base_dir) / path


def load_model_set(path: str | Path, table: str) -> ModelSetParams:
    """Read one model set ``[table]`` (with ``m1``, ``m2``, ``m3`` sub-tables), strictly."""
    return load_toml(ModelSetParams, path, table)


def load_mpc_config(path: str | Path, params: MpcParams | None = None) -> MpcConfig:
    """Read ``[mpc]`` from ``path`` (or use ``params``) and the linear models it names."""
    path = Path(path)
    if params is None:
        data = read_toml(path)
        if "mpc" not in data:
            raise ConfigError(str(path), "mpc", None, "missing table")
        params = from_mapping(MpcParams, data["mpc"], str(path), "mpc.")
    models_path = Path(params.linear_models_file)
    if not models_path.is_absolute():
        models_path = path.parent / models_path
    models = load_model_set(models_path, params.model_set)
    return MpcConfig(params, models, str(path), str(path.parent))

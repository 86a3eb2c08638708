"""One- vs two-input MPC (Sec. 4.3.3, Tables 4.3-4.5, Figures 4.9-4.11).

Three cases: no roll limit, a 5 deg hard roll limit, a 20 deg rudder limit (MPC and steering
gear). The two-input MPC switches M1/M2/M3 by (4.15), G1 with c3 = 0. It runs with the
consistent reading of (4.15) and, beside it, with the printed pairing (docs/mpc.md): only the
latter slows the propeller in turns as the seed's Fig. 4.9 describes.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from tools.experiments.exp_mpc_common import CH4, mpc_config, plot_runs, run_mpc, seed_table
from tools.experiments.registry import ExperimentResult, RunRecord, experiment

__all__ = ["CASES", "SEED_TABLES", "mpc_two_input"]

CASES = {
    "no-limit": ({}, 35.0),
    "roll5": ({"roll_constraint": "hard", "roll_max_deg": 5.0}, 35.0),
    "rudder20": ({"delta_max_deg": 20.0}, 20.0),
}
# Tables 4.3-4.5: (phi_max [deg], phi_RMS [deg], t_con [s])
SEED_TABLES = {
    "no-limit": {"one-input": (7.78, 1.44, 188.0), "two-input": (6.60, 1.30, 172.0)},
    "roll5": {"one-input": (4.99, 1.29, 198.0), "two-input": (4.99, 1.23, 202.0)},
    "rudder20": {"one-input": (6.35, 1.62, 266.0), "two-input": (5.34, 1.27, 260.0)},
}
VARIANTS = {"one-input": ("mpc", {}), "two-input": ("mpc_two_input", {}),
            "two-input-printed": ("mpc_two_input", {"model_rule": "printed"})}


def _change(rec: RunRecord, base: RunRecord) -> dict[str, float | None]:
    out: dict[str, float | None] = {}
    for key in ("roll_max_deg", "roll_rms_deg", "t_con_s"):
        a, b = rec.metrics.get(key), base.metrics.get(key)
        out[f"{key}_change_pct"] = None if a is None or b in (None, 0) else 100.0 * (a / b - 1)
    return out


@experiment("mpc-two-input", "Tables 4.3-4.5: one- vs two-input MPC (no limit, 5 deg roll, "
            "20 deg rudder)", plot=lambda res, path: plot_runs(res, Path(path), extra="n"))
def mpc_two_input() -> ExperimentResult:
    runs: list[RunRecord] = []
    for case, (overrides, rudder_deg) in CASES.items():
        scenario = replace(CH4, delta_max_deg=rudder_deg)
        base: RunRecord | None = None
        for variant, (profile, extra) in VARIANTS.items():
            cfg = mpc_config(profile, **overrides, **extra)
            rec, _ = run_mpc(f"{variant}-{case}", cfg, scenario,
                             extra_params={"case": case, "model_rule": cfg.params.model_rule})
            if base is None:
                base = rec
            else:
                rec.metrics.update(_change(rec, base))
            runs.append(rec)
    notes = {f"seed-{case}": seed_table(rows) for case, rows in SEED_TABLES.items()}
    notes["seed-solve-time"] = "N_p = 60, T_s = 2 s: 0.6 s one input, 0.9 s two inputs (P4)"
    return ExperimentResult("mpc-two-input", runs, notes)

"""The one fixed-step RK4 the plants share, with external loads sampled at t, t+h/2, t+h."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

__all__ = ["Rk4Plant", "rk4_step"]


def rk4_step(core: Callable[..., Sequence[float]], t: float, x: list[float], h: float,
             inputs: tuple[float, ...], loads: Callable[[float, Sequence[float]], Sequence[float]]
             ) -> list[float]:
    """x(t + h) for ``core(*x, *inputs, *loads) -> x_dot`` with the inputs held over the step.

    The loads are evaluated once at t + h/2 (stage 2's state) and reused for stage 3.
    """
    k1 = core(*x, *inputs, *loads(t, x))
    x2 = [a + 0.5 * h * b for a, b in zip(x, k1, strict=True)]
    tau_mid = loads(t + 0.5 * h, x2)
    k2 = core(*x2, *inputs, *tau_mid)
    x3 = [a + 0.5 * h * b for a, b in zip(x, k2, strict=True)]
    k3 = core(*x3, *inputs, *tau_mid)
    x4 = [a + h * b for a, b in zip(x, k3, strict=True)]
    k4 = core(*x4, *inputs, *loads(t + h, x4))
    h6 = h / 6.0
    return [a + h6 * (b + 2.0 * c + 2.0 * d + e)
            for a, b, c, d, e in zip(x, k1, k2, k3, k4, strict=True)]


class Rk4Plant:
    """What every fixed-step plant simulator holds: ``t``, ``x`` (a list), ``dt``, the loads.

    Subclasses give the scalar ``core``, the model's name, its state count and its domain error.
    """

    def __init__(self, core: Callable[..., Sequence[float]], x0: Sequence[float], dt: float,
                 loads: Callable[[float, Sequence[float]], Sequence[float]] | None,
                 t0: float, *, name: str, n_states: int, n_loads: int,
                 domain_error: type[ValueError]) -> None:
        if len(x0) != n_states:
            raise domain_error(f"{name}: initial state needs {n_states} values, got {len(x0)}")
        if not (dt > 0.0 and math.isfinite(dt)):
            raise ValueError(f"{name} simulator: dt must be positive and finite, got {dt!r}")
        self.dt, self.loads, self._core = float(dt), loads, core
        self._zero = (0.0,) * n_loads
        self.t = float(t0)
        self.x: list[float] = [float(v) for v in x0]

    @property
    def state(self) -> np.ndarray:
        return np.array(self.x)

    def _tau(self, t: float, x: Sequence[float]) -> Sequence[float]:
        return self._zero if self.loads is None else self.loads(t, x)

    def _rk4(self, inputs: tuple[float, ...]) -> list[float]:
        self.x = rk4_step(self._core, self.t, self.x, self.dt, inputs, self._tau)
        self.t += self.dt
        return self.x

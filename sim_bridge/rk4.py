"""The one fixed-step RK4 the plants share, with external loads sampled at t, t+h/2, t+h."""

from __future__ import annotations

from collections.abc import Callable, Sequence

__all__ = ["rk4_step"]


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

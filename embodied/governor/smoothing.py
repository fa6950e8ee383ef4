"""Levers that smooth volatile inputs: EMA on costs and weights, hysteresis bands, memory of what was seen."""
from __future__ import annotations

import dataclasses

import numpy as np

from .base import Context, Lever


@dataclasses.dataclass
class CostEma(Lever):
    """Exponential moving average (factor ``alpha``) of per-cell cost noise."""

    name = "cost_ema"
    alpha: float = 0.15
    _ema: np.ndarray | None = dataclasses.field(default=None, repr=False)

    def reset(self) -> None:
        self._ema = None

    def beliefs(self, agent, ctx: Context) -> None:
        b = agent.beliefs
        if self._ema is None:
            self._ema = np.ones_like(b.noise)
        self._ema += self.alpha * (b.noise - self._ema)
        b.noise = self._ema.copy()


@dataclasses.dataclass
class WeightEma(Lever):
    """Exponential moving average (factor ``alpha``) of the state-coupled risk weight."""

    name = "weight_ema"
    alpha: float = 0.2
    _ema: float | None = dataclasses.field(default=None, repr=False)

    def reset(self) -> None:
        self._ema = None

    def beliefs(self, agent, ctx: Context) -> None:
        b = agent.beliefs
        raw = b.risk_extra
        self._ema = (self._ema or 0.0) + self.alpha * (raw - (self._ema or 0.0))
        b.risk_extra = self._ema


@dataclasses.dataclass
class HysteresisBand(Lever):
    """A latched risk weight with a band: cautious once the excess weight rises above
    ``theta_plus`` (the excess is then at least theta_plus), nominal again (excess 0)
    only once it falls below ``theta_minus``. Thresholds are on the risk weight in
    excess of its base value.
    """

    name = "hysteresis_band"
    theta_minus: float = 0.5
    theta_plus: float = 2.0
    _high: bool = dataclasses.field(default=False, repr=False)

    def reset(self) -> None:
        self._high = False

    def beliefs(self, agent, ctx: Context) -> None:
        b = agent.beliefs
        w = b.risk_extra
        if not self._high and w > self.theta_plus:
            self._high = True
            ctx.note(self, f"risk weight +{w:.2f} > theta+ {self.theta_plus}: cautious policy")
        elif self._high and w < self.theta_minus:
            self._high = False
            ctx.note(self, f"risk weight +{w:.2f} < theta- {self.theta_minus}: nominal policy")
        b.risk_extra = max(w, self.theta_plus) if self._high else 0.0


@dataclasses.dataclass
class ObservationMemory(Lever):
    """Keep soft costs once seen instead of forgetting them beyond a short horizon."""

    name = "observation_memory"

    def beliefs(self, agent, ctx: Context) -> None:
        agent.horizon = None

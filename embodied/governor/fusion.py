"""Levers that reconcile two planners: confidence-weighted fusion and veto zones."""
from __future__ import annotations

import dataclasses
import math

from .base import Context, Lever


@dataclasses.dataclass
class Fusion(Lever):
    """Score each first step by ``alpha * c_global + (1 - alpha) * c_local``; both modules then follow it."""

    name = "fusion"
    alpha: float = 0.8

    def shape(self, ctx: Context) -> None:
        if not ctx.local_candidates:
            return
        local = {c.first: c.score for c in ctx.local_candidates}
        for c in ctx.candidates:
            if c.first in local and math.isfinite(c.score):
                c.score = self.alpha * c.score + (1 - self.alpha) * local[c.first]
        best = ctx.best()
        if best is not None and ctx.local_first != best.direction:
            ctx.note(self, f"fused score picks {best.direction} for both modules")
            ctx.local_first = best.direction


@dataclasses.dataclass
class VetoZones(Lever):
    """The global view vetoes a local step into a cell whose believed risk exceeds ``risk_cap``."""

    name = "veto_zones"
    risk_cap: float = 0.25

    def shape(self, ctx: Context) -> None:
        if ctx.local_first is None or not ctx.local_candidates:
            return
        agent = ctx.agent
        for c in ctx.local_candidates:
            if c.direction == ctx.local_first and c.first is not None and agent.beliefs.risk[c.first] > self.risk_cap:
                best = ctx.best()
                ctx.note(self, f"veto local step into risk {agent.beliefs.risk[c.first]:.2f} > {self.risk_cap}")
                ctx.local_first = best.direction if best else None

"""Levers against non-execution: margin-to-stay-idle, pause budget, minimum step, anti-idle tax.

They act on ``ctx.idle``: the agent's own wish to idle this tick (a decision
cost, a near-tie pause, a plan judged not worth its cost), with the scores it
compared (``idle_score`` against ``act_score``).
"""
from __future__ import annotations

import dataclasses

from .base import Context, Lever


@dataclasses.dataclass
class MarginToStayIdle(Lever):
    """Idle only if acting is worse by more than ``margin``: execute if c_act <= c_idle + margin."""

    name = "margin_to_stay_idle"
    margin: float = 1.0

    def gate(self, ctx: Context) -> None:
        if ctx.idle and ctx.idle_reason == "decision_cost" and ctx.act_score is not None \
                and ctx.act_score <= ctx.idle_score + self.margin:
            ctx.note(self, f"act: c_act - c_idle = {ctx.act_score - ctx.idle_score:.3f} <= {self.margin}")
            ctx.idle = False


@dataclasses.dataclass
class PauseBudget(Lever):
    """At most ``budget`` near-tie pauses per episode, then the best step is taken."""

    name = "pause_budget"
    budget: int = 1
    _used: int = dataclasses.field(default=0, repr=False)

    def reset(self) -> None:
        self._used = 0

    def gate(self, ctx: Context) -> None:
        if ctx.idle and ctx.idle_reason == "pause_near_tie":
            if self._used >= self.budget:
                ctx.note(self, f"pause budget {self.budget} spent: commit to the best step")
                ctx.idle = False
            else:
                self._used += 1


@dataclasses.dataclass
class MinimumStep(Lever):
    """After ``after_ticks`` ticks without a move, take the best step (the commitment
    lever's safety override still applies to it)."""

    name = "minimum_step"
    after_ticks: int = 3

    def gate(self, ctx: Context) -> None:
        if ctx.idle and ctx.stationary >= self.after_ticks:
            ctx.note(self, f"stationary {ctx.stationary} ticks >= {self.after_ticks}: step")
            ctx.idle = False


@dataclasses.dataclass
class AntiIdleTax(Lever):
    """The idle option costs ``rate`` more for every tick already spent stationary."""

    name = "anti_idle_tax"
    rate: float = 0.5

    def gate(self, ctx: Context) -> None:
        if ctx.idle and ctx.act_score is not None and ctx.idle_score is not None:
            taxed = ctx.idle_score + self.rate * ctx.stationary
            if ctx.act_score <= taxed:
                ctx.note(self, f"idle taxed to {taxed:.3f} >= c_act {ctx.act_score:.3f}: step")
                ctx.idle = False

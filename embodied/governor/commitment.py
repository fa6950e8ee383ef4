"""Levers that keep a chosen plan: commit windows, margins to switch, overrides.

``Commitment`` is the heart of most escapes in the paper: keep the incumbent plan
for ``commit_steps`` moves, and afterwards switch only if the new plan beats it by
a margin ``Delta = max(margin_abs, margin_rel * c_incumbent)``. Three overrides
cut any commitment short:

* safety-margin breach: the incumbent's next cells are blocked or riskier than
  ``risk_cap``;
* large-gain exception: ``c_new <= c_incumbent - beta * Delta`` with beta > 1;
* novel observation: a newly seen cell blocks the incumbent or reveals a goal.
"""
from __future__ import annotations

import dataclasses
import math

from .base import Context, Lever


@dataclasses.dataclass
class Commitment(Lever):
    """Commit window K plus margin-to-switch Delta with the three overrides.

    Args:
        commit_steps: moves to keep a newly chosen plan (K).
        margin_abs: absolute switch margin [cost units].
        margin_rel: switch margin relative to the incumbent's cost.
        beta: large-gain factor (> 1).
        risk_cap: believed risk above which the incumbent is a safety breach.
        lookahead: cells of the incumbent checked for a breach.
    """

    name = "commitment"
    commit_steps: int = 3
    margin_abs: float = 0.5
    margin_rel: float = 0.03
    beta: float = 3.0
    risk_cap: float = 0.8
    lookahead: int = 3
    _moves_left: int = dataclasses.field(default=0, repr=False)

    def reset(self) -> None:
        self._moves_left = 0

    def margin(self, incumbent_cost: float) -> float:
        return max(self.margin_abs, self.margin_rel * incumbent_cost)

    def _breach(self, ctx: Context) -> str | None:
        agent = ctx.agent
        inc = ctx.incumbent
        cells = inc.plan.cells[1:1 + self.lookahead]
        for cell in cells:
            if agent.beliefs.blocked[cell]:
                return f"cell {list(cell)} is blocked"
            if agent.beliefs.risk[cell] > self.risk_cap:
                return f"risk {agent.beliefs.risk[cell]:.2f} > cap {self.risk_cap} at {list(cell)}"
        return None

    def select(self, ctx: Context) -> None:
        inc, prop = ctx.incumbent, ctx.proposal
        best = ctx.best()
        if best is None:
            return
        if inc is None:
            self._moves_left = self.commit_steps
            ctx.proposal = best
            return
        on_plan = set(inc.plan.cells)
        novel = [c for c in ctx.new_cells if c in on_plan and ctx.agent.beliefs.blocked[c]]
        if novel or any(c in ctx.agent.goals for c in ctx.new_cells):
            what = f"cell {list(novel[0])} is blocked" if novel else "a goal came into view"
            ctx.note(self, f"override (novel observation: {what})")
            ctx.overridden = True
            ctx.proposal = best
            self._moves_left = self.commit_steps
            return
        breach = "the plan is blocked" if not math.isfinite(inc.score) else self._breach(ctx)
        if breach:
            ctx.note(self, f"override (safety breach: {breach})")
            ctx.overridden = True
            ctx.proposal = best
            self._moves_left = self.commit_steps
            return
        delta = self.margin(inc.score)
        if best.first == inc.first:
            ctx.proposal = inc if inc.score <= best.score + 1e-9 else best
            return
        if best.score <= inc.score - self.beta * delta:
            ctx.note(self, f"override (large gain {inc.score - best.score:.3f} >= beta*Delta {self.beta * delta:.3f})")
            ctx.overridden = True
            ctx.proposal = best
            self._moves_left = self.commit_steps
            return
        if self._moves_left > 0:
            if prop is not inc:
                ctx.note(self, f"keep plan: commit window ({self._moves_left} moves left)")
            ctx.proposal = inc
            return
        if best.score <= inc.score - delta:
            ctx.note(self, f"switch: margin {inc.score - best.score:.3f} >= Delta {delta:.3f}")
            ctx.proposal = best
            self._moves_left = self.commit_steps
            return
        if prop is not inc:
            ctx.note(self, f"keep plan: gain {inc.score - best.score:.3f} < Delta {delta:.3f}")
        ctx.proposal = inc

    def after(self, agent, ctx: Context) -> None:
        if agent.moved_last and self._moves_left > 0:
            self._moves_left -= 1


@dataclasses.dataclass
class HeadingChangeCost(Lever):
    """A small cost per 90 degrees of heading change, on the first step and along the plan [cost units]."""

    name = "heading_change_cost"
    cost_per_turn: float = 0.4

    def beliefs(self, agent, ctx: Context) -> None:
        agent.planner.turn_cost = self.cost_per_turn / 2


@dataclasses.dataclass
class CanonicalTieBreak(Lever):
    """A deterministic, heading-consistent tie-break for exact ties ("heading" policy of the planner)."""

    name = "canonical_tie_break"
    policy: str = "heading"

    def beliefs(self, agent, ctx: Context) -> None:
        if self.policy not in ("heading", "canonical"):
            raise ValueError(f"governor.canonical_tie_break.policy: expected heading or canonical, got {self.policy!r}")
        agent.planner.tie_break = self.policy


@dataclasses.dataclass
class ReversalCost(Lever):
    """An extra cost on stepping straight back where the robot came from [cost units]."""

    name = "reversal_cost"
    cost: float = 3.0

    def shape(self, ctx: Context) -> None:
        if ctx.last_move is None:
            return
        back = (ctx.last_move + 4) % 8
        for c in ctx.candidates + ([ctx.incumbent] if ctx.incumbent else []):
            if c.direction == back:
                c.score += self.cost


@dataclasses.dataclass
class TabuUndo(Lever):
    """No immediate undo: the reverse of the last move is tabu while another option exists."""

    name = "tabu_undo"

    def shape(self, ctx: Context) -> None:
        if ctx.last_move is None or len([c for c in ctx.candidates if math.isfinite(c.score)]) < 2:
            return
        back = (ctx.last_move + 4) % 8
        for c in ctx.candidates:
            if c.direction == back:
                c.score = math.inf
                ctx.note(self, "reverse of the last move is tabu")


@dataclasses.dataclass
class ImprovementBudget(Lever):
    """At most ``max_switches`` plan switches per ``window`` ticks unless a large gain."""

    name = "improvement_budget"
    max_switches: int = 2
    window: int = 20
    _switch_ticks: list = dataclasses.field(default_factory=list, repr=False)

    def reset(self) -> None:
        self._switch_ticks = []

    def select(self, ctx: Context) -> None:
        recent = [t for t in self._switch_ticks if t > ctx.tick - self.window]
        inc, prop = ctx.incumbent, ctx.proposal
        if inc is None or prop is None or prop.first == inc.first or not math.isfinite(inc.score):
            return
        if len(recent) >= self.max_switches and not ctx.overridden:
            ctx.note(self, f"budget spent ({len(recent)} switches in {self.window} ticks): keep plan")
            ctx.proposal = inc

    def after(self, agent, ctx: Context) -> None:
        if ctx.switched:
            self._switch_ticks.append(ctx.tick)

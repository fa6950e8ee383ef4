"""The lever interface and the decision context levers read and write.

A lever is a small object with named parameters and up to five hooks, called by
the agent in this order each tick:

1. ``beliefs(agent, ctx)``: correct beliefs or weights before planning
   (smoothing, identification, calibration, extinction).
2. ``shape(ctx)``: adjust candidate scores (heading-change or reversal cost,
   tabu, fusion of local and global views, veto zones).
3. ``select(ctx)``: keep or replace the proposal (commit windows, margins,
   overrides).
4. ``gate(ctx)``: allow or refuse an idle tick (pause budget, minimum step).
5. ``after(agent, ctx)``: update the lever's own state once the tick is done.

Every change a lever makes is logged in ``ctx.reasons`` (auditable).
"""
from __future__ import annotations

import dataclasses
from typing import Any, ClassVar

from ..planning import Plan

Cell = tuple[int, int]


@dataclasses.dataclass(slots=True)
class Candidate:
    """One first-step option: its plan, its planner cost and its score after shaping."""

    plan: Plan
    score: float
    first: Cell | None = dataclasses.field(init=False)        # the first cell to enter
    direction: int | None = dataclasses.field(init=False)     # the first step's direction

    def __post_init__(self) -> None:
        self.first = self.plan.first
        self.direction = self.plan.first_direction()


def _score(c: Candidate) -> float:
    return c.score


@dataclasses.dataclass(slots=True)
class Context:
    """Everything a lever may read about the current tick, and the decision so far."""

    tick: int
    pos: Cell
    heading: int | None
    goal_dist: float
    candidates: list[Candidate]
    incumbent: Candidate | None
    proposal: Candidate | None
    new_cells: list[Cell]
    stationary: int
    last_move: int | None
    near_tie: bool
    idle: bool = False
    idle_reason: str | None = None
    idle_score: float | None = None
    act_score: float | None = None
    local_first: int | None = None
    local_candidates: list[Candidate] | None = None
    switched: bool = False
    overridden: bool = False
    ranked: bool = False
    reasons: list[str] = dataclasses.field(default_factory=list)
    agent: Any = None

    def best(self) -> Candidate | None:
        """The candidate with the lowest score (the first one once the agent has ranked them)."""
        if not self.candidates:
            return None
        return self.candidates[0] if self.ranked else min(self.candidates, key=_score)

    def note(self, lever: "Lever", text: str) -> None:
        self.reasons.append(f"{lever.name}: {text}")


class Lever:
    """Base class: a named escape lever with parameters; hooks default to no-ops."""

    name: ClassVar[str] = "lever"

    def params(self) -> dict[str, Any]:
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)} if dataclasses.is_dataclass(self) else {}

    def reset(self) -> None:
        """Clear per-episode state."""

    def beliefs(self, agent: Any, ctx: Context) -> None:
        pass

    def shape(self, ctx: Context) -> None:
        pass

    def select(self, ctx: Context) -> None:
        pass

    def gate(self, ctx: Context) -> None:
        pass

    def after(self, agent: Any, ctx: Context) -> None:
        pass

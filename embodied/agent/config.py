"""AgentConfig: the robot's planner settings and the naive "cause knobs".

Every knob is off by default; a default agent plans once on its belief, keeps
its plan, and replans only when the plan is blocked or something new is seen.
Scenarios switch knobs on to make a behaviour of the taxonomy happen.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Any

from ..energy import TRUE_RISK_WEIGHT
from ..planning import TIE_BREAKS

ARBITRATIONS = ("global", "alternate")
POLICIES = ("plan", "greedy_fear")


@dataclasses.dataclass(frozen=True)
class AgentConfig:
    """Planner settings and cause knobs (units: cost units, one per tick of time).

    Planner:
        connectivity: 4 or 8 neighbours.
        tie_break: "heading" (fewest turns, the default), "canonical" or
            "insertion" (the sensitive one).
        risk_weight: cost per unit of believed risk of a cell entered.
        memory_weight: cost per unit of aversive memory of a cell entered.

    Cause knobs:
        replan_every_tick: replan each tick and take the new best plan.
        accept_non_worse: replan each tick and switch to any plan not worse.
        recency_penalty / recency_decay: a tiny penalty on the cell last chosen
            as first step, decaying by the factor each tick.
        decision_cost: cost of committing a move from rest under a near-tie;
            with it the agent scores an idle action at ``idle_cost``.
        pause_on_near_tie: pause a tick to re-evaluate whenever the top two
            first steps are within ``near_tie_eta``.
        mirage_value: how much the agent over-values each unvisited mirage cell
            as a possible reward (a lure it detours to).
        local_radius / local_risk_weight / arbitration: a local planner of
            Chebyshev radius r beside the global one, with its own risk weight,
            and the rule that picks between them ("alternate" is the naive one).
        threat_gain / threat_decay: state-coupled risk weight; a threat cue
            raises it by gain x magnitude, and the excess decays each tick.
        sensing_radius / uncertainty_penalty: fog; cells are seen within the
            Chebyshev radius, unknown cells cost the penalty on top.
        planning_horizon: a greedy short horizon: energy and risk seen beyond
            this Chebyshev radius are forgotten (valued as a plain free cell);
            rocks, memory and the uncertainty of unseen cells are kept.
        goal_value / hunger_rate / hunger_urgency: the agent sets off only when
            the plan costs no more than goal_value + urgency x hunger, and
            hunger rises by the rate each tick (the homeostat).
        unmodelled_terrain: the planner's cost map does not know ice.
        policy: "plan" (A*) or "greedy_fear" (step to the least-feared
            neighbour, the myopic rule of the perseveration counterexample).
        poison_trail: cells of aversive memory laid behind a poisonous meal.
        max_ticks: episode time limit [ticks].
    """

    connectivity: int = 4
    tie_break: str = "heading"
    risk_weight: float = TRUE_RISK_WEIGHT
    memory_weight: float = 1.0
    replan_every_tick: bool = False
    accept_non_worse: bool = False
    recency_penalty: float = 0.0
    recency_decay: float = 0.5
    decision_cost: float = 0.0
    idle_cost: float = 0.3
    pause_on_near_tie: bool = False
    near_tie_eta: float = 0.03
    mirage_value: float = 0.0
    local_radius: int | None = None
    local_risk_weight: float = 0.0
    arbitration: str = "global"
    threat_gain: float = 0.0
    threat_decay: float = 0.85
    sensing_radius: int | None = None
    uncertainty_penalty: float = 0.0
    planning_horizon: int | None = None
    goal_value: float | None = None
    hunger_rate: float = 0.0
    hunger_urgency: float = 1.0
    unmodelled_terrain: bool = False
    policy: str = "plan"
    poison_trail: int = 0
    max_ticks: int = 150

    def __post_init__(self) -> None:
        check_config(self)
        for name in ("connectivity", "max_ticks", "poison_trail", "local_radius", "sensing_radius",
                     "planning_horizon"):
            v = getattr(self, name)
            if v is not None:
                object.__setattr__(self, name, int(v))

    def replace(self, **changes: Any) -> "AgentConfig":
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> "AgentConfig":
        if not isinstance(data, dict):
            raise ValueError(f"agent: expected an object of settings, got {type(data).__name__}")
        names = {f.name for f in dataclasses.fields(cls)}
        for key in data:
            if key not in names:
                raise ValueError(f"agent.{key}: unknown setting")
        return cls(**data)


def _num(name: str, value: Any, lo: float, hi: float, integer: bool = False) -> None:
    ok = not isinstance(value, bool) and isinstance(value, (int, float)) and math.isfinite(value)
    if integer:
        ok = ok and float(value).is_integer()
    if not ok or not lo <= value <= hi:
        kind = "an integer" if integer else "a number"
        raise ValueError(f"agent.{name}: expected {kind} in [{lo:g}, {hi:g}], got {value!r}")


def check_config(cfg: AgentConfig) -> None:
    """Raise ValueError naming the first bad setting."""
    if cfg.connectivity not in (4, 8):
        raise ValueError(f"agent.connectivity: expected 4 or 8, got {cfg.connectivity!r}")
    if cfg.tie_break not in TIE_BREAKS:
        raise ValueError(f"agent.tie_break: expected one of {', '.join(TIE_BREAKS)}, got {cfg.tie_break!r}")
    if cfg.arbitration not in ARBITRATIONS:
        raise ValueError(f"agent.arbitration: expected one of {', '.join(ARBITRATIONS)}, got {cfg.arbitration!r}")
    if cfg.policy not in POLICIES:
        raise ValueError(f"agent.policy: expected one of {', '.join(POLICIES)}, got {cfg.policy!r}")
    for name in ("replan_every_tick", "accept_non_worse", "pause_on_near_tie", "unmodelled_terrain"):
        if not isinstance(getattr(cfg, name), bool):
            raise ValueError(f"agent.{name}: expected true or false, got {getattr(cfg, name)!r}")
    for name, lo, hi in (("risk_weight", 0, 1e3), ("memory_weight", 0, 1e3), ("recency_penalty", 0, 1e3),
                         ("decision_cost", 0, 1e3), ("idle_cost", 0, 1e3), ("near_tie_eta", 0, 1),
                         ("mirage_value", 0, 1e3), ("local_risk_weight", 0, 1e3), ("threat_gain", 0, 1e3),
                         ("uncertainty_penalty", 0, 1e3), ("hunger_rate", 0, 1e3), ("hunger_urgency", 0, 1e3)):
        _num(name, getattr(cfg, name), lo, hi)
    for name in ("recency_decay", "threat_decay"):
        _num(name, getattr(cfg, name), 0, 1)
    _num("max_ticks", cfg.max_ticks, 1, 100_000, integer=True)
    _num("poison_trail", cfg.poison_trail, 0, 1000, integer=True)
    for name in ("local_radius", "sensing_radius", "planning_horizon"):
        v = getattr(cfg, name)
        if v is not None:
            _num(name, v, 1, 1000, integer=True)
    if cfg.goal_value is not None:
        _num("goal_value", cfg.goal_value, 0, 1e6)

"""The scenario catalogue: one minimal counterexample per behaviour, plus clean controls.

A scenario is an ASCII map (``maps/NAME.txt``), the belief layers and scripts
that go with it, and the agent's cause knobs. Nothing is hard-wired: the knobs
are ordinary ``AgentConfig`` settings and the scripts ordinary perturbations.
``build(name, variant)`` returns the arena (optionally mirrored, flipped,
transposed or embedded in a larger grid) and the agent configuration.
"""
from __future__ import annotations

import dataclasses
from importlib import resources
from typing import Any, Callable

import numpy as np

from ..agent import AgentConfig
from ..arena import ArenaSpec, embed, flip, mirror, parse_ascii, transpose
from ..episode import distance_map

Cell = tuple[int, int]


@dataclasses.dataclass(frozen=True)
class Scenario:
    """One catalogue entry.

    Attributes:
        name: catalogue name (the behaviour's name for its scenario).
        behaviour: the behaviour it reproduces, or None for a clean control.
        description: one line.
        knobs: AgentConfig settings switched on.
        extras: function adding belief layers / scripts to the parsed map.
    """

    name: str
    behaviour: str | None
    description: str
    knobs: dict[str, Any]
    extras: Callable[[ArenaSpec], ArenaSpec] | None = None

    def arena(self) -> ArenaSpec:
        text = resources.files("embodied.scenarios").joinpath(f"maps/{self.name}.txt").read_text()
        spec = parse_ascii(text, name=self.name)
        return self.extras(spec) if self.extras else spec

    def config(self) -> AgentConfig:
        return AgentConfig(**self.knobs)


# ------------------------------------------------------------------ extras
def _jitter(cells: list[Cell], amplitude: float) -> Callable[[ArenaSpec], ArenaSpec]:
    def add(spec: ArenaSpec) -> ArenaSpec:
        return spec.copy(perturbations=spec.perturbations + [
            {"type": "jitter", "cells": [list(c) for c in cells], "amplitude": amplitude}])
    return add


def _jitter_block(rows: range, cols: range, amplitude: float) -> Callable[[ArenaSpec], ArenaSpec]:
    return _jitter([(r, c) for r in rows for c in cols], amplitude)


def _perseveration(spec: ArenaSpec) -> ArenaSpec:
    # The paper's counterexample: A = 0.1 with neighbours {B = 0.3, 0.9, 0.9};
    # B's other neighbours {0.4, 0.4}. Elsewhere fear falls toward the goal.
    a = spec.start
    b = (a[0], a[1] + 1)
    dist = distance_map(spec)
    finite = dist[np.isfinite(dist)]
    fear = np.where(np.isfinite(dist), 0.38 * dist / finite.max(), 1.0)
    fear[a], fear[b] = 0.1, 0.3
    fear[a[0] - 1, a[1]] = fear[a[0] + 1, a[1]] = 0.9
    fear[b[0] - 1, b[1]] = fear[b[0] + 1, b[1]] = 0.4
    return spec.copy(belief={"fear": fear})


def _hypervigilance(spec: ArenaSpec) -> ArenaSpec:
    energy = spec.truth["energy"].copy()
    energy[2, 6] = 1.4      # the right avenue is 1% dearer
    spec = spec.copy(truth={**spec.truth, "energy": energy})
    return _jitter_block(range(0, 10), range(0, 10), 0.01)(spec)


def _corridor(spec: ArenaSpec) -> ArenaSpec:
    energy = spec.truth["energy"].copy()
    energy[5, 4] = 1.35     # the lower corridor is about 1% dearer
    return spec.copy(truth={**spec.truth, "energy": energy})


def _belief_incoherence(spec: ArenaSpec) -> ArenaSpec:
    energy = spec.truth["energy"].copy()
    energy[spec.kinds == 7] = 0.8       # the strip is smooth (fast) but risky
    return spec.copy(truth={**spec.truth, "energy": energy})


def _policy_oscillation(spec: ArenaSpec) -> ArenaSpec:
    risk = spec.truth["risk"].copy()
    risk[spec.kinds == 7] = 0.1        # both lanes within 4% in true cost
    spec = spec.copy(truth={**spec.truth, "risk": risk})
    return spec.copy(perturbations=[{"type": "threat_cue", "tick": 0, "every": 2, "magnitude": 4.0}])


def _ping_pong(spec: ArenaSpec) -> ArenaSpec:
    risk = spec.truth["risk"].copy()
    risk[spec.kinds == 7] = 2.0         # a puddle: one revealed makes the other way better
    return spec.copy(truth={**spec.truth, "risk": risk}, fog=spec.passable())


def _phobia(spec: ArenaSpec) -> ArenaSpec:
    from ..planning import GridPlanner
    cost = np.where(spec.passable(), 2.0, np.inf)
    plan = GridPlanner(spec.shape, spec.goals).plan(cost, spec.start, spec.start_heading)
    memory = np.zeros(spec.shape)
    for cell in plan.cells[2:-2]:
        memory[cell] = 8.0
    return spec.copy(belief={"memory": memory})


SCENARIOS: dict[str, Scenario] = {s.name: s for s in [
    Scenario("flip_flop", "flip_flop", "S below a blocker; a decaying penalty on the last chosen cell flips the tie",
             {"replan_every_tick": True, "tie_break": "insertion", "recency_penalty": 0.2}),
    Scenario("plan_churn", "plan_churn", "open field whose early cells jitter by 1% each tick; full replan every tick",
             {"replan_every_tick": True, "tie_break": "insertion"}, _jitter_block(range(5, 10), range(0, 5), 0.01)),
    Scenario("perseveration", "perseveration", "two-cell pocket; myopic pick-minimum-fear rule",
             {"policy": "greedy_fear"}, _perseveration),
    Scenario("paralysis", "paralysis", "two equal first steps and a commit cost; idling looks cheaper",
             {"replan_every_tick": True, "decision_cost": 1.0, "idle_cost": 0.3}),
    Scenario("hypervigilance", "hypervigilance", "two avenues within 2%; pause to re-evaluate near ties",
             {"replan_every_tick": True, "pause_on_near_tie": True, "near_tie_eta": 0.03}, _hypervigilance),
    Scenario("futile_search", "futile_search", "two mirage bands over-valued as lures",
             {"mirage_value": 12.0}),
    Scenario("belief_incoherence", "belief_incoherence",
             "risky strip: local planner (r=1, no risk weight) against global; naive alternation",
             {"replan_every_tick": True, "local_radius": 1, "local_risk_weight": 0.0, "arbitration": "alternate"}, _belief_incoherence),
    Scenario("tie_break_thrash", "tie_break_thrash", "diamond with two equal diagonals; insertion tie-break and noise",
             {"replan_every_tick": True, "tie_break": "insertion", "recency_penalty": 0.05},
             _jitter_block(range(0, 10), range(0, 10), 0.005)),
    Scenario("corridor_thrashing", "corridor_thrashing", "two long corridors 1% apart; replan every tick, no commit",
             {"replan_every_tick": True, "recency_penalty": 1.5}, _corridor),
    Scenario("optimality_compulsion", "optimality_compulsion", "faint cost flicker on near-identical routes",
             {"accept_non_worse": True, "tie_break": "insertion"}, _jitter_block(range(0, 10), range(0, 10), 0.003)),
    Scenario("metric_mismatch", "metric_mismatch", "an ice band the planner's cost map does not know",
             {"unmodelled_terrain": True}),
    Scenario("policy_oscillation", "policy_oscillation",
             "risky-short top route, safe-long bottom; a flashing threat cue moves the risk weight",
             {"replan_every_tick": True, "threat_gain": 1.0, "threat_decay": 0.1}, _policy_oscillation),
    Scenario("myopic_ping_pong", "myopic_ping_pong", "fog ring; greedy short horizon forgets what it saw",
             {"replan_every_tick": True, "sensing_radius": 1, "planning_horizon": 1}, _ping_pong),
    Scenario("exploration_paralysis", "exploration_paralysis",
             "known patch, goal beyond the frontier; uncertainty penalty slightly too high",
             {"replan_every_tick": True, "sensing_radius": 1, "uncertainty_penalty": 2.5, "goal_value": 20.0,
              "hunger_rate": 0.5}),
    Scenario("phobia", "phobia", "food, rocks, social cells; aversive memory trail on the short corridor",
             {"memory_weight": 1.0}, _phobia),
    Scenario("clean_open", None, "open arena, default agent", {}),
    Scenario("clean_rocks", None, "scattered rocks, default agent", {}),
    Scenario("clean_corridor", None, "corridors of different lengths, default agent", {}),
    Scenario("clean_fog", None, "fog, plain sensing, default agent", {"sensing_radius": 1}),
    Scenario("clean_ice", None, "an ice band the planner knows", {}),
    Scenario("metric_mismatch_control", None, "the metric-mismatch arena and agent with the ice made normal",
             {"unmodelled_terrain": True}),
]}

BEHAVIOUR_SCENARIOS = [s for s in SCENARIOS.values() if s.behaviour]
CLEAN_CONTROLS = [s for s in SCENARIOS.values() if s.behaviour is None]

#: Variants a seed may pick: every one must give the same taxonomy row.
VARIANTS: tuple[str, ...] = ("identity", "mirror", "flip", "transpose", "embed")


def _embedded(spec: ArenaSpec) -> ArenaSpec:
    h, w = spec.shape
    return embed(spec, (h + 3, w + 3), (2, 1))


_VARIANT_FNS = {"identity": lambda spec: spec, "mirror": mirror, "flip": flip, "transpose": transpose,
                "embed": _embedded}


def apply_variant(spec: ArenaSpec, variant: str) -> ArenaSpec:
    """The arena mirrored, flipped, transposed or embedded in a larger grid of rock."""
    if variant not in _VARIANT_FNS:
        raise ValueError(f"variant: expected one of {', '.join(VARIANTS)}, got {variant!r}")
    return _VARIANT_FNS[variant](spec)


def get(name: str) -> Scenario:
    if name not in SCENARIOS:
        raise KeyError(f"scenario: unknown name {name!r} (see `embodied scenarios`)")
    return SCENARIOS[name]


def build(name: str, variant: str = "identity") -> tuple[ArenaSpec, AgentConfig]:
    """The arena (in the given variant) and the agent configuration of a scenario."""
    s = get(name)
    return apply_variant(s.arena(), variant), s.config()


def variant_for_seed(seed: int) -> str:
    """The variant a seed runs on (seeds cycle through all of them)."""
    return VARIANTS[seed % len(VARIANTS)]

"""The agent: beliefs, planners and the naive decision rule, with a governor hook.

One call to ``decide`` is one planning cycle: update beliefs from what is seen and
from the perturbation script, build the cost map, plan (global A* alternatives,
optionally the local window planner), pick a first step by the naive rule, let the
governor shape, keep or replace it, and decide whether to act or idle.
"""
from __future__ import annotations

import dataclasses
import math
from collections import Counter, deque

import numpy as np

from ..arena import KINDS, ArenaSpec
from ..energy import EnergyModel
from ..geometry import DELTAS, chebyshev, corner_cells, directions, step_length, turn_amount
from ..governor import Candidate, Context, Governor
from ..governor.base import _score
from ..planning import GridPlanner, LocalPlanner, Plan, plan_cost
from .beliefs import Beliefs
from .config import AgentConfig

Cell = tuple[int, int]


@dataclasses.dataclass(slots=True)
class Decision:
    """What the agent decided this tick, with everything the trace records."""

    direction: int | None            # None: idle
    ctx: Context
    replanned: bool
    predicted_energy: float
    target: Cell | None
    memory_free_first: int | None = None
    memory_free_len: int | None = None
    plan_len: int | None = None
    continues: bool = False          # a move whose plan goes straight on after it (physics passes through)


def _turn_key(heading: int, toward: int) -> str:
    """The identification key of a turn in place on ice: clockwise or anticlockwise."""
    return "ice_turn/cw" if (toward - heading) % 8 <= 4 else "ice_turn/ccw"


def _cue_due(cue: dict, tick: int) -> bool:
    start, every = cue["tick"], cue.get("every")
    return tick == start or (every is not None and tick > start and (tick - start) % every == 0)


class Agent:
    """The robot's decision stack for one episode.

    Args:
        spec: the arena (the agent reads its belief priors and its scripts).
        cfg: planner settings and cause knobs.
        governor: escape levers, or None for the naive agent.
        rng: the episode's generator (jitter draws); may be None when the arena has no jitter.
        energy: energy model used for predictions.
    """

    def __init__(self, spec: ArenaSpec, cfg: AgentConfig, governor: Governor | None,
                 rng: np.random.Generator | None, energy: EnergyModel | None = None) -> None:
        self.spec, self.cfg, self.governor, self.rng = spec, cfg, governor, rng
        self.energy = energy or EnergyModel()
        #: Work out ``Decision.continues`` (the physical executor passes straight through such moves).
        self.track_continuation = False
        self.goals = set(spec.goals)
        self.beliefs = Beliefs(spec, cfg)
        self.planner = GridPlanner(spec.shape, spec.goals, cfg.connectivity, cfg.tie_break)
        self.local = (LocalPlanner(spec.shape, spec.goals, cfg.local_radius, cfg.connectivity)
                      if cfg.local_radius else None)
        self._lure_planners: dict[frozenset, GridPlanner] = {}
        self.horizon = cfg.planning_horizon
        self.pos, self.heading = spec.start, spec.start_heading
        self.incumbent: Plan | None = None
        self.stationary = 0
        self.moved_last = False
        self.last_move: int | None = None
        self.visits: Counter = Counter({spec.start: 1})
        self.recent: deque = deque([spec.start], maxlen=max(1, cfg.poison_trail))
        #: (realized, nominal) energy of moves into ice and of turns on ice, for identification;
        #: also by move direction ("ice/2") and turn sense ("ice_turn/cw"), which differ on ice.
        self.surface_samples: dict[str, list[tuple[float, float]]] = {"ice": [], "ice_turn": []}
        #: Scales identified in an earlier episode in the same arena (a prior for identification).
        self.prior_scales: dict[str, float] = {}
        self.lure_misses = 0
        self.last_module = "local"
        self._tick_cache: dict[str, object] = {}
        self.jitter = [(np.array([c[0] for c in p["cells"]]), np.array([c[1] for c in p["cells"]]),
                        float(p["amplitude"])) for p in spec.perturbations if p["type"] == "jitter"]
        if self.jitter and rng is None:
            raise ValueError("agent: an arena with jitter needs a random generator")
        self.cues = [p for p in spec.perturbations if p["type"] == "threat_cue"]
        self.drifts = [p for p in spec.perturbations if p["type"] == "weight_drift"]
        self._risk_raw = 0.0      # threat spike above the base weight (decays)
        self._risk_drift = 0.0    # scripted drift of the risk weight (accumulates)
        if governor is not None:
            governor.reset()

    # ----------------------------------------------------------------- beliefs
    def _perturb(self, tick: int) -> None:
        b, cfg = self.beliefs, self.cfg
        if self.jitter:
            b.noise[:] = 1.0
            for rows, cols, amp in self.jitter:
                b.noise[rows, cols] = 1.0 + amp * self.rng.uniform(-1.0, 1.0, size=len(rows))
        if cfg.recency_penalty:
            b.recency *= cfg.recency_decay
        self._risk_raw *= cfg.threat_decay
        if cfg.threat_gain:
            for cue in self.cues:
                hit = _cue_due(cue, tick) if "tick" in cue else (
                    chebyshev(self.pos, tuple(cue["cell"])) <= cue.get("radius", 1))
                if hit:
                    self._risk_raw = max(self._risk_raw, cfg.threat_gain * cue["magnitude"])
        for drift in self.drifts:
            self._risk_drift += drift["rate"]
        # The weight never goes below zero, whatever the script says.
        b.risk_extra = max(self._risk_raw + self._risk_drift, -cfg.risk_weight)
        b.hunger += cfg.hunger_rate

    def cost_map(self, memory_weight: float | None = None) -> np.ndarray:
        return self.beliefs.cost_map(self.pos, memory_weight=memory_weight, horizon=self.horizon)

    def memory_free_plan(self) -> Plan | None:
        """The plan ignoring aversive memory (the length-optimal view)."""
        if "memory_free" not in self._tick_cache:
            self._tick_cache["memory_free"] = self.planner.plan(self.cost_map(memory_weight=0.0), self.pos, self.heading)
        return self._tick_cache["memory_free"]

    def memory_weighted_plan(self) -> Plan | None:
        if "memory_weighted" not in self._tick_cache:
            self._tick_cache["memory_weighted"] = self.planner.plan(self.cost_map(), self.pos, self.heading)
        return self._tick_cache["memory_weighted"]

    # ---------------------------------------------------------------- planning
    def _target_planner(self, cost: np.ndarray) -> tuple[GridPlanner, Cell | None]:
        if not self.cfg.mirage_value:
            return self.planner, None
        lures = self.beliefs.mirage_lures()
        if not lures:
            return self.planner, None
        key = frozenset(c for c, _ in lures)
        planner = self._lure_planners.get(key)
        if planner is None:
            planner = self._lure_planners[key] = GridPlanner(self.spec.shape, sorted(key),
                                                             self.cfg.connectivity, self.planner.tie_break)
            planner.turn_cost = self.planner.turn_cost
        to_lure = planner.plan(cost, self.pos, self.heading)
        to_goal = self.planner.plan(cost, self.pos, self.heading)
        if to_lure is None or to_goal is None:
            return self.planner, None
        lure = to_lure.cells[-1]
        beyond = min(abs(lure[0] - g[0]) + abs(lure[1] - g[1]) for g in self.goals) * 2.0
        value = lures[0][1]
        if to_lure.cost + beyond - value < to_goal.cost:
            return planner, lure
        return self.planner, None

    def _incumbent(self, cost: np.ndarray, target: Cell | None, flat: list[float]) -> Candidate | None:
        inc = self.incumbent
        if inc is None or len(inc.cells) < 2 or inc.cells[0] != self.pos:
            return None
        end = inc.cells[-1]
        if (target is None and end not in self.goals) or (target is not None and end != target):
            return None
        c = plan_cost(inc.cells, cost, self.planner.turn_cost, self.heading, flat)
        return Candidate(Plan(inc.cells, c), c)

    def _greedy_candidates(self) -> list[Candidate]:
        fear = self.beliefs.fear if self.beliefs.fear is not None else np.zeros(self.spec.shape)
        out = []
        h, w = self.spec.shape
        for d in directions(self.cfg.connectivity):
            dr, dc = DELTAS[d]
            n = (self.pos[0] + dr, self.pos[1] + dc)
            if not (0 <= n[0] < h and 0 <= n[1] < w) or self.beliefs.blocked[n]:
                continue
            corners = corner_cells(self.pos, d)
            if not corners or not any(self.beliefs.blocked[x] for x in corners):
                out.append(Candidate(Plan((self.pos, n), float(fear[n])), float(fear[n])))
        if self.cfg.tie_break == "heading" and self.heading is not None:
            out.sort(key=lambda c: (c.score, turn_amount(self.heading, c.direction)))
        else:
            out.sort(key=lambda c: c.score)
        return out

    # ---------------------------------------------------------------- decision
    def decide(self, tick: int, new_cells: list[Cell], goal_dist: float) -> Decision:
        cfg, b, gov = self.cfg, self.beliefs, self.governor
        self._tick_cache = {}
        self._perturb(tick)
        ctx = Context(tick=tick, pos=self.pos, heading=self.heading, goal_dist=goal_dist,
                      candidates=[], incumbent=None, proposal=None, new_cells=new_cells,
                      stationary=self.stationary, last_move=self.last_move, near_tie=False, agent=self)
        if gov is not None:
            gov.beliefs(self, ctx)
        cost = self.cost_map()
        target = None
        replanned = True
        if cfg.policy == "greedy_fear":
            ctx.candidates = self._greedy_candidates()
            inc = None
        else:
            planner, target = self._target_planner(cost)
            flat = b.flat(cost)
            inc = self._incumbent(cost, target, flat)
            new_on_plan = bool(new_cells) and inc is not None
            replanned = (cfg.replan_every_tick or cfg.accept_non_worse or inc is None
                         or not math.isfinite(inc.score) or new_on_plan or gov is not None)
            if replanned:
                ctx.candidates = [Candidate(p, p.cost) for p in planner.alternatives(cost, self.pos, self.heading, flat)]
            if self.local is not None and replanned:
                local_cost = b.cost_map(self.pos, risk_weight=cfg.local_risk_weight, horizon=self.horizon)
                ctx.local_candidates = [Candidate(p, p.cost) for p in self.local.alternatives(local_cost, self.pos)]
                ctx.local_first = ctx.local_candidates[0].direction if ctx.local_candidates else None
        finite = [c for c in ctx.candidates if math.isfinite(c.score)]
        ctx.near_tie = len(finite) >= 2 and finite[1].score <= (1 + cfg.near_tie_eta) * finite[0].score
        ctx.incumbent = inc
        if gov is not None:
            gov.shape(ctx)
        ctx.candidates.sort(key=_score)
        ctx.ranked = True   # from here on no lever changes a score
        best = ctx.best()
        # The naive rule.
        if best is None:
            ctx.proposal = inc
        elif cfg.accept_non_worse and inc is not None and math.isfinite(inc.score):
            ctx.proposal = best if best.score <= inc.score + 1e-12 else inc
        elif cfg.replan_every_tick or inc is None or not math.isfinite(inc.score) or bool(new_cells):
            ctx.proposal = best
        else:
            ctx.proposal = inc
        if ctx.local_candidates and best is not None and ctx.local_first is not None \
                and ctx.local_first != best.direction and cfg.arbitration == "alternate":
            module = "global" if self.last_module == "local" else "local"
            self.last_module = module
            if module == "local":
                pick = next((c for c in ctx.candidates if c.direction == ctx.local_first), None)
                ctx.proposal = pick or ctx.proposal
        if gov is not None:
            gov.select(ctx)
        chosen = ctx.proposal
        # Act or idle.
        if chosen is None or chosen.first is None:
            ctx.idle, ctx.idle_reason = True, "no_plan" if chosen is None else "at_goal"
        else:
            self._idle_rule(ctx, chosen)
            if gov is not None:
                gov.gate(ctx)
        if inc is not None and chosen is not None and chosen.plan.cells != inc.plan.cells:
            ctx.switched = True
        direction = None if ctx.idle else chosen.direction
        if chosen is not None and chosen.first is not None:
            self.incumbent = chosen.plan
            if cfg.recency_penalty and direction is not None:
                b.recency[chosen.first] += cfg.recency_penalty
        mf_first = mf_len = None
        if cfg.memory_weight > 0 and cfg.policy == "plan" and b.has_memory():
            mf = self.memory_free_plan()
            if mf is not None:
                mf_first, mf_len = mf.first_direction(), len(mf.cells) - 1
        continues = False
        if self.track_continuation and direction is not None and direction == self.heading:
            if cfg.policy == "plan":
                dirs = chosen.plan.directions(2)
                continues = len(dirs) > 1 and dirs[1] == direction
            else:
                # A planless policy has no next step to look at; it expects to keep its momentum.
                continues = self.moved_last and self.last_move == direction
        return Decision(direction=direction, ctx=ctx, replanned=replanned,
                        predicted_energy=self._predict_energy(direction, continues), target=target, continues=continues,
                        memory_free_first=mf_first, memory_free_len=mf_len,
                        plan_len=None if chosen is None else len(chosen.plan.cells) - 1)

    def _idle_rule(self, ctx: Context, chosen: Candidate) -> None:
        cfg, b = self.cfg, self.beliefs
        if cfg.pause_on_near_tie and ctx.near_tie:
            ctx.idle, ctx.idle_reason = True, "pause_near_tie"
            ctx.idle_score, ctx.act_score = chosen.score + cfg.idle_cost, chosen.score
        elif cfg.decision_cost and not self.moved_last and ctx.near_tie:
            ctx.act_score = chosen.score + cfg.decision_cost
            ctx.idle_score = chosen.score + cfg.idle_cost
            if ctx.idle_score < ctx.act_score:
                ctx.idle, ctx.idle_reason = True, "decision_cost"
        elif cfg.goal_value is not None:
            worth = cfg.goal_value + cfg.hunger_urgency * b.hunger
            ctx.act_score, ctx.idle_score = chosen.score, worth
            if chosen.score > worth:
                ctx.idle, ctx.idle_reason = True, "not_worth_it"

    def _predict_energy(self, direction: int | None, continues: bool = False) -> float:
        e = self.energy
        if direction is None:
            return e.idle
        if self.heading is not None and direction != self.heading:
            energy = e.turn_energy(min(turn_amount(self.heading, direction), 2) / 2)
            if self.pos in self.beliefs.ice_cells:
                scale = self.beliefs.energy_scale
                energy *= scale.get(_turn_key(self.heading, direction), scale["ice_turn"])
            return energy
        dr, dc = DELTAS[direction]
        cell = (self.pos[0] + dr, self.pos[1] + dc)
        energy = e.move_energy(self.beliefs.energy.item(cell), step_length(direction), not self.moved_last, not continues)
        if cell in self.beliefs.ice_cells:
            scale = self.beliefs.energy_scale
            energy *= scale.get(f"ice/{direction}", scale["ice"])
        return energy

    # ------------------------------------------------------------ after a step
    def after_step(self, decision: Decision, pos: Cell, heading: int | None, moved: bool,
                   energy_used: float) -> None:
        """Update the agent's own state from what the executor did."""
        b = self.beliefs
        d = decision.direction
        if not moved and d is not None and heading != self.heading and self.pos in b.ice_cells:
            nominal = self.energy.turn_energy(min(turn_amount(self.heading, heading), 2) / 2)
            self._sample("ice_turn", _turn_key(self.heading, heading), energy_used, nominal)
        if moved:
            if pos in b.ice_cells:
                nominal = self.energy.move_energy(1.0, step_length(d), not self.moved_last, not decision.continues)
                self._sample("ice", f"ice/{d}", energy_used, nominal)
            if self.incumbent is not None and len(self.incumbent.cells) > 1 and self.incumbent.cells[1] == pos:
                self.incumbent = Plan(self.incumbent.cells[1:], 0.0)
            else:
                self.incumbent = None
            self.last_move = d
            self.visits[pos] += 1
            self.recent.append(pos)
            self.stationary = 0
            if pos in b.mirage_cells and pos not in b.mirage_visited:
                b.mirage_visited.add(pos)
                self.lure_misses += 1
        else:
            self.stationary += 1
        self.pos, self.heading, self.moved_last = pos, heading, moved
        if self.cfg.poison_trail and self.spec.kinds.item(pos) == KINDS["poison"]:
            self._lay_trail()
        if self.governor is not None:
            self.governor.after(self, decision.ctx)

    def identified_scales(self) -> dict[str, float]:
        """Realized / nominal energy per surface key over this episode's samples (plain ratio of
        sums, the best estimate to carry to the next episode), on top of any prior."""
        out = dict(self.prior_scales)
        for key, samples in self.surface_samples.items():
            nominal = sum(p for _, p in samples)
            if nominal > 0:
                out[key] = sum(r for r, _ in samples) / nominal
        return out

    def _sample(self, cls: str, key: str, realized: float, nominal: float) -> None:
        """Record an action on ice for identification: by class, and by direction or turn sense."""
        self.surface_samples[cls].append((realized, nominal))
        self.surface_samples.setdefault(key, []).append((realized, nominal))

    def _lay_trail(self) -> None:
        """Aversive memory on the cells walked just before the bad meal."""
        for c in self.recent:
            self.beliefs.lay_memory(c, 3.0)

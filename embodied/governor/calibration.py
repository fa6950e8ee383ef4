"""Levers that correct beliefs online: identification, lure calibration, uncertainty
credit, exposure/extinction of aversive memory, progress quota, visit shaping,
frontier-aware tie-break."""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from .base import Context, Lever


@dataclasses.dataclass
class RegionIdentification(Lever):
    """Estimate the energy scale of a surface class from realized / predicted actions on it.

    Moves into ice and turns on ice are identified separately (on the physical
    robot a turn on ice slips far more than a glide across it), and also by move
    direction and turn sense, whose costs differ on ice (the robot slides toward
    what is ahead of it); a prediction uses the finest scale measured so far. The
    scale is a ratio of exponentially weighted sums (``forget``), so it follows a
    band whose first, partly-on-the-edge samples are not typical. Once
    ``min_samples`` of a class are seen, its predictions are multiplied by the
    measured ratio, and the belief energy of every ice cell by the move scale
    (region tagging), so the planner routes by it too.
    """

    name = "region_identification"
    min_samples: int = 1
    #: Weight of an older sample relative to the next newer one (1.0: plain ratio of sums).
    forget: float = 0.5
    #: How many samples a scale carried from an earlier episode (``run_episode(scales=...)``) is worth.
    prior_weight: float = 8.0

    _sums: dict = dataclasses.field(default_factory=dict, repr=False)   # key -> [samples seen, R, P]

    def beliefs(self, agent, ctx: Context) -> None:
        prior = agent.prior_scales
        for key, samples in agent.surface_samples.items():
            n = len(samples)
            if n < self.min_samples:
                continue
            acc = self._sums.get(key)
            if acc is None:
                acc = self._sums[key] = [0, 0.0, 0.0]
                if key in prior:
                    # What an earlier episode in this arena identified counts as ``prior_weight`` samples.
                    p0 = self.prior_weight * samples[0][1]
                    acc[1], acc[2] = prior[key] * p0, p0
            if acc[0] == n:
                continue
            for r, p in samples[acc[0]:]:
                acc[1] = acc[1] * self.forget + r
                acc[2] = acc[2] * self.forget + p
            acc[0] = n
            realized, predicted_nominal = acc[1], acc[2]
            if predicted_nominal > 0:
                scale = realized / predicted_nominal
                if abs(scale - agent.beliefs.energy_scale.get(key, 1.0)) > 1e-6:
                    ctx.note(self, f"{key} energy scale identified: {scale:.3f} from {len(samples)} actions")
                agent.beliefs.energy_scale[key] = scale

    def reset(self) -> None:
        self._sums = {}


@dataclasses.dataclass
class LureCalibration(Lever):
    """Shrink the value of mirage lures by ``shrink`` each time one turns out empty."""

    name = "lure_calibration"
    shrink: float = 0.0
    _seen: int = dataclasses.field(default=0, repr=False)

    def beliefs(self, agent, ctx: Context) -> None:
        b = agent.beliefs
        if b.mirage_visited and b.mirage_scale > 0 and agent.lure_misses > self._seen:
            self._seen = agent.lure_misses
            b.mirage_scale *= self.shrink
            ctx.note(self, f"lure came up empty: lure value scaled to {b.mirage_scale:.2f}")

    def reset(self) -> None:
        self._seen = 0


@dataclasses.dataclass
class InformationGainBonus(Lever):
    """Credit per unknown cell that offsets the uncertainty penalty [cost units]."""

    name = "information_gain_bonus"
    credit: float = 2.0

    def beliefs(self, agent, ctx: Context) -> None:
        agent.beliefs.uncertainty_credit = self.credit


@dataclasses.dataclass
class Extinction(Lever):
    """Exposure: re-test avoided cells whose aversive memory makes the plan detour.

    When the memory-weighted plan is longer than the memory-free plan by more than
    ``inflation_trigger``, the memory on the memory-free plan's cells that are seen
    to be safe (believed risk below ``safe_risk``) is extinguished; cells the robot
    stands on lose their memory too.
    """

    name = "extinction"
    inflation_trigger: float = 0.15
    safe_risk: float = 0.1

    def beliefs(self, agent, ctx: Context) -> None:
        b = agent.beliefs
        if not b.has_memory():
            return
        if b.memory[ctx.pos] > 0:
            b.set_memory(ctx.pos, 0.0)
        free, weighted = agent.memory_free_plan(), agent.memory_weighted_plan()
        if free is None or weighted is None:
            return
        lf, lw = len(free.cells) - 1, len(weighted.cells) - 1
        if lf > 0 and (lw - lf) / lf > self.inflation_trigger:
            cells = [c for c in free.cells if b.memory[c] > 0 and b.known[c] and b.risk[c] < self.safe_risk]
            if cells:
                for c in cells:
                    b.set_memory(c, 0.0)
                ctx.note(self, f"exposure: detour +{(lw - lf) / lf:.0%}; memory extinguished on {len(cells)} safe cells")


@dataclasses.dataclass
class ProgressQuota(Lever):
    """If progress over ``window`` ticks is below ``min_progress`` cells, drop soft lures for good."""

    name = "progress_quota"
    window: int = 8
    min_progress: float = 2.0
    _dist: list = dataclasses.field(default_factory=list, repr=False)

    def reset(self) -> None:
        self._dist = []

    def beliefs(self, agent, ctx: Context) -> None:
        self._dist.append(ctx.goal_dist)
        if len(self._dist) > self.window and self._dist[-self.window - 1] - self._dist[-1] < self.min_progress:
            if agent.beliefs.mirage_scale > 0:
                agent.beliefs.mirage_scale = 0.0
                ctx.note(self, f"progress {self._dist[-self.window - 1] - self._dist[-1]:.1f} < {self.min_progress} "
                               f"in {self.window} ticks: lures dropped")


@dataclasses.dataclass
class VisitPenalty(Lever):
    """Shaping: a step into a cell visited n times costs ``weight * sqrt(n)`` more."""

    name = "visit_penalty"
    weight: float = 0.3

    def shape(self, ctx: Context) -> None:
        visits = ctx.agent.visits
        for c in ctx.candidates:
            if c.first is not None and visits.get(c.first):
                c.score += self.weight * math.sqrt(visits[c.first])


@dataclasses.dataclass
class FrontierTieBreak(Lever):
    """Among near-tied first steps prefer the one that reveals more unknown cells."""

    name = "frontier_tie_break"
    bonus: float = 0.05
    eta: float = 0.03

    def shape(self, ctx: Context) -> None:
        agent = ctx.agent
        if not ctx.near_tie or agent.beliefs.known.all():
            return
        best = ctx.best()
        r = agent.beliefs.radius
        for c in ctx.candidates:
            if c.first is None or not math.isfinite(c.score) or c.score > best.score * (1 + self.eta):
                continue
            (rr, cc) = c.first
            window = agent.beliefs.known[max(0, rr - r):rr + r + 1, max(0, cc - r):cc + r + 1]
            c.score -= self.bonus * float(np.count_nonzero(~window))

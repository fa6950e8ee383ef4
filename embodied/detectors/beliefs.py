"""Detectors of a split between beliefs or between belief and reality: belief incoherence,
metric mismatch, phobic avoidance."""
from __future__ import annotations

import collections
import dataclasses

from .base import Detector


@dataclasses.dataclass
class BeliefIncoherence(Detector):
    """Local and global planners persistently recommend different first steps.

    Fires when over ``window`` ticks the mismatch rate is at least ``min_rate``,
    a run of at least ``min_run`` mismatches in a row ends in the window, and
    the rationale gap (how much worse the global view scores the local choice)
    reaches ``min_gap``.
    """

    name = "belief_incoherence"
    window: int = 10
    min_rate: float = 0.5
    min_run: int = 3
    min_gap: float = 0.5

    def features(self):
        k, gap, state = self.min_run, self.min_gap, [0]     # the current run of mismatches

        def run(rs):
            r = rs[-1]
            mismatch = r["local_first"] is not None and r["global_first"] is not None \
                and r["local_first"] != r["global_first"]
            state[0] = state[0] + 1 if mismatch else 0
            return state[0] >= k

        def wide(rs):
            g = rs[-1]["rationale_gap"]
            return g is not None and g >= gap
        return {"run": run, "wide_gap": wide}

    def trigger(self):
        return "mismatch", self.min_run

    def check(self, rec):
        both = self.count("both_planners")
        if both < self.window // 2:
            return None
        rate = self.count("mismatch") / both
        if rate >= self.min_rate and self.count("run") and self.count("wide_gap"):
            return {"mismatch_rate": round(rate, 3), "run": self.min_run, "gap_at_least": self.min_gap}
        return None


@dataclasses.dataclass
class MetricMismatch(Detector):
    """Realized / predicted energy at least ``1 + epsilon`` over the last ``span`` actions
    (moves and turns; idle and bump ticks neither count nor break the run), for
    ``persist`` actions in a row."""

    name = "metric_mismatch"
    window: int = 1
    epsilon: float = 0.15
    span: int = 4
    #: Ten actions: on the robot the governed agent's worst run while it identifies the
    #: band is 7 windows, the naive agent's shortest 16 (14 on the grid), over 5 seeds.
    persist: int = 10

    def reset(self) -> None:
        super().reset()
        self._recent = collections.deque()
        self._sums = [0.0, 0.0]        # realized and predicted energy over ``_recent``
        self._run = []

    def min_records(self) -> int:
        return 1

    def check(self, rec):
        if not (rec["moved"] or rec["turned"]) or rec["pred_energy"] <= 0:
            return self._verdict()
        recent, sums = self._recent, self._sums
        e, p = rec["energy"], rec["pred_energy"]
        recent.append((e, p))
        sums[0] += e
        sums[1] += p
        if len(recent) > self.span:
            e0, p0 = recent.popleft()
            sums[0] -= e0
            sums[1] -= p0
        if len(recent) == self.span:
            rho = sums[0] / sums[1]
            if rho >= 1 + self.epsilon:
                self._run.append(rho)
            else:
                self._run = []
        return self._verdict()

    def _verdict(self):
        if len(self._run) >= self.persist:
            return {"rho_energy": round(sum(self._run) / len(self._run), 3), "actions": len(self._run)}
        return None


@dataclasses.dataclass
class Phobia(Detector):
    """Durable, decisive avoidance: for ``min_ticks`` ticks in a row the chosen plan is at
    least ``min_inflation`` longer than the memory-free (length-optimal) plan from the
    same cell, and within that run the memory-weighted and memory-free first steps
    disagree at least once (the decision point)."""

    name = "phobia"
    window: int = 1
    min_ticks: int = 4
    min_inflation: float = 0.2

    def reset(self) -> None:
        super().reset()
        self._run = 0
        self._mismatch = False
        self._infl = 0.0

    def min_records(self) -> int:
        return 1

    def check(self, rec):
        mf, ln = rec["memfree_first"], rec["memfree_len"]
        if mf is None or not ln or rec["plan_len"] is None:
            self._run, self._mismatch, self._infl = 0, False, 0.0
            return None
        infl = (rec["plan_len"] - ln) / ln
        if infl >= self.min_inflation:
            self._run += 1
            self._infl = max(self._infl, infl)
            self._mismatch |= rec["first"] is not None and rec["first"] != mf
        else:
            self._run, self._mismatch, self._infl = 0, False, 0.0
        if self._run >= self.min_ticks and self._mismatch:
            return {"inflated_ticks": self._run, "detour_inflation": round(self._infl, 3)}
        return None

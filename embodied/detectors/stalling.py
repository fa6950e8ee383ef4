"""Detectors of non-execution: paralysis, hypervigilance, exploration paralysis."""
from __future__ import annotations

import dataclasses

from .base import Detector


@dataclasses.dataclass
class Paralysis(Detector):
    """Planning continues, no step is taken, nothing new is seen, and idling scores
    within ``lam`` of the best step (``c_idle <= min(c_A, c_B) + lambda``) under a near-tie."""

    name = "paralysis"
    window: int = 6
    lam: float = 1.0
    min_tie_share: float = 0.5

    def guard(self):
        return self.count("idle") == self._n

    def check(self, rec):
        recs = list(self.buffer)
        if any(r["action"] != "idle" for r in recs) or any(r["new_obs"] for r in recs[1:]):
            return None
        if sum(r["replanned"] for r in recs) < len(recs) - 1:
            return None
        close = [r for r in recs if r["idle_score"] is not None and r["plans"]
                 and r["idle_score"] <= r["plans"][0]["cost"] + self.lam]
        ties = sum(r["near_tie"] for r in recs)
        if len(close) >= len(recs) - 1 and ties >= self.min_tie_share * len(recs):
            return {"idle_ticks": len(recs), "idle_margin": round(close[-1]["idle_score"] - close[-1]["plans"][0]["cost"], 3),
                    "progress": self.progress()}
        return None


@dataclasses.dataclass
class Hypervigilance(Detector):
    """Planning dominates execution under frequent near-ties with negligible progress."""

    name = "hypervigilance"
    window: int = 8
    min_ratio: float = 3.0
    min_tie_share: float = 0.5
    max_progress: float = 1.0

    def guard(self):
        return self.count("near_tie") >= self.min_tie_share * self._n and self.progress() <= self.max_progress

    def check(self, rec):
        planning, moves = self.count("replanned"), self.count("moved")
        ratio = planning / max(moves, 1)
        ties = self.count("near_tie") / self._n
        prog = self.progress()
        if ratio >= self.min_ratio and ties >= self.min_tie_share and prog <= self.max_progress:
            return {"planning_per_move": round(ratio, 2), "near_tie_share": round(ties, 2), "progress": prog}
        return None


@dataclasses.dataclass
class ExplorationParalysis(Detector):
    """No frontier visits while the drive rises, replans stay high, and idling is preferred
    (``c_idle <= c_frontier + lambda``), with unknown cells left and the goal not yet reached."""

    name = "exploration_paralysis"
    window: int = 6
    lam: float = 1.0

    def guard(self):
        return self.count("moved") == 0 and self._counts.records[-1]["unknown"] > 0

    def check(self, rec):
        recs = list(self.buffer)
        if not all(r["unknown"] > 0 for r in recs) or any(r["frontier_visit"] for r in recs):
            return None
        if recs[-1]["hunger"] <= recs[0]["hunger"] or any(r["moved"] for r in recs):
            return None
        if sum(r["replanned"] for r in recs) < len(recs) - 1:
            return None
        idle_pref = [r for r in recs if r["idle_score"] is not None and r["act_score"] is not None
                     and r["action"] == "idle" and r["idle_score"] <= r["act_score"] + self.lam]
        if len(idle_pref) >= len(recs) - 1:
            return {"idle_ticks": len(idle_pref), "unknown": recs[-1]["unknown"],
                    "hunger_rise": round(recs[-1]["hunger"] - recs[0]["hunger"], 3)}
        return None

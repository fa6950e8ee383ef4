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

    def features(self):
        lam = self.lam

        def close(rs):
            r = rs[-1]
            return r["idle_score"] is not None and bool(r["plans"]) and r["plans"][0]["cost"] is not None \
                and r["idle_score"] <= r["plans"][0]["cost"] + lam
        return {"idle_close": close}

    def trigger(self):
        return "idle", self.window

    def check(self, rec):
        n = self._n
        if self.count("idle") < n or self.count("new_obs", n - 1) or self.count("replanned") < n - 1:
            return None
        close = self.count("idle_close")
        if close >= n - 1 and self.count("near_tie") >= self.min_tie_share * n:
            return {"idle_ticks": n, "progress": self.progress()}
        return None


@dataclasses.dataclass
class Hypervigilance(Detector):
    """Planning dominates execution under frequent near-ties with negligible progress."""

    name = "hypervigilance"
    window: int = 8
    min_ratio: float = 3.0
    min_tie_share: float = 0.5
    max_progress: float = 1.0

    def trigger(self):
        return "near_tie", self.min_tie_share * self.window

    def check(self, rec):
        ratio = self.count("replanned") / max(self.count("moved"), 1)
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

    def features(self):
        lam = self.lam

        def idle_preferred(rs):
            r = rs[-1]
            return (r["action"] == "idle" and r["idle_score"] is not None and r["act_score"] is not None
                    and r["idle_score"] <= r["act_score"] + lam)
        return {"idle_preferred": idle_preferred}

    def trigger(self):
        return "idle_preferred", self.window - 1

    def check(self, rec):
        n = self._n
        if self.count("moved") or self.count("revealed") or self.count("unknown_left") < n:
            return None
        first = self.first()
        if rec["hunger"] <= first["hunger"] or self.count("replanned") < n - 1:
            return None
        if self.count("idle_preferred") >= n - 1:
            return {"idle_ticks": n, "unknown": rec["unknown"], "hunger_rise": round(rec["hunger"] - first["hunger"], 3)}
        return None

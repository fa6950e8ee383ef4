"""Detectors of compulsive re-planning: plan churn and optimality compulsion."""
from __future__ import annotations

import dataclasses
import statistics

from .base import Detector


@dataclasses.dataclass
class PlanChurn(Detector):
    """Frequent replans that rewrite the plan prefix for a negligible gain.

    Fires when ``window`` ticks hold at least ``min_replans`` replans, the mean
    prefix-edit fraction over the first four steps (trace field prefix_edit) is at least
    ``min_edit``, and at least ``min_negligible`` of the edits gained less than
    ``delta_rel`` of the plan's cost.
    """

    name = "plan_churn"
    window: int = 10
    min_replans: int = 6
    min_edit: float = 0.3
    delta_rel: float = 0.05
    min_negligible: float = 0.6

    def guard(self):
        return self.count("replanned") >= self.min_replans and self.count("edit") >= 1

    def check(self, rec):
        recs = list(self.buffer)
        replans = sum(r["replanned"] for r in recs)
        edits, negligible = [], 0
        for b in recs[1:]:
            e = b["prefix_edit"]
            if not e:
                continue
            edits.append(e)
            gain = b["gain"]
            if gain is None or abs(gain) < self.delta_rel * max(b["chosen_cost"] or 0.0, 1e-9):
                negligible += 1
        if not edits:
            return None
        mean_edit = sum(edits) / (len(recs) - 1)
        if replans >= self.min_replans and mean_edit >= self.min_edit and negligible >= self.min_negligible * len(edits):
            return {"replans": replans, "prefix_edit": round(mean_edit, 3), "edits": len(edits),
                    "negligible": negligible}
        return None


@dataclasses.dataclass
class OptimalityCompulsion(Detector):
    """Many plan switches for sub-delta predicted improvements.

    Fires when ``window`` ticks hold at least ``min_switches`` switches of the
    first step whose median predicted improvement is below ``delta_rel`` of the
    plan's cost.
    """

    name = "optimality_compulsion"
    window: int = 20
    min_switches: int = 4
    delta_rel: float = 0.01

    def guard(self):
        return self.count("switched") >= self.min_switches

    def check(self, rec):
        gains = [r["gain"] / max(r["chosen_cost"], 1e-9) for r in self.buffer
                 if r["switched"] and r["gain"] is not None and r["chosen_cost"]]
        if len(gains) >= self.min_switches and statistics.median(gains) < self.delta_rel:
            return {"switches": len(gains), "median_gain": round(statistics.median(gains), 5),
                    "moves": sum(r["moved"] for r in self.buffer)}
        return None

"""Detectors of compulsive re-planning: plan churn and optimality compulsion."""
from __future__ import annotations

import dataclasses
import statistics

from .base import Detector


def levenshtein(a: list, b: list) -> int:
    prev = list(range(len(b) + 1))
    for i, x in enumerate(a, 1):
        cur = [i]
        for j, y in enumerate(b, 1):
            cur.append(min(prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (x != y)))
        prev = cur
    return prev[-1]


def prefix_edit(prev: dict, rec: dict, k: int) -> float | None:
    """Normalised Levenshtein distance between consecutive plan prefixes of ``k`` steps.

    The previous prefix is advanced by the move just made, so following a plan
    is not an edit. Steps are directions, so nothing depends on coordinates.
    """
    a, b = prev.get("prefix_dirs"), rec.get("prefix_dirs")
    if a and prev["moved"] and a[0] == prev["dir"]:
        a = a[1:]
    if not a or not b:
        return None
    a, b = a[:k], b[:k]
    n = max(len(a), len(b))
    return levenshtein(a, b) / n if n else 0.0


@dataclasses.dataclass
class PlanChurn(Detector):
    """Frequent replans that rewrite the plan prefix for a negligible gain.

    Fires when ``window`` ticks hold at least ``min_replans`` replans, the mean
    prefix-edit fraction over the first ``prefix_steps`` steps is at least
    ``min_edit``, and at least ``min_negligible`` of the edits gained less than
    ``delta_rel`` of the plan's cost.
    """

    name = "plan_churn"
    window: int = 10
    min_replans: int = 6
    prefix_steps: int = 4
    min_edit: float = 0.3
    delta_rel: float = 0.05
    min_negligible: float = 0.6

    def check(self, rec):
        recs = list(self.buffer)
        replans = sum(r["replanned"] for r in recs)
        edits, negligible = [], 0
        for a, b in zip(recs, recs[1:]):
            e = prefix_edit(a, b, self.prefix_steps)
            if e is None or e == 0:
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

    def check(self, rec):
        gains = [r["gain"] / max(r["chosen_cost"], 1e-9) for r in self.buffer
                 if r["switched"] and r["gain"] is not None and r["chosen_cost"]]
        if len(gains) >= self.min_switches and statistics.median(gains) < self.delta_rel:
            return {"switches": len(gains), "median_gain": round(statistics.median(gains), 5),
                    "moves": sum(r["moved"] for r in self.buffer)}
        return None

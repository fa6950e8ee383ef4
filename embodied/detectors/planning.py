"""Detectors of compulsive re-planning: plan churn and optimality compulsion."""
from __future__ import annotations

import dataclasses

from .base import Detector


@dataclasses.dataclass
class PlanChurn(Detector):
    """Frequent replans that rewrite the plan prefix for a negligible gain.

    Fires when ``window`` ticks hold at least ``min_replans`` replans, the mean
    prefix-edit fraction over the first four steps (trace field prefix_edit) is
    at least ``min_edit``, and at least ``min_negligible`` of the edits gained
    less than ``delta_rel`` of the plan's cost.
    """

    name = "plan_churn"
    window: int = 10
    min_replans: int = 6
    min_edit: float = 0.3
    delta_rel: float = 0.05
    min_negligible: float = 0.6

    def features(self):
        delta = self.delta_rel

        def negligible(rs):
            r = rs[-1]
            if not r["prefix_edit"]:
                return False
            return r["gain"] is None or abs(r["gain"]) < delta * max(r["chosen_cost"] or 0.0, 1e-9)
        return {"negligible": negligible}

    def trigger(self):
        return "replanned", self.min_replans

    def check(self, rec):
        replans = self.count("replanned")
        edits = self.count("edit", self._n - 1)
        if replans < self.min_replans or not edits:
            return None
        mean_edit = self.count("edit_sum", self._n - 1) / (self._n - 1)
        negligible = self.count("negligible", self._n - 1)
        if mean_edit >= self.min_edit and negligible >= self.min_negligible * edits:
            return {"replans": int(replans), "prefix_edit": round(mean_edit, 3), "edits": int(edits),
                    "negligible": int(negligible)}
        return None


@dataclasses.dataclass
class OptimalityCompulsion(Detector):
    """Many plan switches for sub-delta predicted improvements.

    Fires when ``window`` ticks hold at least ``min_switches`` plan switches and
    at least half of them (the median) were predicted to gain less than
    ``delta_rel`` of the plan's cost.
    """

    name = "optimality_compulsion"
    window: int = 20
    min_switches: int = 4
    delta_rel: float = 0.01

    def features(self):
        delta = self.delta_rel

        def costed(rs):
            r = rs[-1]
            return bool(r["switched"] and r["gain"] is not None and r["chosen_cost"])

        def sub_delta(rs):
            r = rs[-1]
            return costed(rs) and r["gain"] / r["chosen_cost"] < delta
        return {"costed_switch": costed, "sub_delta": sub_delta}

    def trigger(self):
        return "costed_switch", self.min_switches

    def check(self, rec):
        switches = self.count("costed_switch")
        small = self.count("sub_delta")
        if switches >= self.min_switches and small >= switches / 2:
            return {"switches": int(switches), "sub_delta": int(small), "moves": int(self.count("moved"))}
        return None

"""Detectors of motion without progress: perseveration loops and futile search."""
from __future__ import annotations

import dataclasses

from .base import Detector


@dataclasses.dataclass
class Perseveration(Detector):
    """A short positional cycle (period 2..``max_period``) repeated ``min_cycles`` times
    with at most ``max_progress`` cells of progress; positions are compared to each
    other only, never to fixed coordinates."""

    name = "perseveration"
    window: int = 16
    max_period: int = 3
    min_cycles: int = 2
    max_progress: float = 1.0

    def guard(self):
        return self.count("moved") >= 2 * (self.min_cycles + 1) and self.progress() <= self.max_progress

    def check(self, rec):
        pos = [tuple(r["pos"]) for r in self.buffer if r["moved"]]
        for p in range(2, self.max_period + 1):
            n = p * (self.min_cycles + 1)
            if len(pos) < n:
                continue
            tail = pos[-n:]
            if len(set(tail)) >= 2 and all(tail[i] == tail[i - p] for i in range(p, n)):
                revisit = 1 - len(set(pos)) / len(pos)
                prog = self.progress()
                if prog <= self.max_progress:
                    return {"period": p, "cycles": n // p, "revisit_ratio": round(revisit, 3), "progress": prog}
        return None


@dataclasses.dataclass
class FutileSearch(Detector):
    """Moving a lot without getting closer: low progress, high meander, energy not matched by progress.

    Fires when over ``window`` ticks the robot moved on at least half of them, made
    at most ``max_progress`` cells of progress, meandered (at least
    ``min_turns_per_cell`` quarter turns per cell moved, or at least ``min_retreat_share`` of its
    moves taking it farther from the goal with at least ``min_swings`` switches
    between approach and retreat), and the realized-minus-predicted gap exceeds
    ``min_energy_gap``: time and energy spent against the drop of the chosen
    plan's own predicted cost-to-go (a decisive detour that goes as planned has
    no gap; chasing targets that come up empty has a large one).
    """

    name = "futile_search"
    window: int = 16
    max_progress: float = 3.0
    min_turns_per_cell: float = 0.4
    min_retreat_share: float = 0.3
    min_swings: int = 2
    min_energy_gap: float = 8.0

    def guard(self):
        return self.count("moved") >= self._n / 2 and self.progress() <= self.max_progress

    def check(self, rec):
        recs = list(self.buffer)
        moves = sum(r["moved"] for r in recs)
        if moves < len(recs) / 2:
            return None
        prog = self.progress()
        turns = sum(r["turned"] for r in recs)
        steps = [b["dist"] - a["dist"] for a, b in zip(recs, recs[1:]) if b["moved"] and b["dist"] != a["dist"]]
        retreats = sum(1 for s in steps if s > 0) / moves
        swings = sum(1 for s0, s1 in zip(steps, steps[1:]) if (s0 > 0) != (s1 > 0))
        spent = sum(1.0 + r["energy"] for r in recs[1:])
        c0, c1 = recs[0]["chosen_cost"], recs[-1]["chosen_cost"]
        predicted = (c0 - c1) if c0 is not None and c1 is not None else 0.0
        gap = spent - max(predicted, 0.0)
        meander = (turns / moves >= self.min_turns_per_cell
                   or (retreats >= self.min_retreat_share and swings >= self.min_swings))
        if prog <= self.max_progress and meander and gap >= self.min_energy_gap:
            return {"progress": prog, "turns_per_cell": round(turns / moves, 3), "retreat_share": round(retreats, 3),
                    "swings": swings,
                    "energy_gap": round(gap, 3)}
        return None

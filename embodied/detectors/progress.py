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

    def features(self):
        return {"revisit": _revisit}

    def trigger(self):
        return "revisit", 1

    def check(self, rec):
        need = 2 * (self.min_cycles + 1)
        if self.count("moved") < need or self.progress() > self.max_progress or not self.count("revisit"):
            return None
        pos = [tuple(r["pos"]) for r in self.buffer if r["moved"]]
        for p in range(2, self.max_period + 1):
            n = p * (self.min_cycles + 1)
            if len(pos) < n:
                continue
            tail = pos[-n:]
            if len(set(tail)) >= 2 and all(tail[i] == tail[i - p] for i in range(p, n)):
                revisit = 1 - len(set(pos)) / len(pos)
                return {"period": p, "cycles": n // p, "revisit_ratio": round(revisit, 3), "progress": self.progress()}
        return None


def _revisit(rs) -> bool:
    """The move ends where a move at most three moves back ended (a short cycle is possible)."""
    rec = rs[-1]
    if not rec["moved"]:
        return False
    seen = 0
    for r in reversed(rs[:-1]):
        if r["moved"]:
            seen += 1
            if r["pos"] == rec["pos"]:
                return True
            if seen >= 3:
                return False
    return False


@dataclasses.dataclass
class FutileSearch(Detector):
    """Moving a lot without getting closer: low progress, high meander, energy not matched by progress.

    Fires when over ``window`` ticks the robot moved on at least half of them, made
    at most ``max_progress`` cells of progress, meandered (at least
    ``min_turns_per_cell`` quarter turns per cell moved, or at least
    ``min_retreat_share`` of its moves taking it farther from the goal with at
    least ``min_swings`` switches between approach and retreat), and the
    realized-minus-predicted gap exceeds ``min_energy_gap``: time and energy
    spent against the drop of the chosen plan's own predicted cost-to-go (a
    decisive detour that goes as planned has no gap; chasing targets that come
    up empty has a large one).
    """

    name = "futile_search"
    window: int = 16
    max_progress: float = 3.0
    min_turns_per_cell: float = 0.4
    min_retreat_share: float = 0.3
    min_swings: int = 2
    #: Between the largest gap of a decisive detour (8.2: phobia on the physical robot, whose
    #: starts and turns cost more than the plan's cells) and the smallest futile one (28.8).
    min_energy_gap: float = 12.0

    def features(self):
        return {"swing": _swing, "spent": lambda rs: 1.0 + rs[-1]["energy"]}

    def trigger(self):
        return "moved", self.window / 2

    def check(self, rec):
        moves = self.count("moved")
        if moves < self._n / 2:
            return None
        prog = self.progress()
        if prog > self.max_progress:
            return None
        turns = self.count("turned")
        retreats = self.count("retreat", self._n - 1) / moves
        swings = self.count("swing", self._n - 1)
        meander = (turns / moves >= self.min_turns_per_cell
                   or (retreats >= self.min_retreat_share and swings >= self.min_swings))
        if not meander:
            return None
        c0, c1 = self.first()["chosen_cost"], rec["chosen_cost"]
        predicted = (c0 - c1) if c0 is not None and c1 is not None else 0.0
        gap = self.count("spent", self._n - 1) - max(predicted, 0.0)
        if gap >= self.min_energy_gap:
            return {"progress": prog, "turns_per_cell": round(turns / moves, 3), "retreat_share": round(retreats, 3),
                    "swings": int(swings), "energy_gap": round(gap, 3)}
        return None


def _swing(rs) -> bool:
    """This move changes the distance to the goal the other way from the last move that changed it."""
    rec = rs[-1]
    if len(rs) < 2 or not rec["moved"] or rec["dist"] == rs[-2]["dist"]:
        return False
    step = rec["dist"] - rs[-2]["dist"]
    for i in range(len(rs) - 2, max(0, len(rs) - 34), -1):
        a, b = rs[i - 1], rs[i]
        if b["moved"] and b["dist"] != a["dist"]:
            return (b["dist"] - a["dist"] > 0) != (step > 0)
    return False

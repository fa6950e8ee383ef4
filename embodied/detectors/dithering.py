"""Detectors of indecision between near-equal options: flip-flop, tie-break thrash,
corridor thrashing, policy oscillation, myopic ping-pong."""
from __future__ import annotations

import dataclasses

from .base import OPPOSITE, Detector, longest_run


@dataclasses.dataclass
class FlipFlop(Detector):
    """First step alternates (ABAB) under a near-tie while the robot dwells at the decision point.

    Fires when, over ``window`` ticks, the first-step change rate under a near-tie
    is at least ``min_change_rate``, an ABAB pattern is present, and progress is at
    most ``max_progress`` cells (the paper: at least two of its four signals; we
    require these three).
    """

    name = "flip_flop"
    window: int = 8
    min_change_rate: float = 0.5
    max_progress: float = 1.0

    def guard(self):
        return self.count("flip_tie") >= self.min_change_rate * (self.window - 1) and self.progress() <= self.max_progress

    def check(self, rec):
        f = self.firsts()
        rate = sum(r["flip"] and r["near_tie"] for r in list(self.buffer)[1:]) / (len(f) - 1)
        abab = any(f[i] is not None and f[i] == f[i - 2] and f[i - 1] == f[i - 3] and f[i] != f[i - 1]
                   for i in range(3, len(f)))
        prog = self.progress()
        if rate >= self.min_change_rate and abab and prog <= self.max_progress:
            return {"change_rate": round(rate, 3), "abab": True, "progress": prog}
        return None


@dataclasses.dataclass
class TieBreakThrash(Detector):
    """Consecutive first-step flips while the near-tie predicate holds.

    Fires when at least ``min_flips`` flips under a near-tie fall in ``window``
    ticks and at least ``min_run`` of them are consecutive.
    """

    name = "tie_break_thrash"
    window: int = 16
    min_flips: int = 4
    min_run: int = 2

    def guard(self):
        return self.count("flip_tie") >= self.min_flips

    def check(self, rec):
        flips = [fl and r["near_tie"] for fl, r in zip(self.flips(), self.buffer)]
        n, run = sum(flips), longest_run(flips)
        if n >= self.min_flips and run >= self.min_run:
            return {"flips": n, "longest_run": run, "progress": self.progress()}
        return None


@dataclasses.dataclass
class CorridorThrashing(Detector):
    """Route class (which side of the straight line to the goal) alternates under a near-tie
    with shallow penetration: fewer than ``min_depth`` moves between switches."""

    name = "corridor_thrashing"
    window: int = 12
    min_alternations: int = 3
    min_depth: int = 2

    def guard(self):
        return self.count("route_flip_tie") >= self.min_alternations

    def check(self, rec):
        recs = self.buffer
        alt = sum(r["route_flip"] and r["near_tie"] for r in recs[1:])
        depth, best = 0, 0
        for i, r in enumerate(recs):
            if i and r["route_flip"]:
                depth = 0
            depth += 1 if r["moved"] else 0
            best = max(best, depth)
        if alt >= self.min_alternations and best < self.min_depth:
            return {"alternations": alt, "penetration_depth": best, "progress": self.progress()}
        return None


@dataclasses.dataclass
class PolicyOscillation(Detector):
    """Route-class flips that follow movements of an internal weight, not new geometry.

    Fires when ``window`` ticks hold at least ``min_flips`` route-class flips, at
    least ``min_weight_share`` of them with the risk weight having moved by more
    than ``min_weight_change`` over the last ``lag`` ticks and no new observation.
    """

    name = "policy_oscillation"
    window: int = 30
    min_flips: int = 3
    min_weight_share: float = 0.5
    min_weight_change: float = 0.1
    lag: int = 3

    def guard(self):
        return self.count("route_flip") >= self.min_flips

    def check(self, rec):
        recs = self.buffer
        flips = weighted = 0
        for i, r in enumerate(recs):
            if i and r["route_flip"]:
                flips += 1
                j = max(0, i - self.lag)
                dw = abs(r["risk_weight"] - recs[j]["risk_weight"])
                if dw > self.min_weight_change and not r["new_obs"]:
                    weighted += 1
        if flips >= self.min_flips and weighted >= self.min_weight_share * flips:
            return {"flips": flips, "weight_driven": weighted, "progress": self.progress()}
        return None


@dataclasses.dataclass
class MyopicPingPong(Detector):
    """Direction reversals that coincide with new observations, with little frontier advance.

    A reversal is a move opposite to the previous move. Fires when ``window``
    ticks hold at least ``min_reversals`` reversals, at least ``min_obs_share`` of
    them within ``lag`` ticks after a new observation, progress is at most
    ``max_progress`` cells, and the frontier advances (fogged cells revealed)
    by at most ``max_reveal_rate`` cells per tick.
    """

    name = "myopic_ping_pong"
    window: int = 24
    min_reversals: int = 2
    min_obs_share: float = 0.5
    lag: int = 3
    max_progress: float = 3.0
    max_reveal_rate: float = 0.5

    def guard(self):
        return (self.count("revealed") <= self.max_reveal_rate * self._n
                and self.count("moved") >= 2 * self.min_reversals and self.progress() <= self.max_progress)

    def check(self, rec):
        recs = list(self.buffer)
        moves = [(i, r["dir"]) for i, r in enumerate(recs) if r["moved"]]
        rev = obs = 0
        for (i0, d0), (i1, d1) in zip(moves, moves[1:]):
            if OPPOSITE.get(d0) == d1:
                rev += 1
                if any(recs[j]["new_obs"] for j in range(max(0, i1 - self.lag), i1 + 1)):
                    obs += 1
        prog = self.progress()
        reveal = sum(r["revealed"] for r in recs) / len(recs)
        if (rev >= self.min_reversals and obs >= self.min_obs_share * rev and prog <= self.max_progress
                and reveal <= self.max_reveal_rate):
            return {"reversals": rev, "with_new_obs": obs, "progress": prog, "frontier_advance": round(reveal, 3)}
        return None

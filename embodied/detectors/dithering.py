"""Detectors of indecision between near-equal options: flip-flop, tie-break thrash,
corridor thrashing, policy oscillation, myopic ping-pong.

Every condition is a count of per-record features over the window (see
``WindowCounts``), so a check is O(1) per tick.
"""
from __future__ import annotations

import dataclasses

from .base import Detector, _reversal


def _abab(rs) -> bool:
    if len(rs) < 4:
        return False
    a, b, c, d = rs[-4]["first"], rs[-3]["first"], rs[-2]["first"], rs[-1]["first"]
    return d is not None and d == b and c == a and d != c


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

    def features(self):
        return {"abab": _abab}

    def trigger(self):
        return "flip_tie", self.min_change_rate * (self.window - 1)

    def check(self, rec):
        rate = self.count("flip_tie", self._n - 1) / (self._n - 1)
        prog = self.progress()
        if rate >= self.min_change_rate and prog <= self.max_progress and self.count("abab", self._n - 3):
            return {"change_rate": round(rate, 3), "abab": True, "progress": prog}
        return None


@dataclasses.dataclass
class TieBreakThrash(Detector):
    """Consecutive first-step flips while the near-tie predicate holds.

    Fires when at least ``min_flips`` flips under a near-tie fall in ``window``
    ticks and at least ``min_run`` of them come in a row.
    """

    name = "tie_break_thrash"
    window: int = 16
    min_flips: int = 4
    min_run: int = 2

    def features(self):
        k, state = self.min_run, [0]          # the current run of flips under a near-tie

        def run(rs):
            r = rs[-1]
            state[0] = state[0] + 1 if r["flip"] and r["near_tie"] else 0
            return state[0] >= k
        return {"run": run}

    def trigger(self):
        return "flip_tie", self.min_flips

    def check(self, rec):
        n = self.count("flip_tie")
        if n >= self.min_flips and self.count("run", self._n - self.min_run + 1):
            return {"flips": int(n), "run": self.min_run, "progress": self.progress()}
        return None


@dataclasses.dataclass
class CorridorThrashing(Detector):
    """Route class (which side of the straight line to the goal) alternates under a near-tie
    with shallow penetration: within the window the robot is never ``min_depth``
    moves past its last route switch."""

    name = "corridor_thrashing"
    window: int = 12
    min_alternations: int = 3
    min_depth: int = 2

    def features(self):
        depth, since = self.min_depth, [0]    # moves since the last route switch

        def deep(rs):
            r = rs[-1]
            since[0] = (0 if r["route_flip"] else since[0]) + r["moved"]
            return since[0] >= depth
        return {"deep": deep}

    def trigger(self):
        return "route_flip_tie", self.min_alternations

    def check(self, rec):
        alt = self.count("route_flip_tie", self._n - 1)
        if alt >= self.min_alternations and not self.count("deep"):
            return {"alternations": int(alt), "penetration_below": self.min_depth, "progress": self.progress()}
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

    def features(self):
        lag, change = self.lag, self.min_weight_change

        def weight_flip(rs):
            rec = rs[-1]
            if not rec["route_flip"] or rec["new_obs"]:
                return False
            before = rs[max(0, len(rs) - 1 - lag)]
            return abs(rec["risk_weight"] - before["risk_weight"]) > change
        return {"weight_flip": weight_flip}

    def trigger(self):
        return "route_flip", self.min_flips

    def check(self, rec):
        flips = self.count("route_flip", self._n - 1)
        weighted = self.count("weight_flip", self._n - 1)
        if flips >= self.min_flips and weighted >= self.min_weight_share * flips:
            return {"flips": int(flips), "weight_driven": int(weighted), "progress": self.progress()}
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

    def features(self):
        lag = self.lag

        def reversal_after_obs(rs):
            return _reversal(rs) and any(r["new_obs"] for r in rs[-1 - lag:])
        return {"reversal_after_obs": reversal_after_obs}

    def trigger(self):
        return "reversal", self.min_reversals

    def check(self, rec):
        rev = self.count("reversal")
        if rev < self.min_reversals:
            return None
        obs = self.count("reversal_after_obs")
        prog = self.progress()
        reveal = self.count("revealed") / self._n
        if obs >= self.min_obs_share * rev and prog <= self.max_progress and reveal <= self.max_reveal_rate:
            return {"reversals": int(rev), "with_new_obs": int(obs), "progress": prog,
                    "frontier_advance": round(reveal, 3)}
        return None

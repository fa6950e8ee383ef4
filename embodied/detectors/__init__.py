"""Online detectors, one per behaviour, reading trace records only."""
from __future__ import annotations

from typing import Any

from .base import Detector, WindowCounts
from .beliefs import BeliefIncoherence, MetricMismatch, Phobia
from .dithering import CorridorThrashing, FlipFlop, MyopicPingPong, PolicyOscillation, TieBreakThrash
from .planning import OptimalityCompulsion, PlanChurn
from .progress import FutileSearch, Perseveration
from .stalling import ExplorationParalysis, Hypervigilance, Paralysis

DETECTORS: dict[str, type[Detector]] = {cls.name: cls for cls in (
    FlipFlop, PlanChurn, Perseveration, Paralysis, Hypervigilance, FutileSearch, BeliefIncoherence,
    TieBreakThrash, CorridorThrashing, OptimalityCompulsion, MetricMismatch, PolicyOscillation,
    MyopicPingPong, ExplorationParalysis, Phobia)}
BEHAVIOURS = tuple(DETECTORS)
#: Detectors of indecision; phobic avoidance must trip none of them.
DITHERING = ("flip_flop", "plan_churn", "perseveration", "paralysis", "hypervigilance", "futile_search",
             "tie_break_thrash", "corridor_thrashing", "optimality_compulsion", "myopic_ping_pong")


class DetectorBank:
    """One detector of each behaviour, fed the same records."""

    def __init__(self, overrides: dict[str, dict[str, Any]] | None = None) -> None:
        overrides = overrides or {}
        self.detectors = {name: cls(**overrides.get(name, {})) for name, cls in DETECTORS.items()}
        self.counts = WindowCounts({f"{name}.{k}": fn for name, det in self.detectors.items()
                                    for k, fn in det.features().items()})
        index = self.counts.index
        self._plan = []
        for det in self.detectors.values():
            trig = det.trigger()
            col = None if trig is None else index.get(f"{det.name}.{trig[0]}", index.get(trig[0]))
            self._plan.append((det, col, None if trig is None else trig[1], det.window))

    def update(self, rec: dict[str, Any]) -> None:
        """Feed one record to every detector (skipping those whose trigger cannot hold)."""
        counts = self.counts
        counts.add(rec)
        rows = counts.rows
        total = len(rows) - 1
        last = rows[-1]
        for det, col, need, window in self._plan:
            if col is not None:
                first = rows[-1 - (window if total >= window else total)]
                if last[col] - first[col] < need:
                    det.skip()
                    continue
            det.update(rec, counts)

    def report(self) -> dict[str, dict[str, Any]]:
        return {name: {"fired": det.fired, "events": det.events} for name, det in self.detectors.items()}


__all__ = ["DETECTORS", "BEHAVIOURS", "DITHERING", "DetectorBank", "Detector"]

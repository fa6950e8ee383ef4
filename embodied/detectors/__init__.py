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

    def update(self, rec: dict[str, Any]) -> None:
        """Feed one record to every detector."""
        counts = self.counts
        counts.add(rec)
        for det in self.detectors.values():
            det.update(rec, counts)

    def report(self) -> dict[str, dict[str, Any]]:
        return {name: {"fired": det.fired, "events": det.events} for name, det in self.detectors.items()}


__all__ = ["DETECTORS", "BEHAVIOURS", "DITHERING", "DetectorBank", "Detector"]

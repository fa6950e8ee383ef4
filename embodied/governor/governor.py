"""The governor: a named list of levers applied in a fixed order every tick.

``GovernorConfig`` names which levers are on and their parameters;
``Governor.default()`` is the hand-written governor that the taxonomy table
calls "governed": every lever of the taxonomy at its default parameters.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Any

from .base import Context, Lever
from .calibration import (Extinction, FrontierTieBreak, InformationGainBonus, LureCalibration,
                          ProgressQuota, RegionIdentification, VisitPenalty)
from .commitment import (CanonicalTieBreak, Commitment, HeadingChangeCost, ImprovementBudget, ReversalCost,
                         TabuUndo)
from .fusion import Fusion, VetoZones
from .idle import AntiIdleTax, MarginToStayIdle, MinimumStep, PauseBudget
from .smoothing import CostEma, HysteresisBand, ObservationMemory, WeightEma

#: Allowed ranges of parameters whose meaning bounds them (others: [0, 1e9]).
RANGES: dict[str, tuple[float, float]] = {
    "alpha": (1e-6, 1.0), "shrink": (0.0, 1.0), "margin_rel": (0.0, 1.0), "eta": (0.0, 1.0),
    "beta": (1.0, 1e3), "commit_steps": (0, 1000), "window": (1, 10_000), "lookahead": (1, 1000),
}

#: Every lever by name, in the order the governor applies them.
LEVERS: dict[str, type[Lever]] = {cls.name: cls for cls in (
    # Planner settings first, so every plan of the tick (the memory-free one too) uses them.
    CanonicalTieBreak, HeadingChangeCost,
    CostEma, WeightEma, HysteresisBand, ObservationMemory, RegionIdentification, LureCalibration,
    InformationGainBonus, Extinction, ProgressQuota,
    ReversalCost, TabuUndo, VisitPenalty, FrontierTieBreak, Fusion, VetoZones,
    Commitment, ImprovementBudget,
    MarginToStayIdle, PauseBudget, MinimumStep, AntiIdleTax)}


class Governor:
    """Composes levers; the agent calls its hooks, and it logs every decision with its reason."""

    def __init__(self, levers: list[Lever]) -> None:
        order = list(LEVERS)
        self.levers = sorted(levers, key=lambda lv: order.index(lv.name) if lv.name in order else len(order))
        # Per hook, only the levers that implement it (the others are no-ops).
        self._hooks = {hook: [getattr(lv, hook) for lv in self.levers
                              if getattr(type(lv), hook) is not getattr(Lever, hook)]
                       for hook in ("beliefs", "shape", "select", "gate", "after")}

    @classmethod
    def default(cls) -> "Governor":
        return cls([lever() for lever in LEVERS.values()])

    @classmethod
    def from_config(cls, config: dict[str, dict[str, Any]]) -> "Governor":
        """Build from ``{lever_name: {param: value}}``; unknown names or params raise ValueError."""
        if not isinstance(config, dict):
            raise ValueError(f"governor: expected an object of levers, got {type(config).__name__}")
        levers = []
        for name, params in config.items():
            if name not in LEVERS:
                raise ValueError(f"governor.{name}: unknown lever (expected one of {', '.join(LEVERS)})")
            if not isinstance(params, dict):
                raise ValueError(f"governor.{name}: expected an object of parameters, got {params!r}")
            fields = {f.name: f for f in dataclasses.fields(LEVERS[name]) if not f.name.startswith("_")}
            for key, value in params.items():
                if key not in fields:
                    raise ValueError(f"governor.{name}.{key}: unknown parameter")
                default = fields[key].default
                if isinstance(default, str):
                    if not isinstance(value, str):
                        raise ValueError(f"governor.{name}.{key}: expected a string, got {value!r}")
                    continue
                number = not isinstance(value, bool) and isinstance(value, (int, float)) and math.isfinite(value)
                lo, hi = RANGES.get(key, (0.0, 1e9))
                if isinstance(default, int) and not (number and float(value).is_integer() and lo <= value <= min(hi, 1e6)):
                    raise ValueError(f"governor.{name}.{key}: expected an integer in [{lo:g}, {min(hi, 1e6):g}], got {value!r}")
                if not number or not lo <= value <= hi:
                    raise ValueError(f"governor.{name}.{key}: expected a number in [{lo:g}, {hi:g}], got {value!r}")
                if isinstance(default, int):
                    params = {**params, key: int(value)}
            lever = LEVERS[name](**params)
            if name == "hysteresis_band" and lever.theta_minus > lever.theta_plus:
                raise ValueError(f"governor.hysteresis_band: theta_minus {lever.theta_minus} exceeds theta_plus {lever.theta_plus}")
            levers.append(lever)
        return cls(levers)

    def config(self) -> dict[str, dict[str, Any]]:
        return {lv.name: {k: v for k, v in lv.params().items() if not k.startswith("_")} for lv in self.levers}

    def reset(self) -> None:
        for lv in self.levers:
            lv.reset()

    def beliefs(self, agent, ctx: Context) -> None:
        for hook in self._hooks["beliefs"]:
            hook(agent, ctx)

    def shape(self, ctx: Context) -> None:
        for hook in self._hooks["shape"]:
            hook(ctx)

    def select(self, ctx: Context) -> None:
        for hook in self._hooks["select"]:
            hook(ctx)

    def gate(self, ctx: Context) -> None:
        for hook in self._hooks["gate"]:
            hook(ctx)

    def after(self, agent, ctx: Context) -> None:
        for hook in self._hooks["after"]:
            hook(agent, ctx)

"""ArenaSpec: the world as plain data (cell kinds, truth layers, belief priors, scripts).

An arena is a grid of cells, 10x10 by default, each of one kind. Truth layers say
what the world really is (friction, energy factor, risk); belief layers are the
agent's priors that may differ from truth on purpose (aversive memory, fear, a
believed risk); fog marks cells the agent cannot see until it comes near;
perturbations are scripts (per-tick cost jitter, threat cues, weight drift).
"""
from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from ..geometry import NAMES


class ArenaError(ValueError):
    """A malformed arena; the message is one line naming the field and value."""


#: Cell kinds and the ASCII character of each (see README, "Arena format").
KINDS: dict[str, int] = {
    "free": 0, "rock": 1, "social": 2, "food": 3, "poison": 4,
    "ice": 5, "mirage": 6, "risky": 7,
}
KIND_NAMES = {v: k for k, v in KINDS.items()}
#: Kinds the robot cannot enter.
BLOCKING = (KINDS["rock"], KINDS["social"])

#: Default truth values per kind: friction [-], energy factor [-], risk [-].
TRUTH_DEFAULTS: dict[str, dict[int, float]] = {
    "friction": {KINDS["ice"]: 0.05},
    "energy": {KINDS["ice"]: 1.6},
    "risk": {KINDS["risky"]: 0.3},
}
TRUTH_BASE = {"friction": 1.0, "energy": 1.0, "risk": 0.0}
TRUTH_LAYERS = tuple(TRUTH_BASE)
#: Agent belief priors an arena may carry (all default to "no prior").
BELIEF_LAYERS = ("memory", "fear", "belief_risk", "belief_energy")

PERTURBATION_TYPES = {
    # Per-tick relative noise on the believed cost of chosen cells.
    "jitter": {"cells": list, "amplitude": float},
    # Raises the agent's risk weight when it comes within `radius` of `cell`
    # (or at `tick`, repeating `every` ticks if given); the spike decays in the
    # agent (state-coupled weight).
    "threat_cue": {"magnitude": float},
    # Adds `rate` per tick to the agent's risk weight (accumulating; the
    # weight never goes below zero).
    "weight_drift": {"weight": str, "rate": float},
}


@dataclasses.dataclass
class ArenaSpec:
    """A grid arena.

    Attributes:
        name: label used in errors and reports.
        kinds: (H, W) int array of kind codes (see ``KINDS``).
        start: start cell (row, col).
        goals: goal / food cells (row, col); the episode ends on reaching any.
        start_heading: initial heading index (0 = north, clockwise in 45 deg).
        truth: truth layers, each (H, W) float: friction, energy, risk.
        belief: agent belief priors, each (H, W) float (memory, fear, ...).
        fog: (H, W) bool, True where the cell starts hidden.
        perturbations: scripts, each a dict with a ``type`` (see README).
        cell_size: edge of one cell [m].
    """

    name: str
    kinds: np.ndarray
    start: tuple[int, int]
    goals: list[tuple[int, int]]
    start_heading: int = 0
    truth: dict[str, np.ndarray] = dataclasses.field(default_factory=dict)
    belief: dict[str, np.ndarray] = dataclasses.field(default_factory=dict)
    fog: np.ndarray | None = None
    perturbations: list[dict[str, Any]] = dataclasses.field(default_factory=list)
    cell_size: float = 0.5

    def __post_init__(self) -> None:
        self.kinds = np.asarray(self.kinds, dtype=np.int64)
        shape = self.kinds.shape if self.kinds.ndim == 2 else (0, 0)
        _check_cell(self.name, "start", self.start, shape)
        if not isinstance(self.goals, (list, tuple)):
            _fail(self.name, f"goals: expected a list of [row, col], got {self.goals!r}")
        for g in self.goals:
            _check_cell(self.name, "goals", g, shape)
        self.start = tuple(int(v) for v in self.start)
        self.goals = [tuple(int(v) for v in g) for g in self.goals]
        for key in TRUTH_LAYERS:
            if key not in self.truth:
                self.truth[key] = default_truth_layer(self.kinds, key)
        if self.fog is None:
            self.fog = np.zeros(self.kinds.shape, dtype=bool)
        validate(self)

    @property
    def shape(self) -> tuple[int, int]:
        return tuple(self.kinds.shape)

    def passable(self) -> np.ndarray:
        """(H, W) bool: cells the robot may enter."""
        return (self.kinds != BLOCKING[0]) & (self.kinds != BLOCKING[1])

    def in_bounds(self, cell: tuple[int, int]) -> bool:
        return 0 <= cell[0] < self.shape[0] and 0 <= cell[1] < self.shape[1]

    def cells_of(self, kind: str) -> list[tuple[int, int]]:
        return [tuple(int(v) for v in rc) for rc in np.argwhere(self.kinds == KINDS[kind])]

    def copy(self, **changes: Any) -> "ArenaSpec":
        fields = dict(
            name=self.name, kinds=self.kinds.copy(), start=self.start, goals=list(self.goals),
            start_heading=self.start_heading,
            truth={k: v.copy() for k, v in self.truth.items()},
            belief={k: v.copy() for k, v in self.belief.items()},
            fog=self.fog.copy(), perturbations=[dict(p) for p in self.perturbations],
            cell_size=self.cell_size)
        fields.update(changes)
        return ArenaSpec(**fields)


def default_truth_layer(kinds: np.ndarray, key: str) -> np.ndarray:
    layer = np.full(kinds.shape, TRUTH_BASE[key], dtype=float)
    for kind, value in TRUTH_DEFAULTS.get(key, {}).items():
        layer[kinds == kind] = value
    return layer


def _fail(spec_name: str, msg: str) -> None:
    raise ArenaError(f"arena {spec_name!r}: {msg}")


def _check_cell(name: str, field: str, cell: Any, shape: tuple[int, int]) -> None:
    if (not isinstance(cell, (tuple, list)) or len(cell) != 2
            or not all(isinstance(v, (int, np.integer)) and not isinstance(v, bool) for v in cell)):
        _fail(name, f"{field}: expected [row, col] integers, got {cell!r}")
    if not (0 <= cell[0] < shape[0] and 0 <= cell[1] < shape[1]):
        _fail(name, f"{field}: cell {list(cell)} is outside the {shape[0]}x{shape[1]} grid")


def validate(spec: ArenaSpec) -> None:
    """Raise ArenaError naming the first bad field; return None if the arena is sound."""
    name = spec.name
    if spec.kinds.ndim != 2 or min(spec.kinds.shape) < 1:
        _fail(name, f"kinds: expected a non-empty 2-D grid, got shape {spec.kinds.shape}")
    shape = spec.shape
    if shape[0] * shape[1] > 250_000:
        _fail(name, f"size: {shape[0]}x{shape[1]} has more than the 250000 cells allowed")
    bad = (spec.kinds < 0) | (spec.kinds > max(KIND_NAMES))
    if bad.any():
        r, c = (int(v) for v in np.argwhere(bad)[0])
        _fail(name, f"kinds: row {r}, column {c}: unknown kind code {int(spec.kinds[r, c])}")
    _check_cell(name, "start", spec.start, shape)
    if not spec.passable()[spec.start]:
        _fail(name, f"start: cell {list(spec.start)} is a {KIND_NAMES[int(spec.kinds[spec.start])]}")
    if not spec.goals:
        _fail(name, "goals: no goal or food cell (F)")
    for g in spec.goals:
        _check_cell(name, "goals", g, shape)
        if not spec.passable()[g]:
            _fail(name, f"goals: cell {list(g)} is a {KIND_NAMES[int(spec.kinds[g])]}")
    if not isinstance(spec.start_heading, (int, np.integer)) or not 0 <= spec.start_heading < 8:
        _fail(name, f"start_heading: expected one of {', '.join(NAMES)}, got {spec.start_heading!r}")
    if (isinstance(spec.cell_size, bool) or not isinstance(spec.cell_size, (int, float))
            or not math.isfinite(spec.cell_size) or not 1e-3 <= spec.cell_size <= 1e3):
        _fail(name, f"cell_size: expected a number of metres in [0.001, 1000], got {spec.cell_size!r}")
    for group, layers, allowed in (("truth", spec.truth, TRUTH_LAYERS),
                                   ("belief", spec.belief, BELIEF_LAYERS)):
        for key, layer in layers.items():
            if key not in allowed:
                _fail(name, f"{group}.{key}: unknown layer (expected one of {', '.join(allowed)})")
            arr = np.asarray(layer)
            if arr.shape != shape:
                _fail(name, f"{group}.{key}: shape {arr.shape} does not match the grid {shape}")
            if not np.issubdtype(arr.dtype, np.number) or arr.dtype == bool:
                _fail(name, f"{group}.{key}: expected numbers, got {arr.dtype}")
            finite = np.isfinite(arr)
            if not finite.all():
                r, c = (int(v) for v in np.argwhere(~finite)[0])
                _fail(name, f"{group}.{key}: row {r}, column {c}: value {float(arr[r, c])!r} is not finite")
            if (arr < 0).any():
                r, c = (int(v) for v in np.argwhere(arr < 0)[0])
                _fail(name, f"{group}.{key}: row {r}, column {c}: value {float(arr[r, c])!r} is negative")
            if (arr > 1e6).any():
                r, c = (int(v) for v in np.argwhere(arr > 1e6)[0])
                _fail(name, f"{group}.{key}: row {r}, column {c}: value {float(arr[r, c])!r} exceeds 1e6")
    if spec.fog.shape != shape or spec.fog.dtype != bool:
        _fail(name, f"fog: expected a {shape} boolean grid, got {spec.fog.shape} {spec.fog.dtype}")
    for i, p in enumerate(spec.perturbations):
        _validate_perturbation(name, i, p, shape)


def _number(name: str, field: str, value: Any, lo: float = 0.0, hi: float = 1e6) -> None:
    if (isinstance(value, bool) or not isinstance(value, (int, float))
            or not math.isfinite(value) or not lo <= value <= hi):
        _fail(name, f"{field}: expected a number in [{lo:g}, {hi:g}], got {value!r}")


def _validate_perturbation(name: str, i: int, p: Any, shape: tuple[int, int]) -> None:
    where = f"perturbations[{i}]"
    if not isinstance(p, dict) or p.get("type") not in PERTURBATION_TYPES:
        kind = p.get("type") if isinstance(p, dict) else p
        _fail(name, f"{where}.type: expected one of {', '.join(PERTURBATION_TYPES)}, got {kind!r}")
    kind = p["type"]
    if kind == "jitter":
        cells = p.get("cells")
        if not isinstance(cells, list) or not cells:
            _fail(name, f"{where}.cells: expected a non-empty list of [row, col], got {cells!r}")
        for cell in cells:
            _check_cell(name, f"{where}.cells", cell, shape)
        _number(name, f"{where}.amplitude", p.get("amplitude"), 0.0, 0.9)
    elif kind == "threat_cue":
        _number(name, f"{where}.magnitude", p.get("magnitude"), 0.0, 1e3)
        if "cell" in p and "tick" in p:
            _fail(name, f"{where}: a threat_cue has either a 'cell' or a 'tick', not both")
        if "cell" in p:
            _check_cell(name, f"{where}.cell", p["cell"], shape)
            _number(name, f"{where}.radius", p.get("radius", 1), 0, 100)
        elif "tick" in p:
            _number(name, f"{where}.tick", p["tick"], 0, 1e6)
            if "every" in p:
                _number(name, f"{where}.every", p["every"], 1, 1e6)
        else:
            _fail(name, f"{where}: a threat_cue needs a 'cell' (with 'radius') or a 'tick'")
    elif kind == "weight_drift":
        if p.get("weight") != "risk":
            _fail(name, f"{where}.weight: only 'risk' can drift, got {p.get('weight')!r}")
        _number(name, f"{where}.rate", p.get("rate"), -10.0, 10.0)

"""What the robot believes about its world, and the cost map it plans on.

Beliefs differ from truth on purpose: fog hides cells until they come within the
sensing radius, ice may be unmodelled, an aversive memory or a fear field may be
carried over, per-tick jitter blurs chosen cells, and the risk weight moves with
threat cues. ``cost_map`` turns the beliefs into the per-cell cost the planner
uses: one unit of time, plus energy, risk, memory and uncertainty terms.
"""
from __future__ import annotations

import functools

import numpy as np

from ..arena import KINDS, ArenaSpec
from .config import AgentConfig

Cell = tuple[int, int]
TIME_COST = 1.0  # cost of one tick [cost units]; energy is in units of one nominal move


@functools.lru_cache(maxsize=1024)
def _beyond(shape: tuple[int, int], pos: Cell, radius: int) -> np.ndarray:
    """(H, W) bool: cells farther than ``radius`` (Chebyshev) from ``pos``."""
    rows, cols = np.indices(shape)
    far = np.maximum(abs(rows - pos[0]), abs(cols - pos[1])) > radius
    far.flags.writeable = False
    return far


class Beliefs:
    """Belief layers of one agent for one episode."""

    def __init__(self, spec: ArenaSpec, cfg: AgentConfig) -> None:
        self.spec, self.cfg = spec, cfg
        shape = spec.shape
        self.radius = cfg.sensing_radius or 1
        self.known = ~spec.fog.copy()
        self.blocked = ~spec.passable() & self.known
        self.ice = spec.kinds == KINDS["ice"]
        self.ice_cells = {tuple(int(v) for v in rc) for rc in np.argwhere(self.ice)}
        self.mirage_cells = {tuple(int(v) for v in rc) for rc in np.argwhere(spec.kinds == KINDS["mirage"])}
        self.energy = np.ones(shape)
        self.risk = np.zeros(shape)
        self._prior_risk = spec.belief.get("belief_risk")
        self.memory = spec.belief.get("memory", np.zeros(shape)).astype(float).copy()
        self._memory_left = bool(self.memory.any())
        self.fear = spec.belief.get("fear")
        self._static: dict[tuple, np.ndarray] = {}
        self._flat: dict[int, tuple[np.ndarray, list[float]]] = {}
        self.noise = np.ones(shape)
        self.agent_jitter = any(p["type"] == "jitter" for p in spec.perturbations)
        self.recency = np.zeros(shape)
        self.last_seen = [[-10] * shape[1] for _ in range(shape[0])]
        self.energy_scale = {"ice": 1.0, "ice_turn": 1.0}   # online identification (governor)
        self.mirage_scale = 1.0                    # online calibration of the lure (governor)
        self.uncertainty_scale = 1.0               # online calibration of fog cost (governor)
        self.uncertainty_credit = 0.0              # information-gain bonus (governor)
        self.mirage_visited: set[Cell] = set()
        self.risk_extra = 0.0                      # state-coupled weight above the base
        self.hunger = 0.0
        self._unknown = int((~self.known).sum())
        self._set_known(self.known)

    def _set_known(self, mask: np.ndarray) -> None:
        spec = self.spec
        prior = spec.belief.get("belief_energy")
        self.energy[mask] = (spec.truth["energy"] if prior is None else prior)[mask]
        if self.cfg.unmodelled_terrain:
            self.energy[mask & self.ice] = 1.0
        src = self._prior_risk if self._prior_risk is not None else spec.truth["risk"]
        self.risk[mask] = src[mask]
        self.blocked |= mask & ~spec.passable()
        self.touch()

    def observe(self, pos: Cell, tick: int) -> tuple[list[Cell], int]:
        """Look around: reveal fogged cells within the sensing radius.

        Returns the newly revealed cells and the number of cells that entered
        the sensing window this tick (new observations, revealed or not).
        """
        r = self.radius
        h, w = self.spec.shape
        rows = slice(max(0, pos[0] - r), min(h, pos[0] + r + 1))
        cols = slice(max(0, pos[1] - r), min(w, pos[1] + r + 1))
        revealed: list[Cell] = []
        if self._unknown:
            hidden = ~self.known[rows, cols]
            if hidden.any():
                mask = np.zeros(self.known.shape, dtype=bool)
                mask[rows, cols] = hidden
                self.known |= mask
                self._set_known(mask)
                revealed = [tuple(int(v) for v in rc) for rc in np.argwhere(mask)]
                self._unknown -= len(revealed)
        entered = 0
        before = tick - 1
        for row in self.last_seen[rows]:
            for c in range(cols.start, cols.stop):
                if row[c] < before:
                    entered += 1
                row[c] = tick
        return revealed, entered

    def unknown_count(self) -> int:
        return self._unknown

    def risk_weight(self) -> float:
        return max(0.0, self.cfg.risk_weight + self.risk_extra)

    def cost_map(self, pos: Cell, risk_weight: float | None = None,
                 memory_weight: float | None = None, soft: bool = True,
                 horizon: int | None = None) -> np.ndarray:
        """Per-cell planning cost [cost units per cell entered].

        Args:
            pos: robot cell (for the planning horizon).
            risk_weight: override of the current risk weight.
            memory_weight: override of the memory weight (0: the memory-free view).
            soft: include jitter and recency terms.
            horizon: forget soft costs beyond this Chebyshev radius (None: keep all).
        """
        cfg = self.cfg
        rw = self.risk_weight() if risk_weight is None else risk_weight
        mw = cfg.memory_weight if memory_weight is None else memory_weight
        pen = 0.0
        if cfg.uncertainty_penalty:
            pen = max(0.0, cfg.uncertainty_penalty * self.uncertainty_scale - self.uncertainty_credit)
        key = (rw, mw, pen, self.energy_scale["ice"], horizon, pos if horizon is not None else None)
        cost = self._static.get(key)
        if cost is None:
            cost = self._static_cost(pos, rw, mw, pen, horizon)
            if len(self._static) > 8:
                self._static.clear()
            self._static[key] = cost
        # Jitter factors lie in [0.1, 1.9] (amplitude at most 0.9) and recency is
        # non-negative, so blocked cells stay infinite and no cost turns negative.
        if soft and self.agent_jitter:
            cost = cost * self.noise
            return cost + self.recency if cfg.recency_penalty else cost
        if soft and cfg.recency_penalty:
            return cost + self.recency
        return cost

    def _static_cost(self, pos: Cell, rw: float, mw: float, pen: float, horizon: int | None) -> np.ndarray:
        energy = self.energy
        if self.energy_scale["ice"] != 1.0:
            energy = np.where(self.ice & self.known, energy * self.energy_scale["ice"], energy)
        risk = self.risk
        if horizon is not None:
            far = _beyond(self.known.shape, pos, horizon)
            energy = np.where(far, 1.0, energy)
            risk = np.where(far, 0.0, risk)
        cost = TIME_COST + energy + rw * risk
        if mw and self.has_memory():
            cost = cost + mw * self.memory
        if pen:
            cost = cost + pen * ~self.known
        cost = np.where(self.blocked, np.inf, cost)
        cost.flags.writeable = False
        return cost

    def flat(self, cost: np.ndarray) -> list[float]:
        """``cost.ravel().tolist()``, kept for the cached (read-only) cost maps."""
        if cost.flags.writeable:
            return cost.ravel().tolist()
        hit = self._flat.get(id(cost))
        if hit is None or hit[0] is not cost:
            hit = self._flat[id(cost)] = (cost, cost.ravel().tolist())
            if len(self._flat) > 16:
                self._flat.clear()
                self._flat[id(cost)] = hit
        return hit[1]

    def touch(self) -> None:
        """Call after changing a belief layer in place: the cached cost maps are dropped."""
        self._static.clear()
        self._flat.clear()

    def set_memory(self, cell: Cell, value: float) -> None:
        self.memory[cell] = value
        self._memory_left = self._memory_left or value > 0
        self.touch()

    def has_memory(self) -> bool:
        """Is any aversive memory left? (Memory only shrinks, except where a trail is laid.)"""
        if self._memory_left:
            self._memory_left = bool(self.memory.any())
        return self._memory_left

    def lay_memory(self, cell: Cell, value: float) -> None:
        self.set_memory(cell, max(float(self.memory[cell]), value))

    def mirage_lures(self) -> list[tuple[Cell, float]]:
        """Unvisited mirage cells and the value the agent expects to find there."""
        value = self.cfg.mirage_value * self.mirage_scale
        if value <= 0:
            return []
        known = self.known
        return [(c, value) for c in sorted(self.mirage_cells) if known[c] and c not in self.mirage_visited]

"""The grid executor: kinematic, fast, one action per tick on the truth map.

The robot is a differential drive on a grid. Each tick it either turns in place
(at most 90 degrees) or moves one cell along its heading; a move into a rock or a
social cell is a bump (no motion, the start-up energy is spent). Energy follows
``EnergyModel`` with the truth energy factor of the cell entered, so ice costs
more than a planner that does not know it predicts.
"""
from __future__ import annotations

import dataclasses

from ..arena import ArenaSpec
from ..energy import EnergyModel
from ..geometry import DELTAS, corner_cells, rotate_toward, step_length, turn_amount

Cell = tuple[int, int]


@dataclasses.dataclass(slots=True)
class StepResult:
    """What one tick did."""

    pos: Cell
    heading: int
    moved: bool
    turned: float          # quarter turns made this tick
    energy: float          # [nominal-move units]
    bumped: bool
    risk: float            # true risk of the cell entered (0 if no move)
    physics: dict | None = None   # physical measurements of the tick (MuJoCo executor)


class GridExecutor:
    """Kinematic executor on an arena's truth layers."""

    def __init__(self, spec: ArenaSpec, energy: EnergyModel | None = None) -> None:
        self.spec = spec
        self.energy_model = energy or EnergyModel()
        self.passable = spec.passable()
        # Plain lists for the per-tick lookups (faster than numpy scalar indexing).
        self._passable = self.passable.tolist()
        self._energy = spec.truth["energy"].tolist()
        self._risk = spec.truth["risk"].tolist()
        self.reset()

    def reset(self) -> None:
        self.pos: Cell = self.spec.start
        self.heading: int = self.spec.start_heading
        self.moving = False

    def apply(self, direction: int | None, continues: bool = False) -> StepResult:
        """Execute one tick: idle (None), turn toward ``direction``, or move along it.
        ``continues`` (the plan goes straight on after this move) matters only to physics."""
        em = self.energy_model
        if direction is None:
            self.moving = False
            return StepResult(self.pos, self.heading, False, 0.0, em.idle, False, 0.0)
        if direction != self.heading:
            new = rotate_toward(self.heading, direction)
            quarter = turn_amount(self.heading, new) / 2
            self.heading, self.moving = new, False
            return StepResult(self.pos, self.heading, False, quarter, em.turn_energy(quarter), False, 0.0)
        dr, dc = DELTAS[direction]
        target = (self.pos[0] + dr, self.pos[1] + dc)
        h, w = self.spec.shape
        inside = 0 <= target[0] < h and 0 <= target[1] < w
        ok = self._passable
        corners = corner_cells(self.pos, direction) if inside and direction % 2 else None
        squeezed = corners is not None and not (ok[corners[0][0]][corners[0][1]] and ok[corners[1][0]][corners[1][1]])
        if not inside or not ok[target[0]][target[1]] or squeezed:
            self.moving = False
            return StepResult(self.pos, self.heading, False, 0.0, em.start, True, 0.0)
        r, c = target
        energy = em.move_energy(self._energy[r][c], step_length(direction), not self.moving)
        self.pos, self.moving = target, True
        return StepResult(self.pos, self.heading, True, 0.0, energy, False, self._risk[r][c])

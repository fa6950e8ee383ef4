"""The grid energy model and the episode's true cost.

Energy is in units of one nominal move (one cell of 0.5 m on a normal tile):

* a move costs ``move * energy_factor(cell) * length`` (length 1 or sqrt 2),
  plus ``start`` when the robot was not moving on the tick before, plus ``stop``
  when it comes to rest at the cell (its plan does not go straight on; the grid
  model has ``stop = 0``, the physical robot's calibrated model does not);
* turning in place costs ``turn`` per 90 degrees;
* an idle tick costs ``idle`` (standby electronics).

The true cost of an episode is ``J = ticks + energy + risk_weight * risk``:
one unit per tick of time, one per nominal move of energy, and the true risk of
every cell entered weighted as the default agent weighs it. Regret is
``(J - J_oracle) / J_oracle``.
"""
from __future__ import annotations

import dataclasses


@dataclasses.dataclass(frozen=True)
class EnergyModel:
    """Grid energy parameters [nominal-move units]."""

    move: float = 1.0
    start: float = 0.3
    stop: float = 0.0
    turn: float = 0.3
    idle: float = 0.05

    def move_energy(self, factor: float, length: float, from_rest: bool, to_rest: bool = False) -> float:
        return self.move * factor * length + (self.start if from_rest else 0.0) + (self.stop if to_rest else 0.0)

    def turn_energy(self, quarter_turns: float) -> float:
        return self.turn * quarter_turns


#: Weight of true risk in the episode's true cost (the default agent's risk weight).
TRUE_RISK_WEIGHT = 4.0


def true_cost(ticks: float, energy: float, risk: float) -> float:
    """The episode's true cost J [cost units]."""
    return ticks + energy + TRUE_RISK_WEIGHT * risk

"""The predicted-energy model of the physical robot, calibrated on nominal friction.

The planner predicts energy with the grid's ``EnergyModel`` (move, start, stop,
turn, idle). For the MuJoCo robot its terms are measured, not guessed: the robot
drives a fixed sequence of actions on an all-normal arena (friction 1.0) and
the joules of each action class give the terms,

* ``unit``  = a move passing straight through a cell (pass speed in and out) [J];
* ``start`` = (move from rest, passing on) - unit, in units;
* ``stop``  = (move passing in, ending at rest) - unit, in units;
* ``turn``  = a 90 degree turn in place from rest, in units (per quarter turn);
* ``idle``  = an idle tick, in units.

Energies in the trace and in ``J`` are in these units (one nominal cell move is
1.0), so the physical and the grid tables read alike. On nominal tiles the
prediction matches the realized energy within a few percent; on ice it does not,
which is the point (metric mismatch). The calibration takes about 15 simulated
seconds and is cached per settings.
"""
from __future__ import annotations

import dataclasses
import functools
from statistics import mean

import numpy as np

from ...arena import KINDS, ArenaSpec
from ...energy import EnergyModel
from .executor import MujocoExecutor, PhysicsSettings

EAST, SOUTH = 2, 4


@dataclasses.dataclass(frozen=True)
class Calibration:
    """The calibrated energy model and what it was measured from."""

    energy: EnergyModel
    joules_per_unit: float
    measured: dict[str, float]      # joules per action class

    def as_dict(self) -> dict:
        return {"joules_per_unit": round(self.joules_per_unit, 5),
                "model": {k: round(v, 5) for k, v in dataclasses.asdict(self.energy).items()},
                "measured_joules": {k: round(v, 5) for k, v in self.measured.items()}}


def calibration_arena() -> ArenaSpec:
    kinds = np.full((4, 10), KINDS["free"])
    return ArenaSpec("calibration", kinds, (1, 0), [(3, 9)], start_heading=EAST)


@functools.lru_cache(maxsize=8)
def calibrate(settings: PhysicsSettings = PhysicsSettings()) -> Calibration:
    """Measure the energy of each action class on nominal friction (deterministic)."""
    ex = MujocoExecutor(calibration_arena(), EnergyModel(), settings, seed=0)
    j = {}
    def run(direction, continues=False):
        return ex.apply(direction, continues).physics["joules"]
    seq = [run(EAST, True) for _ in range(5)] + [run(EAST, False)]
    j["start"], j["pass"], j["stop"] = seq[0], mean(seq[1:5]), seq[5]
    j["idle"] = mean(run(None) for _ in range(2))
    j["turn"] = run(SOUTH)
    j["rest_to_rest"] = mean([run(SOUTH), run(SOUTH)])
    unit = j["pass"]
    model = EnergyModel(move=1.0, start=(j["start"] - unit) / unit, stop=(j["stop"] - unit) / unit,
                        turn=j["turn"] / unit, idle=j["idle"] / unit)
    return Calibration(model, unit, j)

"""The predicted-energy model of the physical robot, calibrated on nominal friction.

The planner predicts energy with the grid's ``EnergyModel`` (move, start, stop,
turn, idle). For the MuJoCo robot its terms are measured, not guessed: the robot
plays a fixed route on an all-normal arena (friction 1.0): a loop of straight
runs with left turns, then a staircase of single moves with alternating left and
right turns, as the taxonomy's arenas make it play. Each action's joules are one
row of a least-squares fit:

* a move passing straight through a cell costs ``move``;
* a move from rest adds ``start``, a move that ends at rest adds ``stop``;
* a 90 degree turn in place costs ``turn``; an idle tick ``idle``.

Energies in the trace and in ``J`` are in units of the fitted ``move`` (one
nominal cell passed through is 1.0), so the physical and the grid tables read
alike. On nominal tiles the prediction matches the realized energy within a few
percent over an episode; on ice it does not, which is the point (metric
mismatch). The calibration takes about 70 simulated seconds (about a second of
wall time) and is cached per settings.
"""
from __future__ import annotations

import dataclasses
import functools
from statistics import mean

import numpy as np

from ...arena import KINDS, ArenaSpec
from ...energy import EnergyModel
from .executor import MujocoExecutor, PhysicsSettings

NORTH, EAST, SOUTH, WEST = 0, 2, 4, 6
#: Columns of the fit: move, start, stop, turn, idle.
_MOVE = {(False, False): (1, 0, 0), (True, False): (1, 1, 0), (False, True): (1, 0, 1), (True, True): (1, 1, 1)}


@dataclasses.dataclass(frozen=True)
class Calibration:
    """The calibrated energy model and what it was measured from."""

    energy: EnergyModel
    joules_per_unit: float
    measured: dict[str, float]      # mean joules per action class
    residual: float                 # relative RMS error of the fit over all actions

    def as_dict(self) -> dict:
        return {"joules_per_unit": round(self.joules_per_unit, 5),
                "model": {k: round(v, 5) for k, v in dataclasses.asdict(self.energy).items()},
                "measured_joules": {k: round(v, 5) for k, v in self.measured.items()},
                "fit_residual": round(self.residual, 4)}


def calibration_arena() -> ArenaSpec:
    kinds = np.full((9, 9), KINDS["free"])
    return ArenaSpec("calibration", kinds, (7, 1), [(0, 8)], start_heading=EAST)


def _route() -> list[tuple[int | None, str]]:
    """(direction, class) of every action: a loop of runs with left turns, then a staircase."""
    route: list[tuple[int | None, str]] = []
    for d in (EAST, NORTH, WEST, SOUTH):
        if route:
            route.append((d, "turn"))
        route += [(d, "rest_pass"), (d, "pass_pass"), (d, "pass_pass"), (d, "pass_pass"), (d, "pass_rest")]
    route += [(None, "idle"), (None, "idle"), (EAST, "turn")]
    for d in (EAST, NORTH, EAST, NORTH, EAST, NORTH):
        if route[-1][0] != d:
            route.append((d, "turn"))
        route.append((d, "rest_rest"))
    return route


def calibrate(settings: PhysicsSettings | None = None) -> Calibration:
    """Measure the energy of each action class on nominal friction and fit the model
    (deterministic; cached per settings)."""
    return _calibrate(settings or PhysicsSettings())


@functools.lru_cache(maxsize=8)
def _calibrate(settings: PhysicsSettings) -> Calibration:
    ex = MujocoExecutor(calibration_arena(), EnergyModel(), settings, seed=0)
    rows, joules, by_class = [], [], {}
    for direction, cls in _route():
        r = ex.apply(direction, cls in ("rest_pass", "pass_pass"))
        j = r.physics["joules"]
        if cls == "turn":
            rows.append((0, 0, 0, 1, 0))
        elif cls == "idle":
            rows.append((0, 0, 0, 0, 1))
        else:
            rows.append(_MOVE[(cls.startswith("rest"), cls.endswith("rest"))] + (0, 0))
        if ex.diverged:
            raise RuntimeError(f"calibration: the simulation diverged ({ex.diverged})")
        joules.append(j)
        by_class.setdefault(cls, []).append(j)
    a, b = np.array(rows, dtype=float), np.array(joules)
    (move, start, stop, turn, idle), *_ = np.linalg.lstsq(a, b, rcond=None)
    residual = float(np.sqrt(np.mean((a @ np.array([move, start, stop, turn, idle]) - b) ** 2)) / np.mean(b))
    model = EnergyModel(move=1.0, start=float(start / move), stop=float(stop / move), turn=float(turn / move),
                        idle=float(max(idle, 0.0) / move))
    return Calibration(model, float(move), {k: mean(v) for k, v in by_class.items()}, residual)

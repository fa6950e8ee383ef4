"""Physics-side measurements and the floor: energy from actuator power, divergence
checks, and the friction under each wheel."""
from __future__ import annotations

import mujoco
import numpy as np

#: MuJoCo warnings that mean the simulation can no longer be trusted.
DIVERGENCE = (mujoco.mjtWarning.mjWARN_BADQACC, mujoco.mjtWarning.mjWARN_BADQVEL,
              mujoco.mjtWarning.mjWARN_BADQPOS, mujoco.mjtWarning.mjWARN_BADCTRL)


class EnergyMeter:
    """Integrates the sum over actuators of |force x velocity| at every physics step [J]."""

    def __init__(self, model: mujoco.MjModel) -> None:
        self.dt = model.opt.timestep
        self.joules = 0.0

    def step(self, data: mujoco.MjData) -> float:
        """Add this step's energy (call after ``mj_step``); return the power [W]."""
        power = float(np.abs(data.actuator_force * data.actuator_velocity).sum())
        self.joules += power * self.dt
        return power


def divergence(data: mujoco.MjData) -> str | None:
    """The reason the simulation diverged, or None. MuJoCo resets a diverged state
    silently, so callers check this every step."""
    for w in DIVERGENCE:
        if data.warning[w].number > 0:
            return f"MuJoCo warning {mujoco.mjtWarning(w).name} at t={data.time:.3f} s"
    return None


class FloorFriction:
    """Sets each wheel's floor plane to the friction of the tile under that wheel.

    Call ``update`` before stepping (the executor does at every control tick; the
    robot moves under 1 cm between two calls at its top speed).
    """

    def __init__(self, model: mujoco.MjModel, friction: np.ndarray, cell_size: float) -> None:
        self.model = model
        self.friction = friction.tolist()
        self.rows, self.cols = friction.shape
        self.cell_size = cell_size
        self.pairs = [(model.body(f"{side}_wheel").id, model.geom(f"floor_{side}").id) for side in ("left", "right")]

    def update(self, data: mujoco.MjData) -> None:
        s, h, w = self.cell_size, self.rows, self.cols
        gf = self.model.geom_friction
        xpos = data.xpos
        for body, geom in self.pairs:
            p = xpos[body]
            r = min(max(int(h - p[1] / s), 0), h - 1)
            c = min(max(int(p[0] / s), 0), w - 1)
            mu = self.friction[r][c]
            if gf[geom, 0] != mu:
                gf[geom, 0] = mu

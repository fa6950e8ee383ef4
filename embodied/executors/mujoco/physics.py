"""Physics-side measurements: energy from actuator power, and divergence checks."""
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

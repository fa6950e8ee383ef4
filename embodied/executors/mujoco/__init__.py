"""The MuJoCo executor: the agent's actions played by a differential-drive robot.

``mjcf`` builds the scene (pure), ``model`` compiles it, ``trajectory`` makes
Ruckig references, ``control`` is the tracking law, ``ekf`` the pose estimate,
``physics`` measures energy and divergence, ``executor`` plays one action per
tick, ``calibration`` measures the predicted-energy model on nominal friction.
"""
from .calibration import Calibration, calibrate
from .executor import MujocoExecutor, PhysicsSettings, physical_summary, plan_time

__all__ = ["Calibration", "calibrate", "MujocoExecutor", "PhysicsSettings", "physical_summary", "plan_time"]

"""The MuJoCo executor (issue 3, in progress).

Done so far: the robot model and the arena builder (``mjcf`` is pure, ``model``
compiles it), Ruckig references through waypoints (``trajectory``), the Kanayama
tracking law (``control``), energy from actuator power and divergence checks
(``physics``), and closed-loop path following (``follow``). Still to come: the
executor that turns the agent's moves into paths, the EKF, slip per cell, and
``--physics mujoco`` for ``run`` and ``taxonomy``.
"""

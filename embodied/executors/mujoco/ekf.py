"""Pose estimation: wheel odometry fused with a noisy, low-rate position fix by
filterpy's ``ExtendedKalmanFilter``.

State ``[x, y, yaw]`` [m, m, rad]. Between fixes the odometry is integrated in
the robot frame of the last fix (a relative pose ``(dx, dy, dyaw)``); at a fix the
filter predicts with that relative motion as its control input and updates on the
measured position. The controller reads ``pose``: the filter's mean composed with
the odometry since. This is the same mean as predicting at every control tick,
without the matrix work in the control loop.

The odometry takes the distance from the wheels and the turn from a yaw-rate
gyro (wheel-only yaw scrubs about 9% of every turn in place, which would walk the
robot off its rows). Wheel distance assumes the rim speed is the ground speed; on
ice the wheels spin, so the odometry overstates the motion and the estimate
drifts from the truth until the next fix pulls it back. The process noise grows with the distance and
angle travelled (``k_dist`` for position; ``k_turn`` and ``k_yaw_dist`` for the
gyro's yaw, kept small: with a yaw that drifts as freely as the position, each
fix on ice "explains" the wheel spin as a heading error, the yaw estimate walks
off by 0.2 to 0.4 rad, and the robot jams against the rocks at the band's exit).
"""
from __future__ import annotations

import math

import numpy as np
from filterpy.kalman import ExtendedKalmanFilter

_H = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])


class OdometryEKF(ExtendedKalmanFilter):
    """EKF whose control input is the relative pose ``u = (dx, dy, dyaw)`` in the robot frame."""

    def predict_x(self, u=0) -> None:
        dx, dy, dth = u
        th = self.x[2, 0]
        c, s = math.cos(th), math.sin(th)
        self.x = self.x + np.array([[c * dx - s * dy], [s * dx + c * dy], [dth]])


class Localizer:
    """Odometry plus position fixes; ``pose`` is the estimate the controller acts on."""

    def __init__(self, pose: tuple[float, float, float], fix_sigma: float = 0.02,
                 k_dist: float = 0.01, k_turn: float = 0.001, k_yaw_dist: float = 0.0001) -> None:
        self.ekf = OdometryEKF(dim_x=3, dim_z=2)
        self.ekf.x = np.array([[pose[0]], [pose[1]], [pose[2]]])
        self.ekf.P = np.diag([1e-4, 1e-4, 1e-4])
        self.ekf.R = np.eye(2) * fix_sigma ** 2
        self.k_dist, self.k_turn, self.k_yaw_dist = k_dist, k_turn, k_yaw_dist
        self._rel = [0.0, 0.0, 0.0]       # odometry since the last fix, robot frame of that fix
        self._travel = [0.0, 0.0]         # |distance| [m] and |angle| [rad] since the last fix
        self._base = pose
        self.pose = pose

    def odometry(self, ds: float, dth: float) -> None:
        """Integrate one control period of wheel odometry: forward ``ds`` [m], turn ``dth`` [rad]."""
        rel = self._rel
        mid = rel[2] + dth / 2
        rel[0] += ds * math.cos(mid)
        rel[1] += ds * math.sin(mid)
        rel[2] += dth
        self._travel[0] += abs(ds)
        self._travel[1] += abs(dth)
        x, y, th = self._base
        c, s = math.cos(th), math.sin(th)
        self.pose = (x + c * rel[0] - s * rel[1], y + s * rel[0] + c * rel[1], th + rel[2])

    def fix(self, z: tuple[float, float]) -> None:
        """Fuse a position fix [m]: predict with the odometry since the last one, then update."""
        ekf = self.ekf
        th = ekf.x[2, 0]
        dx, dy, dth = self._rel
        c, s = math.cos(th), math.sin(th)
        ekf.F = np.array([[1.0, 0.0, -s * dx - c * dy], [0.0, 1.0, c * dx - s * dy], [0.0, 0.0, 1.0]])
        dist, turn = self._travel
        q_lin = self.k_dist * dist + 1e-8
        ekf.Q = np.diag([q_lin, q_lin, self.k_turn * turn + self.k_yaw_dist * dist + 1e-8])
        ekf.predict(u=(dx, dy, dth))
        ekf.update(np.array([[z[0]], [z[1]]]), _jacobian, _measure)
        x = ekf.x
        self._base = self.pose = (float(x[0, 0]), float(x[1, 0]), float(x[2, 0]))
        self._rel = [0.0, 0.0, 0.0]
        self._travel = [0.0, 0.0]


def _jacobian(x: np.ndarray) -> np.ndarray:
    return _H


def _measure(x: np.ndarray) -> np.ndarray:
    return _H @ x

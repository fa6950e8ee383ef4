"""Jerk-limited trajectories through grid waypoints with Ruckig (community edition, offline).

Ruckig's intermediate-waypoint feature needs its cloud service, so a path is a
chain of state-to-state segments. A waypoint the path goes straight through is
passed at ``pass_speed``; at a corner the robot stops (a differential drive
turns in place there). The chain's duration is the predicted time.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Callable

from ruckig import InputParameter, Result, Ruckig, Trajectory

Point = tuple[float, float]
#: A tracking reference: reference time [s] -> (x [m], y [m], yaw [rad], v [m/s], w [rad/s]).
Reference = Callable[[float], tuple[float, float, float, float, float]]


@dataclasses.dataclass(frozen=True)
class Limits:
    """Per-axis limits of the reference: velocity [m/s], acceleration [m/s^2], jerk [m/s^3]."""

    max_velocity: float = 0.5
    max_acceleration: float = 1.0
    max_jerk: float = 4.0
    pass_speed: float = 0.4
    #: Turning in place: yaw rate [rad/s], yaw acceleration [rad/s^2], yaw jerk [rad/s^3].
    turn_rate: float = 2.0
    turn_acceleration: float = 4.0
    turn_jerk: float = 20.0

    def __post_init__(self) -> None:
        for name in ("max_velocity", "max_acceleration", "max_jerk", "turn_rate", "turn_acceleration", "turn_jerk"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ValueError(f"limits.{name}: expected a positive number, got {v!r}")
        if not 0 <= self.pass_speed <= self.max_velocity:
            raise ValueError(f"limits.pass_speed: expected a number in [0, max_velocity], got {self.pass_speed!r}")


class WaypointPath:
    """A chain of Ruckig segments from waypoint to waypoint, sampled by time."""

    def __init__(self, waypoints: list[Point], limits: Limits | None = None) -> None:
        if len(waypoints) < 2:
            raise ValueError("waypoints: need at least two points")
        self.limits = limits or Limits()
        self.segments: list[tuple[float, Trajectory]] = []   # (start time, trajectory)
        lim = self.limits
        velocity: Point = (0.0, 0.0)
        t = 0.0
        for i in range(1, len(waypoints)):
            a, b = waypoints[i - 1], waypoints[i]
            target_v: Point = (0.0, 0.0)
            if i + 1 < len(waypoints) and _straight(a, b, waypoints[i + 1]):
                target_v = pass_velocity(a, b, lim.pass_speed)
            traj = segment(a, velocity, b, target_v, lim)
            self.segments.append((t, traj))
            t += traj.duration
            velocity = target_v
        self.duration = t

    def at_time(self, t: float) -> tuple[Point, Point]:
        """Reference position [m] and velocity [m/s] at time ``t`` [s] (held at the end)."""
        t = min(max(t, 0.0), self.duration)
        for start, traj in reversed(self.segments):
            if t >= start:
                pos, vel, _ = traj.at_time(min(t - start, traj.duration))
                return (pos[0], pos[1]), (vel[0], vel[1])
        raise AssertionError("unreachable")


def pass_velocity(a: Point, b: Point, speed: float) -> Point:
    """The velocity [m/s] of ``speed`` along a -> b."""
    d = math.dist(a, b)
    return (speed * (b[0] - a[0]) / d, speed * (b[1] - a[1]) / d)


def segment(p0: Point, v0: Point, p1: Point, v1: Point, limits: Limits) -> Trajectory:
    """One jerk-limited state-to-state segment in the plane (zero acceleration at both ends)."""
    inp = InputParameter(2)
    inp.current_position, inp.current_velocity, inp.current_acceleration = list(p0), list(v0), [0.0, 0.0]
    inp.target_position, inp.target_velocity, inp.target_acceleration = list(p1), list(v1), [0.0, 0.0]
    inp.max_velocity = [limits.max_velocity] * 2
    inp.max_acceleration = [limits.max_acceleration] * 2
    inp.max_jerk = [limits.max_jerk] * 2
    return _calculate(inp, 2, f"join {p0} to {p1}")


def rotation(yaw0: float, yaw1: float, limits: Limits) -> Trajectory:
    """A jerk-limited turn in place from ``yaw0`` to ``yaw1`` [rad], at rest at both ends."""
    inp = InputParameter(1)
    inp.current_position, inp.current_velocity, inp.current_acceleration = [yaw0], [0.0], [0.0]
    inp.target_position, inp.target_velocity, inp.target_acceleration = [yaw1], [0.0], [0.0]
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = [limits.turn_rate], [limits.turn_acceleration], [limits.turn_jerk]
    return _calculate(inp, 1, f"turn from {yaw0:.3f} to {yaw1:.3f} rad")


def _calculate(inp: InputParameter, dofs: int, what: str) -> Trajectory:
    traj = Trajectory(dofs)
    result = Ruckig(dofs).calculate(inp, traj)
    if result not in (Result.Working, Result.Finished):
        raise ValueError(f"trajectory: Ruckig could not {what} ({result})")
    return traj


def _straight(a: Point, b: Point, c: Point) -> bool:
    """Do a -> b and b -> c point the same way?"""
    u = (b[0] - a[0], b[1] - a[1])
    v = (c[0] - b[0], c[1] - b[1])
    nu, nv = math.hypot(*u), math.hypot(*v)
    return nu > 0 and nv > 0 and abs(u[0] * v[0] + u[1] * v[1] - nu * nv) < 1e-9 * nu * nv


def move_reference(start: Point, start_vel: Point, goal: Point, yaw: float, end_vel: Point,
                   limits: Limits) -> tuple[Reference, float]:
    """A straight move (or a brake, with ``goal == start``) along ``yaw``, and its duration [s];
    the forward speed is the segment's velocity along the heading."""
    traj = segment(start, start_vel, goal, end_vel, limits)
    ux, uy = math.cos(yaw), math.sin(yaw)

    def ref(tau: float):
        p, v, _ = traj.at_time(tau)
        return p[0], p[1], yaw, v[0] * ux + v[1] * uy, 0.0

    return ref, traj.duration


def turn_reference(at: Point, yaw0: float, yaw1: float, limits: Limits) -> tuple[Reference, float, float]:
    """A turn in place at ``at`` the short way from ``yaw0`` toward ``yaw1``: the reference,
    its duration [s], and the target yaw as reached from ``yaw0`` (unwrapped)."""
    target = yaw0 + math.atan2(math.sin(yaw1 - yaw0), math.cos(yaw1 - yaw0))
    traj = rotation(yaw0, target, limits)
    x0, y0 = at

    def ref(tau: float):
        p, v, _ = traj.at_time(tau)
        return x0, y0, p[0], 0.0, v[0]

    return ref, traj.duration, target


def hold_reference(at: Point, yaw: float) -> Reference:
    """Stand still at ``at`` facing ``yaw``."""
    x0, y0 = at
    return lambda tau: (x0, y0, yaw, 0.0, 0.0)

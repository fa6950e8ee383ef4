"""The robot's own decision stack as a policy on dm_control ``TimeStep``s.

``PlannerPolicy(spec)`` is a callable ``timestep -> wheel speed commands``. It runs
the same agent (and governor) as ``run_episode``: each time the robot finishes an
action it reads its cell and heading from the observation, asks the agent for the
next grid action (move, turn, idle), makes a Ruckig reference for it, and tracks
that reference with the Kanayama law at the environment's control rate. The
observation's pose is the truth here (the task has no position noise), so there
is no EKF.
"""
from __future__ import annotations

import math

import numpy as np

from embodied.agent import Agent, AgentConfig
from embodied.arena import ArenaSpec
from embodied.episode import distance_map
from embodied.executors.mujoco.control import Gains, tracking_command, wheel_speeds
from embodied.executors.mujoco.follow import RADIUS, TRACK, WHEEL_LIMIT
from embodied.executors.mujoco.mjcf import cell_at, cell_centre, heading_yaw
from embodied.executors.mujoco.trajectory import Limits, hold_reference, move_reference, pass_velocity, turn_reference
from embodied.geometry import DELTAS, rotate_toward
from embodied.governor import Governor

IDLE_S = 0.5          # [s] an idle action
ARRIVE_TOL = 0.05     # [m] along the heading, for a move that ends at rest
YAW_TOL = 0.08        # [rad] for a turn
TIMEOUT_S = 8.0       # [s] past the reference's end


class PlannerPolicy:
    """The agent of ``embodied`` driving a ``grid_nav`` task (see the module docstring)."""

    def __init__(self, spec: ArenaSpec, cfg: AgentConfig | None = None, governor: Governor | None = None,
                 control_timestep: float = 0.02, limits: Limits | None = None, gains: Gains = Gains(),
                 seed: int = 0) -> None:
        self.spec, self.cfg, self.governor = spec, cfg or AgentConfig(), governor
        self.dt, self.limits, self.gains, self.seed = control_timestep, limits or Limits(), gains, seed
        self._dist = distance_map(spec, self.cfg.connectivity).tolist()
        self.reset()

    def reset(self) -> None:
        """Forget the episode: a fresh agent at the arena's start."""
        rng = np.random.default_rng(self.seed)
        self.agent = Agent(self.spec, self.cfg, self.governor, rng)
        self.agent.track_continuation = True
        self.tick = 0
        self.new_cells, _ = self.agent.beliefs.observe(self.agent.pos, 0)
        self.ref_pos = cell_centre(self.spec, self.spec.start)
        self.ref_vel = (0.0, 0.0)
        self.ref_yaw = heading_yaw(self.spec.start_heading)
        self.action = None          # (reference function, duration, stop point, target yaw)
        self.tau = self.elapsed = 0.0
        self.decisions: list[dict] = []

    def __call__(self, timestep) -> np.ndarray:
        if timestep.first():
            self.reset()
        obs = timestep.observation
        x, y = (float(v) for v in obs["position"])
        yaw = math.atan2(float(obs["heading"][1]), float(obs["heading"][0]))
        if self.action is None or self._done(x, y, yaw):
            self._next_action(x, y, yaw)
        ref, duration, _, _ = self.action
        xr, yr, thr, v_ref, w_ref = ref(min(self.tau, duration))
        v, w = tracking_command((x, y, yaw), (xr, yr, thr), v_ref, w_ref, self.gains)
        self.tau += self.dt
        self.elapsed += self.dt
        return np.clip(wheel_speeds(v, w, TRACK, RADIUS, WHEEL_LIMIT), -WHEEL_LIMIT, WHEEL_LIMIT)

    # ------------------------------------------------------------ internals
    def _done(self, x: float, y: float, yaw: float) -> bool:
        _, duration, stop_at, yaw_at = self.action
        if self.elapsed >= duration + TIMEOUT_S:
            return True
        if self.tau < duration:
            return False
        if stop_at is not None:
            along = (stop_at[0] - x) * math.cos(self.ref_yaw) + (stop_at[1] - y) * math.sin(self.ref_yaw)
            return abs(along) < ARRIVE_TOL
        if yaw_at is not None:
            return abs(math.atan2(math.sin(yaw_at - yaw), math.cos(yaw_at - yaw))) < YAW_TOL
        return True

    def _cell(self, x: float, y: float) -> tuple[int, int]:
        return cell_at(self.spec, x, y)

    def _next_action(self, x: float, y: float, yaw: float) -> None:
        agent = self.agent
        if self.action is not None:
            # The action just finished: tell the agent where the robot got to.
            if self.action[3] is not None and self.elapsed >= self.action[1] + TIMEOUT_S:
                # A turn that timed out: the heading is the one nearest the measured yaw.
                self._heading = round((math.pi / 2 - yaw) / (math.pi / 4)) % 8
                self.ref_yaw = heading_yaw(self._heading)
            pos = self._cell(x, y)
            moved = pos != agent.pos and self._last_direction == agent.heading
            agent.after_step(self._last_decision, pos, self._heading, moved, 0.0)
            self.new_cells, _ = agent.beliefs.observe(agent.pos, self.tick)
            if pos != self._cell(*self.ref_pos):
                self.ref_pos, self.ref_vel = (x, y), (0.0, 0.0)
        decision = agent.decide(self.tick, self.new_cells, self._dist[agent.pos[0]][agent.pos[1]])
        self.tick += 1
        self._last_decision, self._last_direction = decision, decision.direction
        self.decisions.append({"t": self.tick, "direction": decision.direction, "pos": agent.pos})
        self.tau = self.elapsed = 0.0
        self._heading = agent.heading
        d = decision.direction
        if d is None or agent.pos in agent.goals:
            self.action = self._hold()
        elif d != agent.heading:
            self._heading = rotate_toward(agent.heading, d)
            self.action = self._turn(heading_yaw(self._heading))
        else:
            dr, dc = DELTAS[d]
            target = (agent.pos[0] + dr, agent.pos[1] + dc)
            self.action = self._move(cell_centre(self.spec, target), heading_yaw(d), decision.continues)

    def _hold(self):
        self.ref_vel = (0.0, 0.0)
        return hold_reference(self.ref_pos, self.ref_yaw), IDLE_S, None, None

    def _turn(self, yaw1: float):
        ref, duration, target = turn_reference(self.ref_pos, self.ref_yaw, yaw1, self.limits)
        self.ref_yaw, self.ref_vel = target, (0.0, 0.0)
        return ref, duration, None, target

    def _move(self, goal, yaw: float, continues: bool):
        v1 = pass_velocity(self.ref_pos, goal, self.limits.pass_speed) if continues else (0.0, 0.0)
        ref, duration = move_reference(self.ref_pos, self.ref_vel, goal, yaw, v1, self.limits)
        self.ref_pos, self.ref_vel, self.ref_yaw = goal, v1, yaw
        return ref, duration, None if continues else goal, None

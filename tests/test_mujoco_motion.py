"""Ruckig references, the tracking law, energy from actuator power and divergence
checks, on the real robot in MuJoCo (a few simulated seconds each)."""
import math
import os

os.environ.setdefault("MUJOCO_GL", "osmesa")

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")
pytest.importorskip("ruckig")

from embodied.arena import KINDS, ArenaSpec  # noqa: E402
from embodied.executors.mujoco.follow import follow  # noqa: E402
from embodied.executors.mujoco.mjcf import cell_centre  # noqa: E402
from embodied.executors.mujoco.model import load_model, reset_to_start  # noqa: E402
from embodied.executors.mujoco.physics import EnergyMeter, divergence  # noqa: E402
from embodied.executors.mujoco.trajectory import Limits, WaypointPath  # noqa: E402


def test_path_passes_its_waypoints_and_stops_at_corners():
    pts = [(0.0, 0.0), (0.5, 0.0), (1.0, 0.0), (1.0, 0.5)]
    path = WaypointPath(pts, Limits())
    assert path.duration > 0
    ends = [seg[0] + seg[1].duration for seg in path.segments]
    for end, point in zip(ends, pts[1:]):
        pos, _ = path.at_time(end)
        assert pos == pytest.approx(point, abs=1e-6)
    _, v_straight = path.at_time(ends[0])
    _, v_corner = path.at_time(ends[1])
    assert math.hypot(*v_straight) == pytest.approx(Limits().pass_speed, abs=1e-6)
    assert math.hypot(*v_corner) == pytest.approx(0.0, abs=1e-9)
    for t in np.linspace(0, path.duration, 50):
        _, v = path.at_time(t)
        assert max(abs(v[0]), abs(v[1])) <= Limits().max_velocity + 1e-9
    with pytest.raises(ValueError, match="max_jerk"):
        Limits(max_jerk=0)


def arena(rows=3, cols=7, kind="free"):
    kinds = np.full((rows, cols), KINDS[kind])
    return ArenaSpec("straight", kinds, (1, 0), [(1, cols - 1)], start_heading=2)


def test_robot_reaches_a_goal_four_cells_away():
    spec = arena()
    m = load_model(spec)
    d = mujoco.MjData(m)
    reset_to_start(m, d)
    pts = [cell_centre(spec, (1, c)) for c in range(0, 5)]
    result = follow(m, d, WaypointPath(pts))
    x, y, _ = result.pose
    assert result.diverged is None
    assert math.dist((x, y), pts[-1]) < 0.05, f"ended {math.dist((x, y), pts[-1]):.3f} m from the goal"
    assert result.energy > 0


def test_energy_integral_matches_constant_torque_work():
    """A wheel spun against its torque limit: the work is torque x angle turned."""
    xml = """<mujoco><option timestep="0.001"/><worldbody><body><joint name="j" type="hinge" damping="0.01"/>
      <geom type="cylinder" size="0.05 0.01" mass="1"/></body></worldbody>
      <actuator><velocity name="a" joint="j" kv="10" forcerange="-0.5 0.5"/></actuator></mujoco>"""
    m = mujoco.MjModel.from_xml_string(xml)
    d = mujoco.MjData(m)
    meter = EnergyMeter(m)
    d.ctrl[:] = 1000.0                      # far above reach: the actuator saturates at 0.5 N m
    for _ in range(500):
        mujoco.mj_step(m, d)
        meter.step(d)
    assert np.allclose(d.actuator_force, 0.5)
    work = 0.5 * d.qpos[0]                  # constant torque x angle [J]
    assert meter.joules == pytest.approx(work, rel=0.01)


def test_divergence_is_reported(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)             # MuJoCo logs the warning to MUJOCO_LOG.TXT in the cwd
    xml = """<mujoco><option timestep="0.05"/><worldbody><body><joint type="slide" axis="1 0 0" stiffness="1e9"/>
      <geom type="box" size="0.1 0.1 0.1" mass="0.001"/></body></worldbody></mujoco>"""
    m = mujoco.MjModel.from_xml_string(xml)
    d = mujoco.MjData(m)
    d.qpos[0] = 1.0
    reasons = []
    for _ in range(200):
        mujoco.mj_step(m, d)
        reasons.append(divergence(d))
        if reasons[-1]:
            break
    assert any(reasons) and "BADQ" in [r for r in reasons if r][0]
    ok = mujoco.MjData(load_model(arena()))
    assert divergence(ok) is None

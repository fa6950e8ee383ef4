"""dm_control suite tasks: the dm_env contract, determinism, observations, rendering."""
import os
import unittest

os.environ.setdefault("MUJOCO_GL", "osmesa")

import numpy as np
import pytest

pytest.importorskip("dm_control")
from dm_env import test_utils  # noqa: E402

import tasks  # noqa: E402
from embodied.scenarios import build  # noqa: E402

SHORT = 0.3          # [s] of simulated time: the end-of-episode contract is reached quickly
CLEAN_OPEN = "\n".join(["....F", ".....", "..^.."])


def _kwargs(task):
    kwargs = {"time_limit": SHORT, "random": 7}
    if task == "from_arena":
        kwargs["arena"] = CLEAN_OPEN
    return kwargs


def _make_contract_case(domain, task):
    class Case(test_utils.EnvironmentTestMixin, unittest.TestCase):
        def make_object_under_test(self):
            self.env = tasks.load(domain, task, task_kwargs=_kwargs(task))
            return self.env

        def tearDown(self):
            self.env.close()

    Case.__name__ = Case.__qualname__ = f"TestContract_{domain}_{task}"
    return Case


for _domain, _task in tasks.ALL_TASKS:
    globals()[f"TestContract_{_domain}_{_task}"] = _make_contract_case(_domain, _task)


def _rollout(domain, task, seed, steps=15):
    env = tasks.load(domain, task, task_kwargs={**_kwargs(task), "time_limit": 5.0, "random": seed})
    rng = np.random.default_rng(0)
    ts = env.reset()
    out = [ts.observation]
    for _ in range(steps):
        ts = env.step(rng.uniform(-20, 20, 2))
        out.append(ts.observation)
        assert 0.0 <= ts.reward <= 1.0
    env.close()
    return out


@pytest.mark.parametrize("domain,task", tasks.ALL_TASKS)
def test_same_seed_same_observations(domain, task):
    a, b = _rollout(domain, task, 3), _rollout(domain, task, 3)
    for x, y in zip(a, b):
        for k in x:
            np.testing.assert_array_equal(x[k], y[k])
    c = _rollout(domain, task, 4, steps=0)
    assert not np.array_equal(a[0]["heading"], c[0]["heading"]), "the seed moves the start heading"


@pytest.mark.parametrize("domain,task", tasks.ALL_TASKS)
def test_renders_from_both_cameras(domain, task):
    env = tasks.load(domain, task, task_kwargs=_kwargs(task))
    env.reset()
    for camera in ("top", "follow"):
        frame = env.physics.render(height=48, width=64, camera_id=camera)
        assert frame.shape == (48, 64, 3) and frame.std() > 1.0, f"{camera} frame is blank"
    env.close()


def test_physics_accessors_see_the_ice_and_count_energy():
    env = tasks.load("grid_nav", "ice_crossing", task_kwargs={"random": 0})
    env.reset()
    physics = env.physics
    spec = build("metric_mismatch")[0]
    assert physics.cell() == spec.start and not physics.on_ice()
    assert physics.energy() == 0.0
    for _ in range(25):
        env.step([10.0, 10.0])
    assert physics.energy() > 0 and physics.actuator_power() >= 0
    x, y, _ = physics.robot_pose()
    assert np.isfinite([x, y]).all()
    obs = env.task.get_observation(physics)
    assert obs["terrain"].shape == (5, 5) and obs["belief_cost"].shape == (5, 5)
    env.close()


def test_goal_ends_the_episode_with_discount_zero():
    env = tasks.load("grid_nav", "from_arena", task_kwargs={"arena": ">F\n", "random": 0})
    ts = env.reset()
    for _ in range(200):
        ts = env.step([8.0, 8.0])
        if ts.last():
            break
    assert ts.last() and ts.discount == 0.0 and ts.reward > 0.9
    env.close()


@pytest.mark.parametrize("call,needle", [
    (lambda: tasks.load("maze", "reach_goal"), "domain_name"),
    (lambda: tasks.load("grid_nav", "fly"), "task_name"),
    (lambda: tasks.load("grid_nav", "reach_goal", task_kwargs={"arena": "x"}), "task_kwargs"),
    (lambda: tasks.load("grid_nav", "from_arena", task_kwargs={"arena": 3}), "task_kwargs.arena"),
    (lambda: tasks.load("grid_nav", "from_arena"), "task_kwargs.arena"),
])
def test_bad_arguments_are_refused_clearly(call, needle):
    with pytest.raises(ValueError, match=needle.replace(".", r"\.")):
        call()


def test_a_rendering_process_exits_cleanly():
    import subprocess
    import sys
    code = ("import tasks\n"
            "env = tasks.load('grid_nav', 'reach_goal')\n"
            "env.reset()\n"
            "env.physics.render(height=48, width=64, camera_id='top')\n"
            "env.close()\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env={**os.environ, "MUJOCO_GL": "osmesa"})
    assert proc.returncode == 0 and "Traceback" not in proc.stderr, proc.stderr


@pytest.mark.parametrize("task,scenario", [("reach_goal", "clean_open"), ("ice_crossing", "metric_mismatch")])
def test_planner_policy_drives_the_task_to_its_goal(task, scenario):
    from embodied.governor import Governor
    from tasks.policy import PlannerPolicy
    spec, cfg = build(scenario)
    env = tasks.load("grid_nav", task, task_kwargs={"random": 0})
    policy = PlannerPolicy(spec, cfg, Governor.default())
    ts = env.reset()
    actions = []
    while not ts.last():
        action = policy(ts)
        assert env.action_spec().minimum[0] <= action.min() and action.max() <= env.action_spec().maximum[0]
        actions.append(action)
        ts = env.step(action)
    assert ts.discount == 0.0, "the episode ended at the goal, not the time limit"
    assert len(policy.decisions) >= 10 and env.physics.energy() > 0
    env.close()
    # The same seed drives the same way.
    env = tasks.load("grid_nav", task, task_kwargs={"random": 0})
    policy = PlannerPolicy(spec, cfg, Governor.default())
    ts = env.reset()
    for expected in actions[:200]:
        action = policy(ts)
        np.testing.assert_array_equal(action, expected)
        ts = env.step(action)
    env.close()


@pytest.mark.parametrize("domain,task", tasks.ALL_TASKS)
@pytest.mark.filterwarnings("ignore:.*(Box observation space|Box action spaces).*:UserWarning")
def test_gymnasium_env_checker_passes_through_shimmy(domain, task):
    # The checker's warnings about unbounded observation boxes and an action box not in
    # [-1, 1] are about dm_control's spec conventions (README); anything else still shows.
    shimmy = pytest.importorskip("shimmy")
    from gymnasium.utils.env_checker import check_env
    dm_env_ = tasks.load(domain, task, task_kwargs=_kwargs(task))
    env = shimmy.DmControlCompatibilityV0(dm_env_)
    check_env(env, skip_render_check=True)
    env.close()
    dm_env_.close()


def test_forage_poison_ends_the_meal_and_leaves_an_aversive_memory():
    from embodied.agent import AgentConfig
    from tasks.policy import PlannerPolicy
    env = tasks.load("grid_nav", "forage", task_kwargs={"random": 0})
    policy = PlannerPolicy(env.task._spec, AgentConfig())     # it cannot tell poison from food
    costs = []
    for _ in range(2):
        ts = env.reset()
        costs.append(ts.observation["belief_cost"].sum())
        hunger0 = ts.observation["hunger"][0]
        while not ts.last():
            ts = env.step(policy(ts))
        assert ts.discount == 0.0 and ts.reward == 0.0, "the poisonous meal ends the episode, unrewarded"
        assert ts.observation["hunger"][0] > hunger0
    assert costs[1] > costs[0], "the memory of the bad meal shows in the next episode's belief cost"
    env.close()


def test_reward_colouring_copies_and_environment_kwargs_work():
    env = tasks.load("grid_nav", "reach_goal", task_kwargs={"random": 0}, visualize_reward=True)
    env.reset()
    env.step([5.0, 5.0])                                  # colours the robot by its reward
    copy = env.physics.copy()
    assert copy.cell() == env.physics.cell() and copy.energy() == env.physics.energy()
    env.close()
    env = tasks.load("grid_nav", "from_arena", task_kwargs={"arena": ">.F"}, environment_kwargs={"n_sub_steps": 5})
    assert env.control_timestep() == pytest.approx(0.01)
    env.close()


def test_forage_memory_belongs_to_one_environment():
    from embodied.agent import AgentConfig
    from tasks.policy import PlannerPolicy
    a = tasks.load("grid_nav", "forage", task_kwargs={"random": 0})
    policy = PlannerPolicy(a.task._spec, AgentConfig())
    ts = a.reset()
    while not ts.last():
        ts = a.step(policy(ts))
    b = tasks.load("grid_nav", "forage", task_kwargs={"random": 0})
    assert a.task._memory.sum() > 0 and b.task._memory.sum() == 0
    a.close()
    b.close()

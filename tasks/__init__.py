"""dm_control suite tasks for the arenas, with ``dm_control.suite``'s entry points.

    from tasks import load
    env = load("grid_nav", "reach_goal")
    timestep = env.reset()

``MUJOCO_GL`` defaults to ``osmesa`` (set before MuJoCo is imported).
"""
from __future__ import annotations

import inspect
import os

os.environ.setdefault("MUJOCO_GL", "osmesa")

from dm_control.rl import control  # noqa: E402

from . import grid_nav  # noqa: E402

_DOMAINS = {name: module for name, module in [("grid_nav", grid_nav)]}

#: (domain, task) for every task.
ALL_TASKS = tuple(sorted((domain, task) for domain, module in _DOMAINS.items() for task in module.SUITE))


def _tags() -> dict[str, tuple[tuple[str, str], ...]]:
    tags: dict[str, list] = {}
    for domain, module in _DOMAINS.items():
        for tag in module.SUITE.tags():
            tags.setdefault(tag, []).extend((domain, task) for task in module.SUITE.tagged(tag))
    return {tag: tuple(sorted(v)) for tag, v in sorted(tags.items())}


#: tag -> (domain, task) pairs carrying it.
TAGS = _tags()


def load(domain_name: str, task_name: str, task_kwargs: dict | None = None,
         environment_kwargs: dict | None = None, visualize_reward: bool = False) -> control.Environment:
    """A ``control.Environment`` for a task, with ``dm_control.suite.load``'s signature.

    Args:
        domain_name: "grid_nav".
        task_name: a task of the domain (see ``ALL_TASKS``).
        task_kwargs: passed to the task's factory (``time_limit``, ``random``, and for
            ``from_arena`` the ``arena``).
        environment_kwargs: passed to ``control.Environment``.
        visualize_reward: colour the robot by its reward when rendering.
    """
    if domain_name not in _DOMAINS:
        raise ValueError(f"domain_name: unknown domain {domain_name!r} (known: {', '.join(_DOMAINS)})")
    suite = _DOMAINS[domain_name].SUITE
    if task_name not in suite:
        raise ValueError(f"task_name: unknown task {task_name!r} of domain {domain_name!r} "
                         f"(known: {', '.join(sorted(suite))})")
    factory = suite[task_name]
    task_kwargs = dict(task_kwargs or {})
    accepted = inspect.signature(factory).parameters
    for key in task_kwargs:
        if key not in accepted:
            raise ValueError(f"task_kwargs: {task_name!r} takes no argument {key!r} "
                             f"(it takes {', '.join(p for p in accepted if p != 'environment_kwargs')})")
    if environment_kwargs is not None:
        task_kwargs["environment_kwargs"] = environment_kwargs
    env = factory(**task_kwargs)
    env.task.visualize_reward = visualize_reward
    return env


__all__ = ["ALL_TASKS", "TAGS", "load"]

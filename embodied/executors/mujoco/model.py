"""Compile an arena into a MuJoCo model (this module imports MuJoCo)."""
from __future__ import annotations

import mujoco

from ...arena import ArenaSpec
from .mjcf import arena_xml, robot_xml


class ModelError(ValueError):
    """MuJoCo refused the arena's model; the message names the arena."""


def load_model(spec: ArenaSpec) -> mujoco.MjModel:
    """The compiled model of an arena, with the robot at its start pose (keyframe ``start``)."""
    xml = arena_xml(spec)
    try:
        return mujoco.MjModel.from_xml_string(xml, assets={"diffdrive.xml": robot_xml().encode()})
    except ValueError as e:
        first = str(e).splitlines()[0] if str(e) else type(e).__name__
        raise ModelError(f"arena {spec.name!r}: MuJoCo could not compile the model: {first}") from None


def reset_to_start(model: mujoco.MjModel, data: mujoco.MjData) -> None:
    """Put the robot at the arena's start pose, at rest."""
    mujoco.mj_resetDataKeyframe(model, data, model.key("start").id)
    mujoco.mj_forward(model, data)

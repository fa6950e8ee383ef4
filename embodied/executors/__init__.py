"""Executors turn decisions into motion: the kinematic grid executor (MuJoCo comes later)."""
from .grid import GridExecutor, StepResult

__all__ = ["GridExecutor", "StepResult"]

"""Planning: A* with tie-break policies, near-tie alternatives, the local window planner."""
from .astar import TIE_BREAKS, GridPlanner, Plan, plan_cost
from .local import LocalPlanner

__all__ = ["GridPlanner", "Plan", "plan_cost", "TIE_BREAKS", "LocalPlanner"]

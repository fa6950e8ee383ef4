"""The agent: beliefs, the naive cause knobs, and the decision rule."""
from .agent import Agent, Decision
from .beliefs import Beliefs
from .config import AgentConfig

__all__ = ["Agent", "Decision", "Beliefs", "AgentConfig"]

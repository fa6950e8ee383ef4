"""The governor: escape levers that cure each behaviour, composed and audited."""
from .base import Candidate, Context, Lever
from .governor import LEVERS, Governor

__all__ = ["Governor", "LEVERS", "Lever", "Context", "Candidate"]

"""Arenas: the ArenaSpec data type, its ASCII/JSON forms, validation and variants."""
from .io import dumps, from_dict, load, parse_ascii, to_dict
from .spec import BLOCKING, KINDS, ArenaError, ArenaSpec, validate
from .transform import VARIANTS, embed, flip, mirror, transpose

__all__ = ["ArenaSpec", "ArenaError", "KINDS", "BLOCKING", "validate", "parse_ascii", "from_dict",
           "to_dict", "load", "dumps", "mirror", "flip", "transpose", "embed", "VARIANTS"]

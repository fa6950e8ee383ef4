"""The scenario catalogue (minimal counterexamples per behaviour, plus clean controls)."""
from .catalogue import (BEHAVIOUR_SCENARIOS, CLEAN_CONTROLS, SCENARIOS, VARIANTS, Scenario, apply_variant,
                        build, get, variant_for_seed)

__all__ = ["SCENARIOS", "BEHAVIOUR_SCENARIOS", "CLEAN_CONTROLS", "VARIANTS", "Scenario", "build", "get",
           "apply_variant", "variant_for_seed"]

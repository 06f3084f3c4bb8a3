"""jaxcorr: a differentiable rail-corrugation growth model in JAX.

The core is the frequency-domain longitudinal model of Afferrante & Ciavarella (2009): Carter/Barber
transient contact functions, the 3D partial-slip creep law and the wheel-inertia coupling, as pure,
jittable functions of a parameter pytree. See README.md and DESIGN.md.
"""

from .bessel import j0, j1
from .coupling import Response, response
from .growth import (GrowthMap, growth_exponent, growth_map, passes_to_grow, re_w1, w1,
                     worst_re_w1)
from .params import (LAG_OPTIONS, Contact, ContinuousTrack, DiscreteTrack, EulerTail, MeasuredTrack, Model, ParameterError, Rail, Ripple, System,
                     Wheel, get, parameter_paths, replace, validate)
from .presets import list_presets, load_preset, preset_toml
from .receptance import receptance, wheel_receptance

__version__ = "0.1.0"

__all__ = [
    "j0", "j1", "Response", "response", "GrowthMap", "growth_exponent", "growth_map",
    "passes_to_grow", "re_w1", "w1", "worst_re_w1", "LAG_OPTIONS", "Contact", "ContinuousTrack", "DiscreteTrack", "EulerTail", "MeasuredTrack", "Model",
    "ParameterError", "Rail", "Ripple", "System", "Wheel", "get", "parameter_paths", "replace",
    "validate", "list_presets", "load_preset", "preset_toml", "receptance", "wheel_receptance",
]

from . import timedomain
from .timedomain import make_plan, simulate, validation_table

__all__ += ["timedomain", "make_plan", "simulate", "validation_table"]

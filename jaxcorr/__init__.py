"""jaxcorr: a differentiable rail-corrugation growth model in JAX.

The core is the frequency-domain longitudinal model of Afferrante & Ciavarella (2009): Carter/Barber
transient contact functions, the 3D partial-slip creep law and the wheel-inertia coupling, as pure,
jittable functions of a parameter pytree. Around it: receptance models, design objectives, sensitivity
and optimisation, chunked and sharded sweeps, long-term growth forecasts, and a time-domain simulator.
See README.md and the documentation.

Public names are loaded on first use (PEP 562 module `__getattr__`): `import jaxcorr` costs JAX and
NumPy, not matplotlib, the time-domain simulator or the long-term growth modules until one of
their names is used. Every name of `__all__` is listed once in `_LAZY` below (name -> module).
"""

import importlib

__version__ = "0.1.0"

# public name -> module that defines it (a module's own name -> that module). One entry per line.
_LAZY = {
    "bogie": "bogie",
    "evolution": "evolution",
    "friction": "friction",
    "geometric_filter": "geometric_filter",
    "roughness": "roughness",
    "stability": "stability",
    "timedomain": "timedomain",
    "wear": "wear",
    "j0": "bessel",
    "j1": "bessel",
    "BogieResponse": "bogie",
    "bogie_response": "bogie",
    "contact_force_matrix": "bogie",
    "Response": "coupling",
    "response": "coupling",
    "Forecast": "evolution",
    "VehicleClass": "evolution",
    "forecast": "evolution",
    "read_traffic": "evolution",
    "years_to_threshold": "evolution",
    "GrowthMap": "growth",
    "growth_map": "growth",
    "re_w1": "growth",
    "w1": "growth",
    "worst_re_w1": "growth",
    "Conditions": "objectives",
    "soft_worst_growth": "objectives",
    "worst_growth": "objectives",
    "worst_wavelength": "objectives",
    "dynamics_omitted_growth": "wear",
    "LAG_OPTIONS": "params",
    "CREEP_OPTIONS": "params",
    "Contact": "params",
    "ContinuousTrack": "params",
    "DiscreteTrack": "params",
    "EulerTail": "params",
    "MeasuredTrack": "params",
    "Model": "params",
    "ParameterError": "params",
    "Rail": "params",
    "Ripple": "params",
    "System": "params",
    "Wheel": "params",
    "get": "params",
    "parameter_paths": "params",
    "replace": "params",
    "validate": "params",
    "list_presets": "presets",
    "load_preset": "presets",
    "preset_toml": "presets",
    "receptance": "receptances",
    "surface_receptance": "receptances",
    "wheel_receptance": "receptances",
    "band_levels": "roughness",
    "iso3095_limit": "roughness",
    "synthetic_profile": "roughness",
    "StabilityMap": "stability",
    "stability_map": "stability",
    "Sensitivity": "sensitivities",
    "sensitivity": "sensitivities",
    "optimise": "optimisation",
    "Sweep": "sweep",
    "map_chunked": "sweep",
    "parameter_sweep": "sweep",
    "product_sweep": "sweep",
    "make_plan": "timedomain",
    "simulate": "timedomain",
    "validation_table": "timedomain",
    "ArchardWear": "wear",
    "EnergyWear": "wear",
    "bogie_growth_exponent": "wear",
    "growth_exponent": "wear",
    "passes_to_grow": "wear",
    "wear_rate": "wear",
    "kalker_coefficients": "creep.kalker",
    "rolling_transfer": "creep.transfer",
    "wear_distribution": "lateral_wear",
    "enable_compilation_cache": "compilation_cache",
}

__all__ = list(_LAZY)


def __getattr__(name):
    module_name = _LAZY.get(name)
    if module_name is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    module = importlib.import_module(f".{module_name}", __name__)
    value = module if module_name == name else getattr(module, name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))

"""The public API has no traps: explicit re-exports, no function hiding a module of the same name, and
every result type either a registered pytree or saying in its docstring why it is not one."""

import dataclasses
import importlib
import inspect
import pkgutil

import jax
import pytest

import jaxcorr as jc
from jaxcorr import (
    _worst,
    bogie,
    coupling,
    evolution,
    growth,
    objectives,
    optimisation,
    sensitivities,
    solve,
    sweep,
)
from jaxcorr.timedomain import integrate, track, validate
from jaxcorr.timedomain import wear as td_wear

RESULT_TYPES = [
    growth.GrowthMap,
    coupling.Response,
    coupling.Transfer,
    coupling.Linearised,
    solve.Solution,
    solve.UnitLoad,
    objectives.Worst,
    _worst.Located,
    sensitivities.Sensitivity,
    optimisation.Result,
    sweep.Sweep,
    evolution.Forecast,
    bogie.BogieResponse,
    integrate.Plan,
    integrate.State,
    integrate.Record,
    track.ModalTrack,
    validate.Validation,
    validate.Nonlinearity,
    td_wear.Iteration,
]


def is_pytree(cls):
    """Whether instances of ``cls`` flatten into their fields (NamedTuple or registered dataclass)."""
    if issubclass(cls, tuple) and hasattr(cls, "_fields"):
        return True
    if not dataclasses.is_dataclass(cls):
        return False
    obj = object.__new__(cls)
    for f in dataclasses.fields(cls):
        object.__setattr__(obj, f.name, 1.0)
    leaves = jax.tree_util.tree_leaves(obj)
    return not (len(leaves) == 1 and leaves[0] is obj)


def test_all_is_explicit_and_complete():
    assert len(set(jc.__all__)) == len(jc.__all__)
    for name in jc.__all__:
        assert hasattr(jc, name), name
    for name in (
        "growth_map",
        "worst_growth",
        "optimise",
        "sensitivity",
        "receptance",
        "growth_exponent",
        "EnergyWear",
        "ArchardWear",
    ):
        assert name in jc.__all__


@pytest.mark.parametrize("package", ["jaxcorr", "jaxcorr.timedomain", "jaxcorr.receptances"])
def test_no_function_hides_a_module(package):
    pkg = importlib.import_module(package)
    for info in pkgutil.iter_modules(pkg.__path__):
        attr = getattr(pkg, info.name, None)
        assert attr is None or inspect.ismodule(attr), f"{package}.{info.name} is {attr!r}, not the module"


def test_the_api_functions_are_the_functions():
    track = jc.load_preset("afferrante2009").track
    assert complex(jc.receptance(track, 2e3)) == complex(jc.receptances.receptance(track, 2e3))
    assert jc.optimise is optimisation.optimise and jc.sensitivity is sensitivities.sensitivity


PUBLIC_CLASSES = [
    getattr(jc, n)
    for n in jc.__all__
    if inspect.isclass(getattr(jc, n)) and not issubclass(getattr(jc, n), Exception)
]


@pytest.mark.parametrize("cls", list(dict.fromkeys(RESULT_TYPES + PUBLIC_CLASSES)), ids=lambda c: c.__name__)
def test_every_type_is_a_pytree_or_says_why_not(cls):
    doc = " ".join((cls.__doc__ or "").split()).lower()
    assert is_pytree(cls) or "not a pytree" in doc, cls.__name__


def test_one_growth_exponent_taking_a_wear_law():
    assert jc.growth_exponent is jc.wear.growth_exponent
    assert not hasattr(growth, "growth_exponent")
    for fun in (
        jc.growth_exponent,
        jc.passes_to_grow,
        jc.wear.wear_rate,
        jc.bogie_growth_exponent,
        jc.forecast,
        jc.years_to_threshold,
        td_wear.wear_depth,
        td_wear.iterate,
    ):
        law = inspect.signature(fun).parameters["law"].default
        assert isinstance(law, jc.EnergyWear) and (law.coefficient, law.density) == (1e-9, 7800.0)

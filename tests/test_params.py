import math

import jax
import jax.numpy as jnp
import numpy as np
import pytest

import jaxcorr as jc
from jaxcorr.params import RANGES, ParameterError


@pytest.fixture
def system():
    return jc.load_preset("afferrante2009")


def test_table1_values(system):
    assert system.rail.youngs_modulus == 207e9
    assert system.rail.poisson_ratio == 0.3
    assert system.contact.friction == 0.4
    assert system.wheel.radius == 0.46
    assert system.wheel.mass == 350.0
    assert system.wheel.inertia == 27.77
    assert system.rail.mass_per_length == 56.0
    assert system.rail.second_moment == 2.35e-5
    assert system.ripple.amplitude == 50e-6
    assert system.contact.normal_load == 50e3
    assert system.contact.tractive_ratio == 0.1
    assert system.contact.d_over_a == 3.0
    assert system.model.lag == "paper" and system.model.transient is True
    # Table 1: I_w = psi/2 M_w R^2 with psi = 0.75
    assert system.wheel.inertia == pytest.approx(0.75 / 2 * 350 * 0.46 ** 2, abs=0.01)


def test_list_presets():
    assert "afferrante2009" in jc.list_presets()


def test_dotted_paths_of_design_contract(system):
    paths = jc.parameter_paths(system)
    for p in ["wheel.mass", "wheel.inertia", "wheel.radius", "rail.youngs_modulus",
              "rail.poisson_ratio", "rail.mass_per_length", "rail.second_moment", "contact.friction",
              "contact.normal_load", "contact.tractive_ratio", "contact.d_over_a", "ripple.amplitude",
              "model.lag", "model.transient"]:
        assert p in paths
        jc.get(system, p)


def test_replace_is_functional(system):
    s2 = jc.replace(system, {"wheel.inertia": float("inf"), "rail.second_moment": 3e-5})
    assert math.isinf(s2.wheel.inertia) and s2.rail.second_moment == 3e-5
    assert system.wheel.inertia == 27.77 and system.rail.second_moment == 2.35e-5


def test_overrides_on_load():
    s = jc.load_preset("afferrante2009", overrides={"contact.tractive_ratio": 0.5})
    assert s.contact.tractive_ratio == 0.5


@pytest.mark.parametrize("path,value", [
    ("contact.tractive_ratio", 1.0), ("contact.tractive_ratio", -0.1), ("contact.normal_load", 0.0),
    ("wheel.mass", -1.0), ("rail.youngs_modulus", 0.0), ("wheel.radius", float("inf")),
    ("rail.poisson_ratio", 0.5), ("rail.poisson_ratio", -0.1), ("contact.d_over_a", 0.0),
    ("wheel.inertia", -1.0), ("ripple.amplitude", 0.0), ("contact.friction", float("nan")),
    ("rail.second_moment", -2.0), ("rail.mass_per_length", 0.0),
])
def test_out_of_range_names_path_value_and_range(system, path, value):
    with pytest.raises(ValueError) as err:
        jc.replace(system, {path: value})
    msg = str(err.value)
    assert path in msg and "valid range" in msg
    lo, hi = RANGES[path][:2]
    assert f"{lo:g}" in msg and f"{hi:g}" in msg


def test_boundaries_that_are_valid(system):
    jc.replace(system, {"contact.tractive_ratio": 0.0, "wheel.inertia": 0.0,
                        "rail.poisson_ratio": 0.0})
    jc.replace(system, {"wheel.inertia": float("inf")})


def test_lag_and_transient_options(system):
    for lag in jc.LAG_OPTIONS:
        assert jc.replace(system, {"model.lag": lag}).model.lag == lag
    with pytest.raises(ValueError, match="model.lag"):
        jc.replace(system, {"model.lag": "front"})
    with pytest.raises(ValueError, match="model.transient"):
        jc.replace(system, {"model.transient": 1.0})


def test_unknown_path_lists_close_names(system):
    with pytest.raises(ParameterError) as err:
        jc.replace(system, {"contact.tractve_ratio": 0.2})
    assert "contact.tractive_ratio" in str(err.value)
    with pytest.raises(ParameterError, match="unknown parameter path"):
        jc.replace(system, {"nothing": 1.0})
    with pytest.raises(ParameterError, match="names a group"):
        jc.replace(system, {"wheel": 1.0})


def test_unknown_preset(tmp_path):
    with pytest.raises(ParameterError, match="afferrante2009"):
        jc.load_preset("aferrante2009")
    with pytest.raises(ParameterError, match="does not exist"):
        jc.load_preset(str(tmp_path / "missing.toml"))


def test_toml_roundtrip(system, tmp_path):
    s = jc.replace(system, {"wheel.inertia": float("inf"), "model.lag": "none",
                            "model.transient": False, "contact.tractive_ratio": 0.37})
    path = tmp_path / "best.toml"
    path.write_text(jc.preset_toml(s, name="best"))
    assert jc.load_preset(str(path)) == s


def test_bad_preset_files(tmp_path):
    text = jc.preset_toml(jc.load_preset("afferrante2009"))
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace("tractive_ratio = 0.1", "tractive_ratio = 1.5"))
    with pytest.raises(ValueError, match="contact.tractive_ratio"):
        jc.load_preset(str(bad))
    bad.write_text(text.replace("friction", "fricton"))
    with pytest.raises(ValueError, match="contact.friction"):
        jc.load_preset(str(bad))
    bad.write_text(text + "\n[wheel\n")
    with pytest.raises(ValueError, match="invalid TOML"):
        jc.load_preset(str(bad))


def test_pytree_structure(system):
    leaves, treedef = jax.tree_util.tree_flatten(system)
    assert len(leaves) == 18                      # physical quantities only (no wheel modes)
    assert all(isinstance(x, float) for x in leaves)
    rebuilt = jax.tree_util.tree_unflatten(treedef, leaves)
    assert rebuilt == system
    doubled = jax.tree_util.tree_map(lambda x: 2 * x, system)
    assert doubled.model == system.model          # options are static


def test_replace_inside_jit_skips_validation_of_tracers(system):
    @jax.jit
    def f(tau):
        return jc.replace(system, {"contact.tractive_ratio": tau}).contact.tractive_ratio * 2
    assert f(jnp.asarray(0.25)) == 0.5


def test_validate_arrays(system):
    s = jc.replace(system, {"contact.tractive_ratio": np.array([0.1, 0.2])})
    with pytest.raises(ValueError, match="tractive_ratio"):
        jc.replace(s, {"contact.tractive_ratio": np.array([0.1, 1.2])})


@pytest.mark.parametrize("name", ["afferrante2009", "grassie_br_concrete", "x2_uic60", "metro_cologne_egg"])
def test_every_shipped_preset_loads_round_trips_and_computes(name, tmp_path):
    assert name in jc.list_presets()
    s = jc.load_preset(name)
    path = tmp_path / f"{name}.toml"
    path.write_text(jc.preset_toml(s, name))
    assert jc.load_preset(str(path)) == s
    h = np.asarray(jc.receptance(s.track, 2 * np.pi * np.array([50.0, 500.0, 2000.0])))
    assert np.all(np.isfinite(h)) and np.all(h.imag < 0)        # passive: energy flows into the track
    w = np.asarray(jc.w1(s, np.array([[10.0], [30.0]]), np.array([[0.03, 0.08]])))
    assert np.all(np.isfinite(w))

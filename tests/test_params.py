import dataclasses
import math
from pathlib import Path

import jax
import jax.numpy as jnp
import numpy as np
import pytest

import jaxcorr as jc
from jaxcorr import paramdocs
from jaxcorr import params as P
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
    assert system.wheel.inertia == pytest.approx(0.75 / 2 * 350 * 0.46**2, abs=0.01)


def test_list_presets():
    assert "afferrante2009" in jc.list_presets()


def test_dotted_paths_of_design_contract(system):
    paths = jc.parameter_paths(system)
    for p in [
        "wheel.mass",
        "wheel.inertia",
        "wheel.radius",
        "rail.youngs_modulus",
        "rail.poisson_ratio",
        "rail.mass_per_length",
        "rail.second_moment",
        "contact.friction",
        "contact.normal_load",
        "contact.tractive_ratio",
        "contact.d_over_a",
        "ripple.amplitude",
        "model.lag",
        "model.transient",
    ]:
        assert p in paths
        jc.get(system, p)


def test_replace_is_functional(system):
    s2 = jc.replace(system, {"wheel.inertia": float("inf"), "rail.second_moment": 3e-5})
    assert math.isinf(s2.wheel.inertia) and s2.rail.second_moment == 3e-5
    assert system.wheel.inertia == 27.77 and system.rail.second_moment == 2.35e-5


def test_overrides_on_load():
    s = jc.load_preset("afferrante2009", overrides={"contact.tractive_ratio": 0.5})
    assert s.contact.tractive_ratio == 0.5


@pytest.mark.parametrize(
    "path,value",
    [
        ("contact.tractive_ratio", 1.0),
        ("contact.tractive_ratio", -0.1),
        ("contact.normal_load", 0.0),
        ("wheel.mass", -1.0),
        ("rail.youngs_modulus", 0.0),
        ("wheel.radius", float("inf")),
        ("rail.poisson_ratio", 0.5),
        ("rail.poisson_ratio", -0.1),
        ("contact.d_over_a", 0.0),
        ("wheel.inertia", -1.0),
        ("ripple.amplitude", 0.0),
        ("contact.friction", float("nan")),
        ("rail.second_moment", -2.0),
        ("rail.mass_per_length", 0.0),
    ],
)
def test_out_of_range_names_path_value_and_range(system, path, value):
    with pytest.raises(ValueError) as err:
        jc.replace(system, {path: value})
    msg = str(err.value)
    assert path in msg and "valid range" in msg
    lo, hi = RANGES[path][:2]
    assert f"{lo:g}" in msg and f"{hi:g}" in msg


def test_boundaries_that_are_valid(system):
    jc.replace(system, {"contact.tractive_ratio": 0.0, "wheel.inertia": 0.0, "rail.poisson_ratio": 0.0})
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
    s = jc.replace(
        system,
        {
            "wheel.inertia": float("inf"),
            "model.lag": "none",
            "model.transient": False,
            "contact.tractive_ratio": 0.37,
        },
    )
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
    # one leaf per scalar physical quantity; the empty wheel-mode tuples hold none, options are static
    scalars = [
        p
        for p in jc.parameter_paths(system, include_static=False)
        if not isinstance(jc.get(system, p), tuple)
    ]
    assert len(leaves) == len(scalars)
    assert all(isinstance(x, float) for x in leaves)
    rebuilt = jax.tree_util.tree_unflatten(treedef, leaves)
    assert rebuilt == system
    doubled = jax.tree_util.tree_map(lambda x: 2 * x, system)
    assert doubled.model == system.model  # options are static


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
    assert np.all(np.isfinite(h)) and np.all(h.imag < 0)  # passive: energy flows into the track
    w = np.asarray(jc.w1(s, np.array([[10.0], [30.0]]), np.array([[0.03, 0.08]])))
    assert np.all(np.isfinite(w))


# --- the parameter definitions: one description per field, and what is derived from it ----------------

PARAMETER_CLASSES = [
    jc.Rail,
    jc.EulerTail,
    jc.ContinuousTrack,
    jc.DiscreteTrack,
    jc.MeasuredTrack,
    jc.Wheel,
    jc.Contact,
    jc.Ripple,
    jc.Model,
    jc.System,
]


@pytest.mark.parametrize("cls", PARAMETER_CLASSES, ids=lambda c: c.__name__)
def test_every_field_has_unit_range_and_meaning(cls):
    for name, info in P.fields_info(cls).items():
        assert info.doc.strip() and "\n" not in info.doc, name
        if info.kind == "param":
            assert info.unit and isinstance(info.range, P.Range), name
        elif info.kind == "option":
            assert len(info.choices) >= 2 and not info.unit, name
        else:
            assert info.kind == "group", name


@pytest.mark.parametrize("cls", PARAMETER_CLASSES, ids=lambda c: c.__name__)
def test_pytree_fields_follow_the_metadata(cls):
    """Params and groups are pytree children, options (and the static model group) are not."""
    values = {
        f.name: f"{'static' if info.is_static else 'leaf'}-{f.name}"
        for f, info in zip(dataclasses.fields(cls), P.fields_info(cls).values(), strict=False)
    }
    obj = cls(**values)
    children, treedef = jax.tree_util.tree_flatten(obj, is_leaf=lambda x: x is not obj)
    assert children == [v for v in values.values() if v.startswith("leaf-")]
    assert all(v in str(treedef) for v in values.values() if v.startswith("static-"))


def test_adding_a_field_is_one_line():
    @P.pytree_dataclass
    class Demo:
        """A demo group."""

        a: P.Scalar = P.param(unit="m", range="(0, inf)", doc="a length")
        b: P.Scalar = P.param(0.5, unit="-", range="[0, 1]", doc="a fraction")
        c: str = P.option("x", choices=("x", "y"), doc="a choice")

    d = Demo(a=2.0)
    assert jax.tree_util.tree_leaves(d) == [2.0, 0.5]
    assert jax.tree_util.tree_map(lambda v: 3 * v, d) == Demo(a=6.0, b=1.5, c="x")
    assert "b (-, [0, 1]): a fraction" in Demo.__doc__
    with pytest.raises(TypeError, match="no param/option/group metadata"):

        @P.pytree_dataclass
        class Bare:
            x: float = 1.0


def test_supported_tracks_share_a_base_but_stay_distinct():
    shared = [f.name for f in dataclasses.fields(P.SupportedTrack)]
    assert [f.name for f in dataclasses.fields(jc.ContinuousTrack)] == shared
    assert [f.name for f in dataclasses.fields(jc.DiscreteTrack)] == shared + ["position"]
    s = jc.load_preset("grassie_br_concrete")
    cont = jc.ContinuousTrack(**{k: v for k, v in s.track.__dict__.items() if k != "position"})
    assert isinstance(s.track, jc.DiscreteTrack) and not isinstance(s.track, jc.ContinuousTrack)
    assert isinstance(cont, jc.ContinuousTrack) and not isinstance(cont, jc.DiscreteTrack)
    assert isinstance(cont, P.SupportedTrack) and isinstance(s.track, P.SupportedTrack)
    assert cont != s.track


@pytest.mark.parametrize(
    "text,inside,outside",
    [
        ("(0, inf)", [1e-300, 1.0, 1e300], [0.0, -1.0, math.inf, math.nan]),
        ("[0, 0.5)", [0.0, 0.25, 0.4999], [0.5, -1e-12, math.nan]),
        ("[0, inf]", [0.0, 1.0, math.inf], [-1.0, -math.inf, math.nan]),
        ("(-inf, inf)", [-1e300, 0.0, 1e300], [-math.inf, math.inf, math.nan]),
    ],
)
def test_range_inclusivity_and_infinity(text, inside, outside):
    r = P.Range.parse(text)
    assert str(r) == text
    assert r.contains(np.array(inside)).all()
    assert not r.contains(np.array(outside)).any()


def test_ranges_are_derived_from_the_metadata():
    for path, (lo, hi, lo_in, hi_in, unit) in RANGES.items():
        info = P.PARAMETERS[path]
        assert (lo, hi, lo_in, hi_in, unit) == (
            info.range.lo,
            info.range.hi,
            info.range.lo_inclusive,
            info.range.hi_inclusive,
            info.unit,
        )
    assert RANGES["wheel.inertia"][:4] == (0.0, math.inf, True, True)
    assert RANGES["track.position"][4] == "m"
    assert P.PARAMETERS["model.lag"].choices == jc.LAG_OPTIONS


def test_option_errors_name_path_value_and_choices():
    s = jc.load_preset("grassie_br_concrete")
    for path, bad, needle in [
        ("track.layers", 3, "1, 2"),
        ("track.layers", True, "1, 2"),
        ("track.beam", "bernoulli", "euler, timoshenko"),
        ("model.transient", 1.0, "true, false"),
        ("model.lag", "front", "paper, none, trailing_edge"),
    ]:
        with pytest.raises(ParameterError) as err:
            jc.replace(s, {path: bad})
        assert str(err.value) == f"{path} = {bad!r} is not one of {needle}"
    assert type(s.track.layers) is int and s.track.layers == 2  # from the TOML file
    one = jc.replace(s, {"track.layers": 1.0}).track.layers  # --set gives a float
    assert type(one) is int and one == 1
    with pytest.raises(
        ParameterError,
        match=r"wheel.modal_damping = \[-0.1\] is outside the valid range "
        r"\[0, inf\) \(-\)",
    ):
        jc.replace(
            s,
            {
                "wheel.modal_damping": (-0.1,),
                "wheel.modal_frequencies_hz": (500.0,),
                "wheel.modal_masses": (10.0,),
            },
        )


def test_static_paths_are_the_options():
    s = jc.load_preset("grassie_br_concrete")
    every, dynamic = jc.parameter_paths(s), jc.parameter_paths(s, include_static=False)
    assert set(every) - set(dynamic) == {
        "track.beam",
        "track.layers",
        "model.lag",
        "model.transient",
        "model.creep",
        "model.creep_grid",
        "model.creep_pressure",
        "model.creep_patch",
        "model.friction_law",
        "model.wheel_rotation",
        "model.rail_longitudinal",
        "model.geometric_filter",
    }
    leaves = {
        ".".join(k.name for k in keys).replace("track.rail.", "rail.")
        for keys, _ in jax.tree_util.tree_flatten_with_path(s)[0]
    }
    assert leaves == {p for p in dynamic if np.size(jc.get(s, p))}  # empty wheel-mode tuples: no leaf


def test_validate_checks_every_group():
    s = jc.load_preset("grassie_br_concrete")
    for path, bad in [("track.pad_stiffness", 0.0), ("track.position", -0.1), ("rail.area", -1.0)]:
        broken = P.set_names(s, P.resolve_path(s, path), bad)
        with pytest.raises(ParameterError, match=path.replace(".", r"\.")):
            jc.validate(broken)


# --- the generated parameter reference -------------------------------------------------------------

DOCS_PAGE = Path(__file__).resolve().parents[1] / "docs" / "parameters.md"


def test_committed_parameter_tables_match_the_definitions():
    text = DOCS_PAGE.read_text(encoding="utf-8")
    start, stop = text.index(paramdocs.BEGIN), text.index(paramdocs.END) + len(paramdocs.END)
    assert text[start:stop] == paramdocs.generated_section(), (
        "docs/parameters.md is out of date: run python -m jaxcorr.paramdocs --write docs/parameters.md"
    )


def test_parameter_table_rows_and_reference_column():
    ref = jc.load_preset("afferrante2009")
    table = paramdocs.parameter_table(jc.Contact, ref, "ref").splitlines()
    assert table[0] == "| path | symbol | unit | valid range | default | kind | meaning | ref |"
    assert table[2:] and all(line.count("|") == 9 for line in table)
    row = next(line for line in table if line.startswith("| `contact.tractive_ratio` |"))
    assert "| `[0, 1)` | required | dynamic |" in row and row.endswith("| 0.1 |")
    every = paramdocs.parameter_table(ref).splitlines()
    assert [line.split(" | ")[0][3:-1] for line in every[2:]] == jc.parameter_paths(ref)
    assert "| 2.07e11 |" in next(line for line in every if "`rail.youngs_modulus`" in line)


# --- pytrees of every track model under jit, grad and vmap ------------------------------------------


def _systems_with_each_track():
    base = jc.load_preset("afferrante2009")
    discrete = jc.load_preset("grassie_br_concrete")
    cont = jc.ContinuousTrack(**{k: v for k, v in discrete.track.__dict__.items() if k != "position"})
    f = np.geomspace(100.0, 4000.0, 16)
    h = np.asarray(jc.receptance(cont, 2 * np.pi * f))
    measured = jc.MeasuredTrack(
        rail=cont.rail, frequencies_hz=tuple(f), real_part=tuple(h.real), imag_part=tuple(h.imag)
    )
    return {
        "euler_tail": base,
        "continuous": dataclasses.replace(discrete, track=cont),
        "discrete": discrete,
        "measured": jc.validate(dataclasses.replace(discrete, track=measured)),
    }


SPEED, WAVELENGTH = 30.0, 0.05  # 600 Hz, inside the measured table


def _re_w1(s):
    return jnp.real(jc.w1(s, SPEED, WAVELENGTH))


_VALUE_AND_GRAD_JIT = jax.jit(jax.value_and_grad(_re_w1))
_BATCHED_JIT = jax.jit(
    jax.vmap(lambda s, tau: _re_w1(jc.replace(s, {"contact.tractive_ratio": tau})), in_axes=(None, 0))
)


@pytest.mark.parametrize("kind", ["euler_tail", "continuous", "discrete", "measured"])
def test_every_track_model_under_jit_grad_and_vmap(kind):
    s = _systems_with_each_track()[kind]
    value, g = _VALUE_AND_GRAD_JIT(s)
    assert np.isfinite(float(value))
    assert type(g) is type(s) and type(g.track) is type(s.track)
    assert all(np.all(np.isfinite(x)) for x in jax.tree_util.tree_leaves(g))
    tau, h = s.contact.tractive_ratio, 1e-6
    taus = [tau + h, tau - h, 0.05, 0.3]
    batched = np.asarray(_BATCHED_JIT(s, jnp.array(taus)))
    assert float(g.contact.tractive_ratio) == pytest.approx((batched[0] - batched[1]) / (2 * h), rel=1e-6)
    singles = [float(_VALUE_AND_GRAD_JIT(jc.replace(s, {"contact.tractive_ratio": t}))[0]) for t in taus[2:]]
    np.testing.assert_allclose(batched[2:], singles, rtol=1e-12)

"""Objectives: exact worst growth (envelope gradient), traffic-weighted worst wavelength, positions,
the implicit-function derivative of lambda*, and the soft-minimum — each against an independent
evaluation (brute-force grids of jc.re_w1, central finite differences)."""

import jax
import numpy as np
import pytest

import jaxcorr as jc
from jaxcorr.objectives import Conditions, locate, soft_worst_growth, worst_growth, worst_wavelength

SPEEDS = np.linspace(20.0, 50.0, 4)
BAND = np.linspace(0.03, 0.12, 46)


@pytest.fixture(scope="module")
def paper():
    return jc.load_preset("afferrante2009")


def central(fun, system, path, rel=1e-5):
    p = float(jc.get(system, path))
    h = rel * abs(p)
    return (float(fun(jc.replace(system, {path: p + h}))) - float(fun(jc.replace(system, {path: p - h})))) / (
        2 * h
    )


def test_worst_growth_is_the_refined_map_minimum(paper):
    cond = Conditions(SPEEDS, BAND)
    assert float(worst_growth(paper, cond)) == pytest.approx(
        float(jc.worst_re_w1(paper, SPEEDS, BAND)), rel=1e-12
    )
    w = locate(paper, cond)
    fine = np.linspace(BAND[0], BAND[-1], 20001)
    brute = np.asarray(jc.re_w1(paper, SPEEDS[w.speed_index], fine))
    # the refined minimum is the true minimum of the worst speed's row, to grid round-off
    assert brute.min() >= w.value - 1e-9 * abs(w.value)
    assert w.value == pytest.approx(brute.min(), rel=1e-7)
    assert w.wavelength == pytest.approx(fine[np.argmin(brute)], abs=2 * (fine[1] - fine[0]))


@pytest.mark.parametrize(
    "path", ["contact.tractive_ratio", "wheel.inertia", "contact.normal_load", "rail.second_moment"]
)
def test_envelope_gradient_matches_finite_differences(paper, path):
    cond = Conditions(SPEEDS, BAND)
    grad = jc.get(jax.grad(lambda s: worst_growth(s, cond))(paper), path)
    assert float(grad) == pytest.approx(central(lambda s: worst_growth(s, cond), paper, path), rel=1e-6)


def test_forward_and_reverse_mode_agree(paper):
    cond = Conditions(SPEEDS, BAND)

    def g(tau):
        return worst_growth(jc.replace(paper, {"contact.tractive_ratio": tau}), cond)

    assert float(jax.jacfwd(g)(0.5)) == pytest.approx(float(jax.jacrev(g)(0.5)), rel=1e-12)


def test_traffic_weighted_objective_is_the_worst_rail_wavelength(paper):
    weights = np.array([1.0, 3.0, 2.0, 0.5])
    cond = Conditions(SPEEDS, BAND, weights=weights)
    fine = np.linspace(BAND[0], BAND[-1], 20001)
    c = weights / SPEEDS / np.sum(weights / SPEEDS)
    brute = sum(ci * np.asarray(jc.re_w1(paper, v, fine)) for ci, v in zip(c, SPEEDS, strict=False))
    g = float(worst_growth(paper, cond))
    assert g == pytest.approx(brute.min(), rel=1e-7)
    assert brute.min() >= g - 1e-9 * abs(g)
    assert locate(paper, cond).speed_index == -1
    grad = jc.get(jax.grad(lambda s: worst_growth(s, cond))(paper), "contact.tractive_ratio")
    assert float(grad) == pytest.approx(
        central(lambda s: worst_growth(s, cond), paper, "contact.tractive_ratio"), rel=1e-6
    )


@pytest.mark.slow  # two more programs for one speed; the weighted objective is checked above
def test_one_weighted_speed_is_that_speeds_worst_growth(paper):
    one = Conditions(SPEEDS[:1], BAND, weights=[7.0])
    assert float(worst_growth(paper, one)) == pytest.approx(
        float(worst_growth(paper, Conditions(SPEEDS[:1], BAND))), rel=1e-12
    )


# the weighted case compiles the implicit derivative once more; the plain case is in the default run
@pytest.mark.parametrize("weights", [None, pytest.param([1, 2, 3, 4], marks=pytest.mark.slow)])
def test_wavelength_gradient_is_the_implicit_function_derivative(paper, weights):
    cond = Conditions(SPEEDS, BAND, weights=weights)
    for path in ("contact.tractive_ratio", "wheel.mass"):
        grad = float(jc.get(jax.grad(lambda s: worst_wavelength(s, cond))(paper), path))
        fd = central(lambda s: locate(s, cond).wavelength, paper, path, rel=1e-4)
        assert grad == pytest.approx(fd, rel=1e-4)
        assert grad != 0.0
    assert float(worst_wavelength(paper, cond)) == pytest.approx(locate(paper, cond).wavelength, rel=1e-12)


def test_wavelength_gradient_on_a_discrete_track_by_central_differences_in_lambda():
    """On the costly track models the implicit-function derivative takes its lambda-derivatives by
    five-point central differences (of f and of its exact parameter derivative): it agrees with central
    differences of the located wavelength (the shapes of notebooks 02 and 03, whose programs the docs
    build has compiled in a full run)."""
    s = jc.load_preset("grassie_br_concrete")
    cond = Conditions(np.linspace(15.0, 40.0, 6), np.linspace(0.03, 0.30, 91))
    grad = jax.grad(lambda x: worst_wavelength(x, cond))(s)
    for path in ("track.pad_stiffness", "contact.tractive_ratio"):
        fd = central(lambda x: locate(x, cond).wavelength, s, path, rel=1e-4)
        assert float(jc.get(grad, path)) == pytest.approx(fd, rel=1e-6)
        assert float(jc.get(grad, path)) != 0.0


@pytest.mark.slow  # the exact rule compiles the discrete track's mixed second derivative (~15 s)
def test_implicit_derivative_by_differences_matches_automatic_differentiation():
    from jaxcorr import _worst

    s = jc.load_preset("grassie_br_concrete")
    speeds, band = np.linspace(15.0, 40.0, 6), np.linspace(0.03, 0.30, 91)
    p = _worst.locate(s, speeds, None, band)

    def minimiser(by_differences):
        return jax.jit(
            jax.grad(
                lambda x: _worst.implicit_minimiser(
                    _worst.weighted_re_w1,
                    by_differences,
                    (x, speeds, p.coeffs),
                    p.wavelength,
                    p.interior,
                    p.width,
                )
            )
        )(s)

    by_differences, exact = minimiser(True), minimiser(False)
    for path in ("track.pad_stiffness", "track.pad_damping", "contact.tractive_ratio", "wheel.mass"):
        assert float(jc.get(by_differences, path)) == pytest.approx(float(jc.get(exact, path)), rel=1e-7)


def test_positions_take_the_worst_and_its_gradient():
    s = jc.load_preset("grassie_br_concrete")
    # the conditions of notebooks 02 and 03: in a full run the docs build, which starts first, has compiled
    # this discrete track's objective, its location and its gradient for these shapes already
    speeds, band = np.linspace(15.0, 40.0, 6), np.linspace(0.03, 0.30, 91)
    cond = Conditions(speeds, band, positions=[0.0, 0.35])
    each = [
        float(worst_growth(jc.replace(s, {"track.position": p}), Conditions(speeds, band)))
        for p in (0.0, 0.35)
    ]
    assert float(worst_growth(s, cond)) == pytest.approx(min(each), rel=1e-12)
    path = "track.pad_stiffness"
    grad = float(jc.get(jax.grad(lambda x: worst_growth(x, cond))(s), path))
    assert grad == pytest.approx(central(lambda x: worst_growth(x, cond), s, path), rel=1e-5)


def test_soft_minimum_bounds_limit_and_gradient(paper):
    cond = Conditions(SPEEDS, BAND)
    grid = np.asarray(jc.re_w1(paper, SPEEDS[:, None], BAND[None, :]))
    n = grid.size
    for t in (1.0, 0.1, 0.01):
        g_t = float(soft_worst_growth(paper, cond, t))
        assert grid.min() <= g_t <= grid.min() + t * np.log(n) + 1e-12
    assert float(soft_worst_growth(paper, cond, 1e-3)) == pytest.approx(grid.min(), abs=1e-3 * np.log(n))
    fun = lambda s: soft_worst_growth(s, cond, 0.5)  # noqa: E731
    grad = float(jc.get(jax.grad(fun)(paper), "contact.tractive_ratio"))
    assert grad == pytest.approx(central(fun, paper, "contact.tractive_ratio"), rel=1e-6)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"weights": [1.0, 2.0]}, "weights"),
        ({"weights": [1.0, -1.0, 1.0, 1.0]}, "weights"),
        ({"positions": [-0.1]}, "positions"),
    ],
)
def test_bad_conditions_are_refused(kwargs, match):
    with pytest.raises(ValueError, match=match):
        Conditions(SPEEDS, BAND, **kwargs)


def test_positions_need_a_discrete_track_within_a_bay(paper):
    with pytest.raises(ValueError, match="discrete track"):
        worst_growth(paper, Conditions(SPEEDS, BAND, positions=[0.0]))
    s = jc.load_preset("grassie_br_concrete")
    with pytest.raises(ValueError, match="track.spacing"):
        worst_growth(s, Conditions(SPEEDS, BAND, positions=[0.8]))
    with pytest.raises(ValueError, match="temperature"):
        soft_worst_growth(paper, Conditions(SPEEDS, BAND), 0.0)


def test_calls_with_new_values_and_their_gradients_reuse_one_trace(paper, monkeypatch):
    """The engine is traced once per (shapes, model options): a second call with new parameter values,
    and jax.grad / jax.jacfwd of it, run the cached programs without tracing the Python code again."""
    from jaxcorr import _worst

    traces = []

    def counted(fun):
        def wrapper(*args, **kwargs):
            traces.append(fun.__name__)
            return fun(*args, **kwargs)

        return wrapper

    monkeypatch.setattr(_worst, "refine", counted(_worst.refine))
    monkeypatch.setattr(_worst, "weighted_re_w1", counted(_worst.weighted_re_w1))
    cond = Conditions(np.linspace(21.0, 41.0, 3), np.linspace(0.031, 0.119, 17))  # shapes used only here
    value = float(worst_growth(paper, cond))
    grad = jax.grad(worst_growth)(paper, cond)
    after_first = len(traces)
    assert after_first > 0
    for tau in (0.3, 0.45):
        s = jc.replace(paper, {"contact.tractive_ratio": tau})
        assert float(worst_growth(s, cond)) != value
        assert float(jax.grad(worst_growth)(s, cond).wheel.mass) != float(grad.wheel.mass)
    assert len(traces) == after_first
    # the value alone and the value inside the gradient come from the same trace (and from two compiled
    # programs, the located value and the value-and-gradient: equal to round-off)
    assert float(jax.value_and_grad(worst_growth)(paper, cond)[0]) == pytest.approx(value, rel=1e-14, abs=0)
    assert len(traces) == after_first

"""The stability-margin constraint of the optimiser: a falling-friction design whose wear-driven growth
falls as the friction falls more steeply (a larger Polach B) would drift into self-excitation; with the
constraint it stops at a stable design."""

import jax
import numpy as np
import pytest

import jaxcorr as jc
from jaxcorr import optimisation, stability
from jaxcorr.objectives import Conditions, worst_growth

SPEEDS = np.array([20.0, 30.0])


@pytest.fixture(scope="module")
def system():
    return jc.replace(
        jc.load_preset("afferrante2009"),
        {
            "model.friction_law": "polach",
            "contact.friction_decay": 1.0,
            "model.wheel_rotation": "torsion",
            "wheel.axle_torsional_stiffness": 4e6,
            "wheel.axle_torsional_damping": 421.6,
            "contact.tractive_ratio": 0.97,
        },
    )


def test_constraint_value_and_gradient(system):
    c = optimisation.minimum_stability_margin(SPEEDS, minimum=5.0, scale=10.0)
    expected = (min(float(stability.margin(system, v)) for v in SPEEDS) - 5.0) / 10.0
    np.testing.assert_allclose(float(c(system)), expected, rtol=1e-12)

    @jax.jit
    def f(b):
        return c(jc.replace(system, {"contact.friction_decay": b}))

    h = 1e-4
    fd = (float(f(1.0 + h)) - float(f(1.0 - h))) / (2 * h)
    np.testing.assert_allclose(float(jax.jit(jax.grad(f))(1.0)), fd, rtol=1e-6)
    with pytest.raises(ValueError, match="speeds"):
        optimisation.minimum_stability_margin([-1.0])
    with pytest.raises(ValueError, match="scale"):
        optimisation.minimum_stability_margin(SPEEDS, scale=0.0)


def test_the_wear_objective_alone_drifts_into_self_excitation(system):
    """Short version of the optimisation below: the growth's gradient pushes B up, and B's upper bound
    is self-excited."""
    cond = Conditions(speeds=SPEEDS, wavelengths=np.linspace(0.02, 0.2, 40))
    grad_b = jax.grad(lambda b: worst_growth(jc.replace(system, {"contact.friction_decay": b}), cond))(1.0)
    assert float(grad_b) > 0
    top = jc.replace(system, {"contact.friction_decay": 8.0})
    assert min(float(stability.margin(top, v)) for v in SPEEDS) < 0


def test_optimiser_with_the_constraint_stays_stable(system):
    cond = Conditions(speeds=SPEEDS, wavelengths=np.linspace(0.02, 0.2, 40))
    res = optimisation.optimise(
        system,
        cond,
        {"contact.friction_decay": (0.3, 8.0)},
        constraints=[optimisation.minimum_stability_margin(SPEEDS, 0.0, 10.0)],
        max_iter=40,
        learning_rate=0.2,
        progress=False,
    )
    b = res.parameters["contact.friction_decay"]
    assert res.feasible and 1.0 < b < 8.0
    assert min(float(stability.margin(res.system, v)) for v in SPEEDS) > -1e-6 * 10
    assert res.value > float(worst_growth(system, cond))

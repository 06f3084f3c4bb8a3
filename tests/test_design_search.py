"""The search of a design study (jaxcorr.design_search): L-BFGS and Adam with exact gradients find a known
optimum on a constraint, keep the best feasible design, honour the iteration and time budgets."""

import numpy as np
import pytest

import jaxcorr as jc
from jaxcorr import design_search as dsr
from jaxcorr import design_study as ds
from jaxcorr.objectives import Conditions

COND = Conditions(np.linspace(20.0, 50.0, 4), np.linspace(0.03, 0.12, 46))


@pytest.fixture(scope="module")
def study():
    # on this preset the growth falls with the tractive ratio: the optimum is the traction constraint
    base = jc.replace(jc.load_preset("afferrante2009"), {"contact.tractive_ratio": 0.5})
    variables = (ds.Variable("contact.tractive_ratio", None, 0.1, 0.6, "-", "box"),)
    return ds.build_study(base, variables, COND, deflection_limit=None, min_tractive_ratio=0.3)


@pytest.mark.parametrize("method, iterations", [("lbfgs", 25), ("adam", 60)])
def test_search_reaches_the_traction_constraint(study, method, iterations):
    res = dsr.search(study, method, iterations=iterations, learning_rate=0.3, progress=False)
    tau = float(res.values[0])
    # the penalty 100 c^2 lets tau sit a little below 0.3, never above 0.3 + a step's worth
    assert 0.295 <= tau <= 0.31, tau
    assert res.g > -study.scale  # slower growth than at the start
    assert res.g == pytest.approx(float(jc.worst_growth(res.system, COND)), rel=1e-12)
    h = res.history
    assert len(h["loss"]) == res.evaluations >= res.iterations
    assert res.iterations <= iterations
    np.testing.assert_array_equal(h["contact.tractive_ratio"][0], ds.to_values(study.variables, study.u0)[0])
    feasible = h["violation"] <= 1e-12
    if res.feasible:
        assert res.loss == pytest.approx(h["loss"][feasible].min(), rel=1e-12)
    assert abs(ds.constraint_values(study, res.u)["traction"]) < 2e-2  # the constraint binds
    assert np.all(np.diff(h["t_s"]) >= 0)


def test_budgets_and_bad_arguments(study):
    res = dsr.search(study, "adam", iterations=3, progress=False)
    assert res.iterations == res.evaluations == 3
    quick = dsr.search(study, "adam", iterations=10_000, time_budget_s=0.2, progress=False)
    assert 1 <= quick.evaluations < 10_000 and quick.elapsed_s < 5
    for kwargs, match in (
        ({"method": "bfgs"}, "method"),
        ({"iterations": 0}, "iterations"),
        ({"time_budget_s": -1.0}, "time_budget_s"),
        ({"learning_rate": 0.0}, "learning_rate"),
        ({"u0": np.zeros(2)}, "u0"),
    ):
        with pytest.raises(ValueError, match=match):
            dsr.search(study, **kwargs, progress=False)

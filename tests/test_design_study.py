"""The 31-parameter design study (jaxcorr.design_study) and the core of its optimiser benchmark."""

import importlib.util
import os

import jax
import numpy as np
import pytest

from jaxcorr import design_study as ds
from jaxcorr.optimisation import rail_deflection
from jaxcorr.params import ParameterError

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


@pytest.fixture(scope="module")
def study():
    return ds.make_study(stability_speeds=ds.conditions().speeds)


@pytest.fixture(scope="module")
def exact(study):
    return ds.loss_and_grad(study, study.u0)


def test_study_has_31_distinct_parameters_each_with_a_nonzero_gradient(study, exact):
    assert study.size == len(ds.VARIABLES) >= 30
    names = [v.name for v in study.variables]
    assert len(set(names)) == len(names)
    _, grad, g, violation = exact
    assert g == pytest.approx(-study.scale)  # the start design's g scales the loss
    assert violation == 0.0  # the start design is feasible
    assert grad.shape == (study.size,)
    assert np.all(np.isfinite(grad))
    zero = [n for n, d in zip(names, grad, strict=True) if d == 0.0]
    assert not zero, f"parameters that do not enter the objective: {zero}"


def test_transform_round_trips_and_respects_bounds(study):
    variables = study.variables
    lo = np.array([v.lo for v in variables])
    hi = np.array([v.hi for v in variables])
    rng = np.random.default_rng(0)
    for u in (rng.normal(0, 3, study.size), np.full(study.size, 30.0), np.full(study.size, -30.0)):
        p = ds.to_values(variables, u)
        assert np.all(p >= lo) and np.all(p <= hi)
    u = rng.normal(0, 2, study.size)
    np.testing.assert_allclose(ds.to_u(variables, ds.to_values(variables, u)), u, rtol=1e-9, atol=1e-9)
    # the slope of the map against central differences
    h = 1e-6
    slopes = (ds.to_values(variables, u + h) - ds.to_values(variables, u - h)) / (2 * h)
    np.testing.assert_allclose(ds.value_slopes(variables, u), slopes, rtol=1e-6)
    # log-logistic for positive bounds, box-logistic where the bound is 0 (loss factors)
    assert {v.name for v in variables if not v.log} == {"track.pad_loss_factor", "track.ballast_loss_factor"}
    with pytest.raises(ValueError, match="track.spacing"):
        ds.to_u(variables, np.where([v.name == "track.spacing" for v in variables], 0.9, (lo + hi) / 2))


def test_start_design_is_the_preset_inside_the_bounds(study):
    values = ds.to_values(study.variables, study.u0)
    by_name = dict(zip([v.name for v in study.variables], values, strict=True))
    assert by_name["track.pad_stiffness"] == pytest.approx(12.07e6)  # the preset's Cologne Egg fastener
    assert by_name["wheel.modal_frequencies_hz[2]"] == pytest.approx(355.1)
    assert by_name["track.pad_loss_factor"] == pytest.approx(0.05 * 0.3)  # 0 moved off the flat end
    system = ds.system_at(study.base, study.variables, values)
    assert system.model.wheel_rotation == "torsion"


def test_gradient_equals_central_differences(study, exact):
    _, grad, _, _ = exact
    names = [v.name for v in study.variables]
    picks = [
        "track.pad_stiffness",
        "wheel.inertia",
        "wheel.modal_frequencies_hz[2]",
        "wheel.axle_torsional_damping",
        "contact.tractive_ratio",
    ]
    h = 1e-5
    for name in picks:
        i = names.index(name)
        e = np.zeros(study.size)
        e[i] = h
        fd = (ds.loss(study, study.u0 + e)[0] - ds.loss(study, study.u0 - e)[0]) / (2 * h)
        assert grad[i] == pytest.approx(fd, rel=1e-5), name


def test_elasticities_chain_to_the_loss_gradient(study, exact):
    g, grad_p, elasticity = ds.elasticities(study, study.u0)
    assert g == pytest.approx(-study.scale, rel=1e-12)
    # feasible start: dL/du = -(dg/dp)(dp/du) / |g0|
    expected = -grad_p * ds.value_slopes(study.variables, study.u0) / study.scale
    np.testing.assert_allclose(exact[1], expected, rtol=1e-10, atol=1e-14)
    values = ds.to_values(study.variables, study.u0)
    np.testing.assert_allclose(elasticity, values * grad_p / g, rtol=1e-12)


def test_constraints_evaluate_and_penalise(study):
    system = study.base
    deflection = float(rail_deflection(system))
    assert 0 < deflection < ds.DEFLECTION_LIMIT
    c = [float(f(system)) for f in study.constraints]
    assert len(c) == 2 and all(x > 0 for x in c)  # deflection margin and stability margin
    # the softest pads break the deflection limit: the loss carries the penalty
    names = [v.name for v in study.variables]
    u = np.array(study.u0)
    u[names.index("track.pad_stiffness")] = -8.0
    _, g, violation = ds.loss(study, u)
    assert violation > 0
    soft = ds.system_at(study.base, study.variables, ds.to_values(study.variables, u))
    assert float(rail_deflection(soft)) > ds.DEFLECTION_LIMIT


def test_subsets_and_bad_sizes():
    small = ds.make_study(5)
    assert small.size == 5 and [v.name for v in small.variables] == [v.name for v in ds.VARIABLES[:5]]
    assert len(small.constraints) == 1
    for n in (0, 32, 2.5):
        with pytest.raises(ValueError, match="n = "):
            ds.make_study(n)


def test_bad_variable_is_refused():
    base = ds.make_study(1).base
    with pytest.raises(ParameterError, match="index"):
        ds.check_variables(base, (ds.Variable("wheel.mass", 0, 500.0, 900.0, "kg"),))
    with pytest.raises(ParameterError, match="bounds"):
        ds.check_variables(base, (ds.Variable("wheel.mass", None, 900.0, 500.0, "kg"),))


def _bench():
    path = os.path.join(ROOT, "benchmarks", "bench_design_scale.py")
    spec = importlib.util.spec_from_file_location("bench_design_scale", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_benchmark_core_on_a_tiny_configuration(study, tmp_path):
    jax.config.update("jax_enable_x64", True)
    bench = _bench()
    small = ds.make_study(3, stability_speeds=ds.conditions().speeds)
    bench.warm_up(small, small.u0)
    for name in ("lbfgs_exact", "lbfgs_fd", "adam_exact", "nelder_mead"):
        rec = bench.run_one(small, name, small.u0, 0.5, 0)
        assert rec.evaluations > 0, name
        assert rec.best >= -small.scale - 1e-12, name  # the start is feasible: never worse than g0
        times = [t for t, _ in rec.trace]
        assert times == sorted(times)
    # the speed-up of two best-so-far traces
    s, t_fd, t_exact = bench.speedup([(0.0, -np.inf), (2.0, -1.0)], [(0.0, -np.inf), (0.5, -1.0)])
    assert (s, t_fd, t_exact) == (4.0, 2.0, 0.5)
    assert bench.time_to_reach([(0.0, -2.0)], -1.0) == np.inf
    summary = [
        {"n": 3, "seed": 0, "optimiser": o, "g0_w": -1.0, "best_g_w": -0.9, "evaluations": 1, "t_best_s": 0.1}
        for o in bench.OPTIMISERS
    ]
    traces = [(3, 0, o, 0.1, -0.9) for o in bench.OPTIMISERS]
    bench.write_outputs(str(tmp_path), summary, traces, {"sizes": (3,), "seeds": 1, "budget_s": 0.5})
    assert {p.name for p in tmp_path.iterdir()} == {
        "design_scale.png",
        "design_scale_summary.csv",
        "design_scale_traces.csv",
    }


def test_benchmark_race_and_reports_on_a_tiny_configuration(study, tmp_path, capsys):
    pytest.importorskip("cma", reason="CMA-ES is in the bench extra: pip install -e .[bench]")
    jax.config.update("jax_enable_x64", True)
    bench = _bench()
    config = {
        "sizes": (2, 3),
        "budget_s": 0.3,
        "seeds": 1,
        "small": ("lbfgs_exact", "lbfgs_fd"),
        "small_seeds": 1,
    }
    summary, traces, largest = bench.race(config, log=lambda line: None)
    assert [(r["n"], r["optimiser"]) for r in summary] == [(2, "lbfgs_exact"), (2, "lbfgs_fd")] + [
        (3, o) for o in bench.OPTIMISERS
    ]
    assert all(r["evaluations"] > 0 for r in summary)
    assert "speedup_lbfgs" in summary[1] and "speedup_adam" in summary[-1]
    bench.report_reach(largest)
    bench.report_design(largest)
    out = capsys.readouterr().out
    assert "cma_es" in out and "best design:" in out and "track.pad_damping" in out
    bench.write_outputs(str(tmp_path), summary, traces, config)
    with open(tmp_path / "design_scale_summary.csv") as f:
        assert len(f.readlines()) == 1 + len(summary)

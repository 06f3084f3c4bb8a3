"""No NaN in the valid domain: W1 and its gradient with respect to the whole System pytree are finite
for random valid systems (tests/random_systems.py: every dynamic parameter drawn from its documented
valid range, its included ends among the draws) of every creep law, every friction law and every track
model, each at random speeds and wavelengths of the domain of its law.

One compiled program per law evaluates the whole batch (jax.vmap over the stacked System). The default
run draws 1000 systems of three laws whose programs compile in seconds; the slow run 10^4 of every law.
The FASTSIM laws run on their smallest grid (model.creep_grid = 8): the same program as on the finer
grids, at a fraction of the cost (the transient FASTSIM's table still costs 33 transient linearisations
per system)."""

import time

import jax
import jax.numpy as jnp
import numpy as np
import pytest
import random_systems

import jaxcorr as jc
from jaxcorr import contact
from jaxcorr.creep.transient_law import ZETA_MAX

POINTS = 4
"""(speed, wavelength) points per system."""
SPEED_RANGE = (0.5, 150.0)  # m/s, log-uniform
WAVELENGTH_RANGE = (1e-3, 10.0)  # m, log-uniform

# (id, track model, model options, keyword arguments of random_systems.systems)
LAWS = [
    ("carter", "euler_tail", {"creep": "carter"}, {}),
    ("carter-steady-no-lag", "euler_tail", {"creep": "carter", "transient": False, "lag": "none"}, {}),
    ("carter-trailing-edge", "euler_tail", {"creep": "carter", "lag": "trailing_edge"}, {}),
    ("fastsim", "euler_tail", {"creep": "fastsim", "creep_grid": 8}, {}),
    ("transient_fastsim", "euler_tail", {"creep": "transient_fastsim", "creep_grid": 8}, {}),
    ("polach", "euler_tail", {"friction_law": "polach"}, {}),
    ("constant-friction-torsion", "euler_tail", {"wheel_rotation": "torsion"}, {}),
    ("continuous-timoshenko", "continuous", {}, {"wheel_modes": 2}),
    ("continuous-euler-1-layer", "continuous", {}, {"beam": "euler", "layers": 1}),
    ("discrete-timoshenko", "discrete", {}, {}),
    ("discrete-euler-1-layer", "discrete", {}, {"beam": "euler", "layers": 1}),
    ("measured", "measured", {}, {}),
    ("discrete-euler-surface", "discrete", {"rail_longitudinal": "surface"}, {"beam": "euler", "layers": 1}),
    ("continuous-timoshenko-surface", "continuous", {"rail_longitudinal": "surface"}, {}),
]


def _points(system, n, seed):
    """Speeds and wavelengths (n, POINTS) inside each system's domain: log-uniform speeds; wavelengths
    log-uniform, or at zeta <= ZETA_MAX for the tabulated transient FASTSIM, or at frequencies inside a
    measured table."""
    rng = np.random.default_rng(seed + 1)
    v = np.exp(rng.uniform(*np.log(SPEED_RANGE), (n, POINTS)))
    lam = np.exp(rng.uniform(*np.log(WAVELENGTH_RANGE), (n, POINTS)))
    if system.model.creep == "transient_fastsim":
        a0 = np.asarray(jax.vmap(lambda s: contact.geometry(s).a0)(system))[:, None]
        lam = np.maximum(lam, 4 * np.pi * a0 / ZETA_MAX)
    if isinstance(system.track, jc.MeasuredTrack):
        f = np.stack(system.track.frequencies_hz, axis=-1)
        lo, hi = np.log(f[:, :1]), np.log(f[:, -1:])
        lam = v / np.exp(lo + (hi - lo) * rng.random((n, POINTS)))
    return v, lam


def _value_and_gradient(s, v, lam):
    w = jc.w1(s, v, lam)
    return w, jax.grad(lambda s: jnp.sum(jnp.real(jc.w1(s, v, lam))))(s)


_BATCH = jax.jit(jax.vmap(_value_and_gradient))


def _non_finite(system, v, lam):
    """Indices of the systems whose W1 or gradient has a NaN or infinity anywhere."""
    w, g = _BATCH(system, jnp.asarray(v), jnp.asarray(lam))
    bad = ~np.all(np.isfinite(np.asarray(w)), axis=-1)
    for leaf in jax.tree_util.tree_leaves(g):
        bad |= ~np.isfinite(np.asarray(leaf))
    return np.flatnonzero(bad)


def _check(law, n, seed):
    _, kind, options, kwargs = law
    system = random_systems.systems(n, seed, kind, **kwargs, **options)
    v, lam = _points(system, n, seed)
    start = time.perf_counter()
    bad = _non_finite(system, v, lam)
    elapsed = time.perf_counter() - start
    if bad.size:
        k = int(bad[0])
        pytest.fail(
            f"{law[0]}: {bad.size} of {n} systems give a NaN or infinity in W1 or its gradient; the first: "
            f"{random_systems.one(system, k)} at speeds {v[k]} m/s, wavelengths {lam[k]} m"
        )
    return elapsed


def test_the_draws_are_valid_and_reach_the_included_ends():
    s = random_systems.systems(400, 0, "discrete", wheel_modes=2, friction_law="polach")
    for k in range(0, 400, 37):
        random_systems.one(s, k)  # validate: raises ParameterError outside a range
    assert np.any(np.asarray(s.wheel.inertia) == 0) and np.any(np.isinf(s.wheel.inertia))
    assert np.any(np.asarray(s.contact.tractive_ratio) == 0)
    assert np.any(np.asarray(s.track.ballast_damping) == 0)
    assert np.all(np.asarray(s.track.position) < np.asarray(s.track.spacing))
    m = random_systems.systems(50, 1, "measured")
    random_systems.one(m, 3)
    f = np.stack(m.track.frequencies_hz, axis=-1)
    assert np.all(np.diff(f, axis=-1) > 0)


# the default run: one law of each kind whose program compiles in seconds (a creep law, a friction law,
# a track with supports); every law, these included, runs 10^4 systems in the slow run (the FASTSIM laws,
# the Timoshenko rail on supports and the trailing-edge lag take 10-140 s to compile)
DEFAULT = (
    "carter",
    "polach",
    "discrete-euler-1-layer",
    "discrete-euler-surface",
)


@pytest.mark.parametrize("law", [law for law in LAWS if law[0] in DEFAULT], ids=lambda law: law[0])
def test_no_nan_over_random_valid_systems(law):
    _check(law, 1000, seed=2026)


@pytest.mark.slow
@pytest.mark.parametrize("law", LAWS, ids=lambda law: law[0])
def test_no_nan_over_ten_thousand_random_valid_systems(law):
    elapsed = _check(law, 10_000, seed=7)
    print(f"{law[0]}: 10000 systems, 0 non-finite, {elapsed:.1f} s")

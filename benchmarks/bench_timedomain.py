"""Benchmark: one time-domain pass over 30 sleeper bays at 30 m/s with a step resolving 5 kHz.

Run from the repository root:  python benchmarks/bench_timedomain.py   (add --quick for a smoke run)

Measured in one process, float64, on the BR discrete track (preset grassie_br_concrete, Table 1 wheel,
tau = 0.5) with a 50 mm, 10 um ripple:
  * jaxcorr.timedomain.simulate (RK4 in a checkpointed lax.scan, jitted), median of repeats after
    compilation, and its compilation time;
  * the straightforward NumPy time-stepping loop of the same model (tests/timedomain_reference.py:
    the same RK4 on the dense matrices, one Python iteration per step), median of 3 on the same pass;
  * their agreement (max difference of the contact force, relative to P0);
  * the reverse-mode gradient of the pass's mean-square wear with respect to the pad stiffness and the
    wheel inertia, as a multiple of one forward pass;
  * with --ablation: the pass with each ingredient of the discrete-track step swapped out (per-sleeper
    coordinates; the fold as a scatter; the fold as dense products), the gradient with a custom_vjp
    fold, and XLA's flop count of one derivative evaluation (the flop floor of RESULTS.md).
  * with --laws (instead of all the above): the same pass with each creep law (carter,
    johnson_vermeulen, fastsim, transient_fastsim), median of repeats after compilation, as ratios to
    the carter pass of the same run; --bays N sets the pass length (default 30, --quick 3).
"""

import argparse
import dataclasses
import json
import os
import sys
import time

import jax

jax.config.update("jax_enable_x64", True)
import jax.numpy as jnp  # noqa: E402
import numpy as np  # noqa: E402
from jax.flatten_util import ravel_pytree  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tests"))
sys.path.insert(0, ROOT)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from timedomain_reference import simulate_numpy  # noqa: E402
from timing import median_time  # noqa: E402

import jaxcorr as jc  # noqa: E402
from jaxcorr.timedomain import contact as tc  # noqa: E402
from jaxcorr.timedomain import integrate as ig  # noqa: E402
from jaxcorr.timedomain import track as trk  # noqa: E402
from jaxcorr.timedomain import wear  # noqa: E402
from jaxcorr.timedomain.validate import smeared  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--json")
    ap.add_argument(
        "--ablation",
        action="store_true",
        help="also time the pass with each ingredient of the discrete-track step swapped out",
    )
    ap.add_argument("--laws", action="store_true", help="only the pass with each creep law")
    ap.add_argument("--bays", type=int, help="sleeper bays of the pass")
    a = ap.parse_args()
    bays, reps = (3, 2) if a.quick else (30, 5)
    bays = a.bays or bays
    system = jc.load_preset("grassie_br_concrete")
    if a.laws:
        res = creep_laws(system, bays, reps)
        if a.json:
            with open(a.json, "w", encoding="utf-8") as fh:
                json.dump(res, fh, indent=1)
        return res
    plan = ig.make_plan(system, 30.0, bays * 0.7, f_max_hz=5000.0)
    x = plan.profile_positions()
    profile = jnp.asarray(10e-6 * np.cos(2 * np.pi * x / 0.05))
    res = {
        "bays": bays,
        "speed_m_s": 30.0,
        "dt_s": plan.dt,
        "steps": plan.n_steps,
        "rail_modes": plan.n_modes,
        "sleepers": plan.n_supports,
        "rail_length_m": plan.length,
    }
    print(
        f"pass over {bays} bays: {plan.n_steps} steps of {plan.dt * 1e6:.3g} us, {plan.n_modes} rail "
        f"modes, {plan.n_supports} sleepers, rail {plan.length:.3g} m",
        flush=True,
    )

    t0 = time.perf_counter()
    rec = ig.simulate(system, plan, profile)
    rec.normal_force.block_until_ready()
    res["jax_first_call_s"] = time.perf_counter() - t0
    res["jax_s"] = median_time(
        lambda: ig.simulate(system, plan, profile).normal_force.block_until_ready(), reps
    )
    print(
        f"jax: {res['jax_s']:.3f} s per pass (first call incl. compilation {res['jax_first_call_s']:.1f} s)",
        flush=True,
    )

    ref = {}
    res["numpy_s"] = median_time(
        lambda: ref.update(simulate_numpy(system, plan, np.asarray(profile))), 1 if a.quick else 2
    )
    res["speedup"] = res["numpy_s"] / res["jax_s"]
    res["max_diff_over_p0"] = float(np.max(np.abs(np.asarray(rec.normal_force) - ref["normal_force"])) / 50e3)
    print(
        f"numpy loop: {res['numpy_s']:.2f} s -> jax {res['speedup']:.1f}x faster; "
        f"max |dP|/P0 = {res['max_diff_over_p0']:.2e}",
        flush=True,
    )

    # the same pass on the smeared (continuous) equivalent of the track: no pad coupling between modes
    smooth = dataclasses.replace(system, track=smeared(system.track))
    plan_c = ig.make_plan(smooth, 30.0, bays * 0.7, f_max_hz=5000.0)
    prof_c = jnp.asarray(10e-6 * np.cos(2 * np.pi * plan_c.profile_positions() / 0.05))
    res["continuous_jax_s"] = median_time(
        lambda: ig.simulate(smooth, plan_c, prof_c).normal_force.block_until_ready(), reps
    )
    res["continuous_numpy_s"] = median_time(lambda: simulate_numpy(smooth, plan_c, np.asarray(prof_c)), 1)
    res["continuous_speedup"] = res["continuous_numpy_s"] / res["continuous_jax_s"]
    print(
        f"continuous equivalent ({plan_c.n_modes} modes): jax {res['continuous_jax_s']:.3f} s, numpy "
        f"{res['continuous_numpy_s']:.2f} s -> {res['continuous_speedup']:.1f}x",
        flush=True,
    )

    wgt = wear.window_weights(plan, plan.positions())

    def objective(pad, inertia):
        s = jc.replace(system, {"track.pad_stiffness": pad, "wheel.inertia": inertia})
        depth = wear.wear_depth(s, plan, ig.simulate(s, plan, profile))
        mean = jnp.sum(depth * wgt) / jnp.sum(wgt)
        return jnp.sum(((depth - mean) * wgt) ** 2) / jnp.sum(wgt)

    grad = jax.jit(jax.grad(objective, argnums=(0, 1)))
    t0 = time.perf_counter()
    jax.block_until_ready(grad(280e6, 27.77))
    res["grad_first_call_s"] = time.perf_counter() - t0
    res["grad_s"] = median_time(lambda: jax.block_until_ready(grad(280e6, 27.77)), max(2, reps // 2))
    res["grad_over_forward"] = res["grad_s"] / res["jax_s"]
    print(
        f"gradient (2 parameters, reverse mode): {res['grad_s']:.3f} s = {res['grad_over_forward']:.2f} "
        f"forward passes",
        flush=True,
    )
    if a.ablation:
        res["ablation"] = ablation(system, plan, profile, reps, objective)
    if a.json:
        with open(a.json, "w", encoding="utf-8") as fh:
            json.dump(res, fh, indent=1)
    return res


def creep_laws(system, bays, reps):
    """Seconds per pass (median of ``reps`` after compilation) and compilation time with each creep law
    of :data:`jaxcorr.timedomain.CREEP_LAWS` on the same track, speed and ripple; ratios to carter."""
    out = {"bays": bays}
    for law in tc.CREEP_LAWS:
        plan = ig.make_plan(system, 30.0, bays * 0.7, f_max_hz=5000.0, creep_law=law)
        profile = jnp.asarray(10e-6 * np.cos(2 * np.pi * plan.profile_positions() / 0.05))
        t0 = time.perf_counter()
        ig.simulate(system, plan, profile).normal_force.block_until_ready()
        first = time.perf_counter() - t0
        sec = median_time(lambda: ig.simulate(system, plan, profile).normal_force.block_until_ready(), reps)
        grid = "" if plan.patch is None else f", grid {plan.patch.nx} x {plan.patch.ny}"
        out[law] = {"s": sec, "first_call_s": first, "steps": plan.n_steps, "dt_s": plan.dt}
        ratio = sec / out["carter"]["s"]
        out[law]["ratio"] = ratio
        print(
            f"{law}: {sec:.3f} s per pass of {plan.n_steps} steps of {plan.dt * 1e6:.3g} us{grid} "
            f"({ratio:.2f} x carter; first call {first:.1f} s)",
            flush=True,
        )
    return out


def _fold_matrix(n_modes, n_sup):
    """The N x S matrix F of +-1 and 0 with proj = F block (trk._fold_tables)."""
    row, sign, _, _ = trk._fold_tables(n_modes, n_sup)
    f = np.zeros((n_modes, n_sup))
    f[np.arange(n_modes), row] = sign
    return jnp.asarray(f), jnp.asarray(row), jnp.asarray(sign)


def _linear_pair(fold, unfold):
    """fold/unfold as custom_vjp functions transposing into each other (both gathers; no forward mode)."""

    def make(n_sup, n_modes):
        @jax.custom_vjp
        def f(v):
            return fold(v, n_sup)

        @jax.custom_vjp
        def u(b):
            return unfold(b, n_modes)

        f.defvjp(lambda v: (f(v), None), lambda _, c: (u(c),))
        u.defvjp(lambda b: (u(b), None), lambda _, c: (f(c),))
        return f, u

    return (
        lambda v, n_sup: make(n_sup, v.shape[-1])[0](v),
        lambda b, n_modes: make(b.shape[-1], n_modes)[1](b),
    )


def ablation(system, plan, profile, reps, objective):
    """Seconds per pass with one ingredient of the discrete-track step swapped out (trk's module functions
    patched, the pass re-jitted; max |dP| against the production pass), the gradient with fold/unfold
    transposing into each other by custom_vjp, and XLA's flop count of one derivative evaluation."""
    names = (
        "_fold_modes",
        "_unfold_modes",
        "track_forces_in_sleeper_modes",
        "to_sleeper_modes",
        "from_sleeper_modes",
    )
    saved = {n: getattr(trk, n) for n in names}
    ref = np.asarray(ig.simulate(system, plan, profile).normal_force)
    f_mat, row, sign = _fold_matrix(plan.n_modes, plan.n_supports)
    variants = {
        "per-sleeper coordinates (two S x S products per stage)": dict(
            track_forces_in_sleeper_modes=trk.track_forces,
            to_sleeper_modes=lambda tm, z: z,
            from_sleeper_modes=lambda tm, z: z,
        ),
        "fold as a segment sum (scatter)": dict(
            _fold_modes=lambda v, s: jax.ops.segment_sum((v * sign).T, row, num_segments=s).T
        ),
        "fold and unfold as dense +-1 products": dict(
            _fold_modes=lambda v, s: v @ f_mat, _unfold_modes=lambda b, n: f_mat @ b
        ),
    }
    out = {}
    try:
        for label, patch in variants.items():
            for n, fun in patch.items():
                setattr(trk, n, fun)
            run = jax.jit(lambda s, p, r: ig._simulate(s, p, r), static_argnums=1)
            diff = float(np.max(np.abs(np.asarray(run(system, plan, profile).normal_force) - ref)) / 50e3)
            out[label] = median_time(
                lambda: run(system, plan, profile).normal_force.block_until_ready(), reps
            )
            print(f"ablation, {label}: {out[label]:.3f} s per pass (max |dP|/P0 = {diff:.1e})", flush=True)
            for n in names:
                setattr(trk, n, saved[n])
        trk._fold_modes, trk._unfold_modes = _linear_pair(saved["_fold_modes"], saved["_unfold_modes"])
        grad = jax.jit(jax.grad(lambda p, i: objective(p, i), argnums=(0, 1)))
        out["gradient, custom_vjp fold"] = median_time(lambda: jax.block_until_ready(grad(280e6, 27.77)), 3)
        print(
            f"ablation, gradient with custom_vjp fold/unfold: {out['gradient, custom_vjp fold']:.3f} s",
            flush=True,
        )
    finally:
        for n in names:
            setattr(trk, n, saved[n])

    tm = trk.modal_track(system.track, plan.length, plan.n_modes, plan.n_supports)
    c_hertz, _ = tc.hertz_constant(system)
    state = ig.initial_state(system, plan, profile)
    y, unravel = ravel_pytree(
        state._replace(z=trk.to_sleeper_modes(tm, state.z), zd=trk.to_sleeper_modes(tm, state.zd))
    )
    x = plan.x_start
    phi = trk.mode_shapes(tm, x)
    deriv = jax.jit(
        lambda yy: ravel_pytree(ig._derivative(system, plan, tm, c_hertz, unravel(yy), x, 0.0, phi)[0])[0]
    )
    cost = deriv.lower(y).compile().cost_analysis()
    cost = cost[0] if isinstance(cost, list) else cost
    out["derivative_flops"], out["state_length"] = float(cost["flops"]), int(y.size)
    print(
        f"one derivative evaluation: {out['derivative_flops']:.3g} flops (XLA cost analysis), state of "
        f"{y.size}",
        flush=True,
    )
    return out


if __name__ == "__main__":
    main()

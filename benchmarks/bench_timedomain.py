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
    wheel inertia, as a multiple of one forward pass.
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

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tests"))
sys.path.insert(0, ROOT)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import jaxcorr as jc  # noqa: E402
from jaxcorr.timedomain import integrate as ig  # noqa: E402
from jaxcorr.timedomain import wear  # noqa: E402
from jaxcorr.timedomain.validate import smeared  # noqa: E402
from timedomain_reference import simulate_numpy  # noqa: E402
from timing import median_time  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--json")
    a = ap.parse_args()
    bays, reps = (3, 2) if a.quick else (30, 5)
    system = jc.load_preset("grassie_br_concrete")
    plan = ig.make_plan(system, 30.0, bays * 0.7, f_max_hz=5000.0)
    x = plan.profile_positions()
    profile = jnp.asarray(10e-6 * np.cos(2 * np.pi * x / 0.05))
    res = {"bays": bays, "speed_m_s": 30.0, "dt_s": plan.dt, "steps": plan.n_steps,
           "rail_modes": plan.n_modes, "sleepers": plan.n_supports, "rail_length_m": plan.length}
    print(f"pass over {bays} bays: {plan.n_steps} steps of {plan.dt * 1e6:.3g} us, {plan.n_modes} rail "
          f"modes, {plan.n_supports} sleepers, rail {plan.length:.3g} m", flush=True)

    t0 = time.perf_counter()
    rec = ig.simulate(system, plan, profile)
    rec.normal_force.block_until_ready()
    res["jax_first_call_s"] = time.perf_counter() - t0
    res["jax_s"] = median_time(lambda: ig.simulate(system, plan, profile).normal_force.block_until_ready(), reps)
    print(f"jax: {res['jax_s']:.3f} s per pass (first call incl. compilation {res['jax_first_call_s']:.1f} s)",
          flush=True)

    ref = {}
    res["numpy_s"] = median_time(lambda: ref.update(simulate_numpy(system, plan, np.asarray(profile))),
                                 1 if a.quick else 2)
    res["speedup"] = res["numpy_s"] / res["jax_s"]
    res["max_diff_over_p0"] = float(np.max(np.abs(np.asarray(rec.normal_force) - ref["normal_force"])) / 50e3)
    print(f"numpy loop: {res['numpy_s']:.2f} s -> jax {res['speedup']:.1f}x faster; "
          f"max |dP|/P0 = {res['max_diff_over_p0']:.2e}", flush=True)

    # the same pass on the smeared (continuous) equivalent of the track: no pad coupling between modes
    smooth = dataclasses.replace(system, track=smeared(system.track))
    plan_c = ig.make_plan(smooth, 30.0, bays * 0.7, f_max_hz=5000.0)
    prof_c = jnp.asarray(10e-6 * np.cos(2 * np.pi * plan_c.profile_positions() / 0.05))
    res["continuous_jax_s"] = median_time(
        lambda: ig.simulate(smooth, plan_c, prof_c).normal_force.block_until_ready(), reps)
    res["continuous_numpy_s"] = median_time(lambda: simulate_numpy(smooth, plan_c, np.asarray(prof_c)), 1)
    res["continuous_speedup"] = res["continuous_numpy_s"] / res["continuous_jax_s"]
    print(f"continuous equivalent ({plan_c.n_modes} modes): jax {res['continuous_jax_s']:.3f} s, numpy "
          f"{res['continuous_numpy_s']:.2f} s -> {res['continuous_speedup']:.1f}x", flush=True)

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
    print(f"gradient (2 parameters, reverse mode): {res['grad_s']:.3f} s = {res['grad_over_forward']:.2f} "
          f"forward passes", flush=True)
    if a.json:
        with open(a.json, "w", encoding="utf-8") as fh:
            json.dump(res, fh, indent=1)
    return res


if __name__ == "__main__":
    main()

"""Benchmark: the cost of splitting a parameter sweep over two processes (`jax.distributed`) and gathering
it, against the same sweep in one process.

Run from the repository root:  python benchmarks/bench_sweep_distributed.py   (--quick for a smoke run)

The same grid runs three times, each process restricted to one core (`os.sched_setaffinity` before JAX
starts, so XLA's thread pool has one thread) with one CPU device: one process on core 0, then two
processes on cores 0 and 1 against a coordinator on localhost, then one process on core 0 again (the
machine's load drifts; the two one-process runs bracket the two-process one). One core per process makes
the comparison fair on a 2-core machine: the one-process run is one core's work, the two-process run
two cores' worth, as on two hosts. Each process starts a session of its own: with the kernel's automatic
grouping of tasks by session (`/proc/sys/kernel/sched_autogroup_enabled`), processes of one session share
one group's CPU share on a machine loaded by other sessions, so two processes of one session would get
the CPU time of one.

Each process first runs a small sweep with the same chunk shape (compiles the sweep program, and in the
two-process run the collectives), then the timed sweep. The cost of distributing is measured inside the
processes with timers: `jaxcorr.processes.initialize` (connect to the coordinator), and in the timed
sweep the start-up comparison of the calls (`check_s`), the wait for the slower process at the end
(`wait_s`: the imbalance) and the all-gather (`gather_s`); plus the warm-up's first comparison and
gather (their programs compile then). Reported: that cost for the slower process against the
one-process wall time, and the two-process speed-up.
"""

import argparse
import json
import os
import socket
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

CHILD = r"""
import json, os, sys, time
os.sched_setaffinity(0, {int(sys.argv[2])})
root, core, pid, n_proc, port = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
n_tau, n_inertia, n_s, n_l, chunk_points = (int(x) for x in sys.argv[6].split(","))
sys.path.insert(0, root)
t0 = time.perf_counter()
from jaxcorr.processes import initialize
import jax
t1 = time.perf_counter()
initialize(f"127.0.0.1:{port}", n_proc, pid, timeout_s=120)
t2 = time.perf_counter()
jax.config.update("jax_enable_x64", True)
import numpy as np
import jaxcorr as jc
s = jc.load_preset("afferrante2009")
v, lam = np.linspace(10, 60, n_s), np.linspace(0.02, 0.2, n_l)
size = max(chunk_points // (n_s * n_l), 1)
warm_timings, timings = {}, {}
axes = {"contact.tractive_ratio": np.linspace(0.2, 0.8, n_tau), "wheel.inertia": np.geomspace(5, 100, n_inertia)}
# the same swept paths and chunk shape, one chunk per process: compiles the sweep (and the collectives)
warm = {p: np.full(n_proc * size, a[0]) for p, a in axes.items()}
jc.parameter_sweep(s, warm, v, lam, chunk_points=chunk_points, timings=warm_timings)
t3 = time.perf_counter()
res = jc.product_sweep(s, axes, v, lam, chunk_points=chunk_points, timings=timings)
t4 = time.perf_counter()
out = dict(process=pid, devices=len(jax.devices()), local_devices=len(jax.local_devices()),
           cores=len(os.sched_getaffinity(0)), import_s=t1 - t0, init_s=t2 - t1, sweep_s=t4 - t3,
           warm=warm_timings, timed=timings, worst=res.worst.tolist())
print(json.dumps(out))
"""


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def run(n_proc, grid, timeout=1200):
    """n_proc processes, process i on core i, one CPU device each; their JSON reports."""
    env = dict(os.environ, XLA_FLAGS="--xla_force_host_platform_device_count=1", JAX_PLATFORMS="cpu")
    env = {k: v for k, v in env.items() if not k.startswith("SLURM_")}
    env["JAXCORR_NO_CACHE"] = "1"
    port, spec = str(free_port()), ",".join(map(str, grid))
    procs = [
        subprocess.Popen(
            [sys.executable, "-c", CHILD, ROOT, str(i), str(i), str(n_proc), port, spec],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            env=env,
            start_new_session=True,  # its own scheduling group (autogroup), as on a host of its own
        )
        for i in range(n_proc)
    ]
    try:
        outs = [p.communicate(timeout=timeout) for p in procs]
    finally:
        for p in procs:
            if p.poll() is None:
                p.kill()
                p.communicate()
    for p, (_, err) in zip(procs, outs, strict=True):
        if p.returncode != 0:
            raise RuntimeError(err[-3000:])
    return [json.loads(o.strip().splitlines()[-1]) for o, _ in outs]


def cost(r):
    """Seconds a process spends on distributing and gathering (none of it in one process)."""
    t, w = r["timed"], r["warm"]
    return r["init_s"] + w["check_s"] + w["gather_s"] + t["check_s"] + t["wait_s"] + t["gather_s"]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--quick", action="store_true", help="a small grid (a smoke run, seconds)")
    args = parser.parse_args()
    # tractive ratios x wheel inertias (systems) x speeds x wavelengths, chunk points
    grid = (8, 8, 21, 201, 2**16) if args.quick else (64, 30, 101, 1001, 2**21)
    n_sys, n_pts = grid[0] * grid[1], grid[2] * grid[3]
    size = max(grid[4] // n_pts, 1)
    print(
        f"{os.cpu_count()} CPU cores; grid: {grid[0]} tractive ratios x {grid[1]} wheel inertias = "
        f"{n_sys} systems x {grid[2]} speeds x {grid[3]} wavelengths = {n_sys * n_pts / 1e6:.1f} M points, "
        f"chunks of {size} systems ({-(-n_sys // size)} chunks)"
    )
    print(f"load average at the start: {os.getloadavg()[0]:.1f}")
    one_a = run(1, grid)[0]
    two = run(2, grid)
    one_b = run(1, grid)[0]
    assert all(r["devices"] == 2 and r["local_devices"] == 1 and r["cores"] == 1 for r in two), two
    same = max(abs(a - b) / abs(b) for a, b in zip(two[0]["worst"], one_a["worst"], strict=True))
    t1 = (one_a["sweep_s"] + one_b["sweep_s"]) / 2
    for label, r in (("1 process, before", one_a), ("1 process, after", one_b)):
        print(f"{label}: sweep {r['sweep_s']:.2f} s ({n_sys * n_pts / r['sweep_s'] / 1e6:.1f} M points/s)")
    for r in two:
        t, w = r["timed"], r["warm"]
        print(
            f"2 processes, process {r['process']}: {t['chunks']} chunks, sweep {r['sweep_s']:.2f} s = "
            f"compute {t['compute_s']:.2f} + check {t['check_s'] * 1e3:.1f} ms + wait {t['wait_s'] * 1e3:.1f} "
            f"ms + gather {t['gather_s'] * 1e3:.1f} ms; initialize {r['init_s'] * 1e3:.0f} ms; warm-up check "
            f"{w['check_s'] * 1e3:.0f} ms + gather {w['gather_s'] * 1e3:.0f} ms"
        )
    print(f"load average at the end: {os.getloadavg()[0]:.1f}")
    worst = max(two, key=cost)
    wall2 = max(r["sweep_s"] for r in two)
    print(
        f"cost of distributing and gathering (process {worst['process']}): {cost(worst):.3f} s = "
        f"{100 * cost(worst) / t1:.2f} % of the one-process sweep ({t1:.2f} s, mean of the two), "
        f"{100 * cost(worst) / wall2:.2f} % of the two-process sweep ({wall2:.2f} s); speed-up {t1 / wall2:.2f}x; "
        f"gathered result = one-process result to {same:.1e}"
    )


if __name__ == "__main__":
    main()

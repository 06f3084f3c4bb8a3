"""Benchmark: where exact gradients pay, the 31-parameter design study of jaxcorr.design_study.

Run from the repository root:  python benchmarks/bench_design_scale.py [--quick] [--out DIR]
Needs the `bench` extra for CMA-ES:  pip install -e .[bench]   (or: pip install cma)

Six optimisers minimise the same loss (jaxcorr.design_study: the traffic-weighted worst growth of a metro
track and powered wheelset, deflection and stability constraints as penalties) in the same transformed
coordinates, from the same starts (seed 0: the start design; seed k > 0: it perturbed by N(0, 0.5^2) in
u), each given the same wall-time budget after compilation:

  * L-BFGS (optax.lbfgs, zoom line search) and Adam (optax.adam, step 0.1 in u) with exact gradients
    (envelope-theorem gradient of the worst growth, reverse mode through the constraints);
  * the same two with central finite-difference gradients (2n + 1 evaluations per gradient);
  * SciPy Nelder-Mead (initial simplex: steps of 0.5 in u) and CMA-ES (cma package, sigma0 = 0.5).

Recorded: the best feasible worst growth g (W) against wall time for every optimiser, on subsets of the
study (its first n = 5, 10, 20 variables) and on the whole study (31), the time the exact-gradient L-BFGS
takes to reach the final value of the finite-difference L-BFGS, and the cost of one exact gradient over
one evaluation. Outputs (DIR, default benchmarks/out/): design_scale.png, design_scale_traces.csv (every
best-so-far step), design_scale_summary.csv. The last line printed reads `parameters N, speedup S`,
S = (finite-difference L-BFGS's time to its final value) / (exact L-BFGS's time to the same value),
the median over seeds on the whole study.
"""

import argparse
import csv
import os
import sys
import time

import jax

jax.config.update("jax_enable_x64", True)
import jax.numpy as jnp
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from timing import interleaved_median_times

from jaxcorr import design_study as ds
from jaxcorr.design_search import SPENT, lbfgs_step

OPTIMISERS = ("lbfgs_exact", "lbfgs_fd", "adam_exact", "adam_fd", "nelder_mead", "cma_es")
# sizes: the study's first n variables; small: the optimisers run on the sizes below the largest, with
# small_seeds starts (the largest gets every optimiser and `seeds` starts)
QUICK = {
    "sizes": (5, 10, 20, 31),
    "budget_s": 6.0,
    "seeds": 2,
    "small": ("lbfgs_exact", "lbfgs_fd"),
    "small_seeds": 1,
}
FULL = {"sizes": (5, 10, 20, 31), "budget_s": 40.0, "seeds": 3, "small": OPTIMISERS, "small_seeds": 3}


class BudgetSpent(Exception):
    """The wall-time budget of a run is used up."""


class Recorder:
    """Counts the loss evaluations of one run and keeps the best feasible g (W) against wall time."""

    def __init__(self, study, budget_s):
        self.study, self.budget_s = study, budget_s
        self.t0 = time.perf_counter()
        self.best = -np.inf
        self.best_u = None  # the coordinates u (n,) of the best feasible design
        self.trace = [(0.0, -np.inf)]  # (t s, best feasible g W) at every improvement
        self.evaluations = 0

    def restart(self):
        """Start the clock again (after a compilation)."""
        self.t0 = time.perf_counter()

    def spent(self):
        return time.perf_counter() - self.t0 > self.budget_s

    def _note(self, u, g, violation, count):
        self.evaluations += count
        if violation <= 1e-12 and g > self.best:
            self.best, self.best_u = g, np.array(u, dtype=float)
            self.trace.append((time.perf_counter() - self.t0, g))

    def loss(self, u):
        if self.spent():
            raise BudgetSpent
        value, g, violation = ds.loss(self.study, u)
        self._note(u, g, violation, 1)
        return value

    def exact(self, u):
        if self.spent():
            raise BudgetSpent
        value, grad, g, violation = ds.loss_and_grad(self.study, u)
        self._note(u, g, violation, 1)
        return value, grad

    def fd(self, u):
        if self.spent():
            raise BudgetSpent
        value, grad, g, violation = ds.fd_loss_and_grad(self.study, u)
        self._note(u, g, violation, 2 * len(u) + 1)
        return value, grad


def lbfgs(rec, u0, value_and_grad, max_steps=None):
    """optax L-BFGS (zoom line search) on the host objective `value_and_grad` (the step compiled before
    the run's clock starts). The worst growth is a minimum over operating points, kinked where the worst
    point switches: where the line search finds no step (u unchanged) the memory is cleared and the next
    step is a steepest-descent one."""
    step, holder, opt = lbfgs_step(len(u0))

    def host(u):
        try:
            return value_and_grad(u)
        except BudgetSpent:
            return SPENT, np.zeros(len(u0))

    holder["fn"] = host
    u = jnp.asarray(u0, dtype=float)
    state = opt.init(u)
    rec.restart()
    steps = 0
    while not rec.spent() and (max_steps is None or steps < max_steps):
        u_new, state = step(u, state)
        if np.array_equal(np.asarray(u_new), np.asarray(u)):
            state = opt.init(u)
        u, steps = u_new, steps + 1


def warm_up(study, u0):
    """One L-BFGS step with each gradient: the host objective runs in the callback's thread, whose first
    calls of the compiled objective programs are slow (excluded from the timed runs)."""
    for kind in ("exact", "fd"):
        rec = Recorder(study, np.inf)
        lbfgs(rec, u0, getattr(rec, kind), max_steps=1)


def adam(rec, u0, value_and_grad, learning_rate=0.1):
    """optax Adam (b2 = 0.9, as jaxcorr.optimise) with a fixed step in u."""
    import optax

    opt = optax.adam(learning_rate, b2=0.9)
    u = np.asarray(u0, dtype=float)
    state = opt.init(u)
    try:
        while True:
            _, grad = value_and_grad(u)
            updates, state = opt.update(grad, state, u)
            u = np.asarray(optax.apply_updates(u, updates))
    except BudgetSpent:
        pass


def nelder_mead(rec, u0):
    """SciPy Nelder-Mead, simplex steps of 0.5 in u, restarted while the budget lasts."""
    from scipy.optimize import minimize

    rec.restart()  # the first import of SciPy's optimiser (~1 s on a loaded machine) is not the run's
    u = np.asarray(u0, dtype=float)
    try:
        while True:
            simplex = np.vstack([u, u + 0.5 * np.eye(u.size)])
            r = minimize(
                rec.loss,
                u,
                method="Nelder-Mead",
                options={"initial_simplex": simplex, "maxfev": 10**7, "xatol": 1e-8, "fatol": 1e-12},
            )
            u = r.x
    except BudgetSpent:
        pass


def cma_es(rec, u0, seed):
    """CMA-ES (Hansen's cma package), sigma0 = 0.5 in u."""
    try:
        import cma
    except ImportError:
        raise SystemExit(
            "CMA-ES needs the cma package: pip install -e .[bench]  (or: pip install cma)"
        ) from None
    rec.restart()  # nor the import of cma
    es = cma.CMAEvolutionStrategy(list(u0), 0.5, {"seed": seed + 1, "verbose": -9, "maxfevals": 10**9})
    try:
        while True:
            xs = es.ask()
            es.tell(xs, [rec.loss(np.asarray(x)) for x in xs])
    except BudgetSpent:
        pass


def run_one(study, name, u0, budget_s, seed):
    """One optimiser's run: a Recorder with its best-so-far trace."""
    rec = Recorder(study, budget_s)
    if name == "lbfgs_exact":
        lbfgs(rec, u0, rec.exact)
    elif name == "lbfgs_fd":
        lbfgs(rec, u0, rec.fd)
    elif name == "adam_exact":
        adam(rec, u0, rec.exact)
    elif name == "adam_fd":
        adam(rec, u0, rec.fd)
    elif name == "nelder_mead":
        nelder_mead(rec, u0)
    elif name == "cma_es":
        cma_es(rec, u0, seed)
    else:
        raise ValueError(f"optimiser {name!r} is not one of {', '.join(OPTIMISERS)}")
    return rec


def starts(study, seeds):
    """Start points u (n,): the start design, then perturbations N(0, 0.5^2) of it (seeded)."""
    out = [np.asarray(study.u0)]
    for k in range(1, seeds):
        out.append(np.asarray(study.u0) + np.random.default_rng(k).normal(0.0, 0.5, study.size))
    return out


def time_to_reach(trace, target):
    """First time (s) at which a best-so-far trace reaches g >= target (inf if never)."""
    for t, g in trace:
        if g >= target:
            return t
    return np.inf


def speedup(fd_trace, exact_trace):
    """(S, t_fd, t_exact): the FD run's time to its final value over the exact run's time to the same."""
    final = fd_trace[-1][1]
    t_fd = time_to_reach(fd_trace, final)
    t_exact = time_to_reach(exact_trace, final)
    return (t_fd / t_exact if t_exact > 0 else np.inf), t_fd, t_exact


def gradient_cost(study, repeats):
    """Median times (s) of one loss evaluation, one exact loss-and-gradient and one central FD gradient."""
    u = study.u0
    times = interleaved_median_times(
        {"loss": lambda: ds.loss(study, u), "exact": lambda: ds.loss_and_grad(study, u)}, repeats
    )
    t0 = time.perf_counter()
    ds.fd_loss_and_grad(study, u)
    return times["loss"], times["exact"], time.perf_counter() - t0


def race(config, stability=True, log=print):
    """Run every optimiser on every study size of `config`; rows of the summary and traces."""
    summary, traces, best = [], [], {}
    for n in config["sizes"]:
        study = ds.make_study(n, stability_speeds=ds.conditions().speeds if stability else None)
        ds.loss_and_grad(study, study.u0)  # compile
        ds.loss(study, study.u0)
        warm_up(study, study.u0)
        largest = n == max(config["sizes"])
        names = OPTIMISERS if largest else config["small"]
        for seed, u0 in enumerate(starts(study, config["seeds"] if largest else config["small_seeds"])):
            runs = {name: run_one(study, name, u0, config["budget_s"], seed) for name in names}
            s, t_fd, t_ex = speedup(runs["lbfgs_fd"].trace, runs["lbfgs_exact"].trace)
            s_adam = (
                speedup(runs["adam_fd"].trace, runs["adam_exact"].trace)[0] if "adam_fd" in runs else None
            )
            if largest:
                best[seed] = (study, runs)
            for name, rec in runs.items():
                summary.append(
                    {
                        "n": n,
                        "seed": seed,
                        "optimiser": name,
                        "g0_w": -study.scale,
                        "best_g_w": rec.best,
                        "evaluations": rec.evaluations,
                        "t_best_s": rec.trace[-1][0],
                    }
                )
                traces += [(n, seed, name, t, g) for t, g in rec.trace]
            log(
                f"n {n:2d} seed {seed}: "
                + ", ".join(f"{k} {r.best:.4g}" for k, r in runs.items())
                + f" W; L-BFGS FD final at {t_fd:.2f} s, exact reaches it at {t_ex:.3f} s: x{s:.1f}"
            )
            summary[-1]["speedup_lbfgs"] = s
            if s_adam is not None:
                summary[-1]["speedup_adam"] = s_adam
    return summary, traces, best


def _atomic_csv(path, header, rows):
    tmp = path + ".tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)
    os.replace(tmp, path)


def write_outputs(out, summary, traces, config):
    """design_scale_summary.csv, design_scale_traces.csv and design_scale.png under `out`."""
    os.makedirs(out, exist_ok=True)
    keys = ["n", "seed", "optimiser", "g0_w", "best_g_w", "evaluations", "t_best_s"]
    keys += ["speedup_lbfgs", "speedup_adam"]  # on the last row of each (n, seed)
    rows = [[r.get(k, "") for k in keys] for r in summary]
    _atomic_csv(os.path.join(out, "design_scale_summary.csv"), keys, rows)
    _atomic_csv(
        os.path.join(out, "design_scale_traces.csv"), ["n", "seed", "optimiser", "t_s", "best_g_w"], traces
    )
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    sizes = config["sizes"]
    fig, axes = plt.subplots(1, len(sizes), figsize=(4.2 * len(sizes), 3.6), squeeze=False)
    colours = dict(zip(OPTIMISERS, plt.rcParams["axes.prop_cycle"].by_key()["color"], strict=False))
    for ax, n in zip(axes[0], sizes, strict=True):
        for name in OPTIMISERS:
            for seed in range(config["seeds"]):
                pts = [
                    (t, g) for (m, s, o, t, g) in traces if m == n and s == seed and o == name and g > -np.inf
                ]
                if not pts:
                    continue
                t, g = np.array(pts).T
                t = np.append(t, config["budget_s"])
                g = np.append(g, g[-1])
                ax.step(t, g, where="post", color=colours[name], label=name if seed == 0 else None, lw=1)
        ax.set_xscale("log")
        ax.set_xlabel("wall time (s)")
        ax.set_title(f"n = {n} parameters")
    axes[0][0].set_ylabel("best feasible worst growth g (W)")
    axes[0][-1].legend(fontsize=7)
    fig.tight_layout()
    tmp = os.path.join(out, "design_scale.tmp.png")
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, os.path.join(out, "design_scale.png"))


def report_reach(largest):
    """Print, on the whole study, the time each exact-gradient optimiser takes to reach the final value of
    each other optimiser, against that optimiser's own time to it."""
    print("time to reach the final best g of each other optimiser (whole study):")
    for seed, (_, runs) in largest.items():
        for other in ("lbfgs_fd", "adam_fd", "nelder_mead", "cma_es"):
            final = runs[other].best
            own = time_to_reach(runs[other].trace, final)
            exact = ", ".join(
                f"{e} {time_to_reach(runs[e].trace, final):.3f} s" for e in ("lbfgs_exact", "adam_exact")
            )
            print(f"  seed {seed}: {other:<11} g {final:.4g} W at {own:.2f} s; {exact}")


def report_design(largest):
    """Print the best design found on the whole study (start -> best; bounds hit marked)."""
    seed, name, rec = max(
        ((s, n, r) for s, (_, runs) in largest.items() for n, r in runs.items()), key=lambda x: x[2].best
    )
    study = largest[seed][0]
    print(f"best design: {name}, seed {seed}, g {-study.scale:.4g} -> {rec.best:.4g} W")
    start = ds.to_values(study.variables, study.u0)
    for v, p0, p in zip(study.variables, start, ds.to_values(study.variables, rec.best_u), strict=True):
        edge = (
            " (lower bound)"
            if p <= v.lo * (1 + 1e-3) + 1e-12
            else " (upper bound)"
            if p >= v.hi * (1 - 1e-3)
            else ""
        )
        print(f"  {v.name:<34} {p0:11.4g} -> {p:11.4g} {v.unit}{edge}")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a run of at most ~5 minutes")
    parser.add_argument("--out", default=os.path.join(ROOT, "benchmarks", "out"), help="output folder")
    args = parser.parse_args(argv)
    config = QUICK if args.quick else FULL
    try:
        import cma  # noqa: F401
    except ImportError:
        raise SystemExit(
            "CMA-ES needs the cma package: pip install -e .[bench]  (or: pip install cma)"
        ) from None
    print(f"jax {jax.__version__}, {jax.devices()[0].platform}, {os.cpu_count()} cores; {config}")
    t0 = time.perf_counter()
    whole = ds.make_study(stability_speeds=ds.conditions().speeds)
    ds.loss_and_grad(whole, whole.u0)
    print(
        f"study: {whole.size} parameters, g0 = {-whole.scale:.4g} W; compiled in {time.perf_counter() - t0:.1f} s"
    )
    t_loss, t_exact, t_fd = gradient_cost(whole, 5 if args.quick else 20)
    print(
        f"one loss {t_loss * 1e3:.2f} ms; loss and exact gradient {t_exact * 1e3:.2f} ms = {t_exact / t_loss:.2f}x; "
        f"central FD gradient {t_fd * 1e3:.0f} ms = {t_fd / t_loss:.1f}x "
        f"(target for the exact gradient <= 3x: {'met' if t_exact <= 3 * t_loss else 'NOT met'})"
    )
    summary, traces, largest = race(config)
    write_outputs(args.out, summary, traces, config)
    report_reach(largest)
    report_design(largest)
    n = max(config["sizes"])
    print(f"{'n':>3} {'optimiser':<12} {'median best g (W)':>18} {'evaluations':>12}")
    for size in config["sizes"]:
        for name in OPTIMISERS:
            rows = [r for r in summary if r["n"] == size and r["optimiser"] == name]
            if rows:
                best = np.median([r["best_g_w"] for r in rows])
                evals = np.median([r["evaluations"] for r in rows])
                print(f"{size:3d} {name:<12} {best:18.5g} {evals:12.0f}")
    for size in config["sizes"]:
        s = [r["speedup_lbfgs"] for r in summary if r["n"] == size and "speedup_lbfgs" in r]
        print(f"n {size}: L-BFGS exact vs FD speedup per seed " + ", ".join(f"{x:.1f}" for x in s))
        s = [r["speedup_adam"] for r in summary if r["n"] == size and "speedup_adam" in r]
        if s:
            print(f"n {size}: Adam exact vs FD speedup per seed " + ", ".join(f"{x:.1f}" for x in s))
    print(f"outputs: {args.out}")
    s = float(np.median([r["speedup_lbfgs"] for r in summary if r["n"] == n and "speedup_lbfgs" in r]))
    print(f"parameters {n}, speedup {s:.1f}")


if __name__ == "__main__":
    main()

"""Tests run in float64 (the model's reference precision; float32 paths are checked with explicit
float32 inputs).

The session shares one persistent compilation cache in a temporary directory: pytest-xdist workers and
the CLI subprocesses the tests start load the programs another process already compiled instead of
compiling them again (entries are keyed by the program, so results are the same as without it). The
user's own cache is not touched unless ``JAXCORR_CACHE_DIR`` points there (a CI job may point it at a
directory it keeps between runs). ``JAXCORR_NO_CACHE=1`` runs the suite without it.

Compiler: the tests' programs are small (a few speeds and wavelengths, grids of a few elements) and a test
calls each of them a few times, so XLA's compilation is most of the suite's time. The session therefore
adds ``--xla_cpu_use_fusion_emitters=false --xla_backend_optimization_level=0
--xla_cpu_parallel_codegen_split_count=1`` to ``XLA_FLAGS`` (inherited by the workers, the CLI
subprocesses and the docs build): the loop emitter instead of the fusion emitters, no LLVM optimisation
passes on the generated kernels, and each program's code generated in one piece (the workers already
keep both cores busy, so splitting it for parallel code generation only adds work: user CPU 6 to 12 %
lower per module, test_growth 53.9 -> 47.7 s, test_objectives 41.2 -> 36.4 s, test_creep_option 26.7 ->
24.1 s; the suite 6:41 -> 6:29). Measured on the suite's
modules, the first cut the CPU time of a module by roughly 40 % (tests/test_fastsim_batch.py 91 s ->
49 s, tests/test_paper.py 56 s -> 34 s), the second by another 30 to 45 % (user CPU s, one process, no
cache: test_objectives 60 -> 41, test_timedomain_patch 84 -> 50, test_paper 24 -> 13, test_fastsim_batch
39 -> 27); the default suite went from 9:11 to 7:07 on the idle 2-core machine. All three change how XLA
generates the CPU kernels, not the program or its IEEE arithmetic, so every result is the same to
round-off and every tolerance stays; the kernels run slower with them (the library's users keep the
default; the benchmarks in benchmarks/ are not run under pytest). They are added only after a subprocess
has checked that this XLA knows them (XLA aborts on an unknown flag; one that a newer XLA no longer knows
is left out and the others kept), and ``JAXCORR_TEST_XLA_DEFAULT=1``
leaves ``XLA_FLAGS`` as it is (the suite passes both ways).

Order: the modules listed in ``FIRST`` run first, in that order, then the others by decreasing number of
tests (what pytest-xdist does by itself; the pytest options turn its own reordering off so that this order
is the one it hands out). ``--dist loadfile`` gives a worker one whole module at a time, so a long module
handed out last is the tail of the run: the site build of tests/test_docs.py (one subprocess of minutes)
goes first, and after it the modules that a ``--durations=0`` run of the default suite found longest
(longest first, so that the short modules fill the gaps at the end). A module missing from the list only
runs later; the order changes no result.
"""

import os
import shutil
import subprocess
import sys
import tempfile
from collections import Counter

import jax

from jaxcorr.compilation_cache import CACHE_DIR_ENV, cache_disabled, enable_compilation_cache

jax.config.update("jax_enable_x64", True)

_OWNED_CACHE_ENV = "JAXCORR_TEST_CACHE_OWNER"
_FAST_COMPILE_FLAG = " ".join(
    [
        "--xla_cpu_use_fusion_emitters=false",
        "--xla_backend_optimization_level=0",
        "--xla_cpu_parallel_codegen_split_count=1",
    ]
)
_XLA_DEFAULT_ENV = "JAXCORR_TEST_XLA_DEFAULT"

# the docs build (one long step no other worker can share: it executes the notebooks), then the longest
# modules of a --durations=0 run of the default suite, longest first
FIRST = (
    "test_docs.py",
    "test_random_systems.py",
    "test_timedomain_patch.py",
    "test_processes.py",
    "test_growth.py",
    "test_objectives.py",
    "test_sweep.py",
    "test_fastsim_batch.py",
    "test_creep_option.py",
    "test_linear_transient.py",
    "test_transient_rolling.py",
    "test_bogie.py",
    "test_rail_discrete.py",
    "test_receptance.py",
    "test_stability.py",
    "test_timedomain_wheels.py",
    "test_tabulate.py",
    "test_timedomain_track.py",
    "test_cli.py",
    "test_selfexcited.py",
    "test_fastsim.py",
    "test_sensitivity.py",
    "test_params.py",
    "test_cli_simulate.py",
    "test_timedomain_integrate.py",
    "test_kalker.py",
    "test_compilation_cache.py",
    "test_cli_design.py",
    "test_optimise_stability.py",
    "test_paper.py",
    "test_evolution.py",
    "test_timedomain_wear.py",
    "test_bad_inputs.py",
    "test_plots.py",
    "test_docstrings.py",
)


def _known_flags(flags: str, candidates: list) -> list:
    """The `candidates` (XLA_FLAGS entries) that this XLA knows: XLA aborts at start-up on an unknown flag
    and names every unknown one on its last line, so one subprocess finds them all (a second confirms)."""
    for _ in range(2):
        trial = " ".join([flags, *candidates]).strip()
        probe = subprocess.run(
            [sys.executable, "-c", "import jax.numpy as jnp; jnp.zeros(1).block_until_ready()"],
            env=dict(os.environ, XLA_FLAGS=trial, JAX_PLATFORMS="cpu"),
            capture_output=True,
            text=True,
            check=False,
            timeout=120,
        )
        if probe.returncode == 0:
            return candidates
        unknown = probe.stderr.rpartition("Unknown flags in XLA_FLAGS:")[2].split()
        kept = [flag for flag in candidates if flag not in unknown]
        if not unknown or kept == candidates:
            return []
        candidates = kept
    return []


def _add_fast_compile_flag():
    """Append those of the faster-compiling XLA options that this XLA accepts to XLA_FLAGS (see the module
    docstring); an option a newer XLA dropped is left out, the others stay. Runs in the controller before
    JAX starts a backend; the workers inherit the variable."""
    flags = os.environ.get("XLA_FLAGS", "")
    if (
        os.environ.get(_XLA_DEFAULT_ENV)
        or "xla_cpu_use_fusion_emitters" in flags
        or "optimization_level" in flags
    ):
        return
    known = _known_flags(flags, _FAST_COMPILE_FLAG.split())
    if known:
        os.environ["XLA_FLAGS"] = " ".join([flags, *known]).strip()


def pytest_configure(config):
    """The controller (or a run without xdist) makes the session's cache directory and sets the compiler
    option; xdist workers and subprocesses inherit both through the environment."""
    if not hasattr(config, "workerinput"):
        _add_fast_compile_flag()
    if not hasattr(config, "workerinput") and CACHE_DIR_ENV not in os.environ:
        os.environ[CACHE_DIR_ENV] = tempfile.mkdtemp(prefix="jaxcorr-test-cache-")
        os.environ[_OWNED_CACHE_ENV] = str(os.getpid())
    if not cache_disabled():
        enable_compilation_cache(os.environ[CACHE_DIR_ENV])


def pytest_unconfigure(config):
    if not hasattr(config, "workerinput") and os.environ.get(_OWNED_CACHE_ENV) == str(os.getpid()):
        shutil.rmtree(os.environ.pop(CACHE_DIR_ENV), ignore_errors=True)
        os.environ.pop(_OWNED_CACHE_ENV, None)


def pytest_collection_modifyitems(session, config, items):
    """``FIRST`` modules first, in their order, then modules with more tests before those with fewer; the
    order of the tests inside a module is kept (the sort is stable and a module's tests are contiguous)."""
    module = {id(item): item.nodeid.split("::")[0] for item in items}
    count = Counter(module.values())
    rank = {name: k for k, name in enumerate(FIRST)}

    def key(item):
        name = module[id(item)]
        return (rank.get(os.path.basename(name), len(FIRST)), -count[name])

    items.sort(key=key)


# ---- the slow tests left out, named in the summary -------------------------------------------------
# pytest_deselected runs where the tests are collected: in this process without pytest-xdist, in each
# worker with it (every worker collects the whole suite); a worker hands its list to the controller in
# workeroutput, read back when the worker finishes (pytest_testnodedown, a pytest-xdist hook).
_SLOW_DESELECTED: set[str] = set()


def pytest_deselected(items):
    """Deselected items marked slow, when the -m expression is about them (-m 'not slow', the default)."""
    if items and "slow" in (items[0].config.option.markexpr or ""):
        _SLOW_DESELECTED.update(item.nodeid for item in items if item.get_closest_marker("slow"))


def pytest_sessionfinish(session):
    if hasattr(session.config, "workeroutput"):
        session.config.workeroutput["slow_deselected"] = sorted(_SLOW_DESELECTED)


import pytest  # noqa: E402


@pytest.hookimpl(optionalhook=True)
def pytest_testnodedown(node, error):
    _SLOW_DESELECTED.update(getattr(node, "workeroutput", {}).get("slow_deselected", ()))


def pytest_terminal_summary(terminalreporter, exitstatus, config):
    """After the run: how many tests marked slow were deselected, and which."""
    if _SLOW_DESELECTED:
        ids = sorted(_SLOW_DESELECTED)
        terminalreporter.write_sep("-", f"{len(ids)} slow tests deselected (run `pytest -m slow`)")
        terminalreporter.write_line(", ".join(ids))

"""Tests run in float64 (the model's reference precision; float32 paths are checked with explicit
float32 inputs).

The session shares one persistent compilation cache in a temporary directory: pytest-xdist workers and
the CLI subprocesses the tests start load the programs another process already compiled instead of
compiling them again (entries are keyed by the program, so results are the same as without it). The
user's own cache is not touched unless ``JAXCORR_CACHE_DIR`` points there (a CI job may point it at a
directory it keeps between runs). ``JAXCORR_NO_CACHE=1`` runs the suite without it.

Order: the modules listed in ``FIRST`` run first, then the others by decreasing number of tests (what
pytest-xdist does by itself; the pytest options turn its own reordering off so that this order is the one
it hands out). ``--dist loadfile`` gives a worker one whole module at a time, and the site build of
tests/test_docs.py is one subprocess of minutes: started last it would be the tail of the run, started
first the other worker goes through the short modules meanwhile.
"""

import os
import shutil
import tempfile
from collections import Counter

import jax

from jaxcorr.compilation_cache import CACHE_DIR_ENV, cache_disabled, enable_compilation_cache

jax.config.update("jax_enable_x64", True)

_OWNED_CACHE_ENV = "JAXCORR_TEST_CACHE_OWNER"

# modules with one long step that no other worker can share (the docs build executes the notebooks)
FIRST = ("test_docs.py",)


def pytest_configure(config):
    """The controller (or a run without xdist) makes the session's cache directory; xdist workers and
    subprocesses inherit it through the environment."""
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
    """``FIRST`` modules first, then modules with more tests before those with fewer; the order of the
    tests inside a module is kept (the sort is stable and a module's tests are contiguous)."""
    module = {id(item): item.nodeid.split("::")[0] for item in items}
    count = Counter(module.values())
    items.sort(key=lambda item: (os.path.basename(module[id(item)]) not in FIRST, -count[module[id(item)]]))

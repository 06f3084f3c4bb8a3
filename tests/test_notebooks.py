"""The three notebooks run top to bottom as a reader would run them. The cells are executed in order in
one namespace per notebook, in this process (no Jupyter kernel needed, and JAX's compiled functions are
shared between notebooks, as they are between the cells of one kernel), in a scratch folder, with a
non-interactive matplotlib backend. Target (issue 4): all three in under 3 minutes on the CI machine."""

import json
import os
import time

import matplotlib
import pytest

NOTEBOOKS = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "notebooks")
NAMES = ["01_contour_maps", "02_sensitivity", "03_design_optimisation"]
TIMES = {}


def code_cells(name):
    with open(os.path.join(NOTEBOOKS, name + ".ipynb"), encoding="utf-8") as fh:
        nb = json.load(fh)
    assert nb["nbformat"] == 4
    for cell in nb["cells"]:
        if cell["cell_type"] == "code":
            # committed without outputs: the repository holds the study, not its results
            assert cell["outputs"] == [] and cell["execution_count"] is None
            yield "".join(cell["source"])


@pytest.mark.parametrize("name", NAMES)
def test_notebook_runs(name, tmp_path, monkeypatch):
    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(plt, "show", lambda *a, **k: None)
    namespace = {"__name__": "__main__"}
    t0 = time.perf_counter()
    for i, source in enumerate(code_cells(name)):
        try:
            exec(compile(source, f"{name}.ipynb[cell {i}]", "exec"), namespace)
        finally:
            plt.close("all")
    TIMES[name] = time.perf_counter() - t0
    print(f"{name}: {TIMES[name]:.1f} s")

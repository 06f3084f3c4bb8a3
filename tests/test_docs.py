"""The documentation site builds without a warning, with its notebooks executed and its API pages filled.

`mkdocs build --strict` runs once for the module (a few minutes: it executes the three notebooks). This is
where the notebooks run: mkdocs-jupyter executes every cell in order in a fresh kernel (with
``allow_errors: false``, so an exception in a cell fails the build), and the rendered pages must carry the
figures. Strict mode with the ``validation`` settings of mkdocs.yml also fails the build on a broken link or
anchor between pages and on a page missing from the nav. The notebooks turn the compilation cache on; the
kernels inherit the session's cache directory (tests/conftest.py), so they share their programs with each
other and with the tests, and tests/conftest.py hands this module out first so that the build is not the
tail of a parallel run.

The pages read as written: no raw reST role (`:func:`...) on any page, every cross-reference resolved, no
italics made by stray asterisks on the API pages, no private module rendered, and a page entry for every
public module and every public name of the package (tests/test_docstrings.py checks the docstrings
themselves without the build).

Besides the build: the Python example of the README runs and gives the paper's regime, it is the same as the
one on the home page, the README stays a landing page, and no page cites internal design notes or source
files of the project's working material.
"""

import glob
import os
import re
import subprocess
import sys

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
NOTEBOOKS = sorted(
    os.path.basename(p)[: -len(".ipynb")] for p in glob.glob(os.path.join(ROOT, "notebooks", "*.ipynb"))
)


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    out = tmp_path_factory.mktemp("site")
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([ROOT] + [p for p in [env.get("PYTHONPATH")] if p])
    env["NO_MKDOCS_2_WARNING"] = "1"  # Material's banner about MkDocs 2, not about this site
    env["MPLBACKEND"] = "Agg"
    proc = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(out)],
        check=False,
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
    )
    return proc, out


def read(site_dir, page):
    with open(os.path.join(site_dir, page, "index.html"), encoding="utf-8") as fh:
        return fh.read()


def test_build_is_clean(site):
    proc, _ = site
    log = proc.stdout + proc.stderr
    assert proc.returncode == 0, log[-5000:]
    # mkdocs' own log lines; the kernel's "[IPKernelApp] WARNING | ... TCP" notice is not about the site
    warnings = [line for line in log.splitlines() if re.match(r"\s*(WARNING|ERROR)\b", line)]
    assert warnings == []


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_notebook_pages_carry_their_figures(site, name):
    _, out = site
    html = read(out, f"notebooks/{name}")
    # executed: the committed notebooks have no outputs, so every figure comes from this build
    assert html.count("data:image/png;base64,") >= 2
    assert "Traceback (most recent call last)" not in html


def test_notebooks_write_nothing_into_the_clone(site):
    # notebook 03 saves its design as best.toml in its working folder, which is the build's scratch copy
    assert len(NOTEBOOKS) == 3
    left = [n for n in os.listdir(os.path.join(ROOT, "notebooks")) if not n.endswith((".ipynb", ".md"))]
    assert left == []
    assert not os.path.exists(os.path.join(ROOT, "best.toml"))


@pytest.mark.parametrize(
    "module, names",
    [
        ("growth", ["growth_map", "worst_re_w1", "w1"]),
        ("wear", ["growth_exponent", "EnergyWear", "ArchardWear"]),
        ("contact", ["geometry", "zeroth_order", "transient_functions", "lag_factor"]),
        ("coupling", ["normal_load_amplitude", "inertia_factor"]),
        ("params", ["replace", "System"]),
    ],
)
def test_api_pages_document_the_functions(site, module, names):
    _, out = site
    html = read(out, f"api/{module}")
    for name in names:
        assert f'id="jaxcorr.{module}.{name}"' in html, name


def site_pages(site_dir):
    """(page path, html) of every page of the built site."""
    for path in sorted(glob.glob(os.path.join(site_dir, "**", "*.html"), recursive=True)):
        with open(path, encoding="utf-8") as fh:
            yield os.path.relpath(path, site_dir), fh.read()


RAW_ROLE = re.compile(r":(?:py:)?(?:func|class|mod|data|meth|attr|obj|exc|const|ref):")


def test_pages_show_no_raw_rest_roles(site):
    """Docstrings are Markdown: a reST role (`:func:` followed by a code span) would show as written."""
    _, out = site
    pages = list(site_pages(out))
    assert len(pages) > 50
    found = [f"{page}: {m.group(0)}" for page, html in pages for m in RAW_ROLE.finditer(html)]
    assert found == []


def test_cross_references_resolve(site):
    """Every autorefs link was resolved into an anchor: an unresolved one is a strict-mode warning (the
    clean build above fails on it) and would be left in the page as its Markdown text or an autoref tag."""
    _, out = site
    found = []
    for page, html in site_pages(out):
        found += [f"{page}: {m}" for m in re.findall(r"\]\[jaxcorr[\w.]*\]|<autoref[^>]*>", html)]
    assert found == []
    growth = read(out, "api/growth")
    assert 'href="../wear/#jaxcorr.wear"' in growth  # a docstring's link to another module's page


def test_api_pages_have_no_accidental_emphasis(site):
    """Two asterisks in one paragraph (`lambda*` ... `f*`) pair up into italics; a deliberate emphasis
    starts and ends on a word."""
    _, out = site
    found = []
    for page, html in site_pages(out):
        if page.startswith("api" + os.sep):
            found += [
                f"{page}: {m!r}"
                for m in re.findall(r"<em>(.*?)</em>", html, re.DOTALL)
                if not re.fullmatch(r"\w(.*\w)?", m)
            ]
    assert found == []


def test_no_private_module_is_rendered(site):
    """Private modules (`jaxcorr._worst`, ...) and private names have no page and no anchor."""
    _, out = site
    found = []
    for page, html in site_pages(out):
        found += [f"{page}: {m}" for m in re.findall(r'id="(jaxcorr\.(?:[\w]+\.)*_[\w.]*)"', html)]
    assert found == []
    assert not [p for p in os.listdir(os.path.join(out, "api")) if p.startswith("_")]


def public_modules():
    """Dotted names of every public module of the package (no path part starting with an underscore)."""
    for path in glob.glob(os.path.join(ROOT, "jaxcorr", "**", "*.py"), recursive=True):
        parts = os.path.relpath(path, ROOT)[: -len(".py")].split(os.sep)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        if not any(p.startswith("_") for p in parts[1:]):
            yield ".".join(parts)


def test_every_public_module_and_name_has_a_page_entry(site):
    """Each public module is rendered on a page (its own, or its package's), and so is every public name of
    the top-level package, at the module that defines it."""
    import jaxcorr

    _, out = site
    anchors = set()
    for _, html in site_pages(out):
        anchors.update(re.findall(r'id="(jaxcorr[\w.]*)"', html))
    modules = sorted(public_modules())
    assert "jaxcorr.creep.fastsim" in modules and "jaxcorr._worst" not in modules
    assert [m for m in modules if m not in anchors and m != "jaxcorr"] == []
    names = [f"jaxcorr.{m}.{n}" for n, m in jaxcorr._LAZY.items() if m != n]  # noqa: SLF001
    assert len(names) > 50
    assert [n for n in names if n not in anchors] == []


def readme():
    with open(os.path.join(ROOT, "README.md"), encoding="utf-8") as fh:
        return fh.read()


def python_example(text):
    return re.search(r"```python\n(.*?)```", text, re.DOTALL).group(1)


def test_readme_example_runs_and_finds_the_paper_regime(capsys):
    code = python_example(readme())
    assert len(code.strip().splitlines()) <= 10
    namespace = {"__name__": "__main__"}
    exec(compile(code, "README.md", "exec"), namespace)  # noqa: S102 (the example is the test)
    f_star = np.asarray(namespace["m"].dominant_frequency)
    # Afferrante & Ciavarella (2009), Table 1, d = 3a0, tau = 0.1: one regime near 450-500 Hz at 10-60 m/s
    assert np.all((f_star > 430.0) & (f_star < 490.0)), f_star
    g = namespace["g"]
    assert np.isfinite(float(g.contact.tractive_ratio)) and float(g.contact.tractive_ratio) < 0


def test_home_page_has_the_same_example_and_commands():
    with open(os.path.join(ROOT, "docs", "index.md"), encoding="utf-8") as fh:
        index = fh.read()
    assert python_example(readme()) == python_example(index)
    with open(os.path.join(ROOT, ".ci", "run"), encoding="utf-8") as fh:
        ci = fh.read()
    # command (b) of the README is the last line of .ci/run, and the home page gives it too
    command_b = ci.strip().splitlines()[-1]
    assert command_b.startswith("python3 -m venv .venv && .venv/bin/pip install -q '.[test]'")
    assert command_b.endswith(".venv/bin/python -m pytest -q")
    assert command_b in readme() and command_b in index


def test_readme_is_a_landing_page():
    assert len(readme().encode("utf-8")) <= 8 * 1024
    # its links into the docs resolve on a plain checkout (GitHub renders them as relative links)
    targets = re.findall(r"\]\(((?:docs|notebooks)/[^)#]+)", readme())
    assert "docs/model.md" in targets
    for target in targets:
        assert os.path.exists(os.path.join(ROOT, target)), target


def test_no_page_points_outside_the_repository():
    """Sources are cited by authors, year, title and journal, never by a file a reader of the repository
    does not have: every link target and code span of the README and the docs pages that climbs out of its
    folder (``../...``) resolves to a file inside the repository."""
    pages = [os.path.join(ROOT, "README.md")] + glob.glob(
        os.path.join(ROOT, "docs", "**", "*.md"), recursive=True
    )
    assert len(pages) > 5
    root = os.path.realpath(ROOT)
    for path in pages:
        with open(path, encoding="utf-8") as fh:
            text = fh.read()
        name = os.path.relpath(path, ROOT)
        # the other links are checked by the strict site build (it also resolves the pages the hook adds)
        links = re.findall(r"\]\(([^)#\s]+)", text) + re.findall(r"`([^`\n]+)`", text)
        for target in (t for t in links if t.startswith("../")):
            where = os.path.realpath(os.path.join(os.path.dirname(path), target))
            assert where == root or where.startswith(root + os.sep), f"{name} points outside: {target}"
            assert os.path.exists(where), f"{name} points to a file the repository does not have: {target}"

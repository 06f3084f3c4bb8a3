"""The docstrings read as written on the API pages, without building the site.

mkdocstrings renders every docstring as Markdown (`docstring_style: null`), so the reST roles of Sphinx
(:func:`x`, :class:`x`, ...) would show raw, double backticks render oddly, and two asterisks in one
paragraph (`λ*` ... `f*`) pair up into italics. These tests read the docstrings of every module of
jaxcorr/ (module, class, function and attribute docstrings, and `__doc__` assigned to an object) with the
`ast` module, so they catch a regression in seconds; tests/test_docs.py checks the built pages as well.
Cross-references are mkdocs-autorefs links, [`name`][jaxcorr.module.name]: the strict site build fails on
a target that no page renders, and a private target (`jaxcorr._worst`) is refused here, since no page
renders a private module.

Every public function of the top-level package has an example (a fenced `python` block) and states its
units; the examples run here. Those that compile the growth engine, FASTSIM or a time-domain pass take
seconds to a minute each and are marked slow (`pytest -m slow tests/test_docstrings.py`).
"""

import ast
import glob
import inspect
import os
import re
import subprocess
import sys
import types

import pytest

import jaxcorr

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ROLE = re.compile(r":(?:py:)?(?:func|class|mod|data|meth|attr|obj|exc|const|ref|term):`")
LINK_TARGET = re.compile(r"\]\[([^\]\s]+)\]")
FENCE = re.compile(r"^```.*?^```", re.MULTILINE | re.DOTALL)
CODE_SPAN = re.compile(r"`[^`]*`")
DOUBLE_BACKTICK = re.compile(r"(?<!`)``(?!`)")
# deliberate emphasis, *word* or *a few words*, opened after a space and closed before one
EMPHASIS = re.compile(r"(?<![\w*])\*\w[^*\n]*?\w\*(?![\w*])")
# an asterisk touching text on either side: `lambda*`, `f* = V / lambda*`, `x**2`, `*args` outside code
STRAY_ASTERISK = re.compile(r"\S\*|\*\S")


def docstrings():
    """(file, line, text) of every docstring of jaxcorr/, text as `inspect.cleandoc` gives it."""
    for path in sorted(glob.glob(os.path.join(ROOT, "jaxcorr", "**", "*.py"), recursive=True)):
        with open(path, encoding="utf-8") as fh:
            tree = ast.parse(fh.read())
        name = os.path.relpath(path, ROOT)
        for node in ast.walk(tree):
            if isinstance(node, ast.Expr):
                value = node.value
            elif isinstance(node, ast.Assign) and any(
                isinstance(t, ast.Attribute) and t.attr == "__doc__" for t in node.targets
            ):
                value = node.value
            else:
                continue
            if isinstance(value, ast.Constant) and isinstance(value.value, str):
                yield name, value.lineno, inspect.cleandoc(value.value)


DOCSTRINGS = list(docstrings())


def prose(text):
    """The text of a docstring outside fenced blocks, indented code blocks and code spans."""
    text = FENCE.sub("", text)
    lines = [line for line in text.split("\n") if not line.startswith("    ")]
    return CODE_SPAN.sub("", "\n".join(lines))


def test_the_docstrings_are_read():
    assert len(DOCSTRINGS) > 500
    assert any(name == os.path.join("jaxcorr", "_worst.py") for name, _, _ in DOCSTRINGS)


def test_no_rest_roles_in_docstrings():
    found = [f"{name}:{line}: {m.group(0)}" for name, line, text in DOCSTRINGS for m in ROLE.finditer(text)]
    assert found == []


def test_no_double_backticks_in_docstrings():
    found = [
        f"{name}:{line}" for name, line, text in DOCSTRINGS if DOUBLE_BACKTICK.search(FENCE.sub("", text))
    ]
    assert found == []


def test_no_stray_asterisks_in_docstring_prose():
    """`λ*`, `f*`, `*args` belong in code spans; a bare asterisk pairs with the next into italics."""
    found = []
    for name, line, text in DOCSTRINGS:
        rest = EMPHASIS.sub("", prose(text))
        found += [
            f"{name}:{line}: {rest[max(m.start() - 20, 0) : m.end() + 20]!r}"
            for m in STRAY_ASTERISK.finditer(rest)
        ]
    assert found == []


# Python-Markdown's emphasis by underscores: one not after a word character, closed by one not before one
UNDERSCORE_EMPHASIS = re.compile(r"(?<!\w)_(?!_)(.+?)(?<!_)_(?!\w)", re.DOTALL)


def test_no_underscore_pairs_in_docstring_prose():
    """`{load,creepage}_{force,...}` and `lag_<option>` in one paragraph make an italic span between."""
    found = []
    for name, line, text in DOCSTRINGS:
        for paragraph in prose(text).split("\n\n"):
            found += [f"{name}:{line}: {m.group(0)[:60]!r}" for m in UNDERSCORE_EMPHASIS.finditer(paragraph)]
    assert found == []


def test_checks_catch_what_they_look_for():
    assert ROLE.search("see :func:`w1` and :mod:`jaxcorr.wear`")
    assert UNDERSCORE_EMPHASIS.search("{load,creepage}_{force,wear} (complex); lag_<option> (complex)")
    assert not UNDERSCORE_EMPHASIS.search("Q^_P, W^_Omega and snake_case names")
    assert DOUBLE_BACKTICK.search("``w1``") and not DOUBLE_BACKTICK.search(FENCE.sub("", "```python\nx\n```"))
    assert STRAY_ASTERISK.search(EMPHASIS.sub("", prose("lambda*; f* = V / lambda*")))
    assert not STRAY_ASTERISK.search(EMPHASIS.sub("", prose("`λ*` and `f*`, a *deliberate* word, 2 * 3")))
    assert not STRAY_ASTERISK.search(prose("```python\nf(*args)\n```\n\n    x**2 in a code block"))


def test_links_point_at_public_names():
    """A link to a private module or name cannot resolve (no page renders it): plain code instead."""
    found = []
    for name, line, text in DOCSTRINGS:
        for target in LINK_TARGET.findall(text):
            if not target.startswith("jaxcorr") or any(part.startswith("_") for part in target.split(".")):
                found.append(f"{name}:{line}: {target}")
    assert found == []


PUBLIC_FUNCTIONS = [
    n
    for n in jaxcorr.__all__
    if callable(getattr(jaxcorr, n))
    and not inspect.isclass(getattr(jaxcorr, n))
    and not isinstance(getattr(jaxcorr, n), types.ModuleType)
]
# a unit or an SI statement: (m), m/s, m/N, W, Hz, rad/s, dB, (-), [-], ...
UNIT = re.compile(r"\b(?:m|m/s|m/N|N/m|N|W|Hz|rad/s|rad|dB|Pa|kg|J|s|SI)\b|\(-\)|\[-\]|\(-[;,)]|\(-, ")
# the examples that take more than a few seconds (growth engine, FASTSIM, time domain, gradients)
SLOW_EXAMPLES = {
    "w1",
    "re_w1",
    "growth_map",
    "worst_re_w1",
    "forecast",
    "years_to_threshold",
    "worst_growth",
    "worst_wavelength",
    "sensitivity",
    "optimise",
    "map_chunked",
    "parameter_sweep",
    "product_sweep",
    "make_plan",
    "simulate",
    "validation_table",
    "growth_exponent",
    "bogie_growth_exponent",
    "kalker_coefficients",
    "rolling_transfer",
    "wear_distribution",
}
# the examples that change the state of the process (the compilation cache's directory)
IN_SUBPROCESS = {"enable_compilation_cache"}


def examples(name):
    doc = inspect.getdoc(getattr(jaxcorr, name)) or ""
    return re.findall(r"^```python\n(.*?)^```", doc, re.MULTILINE | re.DOTALL)


def test_public_functions_are_listed():
    assert len(PUBLIC_FUNCTIONS) >= 40
    assert {"w1", "growth_map", "simulate", "forecast", "optimise"} <= set(PUBLIC_FUNCTIONS)
    assert SLOW_EXAMPLES | IN_SUBPROCESS <= set(PUBLIC_FUNCTIONS)


@pytest.mark.parametrize("name", PUBLIC_FUNCTIONS)
def test_public_function_has_an_example_and_units(name):
    doc = inspect.getdoc(getattr(jaxcorr, name))
    assert doc, name
    assert examples(name), f"{name}: no ```python example"
    assert UNIT.search(FENCE.sub("", doc)), f"{name}: no unit in the docstring"


@pytest.mark.parametrize(
    "name",
    [pytest.param(n, marks=pytest.mark.slow) if n in SLOW_EXAMPLES else n for n in PUBLIC_FUNCTIONS],
)
def test_public_function_example_runs(name, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # an example that writes a file writes it here
    for code in examples(name):
        if name in IN_SUBPROCESS:
            proc = subprocess.run(
                [sys.executable, "-c", code],
                cwd=tmp_path,
                env={**os.environ, "PYTHONPATH": os.pathsep.join([ROOT, os.environ.get("PYTHONPATH", "")])},
                capture_output=True,
                text=True,
                check=False,
            )
            assert proc.returncode == 0, proc.stderr[-3000:]
        else:
            exec(compile(code, f"<example of jaxcorr.{name}>", "exec"), {"__name__": "__main__"})  # noqa: S102

"""MkDocs hooks of the jaxcorr site (referenced from mkdocs.yml `hooks:`).

1. The notebooks live in `notebooks/` at the repository root, outside `docs_dir`. Each one is copied
   into a scratch folder and added to the site as `notebooks/<name>.ipynb`, where mkdocs-jupyter
   executes and renders it. The copy matters: the kernel runs in the notebook's folder, so whatever a
   notebook writes (notebook 03 saves `best.toml`) lands in the scratch folder, not in the clone.
2. The API pages are generated: every nav entry `api/<a>/<b>.md` that has no file in `docs/` becomes a
   page holding `::: jaxcorr.<a>.<b>` (mkdocstrings). The list of documented modules is therefore the
   nav of mkdocs.yml, and nothing else: renaming a module is one edit there. A package page shows its
   public submodules, except where they have pages of their own (`jaxcorr.creep`: each creep module is
   a nav entry), so that no object is rendered twice.
3. The benchmark scripts in `benchmarks/` are copied into the site as plain files, so that the
   performance page links to the code it reports on.
"""

import json
import os
import shutil
import tempfile

from mkdocs.plugins import event_priority
from mkdocs.structure.files import File

NOTEBOOK_DIR = "notebooks"
SCRIPT_DIR = "benchmarks"  # its scripts are published as plain files, so that the pages can link to them
_SCRATCH = []


def _nav_paths(nav):
    """Every page path (str) in a nav tree of lists, dicts and strings."""
    if isinstance(nav, str):
        yield nav
    elif isinstance(nav, list):
        for item in nav:
            yield from _nav_paths(item)
    elif isinstance(nav, dict):
        for item in nav.values():
            yield from _nav_paths(item)


def _copy_notebook(source, target):
    """Copy a notebook, giving its cells the ids that nbformat 4.5 requires (the sources have none)."""
    with open(source, encoding="utf-8") as fh:
        nb = json.load(fh)
    nb["nbformat_minor"] = max(nb["nbformat_minor"], 5)
    for i, cell in enumerate(nb["cells"]):
        cell.setdefault("id", f"cell-{i}")
    with open(target, "w", encoding="utf-8") as fh:
        json.dump(nb, fh)


def _api_module(src_uri):
    return "jaxcorr." + src_uri[len("api/") : -len(".md")].replace("/", ".")


def _api_page(src_uri, documented=()):
    """The page of one module; a package whose submodules have pages of their own leaves them out."""
    module = _api_module(src_uri)
    page = f"# `{module}`\n\n::: {module}\n"
    if any(other.startswith(module + ".") for other in documented):
        page += "    options:\n      show_submodules: false\n"
    return page


@event_priority(100)  # before mkdocs-jupyter's on_files, which must see the notebooks
def on_files(files, config):
    root = os.path.dirname(config.config_file_path)
    source = os.path.join(root, NOTEBOOK_DIR)
    scratch = tempfile.mkdtemp(prefix="jaxcorr-notebooks-")
    _SCRATCH.append(scratch)
    os.mkdir(os.path.join(scratch, NOTEBOOK_DIR))
    for name in sorted(os.listdir(source)):
        if name.endswith(".ipynb"):
            path = f"{NOTEBOOK_DIR}/{name}"
            _copy_notebook(os.path.join(source, name), os.path.join(scratch, path))
            files.append(
                File(
                    path,
                    src_dir=scratch,
                    dest_dir=config.site_dir,
                    use_directory_urls=config.use_directory_urls,
                )
            )
    for name in sorted(os.listdir(os.path.join(root, SCRIPT_DIR))):
        if name.endswith(".py"):
            files.append(
                File(
                    f"{SCRIPT_DIR}/{name}",
                    src_dir=root,
                    dest_dir=config.site_dir,
                    use_directory_urls=config.use_directory_urls,
                )
            )
    api = [p for p in _nav_paths(config.nav or []) if p.startswith("api/") and p.endswith(".md")]
    documented = [_api_module(p) for p in api]
    for path in api:
        if files.get_file_from_path(path) is None:
            files.append(File.generated(config, path, content=_api_page(path, documented)))
    return files


def on_post_build(config):
    while _SCRATCH:
        shutil.rmtree(_SCRATCH.pop(), ignore_errors=True)


def on_build_error(error):
    on_post_build(None)

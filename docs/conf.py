"""Sphinx configuration of the crankfilm documentation.

Build with ``sphinx-build -W -b html docs docs/_build/html`` (from the repository root).
Three pages are generated at build time from the code, so they cannot drift from it:
the validation tables (:mod:`crankfilm.validation`), the case-file reference (the case
schema) and the CLI reference (the typer app, through sphinxcontrib-typer).
"""

from __future__ import annotations

import sys
import tomllib
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))

project = "crankfilm"
author = "crankfilm developers"
copyright = "2026, crankfilm developers"  # noqa: A001 (Sphinx's name)
# From pyproject.toml: the build may read the package from the source tree, uninstalled.
with open(HERE.parent / "pyproject.toml", "rb") as fh:
    release = tomllib.load(fh)["project"]["version"]
version = release

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx-mathjax-offline",  # MathJax served from the site itself, no CDN
    "numpydoc",
    "sphinxcontrib.typer",
    "sphinx_gallery.gen_gallery",
    "crankfilm_docs",  # docs/_ext: the generated pages
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "_generated", "auto_examples/*.ipynb",
                    "auto_examples/*.py", "auto_examples/*.zip", "auto_examples/*.json",
                    "auto_examples/*.md5"]

myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 3

autosummary_generate = True
autodoc_typehints = "none"  # numpydoc writes the types from the docstrings
autodoc_default_options = {"members": True, "inherited-members": False}
numpydoc_show_class_members = False
numpydoc_validation_checks: set[str] = set()

html_theme = "pydata_sphinx_theme"
html_title = f"crankfilm {release}"
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "navbar_end": ["theme-switcher", "navbar-icon-links"],
    # one header row down to a 1400 px window: four pages in the bar, the rest under
    # "More", and the search as an icon (its field needs a second row)
    "header_links_before_dropdown": 4,
    "navbar_persistent": ["search-button"],
    "icon_links": [],
}
html_context = {"default_mode": "auto"}  # an empty mode makes the theme log an error
html_favicon = "_static/crankfilm.svg"
html_logo = "_static/crankfilm.svg"
html_static_path = ["_static"]
html_css_files = ["crankfilm.css"]  # wide equations, tables and help text scroll in their box
html_show_sourcelink = False

sphinx_gallery_conf = {
    # two examples at a time (joblib): the kernels' first compilation on a fresh machine
    # overlaps; each example's child processes start with "spawn" (docs/_ext/gallery_reset)
    "parallel": 2,
    "reset_modules": ("matplotlib", "gallery_reset.spawn_children"),
    "examples_dirs": ["../examples"],
    "gallery_dirs": ["auto_examples"],
    "filename_pattern": r"/plot_",
    "ignore_pattern": r"__init__\.py",
    "within_subsection_order": "FileNameSortKey",
    "abort_on_example_error": True,
    "download_all_examples": False,
    "show_memory": False,
    "remove_config_comments": True,
    "matplotlib_animations": False,
    # the timing pages load jQuery and DataTables from CDNs: the site must work offline
    "write_computation_times": False,
    # each figure also at twice the resolution, served to high-density screens
    "image_srcset": ["2x"],
}


def _top_section(env, docname: str) -> str | None:
    """The page of the root's toctree that ``docname`` lies under (itself, if there)."""
    parents: dict[str, str] = {}
    for parent, children in env.toctree_includes.items():
        for child in children:
            parents.setdefault(child, parent)
    seen = {docname}
    while parents.get(docname) not in (None, env.config.root_doc):
        docname = parents[docname]
        if docname in seen:  # a toctree cycle: no section to speak of
            return None
        seen.add(docname)
    return docname if parents.get(docname) == env.config.root_doc else None


def _drop_empty_section_nav(app, pagename, templatename, context, doctree) -> None:
    """No primary sidebar where the page's section has no sub-pages: the theme would show
    an empty "Section Navigation" column and squeeze the article beside it."""
    top = _top_section(app.env, pagename)
    if top is None or not app.env.toctree_includes.get(top):
        context["sidebars"] = []


def setup(app):
    app.connect("html-page-context", _drop_empty_section_nav)

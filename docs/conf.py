"""Sphinx configuration of the ddecont documentation.

Build (after ``pip install -e ".[docs]"``)::

    sphinx-build -b html docs docs/_build/html

The CLI reference (``cli.rst``) is generated from the argument parser by
``scripts/gen_cli_reference.py``; the API reference is read from the numpydoc docstrings.
"""

import os
import sys

sys.path.insert(0, os.path.abspath(".."))
os.environ.setdefault("MPLBACKEND", "Agg")

project = "ddecont"
author = "ddecont developers"
copyright = "2026, ddecont developers"
try:
    from ddecont import __version__ as release
except ImportError:  # pragma: no cover
    release = "unknown"
version = release

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
]
napoleon_google_docstring = False
napoleon_numpy_docstring = True
napoleon_use_ivar = True
autodoc_member_order = "bysource"
autodoc_default_options = {"members": True, "undoc-members": False, "show-inheritance": False}
autodoc_typehints = "description"
exclude_patterns = ["_build"]
html_theme = "alabaster"
html_static_path = []
html_theme_options = {"description": "stability and bifurcation analysis of DDEs",
                      "page_width": "1100px"}
nitpicky = False

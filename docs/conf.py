"""Sphinx configuration of the jenga_gym docs site: ``sphinx-build -W -b html docs docs/_build/html``
(warnings are errors, as CI builds it; tests/test_docs.py)."""

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))  # the checkout's packages, installed or not

project = "jenga_gym"
author = "the jenga_gym developers"
extensions = ["sphinx.ext.autodoc", "sphinx.ext.napoleon", "myst_parser"]
source_suffix = {".md": "markdown"}
exclude_patterns = ["_build"]
myst_enable_extensions = ["colon_fence"]
myst_heading_anchors = 3
# The docstrings are reST with SB3's :param: fields; the classes' own order reads best.
autodoc_member_order = "bysource"
autodoc_typehints = "description"
autodoc_inherit_docstrings = False  # Gymnasium's own docstrings are not this reST
napoleon_google_docstring = False
html_theme = "furo"
html_title = "jenga_gym"

"""Sphinx configuration of the vdc documentation site.

Build it with ``python -m sphinx -W --keep-going -b html docs docs/_build/html`` (the README's
docs command): warnings are errors, so a broken cross-reference, an undocumented parameter or
an example that fails stops the build.
"""

import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
sys.path.insert(0, str(DOCS / "_ext"))

import vdc  # noqa: E402

project = "vdc"
author = "the vdc developers"
copyright = "2026, the vdc developers"
release = vdc.__version__
version = release

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "numpydoc",
    "sphinx.ext.viewcode",
    "sphinx.ext.mathjax",
    "vdc_docstrings",
    "vdc_api",
    "vdc_gallery",
    "vdc_parameter_docs",
    "vdc_results",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["_build", "README.md"]
root_doc = "index"

myst_enable_extensions = ["dollarmath"]
myst_heading_anchors = 3

autodoc_member_order = "bysource"
autodoc_typehints = "none"
autodoc_default_options = {"exclude-members": "__init__"}

numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False

nitpicky = True
nitpick_ignore_regex = [
    # private helpers are not in the reference (a private base class, a private method)
    (r"py:.*", r"(.*\.)?_[A-Za-z]\w*(\..*)?"),
    # bases and types from the standard library and the dependencies (no intersphinx offline)
    (r"py:.*", r"(collections|typing|enum|abc|numpy|casadi|control|scipy|pandas)(\..*)?"),
]

html_theme = "furo"
html_title = f"vdc {release}"
html_show_sourcelink = True


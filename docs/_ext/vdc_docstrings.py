"""The docstrings' own conventions, made valid reStructuredText before numpydoc reads them.

vdc's docstrings write ``|x|`` for an absolute value or a norm, which reStructuredText would
read as a substitution reference: every ``|`` outside double-backtick literals is escaped.
"""

from __future__ import annotations


def escape_bars(text: str) -> str:
    """``text`` with every ``|`` outside double-backtick literals escaped.

    Parameters
    ----------
    text : str
        One line of a docstring (a literal does not span lines in vdc's docstrings).
    """
    parts = text.split("``")
    return "``".join(part if literal % 2 else part.replace("|", r"\|")
                     for literal, part in enumerate(parts))


def _escape_docstring(app, what, name, obj, options, lines):
    lines[:] = [escape_bars(line) for line in lines]


def setup(app):
    """Register the escape, after the protocol docstrings are filled in and before numpydoc.

    Parameters
    ----------
    app : sphinx.application.Sphinx
        The application being set up.
    """
    app.connect("autodoc-process-docstring", _escape_docstring, priority=300)
    return {"parallel_read_safe": True, "parallel_write_safe": True}

"""Names of a package loaded from their modules on first use (PEP 562).

``from controllers import RuleBasedABS`` should not pay for python-control and OSQP: every
package of ``controllers`` lists its public names with their home module (``HOMES``) and
loads a module only when one of its names is first asked for.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping

__all__ = ["lazy_exports"]


def lazy_exports(package: str, homes: Mapping[str, str]) -> tuple[Callable, Callable]:
    """(``__getattr__``, ``__dir__``) of ``package`` (its ``__name__``), which loads each name
    of ``homes`` (name → module, relative to the package) on first use and keeps it.

    Parameters
    ----------
    package : str
        The package's ``__name__``.
    homes : mapping of str to str
        Name → its module, relative to the package.
    """
    namespace = importlib.import_module(package).__dict__

    def __getattr__(name: str):
        if name in homes:
            value = getattr(importlib.import_module(f"{package}.{homes[name]}"), name)
            namespace[name] = value
            return value
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    def __dir__() -> list[str]:
        return sorted({*namespace, *homes})

    return __getattr__, __dir__

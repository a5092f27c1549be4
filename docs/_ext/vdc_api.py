"""The API reference, written from the packages' own lists of public names.

Every public module of ``vdc``, ``controllers`` and ``linear_models`` (no part of its dotted
name starting with ``_``) gets one page, grouped as the packages are: a package's page shows its
docstring, the public names it exports with a link to the module that defines each, and its
subpackages and modules; a module's page documents the public names whose home it is
(:func:`home_of`). So every public name is documented exactly once, at its home, and found from
every package that exports it.

The pages are generated into ``docs/api/`` when the build starts (``builder-inited``) and are not
kept in git.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import re
import shutil
from collections import defaultdict
from functools import cache
from pathlib import Path

from vdc_docstrings import escape_bars

PACKAGES = ("vdc", "controllers", "linear_models")
"""The top-level packages of the reference, in the order of the index."""

API_FOLDER = "api"
"""The folder of the generated pages, relative to the docs source folder."""


def public_modules(package: str) -> list[str]:
    """``package`` and every module and subpackage below it whose dotted name has no part
    starting with ``_``, sorted.

    Parameters
    ----------
    package : str
        The dotted name of an importable package.
    """
    root = importlib.import_module(package)
    names = [package]
    for found in pkgutil.walk_packages(root.__path__, f"{package}."):
        if not any(part.startswith("_") for part in found.name.split(".")):
            names.append(found.name)
    return sorted(names)


def exported_names(module_name: str) -> list[str]:
    """The public names of a module: its ``__all__`` (sorted).

    Parameters
    ----------
    module_name : str
        The dotted name of the module.
    """
    module = importlib.import_module(module_name)
    return sorted(getattr(module, "__all__", ()))


def exported_value(module_name: str, name: str):
    """The value of ``name`` exported by ``module_name``.

    A package that loads its names on first use (``HOMES``: name → module) may have a module
    of the same name as one of its functions (``controllers.optimal.lqr``); the name is then
    the function the package's list points to, not the module.

    Parameters
    ----------
    module_name : str
        The dotted name of the module that exports the name.
    name : str
        The exported name.
    """
    module = importlib.import_module(module_name)
    homes = getattr(module, "HOMES", {})
    if name in homes:
        return getattr(importlib.import_module(f"{module_name}.{homes[name]}"), name)
    return getattr(module, name)


def home_of(module_name: str, name: str) -> str:
    """The module whose page documents ``name`` of ``module_name``'s ``__all__``.

    A class or function is documented where it is defined (its ``__module__``), a constant or
    an alias (``MPCSolution = PredictiveSolution``) in the module that a package's ``HOMES``
    list points to; where that module is not public, in
    ``module_name`` itself.

    Parameters
    ----------
    module_name : str
        The dotted name of the module that exports the name.
    name : str
        The exported name.
    """
    value = exported_value(module_name, name)
    if (inspect.isclass(value) or inspect.isfunction(value)) and value.__name__ == name:
        home = value.__module__
    else:
        homes = getattr(importlib.import_module(module_name), "HOMES", {})
        home = home_of(f"{module_name}.{homes[name]}", name) if name in homes else module_name
    return home if home in all_public_modules() else module_name


@cache
def all_public_modules() -> tuple[str, ...]:
    """Every public module of the three packages, in the order of the index."""
    return tuple(module for package in PACKAGES for module in public_modules(package))


@cache
def documented_names() -> dict[str, tuple[str, ...]]:
    """Every public name by the module whose page documents it: the names of every public
    module's ``__all__``, each at its home (:func:`home_of`), so a name that a package exports
    is documented even where its defining module does not list it."""
    found = defaultdict(set)
    for module_name in all_public_modules():
        for name in exported_names(module_name):
            found[home_of(module_name, name)].add(name)
    return {module: tuple(sorted(names)) for module, names in found.items()}


def defined_names(module_name: str) -> tuple[str, ...]:
    """The names documented on ``module_name``'s page (see :func:`documented_names`).

    Parameters
    ----------
    module_name : str
        The dotted name of the module.
    """
    return documented_names().get(module_name, ())


def role_of(module_name: str, name: str) -> str:
    """The Python-domain role that links to ``name`` (``class``, ``func`` or ``data``).

    Parameters
    ----------
    module_name : str
        The dotted name of a module that exports the name.
    name : str
        The exported name.
    """
    value = exported_value(module_name, name)
    if inspect.isclass(value):
        return "class"
    if callable(value):
        return "func"
    return "data"


def summary_of(module_name: str, name: str) -> str:
    """The first line of an exported name's docstring, ready for reStructuredText (``|``
    escaped, as in the docstrings).

    Parameters
    ----------
    module_name : str
        The dotted name of a module that exports the name.
    name : str
        The exported name.
    """
    value = exported_value(module_name, name)
    if not (inspect.isclass(value) or inspect.isfunction(value)):
        return "a constant"
    lines = (inspect.getdoc(value) or "").strip().split("\n\n")[0].split("\n")
    text = " ".join(line.strip() for line in lines)
    home = home_of(module_name, name)

    def qualified(role) -> str:  # a reference as the home module would resolve it
        kind, target = role.groups()
        if target.startswith(PACKAGES):
            return role.group(0)
        return f":{kind}:`~{home}.{target}`"

    return escape_bars(re.sub(r":(\w+):`~?([^`<>]+)`", qualified, text))


def _title(text: str, underline: str) -> list[str]:
    return [text, underline * len(text), ""]


def page_text(module_name: str, children: list[str]) -> str:
    """The reStructuredText of one module's page.

    Parameters
    ----------
    module_name : str
        The dotted name of the module.
    children : list of str
        Its direct subpackages and modules (for a package; empty for a module).
    """
    lines = _title(f"``{module_name}``", "=")
    lines += [f".. automodule:: {module_name}", "   :no-members:", ""]
    homes = {name: home_of(module_name, name) for name in exported_names(module_name)}
    elsewhere = {name: home for name, home in homes.items() if home != module_name}
    if elsewhere:
        lines += [".. rubric:: Exported here, defined in a module below", ""]
        for name, home in elsewhere.items():
            lines.append(f"- :py:{role_of(module_name, name)}:`~{home}.{name}` — "
                         f"{summary_of(module_name, name)} (``{home}``)")
        lines.append("")
    if children:
        lines += [".. rubric:: Modules", "", ".. toctree::", "   :maxdepth: 1", ""]
        lines += [f"   {child}" for child in children]
        lines.append("")
    constants = documented_constants(module_name)
    if constants:
        lines += [".. rubric:: Module constants", ""]
        lines += [f".. autodata:: {module_name}.{name}\n" for name in constants]
    for name in defined_names(module_name):
        directive = {"class": "autoclass", "func": "autofunction", "data": "autodata"}[
            role_of(module_name, name)]
        lines += [f".. {directive}:: {module_name}.{name}"]
        if directive == "autoclass":
            lines += ["   :members:", "   :show-inheritance:"]
        lines.append("")
    return "\n".join(lines)


def write_pages(source_folder: Path) -> None:
    """Write every page of the reference and its index into ``source_folder/api``.

    Parameters
    ----------
    source_folder : pathlib.Path
        The docs source folder (where ``conf.py`` is).
    """
    folder = source_folder / API_FOLDER
    shutil.rmtree(folder, ignore_errors=True)
    folder.mkdir()
    modules = all_public_modules()
    for module_name in modules:
        children = [m for m in modules if m.startswith(f"{module_name}.")
                    and m.count(".") == module_name.count(".") + 1]
        (folder / f"{module_name}.rst").write_text(page_text(module_name, children),
                                                   encoding="utf-8")
    index = _title("API reference", "=") + [
        "Every public name of the three packages, documented once in the module that defines "
        "it and listed on each package that exports it. ``controllers`` exports every "
        "controller flat (``from controllers import ESC``), and ``linear_models`` every "
        "builder (``import linear_models as lm``). Every name from A to Z: :ref:`genindex`.",
        "",
        ".. toctree::",
        "   :maxdepth: 2",
        "",
        *(f"   {package}" for package in PACKAGES),
        "",
    ]
    (folder / "index.rst").write_text("\n".join(index), encoding="utf-8")


def home_target(target: str, module_name: str | None = None,
                class_name: str | None = None) -> str | None:
    """The dotted name at which ``target`` is documented: its home module and qualified name.

    A docstring may name an object where users import it (``vdc.simulate``,
    ``vdc.plants.PlanarVehicle``) or, unqualified, in its own module or class (``wire``,
    ``step``); the reference documents each object once, where it is defined.

    Parameters
    ----------
    target : str
        The dotted name as written (``~`` already removed).
    module_name : str, optional
        The module of the docstring, for an unqualified name.
    class_name : str, optional
        The class of the docstring, for a method or attribute named without its class.
    """
    candidates = [target]
    if module_name and class_name:
        candidates.append(f"{module_name}.{class_name}.{target}")
    if module_name:
        candidates.append(f"{module_name}.{target}")
    for candidate in candidates:
        value = _import_dotted(candidate)
        if value is None:
            continue
        home = getattr(value, "__module__", None)
        qualified = getattr(value, "__qualname__", None)
        if inspect.ismodule(value):
            return value.__name__
        if isinstance(home, str) and isinstance(qualified, str):
            return f"{home}.{qualified}"
    return None


def _import_dotted(dotted: str):
    parts = dotted.split(".")
    for split in range(len(parts), 0, -1):
        try:
            value = importlib.import_module(".".join(parts[:split]))
        except ImportError:
            continue
        try:
            for attribute in parts[split:]:
                value = getattr(value, attribute)
        except AttributeError:
            return None
        return value
    return None


def _resolve_exported(app, env, node, contnode):
    if node.get("refdomain") != "py":
        return None
    target = node["reftarget"].lstrip("~.")
    module_name, class_name = node.get("py:module"), node.get("py:class")
    homes = [home_target(target, module_name, class_name)]
    if node["reftype"] in ("attr", "meth") and "." in target:
        # an attribute the reference does not list (set in __init__): its class's entry
        homes.append(home_target(target.rpartition(".")[0], module_name, class_name))
    elif node["reftype"] == "attr" and module_name and class_name:
        homes.append(home_target(class_name, module_name))
    domain = env.get_domain("py")
    for home in homes:
        if home is None or home == node["reftarget"]:
            continue
        for role in ("obj", node["reftype"]):
            found = domain.resolve_xref(env, node["refdoc"], app.builder, role, home,
                                        node.copy(), contnode)
            if found is not None:
                return found
    return None


def documented_constants(module_name: str) -> list[str]:
    """The module-level names of ``module_name`` with a docstring under them that its page
    does not already document (settings and tables such as ``TURNING_WEIGHT``).

    Parameters
    ----------
    module_name : str
        The dotted name of the module.
    """
    from sphinx.pycode import ModuleAnalyzer

    try:
        documented = ModuleAnalyzer.for_module(module_name).find_attr_docs()
    except Exception:  # noqa: BLE001 - no source to read: no documented constants
        return []
    shown = set(defined_names(module_name))
    return sorted(name for (scope, name) in documented
                  if scope == "" and not name.startswith("_") and name not in shown)


def _generate(app) -> None:
    write_pages(Path(app.srcdir))


def missing_names(documented: set[str]) -> list[str]:
    """The public names (``module.name`` of every public module's ``__all__``) whose home entry
    is not among ``documented``, the dotted names the reference describes.

    Parameters
    ----------
    documented : set of str
        The dotted names of the objects the built reference describes.
    """
    missing = []
    for module_name in all_public_modules():
        for name in exported_names(module_name):
            if f"{home_of(module_name, name)}.{name}" not in documented:
                missing.append(f"{module_name}.{name}")
    return missing


def _check_every_name_is_documented(app, env) -> None:
    from sphinx.util import logging

    documented = set(env.get_domain("py").objects)
    for name in missing_names(documented):
        logging.getLogger(__name__).warning(f"{name} is public but not in the API reference",
                                            type="vdc", subtype="api")


def setup(app):
    """Register the page generator with Sphinx.

    Parameters
    ----------
    app : sphinx.application.Sphinx
        The application being set up.
    """
    app.connect("builder-inited", _generate)
    app.connect("missing-reference", _resolve_exported)
    app.connect("env-check-consistency", _check_every_name_is_documented)
    return {"parallel_read_safe": True, "parallel_write_safe": True}

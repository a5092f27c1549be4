"""Every parameter documented, every documented parameter real: the check on the docstrings.

The rule, for every public function, class and public method of ``vdc``, ``controllers`` and
``linear_models`` (the names of each public module's ``__all__``, at the module that defines
them, and the methods their classes define):

- each parameter of its signature (besides ``self`` and ``cls``) is an entry of the docstring's
  ``Parameters`` or ``Other Parameters`` section (``a, b : float`` documents both). A class is
  checked on its constructor, in the class docstring; the fields of a dataclass or named tuple
  may instead be documented as ``Attributes`` entries or by the string under the field. A method
  that overrides a method of a base class, or implements one of a protocol's methods
  (:data:`PROTOCOLS`), with the same parameters, is documented by that method's docstring;
- each entry of ``Parameters`` and ``Other Parameters`` names a parameter of the signature.

The same function, :func:`problems`, serves the test (``tests/test_docstring_parameters.py``)
and the documentation build, where each problem is a warning (an error under ``-W``).
"""

from __future__ import annotations

import dataclasses
import importlib
import inspect
import warnings
from functools import cache

import vdc_api
from numpydoc.docscrape import NumpyDocString
from vdc_api import PACKAGES

PROTOCOLS = ("vdc.tires.base.TireModel", "vdc.simulation.controller.Controller",
             "controllers.yaw.interfaces.YawMomentLaw",
             "controllers.yaw.interfaces.BrakeAllocation")
"""Protocols whose methods document the methods that implement them."""

PARAMETER_SECTIONS = ("Parameters", "Other Parameters")
"""The numpydoc sections whose entries are parameters."""


def _names(entry_name: str) -> set[str]:
    return {part.strip().strip("`").lstrip("*") for part in entry_name.split(",")} - {""}


def _section_names(docstring: str | None, sections: tuple[str, ...]) -> set[str]:
    if not docstring:
        return set()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        parsed = NumpyDocString(inspect.cleandoc(docstring))
    return {name for section in sections for entry in parsed[section]
            for name in _names(entry.name)}


def _signature_names(function, method: bool = False) -> list[str]:
    try:
        names = list(inspect.signature(function).parameters)
    except (TypeError, ValueError):
        return []
    return names[1:] if method and names and names[0] in ("self", "cls") else names


def _ours(value) -> bool:
    return str(getattr(value, "__module__", "")).split(".")[0] in PACKAGES


def _constructor_owner(klass: type) -> type | None:
    if getattr(klass, "_is_protocol", False):
        return None  # a protocol is not constructed
    for base in klass.__mro__:
        if base is object:
            return None
        if "__init__" in vars(base) or "__new__" in vars(base):
            return base if _ours(base) else None
    return None


@cache
def _field_docstrings(klass: type) -> frozenset[str]:
    """Fields of ``klass`` and its bases that have a docstring under them."""
    from sphinx.pycode import ModuleAnalyzer

    documented = set()
    for base in klass.__mro__:
        if not _ours(base):
            continue
        try:
            analyzer = ModuleAnalyzer.for_module(base.__module__)
        except Exception:  # noqa: BLE001 - no source: nothing documented there
            continue
        documented |= {name for (scope, name) in analyzer.find_attr_docs()
                       if scope == base.__qualname__}
    return frozenset(documented)


def _is_record(klass: type) -> bool:
    return dataclasses.is_dataclass(klass) or (issubclass(klass, tuple)
                                               and hasattr(klass, "_fields"))


@cache
def _protocols() -> dict[str, type]:
    """The classes of :data:`PROTOCOLS`, by dotted name."""
    found = {}
    for dotted in PROTOCOLS:
        module_name, _, class_name = dotted.rpartition(".")
        found[dotted] = getattr(importlib.import_module(module_name), class_name)
    return found


def _declares(protocol: type, name: str) -> bool:
    """Whether ``protocol`` declares the method ``name`` (not a dunder typing adds, such as
    ``__init__``)."""
    return name in vars(protocol) and not (name.startswith("__") and name.endswith("__"))


def _protocol_of(name: str) -> str | None:
    """The first protocol with a method ``name`` (its dotted name), or None."""
    return next((dotted for dotted, protocol in _protocols().items()
                 if _declares(protocol, name)), None)


def _protocol_methods(name: str) -> list:
    return [vars(protocol)[name] for protocol in _protocols().values()
            if _declares(protocol, name)]


def _inherited_documentation(klass: type, name: str, parameters: list[str]) -> set[str]:
    candidates = [vars(base)[name] for base in klass.__mro__[1:]
                  if _ours(base) and name in vars(base)]
    candidates += _protocol_methods(name)
    documented = set()
    for candidate in candidates:
        function = inspect.unwrap(getattr(candidate, "__func__", candidate))
        if _signature_names(function, method=True) == parameters:
            documented |= _section_names(function.__doc__, PARAMETER_SECTIONS)
    return documented


def problems(value, klass: type | None = None, name: str | None = None) -> list[str]:
    """What is wrong with the parameters' documentation of a function, class or method.

    Parameters
    ----------
    value : object
        The function or class (or, with ``klass``, the method as found in the class body).
    klass : type, optional
        The class that defines the method ``value``.
    name : str, optional
        The method's name in ``klass``.
    """
    if inspect.isclass(value):
        owner = _constructor_owner(value)
        if owner is None:
            return []
        parameters = _signature_names(value)
        documented = _section_names(value.__doc__, PARAMETER_SECTIONS)
        listed_as_parameters = set(documented)
        if _is_record(value):  # fields are inherited with their documentation
            for base in value.__mro__:
                if _ours(base):
                    documented |= _section_names(base.__doc__, (*PARAMETER_SECTIONS,
                                                                "Attributes"))
            documented |= _field_docstrings(value)
    else:
        function = inspect.unwrap(getattr(value, "__func__", value))
        if isinstance(value, property) or not callable(function):
            return []
        parameters = _signature_names(function, method=klass is not None)
        listed_as_parameters = _section_names(function.__doc__, PARAMETER_SECTIONS)
        documented = set(listed_as_parameters)
        if klass is not None and not set(parameters) <= documented:
            documented |= _inherited_documentation(klass, name, parameters)
    found = []
    missing = [parameter for parameter in parameters if parameter not in documented]
    if missing:
        found.append(f"parameters not documented: {', '.join(missing)}")
    unknown = sorted(listed_as_parameters - set(parameters))
    if unknown:
        found.append(f"documented parameters that do not exist: {', '.join(unknown)}")
    return found


def public_objects() -> dict[str, tuple]:
    """Every checked object by its dotted name: ``(value, klass, method name)``.

    The functions and classes of every public module's ``__all__`` that the module defines,
    and the public methods (and static and class methods) that those classes define.
    """
    found = {}
    for module_name in vdc_api.all_public_modules():
        module = importlib.import_module(module_name)
        for name in vdc_api.defined_names(module_name):
            value = getattr(module, name)
            if not (inspect.isclass(value) or inspect.isfunction(value)):
                continue
            found[f"{module_name}.{name}"] = (value, None, None)
            if inspect.isclass(value):
                for member, attribute in vars(value).items():
                    function = getattr(attribute, "__func__", attribute)
                    if not member.startswith("_") and inspect.isfunction(function):
                        found[f"{module_name}.{name}.{member}"] = (attribute, value, member)
    return found


def all_problems() -> dict[str, list[str]]:
    """The problems of every checked object that has one, by dotted name."""
    return {dotted: found for dotted, (value, klass, name) in public_objects().items()
            if (found := problems(value, klass, name))}


def _report(app) -> None:
    from sphinx.util import logging

    logger = logging.getLogger(__name__)
    for dotted, found in sorted(all_problems().items()):
        for problem in found:
            logger.warning(f"{dotted}: {problem}", type="vdc", subtype="parameters")


def _show_implementations(app, what, name, obj, skip, options):
    """An undocumented method that implements a protocol's method is shown (with the
    protocol's docstring, :func:`_protocol_docstring`)."""
    if (skip and what == "class" and inspect.isfunction(obj) and not obj.__doc__
            and _protocol_of(name) is not None):
        return False
    return None


def _protocol_docstring(app, what, name, obj, options, lines):
    if what != "method" or any(line.strip() for line in lines):
        return
    method = name.rpartition(".")[2]
    protocol = _protocol_of(method)
    if protocol is None:
        return
    docstring = vars(_protocols()[protocol])[method].__doc__
    lines[:] = [f"Implements :meth:`{protocol}.{method}`.", "",
                *inspect.cleandoc(docstring or "").splitlines()]


def setup(app):
    """Register the check with Sphinx (run once the sources are read).

    Parameters
    ----------
    app : sphinx.application.Sphinx
        The application being set up.
    """
    app.connect("builder-inited", _report)
    app.connect("autodoc-skip-member", _show_implementations)
    app.connect("autodoc-process-docstring", _protocol_docstring, priority=200)
    return {"parallel_read_safe": True, "parallel_write_safe": True}

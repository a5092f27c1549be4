"""The checks of every package: parameter dataclasses in ``__post_init__``, functions and
controllers on their arguments.

The field checks raise :class:`vdc.errors.ParameterError` naming the class, the field, the value
found and the range expected; the argument checks (``*_argument``) name the argument instead;
:func:`choice_argument` raises :class:`vdc.errors.ChoiceError` with the nearest valid name.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Iterable
from numbers import Real

from vdc.errors import ChoiceError, ConfigError, ParameterError, did_you_mean

__all__ = [
    "choice_argument",
    "known_fields",
    "instance_argument",
    "nonnegative_argument",
    "positive_argument",
    "refuse_unused_settings",
    "require_finite_fields",
    "require_in_range",
    "require_nonnegative",
    "require_positive",
]


def _value(obj: object, name: str) -> float:
    return getattr(obj, name)


def _fail(obj: object, name: str, expected: str) -> ParameterError:
    value = _value(obj, name)
    return ParameterError(f"{type(obj).__name__}.{name} must be {expected}; got {value!r}")


def require_finite_fields(obj: object) -> None:
    """Every ``float`` field of the dataclass ``obj`` holds a finite real number.

    A string, ``None`` or other non-number in a float field, NaN and ±inf all raise.

    Parameters
    ----------
    obj : object
        The dataclass instance.
    """
    for field in dataclasses.fields(obj):
        if field.type not in ("float", float):
            continue
        value = getattr(obj, field.name)
        if isinstance(value, bool) or not isinstance(value, Real):
            raise _fail(obj, field.name, "a real number")
        if not math.isfinite(value):
            raise _fail(obj, field.name, "a finite number")


def require_positive(obj: object, *names: str) -> None:
    """Each named field is > 0.

    Parameters
    ----------
    obj : object
        The dataclass instance.
    names : str
        The fields.
    """
    for name in names:
        if not _value(obj, name) > 0:
            raise _fail(obj, name, "> 0")


def require_nonnegative(obj: object, *names: str) -> None:
    """Each named field is >= 0.

    Parameters
    ----------
    obj : object
        The dataclass instance.
    names : str
        The fields.
    """
    for name in names:
        if not _value(obj, name) >= 0:
            raise _fail(obj, name, ">= 0")


def require_in_range(
    obj: object, name: str, lower: float, upper: float, *, open_lower: bool = False,
    open_upper: bool = False,
) -> None:
    """The named field lies in the interval from ``lower`` to ``upper`` (closed unless said).

    Parameters
    ----------
    obj : object
        The dataclass instance.
    name : str
        The field.
    lower, upper : float
        The interval's ends.
    open_lower, open_upper : bool
        Whether each end is excluded.
    """
    value = _value(obj, name)
    above = value > lower if open_lower else value >= lower
    below = value < upper if open_upper else value <= upper
    if not (above and below):
        left = "(" if open_lower else "["
        right = ")" if open_upper else "]"
        raise _fail(obj, name, f"in {left}{lower}, {upper}{right}")


def _label(name: str, unit: str) -> str:
    return f"{name} [{unit}]" if unit else name


def _real_argument(name: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, Real):
        raise ParameterError(f"{name} must be a real number; got {value!r}")
    if not math.isfinite(value):
        raise ParameterError(f"{name} must be finite; got {value!r}")
    return float(value)


def positive_argument(name: str, value: object, unit: str = "") -> float:
    """Return ``value`` as a float if it is a finite number > 0, else raise naming ``name``.

    Parameters
    ----------
    name : str
        The argument's name, for the message.
    value : object
        Its value.
    unit : str
        Its unit, for the message.
    """
    number = _real_argument(name, value)
    if not number > 0:
        raise ParameterError(f"{_label(name, unit)} must be > 0; got {value!r}")
    return number


def nonnegative_argument(name: str, value: object, unit: str = "") -> float:
    """Return ``value`` as a float if it is a finite number >= 0, else raise naming ``name``.

    Parameters
    ----------
    name : str
        The argument's name, for the message.
    value : object
        Its value.
    unit : str
        Its unit, for the message.
    """
    number = _real_argument(name, value)
    if not number >= 0:
        raise ParameterError(f"{_label(name, unit)} must be >= 0; got {value!r}")
    return number


def instance_argument(name: str, value: object, expected: type) -> None:
    """Raise ``TypeError`` naming ``name`` unless ``value`` is an ``expected`` instance.

    Parameters
    ----------
    name : str
        The argument's name, for the message.
    value : object
        Its value.
    expected : type
        The class it must be an instance of.
    """
    if not isinstance(value, expected):
        raise TypeError(
            f"{name} must be a {expected.__name__}; got {type(value).__name__} {value!r:.60}"
        )


def choice_argument(name: str, value: object, valid: Iterable[str]) -> str:
    """Return ``value`` if it is one of ``valid``, else raise ChoiceError naming ``name``.

    The message: ``"{name} must be one of (...); got 'x'. Did you mean 'y'?"``.

    Parameters
    ----------
    name : str
        The argument's name, for the message.
    value : object
        Its value.
    valid : iterable of str
        The valid values.
    """
    valid = tuple(valid)
    if not isinstance(value, str) or value not in valid:
        raise ChoiceError(f"{name} must be one of {valid}; got {value!r}."
                          f"{did_you_mean(str(value), valid)}")
    return value


def known_fields(cls: type) -> type:
    """Class decorator for a parameter dataclass: an unknown keyword is a TypeError that names
    the class, the keyword, the nearest field and the valid ones (``VehicleParams(mas=1500)``:
    "Did you mean 'mass'?"), instead of Python's bare "unexpected keyword argument".

    Parameters
    ----------
    cls : type
        The dataclass.
    """
    init = cls.__init__
    names = tuple(f.name for f in dataclasses.fields(cls) if f.init)

    @functools.wraps(init)
    def checked_init(self, *args, **kwargs):
        for key in kwargs:
            if key not in names:
                raise TypeError(f"{cls.__name__} has no field {key!r}.{did_you_mean(key, names)}"
                                f" Fields: {', '.join(names)}")
        init(self, *args, **kwargs)

    cls.__init__ = checked_init
    return cls


def refuse_unused_settings(obj: object, names: Iterable[str], reason: str) -> None:
    """A ConfigError naming the fields of the dataclass ``obj`` among ``names`` that are set
    away from their defaults although the object will not use them (``reason``: why not), so
    that a value is never accepted and then ignored.

    Parameters
    ----------
    obj : object
        A dataclass instance.
    names : iterable of str
        Its fields that go unused.
    reason : str
        Why they go unused, as the end of a sentence ("without front_overlay").
    """
    defaults = {f.name: f.default if f.default is not dataclasses.MISSING
                else f.default_factory() for f in dataclasses.fields(obj)
                if f.default is not dataclasses.MISSING
                or f.default_factory is not dataclasses.MISSING}
    changed = [name for name in names if getattr(obj, name) != defaults[name]]
    if changed:
        raise ConfigError(f"{type(obj).__name__}: {', '.join(changed)} would not be used "
                          f"{reason}; leave {'them' if len(changed) > 1 else 'it'} at the "
                          f"default or change that")

"""Ctrl-C honoured in runs, sweeps and tunes, even where it lands inside CasADi.

Python turns SIGINT into a ``KeyboardInterrupt`` at the next bytecode; a signal that arrives
while CasADi evaluates a function can instead come out as a ``SystemError`` ("returned a
result with an exception set") or be cleared inside the extension, so a run went on as if
nothing had happened (a one-worker sweep ignored 13 of 16 Ctrl-Cs). While :func:`watching`,
SIGINT also sets a flag that survives whatever the extension does with the exception: the
loops check it every control period (:func:`raise_if_requested`) and the error handlers ask
:func:`interrupted` before they treat an exception as a failed run.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager

__all__ = ["interrupted", "raise_if_requested", "requested", "watching"]

_state = {"requested": False, "depth": 0}


def _handler(signum, frame) -> None:
    _state["requested"] = True
    raise KeyboardInterrupt


@contextmanager
def watching() -> Iterator[None]:
    """Within: SIGINT sets the flag and raises ``KeyboardInterrupt`` (main thread only; a
    handler of the caller's own is left alone). The outermost entry clears the flag."""
    in_main = threading.current_thread() is threading.main_thread()
    previous = signal.getsignal(signal.SIGINT) if in_main else None
    ours = in_main and previous in (signal.default_int_handler, _handler)
    if _state["depth"] == 0:
        _state["requested"] = False
    _state["depth"] += 1
    if ours:
        signal.signal(signal.SIGINT, _handler)
    try:
        yield
    finally:
        _state["depth"] -= 1
        if ours and _state["depth"] == 0:
            signal.signal(signal.SIGINT, previous)


def requested() -> bool:
    """Whether Ctrl-C was pressed since the outermost :func:`watching` began."""
    return _state["requested"]


def raise_if_requested() -> None:
    """``KeyboardInterrupt`` where Ctrl-C was pressed (and the exception lost on its way)."""
    if _state["requested"]:
        raise KeyboardInterrupt


def interrupted(error: BaseException) -> bool:
    """Whether ``error`` is, or came from, a Ctrl-C (the flag, or a ``KeyboardInterrupt`` in
    its chain: CasADi's ``SystemError`` carries it as its cause).

    Parameters
    ----------
    error : BaseException
        The exception.
    """
    if _state["requested"]:
        return True
    seen = set()
    while error is not None and id(error) not in seen:
        if isinstance(error, KeyboardInterrupt):
            return True
        seen.add(id(error))
        error = error.__cause__ or error.__context__
    return False

"""What the engine builds for a plant or a controller, kept beside the object, never inside it.

The engine builds costly things per object (a fused segment function per plant, a symbolic law
per controller, a compiled Jacobian): worth keeping while the object lives, since a sweep runs
the same plant a thousand times. They are kept in an :class:`ObjectCache` keyed by the object's
identity, and dropped when the object is collected; the object itself is never written to, so a
plant or a controller stays exactly what its author made (frozen dataclasses included).
"""

from __future__ import annotations

import weakref

__all__ = ["ObjectCache"]


class ObjectCache:
    """A dictionary of entries per live object.

    ``cache.of(obj)`` is the dictionary kept for ``obj`` (made empty on first use). It lives
    as long as ``obj`` does: a finaliser removes it when ``obj`` is collected, so that a new
    object that reuses the identity starts empty. An object that cannot be referenced weakly
    gets a fresh dictionary each time: nothing is kept for it. An object with a
    ``cache_owner`` (a :class:`~vdc.plants.parametric.ParametricPlant`, whose generated
    functions are its family's) shares the entries of that owner.
    """

    def __init__(self) -> None:
        self._entries: dict[int, dict] = {}

    def of(self, owner: object) -> dict:
        """The entries kept for ``owner`` (an empty dict the first time).

        Parameters
        ----------
        owner : object
            The live object.
        """
        owner = getattr(owner, "cache_owner", owner)
        key = id(owner)
        entries = self._entries.get(key)
        if entries is None:
            entries = {}
            try:
                weakref.finalize(owner, self._entries.pop, key, None)
            except TypeError:  # no weak reference to it: nothing outlives this call
                return entries
            self._entries[key] = entries
        return entries

    def __len__(self) -> int:
        return len(self._entries)

"""Reference sources: controllers that publish the signals other controllers track."""

from controllers.lazy_names import lazy_exports

HOMES = {
    "LinearFilter": "linear_filter",
}
"""Public name → the module of this package that defines it (each module's ``__all__``)."""

__all__ = sorted(HOMES)
__getattr__, __dir__ = lazy_exports(__name__, HOMES)

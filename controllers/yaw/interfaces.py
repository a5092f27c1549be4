"""What ESC asks of its two levels: a yaw-moment law above, a brake allocation below.

Any object with these methods plugs into :class:`controllers.yaw.esc.ESC` in place of the
built-in ones (``ESC(upper=my_law, allocation=my_allocation)``). Optionally, a law with
``symbolic_memory`` (its memory at ``start()``) and ``symbolic_moment(memory, signals) ->
(next memory, M_z)`` and an allocation with ``symbolic_torques(yaw_moment, signals) -> {wheel:
T}``, both on CasADi symbols, let ESC offer a symbolic law, so that :func:`vdc.simulate` runs
it fused with the plant (:mod:`vdc.simulation.fused_loop`).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Protocol, runtime_checkable

__all__ = ["BrakeAllocation", "YawMomentLaw"]


@runtime_checkable
class YawMomentLaw(Protocol):
    """The upper level: the corrective yaw moment M_z [N m] from the ESC signals."""

    def reset(self) -> None:
        """Everything to rest (a new run)."""

    def start(self) -> None:
        """A new intervention begins: integral and rate memories to zero."""

    def moment(self, signals: Mapping[str, float]) -> float:
        """M_z [N m] from ``vx``, ``vy``, ``yaw_rate``, ``side_slip``,
        ``steer_front``, ``yaw_rate_reference`` and ``yaw_rate_error``.

        Parameters
        ----------
        signals : mapping of str to float
            The ESC signals by name, as listed above.
        """


@runtime_checkable
class BrakeAllocation(Protocol):
    """The lower level: brake torques per wheel [N m] that produce a yaw moment."""

    def reset(self) -> None:
        """Everything to rest (a new run)."""

    def torques(self, yaw_moment: float, signals: Mapping[str, float]) -> dict[str, float]:
        """Brake torque ≥ 0 of every wheel (``fl``, ``fr``, ``rl``, ``rr``) for ``yaw_moment``,
        with the measured loads and lateral forces in ``signals``.

        Parameters
        ----------
        yaw_moment : float
            The corrective yaw moment M_z [N m] wanted, positive to the left.
        signals : mapping of str to float
            The measured signals by name (``vx``, ``steer_front``, ``normal_load_<w>``,
            ``tire_force_y_<w>``, ...).
        """

"""Put an OSQP solver back in the state ``setup`` left it in, without a new factorisation.

OSQP keeps its last iterate (warm start) and, with adaptive ρ, the step size it adapted to.
A controller's ``reset()`` must make the next run repeat the first one exactly, so it restores
both: the iterate to zero and ρ to its initial value.
"""

from __future__ import annotations

import numpy as np
import osqp

__all__ = ["INITIAL_RHO", "restart"]

INITIAL_RHO = 0.1
"""OSQP's default ADMM step size ρ, set at setup."""


def restart(solver: osqp.OSQP, variables: int, constraints: int) -> None:
    """Zero the warm-start iterate and restore ρ to :data:`INITIAL_RHO`."""
    solver.update_settings(rho=INITIAL_RHO)
    solver.warm_start(x=np.zeros(variables), y=np.zeros(constraints))

"""An OSQP problem set up once and solved many times from a sampled controller.

``osqp.OSQP`` (1.x) wraps each ``update`` and ``solve`` in Python bookkeeping for its
derivative feature: the info record is rebuilt attribute by attribute and the bound vectors are
clipped through a constant looked up by module import. For an MPC step of ~100 µs of C work
this added ~100 µs (measured with ``benchmarks/bench_mpc.py``). :class:`OSQPSession` sets up
through the public API and then calls the extension's own ``update_data_vec`` and ``solve``,
falling back to the public methods when an OSQP version does not have them.

``restart()`` sets the problem up again from the matrices it was built with: zeroing the warm
start and ρ is not enough, since OSQP's adaptive ρ and termination counters also remember the
past and the next answer then differs within the solver tolerance. After ``restart`` a
controller's next run repeats its first exactly.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import osqp

__all__ = ["INITIAL_RHO", "OSQPSession", "QPResult"]

INITIAL_RHO = 0.1
"""OSQP's default ADMM step size ρ."""
INFINITY = 1e30
"""OSQP's OSQP_INFTY: bounds beyond it are treated as infinite."""


class QPResult(NamedTuple):
    """Primal solution, OSQP status (``"solved"``, ``"primal infeasible"``, ...), iterations.

    Parameters
    ----------
    x : numpy.ndarray
        The primal solution.
    status : str
        OSQP's status.
    iterations : int
        OSQP's iterations.
    """

    x: np.ndarray
    status: str
    iterations: int


class OSQPSession:
    """``setup`` once (P, A fixed), then ``update(q, l, u)`` and ``solve()`` per sample.

    Parameters
    ----------
    P : scipy.sparse matrix
        The cost's Hessian (upper triangle used).
    q : numpy.ndarray
        The linear cost.
    A : scipy.sparse matrix
        The constraints' matrix.
    l, u : numpy.ndarray
        The constraints' bounds.
    settings : dict
        OSQP settings.
    """

    def __init__(self, P, q, A, l, u, **settings) -> None:  # noqa: E741 (OSQP's names)
        self._problem = (P, q, A, np.maximum(l, -INFINITY), np.minimum(u, INFINITY))
        self._settings = {"rho": INITIAL_RHO, "verbose": False, **settings}
        self.variables, self.constraints = A.shape[1], A.shape[0]
        self.restart()

    def update(self, q=None, l=None, u=None) -> None:  # noqa: E741
        """New linear cost and/or bounds (infinite bounds clipped to OSQP's infinity).

        Parameters
        ----------
        q : numpy.ndarray, optional
            The linear cost.
        l, u : numpy.ndarray, optional
            The constraints' bounds.
        """
        l = None if l is None else np.maximum(l, -INFINITY)  # noqa: E741
        u = None if u is None else np.minimum(u, INFINITY)
        if self._direct is not None:
            self._direct.update_data_vec(q=q, l=l, u=u)
        else:
            self.solver.update(**{k: v for k, v in (("q", q), ("l", l), ("u", u))
                                  if v is not None})

    def update_hessian(self, values: np.ndarray) -> None:
        """New values of P's stored upper-triangle entries (same sparsity).

        Parameters
        ----------
        values : numpy.ndarray
            The new entries.
        """
        self.solver.update(Px=values)

    def solve(self) -> QPResult:
        """Solve from the warm start; never raises on a failed status."""
        if self._direct is not None:
            self._direct.solve()
            info = self._direct.info
            return QPResult(np.array(self._direct.solution.x), str(info.status), int(info.iter))
        result = self.solver.solve(raise_error=False)
        return QPResult(result.x, str(result.info.status), int(result.info.iter))

    def restart(self) -> None:
        """Set the problem up anew: no warm start, initial ρ, P as at construction."""
        P, q, A, l, u = self._problem  # noqa: E741
        self.solver = osqp.OSQP()
        self.solver.setup(P=P, q=q, A=A, l=l, u=u, **self._settings)
        extension = getattr(self.solver, "_solver", None)
        self._direct = extension if all(hasattr(extension, name) for name in (
            "update_data_vec", "solve", "info", "solution")) else None

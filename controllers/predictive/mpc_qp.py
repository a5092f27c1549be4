"""The two QP forms of a linear MPC problem, each built once with only vectors changing per step.

Both minimise the cost of :mod:`controllers.predictive.mpc` in OSQP's form ½ zᵀPz + qᵀz, l ≤ Az ≤ u,
over the scaled inputs ũ = u / σ (see :meth:`controllers.predictive.mpc.LinearMPC`), with the
cross term 2 x_kᵀ Ñ ũ_k (Ñ = N σ) of output weights and a disturbance d_k that may change over
the horizon (a previewed road):

- :class:`SparseQP` keeps the states as variables, z = (x_0 … x_N, ũ_0 … ũ_{N−1}, s): the
  dynamics are equality rows, x̂ and d enter only l and u, the references only q. Its size
  grows linearly with N (Rawlings, Mayne & Diehl 2017, sec. 8.8; the OSQP MPC example);
- :class:`CondensedQP` eliminates the states, x = Φ x̂ + Γ ũ + Ψ d with
  Φ = (A, A², …), Γ_kj = A^{k−1−j} B̃, Ψ_kj = A^{k−1−j} E (d = (d_0 … d_{N−1})), so
  z = (ũ, s) and P = 2(ΓᵀQ̄Γ + R̃ + ΓᵀLᵀN̄ + N̄ᵀLΓ) is dense (N̄ = I ⊗ Ñ; L shifts x_1 … x_N to
  the places of x_0 … x_{N−1}, whose cross terms they carry): fewer variables and
  constraints, which is faster for short horizons and few inputs (Maciejowski, *Predictive
  Control with Constraints*, 2002, sec. 3.1). x̂ and d now enter q (and the soft-bound rows).

Each offers ``hessian``, ``constraints``, ``vectors(x̂, d, ũ_{−1}, x̄, ū)`` → (q, l, u) and
``unpack(z, x̂, d)`` → (predicted states, scaled input plan); d is (N, n_d). References are
not combined with a cross term (the LinearMPC refuses that).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sparse

__all__ = ["CondensedQP", "MPCProblem", "SparseQP"]


@dataclass(frozen=True)
class MPCProblem:
    """Matrices of one linear MPC problem, inputs already scaled (B̃ = B σ, R̃ = σ R σ).

    Parameters
    ----------
    a, b, e : numpy.ndarray
        The discrete model x_{k+1} = A x_k + B̃ ũ_k + E d_k (B̃ scaled).
    q, r : numpy.ndarray
        The stage weights on the states and the scaled inputs.
    terminal : numpy.ndarray
        The terminal weight.
    horizon : int
        N.
    input_low, input_high : numpy.ndarray
        Bounds of the scaled inputs.
    rate_low, rate_high : numpy.ndarray
        Bounds of their change per sample (∓inf where none).
    soft : tuple of int
        The states with soft bounds.
    state_low, state_high : numpy.ndarray
        Their bounds.
    slack_weights : tuple of float
        (linear, quadratic) weight of the slacks.
    """

    a: np.ndarray
    b: np.ndarray
    e: np.ndarray
    q: np.ndarray
    r: np.ndarray
    terminal: np.ndarray
    horizon: int
    input_low: np.ndarray
    input_high: np.ndarray
    rate_low: np.ndarray
    rate_high: np.ndarray
    soft: tuple[int, ...]
    state_low: np.ndarray
    state_high: np.ndarray
    slack_weights: tuple[float, float]
    cross: np.ndarray | None = None
    """Ñ = N σ (n × m) of the cost's 2 x_kᵀ Ñ ũ_k, or None."""

    @property
    def sizes(self) -> tuple[int, int, int]:
        """(states n, inputs m, soft-bounded states)."""
        return self.a.shape[0], self.b.shape[1], len(self.soft)


def _input_rows(problem: MPCProblem):
    """Input-bound and rate rows over ũ, with their constant bounds (rate row 0 set later)."""
    _, m, _ = problem.sizes
    horizon = problem.horizon
    difference = sparse.kron(sparse.eye(horizon) - sparse.eye(horizon, k=-1), sparse.eye(m))
    rows = sparse.vstack([sparse.eye(m * horizon), difference])
    lower = np.concatenate([np.tile(problem.input_low, horizon),
                            np.tile(problem.rate_low, horizon)])
    upper = np.concatenate([np.tile(problem.input_high, horizon),
                            np.tile(problem.rate_high, horizon)])
    return rows, lower, upper


def _soft_bounds(problem: MPCProblem) -> tuple[np.ndarray, np.ndarray]:
    """Lower/upper of the rows (x + s ≥ x_min), (x − s ≤ x_max), (s ≥ 0), k = 1..N."""
    count = len(problem.soft) * problem.horizon
    soft = list(problem.soft)
    lower = np.concatenate([np.tile(problem.state_low[soft], problem.horizon),
                            np.full(count, -np.inf), np.zeros(count)])
    upper = np.concatenate([np.full(count, np.inf),
                            np.tile(problem.state_high[soft], problem.horizon),
                            np.full(count, np.inf)])
    return lower, upper


def _slack_rows(selected: sparse.spmatrix, count: int):
    """[selected, ±I] rows for x ± s and [0, I] for s ≥ 0, from the rows that pick x_k(i)."""
    slack = sparse.eye(count)
    zeros = sparse.csc_matrix((count, selected.shape[1]))
    return sparse.vstack([sparse.hstack([selected, slack]), sparse.hstack([selected, -slack]),
                          sparse.hstack([zeros, slack])])


class SparseQP:
    """States as variables: block-sparse P and A, x̂ and d in the bounds.

    Parameters
    ----------
    problem : MPCProblem
        The problem's matrices and bounds.
    """

    def __init__(self, problem: MPCProblem) -> None:
        self.problem = p = problem
        n, m, soft = p.sizes
        horizon = p.horizon
        self._n_x, self._n_u, self._n_s = n * (horizon + 1), m * horizon, soft * horizon
        hessian = 2 * sparse.block_diag(
            [sparse.kron(sparse.eye(horizon), p.q), p.terminal,
             sparse.kron(sparse.eye(horizon), p.r),
             p.slack_weights[0] * sparse.eye(self._n_s)], format="csc")
        if p.cross is not None:  # 2 x_kᵀ Ñ ũ_k, k < N: both off-diagonal blocks of P
            cross = sparse.kron(sparse.eye(horizon + 1, horizon), 2 * p.cross)
            pad = sparse.csc_matrix((self._n_x, self._n_s))
            upper = sparse.vstack([
                sparse.hstack([sparse.csc_matrix((self._n_x, self._n_x)), cross, pad]),
                sparse.csc_matrix((self._n_u + self._n_s, self._n_x + self._n_u + self._n_s))])
            hessian = hessian + upper + upper.T
        self.hessian = sparse.csc_matrix(hessian)
        # equality rows: x_0 = x̂ and −x_{k+1} + A x_k + B̃ ũ_k = −E d
        shift = sparse.kron(sparse.eye(horizon + 1), -sparse.eye(n)) + sparse.kron(
            sparse.eye(horizon + 1, k=-1), p.a)
        inputs = sparse.kron(sparse.vstack([sparse.csc_matrix((1, horizon)),
                                            sparse.eye(horizon)]), p.b)
        input_rows, input_low, input_high = _input_rows(p)
        rows = [sparse.hstack([shift, inputs, sparse.csc_matrix((self._n_x, self._n_s))]),
                sparse.hstack([sparse.csc_matrix((input_rows.shape[0], self._n_x)), input_rows,
                               sparse.csc_matrix((input_rows.shape[0], self._n_s))])]
        lower, upper = [np.zeros(self._n_x), input_low], [np.zeros(self._n_x), input_high]
        if soft:
            pick = sparse.csc_matrix((np.ones(soft), (np.arange(soft), list(p.soft))),
                                     shape=(soft, n))
            select = sparse.hstack([sparse.csc_matrix((self._n_s, n)),
                                    sparse.kron(sparse.eye(horizon), pick),
                                    sparse.csc_matrix((self._n_s, self._n_u))])
            rows.append(_slack_rows(select, self._n_s))
            soft_low, soft_high = _soft_bounds(p)
            lower.append(soft_low)
            upper.append(soft_high)
        self.constraints = sparse.vstack(rows, format="csc")
        self._lower, self._upper = np.concatenate(lower), np.concatenate(upper)
        self._first_rate = self._n_x + self._n_u
        self._linear = np.concatenate([np.zeros(self._n_x + self._n_u),
                                       np.full(self._n_s, p.slack_weights[1])])
        self.variables = self.hessian.shape[0]

    def vectors(self, x0, d, previous, x_ref, u_ref):
        """(q, l, u) for this step; q is None when the references are zero.

        Parameters
        ----------
        x0 : numpy.ndarray
            The measured state x̂.
        d : numpy.ndarray
            The measured disturbances over the horizon.
        previous : numpy.ndarray
            The input applied last (for the rate bounds), scaled.
        x_ref, u_ref : numpy.ndarray or None
            The state and input references over the horizon (``None``: zero).
        """
        p, n = self.problem, self.problem.a.shape[0]
        m, horizon = p.b.shape[1], p.horizon
        lower, upper = self._lower, self._upper
        lower[:n] = upper[:n] = -x0
        drift = -(d @ p.e.T)
        lower[n:self._n_x].reshape(horizon, n)[:] = drift
        upper[n:self._n_x].reshape(horizon, n)[:] = drift
        lower[self._first_rate:self._first_rate + m] = p.rate_low + previous
        upper[self._first_rate:self._first_rate + m] = p.rate_high + previous
        if x_ref is None and u_ref is None:
            return self._linear, lower, upper
        linear = self._linear.copy()
        if x_ref is not None:
            linear[:self._n_x - n] = -2 * (x_ref[:-1] @ p.q).ravel()
            linear[self._n_x - n:self._n_x] = -2 * (x_ref[-1] @ p.terminal)
        if u_ref is not None:
            linear[self._n_x:self._n_x + self._n_u] = -2 * (u_ref @ p.r).ravel()
        return linear, lower, upper

    def unpack(self, z, x0, d):
        """(inputs (N, m), predicted states (N + 1, n)) of a QP solution.

        Parameters
        ----------
        z : numpy.ndarray
            The QP's solution vector.
        x0 : numpy.ndarray
            The measured state x̂.
        d : numpy.ndarray
            The measured disturbances over the horizon.
        """
        n, m = self.problem.a.shape[0], self.problem.b.shape[1]
        states = z[:self._n_x].reshape(-1, n)
        return states, z[self._n_x:self._n_x + self._n_u].reshape(-1, m)


class CondensedQP:
    """States eliminated: dense P over the inputs, x̂ and d in q.

    Parameters
    ----------
    problem : MPCProblem
        The problem's matrices and bounds.
    """

    def __init__(self, problem: MPCProblem) -> None:
        self.problem = p = problem
        n, m, soft = p.sizes
        horizon = p.horizon
        powers = [np.eye(n)]
        for _ in range(horizon):
            powers.append(p.a @ powers[-1])
        self._phi = np.vstack(powers[1:])                      # x_1..x_N from x̂
        self._gamma = np.zeros((n * horizon, m * horizon))   # ... from ũ
        for k in range(1, horizon + 1):
            for j in range(k):
                self._gamma[(k - 1) * n:k * n, j * m:(j + 1) * m] = powers[k - 1 - j] @ p.b
        n_d = p.e.shape[1]
        self._psi = np.zeros((n * horizon, n_d * horizon))   # ... from d_0 … d_{N−1}
        for k in range(1, horizon + 1):
            for j in range(k):
                self._psi[(k - 1) * n:k * n, j * n_d:(j + 1) * n_d] = powers[k - 1 - j] @ p.e
        weights = sparse.block_diag([*([p.q] * (horizon - 1)), p.terminal]).toarray()
        projected = self._gamma.T @ weights
        self._n_u, self._n_s = m * horizon, soft * horizon
        input_hessian = 2 * (projected @ self._gamma + np.kron(np.eye(horizon), p.r))
        self._from_state = 2 * projected @ self._phi
        self._from_disturbance = 2 * projected @ self._psi
        if p.cross is not None:  # x_0 … x_{N−1} = L (Φ x̂ + Γ ũ + Ψ d) + E₀ x̂
            shift = np.eye(n * horizon, k=-n)
            first = np.vstack([np.eye(n), np.zeros((n * (horizon - 1), n))])
            cross = np.kron(np.eye(horizon), p.cross).T @ shift   # N̄ᵀL
            input_hessian = input_hessian + 2 * (cross @ self._gamma + (cross @ self._gamma).T)
            self._from_state = self._from_state + 2 * (cross @ self._phi + np.kron(
                np.eye(horizon), p.cross).T @ first)
            self._from_disturbance = self._from_disturbance + 2 * cross @ self._psi
        self.hessian = sparse.csc_matrix(sparse.block_diag(
            [input_hessian, 2 * p.slack_weights[0] * np.eye(self._n_s)]))  # ½ zᵀPz: ρ₂ s²
        self._from_reference = -2 * projected
        input_rows, input_low, input_high = _input_rows(p)
        rows = [sparse.hstack([input_rows, sparse.csc_matrix((input_rows.shape[0],
                                                               self._n_s))])]
        lower, upper = [input_low], [input_high]
        if soft:
            pick = np.zeros((self._n_s, n * horizon))
            for k in range(horizon):
                for i, state in enumerate(p.soft):
                    pick[k * soft + i, k * n + state] = 1.0
            self._pick = pick
            rows.append(_slack_rows(sparse.csc_matrix(pick @ self._gamma), self._n_s))
            soft_low, soft_high = _soft_bounds(p)
            lower.append(soft_low)
            upper.append(soft_high)
        self.constraints = sparse.vstack(rows, format="csc")
        self._lower, self._upper = np.concatenate(lower), np.concatenate(upper)
        self._soft_low, self._soft_high = (self._lower[2 * self._n_u:].copy(),
                                           self._upper[2 * self._n_u:].copy())
        self._first_rate = self._n_u
        self._slack_linear = np.full(self._n_s, p.slack_weights[1])
        self.variables = self.hessian.shape[0]
        # (x̂, ũ, d) → (x_0 … x_N) in one product
        self._prediction = np.block([
            [np.eye(n), np.zeros((n, self._n_u)), np.zeros((n, n_d * horizon))],
            [self._phi, self._gamma, self._psi]])

    def vectors(self, x0, d, previous, x_ref, u_ref):
        """(q, l, u) of the QP for this step (q is None when the references are zero).

        Parameters
        ----------
        x0 : numpy.ndarray
            The measured state x̂.
        d : numpy.ndarray
            The measured disturbances over the horizon.
        previous : numpy.ndarray
            The input applied last (for the rate bounds), scaled.
        x_ref, u_ref : numpy.ndarray or None
            The state and input references over the horizon (``None``: zero).
        """
        p, m = self.problem, self.problem.b.shape[1]
        linear_u = self._from_state @ x0 + self._from_disturbance @ d.ravel()
        if x_ref is not None:
            linear_u = linear_u + self._from_reference @ x_ref[1:].ravel()
        if u_ref is not None:
            linear_u = linear_u - 2 * (u_ref @ p.r).ravel()
        lower, upper = self._lower, self._upper
        lower[self._first_rate:self._first_rate + m] = p.rate_low + previous
        upper[self._first_rate:self._first_rate + m] = p.rate_high + previous
        if self._n_s:  # the free response moves the soft-bound rows
            free = self._pick @ (self._phi @ x0 + self._psi @ d.ravel())
            count = self._n_s
            lower[2 * self._n_u:2 * self._n_u + count] = self._soft_low[:count] - free
            upper[2 * self._n_u + count:2 * self._n_u + 2 * count] = (
                self._soft_high[count:2 * count] - free)
        return np.concatenate([linear_u, self._slack_linear]), lower, upper

    def unpack(self, z, x0, d):
        """(inputs (N, m), predicted states (N + 1, n)) of a QP solution.

        Parameters
        ----------
        z : numpy.ndarray
            The QP's solution vector.
        x0 : numpy.ndarray
            The measured state x̂.
        d : numpy.ndarray
            The measured disturbances over the horizon.
        """
        n, m = self.problem.a.shape[0], self.problem.b.shape[1]
        inputs = z[:self._n_u]
        states = self._prediction @ np.concatenate([x0, inputs, d.ravel()])
        return states.reshape(-1, n), inputs.reshape(-1, m)

"""The exponential plant step (``integrator="etdrk4"``): the stiff rows integrated exactly in
their linearisation, the rest by classic Runge–Kutta.

A wheel's spin mode makes a vehicle plant stiff: its decay rate
σ ≈ C_κ R² / (I |v|) (the tyre's slip stiffness C_κ, radius R, wheel inertia I) passes RK4's
limit 2.785 / h at 1 ms below about 3 m/s, so an RK4 run steps at the wheel's pace although the
chassis would be resolved at 10 ms. This step treats the plant's declared stiff states
(:meth:`vdc.plants.base.Plant.stiff_modes`: the wheel spins) by exponential time differencing:

    ẋ = f(x, u) = L x + N(x),   N(x) = f(x, u) − L x,

with L the rows of the Jacobian ∂f/∂x that belong to the stiff states, evaluated at the start of
the step and held over it: the diagonal D = ∂f_s/∂x_s of each stiff state and its coupling
C = ∂f_s/∂x_o to the other states (a wheel's spin to the car's speed through the slip). The rows
of the other states are zero in L. The step is Cox & Matthews' fourth-order exponential
Runge–Kutta (ETDRK4; S. M. Cox, P. C. Matthews, "Exponential time differencing for stiff
systems", *J. Comput. Phys.* 176, 2002, eq. 26–29), with M = h L:

    a = φ₀(M/2) x + h/2 φ₁(M/2) N(x)
    b = φ₀(M/2) x + h/2 φ₁(M/2) N(a)
    c = φ₀(M/2) a + h/2 φ₁(M/2) (2 N(b) − N(x))
    x⁺ = φ₀(M) x + h [(φ₁ − 3φ₂ + 4φ₃) N(x) + 2 (φ₂ − 2φ₃) (N(a) + N(b)) + (4φ₃ − φ₂) N(c)](M)

where φ₀(z) = e^z and φ_{k+1}(z) = (φ_k(z) − 1/k!) / z. Where L = 0 (a plant that declares no
stiff modes) the step *is* classic RK4. Because L has nonzero rows
only for the stiff states, its φ-functions are cheap and exact: for

    M = [[hD, hC], [0, 0]],   φ_k(M) = [[φ_k(hD), φ_{k+1}(hD) hC], [0, I / k!]]

(expand φ_k(M) = Σ_j M^j / (j + k)! with M^j = [[(hD)^j, (hD)^(j−1) hC], [0, 0]]), so with D
diagonal every operation is elementwise and a small matrix–vector product; the coupling of
stiff states among themselves (off the diagonal of the stiff block) stays in N.

Stability: the stiff modes decay exactly, whatever h. What remains explicit is the chassis
seen with the stiff states relaxed, the Schur complement of the stiff block,

    S = J_oo − J_os D̃⁻¹ C,   D̃ = min(D, −1/h),

whose eigenvalues must lie in RK4's stability region (tests/test_exponential_step.py checks
this limit against the linearised step's own propagator). At a vehicle's speed v it grows like
1/v (the tyres' slip stiffness over the car's mass): a 10 ms step holds down to about 1 m/s,
below that the stability guard (:mod:`vdc.simulation.step_guard`) substeps, reading the
diagonal of S every 10 ms and its eigenvalues every 0.5 s. One thing the held diagonal can miss
entirely: a braked wheel that reaches rest inside a step, where the brake's regularised slope
T_b / (I ω_s) appears that the rolling start did not have; the guard reads, for each stiff
state that can reach zero before its next reading, the declared bound beyond the held diagonal
(:func:`reduced_rates`), and substeps those steps.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

__all__ = ["EXPONENTIAL_STEP", "REACH_FACTOR", "SERIES_RADIUS", "etdrk4_step", "phi_functions",
           "reduced_jacobian", "reduced_rates", "split_rows"]

EXPONENTIAL_STEP = 0.01
"""[s] The default plant step of ``integrator="etdrk4"`` (the chassis resolved to 1e-3 of its
peaks, tests/test_exponential_step.py), shortened to the controllers' period where they
sample faster."""
SERIES_RADIUS = 0.5
"""|z| below which φ_k(z) is summed as its Taylor series (the closed form loses digits to
cancellation there); 16 terms leave a truncation error below 1e-16."""
SERIES_TERMS = 16
"""Terms of the Taylor series of φ_k inside :data:`SERIES_RADIUS`."""
REACH_FACTOR = 2.0
"""How many times its present rate a stiff state is taken to be able to change before the
guard's next reading, for whether it can reach zero (a wheel: rest) by then."""


def phi_functions(z, highest: int) -> list:
    """φ₀(z) … φ_highest(z) elementwise, φ₀ = e^z, φ_{k+1}(z) = (φ_k(z) − 1/k!) / z.

    Inside :data:`SERIES_RADIUS` the highest is summed as Σ_j z^j / (j + k)! and the lower ones
    follow downwards, φ_k = z φ_{k+1} + 1/k! (stable there); outside, the closed forms upwards
    from e^z (no cancellation there). Both branches are evaluated (an SX expression has no
    branches); the closed form sees a harmless z where the series is used.

    Parameters
    ----------
    z : casadi.SX
        The argument (a column).
    highest : int
        The highest φ index wanted.
    """
    small = ca.fabs(z) < SERIES_RADIUS
    safe = ca.if_else(small, 1.0, z)
    upward = [ca.exp(safe)]
    for k in range(highest):
        upward.append((upward[-1] - 1.0 / math.factorial(k)) / safe)
    series = 0.0
    for j in reversed(range(SERIES_TERMS)):
        series = series * z + 1.0 / math.factorial(j + highest)
    downward = [series]
    for k in reversed(range(highest)):
        downward.insert(0, z * downward[0] + 1.0 / math.factorial(k))
    return [ca.if_else(small, low, high) for low, high in zip(downward, upward, strict=True)]


def split_rows(plant) -> tuple[list[int], list[int]]:
    """(rows of the declared stiff states, rows of the others), in state order.

    Parameters
    ----------
    plant : Plant
        The plant (its :meth:`~vdc.plants.base.Plant.stiff_modes`).
    """
    names, _ = plant.stiff_mode_rates
    stiff = [plant.state_names.index(name) for name in names]
    return stiff, [row for row in range(len(plant.state_names)) if row not in stiff]


def _linear_part(plant):
    """(D, C) at the plant's (x, u) symbols: ∂f_s/∂x_s of each stiff state s (a column) and
    ∂f_s/∂x_o, its coupling to the other states."""
    x, _, x_dot, _ = plant._symbols
    stiff, others = split_rows(plant)
    diagonal = ca.vertcat(*(ca.jacobian(x_dot[row], x[row]) for row in stiff))
    coupling = ca.jacobian(x_dot[stiff], x[others])
    return ca.densify(diagonal), ca.densify(coupling)


def etdrk4_step(plant, h: float):
    """x_{k+1} of one ETDRK4 step of length ``h`` [s] as an SX expression of the plant's
    (x, u) symbols, the input held (module docstring).

    Parameters
    ----------
    plant : Plant
        The plant; its declared stiff states are integrated in their linearisation.
    h : float
        The step [s].
    """
    x, u, x_dot, _ = plant._symbols
    stiff, others = split_rows(plant)
    if not stiff:
        return plant._rk4(x, u, x_dot, h)
    diagonal, coupling = _linear_part(plant)
    full, half = phi_functions(h * diagonal, 4), phi_functions(h / 2 * diagonal, 2)

    def linear(v):
        """L v: the stiff rows' linearisation applied to v (zero in the other rows)."""
        out = ca.SX.zeros(x.shape[0])
        out[stiff] = diagonal * v[stiff] + ca.mtimes(coupling, v[others])
        return out

    def phi(k, table, fraction, v):
        """φ_k(fraction · h L) v by the block form of φ_k."""
        out = ca.SX.zeros(x.shape[0])
        out[stiff] = table[k] * v[stiff] + table[k + 1] * (
            fraction * h * ca.mtimes(coupling, v[others]))
        out[others] = v[others] / math.factorial(k)
        return out

    def remainder(v):
        return plant.dynamics(v, u)[0] - linear(v)

    def combination(v, weights):
        """Σ_k weights[k] φ_{k+1}(hL) v."""
        return sum(w * phi(k + 1, full, 1.0, v) for k, w in enumerate(weights) if w)

    n_x = x_dot - linear(x)
    start_half = phi(0, half, 0.5, x)
    a = start_half + h / 2 * phi(1, half, 0.5, n_x)
    n_a = remainder(a)
    b = start_half + h / 2 * phi(1, half, 0.5, n_a)
    n_b = remainder(b)
    c = phi(0, half, 0.5, a) + h / 2 * phi(1, half, 0.5, 2 * n_b - n_x)
    n_c = remainder(c)
    return phi(0, full, 1.0, x) + h * (
        combination(n_x, (1, -3, 4)) + 2 * combination(n_a + n_b, (0, 1, -2))
        + combination(n_c, (0, -1, 4)))


def reduced_rates(plant, h: float, horizon: float) -> tuple[tuple[str, ...],
                                                            ca.Function | None]:
    """(the non-stiff states, then the stiff ones; CasADi function (x, u) → their rates
    [1/s]), what the stability guard reads every 10 ms of an ETDRK4 run:

    - for the other states σ_o = max(−S_oo, 0), the diagonal of the Schur complement S
      (module docstring);
    - for each stiff state, what the diagonal held over a step can miss: the declared bound
      σ_d of :meth:`~vdc.plants.base.Plant.stiff_modes` (a wheel's brake slope at rest,
      T_b / (I ω_s)) beyond |D|, where the state can reach zero before the next reading,
      |x_s| ≤ :data:`REACH_FACTOR` · horizon · |ẋ_s|. A braked wheel that locks inside a step
      leaves the diagonal of its rolling start (the tyre's slope) for the brake's slope at
      rest, which the step would then take explicitly: the guard substeps such a step instead.
      A wheel rolling far from rest is not slowed by it.

    ``None`` for the function when the plant declares no stiff modes (the step is then RK4:
    the guard reads its declared modes, of which there are none).

    Parameters
    ----------
    plant : Plant
        The plant.
    h : float
        The plant step [s] (D̃ = min(D, −1/h): a stiff row slower than the step is not
        eliminated).
    horizon : float
        [s] The time to the guard's next reading (its interval, or the plant step if longer).
    """
    x, u, x_dot, _ = plant._symbols
    stiff, others = split_rows(plant)
    if not stiff:
        return (), None
    diagonal, coupling = _linear_part(plant)
    relaxed = ca.fmin(diagonal, -1.0 / h)
    into_others = ca.jacobian(x_dot[others], x[stiff])
    own = ca.vertcat(*(ca.jacobian(x_dot[row], x[row]) for row in others))
    schur = own - ca.sum2(into_others * (coupling / relaxed).T)
    names = tuple(plant.state_names[row] for row in (*others, *stiff))
    declared = plant.stiff_modes(*plant._named_symbols[2:])
    missed = []
    for position, row in enumerate(stiff):
        near_rest = ca.fabs(x[row]) <= REACH_FACTOR * horizon * ca.fabs(x_dot[row])
        beyond = ca.fmax(ca.SX(declared[plant.state_names[row]]) - ca.fabs(diagonal[position]),
                         0.0)
        missed.append(ca.if_else(near_rest, beyond, 0.0))
    rates = ca.vertcat(ca.fmax(-schur, 0.0), *missed)
    return names, ca.Function("reduced_rates", [x, u], [ca.densify(rates)])


def reduced_jacobian(jacobian, stiff: list[int], others: list[int], h: float):
    """S = J_oo − J_os D̃⁻¹ J_so of a numeric Jacobian (numpy), D̃ = min(diag J_ss, −1/h):
    the explicit part of an ETDRK4 step, whose eigenvalues must be inside RK4's region.

    Parameters
    ----------
    jacobian : numpy.ndarray
        ∂f/∂x at one point.
    stiff, others : list of int
        The rows of the stiff and of the other states (:func:`split_rows`).
    h : float
        The step [s].
    """
    if not len(stiff):
        return jacobian
    into_others, from_stiff = jacobian[others], jacobian[stiff]
    relaxed = np.minimum(from_stiff[:, stiff].diagonal(), -1.0 / h)
    return into_others[:, others] - into_others[:, stiff] @ (from_stiff[:, others]
                                                             / relaxed[:, None])

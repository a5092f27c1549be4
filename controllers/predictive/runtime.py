"""The runtime both MPCs share: their solution and step records, the checked bounds and slack
weights, the shifted-plan fallback and the Controller step.

:class:`~controllers.predictive.mpc.LinearMPC` and
:class:`~controllers.predictive.nmpc.NonlinearMPC` differ in what they solve (a QP on OSQP, an
NLP on CasADi) and in their last resort when no solved plan is left (the saturated DLQR move,
the last applied input); everything around the solve is here, once.

Fallback rule (docs/optimal_control.md): an unsolved step never reaches the plant. The controller
applies the last solved plan shifted by the samples since it was solved, clipped to the input
bounds, while the plan lasts (``age + 1 < N``); then its last resort.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from controllers.optimal.state_feedback import signal_value
from controllers.predictive.horizon_inputs import bounds_by_name, horizon_references
from vdc.validation import positive_argument

__all__ = [
    "DEFAULT_SLACK_WEIGHTS",
    "HorizonBounds",
    "PlanMemory",
    "PredictiveController",
    "PredictiveSolution",
    "StepRecord",
    "horizon_bounds",
]

DEFAULT_SLACK_WEIGHTS = (1e4, 1e2)
"""(ρ₂, ρ₁): quadratic and linear penalties on soft-bound violations."""
SHIFTED_PLAN = "shifted_plan"
"""Source of an input taken from the last solved plan."""
SOLVED_SOURCES = ("mpc", "nmpc")
"""Sources of an input this sample's solve gave."""
SOLVED, FROM_PLAN, LAST_RESORT = 0.0, 1.0, 2.0
"""The published ``solver_status``: this sample's solve applied, the shifted plan of an earlier
one, the last resort."""


@dataclass(frozen=True)
class PredictiveSolution:
    """One solve: the plan, its status and where the applied input came from.

    Attributes
    ----------
    inputs : numpy.ndarray
        (N, m) input plan (NaN unless the solve succeeded).
    states : numpy.ndarray
        (N + 1, n) predicted states (NaN unless the solve succeeded).
    status : str
        The solver's own status.
    applied : numpy.ndarray
        The input actually applied, (m,).
    source : str
        ``"mpc"`` / ``"nmpc"`` (this solve), ``"shifted_plan"``, or the last resort
        (``"lqr"``, ``"hold"``).
    """

    inputs: np.ndarray
    states: np.ndarray
    status: str
    applied: np.ndarray
    source: str


@dataclass(frozen=True)
class StepRecord:
    """Log entry of a controller step: time [s], solver status, source, iterations, solve
    time [s].

    Parameters
    ----------
    time : float
        Time of the step [s].
    status : str
        The solver's status.
    source : str
        Where the applied input came from (:data:`SOLVED`, :data:`FROM_PLAN`, :data:`LAST_RESORT`).
    iterations : int
        The solver's iterations.
    solve_time : float
        Its time [s].
    """

    time: float
    status: str
    source: str
    iterations: int
    solve_time: float


@dataclass(frozen=True)
class HorizonBounds:
    """Checked bounds over the horizon: hard on the inputs, soft (with slack) on states.

    Parameters
    ----------
    input_low, input_high : numpy.ndarray
        Hard bounds of each input (∓inf where none).
    state_low, state_high : numpy.ndarray
        Soft bounds of each state (∓inf where none).
    """

    input_low: np.ndarray
    input_high: np.ndarray
    state_low: np.ndarray
    state_high: np.ndarray
    soft: tuple[int, ...]
    """Indices of the states with a finite soft bound."""

    def clip(self, move: np.ndarray) -> np.ndarray:
        """``move`` inside the input bounds.

        Parameters
        ----------
        move : numpy.ndarray
            An input vector.
        """
        return np.clip(move, self.input_low, self.input_high)


def horizon_bounds(input_bounds, soft_state_bounds, input_names: Sequence[str],
                   state_names: Sequence[str], slack_weights) -> HorizonBounds:
    """Bounds by name checked and as vectors (∓inf where none is given); slack weights > 0.

    Parameters
    ----------
    input_bounds : mapping of str to (float, float)
        Input name → (low, high).
    soft_state_bounds : mapping of str to (float, float)
        State name → (low, high), kept with slack.
    input_names, state_names : sequence of str
        The model's inputs and states, in order.
    slack_weights : float or mapping of str to float
        Weight of each soft bound's slack (> 0).
    """
    input_low, input_high = bounds_by_name("input_bounds", input_bounds, input_names)
    state_low, state_high = bounds_by_name("soft_state_bounds", soft_state_bounds, state_names)
    soft = tuple(i for i in range(len(state_names))
                 if np.isfinite(state_low[i]) or np.isfinite(state_high[i]))
    for weight in slack_weights:
        positive_argument("slack_weights", weight)
    return HorizonBounds(input_low, input_high, state_low, state_high, soft)


class PlanMemory:
    """The last solved plan and the samples since: the shifted-plan fallback.

    Parameters
    ----------
    horizon : int
        N: the plan's length in samples.
    """

    def __init__(self, horizon: int) -> None:
        self.horizon = horizon
        self.forget()

    def forget(self) -> None:
        """No plan to fall back on."""
        self.plan: np.ndarray | None = None
        self.age = 0

    def remember(self, plan: np.ndarray) -> None:
        """A new solved (N, m) plan, age 0.

        Parameters
        ----------
        plan : numpy.ndarray
            The (N, m) inputs of the new plan.
        """
        self.plan, self.age = plan, 0

    def next_move(self) -> np.ndarray | None:
        """The plan's move for the next sample while it lasts (``age + 1 < N``), else
        ``None`` (and the plan is dropped)."""
        if self.plan is not None and self.age + 1 < self.horizon:
            self.age += 1
            return self.plan[self.age]
        self.plan = None
        return None


class PredictiveController:
    """The parts of a predictive controller around its solve (a mixin of both MPCs).

    A subclass has ``dt``, ``horizon``, ``state_names``, ``output_names`` (the commanded
    inputs), ``reference_trajectory``, ``bounds`` (:class:`HorizonBounds`), ``plans``
    (:class:`PlanMemory`) and ``solve(state, state_reference, input_reference, uncommanded,
    time=...)``, and says how it reads its uncommanded inputs (:meth:`uncommanded_inputs`).
    It publishes ``solver_status`` (:data:`SOLVED`, :data:`FROM_PLAN`, :data:`LAST_RESORT`).
    """

    published_names = ("solver_status",)

    def uncommanded_inputs(self, y: Mapping[str, float], r: Mapping[str, float],
                           t: float) -> Mapping[str, object] | None:
        """The model inputs the controller does not command, at the sample at ``t`` [s].

        Parameters
        ----------
        y : mapping of str to float
            The sample's measurements.
        r : mapping of str to float
            The sample's references.
        t : float
            Its time [s].
        """
        raise NotImplementedError

    def admissible(self, move: np.ndarray) -> np.ndarray:
        """``move`` inside what the controller may apply now (here: the input bounds; a
        controller with rate bounds narrows it to the rate window as well).

        Parameters
        ----------
        move : numpy.ndarray
            An input vector.
        """
        return self.bounds.clip(move)

    def fallback(self, last_resort: Callable[[], tuple[np.ndarray, str]]
                 ) -> tuple[np.ndarray, str]:
        """(applied input, source) of a step whose solve failed: the shifted plan, made
        admissible, while it lasts; else ``last_resort()``.

        Parameters
        ----------
        last_resort : callable
            Returns (input, source) when no plan is left.
        """
        move = self.plans.next_move()
        if move is not None:
            return self.admissible(move), SHIFTED_PLAN
        return last_resort()

    def step(self, t, y, r) -> dict[str, float]:
        """One sample (Controller protocol): states from ``y`` (else ``r``); references from
        ``reference_trajectory`` at t + k dt, else constant ``<name>_reference`` in ``r``; the
        uncommanded inputs as the subclass reads them."""
        state = {name: signal_value(name, y, r) for name in self.state_names}
        state_ref, input_ref = horizon_references(
            self.reference_trajectory, t, self.dt, self.horizon, self.state_names,
            self.output_names, r)
        solution = self.solve(state, state_ref or None, input_ref or None,
                              self.uncommanded_inputs(y, r, t), time=t)
        status = (FROM_PLAN if solution.source == SHIFTED_PLAN else
                  SOLVED if solution.source in SOLVED_SOURCES else LAST_RESORT)
        return {**dict(zip(self.output_names, map(float, solution.applied), strict=True)),
                "solver_status": status}

"""The gradient of a closed-loop metric with respect to controller parameters, by automatic
differentiation through the fused loop.

The fused loop (:mod:`vdc.simulation.fused_loop`) writes one controller period of plant and
controllers as a CasADi function — the tick. Chained over the whole run with ``mapaccum``, with the
controllers' tunable parameters as symbols (a controller's law reads them from ``r``, as
:class:`controllers.optimal.state_feedback.StateFeedback` does with ``gains_given``), it gives
a smooth metric of the run as a function of those parameters, and CasADi's reverse mode its
exact gradient. The metric is

    J = Σ_k (y_k − y_ref)² Δt                                              [unit² s]

over the N plant steps of the run, k = 0 … N − 1 (the output at each step's start; the
simulate log's last row, at t_final, ends the sum): an integrated squared error of one
plant output against a constant reference (a step response's tracking error, say). The run
is the fused loop's tick for tick, without the RK4 guard's substeps (a run that needs them
has no smooth metric near it): on a run that takes none, J equals the one computed from
:func:`vdc.simulate`'s log (tested to 1e-9).

References
----------
Andersson, Gillis, Horn, Rawlings & Diehl, "CasADi: a software framework for nonlinear
optimization and optimal control", Math. Prog. Comp. 11, 2019 (reverse mode through
mapaccum).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass

import casadi as ca
import numpy as np

from vdc.errors import ConfigError, did_you_mean
from vdc.simulation.fused_loop import FusedLoop, SegmentResults, laws_of
from vdc.simulation.wiring import wire

__all__ = ["LoopGradient", "loop_gradient"]


@dataclass(frozen=True)
class LoopGradient:
    """J and dJ/dθ at the given parameter values, and the function to evaluate them
    elsewhere.

    Parameters
    ----------
    value : float
        J.
    gradient : dict of str to float
        dJ/dθ by parameter.
    """

    value: float
    gradient: dict[str, float]
    parameters: dict[str, float]
    """The values they were taken at."""
    function: ca.Function
    """θ (in the order of ``parameters``) → (J, dJ/dθ)."""

    def at(self, values: Mapping[str, float]) -> tuple[float, dict[str, float]]:
        """(J, gradient) with ``values`` in place of some parameters.

        Parameters
        ----------
        values : mapping of str to float
            Parameter values.
        """
        theta = np.array([values.get(n, v) for n, v in self.parameters.items()])
        value, gradient = self.function(theta)
        return float(value), dict(zip(self.parameters, np.ravel(np.array(gradient)),
                                      strict=True))

    def minimize(self, bounds: Mapping[str, tuple[float, float]] | None = None,
                 iterations: int = 50) -> tuple[dict[str, float], float]:
        """Gradient-based refinement: (the parameters that minimise J from these, J there),
        by L-BFGS-B on the exact gradient, within ``bounds`` (name → (low, high); default
        a factor of ten either way of each start value).

        Parameters
        ----------
        bounds : mapping of str to (float, float), optional
            Name → (low, high).
        iterations : int
            L-BFGS-B's iterations.
        """
        import scipy.optimize

        start = np.array(list(self.parameters.values()), dtype=float)
        limits = [tuple(sorted((v / 10, v * 10))) if v else (-1.0, 1.0) for v in start]
        for i, name in enumerate(self.parameters):
            if bounds and name in bounds:
                limits[i] = tuple(map(float, bounds[name]))
        scale = np.where(start != 0, np.abs(start), 1.0)  # search in units of the start

        def cost(z):
            value, gradient = self.function(z * scale)
            return float(value), np.ravel(np.array(gradient)) * scale

        outcome = scipy.optimize.minimize(
            cost, start / scale, jac=True, method="L-BFGS-B",
            bounds=[(lo / s, hi / s) for (lo, hi), s in zip(limits, scale, strict=True)],
            options={"maxiter": iterations})
        best = dict(zip(self.parameters, map(float, outcome.x * scale), strict=True))
        return best, float(outcome.fun)


def loop_gradient(plant, controllers, test, parameters: Mapping[str, float], *,
                  signal: str, reference: float = 0.0, t_final: float | None = None,
                  plant_dt: float = 1e-3) -> LoopGradient:
    """J = Σ (y − y_ref)² Δt of ``signal`` over a fused run, and its gradient by the
    ``parameters`` the controllers read from ``r`` (module text).

    Parameters
    ----------
    plant, controllers, t_final, plant_dt :
        As :func:`vdc.simulate`; every controller must offer a symbolic law.
    test : vdc.maneuvers.Maneuver
        The manoeuvre (the parameters join its references).
    parameters : mapping
        Parameter name → value; each must be a signal some controller's law reads from ``r``
        (``gain[yaw_moment,yaw_rate]`` of a ``StateFeedback(..., gains_given=True)``).
    signal : str
        The plant output whose error is integrated.
    reference : float
        y_ref [the signal's unit].

    Raises
    ------
    ConfigError
        A parameter no law reads or an output the plant lacks (with the nearest name); a
        controller without a symbolic law.
    """
    names = tuple(parameters)
    if signal not in plant.output_names:
        raise ConfigError(f"the plant has no output {signal!r}."
                          f"{did_you_mean(signal, plant.output_names)}")
    if not (dataclasses.is_dataclass(test) and isinstance(getattr(test, "references", None),
                                                          Mapping)):
        raise TypeError(f"test must be a Maneuver (a manoeuvre of vdc.maneuvers); got "
                        f"{type(test).__name__}")
    given = {name: float(value) for name, value in parameters.items()}
    run = dataclasses.replace(test, references={**test.references, **given})
    wiring = wire(plant, controllers, run, t_final, None, plant_dt, "rk4", False, False)
    laws = laws_of(wiring.controllers, tuple(plant.output_names), required=True)
    read = {n for law in laws.values() for n in law.given}
    for name in names:
        if name not in read:
            raise ConfigError(f"no controller reads the parameter {name!r}; they read "
                              f"{sorted(read)}.{did_you_mean(name, sorted(read))}")
    loop = FusedLoop(wiring, laws, None)
    period, total = wiring.period, wiring.total
    ticks = total // period
    tick = loop.tick_function(period, 1, ())
    chain = tick.mapaccum("run", ticks, 6)
    time = np.arange(ticks * period) * plant_dt
    schedule, samples = wiring.sample_schedules(time)
    theta = ca.MX.sym("theta", len(names))
    rows = []
    for name in loop.given_schedules:
        if name in names:
            rows.append(ca.repmat(theta[names.index(name)], 1, ticks))
        else:
            rows.append(ca.DM(np.asarray(samples[name], dtype=float).reshape(1, -1)))
    rows.append(ca.DM(loop.drawn_inputs(ticks)))
    read_rows = ca.vertcat(*rows)
    measured = loop.initial_measurement(wiring.x0, wiring.defaults)
    results = chain(wiring.x0, loop.memory0, loop.held0, np.zeros(len(loop.published_names)),
                    measured, 0.0, schedule, read_rows, np.tile(loop.numbers[:, None], ticks))
    outputs = SegmentResults(*results, sound=None).outputs
    row = plant.output_names.index(signal)
    error = outputs[row, :] - reference
    cost = ca.sumsqr(error) * plant_dt
    function = ca.Function("loop_gradient", [theta], [cost, ca.gradient(cost, theta)])
    value, gradient = function(np.array([given[n] for n in names], dtype=float))
    return LoopGradient(float(value), dict(zip(names, np.ravel(np.array(gradient)),
                                               strict=True)), given, function)

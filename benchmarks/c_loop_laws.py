"""The closed C-loop limit: a C main loop around the plant's generated step *and* the
controllers' generated laws, called once per run.

What a fused loop (:mod:`vdc.simulation.fused_loop`) cannot beat for a given model, integrator
and set of controllers: the controllers' sample of one tick
(:meth:`~vdc.simulation.fused_loop.FusedLoop.controller_function`, the function an exported FMU
calls) and the plant's RK4 step, both generated as C, called from a C loop — the law once per
controller period, then the period's plant steps with its commands held, then the outputs the
controllers read next. It keeps every state and output (as a run's log does), reads the
schedules from arrays, and has no stability guard, no checks and no Python at all but the one
ctypes call. The fused benchmark quotes its runs as ratios to it (issue 32), beside the
plant-only limit of :mod:`c_loop`.
"""

from __future__ import annotations

import ctypes

import numpy as np
from c_loop import loop_entry

from vdc.simulation.fused_loop import FusedLoop, laws_of
from vdc.simulation.wiring import wire

__all__ = ["ClosedCLoop"]

DRIVER = r"""
#include <stdlib.h>
#include <string.h>

static const long long COMMAND_ROWS[] = {CMD_ROWS};

static void grow(casadi_int* most, casadi_int a, casadi_int r, casadi_int i, casadi_int w) {
  if (a > most[0]) most[0] = a;
  if (r > most[1]) most[1] = r;
  if (i > most[2]) most[2] = i;
  if (w > most[3]) most[3] = w;
}

int c_closed_loop(const double* x0, const double* schedule, const double* given,
                  long long ticks, long long period, const double* memory0,
                  const double* held0, const double* measured0, double* states,
                  double* outputs) {
  casadi_int most[4] = {8, 8, 1, 1}, a, r, i, w;
  controllers_work(&a, &r, &i, &w); grow(most, a, r, i, w);
  rk4_step_work(&a, &r, &i, &w); grow(most, a, r, i, w);
  measure_work(&a, &r, &i, &w); grow(most, a, r, i, w);
  const double** arg = malloc(sizeof(double*) * most[0]);
  double** res = malloc(sizeof(double*) * most[1]);
  casadi_int* iw = malloc(sizeof(casadi_int) * most[2]);
  double* work = malloc(sizeof(double) * most[3]);
  double memory[NM + 1], memory_next[NM + 1], held[NC + 1], held_next[NC + 1];
  double published[NP + 1], published_next[NP + 1], measured[NR_MEAS + 1], applied[NU];
  double u[NU], tick = 0.0;
  memcpy(memory, memory0, sizeof(double) * NM);
  memcpy(held, held0, sizeof(double) * NC);
  memset(published, 0, sizeof(double) * (NP + 1));
  memcpy(measured, measured0, sizeof(double) * NR_MEAS);
  const double* x = x0;
  for (long long t = 0; t < ticks; ++t) {
    arg[0] = memory; arg[1] = held; arg[2] = published; arg[3] = measured; arg[4] = &tick;
    arg[5] = schedule + t * period * NU; arg[6] = given + t * NG;
    res[0] = memory_next; res[1] = held_next; res[2] = published_next; res[3] = applied;
    if (controllers(arg, res, iw, work, 0)) return 1;
    memcpy(memory, memory_next, sizeof(double) * NM);
    memcpy(held, held_next, sizeof(double) * NC);
    memcpy(published, published_next, sizeof(double) * NP);
    for (long long j = 0; j < period; ++j) {
      long long k = t * period + j;
      memcpy(u, schedule + k * NU, sizeof(double) * NU);
      for (long long c = 0; c < NC; ++c) u[COMMAND_ROWS[c]] = held[c];
      arg[0] = x; arg[1] = u;
      res[0] = states + k * NX; res[1] = outputs + k * NY;
      if (rk4_step(arg, res, iw, work, 0)) return 2;
      x = states + k * NX;
    }
    arg[0] = x; arg[1] = u; res[0] = measured;
    if (measure(arg, res, iw, work, 0)) return 3;
    tick += 1.0;
  }
  free(arg); free(res); free(iw); free(work);
  return 0;
}
"""


class ClosedCLoop:
    """A run of ``plant`` closed by ``controllers`` (each with a symbolic law) as one C call.

    Parameters
    ----------
    plant : Plant
    controllers : mapping of str to Controller
        The controllers, by name.
    test : Maneuver
        The manoeuvre (its schedules and references are sampled once, here).
    plant_dt : float
        Plant step [s].
    """

    def __init__(self, plant, controllers, test, plant_dt: float) -> None:
        wiring = wire(plant, controllers, test, None, None, plant_dt, "rk4", False, False)
        laws = laws_of(wiring.controllers, plant.output_names, required=True)
        loop = FusedLoop(wiring, laws, None)
        self.plant, self.period, self.loop, self.x0 = plant, wiring.period, loop, wiring.x0
        time = np.arange(wiring.total) * plant_dt
        schedule, samples = wiring.sample_schedules(time)
        self.schedule = np.ascontiguousarray(schedule.T)
        ticks = -(-wiring.total // wiring.period)
        given = np.array([samples[name] for name in loop.given_schedules], dtype=float)
        self.given = np.ascontiguousarray(given.reshape(len(loop.given_schedules), ticks).T)
        measured = [plant.output_names[row] for row in loop.measured_rows]
        sizes = {"NX": len(plant.state_names), "NU": len(plant.input_names),
                 "NY": len(plant.output_names), "NM": loop.memory0.size,
                 "NC": len(loop.command_rows), "NP": len(loop.published_names),
                 "NR_MEAS": len(measured), "NG": len(loop.given_schedules)}
        self.sizes = sizes
        driver = DRIVER.replace("CMD_ROWS", ", ".join(map(str, loop.command_rows)) or "0")
        for name in sorted(sizes, key=len, reverse=True):
            driver = driver.replace(name, str(sizes[name]))
        self._entry = loop_entry("c_closed_loop", [
            loop.controller_function("controllers"), plant.step_function(plant_dt),
            plant.output_function(measured)], driver)

    def run(self, ticks: int) -> tuple[np.ndarray, np.ndarray]:
        """(states, outputs) of ``ticks`` controller periods, one row per plant step.

        Parameters
        ----------
        ticks : int
            Controller periods to run (at most the manoeuvre's).
        """
        sizes, loop = self.sizes, self.loop
        steps = ticks * self.period
        states, outputs = np.empty((steps, sizes["NX"])), np.empty((steps, sizes["NY"]))
        measured0 = loop.initial_measurement(self.x0, self.schedule[0])
        pointer = ctypes.POINTER(ctypes.c_double)

        def address(array):
            return np.ascontiguousarray(array, dtype=float).ctypes.data_as(pointer)

        kept = [np.ascontiguousarray(a, dtype=float) for a in (
            self.x0, self.schedule, self.given, loop.memory0, loop.held0, measured0)]
        status = self._entry(*(address(a) for a in kept[:3]), ctypes.c_longlong(ticks),
                             ctypes.c_longlong(self.period),
                             *(address(a) for a in kept[3:]), address(states),
                             address(outputs))
        if status:
            raise RuntimeError(f"the closed C loop's generated function {status} failed")
        return states, outputs

"""The C-loop limit: a C main loop around the plant's generated RK4 step, called once per run.

This is what no Python loop can beat for a given model and integrator: the step function of
:meth:`vdc.plants.base.Plant.step_function` generated as C, called ``steps`` times from a C loop
that keeps every state and output (as a run's log does), the inputs read from an array. Only
the loop's one ctypes call is Python. The benchmarks quote the closed and open loops of
:func:`vdc.simulate` as ratios to it.
"""

from __future__ import annotations

import ctypes
import os
import tempfile
from pathlib import Path

import casadi as ca
import numpy as np

from vdc.compiled import build_library

__all__ = ["CLoop", "loop_entry"]

DRIVER = r"""
#include <stdlib.h>
#include <string.h>

int c_loop(const double* x0, const double* inputs, long long steps, double* states,
           double* outputs) {
  casadi_int n_arg, n_res, n_iw, n_w;
  rk4_step_work(&n_arg, &n_res, &n_iw, &n_w);
  const double** arg = malloc(sizeof(double*) * (n_arg > 2 ? n_arg : 2));
  double** res = malloc(sizeof(double*) * (n_res > 2 ? n_res : 2));
  casadi_int* iw = malloc(sizeof(casadi_int) * (n_iw > 1 ? n_iw : 1));
  double* w = malloc(sizeof(double) * (n_w > 1 ? n_w : 1));
  const casadi_int n_x = NX, n_u = NU, n_y = NY;
  const double* x = x0;
  for (long long k = 0; k < steps; ++k) {
    arg[0] = x;
    arg[1] = inputs + k * n_u;
    res[0] = states + k * n_x;
    res[1] = outputs + k * n_y;
    if (rk4_step(arg, res, iw, w, 0)) return 1;
    x = states + k * n_x;
  }
  free(arg); free(res); free(iw); free(w);
  return 0;
}
"""


def loop_entry(name: str, functions, driver: str):
    """The C function ``name`` of a library built from the generated C of ``functions`` with
    ``driver`` (a C loop calling them) appended; RuntimeError without a C compiler.

    Parameters
    ----------
    name : str
        The driver's entry point (and the library's name).
    functions : sequence of casadi.Function
        The functions the driver calls, by their names.
    driver : str
        C source of the loop.
    """
    with tempfile.TemporaryDirectory() as work:
        generator = ca.CodeGenerator(f"{name}.c", {"with_header": False})
        for function in functions:
            generator.add(function)
        generator.generate(work + os.sep)
        source = Path(work) / f"{name}.c"
        source.write_text(source.read_text() + driver)
        library = build_library(source, name)
    if library is None:
        raise RuntimeError(f"the {name} limit needs a C compiler")
    entry = getattr(ctypes.CDLL(str(library)), name)
    entry.restype = ctypes.c_int
    return entry


class CLoop:
    """``steps`` RK4 steps of ``plant`` at ``plant_dt`` in one C call.

    Parameters
    ----------
    plant : Plant
    plant_dt : float
        Plant step [s].
    """

    def __init__(self, plant, plant_dt: float) -> None:
        self.plant = plant
        step = plant.step_function(plant_dt)
        n_x, n_u, n_y = (len(plant.state_names), len(plant.input_names),
                         len(plant.output_names))
        self.sizes = (n_x, n_u, n_y)
        driver = DRIVER.replace("NX", str(n_x)).replace("NU", str(n_u)).replace("NY", str(n_y))
        self._entry = loop_entry("c_loop", [step], driver)

    def run(self, x0: np.ndarray, inputs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(states, outputs), one row per step, for ``inputs`` (steps, n_u) from ``x0``."""
        n_x, n_u, n_y = self.sizes
        inputs = np.ascontiguousarray(inputs, dtype=float)
        steps = inputs.shape[0]
        states, outputs = np.empty((steps, n_x)), np.empty((steps, n_y))
        pointer = ctypes.POINTER(ctypes.c_double)
        status = self._entry(np.ascontiguousarray(x0, dtype=float).ctypes.data_as(pointer),
                             inputs.ctypes.data_as(pointer), ctypes.c_longlong(steps),
                             states.ctypes.data_as(pointer), outputs.ctypes.data_as(pointer))
        if status:
            raise RuntimeError("the C loop's step function failed")
        return states, outputs

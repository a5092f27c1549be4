"""Rollover metrics: the load-transfer ratio and the rollover index.

- **Load-transfer ratio** LTR = (F_z,right − F_z,left) / (F_z,right + F_z,left): 0 for equal
  sides, ±1 when one side carries everything (its other wheels have lifted). Its peak over a
  manoeuvre is the dynamic rollover margin (Odenthal, Bünte & Ackermann 1999).
- **Rollover index** RI = |a_y| / (SSF g), SSF = t / (2 h_cg) the static stability factor:
  the share of the rigid vehicle's quasi-static rollover threshold the manoeuvre used (NHTSA
  rates rollover resistance by SSF; Walz, DOT HS 809 868, 2005). RI ≥ 1 tips a rigid body.

References
----------
Odenthal, Bünte & Ackermann, "Nonlinear steering and braking control for vehicle rollover
avoidance", ECC 1999. Walz, "NHTSA's rollover rating system", DOT HS 809 868, 2005.
"""

from __future__ import annotations

import numpy as np

from vdc.conventions import GRAVITY
from vdc.metrics.record import run_signal
from vdc.params import VehicleParams
from vdc.validation import instance_argument

__all__ = ["peak_load_transfer_ratio", "rollover_index", "static_stability_factor"]


def peak_load_transfer_ratio(run) -> float:
    """Largest |LTR| [-] of a run with the ``load_transfer_ratio`` signal.

    Parameters
    ----------
    run : SimResult
        The run.
    """
    return float(np.max(np.abs(run_signal(run, "load_transfer_ratio",
                                          "peak_load_transfer_ratio"))))


def static_stability_factor(vehicle: VehicleParams) -> float:
    """SSF = t / (2 h_cg) [-], with the mean of the two track widths.

    Parameters
    ----------
    vehicle : VehicleParams
        The vehicle (track widths, CG height).
    """
    instance_argument("vehicle", vehicle, VehicleParams)
    return (vehicle.track_front + vehicle.track_rear) / 2 / (2 * vehicle.cg_height)


def rollover_index(run, vehicle: VehicleParams) -> float:
    """Peak |a_y| / (SSF g) [-] of a run with ``lateral_acceleration`` (module text).

    Parameters
    ----------
    run : SimResult
        The run.
    vehicle : VehicleParams
        The vehicle (track widths, CG height).
    """
    lateral = run_signal(run, "lateral_acceleration", "rollover_index")
    return float(np.max(np.abs(lateral)) / (static_stability_factor(vehicle) * GRAVITY))

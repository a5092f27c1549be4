"""The NHTSA fishhook (dynamic rollover test) on a vdc plant, its amplitude from the plant.

1. Slowly increasing steer at 80 km/h (50 mph), 13.5 °/s: the handwheel angle A at 0.3 g
   (:func:`vdc.maneuvers.fmvss126.base_amplitude`, the same procedure as FMVSS 126's).
2. Fishhook at the entry speed (35–50 mph, throttle released): steer at 720 °/s to 6.5 A,
   dwell 250 ms, counter-steer at 720 °/s to −6.5 A, hold 3 s, return to zero
   (:func:`vdc.maneuvers.fishhook`, the fixed-timing version).

NHTSA's tip-up criterion is two wheels of one side lifted 5.1 cm at once, which a planar model
cannot follow (it stops with a validity error when a whole side lifts); the metrics here are
the wheel lift of single wheels (:func:`vdc.metrics.wheel_lift_time`), the peak load-transfer
ratio and the rollover index (:mod:`vdc.metrics.rollover`).

References
----------
NHTSA, "Dynamic rollover resistance test", 68 FR 59250 (2003); Forkenbrock, Garrott, Heitz &
O'Harra, "A Comprehensive Experimental Examination of Test Maneuvers That May Induce On-Road,
Untripped, Light Vehicle Rollover", DOT HS 809 513, 2002. Lecture note #2, slide 138.
"""

from __future__ import annotations

import dataclasses

from vdc.maneuvers.fmvss126 import base_amplitude
from vdc.maneuvers.library import Maneuver, fishhook
from vdc.params import VehicleParams
from vdc.plants.base import Plant
from vdc.validation import positive_argument

__all__ = ["FISHHOOK_SCALE", "nhtsa_fishhook"]

FISHHOOK_SCALE = 6.5
"""The fishhook's handwheel amplitude over A(0.3 g)."""
ENTRY_SPEEDS_KPH = (56.3, 64.4, 72.4, 80.5)
"""35, 40, 45 and 50 mph [km/h]."""


def nhtsa_fishhook(plant: Plant, vehicle: VehicleParams, entry_speed_kph: float = 80.0,
                   base_amplitude_deg: float | None = None) -> Maneuver:
    """The NHTSA fishhook of ``plant`` at ``entry_speed_kph``, at 6.5 A (module text).

    ``base_amplitude_deg``: A [deg] if already known (else measured on ``plant`` with no
    controller, as the standard measures it on the vehicle). ``info`` holds both amplitudes.

    Parameters
    ----------
    plant : Plant
        The vehicle plant.
    vehicle : VehicleParams
        Its parameters (steering ratio).
    entry_speed_kph : float
        Entry speed [km/h].
    base_amplitude_deg : float, optional
        A [deg].
    """
    positive_argument("entry_speed_kph", entry_speed_kph, "km/h")
    if base_amplitude_deg is None:
        base_amplitude_deg = base_amplitude(plant, vehicle)
    positive_argument("base_amplitude_deg", base_amplitude_deg, "deg")
    test = fishhook(amplitude_deg=FISHHOOK_SCALE * base_amplitude_deg,
                    speed_kph=entry_speed_kph, rate_deg_s=720.0, dwell=0.25, hold=3.0,
                    vehicle=vehicle)
    return dataclasses.replace(test, name="nhtsa_fishhook",
                               info={**test.info, "base_amplitude_deg": base_amplitude_deg})

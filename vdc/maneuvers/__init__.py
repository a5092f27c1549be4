"""The test world: what a vehicle is driven through, and the standards' procedures.

Holds the manoeuvre library (:mod:`vdc.maneuvers.library`: steering, braking, launch and ride
tests as input schedules, by name; its names are importable from here), the paths of the path
following tests (:mod:`~vdc.maneuvers.paths`), the preview driver that follows them
(:mod:`~vdc.maneuvers.driver`), road profiles after ISO 8608 (:mod:`~vdc.maneuvers.roads`),
drive cycles (:mod:`~vdc.maneuvers.cycles`), and the standards' procedures that run a plant
(:mod:`~vdc.maneuvers.fmvss126`, :mod:`~vdc.maneuvers.nhtsa_fishhook`).

May import the physics core and the simulation engine (:mod:`vdc.simulation`, which a
procedure runs); never the metrics' consumers above it (:mod:`vdc.plots`,
:mod:`vdc.scenarios`), ``controllers`` or ``linear_models``.
"""

from vdc.maneuvers.library import *  # noqa: F403 - the library's names, from one list
from vdc.maneuvers.library import __all__  # noqa: F401

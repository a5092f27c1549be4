"""The standard braking figure: what an ABS engineer reads first.

Four panels against time: the vehicle speed with every wheel's circumferential speed ωR
(a wheel that locks drops away from the speed), each wheel's braking slip against its target
(the slip controller's published ``braking_slip_reference_<w>``, else the tyre's peak slip),
the brake pressure in bar (or the brake torque where the plant has no hydraulics), and the
deceleration with the mean fully developed deceleration (UN R13-H) where the run stops.
"""

from __future__ import annotations

from matplotlib.figure import Figure

from vdc.conventions import WHEELS
from vdc.errors import MetricError
from vdc.metrics.braking import mean_fully_developed_deceleration, speed_signal
from vdc.plots.axes import WHEEL_STYLES, draw_signal, draw_wheels, for_drawing, quantity_label

__all__ = ["braking_figure"]

KMH = 3.6
"""km/h per m/s."""


def braking_figure(run, wheel_radius: float, *, peak_slip: float | None = None,
                   road_mu: float | None = None, title: str = "") -> Figure:
    """Speed and ωR, slip against target, pressure, deceleration of a braking run.

    Parameters
    ----------
    run : SimResult
        Of a vehicle with ``wheel_speed_<w>`` and ``braking_slip_<w>`` (PlanarVehicle).
    wheel_radius : float
        R [m], for the circumferential speeds ωR.
    peak_slip : float, optional
        The tyre's peak braking slip λ* [-], drawn where no controller publishes a target.
    road_mu : float, optional
        The friction μ [-] that peak slip is for (named in the legend).
    title : str
    """
    try:
        mfdd = mean_fully_developed_deceleration(run)
    except MetricError:
        mfdd = None
    run = for_drawing(run)
    wheels = [w for w in WHEELS if f"wheel_speed_{w}" in run]
    figure = Figure(figsize=(12, 7.5), layout="constrained")
    (speeds, slips), (pressures, deceleration) = figure.subplots(2, 2, sharex=True)
    speed = speed_signal(run)
    draw_signal(speeds, run, speed, color="black", linewidth=2.0, label=f"{speed} (vehicle)")
    for wheel in wheels:
        speeds.plot(run.time, run[f"wheel_speed_{wheel}"] * wheel_radius * KMH,
                    linestyle=WHEEL_STYLES[wheel], linewidth=1.0, label=f"ωR {wheel}")
    speeds.set_ylabel("speed, ωR [km/h]")
    draw_wheels(slips, run, "braking_slip", wheels)
    references = [f"braking_slip_reference_{w}" for w in wheels]
    if any(name in run for name in references):
        for name in (n for n in references if n in run):
            draw_signal(slips, run, name, color="tab:red", linestyle="--", linewidth=0.8,
                        label="target" if name == references[0] else None)
    elif peak_slip is not None:
        on = f" at μ = {road_mu:g}" if road_mu is not None else ""
        slips.axhline(peak_slip, color="tab:red", linestyle="--", linewidth=1.0,
                      label=f"tyre's peak slip{on}: {peak_slip:.3f}")
    slips.set_ylim(-0.05, 1.05)
    slips.set_ylabel(quantity_label("braking_slip", "braking slip λ"))
    if any(f"brake_pressure_{w}" in run for w in wheels):
        draw_wheels(pressures, run, "brake_pressure", wheels)
        pressures.set_ylabel(quantity_label("brake_pressure", "brake pressure"))
    else:
        draw_wheels(pressures, run, "brake_torque", wheels)
        pressures.set_ylabel(quantity_label("brake_torque", "brake torque"))
    deceleration.plot(run.time, -run["longitudinal_acceleration"], color="black",
                      linewidth=1.0, label="−a_x")
    if mfdd is not None:
        deceleration.axhline(mfdd, color="tab:blue", linestyle="--", linewidth=1.0,
                             label=f"MFDD {mfdd:.2f} m/s²")
    deceleration.set_ylabel("deceleration −a_x [m/s²]")
    for axis in (speeds, slips, pressures, deceleration):
        axis.grid(True, alpha=0.3)
        axis.legend(fontsize="small", loc="best", ncol=2)
    for axis in (pressures, deceleration):
        axis.set_xlabel("time [s]")
    figure.suptitle(title or "Braking")
    return figure

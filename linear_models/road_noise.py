"""The road as white noise: the quarter car driven by road velocity, and the comfort filter.

ISO 8608 gives the road's displacement PSD as G_d(n) = G_d(n₀) (n/n₀)^−2 over the spatial
frequency n [cycle/m]. Driven at speed v, the temporal frequency is f = n v and the one-sided
PSD of the height is G(f) = G_d(n₀) n₀² v / f², so the road **velocity** ż_r has the flat
one-sided PSD (2πf)² G(f) = 4π² G_d(n₀) n₀² v: it is white noise, and the ISO road is white
noise through an integrator (the first-order shaping filter 1/s). As a continuous white noise
with E[w(t) w(t + τ)] = W δ(τ) (two-sided PSD W, one-sided 2W) its intensity is

    W = 2π² G_d(n₀) n₀² v                                  [m²/s]

(:func:`iso8608_velocity_intensity`). With the quarter car written in relative coordinates
driven by ż_r (:func:`quarter_car_road_velocity`), the classical H2 active-suspension design
is an LQR on output weights (:func:`controllers.optimal.lqr.lqr`), and each output's
stationary RMS is W times its squared H2 norm (:func:`stationary_rms`).

References
----------
Hrovat, "Survey of advanced suspension developments and related optimal control
applications", Automatica 33(10), 1997, sec. 3 (the integrated-white-noise road, the
quarter-car LQ problem in relative coordinates). ISO 8608:2016. ISO 2631-1:1997, Annex A
(the W_k weighting). Skogestad & Postlethwaite, *Multivariable Feedback Control*, 2005,
sec. 4.10 (H2 norm by the Lyapunov equation).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import control
import numpy as np
import scipy.linalg

from linear_models.signals import named_state_space
from linear_models.suspension import quarter_car
from vdc.errors import ConfigError, ParameterError, did_you_mean
from vdc.maneuvers.roads import ISO8608_CLASSES, ISO8608_REFERENCE_FREQUENCY
from vdc.metrics.ride import iso2631_wk_sections
from vdc.params import QuarterCarParams
from vdc.signals import corner_of
from vdc.validation import choice_argument, positive_argument

__all__ = [
    "iso8608_velocity_intensity",
    "quarter_car_road_velocity",
    "road_velocity_form",
    "stationary_rms",
    "wk_filter",
    "wk_weighting",
]


def iso8608_velocity_intensity(road_class: str, speed: float) -> float:
    """Intensity W [m²/s] of the white road velocity of ISO 8608 ``road_class`` at ``speed``
    [m/s]: W = 2π² G_d(n₀) n₀² v (module docstring).

    Parameters
    ----------
    road_class : str
        ISO 8608 class ``"A"`` to ``"H"``.
    speed : float
        Speed [m/s].
    """
    choice_argument("road_class", road_class, tuple(ISO8608_CLASSES))
    speed = positive_argument("speed", speed, "m/s")
    return 2 * math.pi**2 * ISO8608_CLASSES[road_class] * ISO8608_REFERENCE_FREQUENCY**2 * speed


def road_velocity_form(model: control.StateSpace) -> control.StateSpace:
    """A ride model of :mod:`linear_models.suspension` rewritten in relative coordinates,
    driven by the road velocities.

    The springs, dampers and tyres see only the suspension travels d = Gᵀp − z_u and the tyre
    deflections e = z_u − z_r, so with the road heights as integrators (ż_r the input) the
    state x = (d, e, ṗ, ż_u) closes the dynamics:

        ḋ = Gᵀṗ − ż_u,     ė = ż_u − ż_r,     and the accelerations of the model.

    Built from the model itself: with the augmented state ξ = (x_abs, z_r) and the map
    x = T ξ read off the model's own ``suspension_travel`` and ``tire_deflection`` rows,
    A = T A_ξ T⁺ and B = T B_ξ, exact because what T drops (the whole car following the road
    as a rigid body) neither loads a spring nor moves (A_ξ maps it to zero). Outputs that
    depend on what T drops (absolute heights) are left out; the others keep their names.

    Parameters
    ----------
    model : control.StateSpace
        :func:`~linear_models.quarter_car`, :func:`~linear_models.half_car_pitch`,
        :func:`~linear_models.half_car_roll` or :func:`~linear_models.full_car`.

    Returns
    -------
    control.StateSpace
        States ``suspension_travel_<c>``, ``tire_deflection_<c>``, the body velocities and
        ``wheel_velocity_<c>`` — all outputs of the nonlinear ride plants, so a gain designed
        on it closes around them by name. Inputs ``road_velocity_<c>`` [m/s] (disturbances)
        in place of the road displacements, the model's other inputs unchanged.

    Raises
    ------
    ConfigError
        A model without road-displacement inputs or the travel and tyre-deflection outputs.
    """
    inputs, outputs = list(model.input_labels), list(model.output_labels)
    corners = {name: corner_of(name, "road_displacement") for name in inputs}
    roads = [name for name, corner in corners.items() if corner is not None]
    suffixes = [f"_{corners[name]}" if corners[name] else "" for name in roads]
    travels = [f"suspension_travel{s}" for s in suffixes]
    deflections = [f"tire_deflection{s}" for s in suffixes]
    missing = [n for n in (*travels, *deflections) if n not in outputs]
    if not roads or missing:
        raise ConfigError(f"road_velocity_form needs a ride model with road_displacement "
                          f"inputs and their suspension_travel and tire_deflection outputs; "
                          f"{model.name!r} lacks {missing or ['road_displacement inputs']}")
    a, b = np.asarray(model.A, float), np.asarray(model.B, float)
    c, d = np.asarray(model.C, float), np.asarray(model.D, float)
    states = list(model.state_labels)
    n_x, n_r = a.shape[0], len(roads)
    road_columns = [inputs.index(name) for name in roads]
    other_columns = [i for i in range(len(inputs)) if i not in road_columns]
    # ξ = (x_abs, z_r), driven by (ż_r, other inputs)
    a_aug = np.block([[a, b[:, road_columns]], [np.zeros((n_r, n_x + n_r))]])
    b_aug = np.block([[np.zeros((n_x, n_r)), b[:, other_columns]],
                      [np.eye(n_r), np.zeros((n_r, len(other_columns)))]])
    c_aug = np.hstack([c, d[:, road_columns]])
    velocities = states[len(states) // 2:]
    rows = [np.hstack([c[outputs.index(n)], d[outputs.index(n), road_columns]])
            for n in (*travels, *deflections)]
    rows += [np.eye(n_x + n_r)[states.index(n)] for n in velocities]
    transform = np.vstack(rows)
    inverse = np.linalg.pinv(transform)
    dropped = scipy.linalg.null_space(transform)
    scale = max(1.0, float(np.abs(a_aug).max()))
    if np.abs(a_aug @ dropped).max(initial=0.0) > 1e-9 * scale:  # not a ride model
        raise ConfigError(f"{model.name!r}: its dynamics depend on absolute heights, so they "
                          "cannot be written in travels and tyre deflections")
    kept = [i for i, row in enumerate(c_aug)
            if np.abs(row @ dropped).max(initial=0.0) <= 1e-9 * max(1.0, np.abs(row).max())]
    new_inputs = [f"road_velocity{s}" for s in suffixes] + [inputs[i] for i in other_columns]
    roles = getattr(model, "input_roles", None) or {}
    controls = [inputs[i] for i in other_columns if roles.get(inputs[i]) == "control"]
    feedthrough = np.hstack([np.zeros((len(kept), n_r)), d[np.ix_(kept, other_columns)]])
    return named_state_space(
        transform @ a_aug @ inverse, transform @ b_aug, c_aug[kept] @ inverse, feedthrough,
        states=(*travels, *deflections, *velocities), inputs=new_inputs,
        outputs=[outputs[i] for i in kept], name=f"{model.name}_road_velocity",
        controls=controls)


def quarter_car_road_velocity(params: QuarterCarParams) -> control.StateSpace:
    """The quarter car driven by the road velocity: :func:`road_velocity_form` of
    :func:`linear_models.quarter_car`.

    With d = z_s − z_u (travel) and e = z_u − z_r (tyre deflection):

        ḋ = ż_s − ż_u,     ė = ż_u − ż_r,
        m_s z̈_s = −k_s d − c_s (ż_s − ż_u) + u,
        m_u z̈_u =  k_s d + c_s (ż_s − ż_u) − u − k_t e.

    States ``suspension_travel``, ``tire_deflection`` [m], ``body_velocity``,
    ``wheel_velocity`` [m/s]; inputs ``road_velocity`` [m/s] (disturbance) and
    ``actuator_force`` [N] (control); outputs ``body_acceleration``, ``suspension_travel``,
    ``tire_deflection``, ``dynamic_tire_force``, ``suspension_velocity`` and the velocities.

    Parameters
    ----------
    params : QuarterCarParams
        The quarter car.
    """
    return road_velocity_form(quarter_car(params))


def wk_filter(input_name: str = "body_acceleration") -> control.StateSpace:
    """The ISO 2631-1 W_k filter alone: input ``input_name``, outputs its eight states
    ``wk_filter_1`` … ``wk_filter_8`` and ``<input_name>_wk`` (the weighted signal); the
    realisation of :func:`wk_weighting`.

    Parameters
    ----------
    input_name : str
        The filtered signal's name.
    """
    import scipy.signal  # imported here: scipy.signal takes a second to import

    f_a, f_b, f_c, f_d = np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.ones((1, 1))
    for numerator, denominator in iso2631_wk_sections():  # section by section (see below)
        s_a, s_b, s_c, s_d = (np.atleast_2d(m) for m in
                              scipy.signal.tf2ss(numerator, denominator))
        f_a = np.block([[f_a, np.zeros((f_a.shape[0], s_a.shape[0]))], [s_b @ f_c, s_a]])
        f_b = np.vstack([f_b, s_b @ f_d])
        f_c = np.hstack([s_d @ f_c, s_c])
        f_d = s_d @ f_d
    states = tuple(f"wk_filter_{i + 1}" for i in range(f_a.shape[0]))
    return named_state_space(
        f_a, f_b, np.vstack([np.eye(len(states)), f_c]),
        np.vstack([np.zeros((len(states), 1)), f_d]), states=states, inputs=(input_name,),
        outputs=(*states, f"{input_name}_wk"), name="iso2631_wk", controls=())


def wk_weighting(model: control.StateSpace, output: str = "body_acceleration",
                 weighted: str | None = None) -> control.StateSpace:
    """``model`` with one more output: ``output`` through the ISO 2631-1 W_k filter.

    The filter (band limit, acceleration–velocity transition, upward step; 8 states) is
    appended as a series of its four second-order sections, each realised on its own (one
    8th-order companion form would be badly conditioned: its coefficients span 10¹⁵). The new
    output is named ``weighted`` (default ``<output>_wk``); the filter's states
    ``wk_filter_1`` … ``wk_filter_8`` follow the model's.

    Parameters
    ----------
    model : control.StateSpace
        The model.
    output : str
        The output to weight.
    weighted : str, optional
        The weighted output's name (default ``<output>_wk``).
    """
    labels = tuple(model.output_labels)
    if output not in labels:
        raise ConfigError(f"no output {output!r} in {model.name!r} to weight; it has "
                          f"{labels}.{did_you_mean(output, labels)}")
    row = labels.index(output)
    a, b = np.asarray(model.A, float), np.asarray(model.B, float)
    c, d = np.asarray(model.C, float), np.asarray(model.D, float)
    weighting = wk_filter(output)
    f_a, f_b = np.asarray(weighting.A, float), np.asarray(weighting.B, float)
    f_c, f_d = np.asarray(weighting.C, float)[-1:], np.asarray(weighting.D, float)[-1:]
    n_x, n_f = a.shape[0], f_a.shape[0]
    big_a = np.block([[a, np.zeros((n_x, n_f))], [f_b @ c[row:row + 1], f_a]])
    big_b = np.vstack([b, f_b @ d[row:row + 1]])
    big_c = np.block([[c, np.zeros((c.shape[0], n_f))], [f_d @ c[row:row + 1], f_c]])
    big_d = np.vstack([d, f_d @ d[row:row + 1]])
    roles = getattr(model, "input_roles", None)
    controls = [n for n in model.input_labels if roles is None or roles[n] == "control"]
    return named_state_space(
        big_a, big_b, big_c, big_d,
        states=(*model.state_labels, *(f"wk_filter_{i + 1}" for i in range(n_f))),
        inputs=tuple(model.input_labels), outputs=(*labels, weighted or f"{output}_wk"),
        name=f"{model.name}_wk", controls=controls)


def stationary_rms(model: control.StateSpace, intensities: Mapping[str, float],
                   outputs: Sequence[str] | None = None) -> dict[str, float]:
    """Stationary RMS of ``outputs`` of a stable continuous model driven by white noise.

    σ_z² = (C P Cᵀ)_zz with A P + P Aᵀ + B_w W B_wᵀ = 0, W = diag(``intensities``): W times
    the squared H2 norm from each noise to z.

    Parameters
    ----------
    model : control.StateSpace
        Continuous, asymptotically stable; every input not named in ``intensities`` is zero.
    intensities : mapping
        ``{input name: W}``, two-sided intensities of independent white noises [unit²·s].
    outputs : sequence of str, optional
        Default: every output.

    Raises
    ------
    ConfigError
        An unknown input or output (with the nearest name), a discrete model.
    ParameterError
        A negative intensity; an unstable model; an output with direct feedthrough from a
        noise (its variance is infinite).
    """
    if not isinstance(model, control.StateSpace) or model.dt != 0:
        raise ConfigError("stationary_rms needs a continuous control.StateSpace")
    inputs, labels = tuple(model.input_labels), tuple(model.output_labels)
    outputs = labels if outputs is None else tuple(outputs)
    for name in intensities:
        if name not in inputs:
            raise ConfigError(f"no input {name!r} in {model.name!r}; it has {inputs}."
                              f"{did_you_mean(name, inputs)}")
    for name in outputs:
        if name not in labels:
            raise ConfigError(f"no output {name!r} in {model.name!r}; it has {labels}."
                              f"{did_you_mean(name, labels)}")
    values = np.array([float(v) for v in intensities.values()])
    if not np.all(np.isfinite(values)) or np.any(values < 0):
        raise ParameterError(f"intensities must be finite and >= 0; got {dict(intensities)}")
    a = np.asarray(model.A, float)
    poles = np.linalg.eigvals(a)
    if np.any(poles.real >= 0):
        raise ParameterError(f"{model.name!r} is not asymptotically stable (poles with "
                             f"Re >= 0: {poles[poles.real >= 0]}): no stationary RMS")
    columns = [inputs.index(n) for n in intensities]
    rows = [labels.index(n) for n in outputs]
    b_w = np.asarray(model.B, float)[:, columns]
    c, d = np.asarray(model.C, float)[rows], np.asarray(model.D, float)[np.ix_(rows, columns)]
    for name, feedthrough in zip(outputs, d, strict=True):
        if np.any(feedthrough[values > 0] != 0):
            raise ParameterError(f"output {name!r} feeds the noise through directly: its "
                                 "variance is infinite")
    covariance = scipy.linalg.solve_continuous_lyapunov(a, -b_w @ np.diag(values) @ b_w.T)
    variance = np.einsum("ij,jk,ik->i", c, covariance, c)
    return {name: float(np.sqrt(max(v, 0.0))) for name, v in zip(outputs, variance,
                                                                   strict=True)}

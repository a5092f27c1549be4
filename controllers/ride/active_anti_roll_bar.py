"""Active anti-roll bar: lateral-acceleration feed-forward and LQR roll feedback, split front
and rear.

The body rolls under the moment m_s h a_y of the lateral acceleration (``roll_1d``:
I_x φ̈ = −C_φ φ̇ − (K_φ − m_s g h) φ + m_s h a_y + M_φ). The bars' total moment is

    M_φ = −k_ff m_s h v_x r − K_lqr x,                                      [N m]

the feed-forward cancelling the share k_ff of the roll moment at once, K_lqr the LQR of a
linear model with the roll moment as its control: :func:`linear_models.roll_1d` (φ, φ̇) or
:func:`linear_models.yaw_roll` at a design speed (β, r, φ̇, φ: the bars then answer the
lateral motion too; every state is an output of ``PlanarVehicle(roll=True)``). It is fed the
kinematic lateral acceleration v_x r, not the measured a_y: the body's own roll acceleration
moves the centre of gravity sideways (m a_y = ΣF_y + m_s h φ̈), so a_y answers the bars'
moment within the same sample, and a feed-forward on it closes a loop of gain
k_ff (m_s h)² / (m I_x − (m_s h)²) — above 1 on a tall vehicle, which then rolls itself over.
The LQR damps and holds what is left; |M_φ| is limited to the bars' ``max_moment``. It is
split M_φf = s M_φ, M_φr = (1 − s) M_φ. Each axle's bar is reacted by its own wheels, so the
split moves lateral load transfer between the axles: more at the front (s above the passive
front roll-stiffness share) loads the outer front tyre more, which by the tyres' load
sensitivity costs front grip: more understeer; less at the front, less understeer (Milliken &
Milliken 1995, ch. 18).

References
----------
Sampson & Cebon, "Active roll control of single unit heavy road vehicles", Vehicle System
Dynamics 40(4), 2003. Milliken & Milliken, *Race Car Vehicle Dynamics*, 1995, ch. 18 (lateral
load transfer distribution). Lecture note #2, slides 129–132 (roll models).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from controllers.optimal.lqr import LQRDesign, lqr
from linear_models.roll import roll_1d
from linear_models.yaw_roll import yaw_roll
from vdc import backend as bk
from vdc.errors import ParameterError
from vdc.params import VehicleParams
from vdc.symbolic_law import SymbolicLaw, build_law
from vdc.validation import (
    choice_argument,
    instance_argument,
    nonnegative_argument,
    positive_argument,
)

__all__ = ["ROLL_MODELS", "ActiveAntiRollBar", "roll_feedback_design"]

FEED_FORWARD_SIGNALS = ("vx", "yaw_rate")
ROLL_MODELS = ("roll_1d", "yaw_roll")
"""The linear models the roll feedback may be designed on."""


def roll_feedback_design(vehicle: VehicleParams, roll_angle_weight: float = 1.0 / 0.02**2,
                         roll_rate_weight: float = 1.0 / 0.2**2,
                         moment_weight: float = 1.0 / 10_000.0**2, model: str = "roll_1d",
                         speed: float = 80.0 / 3.6) -> LQRDesign:
    """LQR on φ [1/rad²], φ̇ [s²/rad²] and M_φ [1/(N m)²] (Bryson's rule: 1.1°, 11°/s and
    10 kN m by default) of :func:`linear_models.roll_1d` or of :func:`linear_models.yaw_roll`
    at ``speed`` [m/s] (``model``), the roll moment its only control.

    Parameters
    ----------
    vehicle : VehicleParams
        The vehicle.
    roll_angle_weight : float
        Weight on φ [1/rad²].
    roll_rate_weight : float
        Weight on φ̇ [s²/rad²].
    moment_weight : float
        Weight on M_φ [1/(N m)²].
    model : str
        ``"roll_1d"`` or ``"yaw_roll"``.
    speed : float
        Speed of the yaw-roll model [m/s].
    """
    choice_argument("model", model, ROLL_MODELS)
    linear = roll_1d(vehicle) if model == "roll_1d" else yaw_roll(
        vehicle, positive_argument("speed", speed, "m/s"))
    return lqr(linear, {"roll_angle": roll_angle_weight, "roll_rate": roll_rate_weight},
               {"roll_moment": moment_weight}, inputs=("roll_moment",))


@dataclass(kw_only=True)
class ActiveAntiRollBar:
    """Active anti-roll bars on ``PlanarVehicle(roll=True)`` (Controller protocol).

    Parameters
    ----------
    vehicle : VehicleParams
        m_s and h for the feed-forward; the LQR is designed on it unless ``design`` is given.
    front_share : float
        s, the front bar's share of the moment [-], 0 to 1.
    feedforward : float
        k_ff, the share of m_s h a_y cancelled by feed-forward [-].
    design : LQRDesign, optional
        Roll feedback → ``roll_moment`` on measured states (:func:`roll_feedback_design`;
        default on ``roll_1d``).
    max_moment : float
        Limit of |M_φ| [N m], both bars together.
    dt : float
        Sample time [s].

    Notes
    -----
    Measures ``vx``, ``yaw_rate`` and the design's states; commands
    ``roll_moment_front`` and ``roll_moment_rear`` [N m].
    """

    vehicle: VehicleParams
    front_share: float = 0.5
    feedforward: float = 1.0
    design: LQRDesign | None = None
    max_moment: float = 20_000.0
    dt: float = 0.005
    output_names: tuple[str, ...] = field(init=False, default=("roll_moment_front",
                                                                "roll_moment_rear"))

    def __post_init__(self) -> None:
        instance_argument("vehicle", self.vehicle, VehicleParams)
        share = nonnegative_argument("front_share", self.front_share)
        if share > 1.0:
            raise ParameterError(f"front_share must lie in [0, 1]; got {share!r}")
        nonnegative_argument("feedforward", self.feedforward)
        positive_argument("max_moment", self.max_moment, "N m")
        positive_argument("dt", self.dt, "s")
        if self.design is None:
            self.design = roll_feedback_design(self.vehicle)
        instance_argument("design", self.design, LQRDesign)
        self._gains = self.design.gain_for("roll_moment")
        self._reads = tuple(dict.fromkeys((*FEED_FORWARD_SIGNALS, *self._gains)))

    def reset(self) -> None:
        """Nothing to forget: the law has no memory."""

    def step(self, t, y, r) -> dict[str, float]:
        _, values = self.sample(np.zeros(0), {n: y[n] for n in self._reads}, {})
        return {name: float(value) for name, value in values.items()}

    def symbolic_law(self, measured: tuple[str, ...]) -> SymbolicLaw:
        """The sample as a :class:`~vdc.symbolic_law.SymbolicLaw` (no memory).

        Parameters
        ----------
        measured : tuple of str
            The signals the plant measures (read from ``y``; any other from ``r``).
        """
        return build_law(self, measured, self._reads, {}, np.zeros(0), self.sample)

    def sample(self, memory, y, r):
        """One sample on numbers or symbols: (no memory, the two bars' moments).

        Parameters
        ----------
        memory : numpy.ndarray or casadi.SX
            Empty.
        y, r : mapping
            The measurements and the references.
        """
        v = self.vehicle
        lateral = y["vx"] * y["yaw_rate"]  # kinematic a_y (module text)
        moment = -self.feedforward * v.sprung_mass * v.roll_arm * lateral
        for name, gain in self._gains.items():
            moment = moment - gain * y[name]
        moment = bk.clip(moment, -self.max_moment, self.max_moment)
        return [], {"roll_moment_front": self.front_share * moment,
                    "roll_moment_rear": (1.0 - self.front_share) * moment}

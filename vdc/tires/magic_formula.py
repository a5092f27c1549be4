"""The lecture's Magic Formula: pure-slip curves with load-dependent B, C, D, E (slides 46–50, 65).

Each channel gives y = D sin(C atan(B x − E (B x − atan(B x)))) of its slip x, with
B, C, D, E functions of the load. Units follow the 1987 form the coefficients were fitted in:
load in kN, slip in percent (longitudinal) or degrees (lateral, aligning). The lecture's
slide-65 lateral fit (:class:`LectureLateralFit`) takes the load in N and the angle in degrees.

Road friction: the channel's D(F_z) is the peak on the surface it was fitted on, whose
friction is the channel's ``reference_friction`` (the largest D/F_z over all loads). At
road friction μ the peak is D μ / μ_ref and B grows by μ_ref / μ, so the slip stiffness
B C D stays what it was (the similarity method, Pacejka 2012 sec. 4.3.2). Hence
|F| <= μ F_z at every load, and D/F_z falls with load as the fit says.

Combined slip is the lecture's σ normalisation (:func:`vdc.tires.combined.similarity_forces`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from vdc import backend as bk
from vdc.errors import ParameterError
from vdc.tires.base import TireForces, check_tire_inputs, positive_load
from vdc.tires.combined import similarity_forces
from vdc.validation import known_fields, require_finite_fields, require_positive

__all__ = [
    "AligningCoefficients",
    "LateralCoefficients",
    "LectureLateralFit",
    "LongitudinalCoefficients",
    "MagicFormula",
    "magic_formula_curve",
]

PERCENT_PER_UNIT_SLIP = 100.0
DEGREES_PER_RADIAN = 180.0 / math.pi
NEWTONS_PER_KILONEWTON = 1000.0


def magic_formula_curve(x, B, C, D, E):
    """y = D sin(C atan(B x − E (B x − atan(B x)))) (Pacejka 2012 eq. 4.49; slide 46).

    Parameters
    ----------
    x : float, numpy.ndarray or casadi.SX
        The slip (κ or α, in the unit the coefficients were fitted in).
    B, C, D, E : float, numpy.ndarray or casadi.SX
        Stiffness, shape, peak and curvature factors.
    """
    bx = B * x
    return D * bk.sin(C * bk.arctan(bx - E * (bx - bk.arctan(bx))))


def _quadratic_peak_ratio(c2: float, c1: float, c0: float) -> float:
    """sup over F_z > 0 of (c2 F_z² + c1 F_z + c0) / F_z for c2 <= 0 and c0 <= 0."""
    if c2 < 0 and c0 < 0:
        return c1 - 2.0 * math.sqrt(c0 * c2)
    return c1


@dataclass(frozen=True, kw_only=True)
class _BakkerChannel:
    """Coefficients a1…a8 of one channel in the 1987 form (F_z in kN)."""

    shape: float
    a1: float
    a2: float
    a3: float
    a4: float
    a5: float
    a6: float
    a7: float
    a8: float

    slip_per_radian = 1.0

    def __post_init__(self) -> None:
        require_finite_fields(self)
        require_positive(self, "shape")

    def peak(self, load_kn):
        """D = a1 F_z² + a2 F_z [N or N m]."""
        return self.a1 * load_kn * load_kn + self.a2 * load_kn

    def curvature(self, load_kn):
        """E = a6 F_z² + a7 F_z + a8 [-]."""
        return self.a6 * load_kn * load_kn + self.a7 * load_kn + self.a8

    def stiffness(self, load_kn):  # pragma: no cover - overridden
        raise NotImplementedError

    def curve_parameters(self, Fz):
        """(B, C, D, E) at load F_z [N]; D >= 0 for force channels, B finite at F_z = 0."""
        load_kn = positive_load(Fz) / NEWTONS_PER_KILONEWTON
        D = self.peak(load_kn)
        safe_D = bk.where(bk.abs_(D) > 1e-12, D, 1e-12)
        B = self.stiffness(load_kn) / (self.shape * safe_D)
        return B, self.shape, D, self.curvature(load_kn)

    @property
    def reference_friction(self) -> float:
        """Largest D/F_z over all loads [-]: the friction of the surface the fit describes."""
        return _quadratic_peak_ratio(self.a1, self.a2, 0.0) / NEWTONS_PER_KILONEWTON

    def _require_force_channel(self) -> None:
        if self.a1 > 0 or self.a2 <= 0:
            raise ParameterError(
                f"{type(self).__name__}: peak D = a1 Fz² + a2 Fz needs a1 <= 0 (friction falling "
                f"with load) and a2 > 0; got a1={self.a1!r}, a2={self.a2!r}"
            )


@known_fields
@dataclass(frozen=True, kw_only=True)
class LongitudinalCoefficients(_BakkerChannel):
    """F_x0(κ): D = a1F_z² + a2F_z, BCD = (a3F_z² + a4F_z) e^(−a5F_z), E = a6F_z² + a7F_z + a8,
    κ in percent (slide 46). Defaults: the 1987 example passenger-car set (Bakker, Nyborg and
    Pacejka, SAE 870421).

    Parameters
    ----------
    shape : float
        The shape factor C.
    a1, a2, a3, a4, a5, a6, a7, a8 : float
        The coefficients, loads in kN (above).
    """

    shape: float = 1.65
    a1: float = -21.3
    a2: float = 1144.0
    a3: float = 49.6
    a4: float = 226.0
    a5: float = 0.069
    a6: float = -0.006
    a7: float = 0.056
    a8: float = 0.486

    slip_per_radian = PERCENT_PER_UNIT_SLIP

    def __post_init__(self) -> None:
        super().__post_init__()
        self._require_force_channel()

    def stiffness(self, load_kn):
        """B C D = (a3 F_z² + a4 F_z) e^(−a5 F_z) [N per percent].

        Parameters
        ----------
        load_kn : float or numpy.ndarray
            Normal load F_z [kN].
        """
        return (self.a3 * load_kn * load_kn + self.a4 * load_kn) * bk.exp(-self.a5 * load_kn)


@known_fields
@dataclass(frozen=True, kw_only=True)
class LateralCoefficients(_BakkerChannel):
    """F_y0(α): D = a1F_z² + a2F_z, BCD = a3 sin(a4 atan(a5F_z)), E = a6F_z² + a7F_z + a8,
    α in degrees (slide 46). Defaults: the 1987 example set (SAE 870421).

    Parameters
    ----------
    shape : float
        The shape factor C.
    a1, a2, a3, a4, a5, a6, a7, a8 : float
        The coefficients, loads in kN (above).
    """

    shape: float = 1.30
    a1: float = -22.1
    a2: float = 1011.0
    a3: float = 1078.0
    a4: float = 1.82
    a5: float = 0.208
    a6: float = 0.000
    a7: float = -0.354
    a8: float = 0.707

    slip_per_radian = DEGREES_PER_RADIAN

    def __post_init__(self) -> None:
        super().__post_init__()
        self._require_force_channel()

    def stiffness(self, load_kn):
        """B C D = a3 sin(a4 atan(a5 F_z)) [N per degree].

        Parameters
        ----------
        load_kn : float or numpy.ndarray
            Normal load F_z [kN].
        """
        return self.a3 * bk.sin(self.a4 * bk.arctan(self.a5 * load_kn))


@known_fields
@dataclass(frozen=True, kw_only=True)
class AligningCoefficients(_BakkerChannel):
    """M_z0(α): D = a1F_z² + a2F_z, BCD = (a3F_z² + a4F_z) e^(−a5F_z), E = a6F_z² + a7F_z + a8,
    α in degrees (slide 47). D < 0 gives the aligning sign (M_z < 0 for α > 0, ISO 8855).
    Defaults: the 1987 example set (SAE 870421).

    Parameters
    ----------
    shape : float
        The shape factor C.
    a1, a2, a3, a4, a5, a6, a7, a8 : float
        The coefficients, loads in kN (above).
    """

    shape: float = 2.40
    a1: float = -2.72
    a2: float = -2.28
    a3: float = -1.86
    a4: float = -2.73
    a5: float = 0.110
    a6: float = -0.070
    a7: float = 0.643
    a8: float = -4.04

    slip_per_radian = DEGREES_PER_RADIAN

    def stiffness(self, load_kn):
        """B C D = (a3 F_z² + a4 F_z) e^(−a5 F_z) [N m per degree].

        Parameters
        ----------
        load_kn : float or numpy.ndarray
            Normal load F_z [kN].
        """
        return (self.a3 * load_kn * load_kn + self.a4 * load_kn) * bk.exp(-self.a5 * load_kn)


@known_fields
@dataclass(frozen=True, kw_only=True)
class LectureLateralFit:
    """The lecture's slide-65 lateral fit, F_z in N and α in degrees:

    B = b0 + (F_ref − F_z) b1,  C = c0 − (F_z − F_ref) c1,  D = d2 F_z² + d1 F_z + d0,  E = e.

    B is held >= 0 and D >= 0 (the fit leaves its range beyond about 12.6 kN and below 22 N).
    """

    reference_load: float = 5200.0
    """F_ref [N]."""
    b0: float = 0.185
    """B at F_ref [1/deg]."""
    b1: float = 1.0 / 40_000.0
    """Fall of B with load [1/(deg N)]."""
    c0: float = 1.26
    """C at F_ref [-]."""
    c1: float = 1.0 / 32_750.0
    """Fall of C with load [1/N]."""
    d2: float = -0.00003
    """[1/N]."""
    d1: float = 1.0296
    """[-]."""
    d0: float = -22.73
    """[N]."""
    e: float = -1.6
    """Curvature factor E [-]."""

    slip_per_radian = DEGREES_PER_RADIAN

    def __post_init__(self) -> None:
        require_finite_fields(self)
        require_positive(self, "reference_load", "d1")
        if self.d2 > 0 or self.d0 > 0:
            raise ParameterError(
                "LectureLateralFit: D = d2 Fz² + d1 Fz + d0 needs d2 <= 0 and d0 <= 0 (bounded "
                f"friction); got d2={self.d2!r}, d0={self.d0!r}"
            )

    def curve_parameters(self, Fz):
        """(B, C, D, E) at load F_z [N].

        Parameters
        ----------
        Fz : float or numpy.ndarray
            Normal load F_z [N].
        """
        load = positive_load(Fz)
        B = bk.maximum(self.b0 + (self.reference_load - load) * self.b1, 0.0)
        C = self.c0 - (load - self.reference_load) * self.c1
        D = bk.maximum(self.d2 * load * load + self.d1 * load + self.d0, 0.0)
        return B, C, D, self.e + 0.0 * load

    @property
    def reference_friction(self) -> float:
        """Largest D/F_z over all loads [-]."""
        return _quadratic_peak_ratio(self.d2, self.d1, self.d0)


@known_fields
@dataclass(frozen=True, kw_only=True)
class MagicFormula:
    """The lecture's Magic Formula tyre: three pure-slip channels combined by σ normalisation.

    ``MagicFormula(lateral=LectureLateralFit())`` uses the slide-65 lateral fit instead of
    the a1…a8 lateral channel. Camber is ignored by these coefficient sets.

    References
    ----------
    E. Bakker, L. Nyborg, H. B. Pacejka, "Tyre modelling for use in vehicle dynamics
    studies", SAE 870421, 1987; Pacejka (2012) ch. 4; lecture slides 46–50 and 65.
    """

    longitudinal: LongitudinalCoefficients = field(default_factory=LongitudinalCoefficients)
    """Longitudinal channel F_x0(κ)."""
    lateral: LateralCoefficients | LectureLateralFit = field(default_factory=LateralCoefficients)
    """Lateral channel F_y0(α)."""
    aligning: AligningCoefficients = field(default_factory=AligningCoefficients)
    """Aligning-moment channel M_z0(α)."""

    def _pure(self, channel, scale_channel, slip, Fz, mu):
        B, C, D, E = channel.curve_parameters(Fz)
        friction_scale = mu / scale_channel.reference_friction
        return magic_formula_curve(
            slip * channel.slip_per_radian, B / friction_scale, C, D * friction_scale, E
        )

    def forces(self, kappa, alpha, Fz, mu=1.0, gamma=0.0, speed=0.0) -> TireForces:
        """Tyre forces; see :class:`vdc.tires.base.TireModel` for the arguments."""
        check_tire_inputs(kappa, alpha, Fz, mu, gamma)
        return similarity_forces(
            kappa,
            alpha,
            lambda k: self._pure(self.longitudinal, self.longitudinal, k, Fz, mu),
            lambda a: self._pure(self.lateral, self.lateral, a, Fz, mu),
            lambda a: self._pure(self.aligning, self.lateral, a, Fz, mu),
        )

    def slip_stiffness(self, Fz):
        """(C_κ [N], C_α [N/rad]) = B C D of each force channel at load F_z, any μ."""
        return tuple(
            _stiffness_of(channel, Fz) for channel in (self.longitudinal, self.lateral)
        )


def _stiffness_of(channel, Fz):
    B, C, D, _ = channel.curve_parameters(Fz)
    return B * C * D * channel.slip_per_radian

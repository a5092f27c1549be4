"""Carpet plot: measured pure-slip curves as lookup tables over slip and load (slides 33–35).

F_x0(κ, F_z), F_y0(α, F_z) and M_z0(α, F_z) are interpolated bilinearly (clamped beyond the
table; a zero row at F_z = 0 is added so force vanishes at lift-off). Combined slip uses the
lecture's σ normalisation, as the Magic Formula does; the table's slip axis is the practical
slip κ, so the combined theoretical slip u is looked up at κ = u / (1 − u), which reproduces the
table exactly under pure slip. Road friction scales the table by the
similarity method: F(s; μ) = (μ/μ_ref) F_table(s μ_ref/μ), which keeps the slip stiffness.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass

import casadi as ca
import numpy as np

from vdc import backend as bk
from vdc.errors import ParameterError
from vdc.tires.base import TireForces, TireModel, check_tire_inputs, practical_slip
from vdc.tires.combined import similarity_forces
from vdc.validation import require_finite_fields, require_positive

__all__ = ["CarpetTire"]

FRICTION_TOLERANCE = 1e-9
"""Relative slack when checking that the table stays within μ_ref F_z."""


def _as_tuple(values) -> tuple:
    return tuple(tuple(float(v) for v in row) for row in np.atleast_2d(np.asarray(values, float)))


@dataclass(frozen=True, kw_only=True, eq=False)
class CarpetTire:
    """Lookup-table tyre built from measured (or tabulated) pure-slip curves."""

    slip_ratios: tuple[float, ...]
    """Breakpoints of the longitudinal slip κ [-], strictly increasing."""
    slip_angles: tuple[float, ...]
    """Breakpoints of the slip angle α [rad], strictly increasing."""
    loads: tuple[float, ...]
    """Breakpoints of the normal load F_z [N], strictly increasing, > 0."""
    longitudinal_force: tuple[tuple[float, ...], ...]
    """F_x0 [N], one row per load, one column per slip ratio."""
    lateral_force: tuple[tuple[float, ...], ...]
    """F_y0 [N], one row per load, one column per slip angle."""
    aligning_moment: tuple[tuple[float, ...], ...]
    """M_z0 [N m], one row per load, one column per slip angle."""
    reference_friction: float = 1.0
    """Friction coefficient of the surface the table was measured on, μ_ref [-]."""

    def __post_init__(self) -> None:
        for name in ("slip_ratios", "slip_angles", "loads"):
            axis = np.asarray(getattr(self, name), float)
            if axis.ndim != 1 or axis.size < 2 or not np.all(np.diff(axis) > 0):
                raise ParameterError(
                    f"CarpetTire.{name} must be a strictly increasing sequence of at least 2 "
                    f"values; got {getattr(self, name)!r}"
                )
            object.__setattr__(self, name, tuple(float(v) for v in axis))
        if self.loads[0] <= 0:
            raise ParameterError(f"CarpetTire.loads must be > 0; got {self.loads[0]!r}")
        for name, axis in (
            ("longitudinal_force", self.slip_ratios),
            ("lateral_force", self.slip_angles),
            ("aligning_moment", self.slip_angles),
        ):
            table = np.asarray(getattr(self, name), float)
            expected = (len(self.loads), len(axis))
            if table.shape != expected:
                raise ParameterError(
                    f"CarpetTire.{name} must have shape {expected} (loads × slips); "
                    f"got {table.shape}"
                )
            if not np.all(np.isfinite(table)):
                raise ParameterError(f"CarpetTire.{name} must be finite; got a NaN or inf")
            object.__setattr__(self, name, _as_tuple(table))
        require_finite_fields(self)
        require_positive(self, "reference_friction")
        for name in ("longitudinal_force", "lateral_force"):
            ratio = np.abs(np.asarray(getattr(self, name))) / np.asarray(self.loads)[:, None]
            if ratio.max() > self.reference_friction * (1 + FRICTION_TOLERANCE):
                raise ParameterError(
                    f"CarpetTire.{name} reaches |F|/Fz = {ratio.max():.4g}, above "
                    f"reference_friction = {self.reference_friction!r}; raise reference_friction "
                    "to the friction of the measuring surface"
                )

    @classmethod
    def from_model(
        cls,
        model: TireModel,
        *,
        slip_ratios: Sequence[float] = tuple(np.linspace(-1.0, 1.0, 81)),
        slip_angles: Sequence[float] = tuple(np.radians(np.linspace(-20.0, 20.0, 81))),
        loads: Sequence[float] = (1000.0, 2000.0, 3000.0, 4000.0, 5000.0, 6000.0, 8000.0),
        reference_friction: float = 1.0,
    ) -> CarpetTire:
        """Tabulate another tyre model's pure-slip curves at μ = ``reference_friction``.

        Parameters
        ----------
        model : TireModel
            The tyre to tabulate.
        slip_ratios : sequence of float
            κ grid [-].
        slip_angles : sequence of float
            α grid [rad].
        loads : sequence of float
            F_z grid [N].
        reference_friction : float
            μ of the tabulation [-].
        """
        kappa, load_k = np.meshgrid(slip_ratios, loads)
        alpha, load_a = np.meshgrid(slip_angles, loads)
        longitudinal = model.forces(kappa, 0.0 * kappa, load_k, mu=reference_friction)
        lateral = model.forces(0.0 * alpha, alpha, load_a, mu=reference_friction)
        return cls(
            slip_ratios=tuple(slip_ratios), slip_angles=tuple(slip_angles), loads=tuple(loads),
            longitudinal_force=_as_tuple(longitudinal.Fx), lateral_force=_as_tuple(lateral.Fy),
            aligning_moment=_as_tuple(lateral.Mz), reference_friction=reference_friction,
        )

    @functools.cached_property
    def _tables(self) -> dict[str, tuple]:
        """Per table: (load grid with 0 prepended, slip grid, values, casadi interpolant)."""
        loads = np.concatenate(([0.0], self.loads))
        tables = {}
        for name, axis in (
            ("longitudinal_force", self.slip_ratios),
            ("lateral_force", self.slip_angles),
            ("aligning_moment", self.slip_angles),
        ):
            slips = np.asarray(axis)
            values = np.vstack((np.zeros(len(slips)), np.asarray(getattr(self, name))))
            function = ca.interpolant(
                f"carpet_{name}", "linear", [loads, slips], values.ravel(order="F")
            )
            tables[name] = (loads, slips, values, function)
        return tables

    def _pure(self, name, slip, Fz, mu):
        loads, slips, values, function = self._tables[name]
        scale = mu / self.reference_friction
        return scale * bk.interpolate_table(loads, slips, values, Fz, slip / scale, function)

    def forces(self, kappa, alpha, Fz, mu=1.0, gamma=0.0, speed=0.0) -> TireForces:
        """Tyre forces; see :class:`vdc.tires.base.TireModel` for the arguments."""
        check_tire_inputs(kappa, alpha, Fz, mu, gamma)
        return similarity_forces(
            kappa,
            alpha,
            lambda u: self._pure("longitudinal_force", practical_slip(u), Fz, mu),
            lambda a: self._pure("lateral_force", a, Fz, mu),
            lambda a: self._pure("aligning_moment", a, Fz, mu),
        )

    def slip_stiffness(self, Fz):
        """(C_κ [N], C_α [N/rad]): slope of the first table cell above zero slip at load F_z."""
        stiffness = []
        for name, axis in (("longitudinal_force", self.slip_ratios),
                           ("lateral_force", self.slip_angles)):
            slips = np.asarray(axis)
            above = slips[np.searchsorted(slips, 0.0, side="right")]
            friction = self.reference_friction
            rise = self._pure(name, above, Fz, friction) - self._pure(name, 0.0, Fz, friction)
            stiffness.append(rise / above)
        return tuple(stiffness)

"""Plant augmented with reference models: tracking-error outputs and their integrals.

For a plant ẋ = A x + B u, y = C x + D u and references ẋ_j = A_j x_j + B_j u_j,
y_j = C_j x_j + D_j u_j (u_j: the plant inputs the reference reads, by name, usually the
driver's ``steer_front``), the augmented model has the state (x, x_1, ..., [ξ_1, ...]) and the
tracking errors

    e_j = y[tracked_j] − y_j,     ξ̇_j = e_j   (with integral action).

A state-feedback LQR on the augmented model with weight on ξ_j drives e_j to zero in steady
state for constant driver inputs (the integral states settle only when every e_j = 0);
without integral action a proportional state feedback leaves a steady-state error.
"""

from __future__ import annotations

from collections.abc import Sequence

import control
import numpy as np

from linear_models.reference import ReferenceModel
from linear_models.signals import control_inputs, named_state_space
from vdc.errors import ConfigError, did_you_mean

__all__ = ["augment_with_reference"]


def _index(names: Sequence[str], name: str, what: str) -> int:
    if name not in names:
        raise ConfigError(
            f"{what} {name!r} is not a signal of the plant; it has {tuple(names)}."
            f"{did_you_mean(name, names)}"
        )
    return list(names).index(name)


def _as_references(reference: ReferenceModel | Sequence[ReferenceModel]) -> list[ReferenceModel]:
    if isinstance(reference, ReferenceModel):
        references = [reference]
    elif isinstance(reference, list | tuple):
        references = list(reference)
    else:
        references = []
    if not references or not all(isinstance(r, ReferenceModel) for r in references):
        raise TypeError(
            "reference must be a ReferenceModel (from reference_yaw_rate or "
            f"reference_side_slip) or a non-empty sequence of them; got {reference!r:.80}"
        )
    tracked = [r.tracked_output for r in references]
    if len(set(tracked)) != len(tracked):
        raise ConfigError(f"each plant output may be tracked once; got references for {tracked}")
    return references


def augment_with_reference(
    model: control.StateSpace, reference: ReferenceModel | Sequence[ReferenceModel],
    integral_action: bool = True,
) -> control.StateSpace:
    """Augment a continuous plant with reference filters for LQR tracking design.

    Parameters
    ----------
    model : control.StateSpace
        Continuous plant with named signals, e.g. :func:`linear_models.bicycle`.
    reference : ReferenceModel or sequence of ReferenceModel
        Each tracks the plant output named by its ``tracked_output``.
    integral_action : bool
        Add the states ``<tracked>_error_integral`` ξ̇ = e [signal unit × s].

    Returns
    -------
    control.StateSpace
        States: the plant's, the references' and the error integrals. Inputs: the plant's.
        Outputs: the plant's, each reference ``<tracked>_reference``, then each
        ``<tracked>_error`` = plant output − reference.

    Raises
    ------
    ConfigError
        A reference input or tracked output that the plant does not have.
    """
    if not isinstance(model, control.StateSpace):
        raise TypeError(f"model must be a control.StateSpace; got {type(model).__name__}")
    if model.dt != 0:
        raise ConfigError(
            f"model must be continuous (dt = 0); got dt = {model.dt!r}. Augment the continuous "
            "model, then discretize the result."
        )
    references = _as_references(reference)
    plant = [np.asarray(m, dtype=float) for m in (model.A, model.B, model.C, model.D)]
    blocks = [plant]
    for ref in references:
        select = np.zeros((ref.model.ninputs, model.ninputs))  # plant inputs -> its inputs
        for row, name in enumerate(ref.model.input_labels):
            select[row, _index(model.input_labels, name, "reference input")] = 1.0
        _index(model.output_labels, ref.tracked_output, "tracked output")
        a_r, b_r, c_r, d_r = (np.asarray(m, dtype=float) for m in (
            ref.model.A, ref.model.B, ref.model.C, ref.model.D))
        blocks.append([a_r, b_r @ select, c_r, d_r @ select])

    # 1. Plant and references side by side: states (x, x_1, ...), outputs (y, y_1, ...).
    a_stack = _block_diagonal([block[0] for block in blocks])
    b_stack = np.vstack([block[1] for block in blocks])
    c_stack = _block_diagonal([block[2] for block in blocks])
    d_stack = np.vstack([block[3] for block in blocks])
    stacked_outputs = [*model.output_labels, *(ref.output_name for ref in references)]

    # 2. Tracking errors e_j = y[tracked_j] − y_j.
    tracked_rows = [stacked_outputs.index(ref.tracked_output) for ref in references]
    reference_rows = [stacked_outputs.index(ref.output_name) for ref in references]
    c_error = c_stack[tracked_rows] - c_stack[reference_rows]
    d_error = d_stack[tracked_rows] - d_stack[reference_rows]
    error_names = [f"{ref.tracked_output}_error" for ref in references]
    states = [*model.state_labels, *(s for ref in references for s in ref.model.state_labels)]
    c_all, d_all = np.vstack([c_stack, c_error]), np.vstack([d_stack, d_error])

    # 3. Integral action: ξ̇_j = e_j.
    if integral_action:
        n_integral = len(references)
        a_stack = np.block([
            [a_stack, np.zeros((a_stack.shape[0], n_integral))],
            [c_error, np.zeros((n_integral, n_integral))],
        ])
        b_stack = np.vstack([b_stack, d_error])
        c_all = np.hstack([c_all, np.zeros((c_all.shape[0], n_integral))])
        states.extend(f"{name}_integral" for name in error_names)
    return named_state_space(
        a_stack, b_stack, c_all, d_all, states=states, inputs=model.input_labels,
        outputs=[*stacked_outputs, *error_names], name=f"{model.name}_tracking",
        controls=control_inputs(model),
    )


def _block_diagonal(blocks: Sequence[np.ndarray]) -> np.ndarray:
    rows = sum(block.shape[0] for block in blocks)
    columns = sum(block.shape[1] for block in blocks)
    result = np.zeros((rows, columns))
    row = column = 0
    for block in blocks:
        result[row:row + block.shape[0], column:column + block.shape[1]] = block
        row, column = row + block.shape[0], column + block.shape[1]
    return result

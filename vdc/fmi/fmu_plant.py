"""An FMU as a plant of vdc's sampled loop: a vdc controller closes around an external model
(CarSim, Simulink, Dymola, a vdc export) by signal names.

The FMU (FMI 2.0 or 3.0 co-simulation, run by FMPy: ``pip install "vdc[fmi]"``) steps itself:
each plant step of :func:`vdc.simulate` sets its inputs, reads its outputs and calls
``doStep(plant_dt)``. Its input and output variables are the plant's inputs and outputs by
name, with the units of the model description (else vdc's signal table); the ``x.NAME``
variables of a vdc FMU are its states (logged, and set as the initial state). So the wiring
checks before the run that every signal a controller reads is an output of the FMU and every
command it gives an input, naming the one that is not (with the nearest valid name).

Not for an FMU: the fused loop and vdc's RK4 guard (the FMU integrates with its own solver),
:meth:`~vdc.plants.base.Plant.linearize` and ``to_iosys`` (no expressions).
"""

from __future__ import annotations

import shutil
import tempfile
from pathlib import Path

import numpy as np

from vdc.errors import ConfigError, SimulationError
from vdc.fmi.model_description import description_root
from vdc.plants.base import Plant

__all__ = ["FmuPlant", "STATE_PREFIX"]

STATE_PREFIX = "x."
"""The name prefix of a vdc FMU's state variables."""


def _fmpy():
    try:
        import fmpy
    except ImportError:
        raise ConfigError("an FMU plant needs FMPy: pip install \"vdc[fmi]\"") from None
    return fmpy


def _vdc_annotation(path: Path) -> dict[str, dict[str, str]]:
    """Input name → the attributes of its ``<Input>`` in the FMU's vdc annotation (empty
    for an FMU of another tool)."""
    root = description_root(path)
    found = {}
    for parent in (*root.iter("Tool"), *root.iter("Annotation")):
        if parent.get("name") == "vdc" or parent.get("type") == "vdc":
            found.update({item.get("name"): dict(item.attrib) for item in parent.iter("Input")})
    return found


class FmuPlant(Plant):
    """A co-simulation FMU as a plant (see the module text).

    Parameters
    ----------
    path : str or path
        The ``.fmu`` file.
    instance_name : str
        The name the FMU's instance is given (in its log messages).
    """

    symbolic = False

    def __init__(self, path: str | Path, instance_name: str = "vdc") -> None:
        fmpy = _fmpy()
        self.path = Path(path)
        if not self.path.is_file():
            raise ConfigError(f"no FMU file {str(self.path)!r}")
        try:
            description = fmpy.read_model_description(str(self.path), validate=True)
        except Exception as error:  # noqa: BLE001 - FMPy reports a bad file many ways
            raise ConfigError(f"{str(self.path)!r} is no valid FMU: {error}") from None
        if description.coSimulation is None:
            raise ConfigError(f"{str(self.path)!r} offers no co-simulation (model exchange "
                              "only); vdc steps an FMU by doStep")
        self.description = description
        self.instance_name = instance_name
        real = ("Real", "Float64")
        variables = [v for v in description.modelVariables if v.type in real]
        skipped = [v.name for v in description.modelVariables
                   if v.type not in real and v.causality in ("input", "output")]
        if skipped:
            raise ConfigError(f"{str(self.path)!r}: inputs and outputs must be Real or Float64; "
                              f"{skipped[:3]} are not")
        self._inputs = [v for v in variables if v.causality == "input"]
        self._outputs = [v for v in variables if v.causality == "output"]
        self._states = [v for v in variables if v.name.startswith(STATE_PREFIX)
                        and v.causality == "local"]
        self.input_names = tuple(v.name for v in self._inputs)
        self.output_names = tuple(v.name for v in self._outputs)
        self.state_names = tuple(v.name[len(STATE_PREFIX):] for v in self._states)
        self.signal_units = {self._signal(v): v.unit
                             for v in (*self._inputs, *self._outputs, *self._states) if v.unit}
        """The model description's units (:attr:`units` takes vdc's signal table for the
        rest, and names a signal neither knows)."""
        self._references = {kind: [v.valueReference for v in variables] for kind, variables in
                            (("inputs", self._inputs), ("outputs", self._outputs),
                             ("states", self._states))}
        self._annotation = _vdc_annotation(self.path)
        self._instance = None
        self._unzipped: str | None = None

    def _signal(self, variable) -> str:
        name = variable.name
        return name[len(STATE_PREFIX):] if variable in self._states else name

    def __repr__(self) -> str:
        return f"FmuPlant({str(self.path)!r})"

    def __del__(self) -> None:
        self._close()
        if getattr(self, "_unzipped", None):
            shutil.rmtree(self._unzipped, ignore_errors=True)

    # ----------------------------------------------------------------- the Plant protocol
    def equations(self, x, u):
        """An FMU has no expressions: ConfigError.

        Parameters
        ----------
        x, u : types.SimpleNamespace
            Unused.
        """
        raise ConfigError(f"{self!r} is an FMU: it has no equations to linearise, generate or "
                          "fuse; simulate it (vdc.simulate) in the numeric loop")

    def declared_input_roles(self):
        """The roles a vdc FMU states for its inputs (``None`` for another tool's FMU, or
        where an input has none)."""
        roles = {name: self._annotation.get(name, {}).get("role") for name in self.input_names}
        return None if None in roles.values() else roles

    def declared_road_friction(self):
        """The inputs a vdc FMU states as the road's friction μ, with their wheels."""
        return {name: tuple(item["roadFrictionOf"].split())
                for name, item in self._annotation.items()
                if "roadFrictionOf" in item and name in self.input_names}

    def default_input(self) -> dict[str, float]:
        """The FMU inputs' start values (0 where one has none)."""
        return {v.name: float(v.start) if v.start is not None else 0.0 for v in self._inputs}

    def initial_state(self, speed: float = 0.0) -> np.ndarray:
        """The start values of the FMU's ``x.*`` states. A ``speed`` [m/s] other than 0 must be
        the start of ``x.vx``: the FMU cannot make a consistent state at another speed (give
        the whole state by name as ``x0``).

        Parameters
        ----------
        speed : float
            The manoeuvre's initial speed [m/s] (0: the FMU's own).
        """
        state = np.array([float(v.start) if v.start is not None else 0.0
                          for v in self._states])
        if speed and "vx" in self.state_names:
            start = state[self.state_names.index("vx")]
            if abs(start - speed) > 1e-9 * max(1.0, abs(speed)):
                raise ConfigError(f"{self!r} starts at vx = {start:.6g} m/s (its x.vx); the "
                                  f"manoeuvre starts at {speed:.6g} m/s: export the FMU at "
                                  "that speed or give every state by name as x0")
        return state

    def start_run(self, x0: np.ndarray) -> None:
        """Instantiate the FMU afresh, with ``x0`` as the start of its ``x.*`` states.

        Parameters
        ----------
        x0 : numpy.ndarray
            The run's initial state.
        """
        self._close()
        fmpy = _fmpy()
        if self._unzipped is None:
            self._unzipped = tempfile.mkdtemp(prefix="vdc_fmu_")
            fmpy.extract(str(self.path), self._unzipped)
        self._instance = _Instance(self, self._unzipped)
        self._instance.start(self._references["states"], x0)

    def output(self, t: float, x, u) -> np.ndarray:
        """The FMU's outputs with the inputs ``u`` set, at its current state (``x``, which the
        loop keeps equal to it).

        Parameters
        ----------
        t : float
            Time [s] (the FMU keeps its own).
        x : numpy.ndarray
            The state vector.
        u : numpy.ndarray
            The input vector.
        """
        instance = self._running()
        instance.set(self._references["inputs"], u)
        return instance.get(self._references["outputs"])

    def period_function(self, dt: float, steps: int, integrator: str = "rk4",
                        compiled: bool = False, substeps: int = 1,
                        rate_columns: tuple[int, ...] = (), checked: bool = False):
        """``steps`` steps of ``dt`` by the FMU: (x_0, U) → (X, Y, y_next[, ok]), as the loop
        calls a plant's period function (:meth:`vdc.plants.base.Plant.period_function`).

        Parameters
        ----------
        dt : float
            The communication step [s].
        steps : int
            Steps per call.
        integrator : str
            Must be ``"rk4"`` (the default): the FMU integrates with its own solver.
        compiled : bool
            Unused (the FMU is compiled).
        substeps : int
            Must be 1 (no RK4 guard on an FMU).
        rate_columns : tuple of int
            Must be empty (the FMU declares no stiff modes).
        checked : bool
            Also return ok (1 when every state and output is finite).
        """
        if integrator != "rk4" or substeps != 1 or rate_columns:
            raise ConfigError(f"{self!r} integrates with its own solver: integrator, substeps "
                              "and the RK4 guard do not apply")
        return _FmuPeriod(self, float(dt), bool(checked))

    # ----------------------------------------------------------------- the instance
    def _running(self) -> _Instance:
        if self._instance is None:
            self.start_run(self.initial_state())
        return self._instance

    def _close(self) -> None:
        instance, self._instance = getattr(self, "_instance", None), None
        if instance is not None:
            instance.close()


class _Instance:
    """One FMPy instance of the FMU (2.0 or 3.0), with the messages it logged."""

    def __init__(self, plant: FmuPlant, unzipped: str) -> None:
        from fmpy.fmi2 import FMU2Slave
        from fmpy.fmi3 import FMU3Slave

        description = plant.description
        self.plant, self.messages = plant, []
        self.version = description.fmiVersion
        identifier = description.coSimulation.modelIdentifier
        if self.version.startswith("2"):
            self.fmu = FMU2Slave(guid=description.guid, unzipDirectory=unzipped,
                                 modelIdentifier=identifier,
                                 instanceName=plant.instance_name)
            self._setter, self._getter = self.fmu.setReal, self.fmu.getReal
        else:
            self.fmu = FMU3Slave(guid=description.instantiationToken,
                                 unzipDirectory=unzipped, modelIdentifier=identifier,
                                 instanceName=plant.instance_name)
            self._setter, self._getter = self.fmu.setFloat64, self.fmu.getFloat64

    def start(self, references: list[int], values: np.ndarray) -> None:
        """Instantiate and initialise, the variables ``references`` set to ``values`` first."""
        if self.version.startswith("2"):
            self.fmu.instantiate(callbacks=self._callbacks())
            self.fmu.setupExperiment(startTime=0.0)
            self.set(references, values)
            self.fmu.enterInitializationMode()
        else:
            self.fmu.instantiate(logMessage=self._log3)
            self.set(references, values)
            self.fmu.enterInitializationMode(startTime=0.0)
        self.fmu.exitInitializationMode()
        self.time = 0.0

    def _callbacks(self):
        from fmpy.fmi2 import (
            calloc,
            fmi2CallbackAllocateMemoryTYPE,
            fmi2CallbackFreeMemoryTYPE,
            fmi2CallbackFunctions,
            fmi2CallbackLoggerTYPE,
            free,
        )

        def log(environment, name, status, category, message):
            self.messages.append(message.decode("utf-8", "replace"))

        callbacks = fmi2CallbackFunctions()
        callbacks.logger = fmi2CallbackLoggerTYPE(log)
        callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        self._kept = callbacks  # ctypes callbacks must outlive the instance
        return callbacks

    def _log3(self, environment, status, category, message) -> None:
        """FMI 3.0's log callback (FMPy wraps it): keep the message."""
        self.messages.append(message.decode("utf-8", "replace"))

    def _call(self, function, *arguments):
        try:
            return function(*arguments)
        except Exception as error:  # noqa: BLE001 - FMPy raises its own FMICallException
            said = "; ".join(self.messages[-3:]) or str(error)
            raise SimulationError(f"{self.plant!r} at t = {self.time:.6g} s: {said}") from None

    def set(self, references: list[int], values: np.ndarray) -> None:
        if references:
            self._call(self._setter, references, np.asarray(values, float).tolist())

    def get(self, references: list[int]) -> np.ndarray:
        if not references:
            return np.zeros(0)
        return np.asarray(self._call(self._getter, references), float)

    def step(self, dt: float) -> None:
        self._call(self.fmu.doStep, self.time, dt)
        self.time += dt

    def close(self) -> None:
        try:
            self.fmu.terminate()
            self.fmu.freeInstance()
        except Exception:  # noqa: BLE001, S110 - closing an FMU that failed already
            pass


class _FmuPeriod:
    """FMU steps of ``dt``, one per input column of a call, shaped as a plant's period
    function."""

    def __init__(self, plant: FmuPlant, dt: float, checked: bool) -> None:
        self.plant, self.dt, self.checked = plant, dt, checked

    def views(self, x0, inputs):
        """(X, Y, y_next[, ok]) of one FMU step per column of ``inputs``, from ``x0``.

        Parameters
        ----------
        x0 : numpy.ndarray
            The state the loop holds (the FMU's own, which it keeps).
        inputs : numpy.ndarray
            One input column per step.
        """
        plant = self.plant
        instance, references = plant._running(), plant._references
        inputs = np.asarray(inputs, float).reshape(len(plant.input_names), -1)
        steps = inputs.shape[1]
        states = np.empty((len(plant.state_names), steps))
        outputs = np.empty((len(plant.output_names), steps))
        for k in range(steps):
            instance.set(references["inputs"], inputs[:, k])
            outputs[:, k] = instance.get(references["outputs"])
            instance.step(self.dt)
            states[:, k] = instance.get(references["states"])
        measured = instance.get(references["outputs"])
        results = [states, outputs, measured]
        if self.checked:
            sound = np.isfinite(states).all() and np.isfinite(outputs).all()
            results.append(np.array([[1.0 if sound else 0.0]]))
        return tuple(results)

    __call__ = views

"""The ``modelDescription.xml`` of an exported FMU, FMI 2.0 or 3.0 co-simulation.

Every variable carries its SI unit, defined in ``UnitDefinitions`` with its SI base-unit
exponents and factor where pint can read it (``km/h`` is m s⁻¹ × 1/3.6; ``rad`` counted as
its own base unit, as FMI does). The fixed step and the integrator are stated three times:
the model's description, ``DefaultExperiment stepSize`` and a ``vdc`` annotation
(``<vdc><Integrator method="rk4|etdrk4" step="…" substeps="…" controllerPeriod="…"/>…</vdc>``);
FMI 3.0 also has the step as ``fixedInternalStepSize``. The annotation also gives each plant
input's role (``<Input name="mu_fl" role="parameter" roadFrictionOf="fl"/>``), so that
:class:`vdc.fmi.FmuPlant` knows which inputs a manoeuvre's road friction sets.
"""

from __future__ import annotations

import functools
import xml.etree.ElementTree as ElementTree

from vdc._version import __version__
from vdc.fmi.model import FmuModel, FmuVariable

__all__ = ["FMI_VERSIONS", "base_unit", "description_root", "instantiation_token",
           "model_description", "variable_names"]

FMI_VERSIONS = ("2.0", "3.0")
"""The FMI versions an FMU is exported in."""
DIMENSIONS = {"[length]": "m", "[mass]": "kg", "[time]": "s", "[current]": "A",
              "[temperature]": "K", "[substance]": "mol", "[luminosity]": "cd"}
"""pint's base dimensions → FMI's BaseUnit attribute."""


@functools.cache
def _registry():
    import pint

    return pint.UnitRegistry()


def base_unit(unit: str) -> dict[str, str] | None:
    """FMI ``BaseUnit`` attributes of ``unit`` (exponents of kg, m, s, A, K, mol, cd, rad and
    the factor), or ``None`` where pint cannot read it (``-``: no BaseUnit, dimensionless).

    Parameters
    ----------
    unit : str
        The unit as vdc writes it (``m/s²``, ``N m``, ``rad/s``).
    """
    if unit in ("", "-"):
        return None
    registry = _registry()
    try:
        parsed = registry.Unit(unit.replace("²", "**2").replace("³", "**3"))
        quantity = registry.Quantity(1.0, parsed).to_base_units()
    except Exception:  # noqa: BLE001 - pint raises many kinds for a unit it cannot read
        return None
    attributes = {DIMENSIONS[d]: f"{e:g}" for d, e in quantity.dimensionality.items()
                  if d in DIMENSIONS and e}
    angles = {"radian": 1.0, "degree": 1.0}
    radians = sum(e for name, e in parsed._units.items() if name in angles)
    if radians:
        attributes["rad"] = f"{radians:g}"
    if float(quantity.magnitude) != 1.0:
        attributes["factor"] = repr(float(quantity.magnitude))
    return attributes


def _number(value: float) -> str:
    return repr(float(value))


def _unit_definitions(parent: ElementTree.Element, variables: tuple[FmuVariable, ...]) -> None:
    units = sorted({v.unit for v in variables if v.unit} | {"s"})
    definitions = ElementTree.SubElement(parent, "UnitDefinitions")
    for unit in units:
        element = ElementTree.SubElement(definitions, "Unit", name=unit)
        base = base_unit(unit)
        if base:
            ElementTree.SubElement(element, "BaseUnit", base)


def _vdc_annotation(tool: ElementTree.Element, model: FmuModel) -> None:
    """The integrator, and each plant input's role and road wheels (read by FmuPlant), in
    one ``<vdc>`` element (an annotation holds one)."""
    parent = ElementTree.SubElement(tool, "vdc")
    ElementTree.SubElement(parent, "Integrator", _integrator(model))
    for name, role in model.roles.items():
        attributes = {"name": name, "role": role}
        if name in model.road_friction:
            attributes["roadFrictionOf"] = " ".join(model.road_friction[name])
        ElementTree.SubElement(parent, "Input", attributes)


def _integrator(model: FmuModel) -> dict[str, str]:
    return {"method": model.integrator, "step": _number(model.plant_step),
            "substeps": str(model.substeps), "controllerPeriod": _number(model.tick)}


def _common_root(model: FmuModel, version: str) -> ElementTree.Element:
    token = "instantiationToken" if version == "3.0" else "guid"
    return ElementTree.Element("fmiModelDescription", {
        "fmiVersion": version, "modelName": model.identifier, token: instantiation_token(model),
        "description": model.description, "generationTool": f"vdc {__version__}",
        "variableNamingConvention": "flat"})


def instantiation_token(model: FmuModel) -> str:
    """The guid (FMI 2.0) or instantiation token (3.0): a digest of the variables, so that a
    library is never run with another model's description.

    Parameters
    ----------
    model : FmuModel
        The FMU's content.
    """
    import hashlib

    digest = hashlib.sha256(repr((model.identifier, model.description, [
        (v.name, v.causality, v.unit, v.start) for v in model.variables])).encode()).hexdigest()
    return "{" + f"{digest[:8]}-{digest[8:12]}-{digest[12:16]}-{digest[16:20]}-{digest[20:32]}" \
        + "}"


def _variable_attributes(variable: FmuVariable, reference: int) -> dict[str, str]:
    attributes = {"name": variable.name, "valueReference": str(reference),
                  "description": variable.description, "causality": variable.causality,
                  "variability": variable.variability, "initial": variable.initial}
    if variable.causality == "input":
        del attributes["initial"]  # FMI: an input has no initial attribute
    return attributes


def _fmi2(model: FmuModel, sources: list[str]) -> ElementTree.Element:
    root = _common_root(model, "2.0")
    root.set("numberOfEventIndicators", "0")
    cosimulation = ElementTree.SubElement(root, "CoSimulation", {
        "modelIdentifier": model.identifier,
        "canHandleVariableCommunicationStepSize": "true",
        "canNotUseMemoryManagementFunctions": "true"})
    files = ElementTree.SubElement(cosimulation, "SourceFiles")
    for source in sources:
        ElementTree.SubElement(files, "File", name=source)
    _unit_definitions(root, model.variables)
    ElementTree.SubElement(root, "DefaultExperiment", startTime="0.0",
                           stepSize=_number(model.plant_step))
    _vdc_annotation(ElementTree.SubElement(ElementTree.SubElement(root, "VendorAnnotations"),
                                           "Tool", name="vdc"), model)
    variables = ElementTree.SubElement(root, "ModelVariables")
    for reference, variable in enumerate(model.variables):
        scalar = ElementTree.SubElement(variables, "ScalarVariable",
                                        _variable_attributes(variable, reference))
        real = {"unit": variable.unit} if variable.unit else {}
        if variable.start is not None:
            real["start"] = _number(variable.start)
        ElementTree.SubElement(scalar, "Real", real)
    structure = ElementTree.SubElement(root, "ModelStructure")
    outputs = [i for i, v in enumerate(model.variables, start=1) if v.causality == "output"]
    listed = ElementTree.SubElement(structure, "Outputs")
    for index in outputs:
        ElementTree.SubElement(listed, "Unknown", index=str(index))
    initial = ElementTree.SubElement(structure, "InitialUnknowns")
    for index in outputs:
        ElementTree.SubElement(initial, "Unknown", index=str(index))
    return root


def _fmi3(model: FmuModel) -> ElementTree.Element:
    root = _common_root(model, "3.0")
    ElementTree.SubElement(root, "CoSimulation", {
        "modelIdentifier": model.identifier,
        "canHandleVariableCommunicationStepSize": "true",
        "fixedInternalStepSize": _number(model.plant_step)})
    _unit_definitions(root, model.variables)
    ElementTree.SubElement(root, "DefaultExperiment", startTime="0.0",
                           stepSize=_number(model.plant_step))
    variables = ElementTree.SubElement(root, "ModelVariables")
    time_reference = len(model.variables)
    ElementTree.SubElement(variables, "Float64", name="time",
                           valueReference=str(time_reference), causality="independent",
                           variability="continuous", unit="s", description="simulation time")
    for reference, variable in enumerate(model.variables):
        attributes = _variable_attributes(variable, reference)
        if variable.unit:
            attributes["unit"] = variable.unit
        if variable.start is not None:
            attributes["start"] = _number(variable.start)
        ElementTree.SubElement(variables, "Float64", attributes)
    structure = ElementTree.SubElement(root, "ModelStructure")
    outputs = [i for i, v in enumerate(model.variables) if v.causality == "output"]
    for reference in outputs:
        ElementTree.SubElement(structure, "Output", valueReference=str(reference))
    for reference in outputs:
        ElementTree.SubElement(structure, "InitialUnknown", valueReference=str(reference))
    _vdc_annotation(ElementTree.SubElement(ElementTree.SubElement(root, "Annotations"),
                                           "Annotation", type="vdc"), model)
    return root


def model_description(model: FmuModel, version: str, sources: list[str]) -> str:
    """The model description's XML text.

    Parameters
    ----------
    model : FmuModel
        The FMU's content.
    version : str
        ``"2.0"`` or ``"3.0"``.
    sources : list of str
        The C files under ``sources/`` (listed in FMI 2.0's ``SourceFiles``).
    """
    root = _fmi2(model, sources) if version == "2.0" else _fmi3(model)
    ElementTree.indent(root)
    return ElementTree.tostring(root, encoding="unicode", xml_declaration=True) + "\n"


def description_root(path) -> ElementTree.Element:
    """The root element of an FMU's ``modelDescription.xml``.

    Parameters
    ----------
    path : str or path
        The ``.fmu`` file.
    """
    import zipfile

    with zipfile.ZipFile(path) as archive:
        return ElementTree.fromstring(archive.read("modelDescription.xml"))


def variable_names(path, causality: str) -> list[str]:
    """The names of an FMU's variables of one causality, read from its model description
    (FMI 2.0 or 3.0).

    Parameters
    ----------
    path : str or path
        The ``.fmu`` file.
    causality : str
        ``input``, ``output``, ``parameter``, ``local``, ...
    """
    return [element.get("name") for element in description_root(path).find("ModelVariables")
            if element.get("causality") == causality]

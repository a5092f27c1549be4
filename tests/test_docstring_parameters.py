"""Every public parameter documented and every documented parameter real (issue 34).

The rule lives in ``docs/_ext/vdc_parameter_docs.py``; the documentation build applies the same
rule.
"""

from __future__ import annotations

import importlib.util
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

import pytest

EXTENSIONS = Path(__file__).resolve().parents[1] / "docs" / "_ext"


def _load(name: str):
    if str(EXTENSIONS) not in sys.path:
        sys.path.insert(0, str(EXTENSIONS))
    spec = importlib.util.spec_from_file_location(name, EXTENSIONS / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


rule = _load("vdc_parameter_docs")


@pytest.fixture(scope="module")
def found():
    return rule.all_problems()


def test_every_public_parameter_is_documented_and_every_documented_one_exists(found):
    assert not found, "\n".join(f"{name}: {'; '.join(problems)}" for name, problems in
                                sorted(found.items()))


def test_the_check_covers_the_packages_public_names():
    checked = rule.public_objects()
    for name in ("vdc.simulation.loop.simulate", "controllers.slip.abs_rule.RuleBasedABS",
                 "controllers.slip.abs_rule.RuleBasedABS.step", "linear_models.bicycle.bicycle",
                 "vdc.tires.magic_formula.MagicFormula.forces"):
        assert name in checked
    assert len(checked) > 700


# --- the rule itself, on objects written to pass or fail it ------------------------------------

def documented(speed, mu=1.0):
    """A function with both parameters documented.

    Parameters
    ----------
    speed, mu : float
        Two at once.
    """


def half_documented(speed, mu=1.0, *options, **settings):
    """One parameter documented.

    Parameters
    ----------
    speed : float
        The speed [m/s].
    """


def documents_a_ghost(speed):
    """A documented parameter that the signature does not have.

    Parameters
    ----------
    speed : float
        The speed [m/s].
    sped : float
        A typo.
    """


def prose_only(speed):
    """Named in the prose (``speed``) but not in a Parameters section."""


def test_the_rule_finds_undocumented_and_nonexistent_parameters():
    assert rule.problems(documented) == []
    assert rule.problems(half_documented) == ["parameters not documented: mu, options, settings"]
    assert rule.problems(documents_a_ghost) == ["documented parameters that do not exist: sped"]
    assert rule.problems(prose_only) == ["parameters not documented: speed"]


@dataclass
class FieldsByDocstring:
    """A record whose fields are documented under them."""

    speed: float
    """[m/s]"""
    mu: float = 1.0


class ByAttributes(NamedTuple):
    """A record whose fields are documented as Attributes.

    Attributes
    ----------
    speed : float
        [m/s]
    """

    speed: float


class Implementation:
    """A tyre model that documents ``forces`` through the protocol it implements."""

    def __init__(self):
        """Nothing to set."""

    def forces(self, kappa, alpha, Fz, mu=1.0, gamma=0.0, speed=0.0):
        return None

    def slip_stiffness(self, load):
        """The parameter's name differs from the protocol's: not documented by it."""


def test_records_may_document_fields_under_them_or_as_attributes(monkeypatch):
    monkeypatch.setattr(rule, "PACKAGES", (*rule.PACKAGES, __name__))
    assert rule.problems(FieldsByDocstring) == ["parameters not documented: mu"]
    assert rule.problems(ByAttributes) == []


def test_a_method_is_documented_by_the_protocol_it_implements(monkeypatch):
    monkeypatch.setattr(rule, "PACKAGES", (*rule.PACKAGES, __name__))
    assert rule.problems(Implementation) == []
    assert rule.problems(vars(Implementation)["forces"], Implementation, "forces") == []
    assert rule.problems(vars(Implementation)["slip_stiffness"], Implementation,
                         "slip_stiffness") == ["parameters not documented: load"]

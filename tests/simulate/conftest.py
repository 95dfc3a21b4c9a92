"""Fixtures of the simulate tests (the builders: :mod:`simulate_helpers`)."""

from __future__ import annotations

import pytest

from papilio.kinematics import load_preset_kinematics
from papilio.morphology import load_preset


@pytest.fixture(scope="session")
def butterfly_b():
    return load_preset("parantica_sita_b")


@pytest.fixture(scope="session")
def kinematics_b():
    return load_preset_kinematics("parantica_sita_b")

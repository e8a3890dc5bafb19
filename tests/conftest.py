"""Shared fixtures: the paper's parameters come from config/config.yaml, nowhere else.

``paper_cfg`` is a fresh copy of the default config (a test may change it);
``table1`` is its Table 1 plant (``config.nominal_coefficients``) and
``physical`` its link parameter set (``config.physical_params``).
"""

import copy
from pathlib import Path

import pytest
import yaml

from pdnstudy.config import nominal_coefficients, physical_params

CONFIG_PATH = Path(__file__).resolve().parents[1] / "config" / "config.yaml"


@pytest.fixture(scope="session")
def _default_cfg() -> dict:
    return yaml.safe_load(CONFIG_PATH.read_text())


@pytest.fixture
def paper_cfg(_default_cfg) -> dict:
    """The default config (a deep copy)."""
    return copy.deepcopy(_default_cfg)


@pytest.fixture(scope="session")
def table1(_default_cfg):
    """The nominal plant of Table 1 (``Coefficients``) from the config."""
    return nominal_coefficients(_default_cfg)


@pytest.fixture(scope="session")
def physical(_default_cfg):
    """The physical link parameters (``PhysicalParams``) from the config."""
    return physical_params(_default_cfg)

"""Shared pytest set-up: hypothesis profiles, the golden vectors, the installed package.

The tests run against the installed ``fingertrack`` (``pip install .``). Importing it (and
every submodule) here, before collection, makes the doctests of ``python/fingertrack`` run
on the installed modules too (pytest's importlib mode reuses modules already imported).

Hypothesis profiles: ``ci`` (default, fast) and ``thorough`` (many more examples); choose
one with ``HYPOTHESIS_PROFILE=thorough pytest``.
"""

from __future__ import annotations

import importlib
import json
import os
import pkgutil
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, settings

import fingertrack

for _module in pkgutil.iter_modules(fingertrack.__path__, "fingertrack."):
    if _module.name != "fingertrack.__main__":
        importlib.import_module(_module.name)

settings.register_profile(
    "ci", max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile(
    "thorough", max_examples=2000, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

FIXTURES = Path(__file__).parent / "fixtures"


@pytest.fixture(scope="session")
def vectors() -> dict[str, Any]:
    """The worked vectors (tests/fixtures/test_vectors.json, a copy of shared/vectors)."""
    with open(FIXTURES / "test_vectors.json", encoding="utf-8") as f:
        data: dict[str, Any] = json.load(f)
    return data

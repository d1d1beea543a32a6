"""Shared pytest set-up: hypothesis profiles, the golden vectors, the installed package.

The tests run against the installed ``fingertrack`` (``pip install .``). Importing it (and
every submodule) here, before collection, makes the doctests of ``python/fingertrack`` run
on the installed modules too (pytest's importlib mode reuses modules already imported).

Hypothesis profiles: ``ci`` (default, fast) and ``thorough`` (many more examples); choose
one with ``HYPOTHESIS_PROFILE=thorough pytest``.
"""

from __future__ import annotations

import importlib
import importlib.util
import json
import os
import pkgutil
import sys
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

# the audit's exact references (tests/test_audit_ref.py), one module shared by the audit tests
# (importlib mode puts no test directory on sys.path): `import_module("fingertrack_audit_ref")`
_ref_spec = importlib.util.spec_from_file_location(
    "fingertrack_audit_ref", Path(__file__).with_name("test_audit_ref.py")
)
assert _ref_spec is not None and _ref_spec.loader is not None
_ref = importlib.util.module_from_spec(_ref_spec)
sys.modules["fingertrack_audit_ref"] = _ref
_ref_spec.loader.exec_module(_ref)


@pytest.fixture(scope="session")
def vectors() -> dict[str, Any]:
    """The worked vectors (tests/fixtures/test_vectors.json, a copy of shared/vectors)."""
    with open(FIXTURES / "test_vectors.json", encoding="utf-8") as f:
        data: dict[str, Any] = json.load(f)
    return data

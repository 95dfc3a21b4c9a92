"""`import papilio` makes idle OpenMP threads sleep (`papilio.threads`).

Checked in a fresh interpreter: the variable must be set before libgomp is loaded, which
happens when papilio imports Pinocchio (its dynamics), so the test also checks that libgomp,
once loaded by papilio's imports, was loaded after the setting.
"""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

_PROBE = """
import os
before = any("libgomp" in line for line in open("/proc/self/maps"))
import papilio
from papilio.simulate import Simulation  # loads Pinocchio (and libgomp with it)
print(os.environ.get("OMP_WAIT_POLICY"), papilio.PASSIVE_OPENMP_THREADS, before)
"""


def _probe(policy: str | None) -> str:
    env = dict(os.environ)
    env.pop("OMP_WAIT_POLICY", None)
    if policy is not None:
        env["OMP_WAIT_POLICY"] = policy
    result = subprocess.run([sys.executable, "-c", _PROBE], env=env, capture_output=True,
                            text=True, check=True, timeout=300)
    return result.stdout.strip()


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc/self/maps")
@pytest.mark.parametrize(("policy", "expected"), [
    (None, "PASSIVE True False"),      # unset: papilio sets it before libgomp loads
    ("ACTIVE", "ACTIVE False False"),  # the user's choice is kept
])
def test_wait_policy_is_set_before_libgomp_loads(policy: str | None, expected: str) -> None:
    assert _probe(policy) == expected

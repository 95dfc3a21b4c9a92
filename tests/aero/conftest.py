"""Settings for the aerodynamics tests (the only ones that import JAX).

JAX compilation cache: every :class:`papilio.aero.ibm.solver.FlowSolver` compiles its own
time step (the grid's constants are baked into the program), and compiling, not stepping, is
nearly all of the Navier-Stokes tests' time (a first step 2-4 s, the next ones milliseconds).
JAX's persistent cache lets a test that builds the same solver as an earlier one (the same
program) load it instead of compiling it again, within one run and across runs: measured on
tests/aero/test_aero_ibm*.py, 70 CPU-s without it, 54 CPU-s with a cold cache, 24 CPU-s warm.
The cache lives beside pytest's own (``.pytest_cache/``, ignored by git); a user's
``JAX_COMPILATION_CACHE_DIR`` wins. Set here, before any test imports JAX (JAX reads the
variable when it is imported), without importing JAX for tests that do not use it.

JAX writes only programs that took over a second to compile by default; most of these tests'
programs compile in less, so each run compiled them again. With every program cached
(``JAX_PERSISTENT_CACHE_MIN_COMPILE_TIME_SECS=0``) the warm Navier-Stokes tests took 20.7
CPU-s instead of 25.1. XLA runs one thread, as Numba does under ``make test`` (one pytest
worker per core; more threads only contend): 18.1 CPU-s.
"""

from __future__ import annotations

import os
from pathlib import Path

os.environ.setdefault(
    "JAX_COMPILATION_CACHE_DIR",
    str(Path(__file__).resolve().parents[2] / ".pytest_cache" / "jax-compilation"),
)
os.environ.setdefault("JAX_PERSISTENT_CACHE_MIN_COMPILE_TIME_SECS", "0")
os.environ.setdefault("XLA_FLAGS", "--xla_cpu_multi_thread_eigen=false "
                                   "intra_op_parallelism_threads=1")

"""Suite-wide collection order: the longest test files first.

``make test`` runs the files on one pytest-xdist worker per core (``--dist loadfile``: a file
stays on one worker, so its module fixtures are computed once), handing them out in collection
order. Collected alphabetically, long files near the end (the figures, the study runner) left
one worker running them while the other had finished. Handing the longest files out first and
the many short ones last evens the workers' ends (longest-processing-time-first scheduling).

:data:`LONGEST_FIRST` lists the files measured above ~3 CPU-s in a warm ``make test``
(2026-12-15, per-test CPU seconds summed per file); the rest keep their alphabetical order. A
stale list only changes the order, never what runs.
"""

from __future__ import annotations

import pytest

#: Test files, longest first (CPU-s each in a warm run: 20, 17, 16, 12, 5, 5, 4, 4, 4, 3, 3),
#: after the two longest slow files (``make test-slow``: about 14 and 6 CPU minutes), so that
#: they start first there.
LONGEST_FIRST: tuple[str, ...] = (
    "tests/simulate/test_simulate_free_flight_converged_step.py",
    "tests/simulate/test_simulate_free_flight_converged_mesh.py",
    "tests/studies/test_studies_sweep.py",
    "tests/control/test_control_closed_loop.py",
    "tests/aero/test_aero_ibm.py",
    "tests/viz/test_viz_figures.py",
    "tests/aero/test_aero_ibm_run.py",
    "tests/simulate/test_simulate_checkpoint.py",
    "tests/simulate/test_simulate_cli.py",
    "tests/analysis/test_analysis_trim_files.py",
    "tests/simulate/test_simulate_users_work.py",
    "tests/dynamics/test_dynamics_sympy_lagrangian.py",
    "tests/simulate/test_simulate_conservation.py",
)


def pytest_collection_modifyitems(session: pytest.Session, config: pytest.Config,
                                  items: list[pytest.Item]) -> None:
    """Move the items of :data:`LONGEST_FIRST`'s files to the front, in that order (stable:
    the order within a file and of the other files is kept)."""
    rank = {name: i for i, name in enumerate(LONGEST_FIRST)}
    root = config.rootpath

    def key(item: pytest.Item) -> int:
        try:
            rel = item.path.relative_to(root).as_posix()
        except ValueError:
            return len(rank)
        return rank.get(rel, len(rank))

    items.sort(key=key)

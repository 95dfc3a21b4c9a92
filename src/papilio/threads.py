"""Thread settings for one run and for the worker processes of a sweep.

One run (``papilio run``): Numba's kernels use every core (Numba's default, one thread per
core); BLAS runs on one thread, and the solver pins it to one around its small dense solves
(:mod:`papilio.aero.vlm.solver`: OpenBLAS threads spinning against Numba's made a
256-unknown solve 5 ms instead of 0.7 ms).

Sweeps: ``W`` worker processes on ``C`` cores should each use ``max(1, C // W)`` Numba
threads and one BLAS/OpenMP thread, or the workers' threads oversubscribe the cores.
:func:`worker_environment` gives the environment for workers started fresh (Numba reads
``NUMBA_NUM_THREADS`` at import); :func:`limit_threads` applies the same limits inside a
process that has already imported Numba (e.g. a pool initializer).

Idle OpenMP threads sleep: Numba's parallel kernels run on the OpenMP pool of GNU libgomp (its
``omp`` threading layer, where no TBB is installed). With ``OMP_WAIT_POLICY`` unset, libgomp's
workers spin on their cores after each parallel region, waiting for the next. A vortex-lattice
step runs its kernels between stretches of Python (kinematics, coupling, loads) about as long
as the kernels at the case mesh, so the workers spin through most of the serial part, and on a
machine whose cores are shared with other processes a parallel kernel then waits for a
worker that the scheduler has set aside. Measured on the 2-core project machine at load 5-6
(``benchmarks/butterfly_flap.py --mesh 4x8``, two Numba threads, one process each): 10.2 s
per flap (6.3 s CPU) spinning, 3.2 s (2.1 s CPU) sleeping; one call of the lattice kernel on
64 targets took 30-2 700 us spinning, 17-37 us sleeping (docs/performance.md). So
``import papilio`` sets ``OMP_WAIT_POLICY=PASSIVE`` (:func:`sleep_idle_openmp_threads`) unless
the user has set it (``ACTIVE`` restores the spinning). libgomp reads the variable once, when
it is loaded, and Pinocchio loads it when papilio imports its dynamics: the setting works only
if papilio is imported before anything that loads libgomp (set the variable in the
environment otherwise). It stays set, so processes started from this one sleep too; it does
not change any result (the same threads compute the same numbers).
"""

from __future__ import annotations

import os

#: Environment variables of the BLAS/OpenMP thread pools.
_BLAS_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def sleep_idle_openmp_threads() -> bool:
    """Set ``OMP_WAIT_POLICY=PASSIVE`` unless it is set (see the module docstring).

    Returns
    -------
    bool
        True where this call set it, False where the user's setting was kept.
    """
    if "OMP_WAIT_POLICY" in os.environ:
        return False
    os.environ["OMP_WAIT_POLICY"] = "PASSIVE"
    return True


def threads_per_worker(n_workers: int, cores: int | None = None) -> int:
    """Numba threads for each of ``n_workers`` processes sharing the cores.

    Parameters
    ----------
    n_workers
        Number of worker processes (>= 1).
    cores
        Cores they share (default: all of this machine's).

    Returns
    -------
    int
        ``max(1, cores // n_workers)``.
    """
    if n_workers < 1:
        raise ValueError(f"n_workers = {n_workers!r}: must be >= 1")
    available = cores if cores is not None else (os.cpu_count() or 1)
    return max(1, int(available) // int(n_workers))


def worker_environment(n_workers: int, cores: int | None = None) -> dict[str, str]:
    """Environment variables for freshly started sweep workers (no oversubscription).

    Parameters
    ----------
    n_workers
        Number of worker processes (>= 1).
    cores
        Cores they share (default: all of this machine's).

    Returns
    -------
    dict of str to str
        ``NUMBA_NUM_THREADS`` (:func:`threads_per_worker`) and one thread for each BLAS/OpenMP
        pool.
    """
    env = {"NUMBA_NUM_THREADS": str(threads_per_worker(n_workers, cores))}
    env.update({name: "1" for name in _BLAS_VARIABLES})
    return env


def limit_threads(numba_threads: int) -> None:
    """In this process: at most ``numba_threads`` Numba threads and one BLAS thread.

    Parameters
    ----------
    numba_threads
        Numba threads wanted (clipped to 1 .. the pool size Numba started with).
    """
    import numba
    from threadpoolctl import threadpool_limits

    numba.set_num_threads(max(1, min(int(numba_threads), numba.config.NUMBA_NUM_THREADS)))
    threadpool_limits(limits=1, user_api="blas")

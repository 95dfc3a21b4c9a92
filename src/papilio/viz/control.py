"""Figures of controlled flights: Senda et al. 2012 Fig. 13 (with and without feedback).

:func:`plot_with_and_without_control` draws the thorax distance ``x``, height ``z`` (lab y,
Senda et al. 2012's z) and attitude ``theta_t`` of a controlled free flight (solid) and of the
open-loop flight from the same start (dashed), from two results datasets
(:mod:`papilio.simulate.results`), with the orbit's ``theta_t`` at the sampling instants.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from papilio.outputs import generalized
from papilio.viz.canvas import save_png


def plot_with_and_without_control(closed: Any, open_loop: Any, path: str | os.PathLike[str],
                                  theta_ref: float | Sequence[float] | None = None,
                                  sample_times: Sequence[float] = (),
                                  title: str = "") -> Path:
    """Senda et al. 2012 Fig. 13: x, z, theta_t with (solid) and without (dashed) control.

    Parameters
    ----------
    closed, open_loop
        Results datasets (``time``, ``q``) of the controlled and the open-loop flight.
    path
        Output PNG.
    theta_ref
        The orbit's ``theta_t`` at the sampling instants [rad] (drawn dotted): one value, or
        one per sampling phase (two samples per period: the period start's and the
        mid-period's).
    sample_times
        The sampling instants [s] (marked on the controlled ``theta_t``); the first is the
        start of the free flight, the time origin of the plot (default: the release,
        ``t = 0``).
    title
        Figure title.

    Returns
    -------
    pathlib.Path
        The PNG written.
    """
    fig = Figure(figsize=(7.0, 7.5), layout="constrained")
    FigureCanvasAgg(fig)
    axs = fig.subplots(3, 1, sharex=True)
    rows = [(0, "x [mm]", 1e3, "distance x (lab, downstream)"),
            (1, "z [mm]", 1e3, "height z"),
            (4, "theta_t [deg]", 180.0 / math.pi, "attitude theta_t")]
    # time from the start of the free flight: the first sampling instant (else the release)
    t0 = float(sample_times[0]) if len(sample_times) else 0.0
    for ds, style, label in ((closed, "-", "with control"), (open_loop, "--", "without control")):
        t = np.asarray(ds["time"].values, dtype=float)
        q = np.asarray(generalized(ds, "q").values, dtype=float)
        keep = t >= t0 - 1e-9 * max(1.0, abs(t0))
        t, q = t[keep] - t0, q[keep]
        for ax, (j, ylabel, scale, _) in zip(axs, rows, strict=True):
            ref = q[0, j] if j in (0, 1) else 0.0
            ax.plot(t, scale * (q[:, j] - ref), style, color="C0" if style == "-" else "C3",
                    lw=1.2, label=label)
            ax.set_ylabel(ylabel)
    refs = ([] if theta_ref is None else [float(theta_ref)]
            if isinstance(theta_ref, int | float) else [float(v) for v in theta_ref])
    names = (["orbit at the sampling instants"] if len(refs) == 1 else
             ["orbit at the period starts", "orbit at mid-period"][:len(refs)]
             + [f"orbit at sampling phase {j}" for j in range(2, len(refs))])
    for ref, name, ls in zip(refs, names, (":", "-.", "--"), strict=False):
        axs[2].axhline(math.degrees(ref), color="0.4", lw=0.8, ls=ls, label=name)
    if len(sample_times):
        t = np.asarray(closed["time"].values, dtype=float)
        th = np.asarray(generalized(closed, "q").values, dtype=float)[:, 4]
        ts = np.asarray(sample_times, dtype=float)
        axs[2].plot(ts - t0, np.degrees(np.interp(ts, t, th)), "o", ms=3, color="C0",
                    label="sampling instants")
    for ax, (_, _, _, name) in zip(axs, rows, strict=True):
        ax.grid(True, alpha=0.3)
        ax.set_title(name, fontsize=9, loc="left")
    axs[0].legend(fontsize=8)
    axs[2].legend(fontsize=8)
    axs[2].set_xlabel("t [s] (from the start of the free flight)")
    if title:
        fig.suptitle(title, fontsize=10)
    return save_png(fig, path, dpi=120)

"""
Free flight of B with a lighter abdomen and a larger lead-lag (Yokoyama et al. 2013, Figs. 15-17)
=================================================================================================

Yokoyama et al. 2013 (Sec. IV) release individual B into free flight and find its pitch
sensitive to two things: with the observed morphology and kinematics the thorax turns upward
(Fig. 15: ``theta_t`` at ``T`` much larger than at the release); with the abdominal mass cut
to 3/4 the pitch at ``T`` is below its initial value, but the butterfly finally turns upward
(Figs. 16-17); with twice the mean lead-lag angle ``eta_bar`` the pitch is about 0.1 rad at
``T`` and the butterfly eventually falls forward; with 7/4 ``eta_bar`` it behaves like the 3/4
abdominal mass.

This example runs the shipped study ``cases/yokoyama2013_sensitivities.toml`` (four free
flights of ``cases/yokoyama2013_free_flight.toml``: the panel method with a free wake on 6 x 12
panels per wing, two prescribed flaps, release at the start of a downstroke, one free flap) as
``papilio sweep`` does, and plots the thoracic coordinates of the free flap (Fig. 17's form).
The four flights took 58 s in the last full build (45 s of CPU time; a 2-core machine shared
with other work), so it runs in the full documentation build only (``make docs-full``); the
default build shows the figure of that build. docs/studies.md discusses the result: papilio
reproduces the direction of the baseline and the order of the four points, not the size (its
butterfly pitches past the vertical within the flap, after which the wings meet the air
trailing edge first, outside the panel method's assumptions).
"""

import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import papilio
from papilio.outputs import generalized
from papilio.simulate import open_results
from papilio.studies import load_study, run_study
from papilio.studies.store import point_folder

root = Path(papilio.__file__).resolve().parents[2]   # the checkout (cases/ is not installed)
study = load_study(root / "cases" / "yokoyama2013_sensitivities.toml")
flights = {}
with tempfile.TemporaryDirectory() as folder:
    out = Path(folder) / "sweep"
    sweep = run_study(study, out, workers=0, figures=False)
    for point, rec in zip(study.points, sweep.records, strict=True):
        r = rec["results"] if rec else {}
        print(f"{point.label:13s} {rec['status'] if rec else 'not run':6s} theta_t: release "
              f"{r.get('theta_t_release_rad', np.nan):.3f} rad, end of the free flap "
              f"{r.get('theta_t_flap1_rad', np.nan):.3f} rad ({r.get('pitch_outcome')}); "
              f"trailing edge first from t = {r.get('trailing_edge_first_from_s', np.nan):.3f} s")
        results_nc = point_folder(out, point) / "results.nc"
        if results_nc.exists():
            ds = open_results(results_nc).load()
            flights[point.label] = (ds.attrs, generalized(ds, "q"), ds.time.values,
                                    r.get("trailing_edge_first_from_s"))

# %%
# The thorax's height and pitch through the free flap, from the release (cf. Yokoyama et al.
# 2013 Figs. 15 and 17). A tick on the time axis marks where each flight's wings begin to meet
# the air trailing edge first (outside the panel method's validity); the cross is the paper's
# pitch at ``T`` with twice the mean lead-lag angle (about 0.1 rad).
fig, ax = plt.subplots(2, 1, figsize=(6.5, 6), sharex=True, constrained_layout=True)
for i, (label, (attrs, q, t, te_first)) in enumerate(flights.items()):
    T, release = attrs["period_s"], attrs["release_time_s"]
    free = t >= release - 1e-9
    phase = (t[free] - release) / T
    y, theta = (q.sel(coordinate=c).values[free] for c in ("y_t", "phi_t2"))
    ax[0].plot(phase, 1e3 * (y - y[0]), color=f"C{i}", label=label)
    ax[1].plot(phase, theta, color=f"C{i}", label=label)
    if te_first is not None and np.isfinite(te_first):
        ax[1].plot([(te_first - release) / T], [-0.25], "|", color=f"C{i}", ms=12)
ax[1].plot([1.0], [0.1], "kx", label=r"paper, 2 $\bar\eta$, at T")
ax[0].set(ylabel=r"$y_t - y_t$(release) [mm]",
          title="Free flight of B after release (cf. Yokoyama et al. 2013 Figs. 15-17)")
ax[1].set(xlabel="t / T from the release", ylabel=r"thorax pitch $\theta_t$ [rad]")
ax[0].legend(fontsize="small")
ax[1].legend(fontsize="small")
plt.show()

# %%
# .. only:: not gallery_full
#
#    .. image:: /_static/gallery/slow_yokoyama2013_sensitivities_001.png
#
#    Figure from the last run of this script (committed; ``make docs-full`` runs it and
#    replaces the file); this build did not run it.

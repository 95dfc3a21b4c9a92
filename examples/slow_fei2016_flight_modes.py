"""
Flight-mode map of a butterfly with body rotation (Fei & Yang 2016, Fig. 8)
===========================================================================

Fei & Yang 2016 prescribe the flapping and the body rotation of the leaf butterfly *Kallima
inachus*, ``beta(t) = beta_0 - dbeta sin 2 pi f t``, leave the translation free (Newton's law
for the centre of mass) and classify the flight by one periodic cycle's forward and upward
displacement: falling, forward (``dz/dx < 0.2``), oblique, vertical (``dz/dx > 5``). Their
Fig. 8 sweeps the initial body angle ``beta_0`` (70°, 80°, 90°) and the rotation amplitude
``dbeta`` (25°-40°): more rotation climbs more steeply, a more upright body flies more
vertically; only (70°, 25°) falls.

This example runs the shipped study ``cases/fei2016_flight_modes.toml`` (15 points, each ten
strokes from rest with the panel method, free wake kept one stroke: 209 s in the last full
documentation build, serially on a shared 2-core machine) through
the public studies API, as ``papilio sweep cases/fei2016_flight_modes.toml --out DIR`` does,
and draws the map with the paper's modes beside papilio's. It runs in the full documentation
build only (``make docs-full``); the default build shows the figure of the last full build.
"""

import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import papilio
from papilio.analysis.flight_modes import MODES, flight_mode
from papilio.studies import load_study, run_study

root = Path(papilio.__file__).resolve().parents[2]   # the checkout (cases/ is not installed)
study = load_study(root / "cases" / "fei2016_flight_modes.toml")
with tempfile.TemporaryDirectory() as folder:
    sweep = run_study(study, Path(folder) / "sweep", workers=0, figures=False)

# Fei & Yang 2016 Fig. 8 and Sec. III B, where the text gives the numbers: (dx, dz_up) [m] per
# cycle; (70, 25) descends, (70, 27), (80, 25) and (90, 25) fly forward.
paper = {(70.0, 30.0): (0.070, 0.017), (70.0, 35.0): (0.070, 0.033),
         (70.0, 40.0): (0.070, 0.046), (90.0, 30.0): (0.044, 0.046),
         (90.0, 35.0): (0.035, 0.068), (90.0, 40.0): (0.038, 0.079)}
paper_mode = {k: flight_mode(*v) for k, v in paper.items()}
paper_mode.update({(70.0, 25.0): "falling", (70.0, 27.0): "forward", (80.0, 25.0): "forward",
                   (90.0, 25.0): "forward"})

b0_axis, db_axis = study.axes
results = {}
for point, rec in zip(study.points, sweep.records, strict=True):
    key = (point.parameters[b0_axis.name], point.parameters[db_axis.name])
    if rec and rec.get("status") == "ok":
        r = rec["results"]
        results[key] = r
        print(f"beta_0 {key[0]:4.0f} deg, dbeta {key[1]:4.0f} deg: {r['flight_mode']:8s} "
              f"dx {1e3 * r['cycle_dx_m']:7.1f} mm, dz {1e3 * r['cycle_dz_up_m']:7.1f} mm, "
              f"mean speeds {r['mean_forward_speed_m_s']:+.2f} / "
              f"{r['mean_upward_speed_m_s']:+.2f} m/s (paper: {paper_mode.get(key, '?')})")
    else:
        print(f"beta_0 {key[0]:4.0f} deg, dbeta {key[1]:4.0f} deg: not ok "
              f"({(rec or {}).get('error', 'not run')})")

# %%
# The map (cf. Fei & Yang 2016 Fig. 8): each cell papilio's mode and cycle displacement, with
# the paper's mode where its text gives one.
colors = dict(zip(MODES, ("#7f7f7f", "#1f77b4", "#2ca02c", "#d62728"), strict=True))
fig, ax = plt.subplots(figsize=(7, 4.5), constrained_layout=True)
for i, b0 in enumerate(b0_axis.values):
    for j, db in enumerate(db_axis.values):
        r = results.get((b0, db))
        mode = r["flight_mode"] if r else ""
        ax.add_patch(plt.Rectangle((j - 0.48, i - 0.48), 0.96, 0.96,
                                   color=colors.get(mode, "#dddddd")))
        text = (f"{mode}\ndx {1e3 * r['cycle_dx_m']:.0f} mm\ndz {1e3 * r['cycle_dz_up_m']:.0f} mm"
                if r else "error")
        text += f"\npaper: {paper_mode.get((b0, db), '-')}"
        ax.text(j, i, text, ha="center", va="center", fontsize=7, color="white")
ax.set(xlim=(-0.5, len(db_axis.values) - 0.5), ylim=(-0.5, len(b0_axis.values) - 0.5),
       xticks=np.arange(len(db_axis.values)), yticks=np.arange(len(b0_axis.values)),
       xlabel=r"rotation amplitude $\Delta\beta$ [deg]",
       ylabel=r"initial body angle $\beta_0$ [deg]")
ax.set_xticklabels([f"{x:g}" for x in db_axis.values])
ax.set_yticklabels([f"{x:g}" for x in b0_axis.values])
ax.set_title("Flight modes of Kallima inachus (cf. Fei & Yang 2016 Fig. 8)", fontsize="medium")
plt.show()

# %%
# .. only:: not gallery_full
#
#    .. image:: /_static/gallery/slow_fei2016_flight_modes_001.png
#
#    Figure from the last run of this script (committed; ``make docs-full`` runs it and
#    replaces the file); this build did not run it.

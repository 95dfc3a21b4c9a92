"""
Level-flight power of the robotic flyer, endurance and range speeds (Li et al. 2025, Fig. 30)
=============================================================================================

Li et al. 2025 fly their 20.6 g butterfly flyer indoors, fit its power against the flight
speed (Fig. 30c) and read two speeds off the curve: the endurance speed, where the power is
least (a tangent parallel to the speed axis; 0.293 m/s), and the range speed, where the power
per speed is least (the tangent through the origin; 0.736 m/s); about 3 min of flight at the
first and 1 min at the second.

papilio computes such a curve from its model instead of flight tests: at each speed the
quasi-steady flyer of ``cases/flyer_li2025.toml`` is trimmed for level flight (mean lift =
weight, mean horizontal force = 0, solving the mean body pitch and the flapping frequency;
:func:`papilio.mechanism.performance.trim_level_flight`), its aerodynamic power turned into an
electrical one by an assumed motor, gearbox and avionics, and the battery's endurance follows.
This example runs the two shipped studies, ``cases/li2025_flight_performance.toml`` (papilio's
default quasi-steady model: lift and drag to the relative wind, strips along the span) and
``cases/li2025_flight_performance_wing_axes.toml`` (the paper's reading of its own model:
Dickinson's lift coefficient normal to the wing, one element per wing), ten speeds each, as
``papilio sweep`` does. Both took 55 s in the last full build (29 s of CPU time; a 2-core
machine shared with other work), so it runs in the full documentation build only (``make
docs-full``); the default build shows the figure of that build. docs/studies.md discusses the
numbers: neither reading gives the paper's U-shaped curve, which is a fit to flight tests.
"""

import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import papilio
from papilio.studies import load_study, run_study

root = Path(papilio.__file__).resolve().parents[2]   # the checkout (cases/ is not installed)
STUDIES = {"papilio default (wind axes)": "li2025_flight_performance.toml",
           "the paper's reading (wing axes)": "li2025_flight_performance_wing_axes.toml"}
curves = {}
with tempfile.TemporaryDirectory() as folder:
    for label, name in STUDIES.items():
        study = load_study(root / "cases" / name)
        sweep = run_study(study, Path(folder) / name, workers=0, figures=False)
        rows = [r["results"] for r in sweep.records
                if r and r.get("status") == "ok" and r["results"].get("converged")]
        curves[label] = {k: np.array([r[k] for r in rows]) for k in
                         ("speed", "mean_pitch_deg", "frequency_hz", "power_mechanical_W",
                          "power_electrical_W", "endurance_s")}
        c = curves[label]
        print(f"{label}: {len(rows)} of {len(sweep.records)} speeds trimmed")
        for v, th, f, pm, pe, e in zip(*c.values(), strict=True):
            print(f"  {v:.1f} m/s: mean pitch {th:6.1f} deg, {f:5.2f} Hz, P_mech {pm:6.3f} W, "
                  f"P_elec {pe:6.3f} W, endurance {e / 60:5.1f} min")

# %%
# Electrical power against speed with the endurance and range speeds read as Li et al. do
# (cf. Fig. 30c), and the trimmed frequency and pitch (Fig. 30a is the paper's level-flight
# curve). The paper's speeds are marked on the speed axis.
fig, ax = plt.subplots(1, 3, figsize=(12, 4), constrained_layout=True)
power_axes = (ax[0], ax[0].twinx())   # the two readings' powers differ a hundredfold
for (label, c), color, pax in zip(curves.items(), ("C0", "C1"), power_axes, strict=True):
    v, pe = c["speed"], c["power_electrical_W"]
    ie, ir = int(np.argmin(pe)), int(np.argmin(pe / v))
    pax.plot(v, pe, "o-", color=color, label=f"{label}:\nendurance {v[ie]:g} m/s, "
             f"range {v[ir]:g} m/s")
    pax.plot([0.0, v[ir]], [0.0, pe[ir]], "--", color=color, lw=0.8)  # through the origin
    pax.axhline(pe[ie], color=color, ls=":", lw=0.8)                  # parallel to the axis
    pax.set_ylim(bottom=0.0)
    pax.set_ylabel(f"electrical power [W], {label.split(' (')[0]}", color=color)
    ax[1].plot(v, c["frequency_hz"], "o-", color=color, label=label)
    ax[2].plot(v, c["mean_pitch_deg"], "o-", color=color, label=label)
for a in ax:
    for speed, style in ((0.293, "-"), (0.736, "-.")):
        a.axvline(speed, color="0.6", lw=0.8, ls=style)
    a.set(xlabel="flight speed [m/s]", xlim=(0.0, 1.05))
ax[0].set_title("power (cf. Li et al. 2025 Fig. 30c)")
ax[1].set(ylabel="flapping frequency [Hz]", title="trimmed frequency (prototype: 6 Hz)")
ax[1].axhline(6.0, color="0.6", lw=0.8, ls=":")
ax[2].set(ylabel="mean body pitch [deg]", title="trimmed pitch")
(h0, l0), (h1, l1) = (a.get_legend_handles_labels() for a in power_axes)
ax[0].legend(h0 + h1, l0 + l1, fontsize="x-small", loc="center left")
fig.suptitle("Level flight of Li et al. 2025's flyer; vertical lines: the paper's endurance "
             "(0.293 m/s) and range (0.736 m/s, dash-dotted) speeds", fontsize="medium")
plt.show()

# %%
# .. only:: not gallery_full
#
#    .. image:: /_static/gallery/slow_li2025_flight_performance_001.png
#
#    Figure from the last run of this script (committed; ``make docs-full`` runs it and
#    replaces the file); this build did not run it.

"""
Lift sensitivity of the robotic flyer to its kinematics (Li et al. 2025, Sec. 4.5, Fig. 22)
===========================================================================================

Li et al. 2025 rank the kinematic parameters of their flyer by the sensitivity factor of the
mean lift, ``S = (dL / L) / (dx / x)`` (their Eq. 33), varying one parameter at a time about
the design: the flapping frequency has the largest factor; the lift grows with the flapping
amplitude and saturates; it rises linearly with the pitch amplitude.

The shipped study ``cases/li2025_lift_sensitivity.toml`` does the same with papilio's
quasi-steady model of the flyer (``cases/flyer_li2025.toml``): frequency 2-10 Hz, flapping
amplitude 75-130 deg (the crank-rocker's swing scaled about mid-stroke), pitch amplitude
30-90 deg, nine values each, ``S`` by central differences along each axis. It is run here
through the studies API as ``papilio sweep cases/li2025_lift_sensitivity.toml --out DIR``
does: 27 quasi-steady flights, a few seconds.
"""

import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import papilio
from papilio.studies import load_study, run_study

root = Path(papilio.__file__).resolve().parents[2]   # the checkout (cases/ is not installed)
study = load_study(root / "cases" / "li2025_lift_sensitivity.toml")
with tempfile.TemporaryDirectory() as folder:
    ds = run_study(study, Path(folder) / "sweep", workers=0, figures=False).dataset

# an OFAT study's axis is NaN at the points that leave that parameter at the base value
LABELS = {"frequency_hz": "flapping frequency", "flap_scale": "flapping amplitude",
          "pitch_amplitude_deg": "pitch amplitude"}
along = {}
for axis in study.axes:
    x = np.asarray(ds[axis.name].values, dtype=float)
    on = np.isfinite(x)
    along[axis.name] = (x[on], ds["mean_lift_N"].values[on],
                        ds["lift_sensitivity_factor"].values[on])
    print(f"{LABELS[axis.name]:19s} S = " + " ".join(f"{s:+.2f}" for s in along[axis.name][2])
          + f"   mean lift {1e3 * along[axis.name][1][0]:.1f} - "
          f"{1e3 * along[axis.name][1][-1]:.1f} mN")

# %%
# ``S`` and the mean lift against each parameter divided by its middle value (cf. Li et al.
# 2025 Fig. 22); the flyer's weight is 0.202 N.
fig, ax = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
for name, (x, lift, s) in along.items():
    xn = x / x[len(x) // 2]
    ax[0].plot(xn, s, "o-", label=LABELS[name])
    ax[1].plot(xn, 1e3 * lift, "o-", label=LABELS[name])
ax[0].axhline(0.0, color="0.7", lw=0.5)
ax[0].set(xlabel="parameter / its middle value", ylabel="sensitivity factor S",
          title="lift sensitivity factor (Eq. 33)")
ax[1].set(xlabel="parameter / its middle value", ylabel="mean lift [mN]",
          title="mean lift, one factor at a time")
ax[0].legend(fontsize="small")
fig.suptitle("Li et al. 2025's flyer, quasi-steady (cf. Fig. 22)", fontsize="medium")
plt.show()

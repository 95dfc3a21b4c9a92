"""
Free flight after the release (Yokoyama et al. 2013, Fig. 15)
=============================================================

Individual B first flies two flaps on the prescribed thorax trajectory (the wake builds up);
at ``t = 0``, the start of a downstroke, the extra control force on the thorax is removed
(``tau_cont1 = 0``, Yokoyama et al. 2013 eq. 5) and the thorax moves freely under the
aerodynamic forces, gravity and the reactions of the still-prescribed joints. The case file is
``cases/yokoyama2013_free_flight.toml`` (panel method, free wake, three free flaps); this
example runs the first free flap, the one the paper's Fig. 15 shows.

The paper (Navier-Stokes with immersed boundaries) finds the thorax pitch at ``t = T`` much
larger than at the release (the butterfly turns nose-up, its abdomen's weight winning over the
head-down aerodynamic moment), the altitude kept and the butterfly swept downstream in the
tunnel frame (0.5 m/s backwards at ``t = T``). papilio's panel method (the case's ``normal``
leading edge, 6 x 12 panels) turns nose-up too, but by about 5 rad within the flap, and has
fallen about 26 mm at ``t = T``: its lift acts about 10 mm ahead of the animal's centre of
mass, unbalanced (:doc:`/aerodynamics`, "Free flight of individual B" and "The first free flap:
convergence and causes"). The same flap with the other flow models is the slow example
:doc:`slow_yokoyama2013_free_flight_models`.
"""

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import papilio
from papilio.io.case import load_case
from papilio.outputs import generalized
from papilio.simulate import run_case

root = Path(papilio.__file__).resolve().parents[2]
case = load_case(root / "cases" / "yokoyama2013_free_flight.toml").with_flaps(1)
result = run_case(case)
ds, s = result.dataset, result.summary
print(f"pitch at the release {np.degrees(s['thorax_pitch_start_rad']):.1f} deg, "
      f"after one free flap {np.degrees(s['thorax_pitch_end_rad']):.1f} deg; "
      f"displacement x {1e3 * s['thorax_dx_m']:.1f} mm (downstream +), "
      f"height {1e3 * s['thorax_dy_m']:.1f} mm")

# %%
# The thorax coordinates during the first free flap (lab frame: x downstream, y up).
free = ds.where(ds.time >= 0.0, drop=True)
T = ds.attrs["period_s"]
phase = free.time / T
q = generalized(free, "q")  # q_translation [m] and q_rotation [rad] joined
fig, ax = plt.subplots(3, 1, figsize=(6, 7), sharex=True, constrained_layout=True)
ax[0].plot(phase, 1e3 * (q.sel(coordinate="x_t") - q.sel(coordinate="x_t")[0]))
ax[0].set_ylabel(r"$x_t - x_t(0)$ [mm]")
ax[1].plot(phase, 1e3 * (q.sel(coordinate="y_t") - q.sel(coordinate="y_t")[0]))
ax[1].set_ylabel(r"$y_t - y_t(0)$ [mm] (up)")
ax[2].plot(phase, np.degrees(q.sel(coordinate="phi_t2")))
ax[2].set_ylabel(r"$\theta_t$ [deg] (nose up +)")
ax[2].set_xlabel("t / T (0: release)")
for a in ax:
    a.axvline(0.5, color="0.7", lw=0.5, ls=":")
fig.suptitle("First free flap of individual B (cf. Yokoyama et al. 2013 Fig. 15)")
plt.show()

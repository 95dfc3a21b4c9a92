"""
Periodic flapping flight and its Floquet multipliers, quasi-steady (Senda et al. 2012, Sec. 5)
==============================================================================================

Senda et al. 2012 define a periodic flapping flight as one whose body state after a period
equals the initial one (all but the streamwise position): ``x(T) = x(0)`` for
``x = (y_t, theta_t, xdot_t, ydot_t, thetadot_t)``. They search joint Fourier parameters and
initial conditions that make the flight periodic, then linearize the once-per-period map,
``dx_{k+1} = A dx_k``; the eigenvalues of ``A`` (the Floquet multipliers) say whether the
orbit is stable (all ``|lambda| <= 1``). Their butterfly is unstable: largest multiplier 8.6
with the free wake, 17.0 without it.

``cases/yokoyama2013_periodic.toml`` is papilio's orbit of individual B with the quasi-steady
aerodynamics (no wake memory; 800 steps per flap), the orbit that the shipped controller and
``make demo`` fly. ``papilio trim`` found it (docs/periodic.md gives the two commands, about
a minute and a half on two processes); here it is loaded, checked for periodicity and its
period map differentiated by central differences (:func:`papilio.analysis.floquet.monodromy`,
ten one-period flights, about 8 s; ``papilio stability`` adds a step study and the
nonlinear check). The vortex-lattice orbit and its multipliers are in
:ref:`sphx_glr_auto_examples_plot_lumped_vortex_orbit.py`; the orbit search itself is
:func:`papilio.analysis.trim.find_periodic_orbit`.
"""

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import papilio
from papilio.analysis.floquet import floquet_modes, monodromy
from papilio.analysis.orbit import PeriodicOrbit

root = Path(papilio.__file__).resolve().parents[2]   # the checkout (cases/ is not installed)
orbit = PeriodicOrbit.load(root / "cases" / "yokoyama2013_periodic.toml")
pmap = orbit.period_map()
x0, names = orbit.x0, pmap.state_names
print("trimmed parameters [deg]:", dict(zip(pmap.parameter_names,
                                           np.degrees(pmap.p0).round(2).tolist(), strict=True)))
print("periodicity error (x(T) - x(0)) / scales:",
      np.round((pmap(x0) - x0) / pmap.scales, 3).tolist(), "for", list(names))

A = monodromy(pmap, x0)
modes = floquet_modes(A, names, pmap.scales)
for lam, name in zip(modes.multipliers, modes.names, strict=True):
    print(f"lambda = {lam.real:+.3f} {lam.imag:+.3f}i  |lambda| = {abs(lam):.3f}  ({name})")

# %%
# The multipliers in the complex plane: stable inside the unit circle. Senda et al. 2012's
# largest multipliers (panel method with and without the free wake) lie far to the right;
# papilio's lumped-vortex orbit of B has 4.61.
fig, ax = plt.subplots(figsize=(5, 5), constrained_layout=True)
circle = np.exp(1j * np.linspace(0.0, 2 * np.pi, 200))
ax.plot(circle.real, circle.imag, color="0.6", lw=0.8)
ax.scatter(modes.multipliers.real, modes.multipliers.imag, zorder=3,
           label="papilio, quasi-steady (B)")
ax.text(0.02, 0.98, f"largest |λ|: papilio {modes.max_abs:.2f}\n"
        "Senda et al. 2012: 8.6 (free wake),\n17.0 (no wake)", transform=ax.transAxes,
        va="top", fontsize="small")
lim = max(1.5, 1.1 * modes.max_abs)
ax.set(xlim=(-lim, lim), ylim=(-lim, lim), aspect="equal", xlabel=r"Re $\lambda$",
       ylabel=r"Im $\lambda$", title="Floquet multipliers (cf. Senda et al. 2012 Sec. 5.2)")
ax.legend(fontsize="small", loc="lower left")
plt.show()

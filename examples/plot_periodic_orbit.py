"""
Periodic flapping flight and its Floquet multipliers (Senda et al. 2012, Sec. 5, Figs. 10-11)
=============================================================================================

Senda et al. 2012 define a periodic flapping flight as one whose body state after a period
equals the initial one (all but the streamwise position): ``x(T) = x(0)`` for
``x = (y_t, theta_t, xdot_t, ydot_t, thetadot_t)``. They search joint Fourier parameters and
initial conditions that make the flight periodic, then linearize the once-per-period map,
``dx_{k+1} = A dx_k``; the eigenvalues of ``A`` (the Floquet multipliers) say whether the
orbit is stable (all ``|lambda| <= 1``). Their butterfly is unstable: largest multiplier 8.6
with the free wake, 17.0 without it.

This example does the same with the cheap quasi-steady aerodynamics (no wake memory: the
multipliers are those of the memoryless model, not the panel method's) on a coarse step, so
that it runs in seconds: ``find_periodic_orbit`` adjusts the mean flapping and abdomen angles
(``beta.C0``, ``theta_a.C0``) and the start state, ``monodromy`` differentiates the period map
by central differences, ``floquet_modes`` names the modes. The vortex-lattice orbit
(lumped vortex, shipped as ``cases/yokoyama2013_periodic_no_wake.toml``, found by ``papilio
trim`` in minutes; docs/periodic.md) and its multipliers are in
:ref:`sphx_glr_auto_examples_plot_lumped_vortex_orbit.py`.

Within the iterations allowed here the search ends on an *almost* periodic flight (Senda et
al. 2012 report the same of theirs): the printed error ``(x(T) - x(0)) / scales`` is in units
of the search's tolerances (0.5 mm, 0.01 rad, 0.016 m/s, 0.5 rad/s); the multipliers are those
of the period map about that flight.
"""

import matplotlib.pyplot as plt
import numpy as np

from papilio.analysis.floquet import floquet_modes, monodromy
from papilio.analysis.trim import find_periodic_orbit
from papilio.io.case import case_from_mapping

case = case_from_mapping({
    "name": "quasi_steady_free_flight", "mode": "free_flight",
    "animal": {"preset": "parantica_sita_b"},
    "flow": {"speed_m_s": 1.6, "density_kg_m3": 1.184},
    "thorax": {"trajectory": "yokoyama2013_default", "pitch_deg": 20.0},
    "aerodynamics": {"model": "quasi_steady", "n_span": 4},
    "time": {"flaps": 1, "steps_per_flap": 40},
    "free_flight": {"prescribed_flaps": 1},
})
result = find_periodic_orbit(case, ("beta.C0", "theta_a.C0", "theta.C0"), max_iterations=15)
pmap = result.pmap
print("parameters [deg]:", dict(zip(pmap.parameter_names, np.degrees(result.p0).round(3).tolist(),
                                    strict=True)))
print("periodicity error (x(T) - x(0)) / scales:", np.round(result.residual, 2).tolist(),
      "for", list(pmap.state_names))

A = monodromy(pmap, result.x0, result.p0)
modes = floquet_modes(A, pmap.state_names, pmap.scales)
for lam, name in zip(modes.multipliers, modes.names, strict=True):
    print(f"lambda = {lam.real:+.3f} {lam.imag:+.3f}i  |lambda| = {abs(lam):.3f}  ({name})")

# %%
# The multipliers in the complex plane: stable inside the unit circle. Senda et al. 2012's
# largest multipliers (panel method with and without the free wake) lie far to the right.
fig, ax = plt.subplots(figsize=(5, 5), constrained_layout=True)
circle = np.exp(1j * np.linspace(0.0, 2 * np.pi, 200))
ax.plot(circle.real, circle.imag, color="0.6", lw=0.8)
ax.scatter(modes.multipliers.real, modes.multipliers.imag, zorder=3,
           label="papilio, quasi-steady")
ax.text(0.02, 0.98, f"largest |λ|: papilio {modes.max_abs:.2f}\n"
        "Senda et al. 2012: 8.6 (free wake),\n17.0 (no wake)", transform=ax.transAxes,
        va="top", fontsize="small")
lim = max(1.5, 1.1 * modes.max_abs)
ax.set(xlim=(-lim, lim), ylim=(-lim, lim), aspect="equal", xlabel=r"Re $\lambda$",
       ylabel=r"Im $\lambda$", title="Floquet multipliers (cf. Senda et al. 2012 Sec. 5.2)")
ax.legend(fontsize="small", loc="lower left")
plt.show()

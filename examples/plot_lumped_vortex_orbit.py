"""
The vortex-lattice periodic orbit of B and its Floquet multipliers (Senda et al. 2012, Figs. 10-11)
===================================================================================================

Senda et al. 2012 (Sec. 5) find an almost periodic flapping flight with their panel method,
with and without the free wake (Fig. 10), fly it again from slightly perturbed initial states
to show how fast it is left (Fig. 11), and measure that instability by the eigenvalues of the
once-per-period map linearized about the orbit, the Floquet multipliers: largest 8.6 with the
free wake, 17.0 without it (the lumped-vortex model).

``cases/yokoyama2013_periodic_no_wake.toml`` is papilio's orbit of individual B with the
lumped-vortex model (the vortex lattice, 4 x 8 panels per wing, with no free wake; 100 steps
per flap), found by ``papilio trim`` (docs/periodic.md, "Vortex-lattice orbits"; the trim
itself takes minutes). Here it is loaded with its saved start state, its period map
differentiated by central differences (ten one-period flights,
:func:`papilio.analysis.floquet.monodromy`; ``papilio stability`` does the same with a step
study and more), and the orbit flown four periods from its start and from a start perturbed
by 0.1 state scale along the leading mode. One period takes well under a second, the whole
example about ten seconds. The free-wake orbit, Senda et al.'s first number's counterpart,
is in the slow example "The free-wake periodic orbit of B and its Floquet multipliers".
"""

import warnings
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import papilio
from papilio.analysis.floquet import floquet_modes, leading_mode, monodromy
from papilio.analysis.orbit import PeriodicOrbit
from papilio.simulate.validity import TrailingEdgeFirstWarning

root = Path(papilio.__file__).resolve().parents[2]   # the checkout (cases/ is not installed)
orbit = PeriodicOrbit.load(root / "cases" / "yokoyama2013_periodic_no_wake.toml")
pmap = orbit.period_map()
x0, scales, names = orbit.x0, pmap.scales, pmap.state_names
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always", TrailingEdgeFirstWarning)
    print("periodicity error (x(T) - x(0)) / scales:",
          np.round((pmap(x0) - x0) / scales, 3).tolist(), "for", list(names))
# every flight of this orbit warns the same (the thorax pitches to 94 deg each period):
# printed once here, silenced for the flights below
for w in caught[:1]:
    print(f"note: {' '.join(str(w.message).split())}")
warnings.simplefilter("ignore", TrailingEdgeFirstWarning)

A = monodromy(pmap, x0)             # 2 x 5 one-period flights, step 0.1 state scale
modes = floquet_modes(A, names, scales)
for lam, name in zip(modes.multipliers, modes.names, strict=True):
    print(f"lambda = {lam.real:+.3f} {lam.imag:+.3f}i  |lambda| = {abs(lam):.3f}  ({name})")
k = leading_mode(modes, names, pmap.gauge_states)   # skips the height gauge (lambda = 1)

# %%
# The orbit and the perturbed orbit, four periods each (cf. Senda et al. 2012 Figs. 10(b)
# and 11(b)): the thorax path, its pitch, and the perturbation's leading modal coordinate
# ``chi_1`` (``dx = Xi chi``, ``Xi`` the eigenvectors), which should grow by ``|lambda_1|`` a
# period.
xi = modes.vectors[:, k].real
dx0 = 0.1 * xi / np.linalg.norm(xi / scales)
flights = {"orbit": pmap.fly(x0, periods=4, trajectory=True),
           "perturbed along the leading mode": pmap.fly(x0 + dx0, periods=4, trajectory=True)}
ref, per = flights.values()
n = min(len(ref.times), len(per.states))   # a flight that leaves the case's limits stops
T = orbit.period
t = (ref.times[:n] - ref.times[0]) / T
inv = np.linalg.inv(modes.vectors)
periods = np.arange(int(t[-1] + 1e-9) + 1)   # the map's eigenvectors hold at the period starts
at = [int(np.argmin(np.abs(t - p))) for p in periods]
chi = np.abs((inv @ (per.states[at] - ref.states[at]).T)[k])
for p in periods[1:]:
    print(f"after {p} period(s): chi_1 x {chi[p] / chi[0]:7.2f}   "
          f"(|lambda_1|^{p} = {abs(modes.multipliers[k]) ** p:7.2f})")

fig, ax = plt.subplots(3, 1, figsize=(6.5, 8), constrained_layout=True)
for (label, f), style in zip(flights.items(), ("-", "--"), strict=True):
    ax[0].plot(1e3 * (f.x_t - f.x_t[0]), 1e3 * (f.states[:, 0] - f.states[0, 0]), style,
               label=label)
    ax[1].plot((f.times - f.times[0]) / T, np.degrees(f.states[:, names.index("theta_t")]),
               style, label=label)
ax[2].semilogy(periods, abs(modes.multipliers[k]) ** periods, "-", color="0.5",
               label=rf"$|\lambda_1|^k$, $\lambda_1 = {modes.multipliers[k].real:.2f}$")
ax[2].semilogy(periods, chi / chi[0], "o", label=r"$|\chi_1(kT)| / |\chi_1(0)|$, flown")
ax[0].set(xlabel=r"$x_t - x_t(0)$ [mm] (downstream)", ylabel=r"$y_t - y_t(0)$ [mm]",
          title="B on its lumped-vortex orbit (cf. Senda et al. 2012 Figs. 10-11)")
ax[1].set(xlabel="t / T", ylabel=r"thorax pitch $\theta_t$ [deg]")
ax[2].set(xlabel="periods k", ylabel="growth of the perturbation")
ax[0].legend(fontsize="small")
ax[2].legend(fontsize="small")

# %%
# The multipliers in the complex plane beside the unit circle (stable inside it), with Senda
# et al. 2012's largest one for the same model; right: near the unit circle.
fig, axes = plt.subplots(1, 2, figsize=(9, 4.5), constrained_layout=True)
circle = np.exp(1j * np.linspace(0.0, 2 * np.pi, 200))
for ax, lim in zip(axes, (18.5, 1.3), strict=True):
    ax.plot(circle.real, circle.imag, color="0.6", lw=0.8, label="unit circle")
    ax.scatter(modes.multipliers.real, modes.multipliers.imag, zorder=3,
               label="papilio, lumped vortex (B)")
    ax.scatter([17.0], [0.0], marker="x", color="C3", zorder=3,
               label="Senda et al. 2012, no free wake")
    ax.set(xlim=(-lim, lim), ylim=(-lim, lim), aspect="equal", xlabel=r"Re $\lambda$",
           ylabel=r"Im $\lambda$")
axes[0].text(0.02, 0.98, f"largest |λ|: papilio {modes.max_abs:.2f}\nSenda et al. 2012: "
             "17.0 (no wake),\n8.6 (free wake; papilio: 5.06)",
             transform=axes[0].transAxes, va="top", fontsize="small")
axes[0].legend(fontsize="small", loc="lower left")
fig.suptitle("Floquet multipliers (cf. Senda et al. 2012 Sec. 5.2)", fontsize="medium")
plt.show()

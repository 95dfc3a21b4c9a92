"""
The free-wake periodic orbit of B and its Floquet multipliers (Senda et al. 2012, Sec. 5.2)
===========================================================================================

Senda et al. 2012 find the flapping flight of their butterfly unstable with and without the
free wake, and less unstable with it: largest multiplier of the once-per-period map 8.6 with
the free wake, 17.0 without (the lumped-vortex model).

papilio has both orbits of individual B (the vortex lattice, 4 x 8 panels per wing, 100 steps
per flap): ``cases/yokoyama2013_periodic_no_wake.toml`` (no free wake) and
``cases/yokoyama2013_periodic_free_wake.toml`` (free wake; found by a chain of
``papilio trim`` searches with the wake warmed up by the candidate's own flights,
docs/periodic.md). Here both are loaded with their saved start states and their monodromy
matrices computed by central differences (ten one-period flights each; the free wake's map is
rough at small steps, so it is differentiated with a step of 0.3 state scale, where
``papilio stability``'s nonlinear check agrees to 0.5%, docs/periodic.md); then the
free-wake orbit is flown three periods from its start and from a start perturbed along its
leading mode. 42 s on a quiet 2-core machine (one free-wake period takes about 3 s), so it
runs in the full documentation build only (``make docs-full``). What it shows: the free-wake
orbit's largest multiplier is -5.06 against the lumped-vortex orbit's -4.61, the same pitch
divergence; the free wake does not lower it as it lowers Senda et al.'s (17.0 to 8.6). The
perturbation grows by the multiplier for two periods (4.8, 25.8 against 5.06, 25.6) and then
more slowly (63 against 130), where it is no longer small.
"""

import warnings
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import papilio
from papilio.analysis.floquet import floquet_modes, leading_mode, monodromy
from papilio.analysis.orbit import PeriodicOrbit
from papilio.simulate.validity import TrailingEdgeFirstWarning

# both orbits pitch the thorax far enough that a wing meets the air trailing edge first from
# about 0.47 T (docs/periodic.md): the same warning for every flight, silenced here
warnings.simplefilter("ignore", TrailingEdgeFirstWarning)
root = Path(papilio.__file__).resolve().parents[2]   # the checkout (cases/ is not installed)
results = {}
for label, name, step in (("no free wake", "yokoyama2013_periodic_no_wake", 0.1),
                          ("free wake", "yokoyama2013_periodic_free_wake", 0.3)):
    orbit = PeriodicOrbit.load(root / "cases" / f"{name}.toml")
    pmap = orbit.period_map()
    modes = floquet_modes(monodromy(pmap, orbit.x0, step=step), pmap.state_names, pmap.scales)
    results[label] = (orbit, pmap, modes)
    print(f"{label}: periodicity error / scales",
          np.round((pmap(orbit.x0) - orbit.x0) / pmap.scales, 3).tolist())
    for lam, mode in zip(modes.multipliers, modes.names, strict=True):
        print(f"  lambda = {lam.real:+.3f} {lam.imag:+.3f}i  |lambda| = {abs(lam):.3f}  ({mode})")

# %%
# The free-wake orbit and the perturbed orbit, three periods each: the thorax path, its
# pitch, and the perturbation's leading modal coordinate, which should grow by ``|lambda_1|``
# a period while it is small.
orbit, pmap, modes = results["free wake"]
names, scales = pmap.state_names, pmap.scales
k = leading_mode(modes, names, pmap.gauge_states)
xi = modes.vectors[:, k].real
dx0 = 0.1 * xi / np.linalg.norm(xi / scales)
flights = {"orbit": pmap.fly(orbit.x0, periods=3, trajectory=True),
           "perturbed along the leading mode": pmap.fly(orbit.x0 + dx0, periods=3,
                                                        trajectory=True)}
ref, per = flights.values()
T = orbit.period
t = (ref.times - ref.times[0]) / T
n = min(len(ref.times), len(per.states))   # a flight that leaves the case's limits stops
periods = np.arange(int(t[n - 1] + 1e-9) + 1)
at = [int(np.argmin(np.abs(t - p))) for p in periods]
inv = np.linalg.inv(modes.vectors)
chi = np.abs((inv @ (per.states[at] - ref.states[at]).T)[k])
for p in periods[1:]:
    print(f"after {p} period(s): chi_1 x {chi[p] / chi[0]:6.2f}   "
          f"(|lambda_1|^{p} = {abs(modes.multipliers[k]) ** p:6.2f})")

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
          title="B on its free-wake orbit (cf. Senda et al. 2012 Figs. 10-11)")
ax[1].set(xlabel="t / T", ylabel=r"thorax pitch $\theta_t$ [deg]")
ax[2].set(xlabel="periods k", ylabel="growth of the perturbation")
ax[0].legend(fontsize="small")
ax[2].legend(fontsize="small")

# %%
# Both orbits' multipliers beside the unit circle, with Senda et al. 2012's largest ones.
fig, axes = plt.subplots(1, 2, figsize=(9, 4.5), constrained_layout=True)
circle = np.exp(1j * np.linspace(0.0, 2 * np.pi, 200))
for ax, lim in zip(axes, (18.5, 1.3), strict=True):
    ax.plot(circle.real, circle.imag, color="0.6", lw=0.8, label="unit circle")
    for (label, (_, _, m)), marker in zip(results.items(), ("o", "s"), strict=True):
        ax.scatter(m.multipliers.real, m.multipliers.imag, marker=marker, zorder=3,
                   label=f"papilio, {label}")
    ax.scatter([17.0, 8.6], [0.0, 0.0], marker="x", color="C3", zorder=3,
               label="Senda et al. 2012 (17.0 no wake, 8.6 free wake)")
    ax.set(xlim=(-lim, lim), ylim=(-lim, lim), aspect="equal", xlabel=r"Re $\lambda$",
           ylabel=r"Im $\lambda$")
axes[0].text(0.02, 0.98, "largest |λ|, papilio: "
             + ", ".join(f"{label} {m.max_abs:.2f}" for label, (_, _, m) in results.items()),
             transform=axes[0].transAxes, va="top", fontsize="small")
axes[0].legend(fontsize="small", loc="lower left")
fig.suptitle("Floquet multipliers with and without the free wake (cf. Senda et al. 2012)",
             fontsize="medium")
plt.show()

# %%
# .. only:: not gallery_full
#
#    .. image:: /_static/gallery/slow_senda2012_free_wake_orbit_001.png
#
#    .. image:: /_static/gallery/slow_senda2012_free_wake_orbit_002.png
#
#    Figures from the last run of this script (committed; ``make docs-full`` runs it and
#    replaces the files); this build did not run it.

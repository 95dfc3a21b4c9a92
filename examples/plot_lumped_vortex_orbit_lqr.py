"""
Designing the sampled-data LQR on the vortex-lattice orbit (Senda et al. 2012, Sec. 6, Fig. 13)
===============================================================================================

Senda et al. 2012 stabilize the unstable periodic flight with a sampled-data optimal
regulator: once per flapping period ``T`` the body state
``x = (y_t, theta_t, xdot_t, ydot_t, thetadot_t)`` is compared with the orbit's, and the
Fourier parameters of the joint trajectories are changed by ``delta u = -K delta x`` for the
next period; ``K`` is the discrete LQR of the once-per-period map linearized about the
orbit, ``delta x_{k+1} = A delta x_k + B delta u_k``. Their Fig. 13 flies the butterfly with
and without that control.

This example designs that controller from scratch, as ``papilio control`` does, for the
lumped-vortex orbit of individual B
(:ref:`sphx_glr_auto_examples_plot_lumped_vortex_orbit.py`;
``cases/yokoyama2013_periodic_no_wake.toml``: vortex lattice without a free wake, 4 x 8
panels per wing): :func:`papilio.control.design.design_from_orbit` flies 26 one-period flights
(``A`` by central differences in the five states, ``B`` in the eight inputs, the means and
first harmonics of the four joint angles), Bryson's weights, python-control's ``dlqr``. Then
both flights start from the orbit with the pitch raised by 0.05 rad and fly eight flaps. About
ten seconds of flights in all (one period takes a third of a second). The quasi-steady
orbit's shipped controller is flown in :ref:`sphx_glr_auto_examples_plot_controlled_flight.py`;
docs/control.md has both designs' experiments (gust, abdominal mass) and their limits.
"""

import tempfile
import warnings
from dataclasses import replace
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import papilio
from papilio.control.design import design_from_orbit, write_controlled
from papilio.errors import DivergenceError
from papilio.io.case import load_case
from papilio.outputs import generalized
from papilio.simulate import Simulation
from papilio.simulate.config import ControlConfig, PerturbationConfig
from papilio.simulate.validity import TrailingEdgeFirstWarning

# every flight of this orbit warns that from about 0.47 T a wing moves trailing edge first
# (the thorax pitches to 94 deg each period; outside the panel method's validity, see
# papilio.simulate.validity and the orbit example): silenced for the 28 flights here
warnings.simplefilter("ignore", TrailingEdgeFirstWarning)
root = Path(papilio.__file__).resolve().parents[2]   # the checkout (cases/ is not installed)
design = design_from_orbit(root / "cases" / "yokoyama2013_periodic_no_wake.toml",
                           inputs="all", workers=1)
summary = design.summary()
print(f"{summary['flights']} design flights; inputs {', '.join(summary['input_names'])}")
print(f"open loop: max |lambda| = {summary['open_loop_max_abs']:.3f}; "
      f"closed loop: max |lambda| = {summary['max_abs']:.3f}")

with tempfile.TemporaryDirectory() as folder:   # the controlled case and its gains file
    files = write_controlled(design, folder, inputs="all")
    controlled = load_case(files["case"]).with_flaps(8)
    controlled = replace(controlled, perturbation=PerturbationConfig(theta_t=0.05))
    flights = {"with control": controlled,
               "without control": replace(controlled, control=ControlConfig())}
    results = {}
    for label, case in flights.items():
        sim = Simulation(case)
        try:
            ds = sim.run().dataset
        except DivergenceError as err:  # the open loop tumbles out of the case's limits
            print(f"{label}: stopped, {' '.join(str(err).split())}")
            ds = sim.result().dataset
        results[label] = ds
        if sim.controller is not None:
            du = np.array([u for _, _, u in sim.controller.log])
            print(f"{label}: {len(du)} samples, largest |delta u| "
                  f"{np.abs(du).max():.3f} rad")

T = controlled.period
theta_ref = float(design.gains.x_ref[design.gains.state_names.index("theta_t")])
for label, ds in results.items():
    theta = generalized(ds, "q").sel(coordinate="phi_t2").values
    t = ds.time.values
    at_flaps = [theta[np.argmin(np.abs(t - k * T))] - theta_ref
                for k in range(int(t[-1] / T + 1e-9) + 1)]
    print(f"{label:16s} theta_t - orbit at the flap starts [rad]: "
          + " ".join(f"{x:+.3f}" for x in at_flaps))

# %%
# The thorax pitch of both flights and the closed loop's multipliers beside the open loop's
# (cf. Senda et al. 2012 Fig. 13 and Sec. 6). The controlled flight is held but settles about
# 0.02 rad off the orbit's pitch: docs/control.md ("On a vortex-lattice orbit") measures that
# offset and gives our reading of it.
fig, ax = plt.subplots(1, 2, figsize=(10, 4), width_ratios=(1.6, 1), constrained_layout=True)
for (label, ds), style in zip(results.items(), ("-", "--"), strict=True):
    theta = generalized(ds, "q").sel(coordinate="phi_t2").values
    ax[0].plot(ds.time.values / T, np.degrees(theta), style, label=label)
ax[0].axhline(np.degrees(theta_ref), color="0.5", lw=0.8, ls=":",
              label="orbit at the sampling instants")
ax[0].set(xlabel="t / T (sampling at every integer)", ylabel=r"thorax pitch $\theta_t$ [deg]",
          ylim=(-200, 250), title="B from the orbit with theta_t + 0.05 rad")
ax[0].legend(fontsize="small", loc="lower left")
circle = np.exp(1j * np.linspace(0.0, 2 * np.pi, 200))
ax[1].plot(circle.real, circle.imag, color="0.6", lw=0.8)
for z, marker, label in ((design.open_loop_multipliers, "o", "open loop"),
                         (design.design.multipliers, "x", "closed loop")):
    ax[1].scatter(np.real(z), np.imag(z), marker=marker, zorder=3, label=label)
ax[1].set(xlim=(-5, 1.5), ylim=(-3.25, 3.25), aspect="equal", xlabel=r"Re $\lambda$",
          ylabel=r"Im $\lambda$", title="multipliers per period")
ax[1].legend(fontsize="small")
fig.suptitle("Sampled-data LQR on the lumped-vortex orbit (cf. Senda et al. 2012 Fig. 13)",
             fontsize="medium")
plt.show()

"""
A butterfly held on its periodic orbit by feedback (Senda et al. 2012, Sec. 6, Fig. 13)
=======================================================================================

Senda et al. 2012 close their study with a sampled-data regulator: the periodic flapping
flight is sampled at fixed instants of the flapping period, the body state ``x_k`` (height,
pitch and the three rates) is compared with the periodic orbit's, and the Fourier parameters
of the joint trajectories until the next instant are changed by ``du_k = -K_k (x_k -
x_ref,k)``, ``K_k`` the discrete LQR of the sampled map linearized about the orbit.

The shipped case ``cases/yokoyama2013_controlled.toml`` is that controller (all eight joint
inputs: the mean and first harmonic of the abdomen, flapping, lead-lag and feathering angles;
sampled at each period start and at mid-period) for the free-wake periodic orbit of
Parantica sita B, ``cases/yokoyama2013_periodic_free_wake.toml`` (vortex lattice, 4 x 8 panels
per wing, the free wake kept two periods, flown from the orbit's saved state with its own
wake), designed by::

    papilio control cases/yokoyama2013_periodic_free_wake.toml --out cases --inputs all \\
        --name yokoyama2013_controlled --samples-per-period 2 --state-step 1 \\
        --parameter-step 0.02

(the free wake's once-per-period map is rough at small scales, so its Jacobians are taken by
differences of the size the controller acts at; ``docs/control.md``).

Here both flights start from the orbit with the thorax pitched up by 0.05 rad: with the
controller, and with the joints left on the orbit's motion (open loop). The orbit is unstable
(largest multiplier about -3.4 to -5, a pitch divergence alternating in sign each period), so
the open loop leaves it within a few flaps and somersaults; the controlled butterfly stays
within about 0.015 rad of the orbit's pitch at the period starts. ``make demo`` flies the same
pair for ten flaps and writes the figure of Senda et al. 2012 Fig. 13 and an animation.
"""

from dataclasses import replace

import matplotlib.pyplot as plt
import numpy as np

from papilio.errors import DivergenceError
from papilio.io.case import load_case
from papilio.io.catalog import cases_dir
from papilio.simulate import Simulation
from papilio.simulate.config import ControlConfig, PerturbationConfig

FLAPS = 8
case = load_case(cases_dir() / "yokoyama2013_controlled.toml")
start = replace(case, perturbation=PerturbationConfig(theta_t=0.05),
                free_flight=replace(case.free_flight, max_displacement=5.0)).with_flaps(FLAPS)


def fly(c):
    """Fly ``c``; the pitch at every step and at each flap start, and why it stopped."""
    sim = Simulation(c)
    samples = []
    sim.add_sampler(lambda s: samples.append((s.loop.t, s.loop.q[4])))
    try:
        sim.run()
        stop = "flew all flaps"
    except DivergenceError as err:
        stop = str(err).split(":")[1].strip()
    t = np.array([r.t for r in sim.loop.records])
    theta = np.array([r.q[4] for r in sim.loop.records])
    return t, theta, np.array(samples), stop, sim


t_c, th_c, samples_c, stop_c, sim_c = fly(start)
t_o, th_o, samples_o, stop_o, _ = fly(replace(start, control=ControlConfig()))
theta_ref = float(sim_c.controller.gains.x_ref[1])  # the orbit's pitch at the period starts
print("with control   :", stop_c, "; theta_t - orbit at the flap starts [rad]:",
      np.round(samples_c[:, 1] - theta_ref, 4).tolist())
print("without control:", stop_o, "; theta_t - orbit at the flap starts [rad]:",
      np.round(samples_o[:, 1] - theta_ref, 3).tolist())
print("largest input change [rad]:", round(sim_c.controller.summary()["max_abs_delta_u_rad"], 4))

# %%
# The thorax pitch through the flight. Within each period the thorax pitches from about 0 to
# 90 deg and back (the orbit's own motion); the dots are the sampling instants, where the
# controller compares the state with the orbit's (dotted line) and sets the next period's
# joint motion.
fig, ax = plt.subplots(figsize=(7, 3.5), constrained_layout=True)
ax.plot(t_o, np.degrees(th_o), "--", color="tab:red", lw=1.0, label="without control")
ax.plot(t_c, np.degrees(th_c), color="tab:blue", lw=1.2, label="with control")
ax.plot(samples_c[:, 0], np.degrees(samples_c[:, 1]), "o", color="tab:blue", ms=4,
        label="sampling instants")
ax.axhline(np.degrees(theta_ref), color="0.4", ls=":", lw=0.8, label="orbit at the samples")
ax.set_xlabel("t [s]")
ax.set_ylabel("theta_t [deg]")
ax.legend(loc="lower left", fontsize=8, ncols=2)  # the open loop falls away below
plt.show()

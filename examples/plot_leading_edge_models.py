"""
Leading-edge models compared on the prescribed flight (Yokoyama et al. 2013, Fig. 7)
====================================================================================

The vortex lattice has no viscosity, so what the flow does at the wing's sharp leading edge
is a modelling choice (``[aerodynamics] leading_edge``, :mod:`papilio.aero.vlm.leading_edge`;
docs/aerodynamics.md gives the evidence and the theory page the equations):

- ``attached``: the potential-flow loads in full, the leading-edge suction included;
- ``normal`` (the case default): the pressure jump across the panels only, no suction
  (Senda et al. 2012, Smith et al. 1996);
- ``separated``: the suction turned into a normal force (Polhamus's analogy);
- ``lesp``: the suction kept up to a critical leading-edge suction parameter (Ramesh et al.
  2014), the rest lost;
- ``shedding``: where the LESP would exceed that limit, a vortex sheet leaves the leading
  edge (the discrete-vortex model of Ramesh et al. 2014, strip by strip).

Individual B flies the prescribed flight of ``cases/yokoyama2013_prescribed.toml`` (1.6 m/s,
4 x 8 panels per wing, free wake, 100 steps per flap) with each model: two flaps each, the
second one plotted; about 2 s of computing per model, 10 s for ``shedding``. The printed means
of the first four models are those of docs/aerodynamics.md's table ("Evidence for the
leading-edge model", three flaps) to the digits shown; ``shedding`` is rough on this mesh and
its mean lift changes from flap to flap and with the mesh (docs/aerodynamics.md, "Leading-edge
vortex shedding": 1.16 mg over the third flap, 0.85 mg on 6 x 12 panels), so its curve here
is a sketch of the model, not a converged result.

Yokoyama et al. 2013's Fig. 7 (Navier-Stokes): lift positive in the downstroke, negative in
the upstroke, with a mean "close to the gravity"; drag in the downstroke, thrust in the
upstroke, a positive mean; a head-down mean pitching moment about the thorax's centre of mass,
smaller than the abdomen's gravity torque (about 3e-5 N m).
"""

from dataclasses import replace
from pathlib import Path

import matplotlib.pyplot as plt

import papilio
from papilio.io.case import load_case
from papilio.simulate import run_case

root = Path(papilio.__file__).resolve().parents[2]   # the checkout (cases/ is not installed)
base = load_case(root / "cases" / "yokoyama2013_prescribed.toml").with_flaps(2)
MODELS = ("attached", "normal", "separated", "lesp", "shedding")

flights = {}
for model in MODELS:
    case = replace(base, aerodynamics=replace(base.aerodynamics, leading_edge=model))
    result = run_case(case)
    ds, s = result.dataset, result.summary
    T = ds.attrs["period_s"]
    flights[model] = ds.where(ds.time >= ds.time[-1] - T + 1e-9, drop=True)  # second flap
    print(f"{model:9s} mean lift / weight {s['mean_lift_N'] / s['weight_N']:5.2f}, "
          f"mean drag {1e3 * s['mean_drag_N']:+6.2f} mN, "
          f"mean pitching moment {s['mean_pitching_moment_Nm']:+.2e} N m")

# %%
# Lift and pitching moment over the second flap (cf. Yokoyama et al. 2013 Fig. 7, which has
# the drag too; the printed means above give it): the four attached-sheet models above,
# ``shedding`` against ``normal`` below, on its own scale (its step-to-step jumps would hide
# the others).
fig, ax = plt.subplots(3, 1, figsize=(6.5, 8.5), sharex=True, constrained_layout=True)
for i, (model, last) in enumerate(flights.items()):
    phase = (last.time - last.time[0]) / T
    style = {"lw": 2.0 if model == "normal" else 1.0, "color": f"C{i}"}
    if model != "shedding":
        ax[0].plot(phase, 1e3 * last.lift, label=model, **style)
        ax[1].plot(phase, 1e6 * last.pitching_moment, label=model, **style)
    if model in ("normal", "shedding"):
        ax[2].plot(phase, 1e3 * last.lift, label=f"{model}: lift [mN]", **style)
        ax[2].plot(phase, 1e5 * last.pitching_moment, ls="--",
                   label=f"{model}: moment [10 µN m]", **style)
weight = 1e3 * s["weight_N"]
ax[0].axhline(weight, color="0.4", ls=":", lw=0.8)
ax[0].text(0.99, weight, "weight", ha="right", va="bottom", fontsize="small", color="0.4")
ax[1].axhline(-30.0, color="0.4", ls=":", lw=0.8)
ax[1].text(0.99, -30.0, "minus the abdomen's gravity torque (paper)", ha="right", va="top",
           fontsize="small", color="0.4")
for a in ax:
    a.axhline(0.0, color="0.7", lw=0.5)
    a.axvline(0.5, color="0.85", lw=0.5)  # downstroke | upstroke
ax[0].set_ylabel("lift [mN]")
ax[1].set_ylabel("pitching moment [µN m]\n(nose up +)")
ax[2].set(xlabel="t / T (downstroke, then upstroke)", ylabel="shedding vs normal")
for a in ax:
    a.legend(fontsize="small", ncol=2)
fig.suptitle("Prescribed flight of B, leading-edge models (cf. Yokoyama et al. 2013 Fig. 7)",
             fontsize="medium")
plt.show()

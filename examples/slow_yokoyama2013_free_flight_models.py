"""
The first free flap by flow model (Yokoyama et al. 2013, Fig. 15)
==================================================================

Yokoyama et al. 2013 release individual B from its prescribed flight at the start of a
downstroke; in their Navier-Stokes flow the thorax pitch "decreases little" through the
downstroke, is "much larger than the initial pitching angle" at ``t = T``, and the butterfly
"maintains its altitude after one flapping period" (Sec. IV, Fig. 15). This example flies the
same first free flap (``cases/yokoyama2013_free_flight.toml``: two prescribed flaps on the
stand-in thorax trajectory, then free) with three of papilio's flow models:

- the panel method with the ``normal`` leading edge (the case's model) on 12 x 24 panels per
  wing at 200 steps per flap, the resolution on which the flap is converged to 0.05 rad and
  2 mm (docs/aerodynamics.md, "The first free flap: convergence and causes");
- the panel method with shed leading-edge vortex sheets (``shedding``) on 9 x 18 panels,
  from which its height is converged (its pitch at ``T`` still moves 0.13 rad to 13 x 27);
- the immersed-boundary Navier-Stokes model, the paper's own method, on the coarse CPU grid of
  ``cases/yokoyama2013_free_flight_navier_stokes.toml`` (6 cells per mean chord, the paper
  about 220; docs/navier_stokes.md, "Free flight of individual B", has 9, 12 and 15).

None of them gives the paper's flap: ``normal`` tumbles (about 4.8 rad, falling about
27 mm), ``shedding`` pitches up moderately, as the paper's, but climbs about 20 mm, and the
coarse Navier-Stokes flow makes too little lift (0.55 of the weight before the release) and
falls. The runs take about 4 minutes on a quiet core (the 12 x 24 flight 1.8, the others
about 1 each), so the example runs in the full documentation build only.
"""

import contextlib
import io
import tomllib
import warnings
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import papilio
from papilio.io.case import case_from_mapping, load_case
from papilio.outputs import generalized
from papilio.simulate import run_case
from papilio.studies.spec import set_key

root = Path(papilio.__file__).resolve().parents[2]
panel_file = root / "cases" / "yokoyama2013_free_flight.toml"
ns_file = root / "cases" / "yokoyama2013_free_flight_navier_stokes.toml"


def panel_case(**keys: object):
    """The shipped panel-method free flight (one free flap) with dotted keys set."""
    data = tomllib.loads(panel_file.read_text())
    for key, value in {"time.flaps": 1, "output.vtk_every_steps": 0,
                       "free_flight.max_attitude_deg": 3600.0, **keys}.items():
        set_key(data, key, value)
    return case_from_mapping(data)


runs = {
    "panel, normal (12 x 24, 200 steps)": panel_case(
        **{"aerodynamics.n_chord": 12, "aerodynamics.n_span": 24, "time.steps_per_flap": 200}),
    "panel, shedding (9 x 18, 100 steps)": panel_case(
        **{"aerodynamics.leading_edge": "shedding", "aerodynamics.n_chord": 9,
           "aerodynamics.n_span": 18}),
    "Navier-Stokes (6 cells per chord)": load_case(ns_file),
}
flights = {}
for label, case in runs.items():
    # the trailing-edge-first validity report and the flow solver's progress lines are not
    # wanted here
    with warnings.catch_warnings(), contextlib.redirect_stderr(io.StringIO()):
        warnings.simplefilter("ignore")
        result = run_case(case)
    ds = result.dataset
    q = generalized(ds, "q")
    t = ds.time.values / case.period
    i0 = int(np.argmin(np.abs(t)))
    free = t >= -1e-9
    lift = ds.lift.values / result.summary["weight_N"]
    lead = (t >= -1 - 1e-9) & (t < 0)
    flights[label] = (t, q.sel(coordinate="phi_t2").values, 1e3 * (q.sel(coordinate="y_t").values
                      - q.sel(coordinate="y_t").values[i0]))
    th, dy = flights[label][1], flights[label][2]
    print(f"{label:38s} theta_t(T) {th[-1]:5.2f} rad (release {th[i0]:.2f}), "
          f"y_t(T) - y_t(0) {dy[-1]:+6.1f} mm, mean lift / mg: lead-in "
          f"{np.trapezoid(lift[lead], t[lead]):.2f}, free flap "
          f"{np.trapezoid(lift[free], t[free]):.2f}, {result.summary['wall_s']:.0f} s")

# %%
# The thorax pitch and height through the last prescribed flap and the first free flap
# (release at ``t = 0``; dotted: the end of the downstroke, 0.55 T). The grey band is what the
# issue asked of a flap that "maintains its altitude": within 10 mm of the release height.
fig, ax = plt.subplots(2, 1, figsize=(6.4, 6.4), sharex=True, constrained_layout=True)
for label, (t, th, dy) in flights.items():
    keep = t >= -1 - 1e-9
    ax[0].plot(t[keep], th[keep], label=label)
    ax[1].plot(t[keep], dy[keep], label=label)
ax[1].axhspan(-10, 10, color="0.9", zorder=0)
ax[0].set(ylabel=r"$\theta_t$ [rad] (nose up +)",
          title="Individual B released at t = 0 (cf. Yokoyama et al. 2013 Fig. 15)")
ax[1].set(ylabel=r"$y_t - y_t(0)$ [mm] (up +)", xlabel="t / T")
for a in ax:
    a.axvline(0.0, color="0.5", lw=0.8)
    a.axvline(0.55, color="0.7", lw=0.5, ls=":")
ax[0].legend(fontsize="small")
plt.show()

# %%
# .. only:: not gallery_full
#
#    .. image:: /_static/gallery/slow_yokoyama2013_free_flight_models_001.png
#
#    Figure from the last run of this script (committed; ``make docs-full`` runs it and
#    replaces the file); this build did not run it.

"""
Tethered butterfly, Navier-Stokes: loads and vortices (Yokoyama et al. 2013, Figs. 4, 11, 13)
=============================================================================================

Yokoyama et al. 2013 (Sec. III A) compute the tethered individual A (thorax held at 20° in a
1 m/s stream, three times the air's viscosity, period 0.12 s) with an immersed-boundary
Navier-Stokes solver and compare the upward force and lift on the sensor with the
measurement (Fig. 4); their Figs. 11 and 13 draw the vortices (Q-criterion isosurfaces) at
``T/4`` and ``5T/8``. This example runs ``cases/yokoyama2013_tethered_navier_stokes.toml``
(papilio's immersed-boundary model on a coarse CPU grid: 6 cells per mean chord, 73 x 48 x 48
nodes; the paper's grid is about 37 times finer) for two flaps with 200 steps per flap and a
flow frame every 25 steps (every ``T/8``), as ``papilio run CASE --out DIR`` does, and puts
the second flap's loads beside the panel method's (``cases/yokoyama2013_tethered.toml``).

The two flaps take 2.5 to 8 minutes on a shared 2-core machine, with its load (457 s at a
load of 6, docs/navier_stokes.md; 145 s, the whole script 158 s, in the full build that drew
the figures below, at a load of about 2), so the example runs in
the full documentation build only (``make docs-full``); the default build shows its figures.
That run printed, Navier-Stokes against the panel method (second flap): mean upward sensor
force -1.92 against -1.60 mN, its peak 11.4 mN at 0.31 T against 13.5 mN at 0.29 T (the
paper: around T/4), mean lift 1.40 against 1.72 mN, mean streamwise force 2.47 against
1.02 mN (the separated flow's drag), lift roughness 0.092 against 0.012 of the weight (the
grid's stair-stepping of the moving sheets). On this grid the Q-criterion peaks near 1e5
s^-2, the paper's isosurface level, so the views draw ``Q > 1e4`` s^-2
(docs/navier_stokes.md).
"""

import contextlib
import io
import json
import shutil
import tempfile
from dataclasses import replace
from pathlib import Path

import matplotlib.pyplot as plt

import papilio
from papilio.commands.run import execute
from papilio.io.case import load_case
from papilio.simulate import open_results, run_case
from papilio.viz.flow_grid import plot_q_criterion_views

root = Path(papilio.__file__).resolve().parents[2]   # the checkout (cases/ is not installed)
ns_case = load_case(root / "cases" / "yokoyama2013_tethered_navier_stokes.toml")
ns_case = replace(ns_case.with_time(steps_per_flap=200), vtk_every_steps=25)
panel = run_case(load_case(root / "cases" / "yokoyama2013_tethered.toml").with_flaps(2))

work = Path(tempfile.mkdtemp())
# the summary goes to summary.json; the solver's progress lines (stderr) are not wanted here
with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
    execute(ns_case, work / "ns", as_json=True, quiet=True, summary_file="summary.json")
ns_summary = json.loads((work / "ns" / "summary.json").read_text())
ns = open_results(work / "ns" / "results.nc").load()
print(f"Navier-Stokes: {ns_summary['wall_s']:.0f} s wall for {ns.attrs['flaps']} flaps")
for key in ("mean_upward_force_N", "peak_upward_force_N", "peak_upward_force_phase",
            "mean_lift_N", "mean_streamwise_force_N", "lift_roughness"):
    print(f"{key:26s} Navier-Stokes {ns_summary[key]: .4g}   panel {panel.summary[key]: .4g}")

# %%
# The second flap against ``t / T``, in the manner of Yokoyama et al. 2013 Fig. 4: the upward
# force on the sensor (which carries the weight, -3.3 mN) and the aerodynamic lift.
T = ns.attrs["period_s"]
fig, ax = plt.subplots(2, 1, figsize=(6, 6), sharex=True, constrained_layout=True)
for ds, label, style in ((ns, "Navier-Stokes", "-"), (panel.dataset, "panel method", "--")):
    flap = ds.where(ds.time >= T - 1e-9, drop=True)
    phase = (flap.time - T) / T
    ax[0].plot(phase, 1e3 * flap.sensor_force.sel(axis="y"), style, label=label)
    ax[1].plot(phase, 1e3 * flap.lift, style, label=label)
ax[0].set(ylabel="upward force (sensor) [mN]",
          title="Tethered A, second flap (cf. Yokoyama et al. 2013 Fig. 4)")
ax[1].set(ylabel="lift [mN]", xlabel="t / T")
for a in ax:
    a.axhline(0.0, color="0.7", lw=0.5)
    a.axvline(0.5, color="0.7", lw=0.5, ls=":")
    a.legend(fontsize="small")
plt.show()

# %%
# The vortical regions at ``T/4`` (mid-downstroke) and ``5T/8`` (early upstroke) of the second
# flap, frames 10 and 13 of ``vtk/flow.pvd`` (one every ``T/8``): each view is the shadow of
# the ``Q > 1e4`` s^-2 regions along the line of sight, shaded by depth (cf. the paper's
# Figs. 11 and 13, top and side views); + marks the thorax's centre of mass.
for frame, when in ((10, "T/4"), (13, "5T/8")):
    png = plot_q_criterion_views(work / "ns" / "vtk" / f"flow_{frame:06d}.vti",
                                 work / f"q_{frame}.png", level=1e4, centre=(0.0, 0.0, 0.0),
                                 title=f"Q > 1e4 s$^{{-2}}$ at t = T + {when}")
    fig, ax = plt.subplots(figsize=(11, 4.6), constrained_layout=True)
    ax.imshow(plt.imread(png))
    ax.set_axis_off()
plt.show()
shutil.rmtree(work)

# %%
# .. only:: not gallery_full
#
#    .. image:: /_static/gallery/slow_yokoyama2013_tethered_navier_stokes_001.png
#
#    .. image:: /_static/gallery/slow_yokoyama2013_tethered_navier_stokes_002.png
#
#    .. image:: /_static/gallery/slow_yokoyama2013_tethered_navier_stokes_003.png
#
#    Figures from the last run of this script (committed; ``make docs-full`` runs it and
#    replaces the files); this build did not run it.

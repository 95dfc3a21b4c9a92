"""
Passive wing torsion: the feathering angle on a spring-damper (Senda et al. 2012, Sec. 5.4)
===========================================================================================

Senda et al. 2012 observe that a butterfly's feathering angle ``theta`` swings through about
±30° in a flap (their Fig. 5a) and read it as the wings' passive torsion, since the flapping
mechanism cannot twist the wings that far. In Sec. 5.4 they model it as a single-degree-of-
freedom damped oscillator at the wing root: the feathering joint, prescribed until then,
becomes a PD law ``tau = -k (theta - theta_d(t)) - c (theta' - theta_d'(t))`` around the
prescribed angle ``theta_d``, with the torsional rigidity they measured on living
butterflies, ``k = 8.0e-4`` N m/rad, and an assumed damping ratio of 0.7
(``c = 2 zeta sqrt(k I)``, ``I`` the wing's inertia about its feathering axis). papilio does
the same with ``[wings] feathering = "passive"`` (:mod:`papilio.simulate.feathering`).

This example runs Senda et al. 2012's tethered specimen (``cases/senda2012_tethered.toml``:
1.64 m/s, thorax at -1°) for three flaps with prescribed and with passive feathering, the
spring and damper from the specimen's preset (``parantica_sita_senda2012``, which records
the paper's 8.0e-4 N m/rad and 0.7). To run in seconds it uses the quasi-steady
blade-element model instead of the case's panel method, and 200 steps per flap (the
explicit step must resolve the spring's natural frequency, :mod:`papilio.simulate.feathering`).
"""

import tomllib
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import papilio
from papilio.io.case import case_from_mapping, merge_tables
from papilio.simulate import run_case

root = Path(papilio.__file__).resolve().parents[2]   # the checkout (cases/ is not installed)
tables = tomllib.loads((root / "cases" / "senda2012_tethered.toml").read_text())
tables["aerodynamics"] = {"model": "quasi_steady"}
tables["time"] = {"flaps": 3, "steps_per_flap": 200}
prescribed = case_from_mapping(tables)
torsion = prescribed.butterfly.wing_torsion          # the preset's [morphology.wing.torsion]
passive = case_from_mapping(merge_tables(tables, {"wings": {
    "feathering": "passive", "torsion_stiffness_Nm_rad": torsion.stiffness,
    "torsion_damping_ratio": torsion.damping_ratio}}))
print(f"k = {torsion.stiffness:.2g} N m/rad, zeta = {torsion.damping_ratio}, "
      f"c = {prescribed.butterfly.wing_torsion_damping():.3g} N m s/rad")

runs = {"prescribed": run_case(prescribed), "passive": run_case(passive)}
T = prescribed.period
last = {name: r.dataset.where(r.dataset.time >= r.dataset.time[-1] - T + 1e-9, drop=True)
        for name, r in runs.items()}
theta_d = last["prescribed"].joint_angles.sel(angle="theta")
for name, r in runs.items():
    theta = last[name].joint_angles.sel(angle="theta")
    print(f"{name:10s} theta {np.degrees(theta.min()):6.2f} to {np.degrees(theta.max()):5.2f} deg, "
          f"max |theta - theta_d| {np.degrees(np.abs(theta - theta_d).max()):.2f} deg, "
          f"mean lift {1e3 * r.summary['mean_lift_N']:.3f} mN, mean pitching moment "
          f"{1e6 * r.summary['mean_pitching_moment_Nm']:.2f} uN m")

# %%
# The last flap against ``t / T``: the right wing's feathering angle, the lift and the
# aerodynamic pitching moment about the thorax's centre of mass.
fig, ax = plt.subplots(3, 1, figsize=(6, 8), sharex=True, constrained_layout=True)
for name, style in (("prescribed", "--"), ("passive", "-")):
    ds = last[name]
    phase = (ds.time - ds.time[0]) / T
    ax[0].plot(phase, np.degrees(ds.joint_angles.sel(angle="theta")), style, label=name)
    ax[1].plot(phase, 1e3 * ds.lift, style, label=name)
    ax[2].plot(phase, 1e6 * ds.pitching_moment, style, label=name)
ax[0].set(ylabel=r"feathering $\theta$ [deg]",
          title="Tethered, quasi-steady (cf. Senda et al. 2012 Sec. 5.4)")
ax[1].set(ylabel="lift [mN]")
ax[2].set(ylabel="pitching moment [µN m]", xlabel="t / T")
for a in ax:
    a.axhline(0.0, color="0.7", lw=0.5)
    a.legend(fontsize="small")
plt.show()

# %%
# The passive wing lags the prescribed angle (by up to about 2° here) under the air's and its
# own inertia's torque about the feathering axis; the lift and the pitching moment curves
# move by a few per cent of their swing (mean lift +2%, mean pitching moment -2.3 to
# -3.3 µN m against a swing of about ±65 µN m). The quasi-steady model's torque about that
# axis is small: the case's panel method (4 x 8 panels, free wake, the same 200 steps per
# flap; the two runs of two flaps took 77 s here) twists the wing further, to -3.3..17.8°
# in the second flap against the prescribed 0..16°. Senda et al. 2012 look at what the
# torsion does to the free flight's stability (their Fig. 12: the flight lasts four more
# flaps); papilio's period map takes passive wings too
# (:class:`papilio.analysis.periodic.PeriodMap`, the feathering angle and rate joining the
# state).

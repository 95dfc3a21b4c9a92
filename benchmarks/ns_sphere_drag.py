"""Drag of a fixed sphere with the immersed-boundary Navier-Stokes model: the study behind
docs/navier_stokes.md ("Sphere at Re = 100").

Usage::

    python benchmarks/ns_sphere_drag.py D_OVER_H UPSTREAM DOWNSTREAM LATERAL R_D MDF T_END [RE]

``D = 1``, ``U = 1``, ``nu = 1 / RE`` (``RE`` 100 unless given); the box spans ``UPSTREAM``
diameters before and ``DOWNSTREAM`` after the centre and ``LATERAL`` across (periodic);
``R_D`` is the inward offset of the Lagrangian points in grid cells, ``MDF`` the
direct-forcing iterations, ``T_END`` the time [D/U]. Prints C_D against time, the C_D of a
control-volume momentum balance over the box (inflow minus outflow momentum flux and
pressure, an independent check of the immersed-boundary force sum) and the rms velocity at
the points after the projection.
"""

from __future__ import annotations

import math
import sys
import time

import numpy as np

from papilio.aero.ibm import delta
from papilio.aero.ibm._jax import jnp
from papilio.aero.ibm.bodies import spheroid
from papilio.aero.ibm.grid import Grid
from papilio.aero.ibm.model import NavierStokesModel
from papilio.aero.interface import SurfaceKinematics

RE_DEFAULT = 100.0
Q_REF = 0.5 * math.pi / 4  # dynamic pressure times frontal area, rho = U = D = 1


def main(argv: list[str]) -> None:
    """Run one configuration and print its line."""
    n_d, up, down, lat, r_d, mdf, t_end = (int(argv[0]), *map(float, argv[1:5]), int(argv[5]),
                                           float(argv[6]))
    re = float(argv[7]) if len(argv) > 7 else RE_DEFAULT
    h = 1.0 / n_d
    n_lat = round(lat / h) + round(lat / h) % 2
    g = Grid((-up, -lat / 2, -lat / 2), (up + down, lat, lat),
             (round((up + down) / h) + 1, n_lat, n_lat))
    m = NavierStokesModel([spheroid((0.5, 0.5, 0.5), 0.8 * h)], g, 1.0, 1.0 / re, (1.0, 0, 0),
                          cfl=0.4, mdf_iterations=mdf, retraction_cells=r_d)
    k = SurfaceKinematics(np.zeros(3), np.eye(3))
    m.start(0.0, [k])
    wall = time.perf_counter()
    cd = []
    for i in range(1, round(t_end / 0.5) + 1):
        cd.append(m.step(0.5 * i, [k])[0].force[0] / Q_REF)
    wall = time.perf_counter() - wall
    u = np.asarray(m.solver.velocity)
    p = np.asarray(m.solver.pressure)
    hy, hz = g.spacing[1:]

    def flux(i: int) -> float:  # x momentum flux plus pressure through plane i
        return float(np.sum(u[0, i] ** 2 + p[i]) * hy * hz)

    cv = (flux(2) - flux(g.shape[0] - 3)) / Q_REF
    st = delta.stencil(jnp.asarray(m.surfaces[0].points), jnp.asarray(g.origin),
                       jnp.asarray(g.spacing), g.shape)
    post = np.asarray(delta.interpolate(m.solver.velocity, st))
    marks = {t: round(float(cd[round(t / 0.5) - 1]), 4) for t in (5, 10, 15, 20, 30, 40)
             if t <= t_end}
    print(f"Re={re:g} D/h={n_d} box={up:g}+{down:g} x {lat:g} nodes={g.shape} r_d={r_d:g} "
          f"mdf={mdf}: "
          f"C_D={cd[-1]:.4f} by t {marks} control-volume C_D={cv:.4f} "
          f"rms velocity at points after projection={np.sqrt(np.mean(post**2) * 3):.3e} "
          f"wall={wall:.0f} s")


if __name__ == "__main__":
    main(sys.argv[1:])

"""Verification of the immersed-boundary Navier-Stokes solver (papilio.aero.ibm).

Exact solutions: the two-dimensional Taylor-Green vortex (decay ``exp(-2 nu t)`` for unit
wavenumbers) and a sheared wave carried by a uniform stream
``v = A exp(-nu k^2 t) sin(k (x - U t))`` (both exact solutions of the Navier-Stokes
equations); free-stream preservation; no-slip error of the direct forcing on a moving plate.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("jax")

from papilio.aero.ibm import delta, poisson  # noqa: E402
from papilio.aero.ibm._jax import jnp  # noqa: E402
from papilio.aero.ibm.bodies import sheet, spheroid  # noqa: E402
from papilio.aero.ibm.grid import Grid  # noqa: E402
from papilio.aero.ibm.model import RETRACTION_CELLS, NavierStokesModel  # noqa: E402
from papilio.aero.ibm.solver import FlowSolver  # noqa: E402
from papilio.aero.interface import SurfaceKinematics  # noqa: E402
from papilio.errors import ConfigError  # noqa: E402


def test_delta_partition_of_unity_and_first_moment():
    for shift in (0.0, 0.13, 0.5, 0.77):
        r = np.arange(-4, 5) - shift
        w = np.asarray(delta.phi(jnp.asarray(r)))
        assert abs(w.sum() - 1.0) < 1e-13
        assert abs((w * r).sum()) < 1e-13


def test_banded_poisson_matches_dense_solve():
    nx, h = 24, 0.1
    k2 = np.array([[0.0, 1.0], [4.0, 30.0]])
    d = poisson.pentadiagonal(nx, h, k2)
    fac = tuple(jnp.asarray(a) for a in poisson.factor(d))
    rhs = np.random.default_rng(1).normal(size=(nx, 2, 2)) + 0.5j
    x = np.asarray(poisson.solve(fac, jnp.asarray(rhs)))
    for a in range(2):
        for b in range(2):
            dense = np.zeros((nx, nx))
            for m, off in enumerate(range(-2, 3)):
                for i in range(nx):
                    if 0 <= i + off < nx:
                        dense[i, i + off] = d[m][i, a, b]
            assert np.allclose(dense @ x[:, a, b], rhs[:, a, b], atol=1e-10)


# ----------------------------------------------------------------- Taylor-Green vortex
NU_TG = 0.05


def _taylor_green(nx: int, t_end: float = 0.5, dt: float = 0.02, scheme: str = "rk3"
                  ) -> tuple[float, float]:
    """Max error / amplitude at ``t_end`` and the decay rate fitted to the amplitude."""
    g = Grid((0.0, 0.0, 0.0), (math.pi, 2 * math.pi, 1.0), (nx, 2 * (nx - 1), 4))
    p = g.points()
    yy = jnp.asarray(g.axes()[1])[:, None] * jnp.ones((1, 4))

    def exact(x, y, t, lib=np):
        e = lib.exp(-2 * NU_TG * t)
        return lib.stack([-lib.cos(x) * lib.sin(y) * e, lib.sin(x) * lib.cos(y) * e,
                          0 * x + 0 * y])

    def plane(x0):
        return lambda t: exact(x0, yy, t, jnp)

    s = FlowSolver(g, NU_TG, inflow=plane(0.0), outflow=plane(math.pi), scheme=scheme)
    pressure = -(np.cos(2 * p[..., 0]) + np.cos(2 * p[..., 1])) / 4
    s.set_velocity(exact(p[..., 0], p[..., 1], 0.0), pressure=pressure)
    amp = []
    n = round(t_end / dt)
    for _ in range(n):
        s.step(dt)
        amp.append(float(np.max(np.abs(np.asarray(s.velocity[1])))))
    u = np.asarray(s.velocity)
    err = np.max(np.abs(u - exact(p[..., 0], p[..., 1], n * dt))) / math.exp(-2 * NU_TG * n * dt)
    times = dt * np.arange(1, n + 1)
    rate = -np.polyfit(times, np.log(amp), 1)[0]
    return err, rate


def test_taylor_green_decay_rate_and_convergence_order():
    """Exact: the amplitude decays at 2 nu. Fourth-order x differences inside, second-order on
    the planes next to the boundaries: measured max errors 1.83e-3 (nx = 17) and 2.76e-4
    (nx = 33), order 2.7; decay rate within 5e-4 of 2 nu. Heun (the paper's RK2) gives the
    same to three digits (the time error is far below the spatial one here)."""
    e1, _ = _taylor_green(17)
    e2, r2 = _taylor_green(33)
    order = math.log2(e1 / e2)
    assert e2 < 5e-4
    assert order > 2.5, (e1, e2, order)
    assert abs(r2 - 2 * NU_TG) / (2 * NU_TG) < 1e-3, r2
    e2_rk2, r2_rk2 = _taylor_green(33, scheme="rk2")
    assert abs(e2_rk2 - e2) < 0.05 * e2 and abs(r2_rk2 - r2) < 1e-5


# ------------------------------------------------------- advected decaying shear wave
def _shear_wave(nx: int, dt: float) -> float:
    """Max error of v / A over x < 1.4 at t = 0.4 (box 0 <= x <= 2, convective outflow)."""
    nu, k, big_u, a = 0.01, 2 * math.pi, 1.0, 0.1
    g = Grid((0.0, 0.0, 0.0), (2.0, 1.0, 1.0), (nx, 4, 4))

    def v_exact(x, t, lib=np):
        return a * lib.exp(-nu * k * k * t) * lib.sin(k * (x - big_u * t))

    def inflow(t):
        return jnp.stack([jnp.asarray(big_u), v_exact(0.0, t, jnp), jnp.asarray(0.0)])

    s = FlowSolver(g, nu, freestream=(big_u, 0, 0), inflow=inflow)
    x = g.points()[..., 0]
    s.set_velocity(np.stack([np.full_like(x, big_u), v_exact(x, 0.0), 0 * x]))
    n = round(0.4 / dt)
    for _ in range(n):
        s.step(dt)
    keep = g.axes()[0] < 1.4
    err = np.abs(np.asarray(s.velocity[1]) - v_exact(x, n * dt))[keep]
    return float(err.max()) / a


def test_advected_shear_wave_against_exact_solution():
    """Space and time refined together (Courant number 0.5): measured with RK3 6.3e-3 and
    6.1e-4 of the amplitude, order 3.4 (Heun, the paper's RK2: 8.2e-3 and 2.2e-3, order 1.9,
    its phase error dominating)."""
    e1 = _shear_wave(41, 0.025)
    e2 = _shear_wave(81, 0.0125)
    assert e2 < 1e-3, e2
    assert math.log2(e1 / e2) > 2.5, (e1, e2)


# ------------------------------------------------------------- free stream
def test_free_stream_preserved_with_inflow_outflow_and_comoving_sheet():
    """A uniform stream stays uniform to round-off through the inflow/outflow pair, and a
    plate carried along with it feels no force."""
    g = Grid((0.0, -1.0, -1.0), (4.0, 2.0, 2.0), (33, 16, 16))
    s = FlowSolver(g, 0.01, freestream=(1.0, 0.2, 0.0), mdf_iterations=2)
    yz = np.linspace(-0.4, 0.4, 9)
    nodes = np.stack(np.meshgrid(np.zeros(1) + 1.0, yz, yz, indexing="ij"), -1)[0]
    nodes = np.stack([np.full((9, 9), 1.0), nodes[..., 1], nodes[..., 2]], -1)
    plate = sheet(nodes.reshape(9, 9, 3))
    vol = plate.areas * g.cell_volume ** (1 / 3)
    t = 0.0
    for _ in range(10):
        t += 0.05
        pts = plate.points + np.array([1.0, 0.2, 0.0]) * t
        res = s.step(0.05, pts, np.tile([1.0, 0.2, 0.0], (len(pts), 1)), vol)
    u = np.asarray(s.velocity)
    assert np.max(np.abs(u - np.array([1.0, 0.2, 0.0])[:, None, None, None])) < 1e-12
    assert np.max(np.abs(res.point_forces)) < 1e-10


# --------------------------------------------------------- no-slip on a moving plate
def _plate_slip(cells_per_side: int, mdf: int) -> float:
    """RMS slip / plate speed after the projection, plate heaving in still air."""
    h = 1.0 / cells_per_side
    g = Grid((-2.0, -1.5, -1.5), (4.0, 3.0, 3.0),
             (round(4.0 / h) + 1, round(3.0 / h), round(3.0 / h)))
    s = FlowSolver(g, 0.05, mdf_iterations=mdf)
    n = math.ceil(1.0 / (0.7 * h))
    yz = np.linspace(-0.5, 0.5, n + 1)
    yy, zz = np.meshgrid(yz, yz, indexing="ij")
    plate = sheet(np.stack([np.zeros_like(yy), yy, zz], -1))
    vol = plate.areas * g.cell_volume ** (1 / 3)
    speed, dt, t = 0.5, 0.4 * h, 0.0
    for _ in range(round(0.5 / dt)):
        t += dt
        pts = plate.points + np.array([speed * t, 0, 0])
        vel = np.tile([speed, 0.0, 0.0], (len(pts), 1))
        s.step(dt, pts, vel, vol)
    st = delta.stencil(jnp.asarray(pts), jnp.asarray(g.origin), jnp.asarray(g.spacing), g.shape)
    u = np.asarray(delta.interpolate(s.velocity, st)).T
    inner = np.max(np.abs(plate.points[:, 1:]), axis=1) < 0.4  # away from the plate's edges
    return float(np.sqrt(np.mean(np.sum((u - vel)[inner] ** 2, axis=1)))) / speed


# the suite's largest Navier-Stokes test (a 33 x 24 x 24 grid): in CI's slow step, unchanged
@pytest.mark.slow
def test_no_slip_error_decreases_with_refinement_and_forcing_iterations():
    coarse = _plate_slip(4, 2)
    fine = _plate_slip(8, 2)
    single = _plate_slip(4, 1)
    # measured (RK3): rms slip / speed 0.097 at 4 cells per plate side, 0.075 at 8
    assert fine < 0.85 * coarse, (coarse, fine)
    assert coarse < single, (coarse, single)
    assert fine < 0.1, fine


# ------------------------------------------------------ model, precision, checkpoint
def _plate_model(precision: str) -> tuple[NavierStokesModel, SurfaceKinematics]:
    g = Grid((-2.0, -1.5, -1.5), (6.0, 3.0, 3.0), (31, 16, 16))
    yz = np.linspace(-0.5, 0.5, 8)
    xs = np.linspace(-0.5, 0.5, 8)
    xx, zz = np.meshgrid(xs, yz, indexing="ij")
    a = math.radians(20)
    nodes = np.stack([xx * math.cos(a), -xx * math.sin(a), zz], -1)
    m = NavierStokesModel([sheet(nodes)], g, 1.2, 0.01, (1.0, 0, 0), cfl=0.4,
                          mdf_iterations=2, precision=precision)
    return m, SurfaceKinematics(np.zeros(3), np.eye(3))


# CI's slow step: two more Navier-Stokes programs to compile (float32 is for GPUs)
@pytest.mark.slow
def test_float32_loads_within_half_percent_of_float64():
    out = {}
    for prec in ("float64", "float32"):
        m, k = _plate_model(prec)
        m.start(0.0, [k])
        for i in range(1, 7):
            ld = m.step(0.1 * i, [k])
        out[prec] = ld[0].force
    f64, f32 = out["float64"], out["float32"]
    assert f64[1] > 0.1  # lift on the inclined plate
    assert np.linalg.norm(f32 - f64) / np.linalg.norm(f64) < 5e-3  # measured 3.2e-6


def test_model_state_restore_continues_identically():
    m, k = _plate_model("float64")
    m.start(0.0, [k])
    m.step(0.1, [k])
    st = m.state()
    a = m.step(0.2, [k])[0].force
    m.restore(st)
    b = m.step(0.2, [k])[0].force
    assert np.array_equal(a, b)


def test_spheroid_surface_area_and_fixed_body_internal_term_zero():
    s = spheroid((2.0, 1.0, 1.0), 0.1)
    e = math.sqrt(1 - 1 / 4)  # prolate spheroid area 2 pi b^2 (1 + a/(b e) asin e)
    exact = 2 * math.pi * (1 + 2.0 / e * math.asin(e))
    assert abs(s.areas.sum() - exact) / exact < 1e-3
    assert abs(s.volume - 4 / 3 * math.pi * 2.0) < 1e-12


def test_spheroid_mean_curvature_and_retraction():
    # mean curvature at the pole (0, 0, c) of an ellipsoid: c (1/a^2 + 1/b^2) / 2
    e = spheroid((1.0, 1.5, 2.0), 0.02)
    top = int(np.argmax(e.points[:, 2]))
    assert abs(e.curvature[top] - 2.0 * (1 + 1 / 2.25) / 2) < 1e-2
    s = spheroid((1.0, 1.0, 1.0), 0.05)
    r = s.retracted(0.1)
    assert np.allclose(np.linalg.norm(r.points, axis=1), 0.9, atol=1e-12)
    assert abs(r.areas.sum() - 4 * math.pi * 0.81) < 1e-9
    assert r.volume == s.volume  # the internal-fluid term keeps the true body
    plate = sheet(np.stack(np.meshgrid([0.0, 1.0], [0.0, 1.0], [0.0], indexing="ij"),
                           -1).reshape(2, 2, 3))
    assert plate.retracted(0.1) is plate
    with pytest.raises(ConfigError, match="retraction"):
        s.retracted(1.5)
    # the model retracts closed bodies by its default RETRACTION_CELLS grid cells
    g = Grid((-3.0, -2.0, -2.0), (8.0, 4.0, 4.0), (33, 16, 16))
    m = NavierStokesModel([s], g, 1.0, 0.01, (1.0, 0, 0))
    radius = 1.0 - RETRACTION_CELLS * g.cell_volume ** (1 / 3)
    assert np.allclose(np.linalg.norm(m.surfaces[0].points, axis=1), radius, atol=1e-12)


# ------------------------------------------------------------- sphere at Re = 100
#: C_D of a fixed sphere at Re = U D / nu = 100: 1.087 (Johnson & Patel, J. Fluid Mech. 378,
#: 1999, steady axisymmetric regime); Clift, Grace & Weber's correlation (Bubbles, Drops and
#: Particles, 1978, Table 5.2) gives 1.085.
SPHERE_CD_RE100 = 1.087


#: C_D of a fixed sphere at Re = 50 from Clift, Grace & Weber's standard drag correlation
#: (1978, Table 5.2, 20 < Re <= 260): 24 / Re (1 + 0.1935 Re^0.6305) = 1.574. A flow the
#: retraction was not calibrated on (thicker boundary layer, longer wake).
SPHERE_CD_RE50 = 24.0 / 50.0 * (1.0 + 0.1935 * 50.0 ** 0.6305)


def _sphere_drag(cells_per_d: int, box: tuple[float, float, float], t_end: float,
                 reynolds: float = 100.0, mdf_iterations: int = 3) -> float:
    """C_D at ``t_end`` D/U of an impulsively started flow past a fixed sphere (D = 1,
    U = 1, nu = 1 / ``reynolds``), box ``(upstream, downstream, lateral)`` diameters, centre at
    0, the closed body retracted by the default RETRACTION_CELLS, ``mdf_iterations`` forcing
    iterations (the calibration's three unless given)."""
    h = 1.0 / cells_per_d
    up, down, lat = box
    n_lat = round(lat / h)
    g = Grid((-up, -lat / 2, -lat / 2), (up + down, lat, lat),
             (round((up + down) / h) + 1, n_lat, n_lat))
    m = NavierStokesModel([spheroid((0.5, 0.5, 0.5), 0.8 * h)], g, 1.0, 1.0 / reynolds,
                          (1.0, 0, 0), cfl=0.4, mdf_iterations=mdf_iterations)
    k = SurfaceKinematics(np.zeros(3), np.eye(3))
    m.start(0.0, [k])
    n = round(t_end / 0.5)
    for i in range(1, n + 1):
        ld = m.step(0.5 * i, [k])
    return float(ld[0].force[0] / (0.5 * math.pi / 4))


@pytest.mark.slow
def test_sphere_drag_at_reynolds_100():
    """D / h = 8 in a box 3 D upstream, 5 D downstream, 4 D x 4 D periodic across (65 x 32 x
    32 nodes), at t = 12 D/U (C_D changes by < 0.2% after t = 10): within 5% of 1.087.

    What it checks: the default closed-body retraction (RETRACTION_CELLS = 0.5 grid cells)
    is calibrated on this flow (docs/navier_stokes.md, "Sphere at Re = 100": without it C_D
    is 1.311 here and 1.228 at D / h = 12, a first-order grid error of the diffuse
    interface); this guards the calibrated solver against the published value. The force sum
    itself is checked independently there (control-volume momentum balance, 0.03%)."""
    cd = _sphere_drag(8, (3.0, 5.0, 4.0), 12.0)  # measured 1.098 (docs table)
    assert abs(cd - SPHERE_CD_RE100) / SPHERE_CD_RE100 < 0.05, cd


@pytest.mark.slow
def test_sphere_drag_at_reynolds_50_checks_the_calibration_on_another_flow():
    """The calibration's independent check: Re = 50, a flow the retraction was not tuned on
    (a boundary layer 1.4 times thicker, a longer wake), with the calibration's forcing (three
    iterations), D / h = 8, box 3 D + 5 D long and 6 D x 6 D across (65 x 48 x 48 nodes; the
    4 D box adds 4.6% of blockage at this Reynolds number), t = 12 D/U: within 5% of Clift et
    al.'s 1.574. Measured 1.603 (+1.8%). The model's default single forcing gives 1.495 (-5.0%)
    here: docs/navier_stokes.md, "The calibration on other flows and the default forcing"."""
    cd = _sphere_drag(8, (3.0, 5.0, 6.0), 12.0, reynolds=50.0, mdf_iterations=3)
    assert abs(cd - SPHERE_CD_RE50) / SPHERE_CD_RE50 < 0.05, cd


@pytest.mark.slow
@pytest.mark.gpu
def test_sphere_drag_at_reynolds_100_fine_grid():
    """D / h = 16, box 3 + 9 D long and 8 D across (3.2 M nodes): a GPU-sized check of the
    same reference, within 5% (not run on CPU)."""
    cd = _sphere_drag(16, (3.0, 9.0, 8.0), 20.0)
    assert abs(cd - SPHERE_CD_RE100) / SPHERE_CD_RE100 < 0.05, cd

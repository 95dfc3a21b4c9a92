"""Run modes: tethered sensor identity, attitude-prescribed translation, Yokoyama et al. 2013."""

from __future__ import annotations

import numpy as np
import pytest

from flight_checks import assert_com_obeys_newton
from papilio.io.case import case_from_mapping
from papilio.outputs import generalized
from papilio.simulate import Simulation
from papilio.simulate.runs import dimensionless


def _case(mode: str, **tables):
    data = {"mode": mode, "animal": {"preset": "parantica_sita_b"},
            "flow": {"speed_m_s": 1.6},
            "aerodynamics": {"model": "quasi_steady", "n_span": 4},
            "time": {"flaps": 1, "steps_per_flap": 60}}
    data.update(tables)
    return case_from_mapping(data)


def test_simulate_individual_b_numbers_match_yokoyama2013() -> None:
    """Yokoyama et al. 2013 Sec. II B: St = 0.81, Re = 4300, k = 0.20, Fr = 1.9 (within 5%)."""
    nd = dimensionless(_case("prescribed"))
    for key, ref in (("St", 0.81), ("Re", 4300.0), ("k", 0.20), ("Fr", 1.9)):
        assert nd[key] == pytest.approx(ref, rel=0.05), (key, nd[key])


def test_simulate_tethered_sensor_mean_is_lift_minus_weight() -> None:
    """Over a flap of periodic prescribed motion the momentum returns, so the mean sensor
    force is the mean aerodynamic force plus gravity (Yokoyama et al. 2013 Sec. III A)."""
    case = _case("tethered", thorax={"trajectory": "fixed", "pitch_deg": 20.0})
    ds = Simulation(case).run().dataset
    lf = ds.isel(time=slice(0, 60))  # t in [0, T): uniform samples of one period
    weight = case.butterfly.total_mass * case.flow.gravity
    up = float(lf["sensor_force"].sel(axis="y").mean())
    lift = float(lf["lift"].mean())
    amplitude = float(np.abs(lf["sensor_force"].sel(axis="y")).max())
    assert up == pytest.approx(lift - weight, abs=1e-6 * amplitude)
    stream = float(lf["sensor_force"].sel(axis="x").mean())
    assert stream == pytest.approx(float(lf["drag"].mean()), abs=1e-6 * amplitude)
    # nose-up pitching moment = Yokoyama et al. 2013's thoracic component tau_air[phi_t2] (phi_t1 =
    # 0)
    pm = ds["pitching_moment"].values
    tau_pitch = generalized(ds, "tau_air").sel(coordinate="phi_t2").values
    np.testing.assert_allclose(pm, tau_pitch, rtol=0,
                               atol=1e-12 * np.abs(pm).max())
    # the thorax did not move, powers of the tether are zero
    np.testing.assert_allclose(generalized(ds, "qd").values[:, :6], 0.0, atol=0.0)
    np.testing.assert_allclose(ds["power_1"].values, 0.0, atol=0.0)


def test_simulate_attitude_prescribed_com_obeys_newton() -> None:
    """Fei & Yang 2016 eq. (9): m a_com = F_air + m g (finite differences of the recorded COM)."""
    case = _case("attitude_prescribed", thorax={"trajectory": "yokoyama2013_default",
                                                "initial_velocity_m_s": [-1.0, 0.0]},
                 time={"flaps": 1, "steps_per_flap": 400})
    ds = Simulation(case).run().dataset
    m = case.butterfly.total_mass
    dt = case.dt
    c = ds["center_of_mass"].values
    acc = (c[2:] - 2 * c[1:-1] + c[:-2]) / dt**2
    f = ds["aero_force"].values[1:-1] + m * np.array([0.0, -case.flow.gravity, 0.0])
    # prescribed attitude: the pitch follows the trajectory exactly
    np.testing.assert_allclose(generalized(ds, "q").values[:, 4],
                               [case.thorax.pitch_at(t) for t in ds["time"].values], atol=1e-12)
    err = np.abs(m * acc - f).max() / np.abs(f).max()
    assert err < 0.05, err  # O(dt) lag of the explicit loads + O(dt^2) AB2 / differences


def test_simulate_free_flight_releases_at_zero() -> None:
    case = _case("free_flight", thorax={"trajectory": "yokoyama2013_default"},
                 free_flight={"prescribed_flaps": 1})
    ds = Simulation(case).run().dataset
    t = ds["time"].values
    assert t[0] == pytest.approx(-case.period)
    q = generalized(ds, "q").values
    lead = t < -1e-12
    np.testing.assert_allclose(q[lead, 4], [case.thorax.pitch_at(x) for x in t[lead]],
                               atol=1e-12)
    free = t > 1e-12
    tau = generalized(ds, "tau_cont").values
    np.testing.assert_allclose(tau[free][:, :6], 0.0, atol=0.0)  # tau_cont1 = 0 after release
    # after the release the whole animal obeys Newton: m dv_com = (F_air - m g e_y) dt,
    # integrated over the free flap (the finite-difference accelerations of the recorded COM
    # telescope to the change of its velocity; midpoint rule for the loads). Measured 3e-4 of
    # the velocity change at 60 steps per flap (2e-4 at 120: the explicit loads' O(dt) lag);
    # a thorax still held (tau_cont1 != 0) breaks it by the tether force, order m g.
    dv = assert_com_obeys_newton(ds, case, 2e-3)
    assert abs(dv[1]) > 0.1  # the balance is not trivially 0 = 0 (0.28 m/s measured)

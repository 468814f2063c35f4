"""Newton–Euler pin forces against independent facts: a massless rod is a two-force
member, the power that enters the piston and rod equals the rate of their kinetic
energy, and the crank torque over a cycle equals the indicated work ∮ p dV."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from crankfilm import adapters, validation
from crankfilm.config import load_case
from crankfilm.mechanism import kinematics as kin
from crankfilm.mechanism.loads import crank_torque, mechanism_loads

BASE = load_case(None)
OFFSET = replace(BASE, crank=replace(BASE.crank, pin_offset=1.5e-3))


@pytest.fixture(scope="module")
def work():
    """The work-balance rows of the validation page, by case."""
    return {c.case: c for c in validation.work_balance(20000)}


def _massless(case):
    return replace(
        case,
        piston=replace(case.piston, mass=0.0),
        rod=replace(case.rod, mass=0.0, inertia=0.0),
    )


@pytest.mark.parametrize("case", [BASE, OFFSET], ids=["no-offset", "pin-offset"])
def test_zero_mass_rod_is_two_force_member(case):
    case = replace(case, rod=replace(case.rod, mass=0.0, inertia=0.0))
    phi = np.linspace(0, 2 * np.pi, 721)
    p = adapters.cylinder_pressure(case).p(phi)
    f = mechanism_loads(phi, p, adapters.mechanism(case), friction=3.0 * np.cos(phi))
    # S = −T, and both act along the rod C → P.
    np.testing.assert_allclose(f.S_x, -f.T_x, rtol=0, atol=1e-9)
    np.testing.assert_allclose(f.S_y, -f.T_y, rtol=0, atol=1e-9)
    beta = kin.motion(phi, adapters.slider_crank(case)).beta
    cross = np.cos(beta) * f.T_y - np.sin(beta) * f.T_x
    assert np.max(np.abs(cross)) < 1e-9 * np.max(np.abs(f.T_x))


@pytest.mark.parametrize("case", [BASE, OFFSET], ids=["no-offset", "pin-offset"])
def test_power_into_piston_and_rod_is_the_rate_of_their_kinetic_energy(case):
    """Work–energy theorem, pointwise: nothing in it is used to derive T or S."""
    phi = np.linspace(0, 2 * np.pi, 361)
    w = case.operating.speed
    p = adapters.cylinder_pressure(case).p(phi)
    friction = 40.0 * np.sin(phi)
    f = mechanism_loads(phi, p, adapters.mechanism(case), friction=friction)
    m = kin.motion(phi, adapters.slider_crank(case))
    r = case.crank.radius
    v_c = (-w * r * np.sin(phi), w * r * np.cos(phi))
    gas = -(p - case.operating.case_pressure) * case.piston.area
    # The crankshaft pushes the rod with −S at C; gas and friction push the piston.
    power_in = -(f.S_x * v_c[0] + f.S_y * v_c[1]) + (gas + friction) * m.v_P
    # d/dt of ½ m_p V_p² + ½ m_r |v_G|² + ½ I_r β̇², by differencing the energy itself.
    def kinetic(ph):
        mm = kin.motion(ph, adapters.slider_crank(case))
        return 0.5 * (case.piston.mass * mm.v_P**2
                      + case.rod.mass * (mm.v_Gx**2 + mm.v_Gy**2)
                      + case.rod.inertia * mm.beta_dot**2)

    h = 1e-5
    de_dt = w * (kinetic(phi + h) - kinetic(phi - h)) / (2 * h)
    scale = np.max(np.abs(power_in))
    np.testing.assert_allclose(power_in, de_dt, rtol=0, atol=1e-6 * scale)


def test_gas_force_only_crank_torque_is_the_indicated_work(work, validation_rows):
    case = _massless(BASE)
    pressure = adapters.cylinder_pressure(case)
    n = 20000
    phi = np.linspace(0, 2 * np.pi, n + 1)
    f = mechanism_loads(phi, pressure.p(phi), adapters.mechanism(case))
    torque = crank_torque(phi, f.S_x, f.S_y, case.crank.radius)
    # Independent: the area of the p–V loop (the row of the validation page).
    c = work["gas force only (massless piston and rod)"]
    validation_rows("work_balance", [c])
    assert c.reference < 0  # a compressor: work is done on the gas
    assert (c.tolerance, c.kind) == (1e-5, "rel") and c.holds, c
    # Pointwise too: with no masses the torque is (p − p_case) dV/dφ.
    v = pressure.volume(phi)
    dv = np.gradient(v, phi)
    gauge = pressure.p(phi) - case.operating.case_pressure
    inner = slice(5, -5)
    np.testing.assert_allclose(torque[inner], (gauge * dv)[inner], rtol=0,
                               atol=2e-4 * np.max(np.abs(torque)))


def test_inertia_does_no_net_work_over_a_cycle(work, validation_rows):
    """With the real masses the cycle integral of the crank torque is still ∮ p dV."""
    c = work["baseline masses"]
    validation_rows("work_balance", [c])
    assert (c.tolerance, c.kind) == (1e-5, "rel") and c.holds, c
    # ...while inertia alone reverses the torque within the cycle.
    n = 20000
    phi = np.linspace(0, 2 * np.pi, n + 1)
    inertia_only = mechanism_loads(phi, BASE.operating.case_pressure, adapters.mechanism(BASE))
    t_inertia = crank_torque(phi, inertia_only.S_x, inertia_only.S_y, BASE.crank.radius)
    assert t_inertia.max() > 0.1 and t_inertia.min() < -0.1
    assert abs(np.trapezoid(t_inertia, phi)) < 1e-9


def test_mean_gas_power_on_the_piston_is_minus_indicated_work_times_speed(work,
                                                                         validation_rows):
    """Theory, "Mechanism loads": mean of −(p − p_case) A_p V_p = −W_ind N."""
    c = work["baseline"]
    validation_rows("work_balance", [c])
    assert c.quantity == "mean gas power on the piston"
    assert (c.tolerance, c.kind) == (1e-5, "rel") and c.holds, c


def test_axial_pin_force_at_tdc_balances_gas_and_piston_inertia():
    p_d = BASE.operating.discharge_pressure
    f = mechanism_loads(0.0, p_d, adapters.mechanism(BASE), friction=2.0)
    r, lr, w = BASE.crank.radius, BASE.rod.length, BASE.operating.speed
    a_tdc = -w**2 * r * (1 + r / lr)  # classic slider-crank TDC acceleration
    gas = (p_d - BASE.operating.case_pressure) * BASE.piston.area
    assert float(f.T_x) == pytest.approx(BASE.piston.mass * a_tdc + gas - 2.0, rel=1e-12)
    assert float(f.T_y) == pytest.approx(0.0, abs=1e-9)  # rod on the axis, no angular accel.


def test_scalar_and_array_calls_agree():
    phi = np.linspace(0.1, 6.0, 7)
    p = np.full_like(phi, 5e5)
    fa = mechanism_loads(phi, p, adapters.mechanism(BASE), friction=1.5)
    for i, ph in enumerate(phi):
        fs = mechanism_loads(float(ph), 5e5, adapters.mechanism(BASE), friction=1.5)
        for name in ("T_x", "T_y", "S_x", "S_y"):
            assert float(getattr(fs, name)) == pytest.approx(getattr(fa, name)[i], rel=1e-14)

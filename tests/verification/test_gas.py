"""Cylinder-pressure models against independent facts: the closed p–V loop, the
closed-form polytropic indicated work, CoolProp's entropy along the real-gas curve,
and periodic interpolation of a measured table."""

from __future__ import annotations

from dataclasses import replace

import CoolProp.CoolProp as CP
import numpy as np
import pytest

from crankfilm import adapters
from crankfilm.config import load_case
from crankfilm.mechanism.gas import indicated_work

BASE = load_case(None)
REAL = load_case(None, ["gas.model=real-gas"])
P_S, P_D = BASE.operating.suction_pressure, BASE.operating.discharge_pressure
PHI = np.linspace(0, 2 * np.pi, 3601)


@pytest.mark.parametrize("case", [BASE, REAL], ids=["polytropic", "real-gas"])
def test_pv_loop_closes_and_stays_between_suction_and_discharge(case):
    pr = adapters.cylinder_pressure(case)
    p, v = pr.p(PHI), pr.volume(PHI)
    assert p[0] == pytest.approx(p[-1], rel=1e-12) and v[0] == pytest.approx(v[-1], rel=1e-12)
    assert p.min() == pytest.approx(P_S, rel=1e-9) and p.max() == pytest.approx(P_D, rel=1e-9)
    # Continuous: the valves open exactly where the curve meets p_s or p_d, so a 0.1°
    # step never jumps by more than the steepest compression slope allows.
    assert np.max(np.abs(np.diff(p))) < 0.02 * P_D
    assert v.min() == pytest.approx(pr.clearance_volume, rel=1e-12)
    assert v.max() == pytest.approx(pr.max_volume, rel=1e-12)
    # Suction at p_s through BDC, discharge at p_d through TDC.
    assert pr.p(np.pi) == pytest.approx(P_S) and pr.p(0.0) == pytest.approx(P_D)
    assert indicated_work(pr) > 0


def test_polytropic_indicated_work_matches_closed_form():
    pr = adapters.cylinder_pressure(BASE)
    n = BASE.gas.polytropic_exponent
    v_re = pr.clearance_volume * (P_D / P_S) ** (1 / n)  # end of re-expansion
    closed = n / (n - 1) * P_S * (pr.max_volume - v_re) * ((P_D / P_S) ** ((n - 1) / n) - 1)
    assert indicated_work(pr, points=20000) == pytest.approx(closed, rel=1e-6)


def test_polytropic_curve_obeys_pv_to_the_n_on_compression():
    pr = adapters.cylinder_pressure(BASE)
    phi = np.radians(np.linspace(200, 300, 50))  # compression, valves closed
    p, v = pr.p(phi), pr.volume(phi)
    assert np.all((p > P_S) & (p < P_D))
    pvn = p * v**BASE.gas.polytropic_exponent
    np.testing.assert_allclose(pvn, pvn[0], rtol=1e-12)


def test_real_gas_isentrope_holds_coolprop_entropy_constant():
    pr = adapters.cylinder_pressure(REAL)
    fluid, t_s = REAL.gas.refrigerant, REAL.gas.suction_temperature
    s_1 = CP.PropsSI("S", "P", P_S, "T", t_s, fluid)
    rho_s = CP.PropsSI("D", "P", P_S, "T", t_s, fluid)
    rho_d = CP.PropsSI("D", "P", P_D, "S", s_1, fluid)
    deg = np.arange(0.0, 360.0, 0.5)
    p = pr.p(np.radians(deg))
    v = pr.volume(np.radians(deg))
    closed = (p > P_S * (1 + 1e-9)) & (p < P_D * (1 - 1e-9))
    compression = closed & (deg > 180)
    expansion = closed & (deg < 180)
    assert compression.sum() > 50 and expansion.sum() > 20
    # The mass in the cylinder: suction gas on compression, clearance gas on re-expansion.
    rho = np.where(compression, rho_s * pr.max_volume / v, rho_d * pr.clearance_volume / v)
    s = np.array([CP.PropsSI("S", "P", pi, "D", ri, fluid)
                  for pi, ri in zip(p[closed], rho[closed], strict=True)])
    np.testing.assert_allclose(s, s_1, rtol=1e-6)


def test_polytropic_with_the_effective_exponent_lands_near_the_real_gas_curve():
    real = adapters.cylinder_pressure(REAL)
    n_eff = real.effective_exponent
    # A mean of the local isentropic exponent −(v/p)(∂p/∂v)_s between its end states.
    fluid, t_s = REAL.gas.refrigerant, REAL.gas.suction_temperature
    s_1 = CP.PropsSI("S", "P", P_S, "T", t_s, fluid)
    k_s = CP.PropsSI("isentropic_expansion_coefficient", "P", P_S, "T", t_s, fluid)
    k_d = CP.PropsSI("isentropic_expansion_coefficient", "P", P_D, "S", s_1, fluid)
    assert min(k_s, k_d) < n_eff < max(k_s, k_d)
    poly = adapters.cylinder_pressure(
        replace(BASE, gas=replace(BASE.gas, polytropic_exponent=n_eff)))
    gap = np.max(np.abs(poly.p(PHI) - real.p(PHI))) / P_D
    assert gap < 0.015
    assert indicated_work(poly) == pytest.approx(indicated_work(real), rel=0.02)
    # The baseline's n = 1.10 is a different curve: the test can tell them apart.
    assert np.max(np.abs(adapters.cylinder_pressure(BASE).p(PHI) - real.p(PHI))) / P_D > 2 * gap


def _write_table(path, deg, p):
    np.savetxt(path, np.column_stack([deg, p]), delimiter=",", comments="",
               header="crank_angle_deg,p_cyl_Pa")


def test_table_model_is_periodic_and_passes_through_the_data(tmp_path):
    deg = np.arange(0.0, 360.0, 10.0)
    rng = np.random.default_rng(4)
    p_tab = P_S + (P_D - P_S) * rng.random(deg.size)
    _write_table(tmp_path / "p.csv", deg[::-1], p_tab[::-1])  # order does not matter
    case = load_case(None, ["gas.model=table", f"gas.table={tmp_path / 'p.csv'}"])
    pr = adapters.cylinder_pressure(case)
    phi = np.radians(deg)
    np.testing.assert_allclose(pr.p(phi), p_tab, rtol=1e-12)
    any_phi = np.linspace(-7.0, 7.0, 1001)
    np.testing.assert_allclose(pr.p(any_phi + 2 * np.pi), pr.p(any_phi), rtol=1e-12)
    np.testing.assert_allclose(pr.p(any_phi - 4 * np.pi), pr.p(any_phi), rtol=1e-12)
    # Across the 350° → 360° gap it interpolates towards the 0° value.
    assert pr.p(np.radians(355.0)) == pytest.approx(0.5 * (p_tab[-1] + p_tab[0]), rel=1e-12)
    assert pr.effective_exponent is None


def test_table_of_a_model_curve_reproduces_the_model(tmp_path):
    poly = adapters.cylinder_pressure(BASE)
    deg = np.arange(0.0, 360.0, 0.25)
    _write_table(tmp_path / "poly.csv", deg, poly.p(np.radians(deg)))
    table = adapters.cylinder_pressure(load_case(None, ["gas.model=table",
                                               f"gas.table={tmp_path / 'poly.csv'}"]))
    assert indicated_work(table) == pytest.approx(indicated_work(poly), rel=1e-3)

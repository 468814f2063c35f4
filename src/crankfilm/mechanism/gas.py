"""Cylinder gas pressure p_cyl(φ) with instantaneous valves (Theory, "Cylinder pressure").

The swept volume is V(φ) = V_c + A_p s(φ) with V_c = c_v A_p × stroke. The cycle,
starting at TDC: re-expansion of the clearance gas from p_d until p falls to p_s,
suction at p_s to BDC, compression of the suction gas until p reaches p_d, discharge
at p_d to TDC.

The `polytropic` and `real-gas` models share one description: on compression and on
re-expansion a fixed mass of gas follows a curve p(ρ) from the suction state ρ_s to the
discharge state ρ_d. For `polytropic` it is p = p_s (ρ/ρ_s)^n; for `real-gas` it is the
refrigerant's isentrope through the suction state (p_s, T_s), tabulated once with
CoolProp when the :class:`CylinderPressure` is built. The `table` model interpolates a
measured p–φ curve periodically.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from crankfilm.constants import GAS_MODELS
from crankfilm.errors import InputError
from crankfilm.mechanism import kinematics

__all__ = [
    "CylinderPressure",
    "GasParams",
    "cylinder_pressure",
    "indicated_work",
]


#: Points of the tabulated isentrope; the log–log spline through them reproduces
#: CoolProp's isentrope to ~1e-10 relative in pressure.
_ISENTROPE_POINTS = 129


@dataclass(frozen=True)
class GasParams:
    """The gas side of one compressor (all SI).

    Attributes
    ----------
    model
        ``"polytropic"``, ``"real-gas"`` or ``"table"``.
    suction_pressure, discharge_pressure
        p_s, p_d [Pa] (absolute).
    clearance_volume_ratio
        V_c over the swept volume [-].
    polytropic_exponent
        n of ``polytropic`` [-].
    refrigerant, suction_temperature
        CoolProp fluid name and suction temperature T_s [K] of ``real-gas``.
    table
        (crank angles [deg] in [0, 360) ascending, pressures [Pa]) of ``table``.
    """

    model: str
    suction_pressure: float
    discharge_pressure: float
    clearance_volume_ratio: float = 0.0
    polytropic_exponent: float | None = None
    refrigerant: str | None = None
    suction_temperature: float | None = None
    table: tuple[NDArray, NDArray] | None = field(default=None, compare=False)


@dataclass(frozen=True)
class CylinderPressure:
    """Cylinder pressure and volume of one case; build with :func:`cylinder_pressure`.

    Attributes
    ----------
    model
        ``"polytropic"``, ``"real-gas"`` or ``"table"``.
    area
        Piston area A_p [m²].
    clearance_volume, max_volume
        V_c and V at BDC [m³].
    suction_pressure, discharge_pressure
        p_s, p_d [Pa].
    phi_tdc, phi_bdc
        Crank angles of TDC and BDC [rad].
    effective_exponent
        n with p_d/p_s = (ρ_d/ρ_s)^n for the polytropic and real-gas curves (for
        `polytropic`, the given n); None for `table`.
    """

    model: str
    area: float
    clearance_volume: float
    max_volume: float
    suction_pressure: float
    discharge_pressure: float
    phi_tdc: float
    phi_bdc: float
    effective_exponent: float | None
    _geometry: tuple[float, float, float] = field(repr=False)
    #: p(ρ/ρ_s) on [1, ρ_d/ρ_s] (polytropic, real-gas) or p(φ) (table).
    _curve: Callable[[NDArray], NDArray] = field(repr=False)
    _density_ratio: float = field(repr=False, default=np.nan)

    def volume(self, phi: ArrayLike) -> NDArray:
        """Cylinder volume V(φ) = V_c + A_p s(φ) [m³] at crank angle ``phi`` [rad]."""
        return self.clearance_volume + self.area * kinematics.stroke_position(
            phi, *self._geometry
        )

    def p(self, phi: ArrayLike) -> NDArray:
        """Cylinder pressure p_cyl(φ) [Pa] (absolute) at crank angle ``phi`` [rad]."""
        phi = np.asarray(phi, dtype=float)
        if self.model == "table":
            return self._curve(phi)
        v = self.volume(phi)
        x_d = self._density_ratio
        # Phase from TDC decides the branch: re-expansion/suction, then compression/discharge.
        after_tdc = np.mod(phi - self.phi_tdc, 2 * np.pi)
        expanding = after_tdc < (self.phi_bdc - self.phi_tdc)
        # A fixed mass on each branch: clearance gas at ρ_d, or suction gas at ρ_s.
        x = np.where(
            expanding,
            x_d * self.clearance_volume / v,
            self.max_volume / v,
        )
        # Clipping to [1, x_d] is the valve action: p stays at p_s or p_d beyond it.
        return self._curve(np.clip(x, 1.0, x_d))


def _suction_state(gas: GasParams) -> tuple[float, float]:
    import CoolProp.CoolProp as CP

    p_s, t_s = gas.suction_pressure, gas.suction_temperature
    rho = CP.PropsSI("D", "P", p_s, "T", t_s, gas.refrigerant)
    s = CP.PropsSI("S", "P", p_s, "T", t_s, gas.refrigerant)
    return float(rho), float(s)


def _isentrope(gas: GasParams) -> tuple[Callable[[NDArray], NDArray], float]:
    """Tabulate p along the isentrope through the suction state, as p(ρ/ρ_s)."""
    import CoolProp.CoolProp as CP
    from scipy.interpolate import CubicSpline

    rho_s, s_1 = _suction_state(gas)
    p = np.geomspace(gas.suction_pressure, gas.discharge_pressure, _ISENTROPE_POINTS)
    try:
        rho = np.asarray(CP.PropsSI("D", "P", p, "S", s_1, gas.refrigerant), dtype=float)
    except ValueError as exc:
        raise InputError(
            "gas.refrigerant", gas.refrigerant, f"CoolProp cannot follow the isentrope: {exc}"
        ) from None
    x = rho / rho_s
    x[0] = 1.0  # the same state computed from (p, s) instead of (p, T): equal to ~1e-15
    if np.any(np.diff(x) <= 0):
        raise InputError("gas.refrigerant", gas.refrigerant, "isentrope is not monotone")
    # ln p is nearly linear in ln ρ, so a spline in log–log space is very accurate.
    spline = CubicSpline(np.log(x), np.log(p))

    def curve(xx: NDArray) -> NDArray:
        return np.exp(spline(np.log(xx)))

    return curve, float(x[-1])


def cylinder_pressure(gas: GasParams, crank: kinematics.SliderCrank,
                      area: float) -> CylinderPressure:
    """Build the cylinder-pressure model (tabulating CoolProp once if needed).

    Parameters
    ----------
    gas
        The gas side; ``gas.model`` selects the model.
    crank
        The slider crank (its geometry gives the volume).
    area
        Piston area A_p [m²].

    Returns
    -------
    CylinderPressure
        Call ``.p(phi)`` and ``.volume(phi)`` with crank angles [rad].
    """
    geom = crank.geometry
    swept = area * kinematics.stroke(*geom)
    v_c = gas.clearance_volume_ratio * swept
    p_s, p_d = gas.suction_pressure, gas.discharge_pressure
    if gas.model == "polytropic":
        n = gas.polytropic_exponent

        def curve(x: NDArray) -> NDArray:
            return p_s * x**n

        x_d, n_eff = (p_d / p_s) ** (1.0 / n), n
    elif gas.model == "real-gas":
        curve, x_d = _isentrope(gas)
        n_eff = float(np.log(p_d / p_s) / np.log(x_d))
    elif gas.model == "table":
        if gas.table is None:
            raise InputError("gas.table", "<missing>", "required by the table model")
        deg, p_tab = gas.table

        def curve(phi: NDArray) -> NDArray:
            return np.interp(np.degrees(phi), deg, p_tab, period=360.0)

        x_d, n_eff = np.nan, None
    else:
        raise InputError("gas.model", gas.model, f"must be one of {', '.join(GAS_MODELS)}")
    return CylinderPressure(
        model=gas.model,
        area=area,
        clearance_volume=v_c,
        max_volume=v_c + swept,
        suction_pressure=p_s,
        discharge_pressure=p_d,
        phi_tdc=kinematics.tdc_angle(*geom),
        phi_bdc=kinematics.bdc_angle(*geom),
        effective_exponent=n_eff,
        _geometry=geom,
        _curve=curve,
        _density_ratio=x_d,
    )


def indicated_work(pressure: CylinderPressure, points: int = 7200) -> float:
    """Indicated work per cycle W = −∮ p dV [J], positive for a compressor.

    The loop is integrated as the area of the (V, p) polygon through ``points`` equally
    spaced crank angles (trapezoidal in V).
    """
    phi = pressure.phi_tdc + np.linspace(0.0, 2 * np.pi, points + 1)
    v, p = pressure.volume(phi), pressure.p(phi)
    return float(-np.sum(0.5 * (p[1:] + p[:-1]) * np.diff(v)))

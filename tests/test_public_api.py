"""The public API, as a notebook uses it: only ``import crankfilm``."""

from __future__ import annotations

import math
import subprocess
import sys
from importlib.metadata import version

import crankfilm

COARSE = ["numerics.bearing_grid=24x8", "numerics.piston_grid=16x8",
          "numerics.steps_per_cycle=72", "numerics.orbit_tolerance=1e-3"]


def test_every_public_name_resolves_and_the_version_is_the_package_metadata():
    assert crankfilm.__version__ == version("crankfilm")
    for name in crankfilm.__all__:
        assert getattr(crankfilm, name) is not None, name
    assert set(crankfilm.__all__) <= set(dir(crankfilm))


def test_importing_crankfilm_loads_no_solver():
    code = ("import sys, crankfilm; "
            "print(any(m.startswith(('crankfilm.film', 'crankfilm.dynamics', 'numba')) "
            "for m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "False"


def test_a_coarse_case_runs_through_the_api_to_a_summary_and_a_dataset():
    case = crankfilm.load_case(None, COARSE)
    sim = crankfilm.simulate(case)
    piston = sim.summary["piston"]
    assert piston["power_W"] > 0.0 and math.isfinite(piston["leakage_cm3_per_h"])
    assert sim.summary["stability"]["piston_max_multiplier"] < 1.0
    assert sim.dataset.sizes["crank_angle"] == 72


def test_a_steady_bearing_through_the_api_carries_its_load():
    bearing = crankfilm.JournalBearing(radius=8e-3, length=19.5e-3, clearance=11e-6)
    eq = crankfilm.equilibrium(bearing, omega=2 * math.pi * 3570 / 60, viscosity=5e-3,
                               load=800.0)
    assert 0.0 < eq.eccentricity < 1.0
    film = crankfilm.solve_bearing(bearing, crankfilm.Grid(), eq.film_state,
                                   2 * math.pi * 3570 / 60, 5e-3, feed="hmax")
    assert math.isclose(math.hypot(*film.loads.force), 800.0, rel_tol=1e-6)


def test_asperity_contact_from_a_notebook():
    # Greenwood–Tripp on the nominal area: K'E' F_5/2(H), F_5/2(1) = 0.0805623.
    surface = crankfilm.Roughness(sigma=0.3e-6, density_radius=0.04, asperity_ratio=1e-3,
                                  modulus=crankfilm.composite_modulus(110e9, 0.26, 110e9, 0.26))
    p_c, dp_dh = crankfilm.asperity_pressure([0.3e-6], surface)
    assert math.isclose(p_c[0], surface.contact_scale * 0.0805623, rel_tol=1e-6)
    assert dp_dh[0] < 0.0
    assert 0.0 < crankfilm.contact_area_ratio([0.3e-6], surface)[0] < 1.0
